//! The Biot-Savart coupling (`model = "biot-savart"`): its limits, both
//! solution methods alike, trims of the built-in cases over Z/d 0.05-1 and
//! outputs continuous in Z/d.

use coax_bemt::case::CouplingName;
use coax_bemt::inflow::{BiotSavartCoupling, VortexCoupling};
use coax_bemt::wake::{ConstantContraction, Landgrebe};
use coax_bemt::{CoaxialRotor, SolverSettings, cases};

use crate::common::methods::{METHODS, largest_difference, settings};

#[test]
fn far_apart_the_upper_rotor_is_isolated() {
    let base = cases::ramasamy::<f64>(30).unwrap();
    let bs = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        Landgrebe::default(),
        BiotSavartCoupling,
        0.78,
    )
    .unwrap();
    for method in METHODS {
        let s = settings(method);
        for (ct, climb) in [(0.008, 0.0), (0.014, 0.0), (0.01, 0.03)] {
            let a = bs.trim(ct, 1e8, climb, &s).unwrap();
            let theta = a.solution.upper.collective_deg.to_radians();
            let iso = bs.upper.solve_isolated(theta, climb, &s).unwrap();
            let d = (a.solution.upper.ct - iso.performance.ct)
                .abs()
                .max((a.solution.upper.cp - iso.performance.cp).abs());
            eprintln!("{method:?} C_T {ct} λ_c {climb}: upper vs isolated {d:.1e}");
            assert!(d < 1e-10, "{method:?} C_T {ct}: {d:e}");
        }
    }
}

#[test]
fn it_lies_near_the_vortex_coupling_and_differs_off_the_axis() {
    // Same structure, off-axis weights: the upper rotor, whose stations see
    // less of the lower wake off the axis, carries more of the thrust than
    // under the on-axis weight; far apart with K_u = 1 the lower rotor is
    // the vortex coupling's (the upper rotor's mean slipstream) but for the
    // smoothed wall.
    let base = cases::ramasamy::<f64>(30).unwrap();
    let pair = |c| {
        CoaxialRotor::new(
            base.upper.clone(),
            base.lower.clone(),
            Landgrebe::default(),
            c,
            0.78,
        )
    };
    let bs = pair(BiotSavartCoupling).unwrap();
    let s = SolverSettings::default();
    let a = bs.trim(0.012, 0.1, 0.0, &s).unwrap();
    let vortex = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        Landgrebe::default(),
        VortexCoupling,
        0.78,
    )
    .unwrap();
    let b = vortex.trim(0.012, 0.1, 0.0, &s).unwrap();
    let (au, bu) = (a.solution.upper.ct, b.solution.upper.ct);
    eprintln!("upper C_T: biot-savart {au:.6}, vortex {bu:.6}");
    assert!(au > bu && (au - bu) / bu < 0.1);
    let one = |c| {
        CoaxialRotor::new(
            base.upper.clone(),
            base.lower.clone(),
            ConstantContraction(1.0),
            c,
            0.78,
        )
    };
    let a = one(BiotSavartCoupling)
        .unwrap()
        .trim(0.012, 1e8, 0.0, &s)
        .unwrap();
    let v = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        ConstantContraction(1.0),
        VortexCoupling,
        0.78,
    )
    .unwrap();
    let b = v.trim(0.012, 1e8, 0.0, &s).unwrap();
    let rel = (a.solution.lower.ct - b.solution.lower.ct).abs() / b.solution.lower.ct;
    eprintln!("far apart, lower C_T relative to the vortex coupling's: {rel:.1e}");
    assert!(rel < 0.02, "{rel:e}");
}

/// The built-in case `name` with the Biot-Savart coupling.
fn builtin(name: &str) -> coax_bemt::case::Case {
    let mut file = coax_bemt::case::builtin(name).unwrap();
    file.coupling.model = Some(CouplingName::BiotSavart);
    file.build().unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn both_methods_trim_every_built_in_case_over_z_over_d_and_agree() {
    for (name, _, _) in coax_bemt::case::BUILTIN {
        let case = builtin(name);
        let thrusts = [case.ct[0], case.ct[case.ct.len() / 2], case.ct[case.ct.len() - 1]];
        for z in [0.05, 0.1, 0.25, 0.5, 1.0] {
            for &ct in &thrusts {
                let trims: Vec<_> = METHODS
                    .iter()
                    .map(|&method| {
                        let mut s = case.settings;
                        s.method = method;
                        s.coupling.ct = 1e-14;
                        s.coupling.cp = 1e-15;
                        s.coupling.max_sweeps = 5000;
                        s.trim.tolerance = 1e-13;
                        let t = case
                            .coaxial
                            .trim(ct, z, 0.0, &s)
                            .unwrap_or_else(|e| panic!("{name} C_T {ct} Z/d {z} {method:?}: {e}"));
                        let (u, l) = (&t.solution.upper, &t.solution.lower);
                        assert!((u.cp - l.cp).abs() < 1e-8 && (u.ct + l.ct - ct).abs() < 1e-8);
                        t
                    })
                    .collect();
                let d = largest_difference(&trims[0], &trims[1]);
                assert!(d < 1e-9, "{name} C_T {ct} Z/d {z}: methods differ by {d:e}");
            }
        }
    }
}

#[test]
fn outputs_are_continuous_over_a_fine_z_over_d_sweep() {
    for name in ["ramasamy", "harrington-1"] {
        let case = builtin(name);
        let ct = case.ct[case.ct.len() / 2];
        let zs: Vec<f64> = (0..=95).map(|i| 0.05 + 0.01 * i as f64).collect();
        let outputs: Vec<[f64; 4]> = zs
            .iter()
            .map(|&z| {
                let t = case.coaxial.trim(ct, z, 0.0, &case.settings).unwrap();
                let s = &t.solution;
                [
                    s.upper.ct,
                    s.upper.cp,
                    s.upper.collective_deg,
                    s.lower.collective_deg,
                ]
            })
            .collect();
        for k in 0..4 {
            let steps: Vec<f64> = outputs.windows(2).map(|w| (w[1][k] - w[0][k]).abs()).collect();
            for i in 1..steps.len() - 1 {
                let bound = 4.0 * steps[i - 1].max(steps[i + 1]) + 1e-12;
                assert!(
                    steps[i] <= bound,
                    "{name} output {k}: step {:.2e} at Z/d {:.2} against neighbours {:.2e}, {:.2e}",
                    steps[i],
                    zs[i],
                    steps[i - 1],
                    steps[i + 1]
                );
            }
        }
    }
}
