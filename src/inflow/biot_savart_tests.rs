use super::*;
use crate::inflow::cylinder_upstream_weight;
use crate::traits::{CoaxialCoupling, central_difference};

fn coefficient_difference(f: impl Fn(f64) -> StationCoefficients<f64>, x: f64) -> [f64; 3] {
    [
        central_difference(|v| f(v).prefactor, x),
        central_difference(|v| f(v).offset, x),
        central_difference(|v| f(v).radicand, x),
    ]
}

fn close(a: &StationCoefficients<f64>, b: [f64; 3]) -> bool {
    let near = |x: f64, y: f64| (x - y).abs() <= 1e-6 * (x.abs() + 1e-3);
    near(a.prefactor, b[0]) && near(a.offset, b[1]) && near(a.radicand, b[2])
}

fn upper(radius: f64, zeta: f64) -> UpperStationInput<f64> {
    UpperStationInput {
        climb: 0.01,
        contraction: 0.87,
        far_wake_contraction: 0.78,
        separation_over_radius: zeta,
        radius,
        other_tip_radius: 1.0,
        own_induced_previous: 0.05,
        lower_loading: 0.003,
        lower_inflow: 0.09,
        lower_tip_loss: 0.9,
    }
}

fn lower(radius: f64, zeta: f64) -> LowerStationInput<f64> {
    LowerStationInput {
        climb: 0.01,
        contraction: 0.87,
        far_wake_contraction: 0.78,
        separation_over_radius: zeta,
        radius,
        other_tip_radius: 1.0,
        inside_upper_wake: radius <= 0.87,
        upper_loading: 0.004,
        upper_induced: 0.06,
        upper_tip_loss: 0.9,
    }
}

#[test]
fn on_the_axis_it_is_the_vortex_coupling_to_the_core_order() {
    let e2 = CORE_OVER_RADIUS * CORE_OVER_RADIUS;
    for zeta in [0.0, 0.1, 0.186, 0.5, 2.0] {
        // With the core: R²/(R² + ε²) (1 − ζ/√(1 + ε² + ζ²)) exactly.
        let exact = (1.0 - zeta / (1.0 + e2 + zeta * zeta).sqrt()) / (1.0 + e2);
        let w = upstream_tube_weight(0.0, 1.0, zeta);
        assert!((w - exact).abs() < 1e-14, "ζ {zeta}: {w} vs {exact}");
        assert!(
            (w / cylinder_upstream_weight(zeta) - 1.0).abs() < 2.0 * e2,
            "ζ {zeta}"
        );
        assert_eq!(slipstream_profile(0.0, 0.87, zeta), 1.0);
    }
    // Far apart the upper rotor sees nothing of the lower.
    assert!(upstream_tube_weight(0.9, 1.0, 1e8) < 1e-16);
}

#[test]
fn off_the_axis_the_upstream_weight_falls_and_the_slipstream_has_no_step() {
    // ζ = 0.186: 0.2715/0.4086 of the on-axis value at 0.9 R (zero core).
    let ratio: f64 = upstream_tube_weight(0.9, 1.0, 0.186) / upstream_tube_weight(0.0, 1.0, 0.186);
    assert!((ratio - 0.2715 / 0.4086).abs() < 0.02, "{ratio}");
    // Slopes of at most about 1/ε: smooth, no step.
    for zeta in [0.02, 0.186, 1.0] {
        let mut last = 1.0;
        for i in 1..=300 {
            let r = i as f64 * 0.004;
            let p = slipstream_profile(r, 0.87, zeta);
            assert!(
                p.is_finite() && (p - last).abs() < 0.1,
                "ζ {zeta} r {r}: {last} → {p}"
            );
            last = p;
        }
        assert!(last < 0.01, "ζ {zeta}: {last} outside");
    }
}

#[test]
fn partials_are_exact_against_central_differences() {
    let c = BiotSavartCoupling;
    for (r, zeta) in [(0.3, 0.3), (0.95, 0.1), (0.6, 1.5)] {
        let u = upper(r, zeta);
        let d = c.upper_station_partials(&u);
        let fd = |g: &dyn Fn(f64) -> UpperStationInput<f64>, x| {
            coefficient_difference(|v| c.upper_station(&g(v)), x)
        };
        let checks = [
            (
                d.lower_loading,
                fd(
                    &|v| UpperStationInput {
                        lower_loading: v,
                        ..u
                    },
                    u.lower_loading,
                ),
            ),
            (
                d.lower_inflow,
                fd(&|v| UpperStationInput { lower_inflow: v, ..u }, u.lower_inflow),
            ),
            (
                d.lower_tip_loss,
                fd(
                    &|v| UpperStationInput {
                        lower_tip_loss: v,
                        ..u
                    },
                    u.lower_tip_loss,
                ),
            ),
            (
                d.contraction,
                fd(&|v| UpperStationInput { contraction: v, ..u }, u.contraction),
            ),
        ];
        for (exact, fd) in checks {
            assert!(close(&exact, fd), "{exact:?} vs {fd:?}");
        }
        assert!(d.lower_loading.offset != 0.0);
        lower_partials_are_exact(&c, zeta);
    }
}

/// The lower station's partials against central differences at separation
/// `zeta`, inside, across and outside the wake's wall.
fn lower_partials_are_exact(c: &BiotSavartCoupling, zeta: f64) {
    for rl in [0.3, 0.85, 0.87, 0.9, 1.0] {
        let l = lower(rl, zeta);
        let d = c.lower_station_partials(&l);
        let fd = |g: &dyn Fn(f64) -> LowerStationInput<f64>, x| {
            coefficient_difference(|v| c.lower_station(&g(v)), x)
        };
        let checks = [
            (
                d.upper_loading,
                fd(
                    &|v| LowerStationInput {
                        upper_loading: v,
                        ..l
                    },
                    l.upper_loading,
                ),
            ),
            (
                d.upper_induced,
                fd(
                    &|v| LowerStationInput {
                        upper_induced: v,
                        ..l
                    },
                    l.upper_induced,
                ),
            ),
            (
                d.upper_tip_loss,
                fd(
                    &|v| LowerStationInput {
                        upper_tip_loss: v,
                        ..l
                    },
                    l.upper_tip_loss,
                ),
            ),
            (
                d.contraction,
                fd(&|v| LowerStationInput { contraction: v, ..l }, l.contraction),
            ),
        ];
        for (exact, fd) in checks {
            assert!(close(&exact, fd), "r_l {rl}: {exact:?} vs {fd:?}");
        }
        // Wherever it is given the upper rotor's data, the profile acts.
        assert!(d.upper_loading.offset != 0.0 && d.contraction.offset != 0.0);
    }
}

#[test]
fn stations_by_hand() {
    let u = upper(0.5, 0.4);
    let v = 0.01 + upstream_tube_weight(0.5, 1.0, 0.4) * 0.003 / (4.0 * 0.09);
    let got = BiotSavartCoupling.upper_station(&u);
    assert!((got.offset - 0.5 * v).abs() < 1e-15 && (got.radicand - v * v).abs() < 1e-15);
    let l = lower(0.5, 0.4);
    let v = 0.01 + slipstream_profile(0.5, 0.87, 0.4) * 0.004 / (4.0 * 0.07) / (0.87 * 0.87);
    let got = BiotSavartCoupling.lower_station(&l);
    assert!((got.offset - 0.5 * v).abs() < 1e-15 && (got.radicand - v * v).abs() < 1e-15);
    // Outside the upper wake it sees nothing of the upper rotor, as the
    // mean slipstream there is zero.
    assert!(!CoaxialCoupling::<f64>::samples_beyond_upper_wake(
        &BiotSavartCoupling
    ));
}

#[test]
fn prepared_partials_are_the_whole_models_in_tangent_numbers() {
    // The partials that evaluate each Biot-Savart factor once against the
    // whole model run in `Tangent` numbers, every input seeded in turn
    // (the generic path, which evaluates the tubes in every partial).
    use crate::traits::{lower_partials_by_tangents, upper_partials_by_tangents};
    let c = BiotSavartCoupling;
    let same = |a: &StationCoefficients<f64>, b: &StationCoefficients<f64>| {
        let near = |x: f64, y: f64| (x - y).abs() <= 1e-15 * (1.0 + x.abs());
        near(a.prefactor, b.prefactor) && near(a.offset, b.offset) && near(a.radicand, b.radicand)
    };
    // Each side's partials as a list, the upper's five and the lower's four.
    let upper_list = |p: UpperStationPartials<f64>| {
        vec![
            p.own_induced,
            p.lower_loading,
            p.lower_inflow,
            p.lower_tip_loss,
            p.contraction,
        ]
    };
    let lower_list = |p: LowerStationPartials<f64>| {
        vec![p.upper_loading, p.upper_induced, p.upper_tip_loss, p.contraction]
    };
    for (r, zeta) in [(0.0, 0.2), (0.3, 0.3), (0.86, 0.05), (0.95, 0.1), (1.2, 0.6)] {
        let (u, l) = (upper(r, zeta), lower(r, zeta));
        for (side, prepared, whole) in [
            (
                "upper",
                upper_list(c.upper_station_partials(&u)),
                upper_list(upper_partials_by_tangents(&c, &u)),
            ),
            (
                "lower",
                lower_list(c.lower_station_partials(&l)),
                lower_list(lower_partials_by_tangents(&c, &l)),
            ),
        ] {
            for (a, b) in prepared.iter().zip(&whole) {
                assert!(same(a, b), "{side} r {r} ζ {zeta}: {a:?} against {b:?}");
            }
        }
    }
}
