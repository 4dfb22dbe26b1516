//! Validation against measured and peer data (docs/VALIDATION.md). The
//! CCBlade bound is justified by the known model differences; every other
//! number is a REGRESSION GUARD: the error this model achieved when the
//! guard was written (docs/VALIDATION.md), with a small margin, so that a
//! change that makes the agreement worse fails loudly. The guards are not
//! claims that the model is accurate; VALIDATION.md says where it is not.

use coax_bemt::validation::*;

#[test]
fn ccblade_cross_check_within_the_known_model_differences() {
    // CCBlade.jl solves the full BEM (no small angles, swirl) with Prandtl
    // tip *and hub* loss and integrates by trapezoids over its stations;
    // this model has small angles, no swirl, tip loss only and midpoint
    // annuli. The missing hub loss and the small-angle inflow both raise C_T
    // and C_Q here by about 1-2 % (inboard stations at φ up to 0.2 rad);
    // swirl is below 0.5 % at these loadings. Bound: 3 %, and the sign is
    // known: this model is above CCBlade everywhere.
    let rows = ccblade_crosscheck().unwrap();
    assert_eq!(rows.len(), 40);
    for r in &rows {
        let dq = (r.cq - r.cq_peer) / r.cq_peer;
        assert!(dq > 0.0 && dq < 0.03, "C_Q at {}°: {dq}", r.pitch_deg);
        if r.ct_peer > 1e-3 {
            let dt = (r.ct - r.ct_peer) / r.ct_peer;
            assert!(dt > 0.0 && dt < 0.03, "C_T at {}°: {dt}", r.pitch_deg);
        }
    }
}

#[test]
fn harrington_single_rotor_fits() {
    // Regression guards on the fit residuals (achieved 2.416e-6, 4.136e-6).
    for (rotor, rms) in [(Harrington::Rotor1, 2.416e-6), (Harrington::Rotor2, 4.136e-6)] {
        let f = fit_single_polar(rotor, false);
        assert_eq!(f.stop, coax_bemt::fit::FitStop::Converged);
        assert!(f.rms_after < 1.05 * rms, "{}: {}", rotor.name(), f.rms_after);
        assert!(f.rms_after < 0.2 * f.rms_before);
        // d0 is well determined and close to Harrington's zero-thrust
        // profile power (σ d0 / 8 ≈ C_Q0 per rotor).
        assert!(f.values[1] > 0.009 && f.values[1] < 0.013, "{:?}", f.values);
    }
}

#[test]
fn harrington_coaxial_errors_regression_guard() {
    // Achieved RMS relative C_Q errors (docs/VALIDATION.md, section 3).
    let achieved = [
        (Harrington::Rotor1, CouplingOption::PaperKt2, 0.175),
        (Harrington::Rotor1, CouplingOption::PaperKl2, 0.372),
        (Harrington::Rotor1, CouplingOption::Independent, 0.203),
        (Harrington::Rotor2, CouplingOption::PaperKt2, 0.229),
        (Harrington::Rotor2, CouplingOption::PaperKl2, 0.409),
        (Harrington::Rotor2, CouplingOption::Independent, 0.121),
    ];
    for rotor in [Harrington::Rotor1, Harrington::Rotor2] {
        let polar = fit_single_polar(rotor, false).values;
        for (r, c, rms) in achieved.iter().filter(|a| a.0 == rotor) {
            let s = summarise(&harrington_coaxial(*r, &polar, *c, 0.5, 0.12, 0.78));
            assert_eq!(s.failed, 0, "{} {}", r.name(), c.name());
            assert!(
                s.rms_relative < rms + 0.01,
                "{} {}: {}",
                r.name(),
                c.name(),
                s.rms_relative
            );
        }
    }
}

#[test]
fn tmotor_regression_guard() {
    // Achieved |bias| of thrust and power (docs/VALIDATION.md, section 4).
    let single = tmotor_single();
    assert!(summarise(&single.thrust).mean_relative.abs() < 0.124 + 0.01);
    assert!(summarise(&single.power).mean_relative.abs() < 0.154 + 0.01);
    let [up, low] = tmotor_coaxial(CouplingOption::PaperKt2, 0.5, 0.12, 0.78);
    for (r, t, p) in [(&up, 0.134, 0.049), (&low, 0.393, 0.167)] {
        assert!(summarise(&r.thrust).mean_relative.abs() < t + 0.01, "{}", r.rotor);
        assert!(summarise(&r.power).mean_relative.abs() < p + 0.01, "{}", r.rotor);
        assert_eq!(r.thrust.len(), 19);
    }
}

#[test]
fn the_tmotor_pair_trims_by_speed_at_every_measured_thrust() {
    // Every row trims, at speeds within ±50 % of those measured (the trim's
    // torque balance and thrust are checked in `speeds::`).
    let rows = coax_bemt::validation::tmotor_speed_trims(CouplingOption::Vortex);
    assert_eq!(rows.len(), 19);
    for r in &rows {
        let [u, l] = r.trimmed_rpm.expect("trimmed");
        assert!(
            u > 0.5 * r.measured_rpm[0] && u < 1.5 * r.measured_rpm[0],
            "{r:?}"
        );
        assert!(
            l > 0.5 * r.measured_rpm[1] && l < 1.5 * r.measured_rpm[1],
            "{r:?}"
        );
        assert!(r.trimmed_torque_n_m.unwrap() > 0.0);
    }
}

#[test]
fn ramasamy_claims_regression_guard() {
    // Which of the paper's claims the built-in case reproduces (section 5).
    let claims = ramasamy_claims().unwrap();
    let held: Vec<bool> = claims.iter().map(|c| c.holds).collect();
    let expected = [
        true, true, true, false, true, true, false, false, false, false, false, false, false, false, false,
        true, false, true, false, true, true,
    ];
    assert_eq!(held, expected, "{claims:#?}");
}

#[test]
fn calibration_improves_the_fitted_rotor_and_transfers() {
    // Regression guard: fitted on rotor 1, the RMS C_Q residual falls from
    // 5.36e-5 to 1.56e-5 and rotor 2's RMS error from 22.9 % to 11.5 %
    // (the fit stops in a flat valley: standard errors larger than A and B).
    let p1 = fit_single_polar(Harrington::Rotor1, false).values;
    let c = calibrate_coupling(Harrington::Rotor1, &p1, CouplingOption::PaperKt2);
    assert!(c.rms_after < 1.05 * 1.558e-5, "{}", c.rms_after);
    assert!(c.std_errors.iter().all(|e| e.is_some()));
    let p2 = fit_single_polar(Harrington::Rotor2, false).values;
    let s = summarise(&harrington_coaxial(
        Harrington::Rotor2,
        &p2,
        CouplingOption::PaperKt2,
        c.values[0],
        c.values[1],
        c.values[2],
    ));
    assert!(s.rms_relative < 0.115 + 0.01, "{}", s.rms_relative);
}

#[test]
fn builtin_harrington_cases_carry_the_single_rotor_fits() {
    use coax_bemt::case::{AirfoilInput, builtin};
    for (name, rotor) in [
        ("harrington-1", Harrington::Rotor1),
        ("harrington-2", Harrington::Rotor2),
    ] {
        let fit = fit_single_polar(rotor, false).values;
        let file = builtin(name).unwrap();
        let Some(AirfoilInput::Linear { lift_slope, cd, .. }) = file.rotor.airfoil else {
            panic!("{name}: linear polar")
        };
        assert_eq!(lift_slope, fit[0]);
        // The fit stops at a relative cost gain below 1e-10, so its last
        // digits follow the solver's rounding: the tip-loss kernel's arc
        // cosine (1 ulp of libm's) moves rotor 1's d_2 by 1.5e-9.
        for k in 0..3 {
            assert!(
                (cd[k] - fit[k + 1]).abs() < 5e-9 * (1.0 + cd[k].abs()),
                "{name} cd[{k}] {} vs fit {}",
                cd[k],
                fit[k + 1]
            );
        }
        // And the built-in case then predicts a measured coaxial point.
        let case = file.build().unwrap();
        let pt = rotor.coaxial()[6];
        let t = case
            .coaxial
            .trim(pt.ct, case.z_over_d[0], 0.0, &case.settings)
            .unwrap();
        let cq = t.solution.upper.cp + t.solution.lower.cp;
        assert!((cq - pt.cq).abs() / pt.cq < 0.3, "{name}: {cq} vs {}", pt.cq);
    }
}

/// The polars of section 2, as the matrix takes them.
fn fitted_polars() -> Vec<(Harrington, Vec<f64>)> {
    [Harrington::Rotor1, Harrington::Rotor2]
        .into_iter()
        .map(|r| (r, fit_single_polar(r, false).values))
        .collect()
}

#[test]
fn validation_matrix_regression_snapshot() {
    // REGRESSION SNAPSHOT: the matrix of docs/VALIDATION.md, section 0,
    // with the default (area) wake edge, as `coax-bemt validate` wrote it (RMS and bias of each
    // model on Harrington 1 and 2 total C_Q, and RMS of the T-Motor
    // lower-to-upper thrust ratio), to ±0.3 percentage points. Produced by
    // the code under test: it guards against change, it is no reference.
    let snapshot = [
        (CouplingOption::PaperKt2, [0.175, 0.144], [0.229, 0.227], 0.300),
        (CouplingOption::PaperKl2, [0.372, 0.333], [0.409, 0.403], 4.166),
        (
            CouplingOption::Independent,
            [0.203, -0.199],
            [0.121, -0.098],
            0.601,
        ),
        (CouplingOption::Leishman, [0.084, -0.081], [0.045, 0.014], 0.272),
        (CouplingOption::Coplanar, [0.048, -0.033], [0.071, 0.064], 0.600),
        (CouplingOption::Vortex, [0.073, -0.069], [0.045, 0.019], 0.044),
        (CouplingOption::BiotSavart, [0.075, -0.071], [0.045, 0.018], 0.151),
    ];
    let rows = validation_matrix(&fitted_polars());
    assert_eq!(rows.len(), snapshot.len());
    let near = |x: f64, y: f64| (x - y).abs() < 0.003;
    for (row, (c, h1, h2, ratio)) in rows.iter().zip(snapshot) {
        assert_eq!(row.coupling, c);
        let (a, b) = (&row.harrington1, &row.harrington2);
        assert!(a.failed == 0 && b.failed == 0, "{}", c.name());
        assert!(
            near(a.rms_relative, h1[0]) && near(a.mean_relative, h1[1]),
            "{}: {a:?}",
            c.name()
        );
        assert!(
            near(b.rms_relative, h2[0]) && near(b.mean_relative, h2[1]),
            "{}: {b:?}",
            c.name()
        );
        assert!(
            near(row.tmotor_ratio.rms_relative, ratio),
            "{}: {:?}",
            c.name(),
            row.tmotor_ratio
        );
        // The goal (5 % on all three) is met by none of them.
        assert!(!row.meets_goal(), "{}", c.name());
    }
}

#[test]
fn reynolds_exponent_regression_snapshot() {
    // REGRESSION SNAPSHOT: n fitted to Harrington rotor 2's two
    // tip speeds, −0.048 ± 0.081: not determined by the data (so the prior
    // 0.2 is used). Produced by the code under test.
    let f = fit_reynolds_exponent();
    assert_eq!(f.names[4], "n");
    assert!((f.values[4] + 0.048).abs() < 0.01, "{:?}", f.values);
    assert!(
        (f.std_errors[4].unwrap() - 0.081).abs() < 0.01,
        "{:?}",
        f.std_errors
    );
    assert!(!exponent_determined(&f));
}

#[test]
fn reynolds_scaling_at_the_reference_reynolds_number_changes_nothing() {
    // Hand check of the scaling: at Re = Re_ref the factor is 1, and a
    // rotor whose every station runs at Re_ref has the unscaled drag; the
    // factor is (Re/Re_ref)^(−n) (here 2^(−0.2) = 0.870551).
    use coax_bemt::models::reynolds_drag_factor;
    assert_eq!(reynolds_drag_factor(3e6f64, 3e6, 0.2), 1.0);
    assert!((reynolds_drag_factor(6e6f64, 3e6, 0.2) - 0.870_550_563_296_124).abs() < 1e-12);
    assert!((reynolds_drag_factor(1.5e6f64, 3e6, 0.5) - 2f64.sqrt()).abs() < 1e-12);
}
