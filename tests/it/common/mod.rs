//! What several test modules share.

#[cfg(feature = "derivatives")]
pub mod continuity;
pub mod methods;
pub mod temp;
