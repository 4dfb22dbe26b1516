//! Case files (TOML, or pyBEMT's `.ini`): a coaxial rotor, its models and
//! its operating points, in coefficients or in physical units.
//!
//! `[rotor]` holds the keys shared by both rotors; `[upper]` and `[lower]`
//! override any of them (a table such as `airfoil` is replaced as a whole).
//! Unknown keys are rejected. See the README for the full format.
//!
//! The layer above the physics: a case file ([`CaseFile`], `file`) is
//! built and checked (`build`) into a [`Case`] of run-time model choices
//! (`choice`) that runs its points (`run`); [`calibrate`] fits a case file
//! to measured data. Reports and the front ends sit on top of it.

mod build;
pub mod calibrate;
mod choice;
mod file;
mod physical;
mod pybemt;
#[cfg(test)]
mod pybemt_tests;
mod run;
mod speeds;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod units_tests;

pub use choice::{CaseCoaxial, CouplingChoice, PolarChoice, TipLossChoice, WakeChoice};
pub use file::{
    AirfoilInput, CaseFile, ChordInput, CouplingName, CouplingTable, DEFAULT_COUPLING, IdealTwist, OneOrMany,
    OperatingTable, RotorTable, SectionInput, SolverTable, TipLossName, TrimModeName, TrimSolverName,
    TrimTable, TwistInput, WakeChoiceInput, WakeName,
};
pub use physical::{
    ChordMetresInput, PitchTableInput, build_each_rpm, climb_ratio_from_speed, length_by_radius,
    omega_from_rpm, pitch_at_three_quarters, separation_by_diameter, thrust_coefficient, tip_speed_from_rpm,
};
pub use pybemt::from_pybemt_ini;
pub use run::{Case, Dimensions, TrimMode, power_loading_n_w};
pub use speeds::{SpeedSweep, SpeedTrim, follows_reynolds};

use crate::error::InputError;
use crate::models::TableError;
use thiserror::Error;

/// Why a case could not be read.
#[derive(Debug, Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("cannot read {what} {path}: {source}")]
    Io {
        /// Which file: "case file", "polar file" or "data file".
        what: &'static str,
        /// The path given.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file is larger than [`MAX_FILE_BYTES`] (or never ends, like
    /// `/dev/zero` or a pipe).
    #[error("{what} {path} is too large: more than {} MiB (a case, polar or data file is a few kB)", MAX_FILE_BYTES >> 20)]
    TooLarge {
        /// Which file.
        what: &'static str,
        /// The path given.
        path: String,
    },
    /// The TOML is malformed, has an unknown key or a wrong type (the
    /// message names the line and column).
    #[error("{0}")]
    Parse(String),
    /// A value is out of range.
    #[error("invalid case: {0}")]
    Invalid(#[from] InputError),
    /// One quantity given both in coefficients and in physical units.
    #[error("invalid case: {first} and {second} give the same quantity two ways; keep one")]
    BothForms {
        /// The first key, e.g. `rotor.chord`.
        first: String,
        /// The second key, e.g. `rotor.chord_m`.
        second: String,
    },
    /// A pyBEMT case file (`.ini`) the tool cannot read as written.
    #[error("pyBEMT case file: {key}: {problem}")]
    PyBemt {
        /// The section and key, e.g. `[case] rpm2`, or a line number.
        key: String,
        /// What is wrong, or what the tool does instead.
        problem: String,
    },
    /// A polar file is malformed.
    #[error("polar file {path}: {error}")]
    Polar {
        /// The file.
        path: String,
        /// What is wrong with it.
        error: TableError,
    },
    /// No built-in case of that name.
    #[error("no built-in case named `{0}` (the built-in cases: {names}; `coax-bemt cases` lists them)", names = builtin_names())]
    UnknownBuiltin(String),
    /// Neither a case file nor a built-in case.
    #[error("no case file or built-in case named `{0}` (the built-in cases: {names}{hint})", names = builtin_names(), hint = closest_builtin(.0).map(|n| format!("; did you mean `{n}`?")).unwrap_or_default())]
    NoSuchCase(String),
}

/// The largest file the tool reads (a case, polar or data file): 16 MiB.
/// A file that never ends (`/dev/zero`, a pipe) stops there with
/// [`CaseError::TooLarge`] instead of filling the memory.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// Reads a text file of at most [`MAX_FILE_BYTES`]; `what` ("case file",
/// "polar file", "data file") names it in errors.
pub fn read_text(path: &std::path::Path, what: &'static str) -> Result<String, CaseError> {
    use std::io::Read;
    let io = |source| CaseError::Io {
        what,
        path: path.display().to_string(),
        source,
    };
    let file = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(CaseError::TooLarge {
            what,
            path: path.display().to_string(),
        });
    }
    String::from_utf8(bytes).map_err(|_| {
        io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "not UTF-8 text",
        ))
    })
}

/// Reads and builds a case file from disk.
pub fn load(path: &std::path::Path) -> Result<Case, CaseError> {
    let text = read_text(path, "case file")?;
    parse_case_text(path, &text)?.build_in(path.parent())
}

/// The built-in case names, for messages.
pub fn builtin_names() -> String {
    BUILTIN.iter().map(|(n, _, _)| *n).collect::<Vec<_>>().join(", ")
}

/// The built-in cases: (name, one-line description, TOML text).
pub const BUILTIN: [(&str, &str, &str); 3] = [
    (
        "ramasamy",
        "the paper's Ramasamy coaxial rotor (3+3 blades, untwisted)",
        include_str!("builtin/ramasamy.toml"),
    ),
    (
        "harrington-1",
        "Harrington rotor 1 (NACA TN 2318): tapered, 2+2 blades",
        include_str!("builtin/harrington-1.toml"),
    ),
    (
        "harrington-2",
        "Harrington rotor 2 (NACA TN 2318): constant chord, 2+2 blades",
        include_str!("builtin/harrington-2.toml"),
    ),
];

/// A built-in case by name.
pub fn builtin(name: &str) -> Result<CaseFile, CaseError> {
    let (_, _, text) = BUILTIN
        .iter()
        .find(|(n, _, _)| *n == name)
        .ok_or_else(|| CaseError::UnknownBuiltin(name.into()))?;
    CaseFile::from_toml(text)
}

/// The built-in name closest to a mistyped one (at most 2 edits away).
fn closest_builtin(name: &str) -> Option<&'static str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, &cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
                prev = cur;
            }
        }
        row[b.len()]
    }
    BUILTIN
        .iter()
        .map(|(n, _, _)| (distance(name, n), *n))
        .filter(|(d, _)| *d <= 2)
        .min()
        .map(|(_, n)| n)
}

/// A case argument: a case file's path, or a built-in case's name. A name
/// that is neither gives [`CaseError::NoSuchCase`] (listing the built-in
/// names) rather than a file error, unless it looks like a path.
pub fn resolve(arg: &str) -> Result<(CaseFile, Option<std::path::PathBuf>), CaseError> {
    let path = std::path::Path::new(arg);
    if !path.exists() {
        if BUILTIN.iter().any(|(n, _, _)| *n == arg) {
            return Ok((builtin(arg)?, None));
        }
        let looks_like_path = arg.contains(['/', '\\', '.']);
        if !looks_like_path {
            return Err(CaseError::NoSuchCase(arg.to_string()));
        }
    }
    let text = read_text(path, "case file")?;
    let dir = path.parent().map(std::path::Path::to_path_buf);
    Ok((parse_case_text(path, &text)?, dir))
}

/// A case file's text, by its extension: `.ini` is a pyBEMT case file
/// ([`from_pybemt_ini`], named by its stem), anything else TOML.
fn parse_case_text(path: &std::path::Path, text: &str) -> Result<CaseFile, CaseError> {
    let is_ini = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ini"));
    if !is_ini {
        return CaseFile::from_toml(text);
    }
    let mut file = from_pybemt_ini(text, path.parent())?;
    if let Some(stem) = path.file_stem() {
        file.name = Some(stem.to_string_lossy().into_owned());
    }
    Ok(file)
}
