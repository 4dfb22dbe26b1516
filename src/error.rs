//! Typed errors of the library.

use crate::traits::StopReason;
use thiserror::Error;

/// An invalid input: names the field and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field}: {problem}")]
pub struct InputError {
    /// Dotted path of the offending field, e.g. `upper.root_cutout`.
    pub field: String,
    /// What is wrong, with the allowed range.
    pub problem: String,
}

impl InputError {
    /// A new input error for `field`.
    pub fn new(field: impl Into<String>, problem: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            problem: problem.into(),
        }
    }

    /// Prefixes the field path, e.g. `root_cutout` → `upper.root_cutout`.
    pub fn within(mut self, parent: &str) -> Self {
        self.field = format!("{parent}.{}", self.field);
        self
    }
}

/// Why a solve failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// An input was rejected before solving.
    #[error("invalid input: {0}")]
    Input(#[from] InputError),
    /// The rotor-to-rotor coupling iteration (contract §8) did not settle.
    #[error(
        "coupling iteration did not converge after {sweeps} sweeps \
         (last change: |ΔC_T| = {delta_ct:.3e}, |ΔC_P| = {delta_cp:.3e}; tolerances {ct_tolerance:.1e}, {cp_tolerance:.1e})"
    )]
    CouplingNotConverged {
        /// Sweeps done.
        sweeps: usize,
        /// Largest |ΔC_T| of the two rotors over the last sweep.
        delta_ct: f64,
        /// Largest |ΔC_P| of the two rotors over the last sweep.
        delta_cp: f64,
        /// The C_T tolerance in force.
        ct_tolerance: f64,
        /// The C_P tolerance in force.
        cp_tolerance: f64,
    },
    /// A quantity became infinite or NaN during the solve.
    #[error("the solution became non-finite ({what}) after {sweeps} coupling sweeps")]
    NonFinite {
        /// What went non-finite.
        what: String,
        /// Sweeps done when it happened.
        sweeps: usize,
    },
    /// Both solves failed: the nested solve (coupling iteration and trim)
    /// and the monolithic Newton solve, whichever ran first.
    #[error("both solves failed: nested: {nested}; monolithic Newton: {newton}")]
    FallbackFailed {
        /// Why the nested solve (coupling iteration and trim) failed.
        nested: Box<SolveError>,
        /// Why the Newton solve failed.
        newton: Box<SolveError>,
    },
    /// A trim (isolated or coaxial) did not reach its tolerance.
    #[error(
        "{problem} trim did not converge: stopped by {reason:?} after {iterations} iterations \
         ({evaluations} evaluations) with residual norm {residual_norm:.3e} (tolerance {tolerance:.1e})"
    )]
    TrimNotConverged {
        /// Which trim: "isolated rotor" or "coaxial".
        problem: &'static str,
        /// Why the solver stopped.
        reason: StopReason,
        /// Iterations done.
        iterations: usize,
        /// Residual evaluations done.
        evaluations: usize,
        /// The last residual norm.
        residual_norm: f64,
        /// The tolerance.
        tolerance: f64,
    },
}
