//! Isolated-rotor limits with closed-form answers (contract §5).

use coax_bemt::SolverSettings;
use coax_bemt::models::{Chord, LinearPolar, NoTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};

fn ideal_rotor(root_cutout: f64, stations: usize) -> RotorModel<f64, LinearPolar<f64>, NoTipLoss> {
    let geometry = RotorGeometry::new(RotorSpec {
        blades: 3,
        root_cutout,
        tip_radius: 1.0,
        chord: Chord::Constant(0.08),
        twist: Twist::Ideal,
        stations,
    })
    .unwrap();
    RotorModel::new(
        geometry,
        LinearPolar {
            lift_slope: 5.73,
            drag: [0.01, 0.0, 0.0],
        },
        NoTipLoss,
    )
}

/// With θ r constant and F = 1, momentum and blade element give the same
/// λ at every station; C_T = ∫ 4 λ (λ − λ_c) r dr = 2 λ (λ − λ_c)(1 − r_root²)
/// (the midpoint rule is exact for this linear integrand).
fn check_uniform_inflow(root_cutout: f64, climb: f64) {
    let settings = SolverSettings::default();
    let rotor = ideal_rotor(root_cutout, 40);
    let ct_req = 0.008;
    let sol = rotor.trim_isolated(ct_req, climb, &settings).unwrap();
    let ct = sol.performance.ct;
    assert!((ct - ct_req).abs() < 1e-8, "trimmed C_T {ct}");
    let area = 1.0 - root_cutout * root_cutout;
    let expect = 0.5 * climb + (0.25 * climb * climb + ct / (2.0 * area)).sqrt();
    for (r, l) in sol.sections.r.iter().zip(&sol.sections.inflow) {
        assert!((l - expect).abs() < 1e-9, "λ({r}) = {l}, expected {expect}");
    }
    assert!((sol.performance.cp_induced - expect * ct).abs() < 1e-9);
    assert!(sol.sections.tip_loss.iter().all(|&f| f == 1.0));
}

#[test]
fn ideal_twist_hover_without_root_cutout() {
    // λ = √(C_T/2).
    check_uniform_inflow(0.0, 0.0);
}

#[test]
fn ideal_twist_hover_with_root_cutout() {
    // λ = √(C_T / (2 (1 − r_root²))).
    check_uniform_inflow(0.2, 0.0);
}

#[test]
fn ideal_twist_climb() {
    check_uniform_inflow(0.15, 0.03);
}

#[test]
fn ideal_twist_induced_power_is_ideal_momentum() {
    // Without root cutout and in hover, C_P,i = C_T^{3/2}/√2 exactly.
    let sol = ideal_rotor(0.0, 25)
        .trim_isolated(0.006, 0.0, &SolverSettings::default())
        .unwrap();
    let ct = sol.performance.ct;
    assert!((sol.performance.cp_induced - ct.powf(1.5) / 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn climb_adds_climb_power() {
    // At a fixed thrust, the induced-plus-climb power rises with λ_c and
    // the collective with it.
    let rotor = ideal_rotor(0.1, 30);
    let s = SolverSettings::default();
    let hover = rotor.trim_isolated(0.007, 0.0, &s).unwrap();
    let climb = rotor.trim_isolated(0.007, 0.04, &s).unwrap();
    assert!(climb.performance.cp_induced > hover.performance.cp_induced + 0.5 * 0.04 * 0.007);
    assert!(climb.performance.collective_deg > hover.performance.collective_deg);
}

#[test]
fn collective_sweep_is_monotone_in_thrust() {
    let rotor = ideal_rotor(0.2, 30);
    let s = SolverSettings::default();
    let mut last = f64::NEG_INFINITY;
    for i in 0..10 {
        let sol = rotor
            .solve_isolated((2.0 + i as f64).to_radians(), 0.0, &s)
            .unwrap();
        assert!(sol.performance.ct > last);
        last = sol.performance.ct;
    }
}
