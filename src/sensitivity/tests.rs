//! Every sensitivity against a central difference of the full trim.

use super::*;
use crate::case::{AirfoilInput, ChordInput, CouplingName, RotorTable, TwistInput, WakeChoiceInput};

/// The outputs of the full f64 trim of a design point, converged to the
/// monolithic system's rounding floor.
fn trimmed_outputs(d: &DesignPoint) -> Vec<f64> {
    let mut case = d.case().unwrap();
    case.settings.newton.tolerance = 1e-14;
    let t = case.point(d.ct_required, d.z_over_d).unwrap();
    output_values(&t)
}

/// The relative rounding noise of a trimmed output (Newton to its floor).
const NOISE: f64 = 1e-13;

/// The central-difference step of each parameter.
fn step(p: Parameter) -> f64 {
    match p {
        Parameter::CtRequired => 1e-6,
        Parameter::A | Parameter::B | Parameter::LiftSlope => 1e-4,
        Parameter::Rotor(_, Geometry::TwistDeg) => 1e-3,
        // Moving a span edge (or a constant contraction) moves every station
        // (or sample): the samples of the other
        // rotor pass its stations (kinks of the interpolation) within
        // 1e-5 of some points.
        Parameter::Rotor(_, Geometry::RootCutout | Geometry::TipRadius) | Parameter::WakeConstant => 1e-6,
        _ => 1e-5,
    }
}

/// Checks every applicable parameter of `d` (but `skip`) against central
/// differences: relative 1e-6, with a floor at the difference's own noise
/// (outputs converged to about [`NOISE`] relative, over 2h) for derivatives
/// that vanish (e.g. d C_Tu / d c_d0 when equal drag on equal rotors leaves
/// the torque balance in place). Returns the worst relative difference.
fn check(d: &DesignPoint, skip: &[Parameter]) -> f64 {
    let case = d.case().unwrap();
    let params: Vec<Parameter> = Parameter::applicable(&case)
        .into_iter()
        .filter(|p| !skip.contains(p))
        .collect();
    let trim = case.point(d.ct_required, d.z_over_d).unwrap();
    let sens = of_trim(&case, &trim, &params).unwrap();
    // A parameter along which the point is reported not differentiable is
    // not compared (its numbers are one-sided); no other report is expected.
    let one_sided = |p: Parameter| {
        let tag = format!("along {}:", p.name());
        sens.non_differentiable.iter().any(|m| m.starts_with(&tag))
    };
    assert!(
        sens.non_differentiable.iter().all(|m| m.starts_with("along ")),
        "{:?}",
        sens.non_differentiable
    );
    let mut worst: f64 = 0.0;
    for (k, &p) in params.iter().enumerate() {
        if one_sided(p) {
            println!("{}: one-sided", p.name());
            continue;
        }
        let h = step(p);
        let v = d.value(p).unwrap();
        let (a, b) = (
            trimmed_outputs(&d.with(p, v + h).unwrap()),
            trimmed_outputs(&d.with(p, v - h).unwrap()),
        );
        for (o, name) in OUTPUTS.iter().enumerate() {
            let fd = (a[o] - b[o]) / (2.0 * h);
            let exact = sens.rows[o][k];
            if !fd.is_finite() {
                assert!(
                    !exact.is_finite(),
                    "d {name} / d {}: {exact:e} where undefined",
                    p.name()
                );
                continue;
            }
            let err = (exact - fd).abs();
            let noise = NOISE * a[o].abs().max(b[o].abs()) / h;
            assert!(
                err <= 1e-6 * fd.abs().max(exact.abs()) + noise,
                "d {name} / d {}: exact {exact:e}, central difference {fd:e}",
                p.name()
            );
            if fd.abs() > 1e3 * noise {
                worst = worst.max(err / fd.abs());
            }
        }
    }
    worst
}

fn builtin(name: &str) -> DesignPoint {
    let case = crate::case::builtin(name).unwrap().build().unwrap();
    DesignPoint::first(&case, None)
}

fn ramasamy_with(model: CouplingName) -> DesignPoint {
    let mut d = builtin("ramasamy");
    d.file.coupling.model = Some(model);
    (d.ct_required, d.z_over_d) = (0.014, 0.25);
    d
}

/// In hover the climb ratio sits on its bound (λ_c ≥ 0): it is checked on
/// a climbing point instead.
const HOVER: [Parameter; 1] = [Parameter::ClimbRatio];

#[test]
fn paper_coupling_on_ramasamy() {
    println!("worst {:e}", check(&ramasamy_with(CouplingName::Paper), &HOVER));
}

#[test]
fn every_sensitivity_with_the_rotors_at_different_speeds() {
    // The lower rotor 6 % faster than the upper: each parameter, the speed
    // ratio among them, against central differences.
    for model in [CouplingName::Vortex, CouplingName::Paper] {
        let mut d = ramasamy_with(model);
        d.file.operating.speed_ratio = Some(1.06);
        assert_eq!(d.value(Parameter::SpeedRatio).unwrap(), 1.06);
        println!("worst {:e}", check(&d, &HOVER));
    }
}

#[test]
fn leishman_coupling_on_ramasamy() {
    println!(
        "worst {:e}",
        check(&ramasamy_with(CouplingName::Leishman), &HOVER)
    );
}

#[test]
fn independent_rotors_on_ramasamy() {
    println!(
        "worst {:e}",
        check(&ramasamy_with(CouplingName::Independent), &HOVER)
    );
}

#[test]
fn coplanar_coupling_on_ramasamy() {
    let d = ramasamy_with(CouplingName::Coplanar);
    println!("worst {:e}", check(&d, &HOVER));
    // Rotors in one plane on equal grids: every lower station samples the
    // upper rotor exactly at one of its stations, so a moving span edge
    // is a kink of the interpolation, and is reported as one.
    let case = d.case().unwrap();
    let trim = case.point(d.ct_required, d.z_over_d).unwrap();
    let root = Parameter::Rotor(Which::Upper, Geometry::RootCutout);
    let s = of_trim(&case, &trim, &[Parameter::CtRequired, root]).unwrap();
    assert!(
        s.non_differentiable
            .iter()
            .any(|m| m.starts_with("along upper.root_cutout:"))
    );
    assert!(
        !s.non_differentiable
            .iter()
            .any(|m| m.starts_with("along ct_required:"))
    );
}

#[test]
fn vortex_coupling_on_ramasamy() {
    // The two-way vortex coupling reads Z/R at every station (its upstream
    // weight), so the Z/d derivative goes through it as well.
    println!("worst {:e}", check(&ramasamy_with(CouplingName::Vortex), &HOVER));
}

#[test]
fn harrington_cases() {
    for name in ["harrington-1", "harrington-2"] {
        let mut d = builtin(name);
        d.ct_required = 0.004;
        println!("{name}: worst {:e}", check(&d, &HOVER));
    }
}

/// A tapered, twisted pair with rotors of their own (the lower one smaller),
/// in climb.
fn tapered_twisted() -> DesignPoint {
    let mut d = builtin("ramasamy");
    d.file.upper = Some(RotorTable {
        chord: Some(ChordInput::Linear {
            root: 0.11,
            tip: 0.06,
        }),
        twist_deg: Some(TwistInput::Linear(-10.0)),
        ..RotorTable::default()
    });
    d.file.lower = Some(RotorTable {
        chord: Some(ChordInput::Linear { root: 0.1, tip: 0.07 }),
        twist_deg: Some(TwistInput::Linear(-6.0)),
        tip_radius: Some(0.96),
        root_cutout: Some(0.2),
        ..RotorTable::default()
    });
    d.file.operating.climb_ratio = Some(0.02);
    (d.ct_required, d.z_over_d) = (0.012, 0.3);
    d
}

#[test]
fn tapered_twisted_pair_in_climb_every_coupling() {
    for model in [
        CouplingName::Paper,
        CouplingName::Leishman,
        CouplingName::Independent,
        CouplingName::Coplanar,
        CouplingName::Vortex,
    ] {
        let mut d = tapered_twisted();
        d.file.coupling.model = Some(model);
        println!("{model:?}: worst {:e}", check(&d, &[]));
    }
}

#[test]
fn tabulated_polar_through_its_hermite_slopes_and_a_constant_wake() {
    let mut d = tapered_twisted();
    d.file.rotor.airfoil = Some(AirfoilInput::Table {
        file: concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/validation/data/airfoils/naca0012v2.txt"
        )
        .into(),
        cd_add: None,
    });
    d.file.coupling.wake = Some(WakeChoiceInput::Constant { constant: 0.85 });
    let case = d.case().unwrap();
    let params = Parameter::applicable(&case);
    assert!(params.contains(&Parameter::WakeConstant));
    assert!(!params.contains(&Parameter::LiftSlope));
    println!("worst {:e}", check(&d, &[]));
}

#[test]
fn parameters_that_do_not_apply_are_refused_by_name() {
    let d = builtin("ramasamy");
    let case = d.case().unwrap();
    let trim = case.point(0.014, 0.25).unwrap();
    let e = of_trim(&case, &trim, &[Parameter::WakeConstant]).unwrap_err();
    assert!(e.to_string().contains("wake_constant"), "{e}");
    let e = of_trim(
        &case,
        &trim,
        &[Parameter::Rotor(Which::Upper, Geometry::TipRadius)],
    )
    .unwrap_err();
    assert!(e.to_string().contains("upper.tip_radius"), "{e}");
    for p in Parameter::all() {
        assert_eq!(Parameter::from_name(&p.name()).unwrap(), p);
    }
    assert!(Parameter::from_name("upper.chord").is_err());
}

#[test]
fn the_thrust_trim_equation_gives_exact_identities() {
    // d(C_Tu + C_Tl)/dC_T,req = 1 and, with torque balance C_Pu = C_Pl/s,
    // dC_Pu = dC_Pl/s − C_Pl ds/s² along every parameter (by hand from the
    // trim equations; s = 1 here, moved only along speed_ratio).
    let d = tapered_twisted();
    let case = d.case().unwrap();
    let trim = case.point(d.ct_required, d.z_over_d).unwrap();
    let params = Parameter::applicable(&case);
    let s = of_trim(&case, &trim, &params).unwrap();
    assert!((s.get("ct", Parameter::CtRequired).unwrap() - 1.0).abs() < 1e-9);
    for p in params {
        let (u, mut l) = (s.get("upper.cp", p).unwrap(), s.get("lower.cp", p).unwrap());
        if p == Parameter::SpeedRatio {
            l -= trim.solution.lower.cp;
        }
        assert!(
            (u - l).abs() <= 1e-8 * u.abs().max(1e-6),
            "{}: {u} vs {l}",
            p.name()
        );
        if p != Parameter::CtRequired {
            assert!(s.get("ct", p).unwrap().abs() < 1e-9, "{}", p.name());
        }
    }
}

#[test]
fn the_reynolds_drag_scaling_refuses_what_it_would_get_wrong() {
    // Each station's drag is the case's scaled by (Re/Re_ref)^(−n), and Re
    // moves with the chord and the radius: polar coefficients and geometry
    // are not offered; the operating point still is, and is exact.
    let mut d = builtin("ramasamy");
    d.file.operating.radius_m = Some(0.661);
    d.file.operating.tip_speed_m_s = Some(55.4);
    d.file.rotor.airfoil = Some(AirfoilInput::Linear {
        lift_slope: 5.73,
        cd: [0.0087, -0.0216, 0.4],
        n: Some(0.2),
        re_ref: Some(3.0e5),
    });
    (d.ct_required, d.z_over_d) = (0.014, 0.25);
    let case = d.case().unwrap();
    let params = Parameter::applicable(&case);
    for p in [
        Parameter::Cd0,
        Parameter::LiftSlope,
        Parameter::Rotor(Which::Upper, Geometry::ChordScale),
        Parameter::Rotor(Which::Lower, Geometry::TwistDeg),
    ] {
        assert!(!params.contains(&p), "{} offered", p.name());
    }
    assert!(params.contains(&Parameter::CtRequired) && params.contains(&Parameter::ZOverD));
    println!("worst {:e}", check(&d, &HOVER));
}
