//! Where a solve starts: the cold collectives and inflows from isolated
//! rotors, the 2N_b-blade reference rotor's start for rotors alike, a warm
//! start from the previous sweep point, and its extrapolation along a sweep.

use super::results::ReferenceRotors;
use super::settings::SolverSettings;
use crate::error::SolveError;
use crate::inflow::CoaxialState;
use crate::models::CoaxialRotor;
use crate::traits::{CoaxialCoupling, Polar, Real, Residual, TipLoss, TrimSolver, WakeContraction};

/// Where a coaxial trim starts.
#[derive(Debug, Clone)]
pub(super) enum TrimStart<'s, T> {
    /// From the isolated rotors trimmed to C_T,req/2 (contract §9).
    Cold,
    /// From a previous point: collectives and coupling state.
    Warm([T; 2], &'s CoaxialState<T>),
}

/// A first guess of the collective for thrust C_T: uniform inflow
/// λ = λ_c/2 + √(λ_c²/4 + C_T/2) and C_T = (σa/2)(θ/3 − λ/2) (blade-element
/// theory over the full span), with a = 2π when the polar is not linear.
pub fn collective_guess<T: Real, P: Polar<T>>(polar: &P, solidity: T, ct: T, climb: T) -> T {
    let a = polar
        .linear_lift()
        .map(|l| l.slope)
        .unwrap_or(T::constant(2.0) * T::PI());
    let half = T::constant(0.5);
    let lambda = half * climb + (climb * climb / T::constant(4.0) + half * ct.max(T::zero())).sqrt();
    let theta = T::constant(6.0) * ct / (solidity * a) + T::constant(1.5) * lambda;
    theta.min(T::constant(0.6)).max(-T::constant(0.6))
}

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// A cold start for the monolithic solve: each rotor's isolated
    /// inflow at its collective (contract §5), then the collectives. `known` is
    /// the upper rotor's isolated inflow at `collectives[0]` when the caller
    /// has it (the reference rotor at C_T,req/2).
    pub(super) fn isolated_start<S, R>(
        &self,
        collectives: [T; 2],
        climb: T,
        settings: &SolverSettings<T, S>,
        problem: &R,
        known: Option<&[T]>,
    ) -> Result<Vec<T>, SolveError>
    where
        R: Residual<T>,
    {
        let mut x = match known.filter(|v| v.len() == self.upper.grid().len()) {
            Some(inflow) => inflow.to_vec(),
            None => {
                self.upper
                    .solve_isolated(collectives[0], climb, settings)?
                    .sections
                    .inflow
            }
        };
        if self.rotors_alike() && collectives[0] == collectives[1] {
            x.extend_from_within(..);
        } else {
            let lower = self.lower.solve_isolated(collectives[1], climb, settings)?;
            x.extend_from_slice(&lower.sections.inflow);
        }
        if problem.dim() == x.len() + 2 {
            x.extend_from_slice(&collectives);
        }
        Ok(x)
    }

    /// The monolithic solve's cold start when both rotors have the same
    /// geometry: each rotor at the inflow and collective of the 2N_b-blade
    /// reference rotor trimmed to the total thrust C_T,req. It is nearer the
    /// coaxial solution than the N_b-blade rotor at C_T,req/2 (whose inflow
    /// is well below the lower rotor's in the upper wake): on the built-in
    /// case Newton takes 4 iterations from it at C_T,req 0.004 and 0.014,
    /// Z/d 0.05, 0.25 and 1, against 4-5 from the half-thrust rotor.
    /// `None` otherwise (then [`Self::isolated_start`]).
    pub(super) fn doubled_start(&self, reference: &ReferenceRotors<T>) -> Option<Vec<T>> {
        let inflow = &reference.inflow_double_blades;
        if !self.rotors_alike() || inflow.len() != self.upper.grid().len() {
            return None;
        }
        let theta = reference.collective_double_blades_deg.to_radians();
        let mut x = Vec::with_capacity(2 * inflow.len() + 2);
        x.extend_from_slice(inflow);
        x.extend_from_slice(inflow);
        x.extend_from_slice(&[theta, theta]);
        Some(x)
    }

    /// The collectives a cold trim starts from: the reference rotor at
    /// C_T,req/2 for the upper rotor, and for the lower rotor too when it
    /// has the same geometry (else its own isolated trim).
    pub(super) fn cold_collectives<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        reference: &ReferenceRotors<T>,
        settings: &SolverSettings<T, S>,
    ) -> Result<[T; 2], SolveError> {
        let tu = reference.collective_half_thrust_deg.to_radians();
        let tl = if self.rotors_alike() {
            tu
        } else {
            let half = T::constant(0.5) * ct_required;
            self.lower
                .trim_isolated(half, climb, settings)?
                .performance
                .collective_deg
                .to_radians()
        };
        Ok([tu, tl])
    }
}

/// Points a sweep's Newton start extrapolates from.
pub(super) const PREDICTOR_POINTS: usize = 3;

/// A solved sweep point: Z/d, collectives, coupling state.
pub(super) type SolvedPoint<T> = (T, [T; 2], CoaxialState<T>);

/// A sweep point's start from the points solved before it (oldest first):
/// the collectives and both rotors' inflows extrapolated in Z/d by the
/// Lagrange polynomial through them (quadratic through three points,
/// linear through two; the other state fields are the last point's).
/// `None` with fewer than two points, or unless the points and the new
/// one run one way, the new one at most twice the last spacing on.
pub(super) fn predict_start<T: Real>(
    solved: &[(T, [T; 2], CoaxialState<T>)],
    z: T,
) -> Option<([T; 2], CoaxialState<T>)> {
    let n = solved.len();
    if n < 2 {
        return None;
    }
    let nodes: Vec<T> = solved.iter().map(|p| p.0).collect();
    let last_step = nodes[n - 1] - nodes[n - 2];
    let ahead = (z - nodes[n - 1]) / last_step;
    if !(ahead > T::zero() && ahead <= T::constant(2.0)) {
        return None;
    }
    if nodes.windows(2).any(|w| !((w[1] - w[0]) * last_step > T::zero())) {
        return None;
    }
    let weights: Vec<T> = (0..n)
        .map(|k| {
            (0..n)
                .filter(|&m| m != k)
                .fold(T::one(), |a, m| a * (z - nodes[m]) / (nodes[k] - nodes[m]))
        })
        .collect();
    let combine = |get: &dyn Fn(&SolvedPoint<T>) -> T| {
        solved
            .iter()
            .zip(&weights)
            .fold(T::zero(), |a, (p, w)| a + *w * get(p))
    };
    let collectives = [combine(&|p| p.1[0]), combine(&|p| p.1[1])];
    let mut state = solved[n - 1].2.clone();
    for (i, v) in state.upper.inflow.iter_mut().enumerate() {
        *v = combine(&|p| p.2.upper.inflow[i]);
    }
    for (i, v) in state.lower.inflow.iter_mut().enumerate() {
        *v = combine(&|p| p.2.lower.inflow[i]);
    }
    Some((collectives, state))
}
