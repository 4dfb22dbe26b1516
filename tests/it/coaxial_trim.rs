//! Whole-model checks of the coaxial trim on the Ramasamy rotor (contract §6-10).

use coax_bemt::inflow::{PaperCoupling, UpperPrefactor};
use coax_bemt::solve::{CoaxialMethod, CoaxialTrim};
use coax_bemt::{SolveError, SolverSettings, cases};

const SEPARATIONS: [f64; 12] = [0.02, 0.04, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0];

fn assert_trimmed(p: &CoaxialTrim<f64>, ct_req: f64, tol: f64) {
    let (u, l) = (&p.solution.upper, &p.solution.lower);
    assert!(
        (u.cp - l.cp).abs() < tol,
        "torque balance {} vs {} at Z/d {}",
        u.cp,
        l.cp,
        p.solution.z_over_d
    );
    assert!(
        (u.ct + l.ct - ct_req).abs() < tol,
        "thrust {} at Z/d {}",
        u.ct + l.ct,
        p.solution.z_over_d
    );
    assert!(p.trim.residual_norm < tol);
    assert!(p.solution.coupling.delta_ct < 7e-10 && p.solution.coupling.delta_cp < 7e-11);
}

#[test]
fn cold_trims_converge_over_the_separation_range() {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    for ct in [0.007, 0.014] {
        for z in SEPARATIONS {
            let p = pair
                .trim(ct, z, 0.0, &s)
                .unwrap_or_else(|e| panic!("C_T {ct}, Z/d {z}: {e}"));
            assert_trimmed(&p, ct, 1e-8);
        }
    }
}

#[test]
fn warm_started_sweep_converges_everywhere() {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    for ct in [0.007, 0.014] {
        let sweep = pair.sweep(ct, 0.0, &SEPARATIONS, &s).unwrap();
        assert!(sweep.failures.is_empty(), "{:?}", sweep.failures);
        assert_eq!(sweep.points.len(), SEPARATIONS.len());
        for (p, z) in sweep.points.iter().zip(SEPARATIONS) {
            assert_eq!(p.solution.z_over_d, z);
            assert_trimmed(p, ct, 1e-8);
        }
        // Warm starts pay: the sweep needs fewer evaluations than cold trims.
        let cold: usize = SEPARATIONS
            .iter()
            .map(|&z| pair.trim(ct, z, 0.0, &s).unwrap().trim.evaluations)
            .sum();
        let warm: usize = sweep.points.iter().map(|p| p.trim.evaluations).sum();
        assert!(warm < cold, "warm {warm} vs cold {cold}");
    }
}

#[test]
fn climb_trims_too() {
    let pair = cases::ramasamy::<f64>(40).unwrap();
    let s = SolverSettings::default();
    for climb in [0.01, 0.05] {
        let p = pair.trim(0.01, 0.2, climb, &s).unwrap();
        assert_trimmed(&p, 0.01, 1e-8);
        let hover = pair.trim(0.01, 0.2, 0.0, &s).unwrap();
        assert!(p.solution.upper.cp > hover.solution.upper.cp);
    }
}

#[test]
fn f32_and_f64_trim_agree() {
    let s64 = SolverSettings::default();
    let s32 = SolverSettings::<f32>::default();
    let p64 = cases::ramasamy::<f64>(50).unwrap();
    let p32 = cases::ramasamy::<f32>(50).unwrap();
    for (ct, z) in [(0.014, 0.08), (0.014, 0.5), (0.007, 0.25), (0.007, 1.5)] {
        let a = p64.trim(ct, z, 0.0, &s64).unwrap();
        let b = p32.trim(ct as f32, z as f32, 0.0, &s32).unwrap();
        let pairs = [
            (
                a.solution.upper.collective_deg,
                b.solution.upper.collective_deg as f64,
            ),
            (
                a.solution.lower.collective_deg,
                b.solution.lower.collective_deg as f64,
            ),
            (a.solution.upper.ct, b.solution.upper.ct as f64),
            (a.solution.lower.ct, b.solution.lower.ct as f64),
            (a.solution.upper.cp, b.solution.upper.cp as f64),
            (a.solution.ku, b.solution.ku as f64),
            (a.losses.kappa_int.unwrap(), b.losses.kappa_int.unwrap() as f64),
        ];
        for (x, y) in pairs {
            assert!(
                ((x - y) / x).abs() < 1e-3,
                "f64 {x} vs f32 {y} at C_T {ct}, Z/d {z}"
            );
        }
    }
}

#[test]
fn without_the_empirical_constants_the_coupling_does_not_settle() {
    // contract §6 ambiguity 2: with A = B = 0 the two momentum equations are one.
    let mut pair = cases::ramasamy::<f64>(50).unwrap();
    pair.coupling = PaperCoupling {
        lower_on_upper: 0.0,
        upper_on_lower: 0.0,
        upper_prefactor: UpperPrefactor::Kt2,
    };
    // The reference solve alone: the coupling iteration runs to its cap.
    let s = SolverSettings {
        method: CoaxialMethod::Nested,
        ..SolverSettings::default()
    };
    let theta = [14.5_f64.to_radians(), 16.5_f64.to_radians()];
    let at = pair.solve_at_collectives(theta, 0.25, 0.0, &s);
    match at {
        Err(SolveError::CouplingNotConverged { sweeps, .. }) => assert_eq!(sweeps, s.coupling.max_sweeps),
        other => panic!("expected CouplingNotConverged, got {other:?}"),
    }
    let trimmed = pair.trim(0.014, 0.25, 0.0, &s);
    assert!(
        matches!(trimmed, Err(SolveError::CouplingNotConverged { .. })),
        "{trimmed:?}"
    );
    // With the default Newton fallback: Newton stops too (here, no
    // progress after one step from the isolated rotors; with A = 0 each
    // upper station's own λ_iu cancels out of eq. 18's offset, leaving it
    // only under the root), and the error reports both solves.
    let at = pair.solve_at_collectives(theta, 0.25, 0.0, &SolverSettings::default());
    match at {
        Err(SolveError::FallbackFailed { nested, newton }) => {
            assert!(
                matches!(*nested, SolveError::CouplingNotConverged { .. }),
                "{nested:?}"
            );
            assert!(
                matches!(*newton, SolveError::TrimNotConverged { .. }),
                "{newton:?}"
            );
        }
        other => panic!("expected FallbackFailed, got {other:?}"),
    }
}

#[test]
fn the_literal_kl2_print_is_an_option_and_reverses_the_thrust_ratio() {
    // contract §6 ambiguity 1, both forms on the same rotor.
    let mut pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    let kt2 = pair.trim(0.014, 1.0, 0.0, &s).unwrap();
    pair.coupling.upper_prefactor = UpperPrefactor::Kl2;
    let kl2 = pair.trim(0.014, 1.0, 0.0, &s).unwrap();
    assert_trimmed(&kl2, 0.014, 1e-8);
    assert!(kt2.solution.thrust_ratio.unwrap() < 1.0);
    assert!(kl2.solution.thrust_ratio.unwrap() > 1.0);
}

#[test]
fn large_separation_limit_exists_and_contraction_reaches_its_asymptote() {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    let a = pair.trim(0.014, 2.0, 0.0, &s).unwrap();
    let b = pair.trim(0.014, 4.0, 0.0, &s).unwrap();
    assert!((a.solution.ku - 0.78).abs() < 1e-5);
    assert!((a.solution.kl - 1.0).abs() < 1e-5);
    assert!((a.solution.upper.collective_deg - b.solution.upper.collective_deg).abs() < 1e-4);
}

#[test]
fn outputs_are_consistent_with_their_definitions() {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let p = pair.trim(0.014, 0.15, 0.0, &SolverSettings::default()).unwrap();
    let (u, l) = (&p.solution.upper, &p.solution.lower);
    // Eq. 23 and 24 by hand.
    let eq23 = (u.ct + l.ct).powf(1.5) / (2f64.sqrt() * (u.cp + l.cp));
    let eq24 = (u.ct.powf(1.5) + l.ct.powf(1.5)) / (2f64.sqrt() * (u.cp + l.cp));
    assert!((p.solution.fm_coax_eq23.unwrap() - eq23).abs() < 1e-14);
    assert!((p.solution.fm_coax_eq24.unwrap() - eq24).abs() < 1e-14);
    // C_P = induced + profile; distributions integrate to C_T.
    assert!((u.cp - u.cp_induced - u.cp_profile).abs() < 1e-15);
    // Both rotors' distributions integrate to their C_T, with either wake
    // edge (with the area edge, the default, a split station's dC_T/dr is
    // its two parts' mean: here the upper station that the lower root's
    // edge crosses, and the lower station at the upper wake's edge).
    let integrated = |s: &coax_bemt::solve::Sections<f64>| s.dct_dr.iter().sum::<f64>() * (s.r[1] - s.r[0]);
    let midpoint = cases::ramasamy::<f64>(50)
        .unwrap()
        .with_wake_edge(coax_bemt::models::WakeEdge::Midpoint);
    let m = midpoint
        .trim(0.014, 0.15, 0.0, &SolverSettings::default())
        .unwrap();
    for q in [&p, &m] {
        let s = &q.solution;
        for (sec, ct) in [(&s.upper_sections, s.upper.ct), (&s.lower_sections, s.lower.ct)] {
            let gap = (integrated(sec) - ct).abs();
            assert!(gap < 1e-14, "{gap:e}");
        }
    }
    // K_l = K_t / K_u; thrust ratio; κ_int from the reference rotor.
    assert!((p.solution.kl * p.solution.ku - 0.78).abs() < 1e-14);
    assert!((p.solution.thrust_ratio.unwrap() - l.ct / u.ct).abs() < 1e-14);
    let kint = (u.cp_induced + l.cp_induced) / (2.0 * p.reference.cp_induced_half_thrust);
    assert!((p.losses.kappa_int.unwrap() - kint).abs() < 1e-14);
    // The trim history ends below the tolerance; the default (Newton)
    // solve has no coupling sweeps.
    assert_eq!(p.trim.residual_history.len(), p.trim.iterations + 1);
    assert!(*p.trim.residual_history.last().unwrap() < 1e-11);
    assert!(p.trim.coupling_history.is_empty());
    // The nested solve's coupling history ends at its solution.
    let s = SolverSettings {
        method: coax_bemt::solve::CoaxialMethod::Nested,
        ..SolverSettings::default()
    };
    let q = pair.trim(0.014, 0.15, 0.0, &s).unwrap();
    let last = q.trim.coupling_history.last().unwrap();
    assert_eq!(
        (last.ct_upper, last.ct_lower),
        (q.solution.upper.ct, q.solution.lower.ct)
    );
    assert_eq!(q.trim.residual_history.len(), q.trim.iterations + 1);
    // Everything serializes, and no number is missing.
    let json = serde_json::to_string(&p).unwrap();
    assert!(!json.contains("null"), "a number is missing or non-finite");
}

#[test]
fn reference_single_rotor_matches_momentum_theory_bounds() {
    // The isolated N_b rotor at C_T/2: its induced power is at least ideal
    // momentum theory's (C_T/2)^{3/2}/√2 and, with tip loss, not far above.
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let r = pair
        .reference_rotors(0.014, 0.0, &SolverSettings::default())
        .unwrap();
    let ideal = 0.007_f64.powf(1.5) / 2f64.sqrt();
    assert!(r.cp_induced_half_thrust > ideal && r.cp_induced_half_thrust < 1.3 * ideal);
    let ideal2 = 0.014_f64.powf(1.5) / 2f64.sqrt();
    assert!(r.cp_induced_double_blades > ideal2 && r.cp_induced_double_blades < 1.3 * ideal2);
}

#[test]
fn the_double_blade_reference_is_a_true_six_bladed_rotor() {
    // κ_sep's reference rotor, built independently from a 6-blade spec.
    use coax_bemt::models::{PrandtlTipLoss, RotorGeometry, RotorModel};
    let s = SolverSettings::default();
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let mut spec = cases::ramasamy_geometry::<f64>(50);
    spec.blades = 6;
    let six = RotorModel::new(
        RotorGeometry::new(spec).unwrap(),
        cases::ramasamy_polar(),
        PrandtlTipLoss,
    );
    let direct = six.trim_isolated(0.014, 0.0, &s).unwrap();
    let via = pair.upper.with_blades(6).unwrap();
    assert_eq!(via.grid(), six.grid());
    assert!((via.solidity() - 2.0 * pair.upper.solidity()).abs() < 1e-15);
    let r = pair.reference_rotors(0.014, 0.0, &s).unwrap();
    assert!((r.cp_induced_double_blades - direct.performance.cp_induced).abs() < 1e-12);
}

// Reference rotors held by the caller (`CoaxialRotor::trim_references`,
// `trim_with_references`): the same trim as `trim` from nothing, and
// rejected by a pair they were not made for.

#[test]
fn trim_with_held_references_is_the_trim_from_nothing() {
    let pair = cases::ramasamy::<f64>(30).unwrap();
    let s = SolverSettings::default();
    let references = pair.trim_references(0.014, 0.01, &s).unwrap();
    assert_eq!((references.ct_required(), references.climb()), (0.014, 0.01));
    for z in [0.05, 0.25, 1.0] {
        let cold = pair.trim(0.014, z, 0.01, &s).unwrap();
        let held = pair.trim_with_references(&references, z, &s).unwrap();
        assert_eq!(held, cold, "Z/d = {z}");
        assert_eq!(&held.reference, references.rotors());
    }
}

#[test]
fn references_of_another_rotor_are_rejected() {
    let s = SolverSettings::default();
    let references = cases::ramasamy::<f64>(30)
        .unwrap()
        .trim_references(0.014, 0.0, &s)
        .unwrap();
    let other = cases::ramasamy::<f64>(31).unwrap();
    match other.trim_with_references(&references, 0.25, &s) {
        Err(SolveError::Input(e)) => {
            assert_eq!(e.field, "references");
            assert!(e.problem.contains("30 stations"), "{}", e.problem);
        }
        other => panic!("expected an input error, got {other:?}"),
    }
}
