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

    // The reference rotors (N_b blades at C_T,req/2, 2N_b at C_T,req).
    let doubled = pair.upper.with_blades(2 * pair.upper.geometry().blades())?;
    let reference_start = |inflow: &[f64], collective_deg: f64| {
        let mut v = inflow.to_vec();
        v.push(collective_deg.to_radians());
        v
    };
    let mut half_system = IsolatedSystem::new(&pair.upper, 0.5 * ct, climb);
    let mut double_system = IsolatedSystem::new(&doubled, ct, climb);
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
        &doubled,
        &r.inflow_double_blades,
        r.collective_double_blades_deg,
    )?;

    // The parameters in passes of at most WIDTH, each parameter one lane.
    let target_d = dual_target(target);
    let mut non_differentiable = Vec::new();
    let mut rows = vec![vec![0.0; parameters.len()]; OUTPUTS.len()];
    let mut references = (half, double, half_system, double_system);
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

/// The case's monolithic system in f64.
type CaseMonolithic<'a> = MonolithicResidual<'a, f64, PolarChoice, TipLossChoice, WakeChoice, CouplingChoice>;

/// The lanes of the reference rotors' own dual passes: the parameters that
/// can move them ([`Parameter::moves_reference`]: C_T,req, λ_c, the upper
/// rotor's four geometry parameters and the four polar coefficients), so
/// that those passes do not carry the lanes of the others, which are zero
/// there.
const REFERENCE_WIDTH: usize = 10;

/// The isolated reference rotors: their roots and f64 systems.
type References<'a> = (
    Reference,
    Reference,
    IsolatedSystem<'a, f64, PolarChoice, TipLossChoice>,
    IsolatedSystem<'a, f64, PolarChoice, TipLossChoice>,
);

/// One pass of at most [`WIDTH`] parameters `chunk`, each in its own lane:
/// ∂R/∂p by one dual evaluation of the residual at x*, dx*/dp by the
/// factored Jacobian, and dY/dp from the rotors' sums carried along the
/// tangents (a dual evaluation at x* + Σ ε_k dx*/dp_k only for the kink
/// check, where a sample lies near a station). Returns, for each output,
/// the derivative a lane.
#[allow(clippy::too_many_arguments)]
fn lanes_pass(
    pair: &CaseCoaxial,
    trim: &CoaxialTrim<f64>,
    (problem, x, slopes): (&mut CaseMonolithic<'_>, &[f64], &[SumSlopes<f64>; 2]),
    (half, double, half_system, double_system): &mut References<'_>,
    target_d: TrimTarget<D>,
    chunk: &[Parameter],
    non_differentiable: &mut Vec<String>,
) -> Result<Vec<[f64; WIDTH]>, SolveError> {
    let sol = &trim.solution;
    let (ct, z, climb) = (trim.ct_required, sol.z_over_d, sol.climb_ratio);
    let lane_of = |q: Parameter| chunk.iter().position(|p| *p == q);
    let lane: LaneOf = &lane_of;
    let n = chunk.len();
    let pd = dual_pair(pair, lane)?;
    let (ct_d, z_d, climb_d) = dual_point(lane, ct, z, climb);

    // ∂R/∂p: one dual residual for every lane.
    let mut r = MonolithicResidual::trimmed(&pd, target_d, ct_d, z_d, climb_d).values_only();
    let mut tangents = residual_tangents(&mut r, x, n)?;
    // The reference rotors, where a parameter of the pass moves them, in
    // lanes of their own: one a distinct parameter that moves them.
    let moving: Vec<bool> = chunk.iter().map(|p| p.moves_reference()).collect();
    let any_moving = moving.iter().any(|m| *m);
    let mut movers: Vec<Parameter> = Vec::new();
    for p in chunk.iter().filter(|p| p.moves_reference()) {
        if !movers.contains(p) {
            movers.push(*p);
        }
    }
    if movers.len() > REFERENCE_WIDTH {
        return Err(InputError::new(
            "sensitivities",
            format!(
                "{} parameters move the reference rotors, more than their {REFERENCE_WIDTH} lanes",
                movers.len()
            ),
        )
        .into());
    }
    let mover_of = |q: Parameter| movers.iter().position(|p| *p == q);
    let mover: LaneOf = &mover_of;
    // Lane k of the pass from the reference lanes (zero where p_k does not
    // move them).
    let widen_tangents = |narrow: Vec<Vec<f64>>, len: usize| {
        chunk
            .iter()
            .zip(&moving)
            .map(|(p, m)| match mover_of(*p) {
                Some(j) if *m => narrow[j].clone(),
                _ => vec![0.0; len],
            })
            .collect::<Vec<Vec<f64>>>()
    };
    let widen = |v: Lanes<REFERENCE_WIDTH>| {
        let mut d = D::from_re(v.re);
        for (e, p) in d.eps.iter_mut().zip(chunk) {
            if let Some(j) = mover_of(*p) {
                *e = v.eps[j];
            }
        }
        d
    };
    let mut reference_sums = None;
    if any_moving {
        let upper_r = reference_upper::<REFERENCE_WIDTH>(pair, mover)?;
        let doubled_r = doubled_upper(&upper_r)?;
        let (ct_r, climb_r) = (
            seed::<REFERENCE_WIDTH>(ct, mover(Parameter::CtRequired)),
            seed::<REFERENCE_WIDTH>(climb, mover(Parameter::ClimbRatio)),
        );
        let mut half_d = IsolatedSystem::new(&upper_r, ct_r * 0.5, climb_r).values_only();
        let narrow = residual_tangents(&mut half_d, &half.x, movers.len())?;
        half.tangents = widen_tangents(narrow, half.x.len());
        let mut double_d = IsolatedSystem::new(&doubled_r, ct_r, climb_r).values_only();
        let narrow = residual_tangents(&mut double_d, &double.x, movers.len())?;
        double.tangents = widen_tangents(narrow, double.x.len());
        reference_sums = Some((half_d.sums().map(widen), double_d.sums().map(widen)));
    }
    // dx/dp = −J⁻¹ ∂R/∂p, with J factored once.
    problem.tangent_solves(x, &mut tangents).map_err(failure)?;
    let split = problem.has_split_station();
    if any_moving {
        let solve = |system: &mut IsolatedSystem<'_, f64, PolarChoice, TipLossChoice>, r: &mut Reference| {
            let mut moved: Vec<Vec<f64>> = r
                .tangents
                .iter()
                .zip(&moving)
                .filter(|(_, m)| **m)
                .map(|(t, _)| t.clone())
                .collect();
            system.tangent_solves(&r.x, &mut moved).map_err(failure)?;
            let mut solved = moved.into_iter();
            for (t, m) in r.tangents.iter_mut().zip(&moving) {
                if *m {
                    *t = solved.next().unwrap_or_default();
                }
            }
            Ok::<(), SolveError>(())
        };
        solve(half_system, half)?;
        solve(double_system, double)?;
    }

    // dY/dp = ∂Y/∂p + ∂Y/∂x dx/dp: the rotors' sums (dual at x*: ∂/∂p)
    // carried along the tangents by their f64 slopes, then the outputs in
    // dual numbers from the sums, K_u and the collectives. No second pass
    // over the stations.
    let m = x.len();
    let nu = m - 2 - pair.lower.grid().len();
    let (upper, lower) = if split {
        // The split station's outputs depend on x beyond the sums' f64
        // slopes: the sums from the dual residual at x* + Σ ε_k dx*/dp_k.
        let xk = dual_vector(x, &tangents);
        let mut f = vec![D::from_re(0.0); m];
        r.evaluate(&xk, &mut f).map_err(failure)?;
        let [u, l] = r.rotor_sums();
        (u, l)
    } else {
        let [sums_u, sums_l] = r.rotor_sums();
        (
            carried(sums_u, &slopes[0], &tangents, 0, m - 2),
            carried(sums_l, &slopes[1], &tangents, nu, m - 1),
        )
    };
    let moved_entry = |i: usize| {
        let mut d = D::from_re(x[i]);
        for (e, t) in d.eps.iter_mut().zip(&tangents) {
            *e = t[i];
        }
        d
    };
    let collectives = [moved_entry(m - 2), moved_entry(m - 1)];
    let contraction = pd
        .contraction(z_d, upper[0], collectives[0])
        .map_err(|reason| failure(ResidualFailure { reason }))?;
    // The kinks of the pair map's interpolation: the samples' weights at
    // x* are those of the ∂R/∂p pass; only where one lies near a station
    // are the outputs' lanes needed there, from a dual evaluation at
    // x* + Σ ε_k dx/dp_k.
    let tolerance = D::from_re(KINK_TOLERANCE);
    if !r.samples_near_stations(tolerance).is_empty() {
        let xk = dual_vector(x, &tangents);
        let mut f = vec![D::from_re(0.0); x.len()];
        r.evaluate(&xk, &mut f).map_err(failure)?;
        let near = r.samples_near_stations(tolerance);
        for (k, p) in chunk.iter().enumerate() {
            for (what, t) in &near {
                if t.eps[k] != 0.0 {
                    // An interpolation's kink, or an edge on an annulus bound
                    // (whose words say so).
                    let kind = if what.contains(" samples ") {
                        " (the interpolation's kink)"
                    } else {
                        ""
                    };
                    non_differentiable.push(format!("along {}: {what}{kind}", p.name()));
                }
            }
        }
    }
    let state = CoaxialState {
        upper: sums_inflow(upper),
        lower: sums_inflow(lower),
        contraction,
    };
    let report = CouplingReport {
        sweeps: 0,
        delta_ct: D::from_re(0.0),
        delta_cp: D::from_re(0.0),
    };
    let solution = pd.solution(z_d, climb_d, collectives, &state, report);
    // The loss factors with the reference rotors held (the parameters that
    // do not move them) and moved with the parameters (those that do).
    let held = DualPair::loss_factors(ct_d, &solution, &dual_reference(trim, None)?);
    let moved = if let Some((half_sums, double_sums)) = reference_sums {
        let induced = |sums: [D; 3], r: &Reference| {
            let n = r.x.len() - 1;
            carried_one(
                sums[1],
                &r.slopes.cp_induced,
                r.slopes.theta[1],
                &r.tangents,
                0,
                n,
            )
        };
        let (cp_half, cp_double) = (induced(half_sums, half), induced(double_sums, double));
        Some(DualPair::loss_factors(
            ct_d,
            &solution,
            &dual_reference(trim, Some((cp_half, cp_double)))?,
        ))
    } else {
        None
    };
    let values = outputs(&solution, &held);
    let values_moved = moved.as_ref().map(|m| outputs(&solution, m));
    Ok(values
        .iter()
        .enumerate()
        .map(|(o, v)| {
            let mut column = [0.0; WIDTH];
            for (k, c) in column.iter_mut().enumerate().take(n) {
                let v = match &values_moved {
                    Some(m) if moving[k] => m[o],
                    _ => *v,
                };
                *c = v.map(|d| d.eps[k]).unwrap_or(f64::NAN);
            }
            column
        })
        .collect())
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
