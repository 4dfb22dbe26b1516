//! Exact sensitivities of a trimmed point (feature `derivatives`), by the
//! implicit function theorem on the monolithic system.
//!
//! A trimmed point is a root x* of the monolithic residual R(x, p) = 0
//! (every station inflow of both rotors and the two collectives;
//! [`crate::formulation::monolithic`]). Along a parameter p,
//!
//! ```text
//! dx*/dp = −(∂R/∂x)⁻¹ ∂R/∂p,      dY/dp = ∂Y/∂p + ∂Y/∂x · dx*/dp
//! ```
//!
//! for every output Y. ∂R/∂x is the Jacobian the Newton solve factors (its
//! structured factors, formed once for all parameters); ∂R/∂p is the
//! residual evaluated at x* in dual numbers with p seeded (one evaluation,
//! every parameter in its own lane). Every output is a function of each
//! rotor's C_T, C_P,i and C_P,0, K_u and the collectives: dY/dp is that
//! function in dual numbers of the sums, each sum's ∂/∂p from the same
//! evaluation and its ∂/∂x · dx*/dp from its f64 slopes
//! (`inflow::sum_slopes`). The loss factors
//! (eqs. 26-27) need the isolated reference rotors: they are differentiated
//! the same way on their own bordered system.
//!
//! The model in dual numbers is the case's own (`sensitivity::models`): every
//! coupling, wake, tip-loss and polar model the Newton solve runs is
//! covered, a coupling model added later through its station partials.
//! Where the residual is not differentiable at the point (a station's
//! momentum root at its limit, a lower station on the upper wake's edge),
//! [`Sensitivities::non_differentiable`] says so; the numbers are then
//! one-sided.

pub mod batch;
mod lanes;
mod models;
mod parameters;
mod pass;
#[cfg(test)]
mod tests;

pub use parameters::{DesignPoint, Geometry, Parameter, Which};

use crate::case::{Case, CaseFile, TrimMode};
use crate::case::{CaseCoaxial, CouplingChoice, PolarChoice, TipLossChoice, WakeChoice};
use crate::error::{InputError, SolveError};
use crate::formulation::TrimTarget;
use crate::formulation::isolated::IsolatedSystem;
use crate::formulation::monolithic::MonolithicResidual;
use crate::formulation::nested::CouplingReport;
use crate::inflow::{CoaxialState, RotorInflow, SumSlopes, sum_slopes};
use crate::solve::{CoaxialSolution, CoaxialTrim, LossFactors, ReferenceRotors};
use crate::traits::{Real, Residual, ResidualFailure, TrimSolver};
use crate::trim::Newton;
use lanes::{D, Lanes, WIDTH};
use models::{DualPair, LaneOf, doubled_upper, dual_pair, reference_upper, seed};
use pass::{References, lanes_pass};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The outputs differentiated: every scalar of the trim JSON that depends
/// on the parameters. `ct` and `cp` are the pair's totals; `upper.*` and
/// `lower.*` each rotor's.
pub const OUTPUTS: [&str; 25] = [
    "theta_upper_deg",
    "theta_lower_deg",
    "ku",
    "kl",
    "thrust_ratio",
    "ct",
    "cp",
    "fm_coax_eq23",
    "fm_coax_eq24",
    "kappa_sep",
    "kappa_int",
    "kappa_upper",
    "kappa_lower",
    "induced_power_ratio_upper",
    "induced_power_ratio_lower",
    "upper.ct",
    "upper.cp",
    "upper.cp_induced",
    "upper.cp_profile",
    "upper.fm",
    "lower.ct",
    "lower.cp",
    "lower.cp_induced",
    "lower.cp_profile",
    "lower.fm",
];

/// The outputs of [`OUTPUTS`] of a solution and its loss factors, in any
/// number type (`None` where the output is undefined).
fn outputs<T: Real>(sol: &CoaxialSolution<T>, losses: &LossFactors<T>) -> [Option<T>; 25] {
    let (u, l) = (&sol.upper, &sol.lower);
    [
        Some(u.collective_deg),
        Some(l.collective_deg),
        Some(sol.ku),
        Some(sol.kl),
        sol.thrust_ratio,
        Some(u.ct + l.ct),
        Some(u.cp + l.cp),
        sol.fm_coax_eq23,
        sol.fm_coax_eq24,
        losses.kappa_sep,
        losses.kappa_int,
        losses.kappa_upper,
        losses.kappa_lower,
        losses.induced_power_ratio_upper,
        losses.induced_power_ratio_lower,
        Some(u.ct),
        Some(u.cp),
        Some(u.cp_induced),
        Some(u.cp_profile),
        u.fm,
        Some(l.ct),
        Some(l.cp),
        Some(l.cp_induced),
        Some(l.cp_profile),
        l.fm,
    ]
}

/// The values of [`OUTPUTS`] at a trimmed point (NaN where undefined), in
/// the order of the rows of [`Sensitivities`].
pub fn output_values(trim: &CoaxialTrim<f64>) -> Vec<f64> {
    outputs(&trim.solution, &trim.losses)
        .iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect()
}

/// d(output)/d(parameter) for each output (rows, in [`OUTPUTS`] order) and
/// parameter (columns), at one trimmed point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensitivities {
    /// Parameters, in column order.
    pub parameters: Vec<Parameter>,
    /// `rows[o][k]` = d output o / d parameter k (NaN where output o is
    /// undefined, e.g. an FM at C_P ≤ 0).
    pub rows: Vec<Vec<f64>>,
    /// Why the point is not differentiable (empty when it is): the numbers
    /// are then one-sided derivatives, on the branch the point is on.
    pub non_differentiable: Vec<String>,
}

impl Sensitivities {
    /// As nested maps, output → parameter → derivative (the JSON form;
    /// undefined outputs left out).
    pub fn by_name(&self) -> BTreeMap<String, BTreeMap<String, f64>> {
        OUTPUTS
            .iter()
            .zip(&self.rows)
            .filter(|(_, row)| row.iter().all(|v| v.is_finite()))
            .map(|(o, row)| {
                (
                    o.to_string(),
                    self.parameters
                        .iter()
                        .zip(row)
                        .map(|(p, v)| (p.name(), *v))
                        .collect(),
                )
            })
            .collect()
    }

    /// d `output` / d `parameter`.
    pub fn get(&self, output: &str, parameter: Parameter) -> Option<f64> {
        let o = OUTPUTS.iter().position(|n| *n == output)?;
        let k = self.parameters.iter().position(|p| *p == parameter)?;
        self.rows.get(o)?.get(k).copied().filter(|v| v.is_finite())
    }
}

/// A stations'-residual failure at the trimmed point, as a solve error.
fn failure(e: ResidualFailure) -> SolveError {
    SolveError::NonFinite {
        what: e.reason,
        sweeps: 0,
    }
}

/// How far from a kink (relative, see [`MonolithicResidual::kinks`]) a
/// point counts as not differentiable.
const KINK_TOLERANCE: f64 = 1e-9;

/// Sensitivities of the case's point at `ct` and `z_over_d` (trimmed in the
/// case's trim mode) with respect to `parameters` ([`Parameter::applicable`]
/// lists those that apply).
pub fn trimmed_point(
    file: &CaseFile,
    ct: f64,
    z_over_d: f64,
    parameters: &[Parameter],
) -> Result<Sensitivities, SolveError> {
    let case = file.build().map_err(|e| InputError::new("case", e.to_string()))?;
    let trim = case.point(ct, z_over_d)?;
    of_trim(&case, &trim, parameters)
}

/// Newton from `x` on `problem` to its rounding floor (a few steps at most
/// from a converged trim); an error unless it gets below 1e-10.
fn polished<R: Residual<f64>>(
    problem: &mut R,
    x: &[f64],
    newton: &Newton<f64>,
) -> Result<Vec<f64>, SolveError> {
    // One or two steps from a trim converged to 1e-11; a step is taken
    // only above 1e-13 (the rounding floor of ‖R‖ is about 6e-14 at 100
    // unknowns, where Newton would stall and backtrack).
    let tight = Newton {
        tolerance: 1e-13,
        max_iterations: 3,
        max_backtracks: 4,
        ..*newton
    };
    let out = tight.solve(problem, x);
    if out.residual_norm <= 1e-10 {
        Ok(out.x)
    } else {
        Err(SolveError::NonFinite {
            what: format!(
                "the trimmed point is not a root of the monolithic system (‖R‖ = {:e})",
                out.residual_norm
            ),
            sweeps: 0,
        })
    }
}

/// x + Σ_k ε_k dx_k (lane k of each entry from `dx[k]`).
fn dual_vector(x: &[f64], dx: &[Vec<f64>]) -> Vec<D> {
    x.iter()
        .enumerate()
        .map(|(i, v)| {
            let mut d = D::from_re(*v);
            for (e, t) in d.eps.iter_mut().zip(dx) {
                *e = t[i];
            }
            d
        })
        .collect()
}

/// ∂R/∂p of `problem` at `x` for each of the first `lanes` lanes.
fn residual_tangents<const N: usize, R: Residual<Lanes<N>>>(
    problem: &mut R,
    x: &[f64],
    lanes: usize,
) -> Result<Vec<Vec<f64>>, SolveError> {
    let mut f = vec![Lanes::from_re(0.0); x.len()];
    let x: Vec<Lanes<N>> = x.iter().map(|v| Lanes::from_re(*v)).collect();
    problem.evaluate(&x, &mut f).map_err(failure)?;
    Ok((0..lanes).map(|k| f.iter().map(|v| v.eps[k]).collect()).collect())
}

/// One isolated reference rotor of the loss factors: its f64 system's
/// root and, per lane, dx/dp (zero for parameters that do not move it).
struct Reference {
    x: Vec<f64>,
    tangents: Vec<Vec<f64>>,
    /// The slopes of its sums at `x` (f64).
    slopes: SumSlopes<f64>,
}

/// A sum `sum` (C_T, C_P,i or C_P,0 of one rotor, in dual numbers at x*
/// with the parameters seeded: ∂/∂p) carried along the tangents: lane k
/// gains Σ_i ∂sum/∂λ_i dλ_i/dp_k + ∂sum/∂θ dθ/dp_k, from its slopes
/// `by_inflow` (λ_i the entries from `first` on) and `by_theta` (θ the
/// entry `theta` of each tangent).
fn carried_one(
    sum: D,
    by_inflow: &[f64],
    by_theta: f64,
    tangents: &[Vec<f64>],
    first: usize,
    theta: usize,
) -> D {
    let mut out = sum;
    for (e, t) in out.eps.iter_mut().zip(tangents) {
        let along = by_inflow
            .iter()
            .zip(&t[first..])
            .fold(0.0, |a, (d, dx)| a + d * dx);
        *e += along + by_theta * t[theta];
    }
    out
}

/// [`carried_one`] for each of a rotor's three sums (C_T, C_P,i, C_P,0).
fn carried(
    sums: [D; 3],
    slopes: &SumSlopes<f64>,
    tangents: &[Vec<f64>],
    first: usize,
    theta: usize,
) -> [D; 3] {
    let by_inflow = [&slopes.ct, &slopes.cp_induced, &slopes.cp_profile];
    std::array::from_fn(|s| carried_one(sums[s], by_inflow[s], slopes.theta[s], tangents, first, theta))
}

/// A rotor's stations as the outputs need them: its sums only.
fn sums_inflow([ct, cp_induced, cp_profile]: [D; 3]) -> RotorInflow<D> {
    RotorInflow {
        inflow: Vec::new(),
        tip_loss: Vec::new(),
        loading: Vec::new(),
        alpha: Vec::new(),
        has_root: Vec::new(),
        ct,
        cp_induced,
        cp_profile,
        stations_without_root: 0,
        stations_unconverged: 0,
    }
}

/// The operating point in dual numbers, each of C_T,req, Z/d, λ_c seeded
/// in its lane.
fn dual_point(lane: LaneOf, ct: f64, z: f64, climb: f64) -> (D, D, D) {
    (
        seed(ct, lane(Parameter::CtRequired)),
        seed(z, lane(Parameter::ZOverD)),
        seed(climb, lane(Parameter::ClimbRatio)),
    )
}

fn dual_target(t: TrimTarget<f64>) -> TrimTarget<D> {
    match t {
        TrimTarget::TorqueBalance => TrimTarget::TorqueBalance,
        TrimTarget::ThrustRatio(r) => TrimTarget::ThrustRatio(D::from_re(r)),
    }
}

/// The reference rotors (N_b blades at C_T,req/2, 2N_b at C_T,req) of a
/// trimmed point as roots of their own systems, polished by Newton.
/// `doubled` is the upper rotor with twice its blades.
fn reference_roots<'a>(
    (pair, doubled): (
        &'a CaseCoaxial,
        &'a crate::models::RotorModel<f64, PolarChoice, TipLossChoice>,
    ),
    trim: &CoaxialTrim<f64>,
    newton: &Newton<f64>,
) -> Result<References<'a>, SolveError> {
    let (ct, climb) = (trim.ct_required, trim.solution.climb_ratio);
    let reference_start = |inflow: &[f64], collective_deg: f64| {
        let mut v = inflow.to_vec();
        v.push(collective_deg.to_radians());
        v
    };
    let mut half_system = IsolatedSystem::new(&pair.upper, 0.5 * ct, climb);
    let mut double_system = IsolatedSystem::new(doubled, ct, climb);
    let r = &trim.reference;
    let reference = |system: &mut IsolatedSystem<'_, f64, PolarChoice, TipLossChoice>,
                     rotor,
                     inflow: &[f64],
                     collective_deg: f64| {
        let x = polished(system, &reference_start(inflow, collective_deg), newton)?;
        let n = x.len() - 1;
        let slopes = sum_slopes(rotor, &x[..n], x[n]);
        Ok::<Reference, SolveError>(Reference {
            x,
            tangents: Vec::new(),
            slopes,
        })
    };
    let half = reference(
        &mut half_system,
        &pair.upper,
        &r.inflow_half_thrust,
        r.collective_half_thrust_deg,
    )?;
    let double = reference(
        &mut double_system,
        doubled,
        &r.inflow_double_blades,
        r.collective_double_blades_deg,
    )?;

    Ok((half, double, half_system, double_system))
}

/// The sensitivities of an already trimmed point `trim` of `case` (from
/// [`Case::point`] or a sweep) with respect to `parameters`.
pub fn of_trim(
    case: &Case,
    trim: &CoaxialTrim<f64>,
    parameters: &[Parameter],
) -> Result<Sensitivities, SolveError> {
    for p in parameters {
        if let Some(why) = p.not_applicable(case) {
            return Err(InputError::new(p.name(), why).into());
        }
    }
    let TrimMode::Trim(target) = case.trim else {
        return Err(InputError::new(
            "trim.mode",
            "sensitivities need a trimmed point (torque balance or a thrust ratio), not prescribed collectives",
        )
        .into());
    };
    let pair = &case.coaxial;
    let sol = &trim.solution;
    let (ct, z, climb) = (trim.ct_required, sol.z_over_d, sol.climb_ratio);
    let newton = &case.settings.newton;

    // The trimmed point as a root of the monolithic system.
    let mut x0 = sol.upper_sections.inflow.clone();
    x0.extend_from_slice(&sol.lower_sections.inflow);
    x0.extend([
        sol.upper.collective_deg.to_radians(),
        sol.lower.collective_deg.to_radians(),
    ]);
    let mut problem = MonolithicResidual::trimmed(pair, target, ct, z, climb);
    let x = polished(&mut problem, &x0, newton)?;
    let (nu, m) = (pair.upper.grid().len(), x.len());
    let slopes = [
        sum_slopes(&pair.upper, &x[..nu], x[m - 2]),
        sum_slopes(&pair.lower, &x[nu..m - 2], x[m - 1]),
    ];

    let doubled = pair.upper.with_blades(2 * pair.upper.geometry().blades())?;
    let mut references = reference_roots((pair, &doubled), trim, newton)?;

    // The parameters in passes of at most WIDTH, each parameter one lane.
    let target_d = dual_target(target);
    let mut non_differentiable = Vec::new();
    let mut rows = vec![vec![0.0; parameters.len()]; OUTPUTS.len()];
    for (pass, chunk) in parameters.chunks(WIDTH).enumerate() {
        let columns = lanes_pass(
            pair,
            trim,
            (&mut problem, &x, &slopes),
            &mut references,
            target_d,
            chunk,
            &mut non_differentiable,
        )?;
        for (row, column) in rows.iter_mut().zip(columns) {
            row[pass * WIDTH..pass * WIDTH + chunk.len()].copy_from_slice(&column[..chunk.len()]);
        }
    }
    let mut kinks = problem.kinks(KINK_TOLERANCE);
    kinks.extend(non_differentiable);
    Ok(Sensitivities {
        parameters: parameters.to_vec(),
        rows,
        non_differentiable: kinks,
    })
}

/// The reference rotors in dual numbers: their induced powers as given
/// (`moved`), or the trim's constants.
fn dual_reference(trim: &CoaxialTrim<f64>, moved: Option<(D, D)>) -> Result<ReferenceRotors<D>, SolveError> {
    let r = &trim.reference;
    let d = D::from_re;
    let (cp_half, cp_double) = moved.unwrap_or((d(r.cp_induced_half_thrust), d(r.cp_induced_double_blades)));
    Ok(ReferenceRotors {
        cp_induced_double_blades: cp_double,
        cp_induced_half_thrust: cp_half,
        fm_half_thrust: r.fm_half_thrust.map(d),
        collective_half_thrust_deg: d(r.collective_half_thrust_deg),
        inflow_half_thrust: Vec::new(),
        collective_double_blades_deg: d(r.collective_double_blades_deg),
        inflow_double_blades: Vec::new(),
    })
}
