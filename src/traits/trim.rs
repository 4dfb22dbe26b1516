//! Trim solvers: root finders for a small residual vector. A trim solver
//! knows nothing of aerodynamics; the rotor models supply a [`Residual`].

use super::Real;
use serde::{Deserialize, Serialize};

/// Why a residual evaluation could not produce a value (e.g. the coupling
/// iteration did not settle at these collectives).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResidualFailure {
    /// Human-readable reason.
    pub reason: String,
}

/// A square nonlinear system F(x) = 0.
pub trait Residual<T: Real> {
    /// Number of unknowns (and of equations).
    fn dim(&self) -> usize;
    /// Evaluates F at `x` into `f`. A failure is a point where F does not
    /// exist; solvers treat it like a very large residual and step back.
    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure>;
    /// The size of ‖F‖₂ that is only rounding and inner-iteration noise;
    /// solvers do not ask for less. Default 0.
    fn noise_floor(&self) -> T {
        T::zero()
    }
    /// Evaluates F into `f` and its Jacobian ∂F_i/∂x_j into `jacobian`
    /// (row-major, `jacobian[i * dim + j]`) and returns `Ok(true)`. The
    /// default returns `Ok(false)` without writing: the problem has no
    /// Jacobian of its own, and Jacobian-based solvers difference F.
    fn evaluate_with_jacobian(
        &mut self,
        _x: &[T],
        _f: &mut [T],
        _jacobian: &mut [T],
    ) -> Result<bool, ResidualFailure> {
        Ok(false)
    }
    /// Evaluates F into `f` and the Newton step −J⁻¹F into `step` by the
    /// problem's own linear algebra (a structured Jacobian solved in O(n),
    /// say) and returns `Ok(true)`. The step is wanted only where
    /// ‖F‖₂ ≥ `needed_above` (the solver stops below it): there a problem
    /// may leave `step` unwritten and still return `Ok(true)`; pass zero to
    /// always get it. The default returns `Ok(false)` without writing;
    /// Newton then uses [`Residual::evaluate_with_jacobian`].
    fn evaluate_with_step(
        &mut self,
        _x: &[T],
        _f: &mut [T],
        _step: &mut [T],
        _needed_above: T,
    ) -> Result<bool, ResidualFailure> {
        Ok(false)
    }
}

/// Why a trim solver stopped.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// ‖F‖₂ fell below the tolerance.
    Converged,
    /// The iteration cap was reached first.
    IterationCap,
    /// No step reduced ‖F‖, even after a fresh Jacobian.
    NoProgress,
    /// The Jacobian was singular (or not finite).
    SingularJacobian,
    /// The residual could not be evaluated at the starting point.
    StartFailed(String),
}

/// What a trim solver returns: always, whether or not it converged.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimOutcome<T> {
    /// The last accepted unknowns.
    pub x: Vec<T>,
    /// The residual at `x`.
    pub residual: Vec<T>,
    /// ‖F(x)‖₂.
    pub residual_norm: T,
    /// Accepted iterations.
    pub iterations: usize,
    /// Residual evaluations, finite-difference ones included.
    pub evaluations: usize,
    /// ‖F‖₂ at the start and after each accepted iteration.
    pub history: Vec<T>,
    /// Why the solver stopped.
    pub stop: StopReason,
}

/// A solver for a [`Residual`].
pub trait TrimSolver<T: Real> {
    /// The ‖F‖₂ below which the solver reports convergence (raised to the
    /// residual's [`Residual::noise_floor`] where that is larger).
    fn tolerance(&self) -> T;
    /// Solves `problem` from `x0`. Always terminates.
    fn solve<R: Residual<T>>(&self, problem: &mut R, x0: &[T]) -> TrimOutcome<T>;
}
