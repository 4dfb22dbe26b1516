use super::*;
use crate::traits::{Tangent, central_difference};
use std::f64::consts::FRAC_PI_2;

fn near(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + b.abs())
}

/// ∫₀^{π/2} f(θ) dθ by the midpoint rule: spectrally accurate for the
/// even, π-periodic integrands of the complete integrals.
fn quarter_period(f: impl Fn(f64) -> f64) -> f64 {
    let n = 4000;
    let h = FRAC_PI_2 / n as f64;
    (0..n).map(|i| f((i as f64 + 0.5) * h)).sum::<f64>() * h
}

#[test]
fn complete_integrals_match_known_values_and_their_definitions() {
    assert!(near(elliptic_k(0.0), FRAC_PI_2, 1e-15));
    assert!(near(elliptic_e(0.0), FRAC_PI_2, 1e-15));
    assert_eq!(elliptic_e(1.0), 1.0);
    // Abramowitz & Stegun table 17.1 at m = 1/2.
    assert!(near(elliptic_k(0.5), 1.854_074_677_301_372, 1e-15));
    assert!(near(elliptic_e(0.5), 1.350_643_881_047_675_5, 1e-15));
    for m in [1e-6, 0.01, 0.3, 0.5, 0.7, 0.9, 0.999, 1.0 - 1e-9] {
        // Legendre's relation E K' + E' K − K K' = π/2.
        let (k, e, k1, e1) = (
            elliptic_k(m),
            elliptic_e(m),
            elliptic_k(1.0 - m),
            elliptic_e(1.0 - m),
        );
        assert!(near(e * k1 + e1 * k - k * k1, FRAC_PI_2, 2e-14), "m = {m}");
        if m < 0.99 {
            let s = |t: f64| 1.0 - m * t.sin().powi(2);
            assert!(near(k, quarter_period(|t| 1.0 / s(t).sqrt()), 1e-13), "K({m})");
            assert!(near(e, quarter_period(|t| s(t).sqrt()), 1e-13), "E({m})");
        }
        // Π(0, m) = K, Π(m, m) = E/(1 − m), Π(n, 0) = π/(2√(1 − n)).
        assert!(near(elliptic_pi(0.0, m), k, 1e-14));
        assert!(near(elliptic_pi(m, m), e / (1.0 - m), 1e-13), "Π({m}, {m})");
        assert!(
            near(elliptic_pi(m, 0.0), FRAC_PI_2 / (1.0 - m).sqrt(), 1e-13),
            "Π({m}, 0)"
        );
    }
    for (n, m) in [(0.7, 0.4), (0.3, 0.9), (-0.5, 0.2), (0.95, 0.6)] {
        let direct = quarter_period(|t| {
            let s2 = t.sin().powi(2);
            1.0 / ((1.0 - n * s2) * (1.0 - m * s2).sqrt())
        });
        assert!(near(elliptic_pi(n, m), direct, 1e-13), "Π({n}, {m})");
    }
    // R_C(x, y) = arctan(√((y − x)/x))/√(y − x) for x < y.
    let (x, y) = (0.3f64, 1.7f64);
    assert!(near(
        carlson_rc(x, y),
        ((y - x) / x).sqrt().atan() / (y - x).sqrt(),
        1e-15
    ));
}

#[test]
fn bulirschs_integral_is_carlsons_k_e_and_pi_and_its_own_definition() {
    for m in [1e-9, 1e-6, 0.01, 0.3, 0.5, 0.7, 0.9, 0.999, 1.0 - 1e-9] {
        let kc = (1.0 - m).sqrt();
        assert!(
            near(bulirsch_cel(kc, 1.0, 1.0, 1.0), elliptic_k(m), 2e-15),
            "K({m})"
        );
        assert!(
            near(bulirsch_cel(kc, 1.0, 1.0, 1.0 - m), elliptic_e(m), 2e-15),
            "E({m})"
        );
        for n in [-3.0, -0.5, 0.0, 0.2, 0.7, 0.95, 0.999_999] {
            let pi = elliptic_pi(n, m);
            assert!(
                (bulirsch_cel(kc, 1.0 - n, 1.0, 1.0) - pi).abs() <= 4e-15 * pi,
                "Π({n}, {m})"
            );
        }
    }
    // Its definition by quadrature, a and b apart and p away from 1.
    for (kc, p, a, b) in [
        (0.3, 0.05, 2.0, -0.7),
        (0.9, 4.0, 0.5, 1.5),
        (0.05, 0.6, 1.0, 0.0),
    ] {
        let direct = quarter_period(|t| {
            let (c2, s2) = (t.cos().powi(2), t.sin().powi(2));
            (a * c2 + b * s2) / ((c2 + p * s2) * (c2 + kc * kc * s2).sqrt())
        });
        let tol = if kc < 0.1 { 1e-10 } else { 1e-13 };
        assert!(
            near(bulirsch_cel(kc, p, a, b), direct, tol),
            "cel({kc}, {p}, {a}, {b})"
        );
    }
    // Outside its domain: not finite, no panic, no endless loop.
    assert!(!bulirsch_cel(0.5, -1.0, 1.0, 1.0).is_finite());
    assert!(!bulirsch_cel(f64::NAN, 1.0, 1.0, 1.0).is_finite());
}

/// The tube's axial velocity by Carlson's K and Π, Branlard & Gaunaa's
/// form as written: the reference for the one-integral evaluation.
fn tube_by_carlson(r: f64, z: f64, big: f64, core: f64) -> f64 {
    let eps2 = core * core;
    let c = big * big - r * r - eps2;
    let plus = (big + r).powi(2) + eps2;
    let minus = (big - r).powi(2) + eps2;
    let step = if c == 0.0 { 0.0 } else { c / (plus * minus).sqrt() };
    let near = 0.5 * (0.5 + 0.5 * step);
    let n = 4.0 * r * big / plus;
    let m = 4.0 * r * big / (plus + z * z);
    let third = if c == 0.0 {
        0.0
    } else {
        c / plus * elliptic_pi(n, m)
    };
    near + z / (2.0 * std::f64::consts::PI * (plus + z * z).sqrt()) * (elliptic_k(m) + third)
}

#[test]
fn the_tube_in_one_bulirsch_integral_is_branlard_and_gaunaas_form() {
    // Branlard & Gaunaa's form evaluated in 40-digit arithmetic (mpmath's
    // ellipk and ellippi), near the wall and away from it: (r, z, ε, u/γ).
    let exact = [
        (1.03, -2.0, 0.0, 0.040_760_050_995_154_92),
        (1.03, 0.186, 0.0, -0.170_099_975_412_900_43),
        (0.97, 0.186, 0.01, 0.754_509_904_339_439_2),
        (1.03, 3.0, 0.05, 0.210_013_783_450_213_73),
        (0.97, -2.0, 0.0, 0.041_920_463_635_211_96),
        (0.9, -0.37, 0.05, 0.197_453_206_103_440_33),
        (0.2, 0.5, 0.05, 0.725_735_467_780_323_6),
        (1.0, -0.186, 0.05, 0.193_905_015_989_016_06),
    ];
    for (r, z, core, u) in exact {
        let got = tube_axial_velocity(r, z, 1.0, core);
        assert!((got - u).abs() < 1e-15, "({r}, {z}, {core}): {got} against {u}");
    }
    // Over a grid, the form as written with Carlson's K and Π, whose R_J
    // loses digits as n → 1 near the wall (to 1e-13 there).
    for core in [0.0, 0.01, 0.05] {
        for r in [0.0, 0.2, 0.6, 0.9, 0.97, 1.0, 1.03, 1.3, 2.5] {
            for z in [-2.0, -0.37, -0.05, 0.01, 0.186, 0.5, 3.0] {
                if core == 0.0 && r == 1.0 {
                    continue; // the singular wall: below
                }
                let (a, b) = (
                    tube_axial_velocity(r, z, 1.0, core),
                    tube_by_carlson(r, z, 1.0, core),
                );
                assert!((a - b).abs() < 2e-13, "({r}, {z}, {core}): {a} against {b}");
            }
        }
    }
    // The zero-core wall away from the disk: K(m) alone.
    let z = 0.3;
    let m = 4.0 / (4.0 + z * z);
    let wall = 0.25 + z / (2.0 * std::f64::consts::PI * (4.0f64 + z * z).sqrt()) * elliptic_k(m);
    assert!(near(tube_axial_velocity(1.0, z, 1.0, 0.0), wall, 1e-15));
}

#[test]
fn the_ring_on_its_axis_is_the_textbook_formula() {
    for z in [-2.0, -0.3, 0.0, 0.1, 1.0, 5.0] {
        for big in [0.5, 1.0, 1.3] {
            let exact = big * big / (2.0 * (big * big + z * z) * (big * big + z * z).sqrt());
            assert!(
                near(ring_axial_velocity(0.0, z, big, 0.0), exact, 1e-14),
                "z = {z}"
            );
            // The core: the ring at √(z² + ε²).
            let ze = (z * z + 0.01f64).sqrt();
            let cored = big * big / (2.0 * (big * big + ze * ze).powf(1.5));
            assert!(near(ring_axial_velocity(0.0, z, big, 0.1), cored, 1e-14));
        }
    }
}

#[test]
fn the_tube_on_its_axis_at_its_start_and_far_downstream() {
    for z in [-3.0, -0.186, 0.0, 0.4, 2.0] {
        let exact = 0.5 * (1.0 + z / (1.0f64 + z * z).sqrt());
        assert!(
            near(tube_axial_velocity(0.0, z, 1.0, 0.0), exact, 1e-14),
            "z = {z}"
        );
    }
    for r in [0.0, 0.3, 0.9, 0.999] {
        assert!(near(tube_axial_velocity(r, 0.0, 1.0, 0.0), 0.5, 1e-12));
        assert!(near(tube_axial_velocity(r, 1e7, 1.0, 0.0), 1.0, 1e-9), "r = {r}");
    }
    for r in [1.001, 1.5, 3.0] {
        assert!(tube_axial_velocity(r, 0.0, 1.0, 0.0).abs() < 1e-12, "r = {r}");
        assert!(tube_axial_velocity(r, 1e7, 1.0, 0.0).abs() < 1e-9, "r = {r}");
    }
    assert_eq!(tube_axial_velocity(1.0, 0.0, 1.0, 0.0), 0.25);
    // With a core the wall is smooth: the disk plane's step is Scully's
    // ½ (1 + c/√(PM)), ¼ (1 − ε/√(4R² + ε²)) on the wall.
    let eps = 0.05f64;
    let wall = 0.25 * (1.0 - eps / (4.0 + eps * eps).sqrt());
    assert!(near(tube_axial_velocity(1.0, 0.0, 1.0, eps), wall, 1e-15));
}

/// The velocity over the tube's far-wake value γ at (r, −Z) upstream of a
/// zero-core tube of radius 1, and its r²-weighted disk mean.
#[test]
fn upstream_of_the_tube_off_the_axis_as_in_the_issue() {
    let zeta = 0.186;
    let on_axis = tube_axial_velocity(0.0, -zeta, 1.0, 0.0);
    let at_09 = tube_axial_velocity(0.9, -zeta, 1.0, 0.0);
    // 3 ∫₀¹ u r² dr by the midpoint rule.
    let n = 20000;
    let mean = (0..n)
        .map(|i| {
            let r = (i as f64 + 0.5) / n as f64;
            tube_axial_velocity(r, -zeta, 1.0, 0.0) * r * r
        })
        .sum::<f64>()
        * 3.0
        / n as f64;
    eprintln!(
        "ζ = {zeta}: on axis {on_axis:.4}, at 0.9 R {at_09:.4}, disk mean / axis {:.4}",
        mean / on_axis
    );
    assert!((on_axis - 0.41).abs() < 0.005 && (at_09 - 0.27).abs() < 0.005);
    assert!((mean / on_axis - 0.77).abs() < 0.005);
}

/// ∫₀^∞ u_ring(r, z − s) ds by the midpoint rule in t, s = t/(1 − t).
fn ring_quadrature(r: f64, z: f64, big: f64, core: f64) -> f64 {
    let n = 200_000;
    (0..n)
        .map(|i| {
            let t = (i as f64 + 0.5) / n as f64;
            let s = t / (1.0 - t);
            ring_axial_velocity(r, z - s, big, core) / ((1.0 - t) * (1.0 - t))
        })
        .sum::<f64>()
        / n as f64
}

#[test]
fn the_tube_is_its_rings_integrated_along_the_axis() {
    for core in [0.0, 0.05] {
        for (r, z) in [
            (0.0, -0.3),
            (0.5, -0.186),
            (0.9, 0.4),
            (1.2, 0.2),
            (1.0, -0.1),
            (0.97, 1.0),
        ] {
            if core == 0.0 && r == 1.0 {
                continue;
            }
            let q = ring_quadrature(r, z, 1.0, core);
            let closed = tube_axial_velocity(r, z, 1.0, core);
            assert!(
                near(closed, q, 2e-6),
                "ε {core} (r, z) = ({r}, {z}): {closed} vs {q}"
            );
        }
    }
}

#[test]
fn finite_everywhere_and_smooth_across_the_wall_with_a_core() {
    let core = 0.05;
    for z in [-1.0, -0.01, 0.0, 1e-9, 0.01, 0.3, 10.0] {
        let mut last = tube_axial_velocity(0.0, z, 1.0, core);
        for i in 0..=400 {
            let r = i as f64 * 0.005;
            let u = tube_axial_velocity(r, z, 1.0, core);
            assert!(
                u.is_finite() && tube_axial_velocity(r, z, 1.0, 0.0).is_finite(),
                "({r}, {z})"
            );
            // No jump: steps of at most the core's smoothed step over Δr.
            assert!((u - last).abs() < 0.06, "({r}, {z}): {last} → {u}");
            last = u;
        }
    }
    // Far downstream the infinite cylinder's smoothed step ½ (1 + c/√(PM)),
    // c = R² − r² − ε², P = (R + r)² + ε², M = (R − r)² + ε²: about
    // ½ (1 + Δ/√(Δ² + ε²)) a distance Δ = R − r inside the wall.
    for r in [0.9, 0.99, 1.0, 1.01, 1.1] {
        let (c, p, m) = (
            1.0 - r * r - core * core,
            (1.0 + r) * (1.0 + r) + core * core,
            (1.0 - r) * (1.0 - r) + core * core,
        );
        let expected = 0.5 * (1.0 + c / (p * m).sqrt());
        assert!(
            near(tube_axial_velocity(r, 1e7, 1.0, core), expected, 1e-9),
            "r = {r}"
        );
    }
}

#[test]
fn derivatives_in_tangent_numbers_match_central_differences() {
    for (r, z) in [(0.0, -0.3), (0.5, 0.2), (1.0, 0.1), (1.0, 0.0), (1.3, -0.05)] {
        let lifted = tube_axial_velocity(
            Tangent::constant(r),
            Tangent::constant(z),
            Tangent::seeded(0.9, true),
            Tangent::constant(0.045),
        );
        let fd = central_difference(|big| tube_axial_velocity(r, z, big, 0.045), 0.9);
        assert!(
            near(lifted.slope, fd, 1e-6),
            "({r}, {z}): {} vs {fd}",
            lifted.slope
        );
        assert!(near(lifted.value, tube_axial_velocity(r, z, 0.9, 0.045), 1e-15));
    }
}
