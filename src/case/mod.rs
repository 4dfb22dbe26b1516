//! Case files (TOML): a coaxial rotor, its models and its operating points.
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
mod run;
#[cfg(test)]
mod tests;

pub use choice::{CaseCoaxial, CouplingChoice, PolarChoice, TipLossChoice, WakeChoice};
pub use file::{
    AirfoilInput, CaseFile, ChordInput, CouplingName, CouplingTable, IdealTwist, OneOrMany, OperatingTable,
    RotorTable, SectionInput, SolverTable, TipLossName, TrimModeName, TrimSolverName, TrimTable, TwistInput,
    WakeChoiceInput, WakeName,
};
pub use run::{Case, Dimensions, TrimMode};

use crate::error::InputError;
use crate::models::TableError;
use thiserror::Error;

/// Why a case could not be read.
#[derive(Debug, Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("cannot read case file {path}: {source}")]
    Io {
        /// The path given.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key or a wrong type (the
    /// message names the line and column).
    #[error("{0}")]
    Parse(String),
    /// A value is out of range.
    #[error("invalid case: {0}")]
    Invalid(#[from] InputError),
    /// A polar file is malformed.
    #[error("polar file {path}: {error}")]
    Polar {
        /// The file.
        path: String,
        /// What is wrong with it.
        error: TableError,
    },
    /// No built-in case of that name.
    #[error("no built-in case named `{0}` (try `coax-bemt cases`)")]
    UnknownBuiltin(String),
}

/// Reads and builds a case file from disk.
pub fn load(path: &std::path::Path) -> Result<Case, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
        path: path.display().to_string(),
        source,
    })?;
    CaseFile::from_toml(&text)?.build_in(path.parent())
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
