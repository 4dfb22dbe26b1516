//! One pass of the sensitivities: at most [`WIDTH`] parameters, each in
//! its own dual lane, through the coaxial system and the reference rotors
//! to every output.

use super::*;
use models::DualPolar;
use models::{DualCoupling, DualTipLoss, DualWake};

/// The case's monolithic system in f64.
pub(super) type CaseMonolithic<'a> =
    MonolithicResidual<'a, f64, PolarChoice, TipLossChoice, WakeChoice, CouplingChoice>;

/// The lanes of the reference rotors' own dual passes: the parameters that
/// can move them ([`Parameter::moves_reference`]: C_T,req, λ_c, the upper
/// rotor's four geometry parameters and the four polar coefficients), so
/// that those passes do not carry the lanes of the others, which are zero
/// there.
const REFERENCE_WIDTH: usize = 10;

/// The isolated reference rotors: their roots and f64 systems.
pub(super) type References<'a> = (
    Reference,
    Reference,
    IsolatedSystem<'a, f64, PolarChoice, TipLossChoice>,
    IsolatedSystem<'a, f64, PolarChoice, TipLossChoice>,
);

/// The reference rotors' sums in the pass's lanes, where a parameter of
/// the pass moves them: [C_T, C_P,i, C_P,0] of the half-thrust and the
/// doubled-blade rotor.
type ReferenceSums = Option<([D; 3], [D; 3])>;

/// The distinct parameters of `chunk` that move the reference rotors, each
/// a lane of their own passes; an error beyond [`REFERENCE_WIDTH`].
fn reference_movers(chunk: &[Parameter]) -> Result<Vec<Parameter>, SolveError> {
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
    Ok(movers)
}

/// ∂R/∂p of both reference rotors in the lanes of `movers`, widened to the
/// lanes of `chunk` (zero where a parameter does not move them) into each
/// reference's tangents; their sums in the pass's lanes.
fn reference_residual_tangents(
    pair: &CaseCoaxial,
    (ct, climb): (f64, f64),
    (chunk, movers): (&[Parameter], &[Parameter]),
    (half, double): (&mut Reference, &mut Reference),
) -> Result<([D; 3], [D; 3]), SolveError> {
    let mover_of = |q: Parameter| movers.iter().position(|p| *p == q);
    let mover: LaneOf = &mover_of;
    // Lane k of the pass from the reference lanes.
    let widen_tangents = |narrow: Vec<Vec<f64>>, len: usize| {
        chunk
            .iter()
            .map(|p| match mover_of(*p) {
                Some(j) if p.moves_reference() => narrow[j].clone(),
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
    Ok((half_d.sums().map(widen), double_d.sums().map(widen)))
}

/// dx/dp = −J⁻¹ ∂R/∂p of one reference rotor, for the lanes whose
/// parameter moves it (`moving`); the others stay zero.
fn solve_reference_tangents(
    system: &mut IsolatedSystem<'_, f64, PolarChoice, TipLossChoice>,
    r: &mut Reference,
    moving: &[bool],
) -> Result<(), SolveError> {
    let mut moved: Vec<Vec<f64>> = r
        .tangents
        .iter()
        .zip(moving)
        .filter(|(_, m)| **m)
        .map(|(t, _)| t.clone())
        .collect();
    system.tangent_solves(&r.x, &mut moved).map_err(failure)?;
    let mut solved = moved.into_iter();
    for (t, m) in r.tangents.iter_mut().zip(moving) {
        if *m {
            *t = solved.next().unwrap_or_default();
        }
    }
    Ok(())
}

/// The pass's dual residual of the coaxial system.
type DualMonolithic<'a> = MonolithicResidual<'a, D, DualPolar, DualTipLoss, DualWake, DualCoupling>;

/// The kinks of the pair map's interpolation along the pass's parameters
/// into `non_differentiable`: the samples' weights at x* are those of the
/// ∂R/∂p pass; only where one lies near a station are the outputs' lanes
/// needed there, from a dual evaluation at x* + Σ ε_k dx/dp_k.
fn flag_kinks(
    r: &mut DualMonolithic<'_>,
    (x, tangents): (&[f64], &[Vec<f64>]),
    chunk: &[Parameter],
    non_differentiable: &mut Vec<String>,
) -> Result<(), SolveError> {
    let tolerance = D::from_re(KINK_TOLERANCE);
    if r.samples_near_stations(tolerance).is_empty() {
        return Ok(());
    }
    let xk = dual_vector(x, tangents);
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
    Ok(())
}

/// Each rotor's sums [C_T, C_P,i, C_P,0] in the pass's lanes, dY/dp =
/// ∂Y/∂p + ∂Y/∂x dx/dp: the sums of the dual residual at x* (∂/∂p)
/// carried along the tangents by their f64 slopes; with a split station,
/// whose outputs depend on x beyond those slopes, the sums of the dual
/// residual at x* + Σ ε_k dx*/dp_k, with its K_u (that of the upper
/// rotor's blade-element C_T, the split's correction left out).
fn rotor_sums_along(
    r: &mut DualMonolithic<'_>,
    (x, tangents, slopes): (&[f64], &[Vec<f64>], &[SumSlopes<f64>; 2]),
    (nu, split): (usize, bool),
) -> Result<([[D; 3]; 2], Option<D>), SolveError> {
    let m = x.len();
    if split {
        let xk = dual_vector(x, tangents);
        let mut f = vec![D::from_re(0.0); m];
        r.evaluate(&xk, &mut f).map_err(failure)?;
        return Ok((r.rotor_sums(), r.contraction_value()));
    }
    let [sums_u, sums_l] = r.rotor_sums();
    Ok((
        [
            carried(sums_u, &slopes[0], tangents, 0, m - 2),
            carried(sums_l, &slopes[1], tangents, nu, m - 1),
        ],
        None,
    ))
}

/// The loss factors with the reference rotors moved along the pass's
/// parameters that move them (their induced powers carried along their
/// tangents), when any does.
fn moved_loss_factors(
    trim: &CoaxialTrim<f64>,
    (ct_d, solution): (D, &CoaxialSolution<D>),
    reference_sums: ReferenceSums,
    (half, double): (&Reference, &Reference),
) -> Result<Option<LossFactors<D>>, SolveError> {
    let Some((half_sums, double_sums)) = reference_sums else {
        return Ok(None);
    };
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
    let reference = dual_reference(trim, Some((cp_half, cp_double)))?;
    Ok(Some(DualPair::loss_factors(ct_d, solution, &reference)))
}

/// The point's solution in the pass's lanes from each rotor's sums, the
/// collectives moved along their tangents and K_u given or from the upper
/// rotor's C_T.
fn solution_along(
    pd: &DualPair,
    (x, tangents): (&[f64], &[Vec<f64>]),
    (z_d, climb_d): (D, D),
    ([upper, lower], contraction): ([[D; 3]; 2], Option<D>),
) -> Result<CoaxialSolution<D>, SolveError> {
    let m = x.len();
    let moved_entry = |i: usize| {
        let mut d = D::from_re(x[i]);
        for (e, t) in d.eps.iter_mut().zip(tangents) {
            *e = t[i];
        }
        d
    };
    let collectives = [moved_entry(m - 2), moved_entry(m - 1)];
    let contraction = match contraction {
        Some(k) => k,
        None => pd
            .contraction(z_d, upper[0], collectives[0])
            .map_err(|reason| failure(ResidualFailure { reason }))?,
    };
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
    Ok(pd.solution(z_d, climb_d, collectives, &state, report))
}

/// One pass of at most [`WIDTH`] parameters `chunk`, each in its own lane:
/// ∂R/∂p by one dual evaluation of the residual at x*, dx*/dp by the
/// factored Jacobian, and dY/dp from the rotors' sums carried along the
/// tangents (a dual evaluation at x* + Σ ε_k dx*/dp_k only for the kink
/// check, where a sample lies near a station). Returns, for each output,
/// the derivative a lane.
#[allow(clippy::too_many_arguments)]
pub(super) fn lanes_pass(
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
    let movers = reference_movers(chunk)?;
    let reference_sums = if movers.is_empty() {
        None
    } else {
        let references = (&mut *half, &mut *double);
        Some(reference_residual_tangents(
            pair,
            (ct, climb),
            (chunk, &movers),
            references,
        )?)
    };
    // dx/dp = −J⁻¹ ∂R/∂p, with J factored once.
    problem.tangent_solves(x, &mut tangents).map_err(failure)?;
    let split = problem.has_split_station();
    if !movers.is_empty() {
        solve_reference_tangents(half_system, half, &moving)?;
        solve_reference_tangents(double_system, double, &moving)?;
    }

    // dY/dp: the outputs in dual numbers from the sums, K_u and the
    // collectives. No second pass over the stations.
    let nu = x.len() - 2 - pair.lower.grid().len();
    let sums = rotor_sums_along(&mut r, (x, &tangents, slopes), (nu, split))?;
    let solution = solution_along(&pd, (x, &tangents), (z_d, climb_d), sums)?;
    flag_kinks(&mut r, (x, &tangents), chunk, non_differentiable)?;
    // The loss factors with the reference rotors held (the parameters that
    // do not move them) and moved with the parameters (those that do).
    let held = DualPair::loss_factors(ct_d, &solution, &dual_reference(trim, None)?);
    let moved = moved_loss_factors(trim, (ct_d, &solution), reference_sums, (half, double))?;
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
