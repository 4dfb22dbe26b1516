//! The alternative models behind the traits: each against an
//! independent truth.

use coax_bemt::case::CaseFile;
use coax_bemt::formulation::TrimTarget;
use coax_bemt::inflow::{CoplanarCoupling, LeishmanCoupling};
use coax_bemt::models::{NoTipLoss, PrandtlTipRootLoss, RotorGeometry, RotorModel};
use coax_bemt::wake::{IdealContraction, Landgrebe, ideal_contraction};
use coax_bemt::{CoaxialRotor, SolverSettings, cases};

fn rotor_no_tip_loss(blades: usize) -> RotorModel<f64, coax_bemt::models::LinearPolar<f64>, NoTipLoss> {
    let mut spec = cases::ramasamy_geometry::<f64>(40);
    spec.blades = blades;
    RotorModel::new(
        RotorGeometry::new(spec).unwrap(),
        cases::ramasamy_polar(),
        NoTipLoss,
    )
}

#[test]
fn coplanar_pair_is_one_rotor_of_twice_the_blades() {
    // Without tip loss, two identical rotors in one plane at the same
    // collective carry together exactly what one 6-bladed rotor does.
    let s = SolverSettings::default();
    let pair = CoaxialRotor::new(
        rotor_no_tip_loss(3),
        rotor_no_tip_loss(3),
        Landgrebe::default(),
        CoplanarCoupling,
        0.78,
    )
    .unwrap();
    let theta = 12f64.to_radians();
    let p = pair.solve_at_collectives([theta, theta], 0.3, 0.0, &s).unwrap();
    let six = rotor_no_tip_loss(6).solve_isolated(theta, 0.0, &s).unwrap();
    assert_eq!(p.ku, 1.0, "same plane");
    assert!((p.upper.ct + p.lower.ct - six.performance.ct).abs() < 1e-9);
    assert!((p.upper.cp + p.lower.cp - six.performance.cp).abs() < 1e-10);
    assert!((p.upper.ct - p.lower.ct).abs() < 1e-9);
}

#[test]
fn leishman_upper_rotor_is_isolated_and_the_lower_sees_its_slipstream() {
    let s = SolverSettings::default();
    let base = cases::ramasamy::<f64>(40).unwrap();
    let pair = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        Landgrebe::default(),
        LeishmanCoupling,
        0.78,
    )
    .unwrap();
    let th = [12f64.to_radians(), 13f64.to_radians()];
    let p = pair.solve_at_collectives(th, 0.25, 0.0, &s).unwrap();
    let iso_u = base.upper.solve_isolated(th[0], 0.0, &s).unwrap();
    let iso_l = base.lower.solve_isolated(th[1], 0.0, &s).unwrap();
    // One-way: the lower rotor does not act on the upper (to the coupling
    // tolerance, 7e-10 in C_T, within which the lagged tip loss settles).
    assert!((p.upper.ct - iso_u.performance.ct).abs() < 5e-9);
    // The slipstream adds inflow inside r = K_u: less thrust than alone.
    assert!(p.lower.ct < 0.9 * iso_l.performance.ct);
    // Outboard of the slipstream the lower rotor is isolated.
    let sec = &p.lower_sections;
    let i = sec.r.iter().position(|&r| r > p.ku + 0.05).unwrap();
    assert!((sec.inflow[i] - iso_l.sections.inflow[i]).abs() < 1e-8);
    let t = pair.trim(0.014, 0.25, 0.0, &s).unwrap();
    assert!((t.solution.upper.cp - t.solution.lower.cp).abs() < 1e-8);
}

#[test]
fn ideal_contraction_drives_the_coupling() {
    let s = SolverSettings::default();
    let base = cases::ramasamy::<f64>(40).unwrap();
    let pair = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        IdealContraction,
        base.coupling,
        0.78,
    )
    .unwrap();
    let t = pair.trim(0.01, 0.2, 0.0, &s).unwrap();
    assert!((t.solution.ku - ideal_contraction(0.4)).abs() < 1e-15);
}

#[test]
fn tip_and_root_loss_lowers_thrust_at_a_collective() {
    let s = SolverSettings::default();
    let geom = RotorGeometry::new(cases::ramasamy_geometry::<f64>(40)).unwrap();
    let tip = cases::ramasamy::<f64>(40).unwrap().upper;
    let both = RotorModel::new(geom, cases::ramasamy_polar(), PrandtlTipRootLoss);
    let theta = 10f64.to_radians();
    let a = tip.solve_isolated(theta, 0.0, &s).unwrap();
    let b = both.solve_isolated(theta, 0.0, &s).unwrap();
    assert!(b.performance.ct < a.performance.ct);
    assert!(b.sections.tip_loss[0] < 0.99 && a.sections.tip_loss[0] > 0.999);
}

#[test]
fn thrust_ratio_trim_holds_its_ratio_and_total() {
    let s = SolverSettings::default();
    let pair = cases::ramasamy::<f64>(40).unwrap();
    let t = pair
        .trim_to(TrimTarget::ThrustRatio(1.2), 0.012, 0.3, 0.0, &s)
        .unwrap();
    let (u, l) = (&t.solution.upper, &t.solution.lower);
    assert!((u.ct - 1.2 * l.ct).abs() < 1e-8);
    assert!((u.ct + l.ct - 0.012).abs() < 1e-8);
    assert!(
        pair.trim_to(TrimTarget::ThrustRatio(-1.0), 0.012, 0.3, 0.0, &s)
            .is_err()
    );
}

#[test]
fn every_model_is_selectable_in_a_case_file() {
    let base = coax_bemt::case::builtin("ramasamy").unwrap().to_toml();
    for (coupling, wake, tip) in [
        ("paper", "\"landgrebe\"", "prandtl"),
        ("leishman", "\"ideal\"", "prandtl-tip-root"),
        ("independent", "{ constant = 0.85 }", "none"),
        ("coplanar", "\"landgrebe\"", "prandtl"),
    ] {
        let text = crate::common::without_model_line(&base)
            .replace("[coupling]\n", &format!("[coupling]\nmodel = \"{coupling}\"\n"))
            .replace("wake = \"landgrebe\"", &format!("wake = {wake}"))
            .replace("tip_loss = \"prandtl\"", &format!("tip_loss = \"{tip}\""))
            .replace(
                "[operating]",
                "[trim]\nmode = \"thrust-ratio\"\nthrust_ratio = 1.1\nsolver = \"broyden\"\n\n[operating]",
            );
        let case = CaseFile::from_toml(&text)
            .unwrap_or_else(|e| panic!("{coupling}: {e}\n{text}"))
            .build()
            .unwrap();
        let p = case
            .point(0.012, 0.2)
            .unwrap_or_else(|e| panic!("{coupling}: {e}"));
        assert!(
            (p.solution.upper.ct - 1.1 * p.solution.lower.ct).abs() < 1e-8,
            "{coupling}"
        );
    }
    let text = base.replace(
        "[operating]",
        "[trim]\nmode = \"collectives\"\ncollectives_deg = [12.0, 13.0]\n\n[operating]",
    );
    let case = CaseFile::from_toml(&text).unwrap().build().unwrap();
    let p = case.point(0.0, 0.2).unwrap();
    assert!((p.solution.upper.collective_deg - 12.0).abs() < 1e-12);
    assert!((p.ct_required - p.solution.upper.ct - p.solution.lower.ct).abs() < 1e-15);
    let bad = base.replace("[operating]", "[trim]\nmode = \"thrust-ratio\"\n\n[operating]");
    let e = CaseFile::from_toml(&bad)
        .unwrap()
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("trim.thrust_ratio"), "{e}");
}

#[test]
fn coplanar_with_tip_loss_is_close_to_the_six_bladed_rotor() {
    // With Prandtl tip loss the coplanar pair keeps each rotor's 3-blade F,
    // a little more loss than the 6-blade rotor's own: κ_sep a little above
    // 1 (measured 1.043).
    let s = SolverSettings::default();
    let base = cases::ramasamy::<f64>(40).unwrap();
    let pair = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        Landgrebe::default(),
        CoplanarCoupling,
        0.78,
    )
    .unwrap();
    let t = pair.trim(0.014, 0.1, 0.0, &s).unwrap();
    let k = t.losses.kappa_sep.unwrap();
    assert!(k > 1.0 && k < 1.06, "κ_sep = {k}");
    assert!((t.solution.upper.collective_deg - t.solution.lower.collective_deg).abs() < 1e-6);
}
