//! What several test modules share.

#[cfg(feature = "derivatives")]
pub mod continuity;
pub mod methods;
pub mod temp;

/// A case file's text without its `[coupling] model = ...` line (the
/// built-in cases write `model = "paper"`), so that a test can set its own.
pub fn without_model_line(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("model ="))
        .map(|l| format!("{l}\n"))
        .collect()
}
