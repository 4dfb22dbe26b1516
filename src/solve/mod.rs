//! The drivers: what a user asks of a rotor or a pair, each built on the
//! formulations ([`crate::formulation`]). The isolated rotor at a
//! collective or trimmed to a thrust; a coaxial point at collectives or
//! trimmed (trim step 1, eq. 22); sweeps over separation; the fallback policy between
//! the monolithic Newton solve and the paper's nested solve, written once
//! ([`CoaxialMethod`]); cold and warm starts; the reference rotors and the
//! loss factors (eqs. 25-27); settings and results.

mod fallback;
mod isolated;
mod point;
mod reference;
pub mod results;
pub mod settings;
mod speed_trim;
mod starts;
mod sweep;

pub use reference::{TrimReferences, induced_power_ratio, interference_factor};
pub use results::{
    CoaxialSolution, CoaxialTrim, IsolatedSolution, LossFactors, ReferenceRotors, RotorPerformance, Sections,
    SolvedBy, Sweep, SweepFailure, TrimReport, coaxial_figure_of_merit_eq23, coaxial_figure_of_merit_eq24,
    figure_of_merit, finite_value, positive_ratio,
};
pub use settings::{CoaxialMethod, SolverSettings};
pub use speed_trim::{SPEED_TRIM_TOLERANCE, SpeedTarget, SpeedTrimReport, trim_by_speeds};
pub use starts::collective_guess;

use crate::error::SolveError;
use crate::traits::{Real, StopReason, TrimOutcome};

/// The outcome of a trim solver when it converged; otherwise the error that
/// says which `problem` stopped, why, and against what `tolerance`.
pub(crate) fn converged<T: Real>(
    problem: &'static str,
    out: TrimOutcome<T>,
    tolerance: T,
) -> Result<TrimOutcome<T>, SolveError> {
    if out.stop == StopReason::Converged {
        return Ok(out);
    }
    Err(SolveError::TrimNotConverged {
        problem,
        reason: out.stop,
        iterations: out.iterations,
        evaluations: out.evaluations,
        residual_norm: out.residual_norm.to_f64(),
        tolerance: tolerance.to_f64(),
    })
}
