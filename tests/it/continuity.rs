//! Continuity of the coupled models in separation, lower tip radius and
//! grid, on the built-in `ramasamy` case (50 stations) for every coupling
//! model, with the default wake edge:
//!
//! (a) a Z/d sweep (801 points log-spaced 0.01..1, one warm-started sweep)
//!     at C_T 0.0099 and 0.005 trims everywhere and has no isolated jump in
//!     total C_P or θ_l ([`isolated_jumps`]: a step larger than 0.05 % of
//!     C_P, or 0.01° of θ_l, and larger than four times both neighbouring
//!     steps);
//! (b) a lower tip radius sweep 0.90..1.02 (241 points) at Z/d 0.1,
//!     C_T 0.0099: the same in C_P;
//! (c) 50 stations agree with 400 to 0.2 % in C_P and 0.05° in θ_l at a
//!     handful of Z/d;
//! (d) the exact sensitivities (`sensitivity::trimmed_point`) of C_P and
//!     θ_l by Z/d and by the lower tip radius agree to 5 % with central
//!     differences spanning several station widths (Z/d ± 0.004, tip
//!     ± 0.01) at fixed pseudo-random points.
//!
//! With the midpoint edge (`[coupling] wake_edge = "midpoint"`) the upper
//! wake's edge K_u r_tip,u is a step (each lower station inside or
//! outside); the continuous, area-weighted edge (`"area"`, the default) is
//! what these checks hold. `COAX_BEMT_TEST_WAKE_EDGE=midpoint` runs them on
//! the step edge, where they fail:
//!
//! ```sh
//! COAX_BEMT_TEST_WAKE_EDGE=midpoint cargo test --release --test it continuity::
//! ```
//!
//! `the_checks_fail_on_the_midpoint_edge` shows, on every run, that each
//! check can fail; `examples/continuity_baseline.rs` prints the numbers.

use crate::common::continuity::*;

// ---------------------------------------------------------------------------
// The jump detector itself.

/// A smooth curve with a step of `height` added from each index of `at` on.
fn staircase(n: usize, at: &[usize], height: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let x = i as f64 / (n - 1) as f64;
            let stairs = at.iter().filter(|&&k| i >= k).count() as f64;
            1.0 + 0.2 * x + 0.05 * (3.0 * x).sin() + height * stairs
        })
        .collect()
}

#[test]
fn the_detector_finds_every_stair_of_a_staircase() {
    // 201 points; the smooth part's steps are about 2e-3 of the value.
    let at = [17, 60, 61 + 40, 150, 199];
    let y = staircase(201, &at, 0.01);
    let found: Vec<usize> = isolated_jumps(&y, CP_FLOOR).iter().map(|j| j.index + 1).collect();
    assert_eq!(found, at, "the stairs");
    // Downward stairs, and a θ-like curve with an absolute floor.
    let down = staircase(201, &at, -0.01);
    assert_eq!(isolated_jumps(&down, CP_FLOOR).len(), at.len());
    let theta: Vec<f64> = staircase(201, &[100], 0.02).iter().map(|v| 10.0 * v).collect();
    let j = isolated_jumps(&theta, THETA_FLOOR);
    assert_eq!(j.len(), 1);
    assert_eq!(j[0].index, 99);
    assert!(j[0].step > 0.2 && j[0].step < 0.22, "{:?}", j[0]);
    // A stair at the very first step (one neighbour) is found too.
    assert_eq!(isolated_jumps(&staircase(50, &[1], 0.05), CP_FLOOR)[0].index, 0);
}

#[test]
fn the_detector_passes_smooth_curves_small_steps_and_crowded_steps() {
    // Smooth: a log-spaced power law, a curve through a minimum, a kink.
    let z = log_space(0.01, 1.0, 801);
    let power: Vec<f64> = z.iter().map(|z| 0.001 * (1.0 + 0.3 * z.powf(0.4))).collect();
    assert!(isolated_jumps(&power, CP_FLOOR).is_empty());
    let bowl: Vec<f64> = lin_space(-1.0, 1.0, 161).iter().map(|x| 2.0 + x * x).collect();
    assert!(isolated_jumps(&bowl, CP_FLOOR).is_empty());
    let kink: Vec<f64> = lin_space(-1.0, 1.0, 161).iter().map(|x| 5.0 + x.abs()).collect();
    assert!(isolated_jumps(&kink, THETA_FLOOR).is_empty());
    // A stair below the floor (0.04 % of the value) is not a jump.
    let small = staircase(201, &[100], 4e-4);
    let flat: Vec<f64> = small
        .iter()
        .enumerate()
        .map(|(i, v)| v - 1e-4 * i as f64 / 200.0)
        .collect();
    assert!(isolated_jumps(&flat, Floor::Relative(5e-4)).is_empty());
    // Steps no larger than four times their neighbours are not isolated:
    // noise, or a steep stretch.
    let steep: Vec<f64> = (0..100i32)
        .map(|i| 1.0 + 0.01 * (i - 39).clamp(0, 4) as f64)
        .collect();
    assert!(isolated_jumps(&steep, CP_FLOOR).is_empty());
    let noise: Vec<f64> = (0..100).map(|i| 1.0 + 0.002 * f64::from(i % 2)).collect();
    assert!(isolated_jumps(&noise, CP_FLOOR).is_empty());
}

// ---------------------------------------------------------------------------
// The checks, each returning what violates it (empty: it holds).

/// The Z/d sweep at one C_T: points that did not trim, isolated jumps in
/// C_P and in θ_l.
fn z_sweep_violations(model: &'static str, edge: Edge, ct: f64) -> Vec<String> {
    let case = Variant::new(model, edge).case();
    let swept = z_sweep(&case, ct, &log_space(0.01, 1.0, Z_POINTS));
    let mut out: Vec<String> = swept
        .failures
        .iter()
        .map(|(z, e)| format!("{model} C_T {ct}: not trimmed at Z/d {z:.5}: {e}"))
        .collect();
    let report = |what: &str, unit: &str, jumps: Vec<Jump>, scale: f64| {
        jumps
            .into_iter()
            .map(|j| {
                format!(
                    "{model} C_T {ct}: {what} jumps {:+.4}{unit} between Z/d {:.5} and {:.5} \
                     (neighbouring steps {:.2e}, {:.2e})",
                    j.step * scale,
                    swept.x[j.index],
                    swept.x[j.index + 1],
                    neighbour(&swept, what, j.index, -1),
                    neighbour(&swept, what, j.index, 1)
                )
            })
            .collect::<Vec<_>>()
    };
    let cp = swept.cp();
    let scale = 100.0 / cp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    out.extend(report(
        "C_P",
        " % (of the largest C_P)",
        isolated_jumps(&cp, CP_FLOOR),
        scale,
    ));
    let theta = swept.theta_lower_deg();
    out.extend(report("θ_l", "°", isolated_jumps(&theta, THETA_FLOOR), 1.0));
    out
}

/// The step next to step `i` (`side` −1 before, +1 after) of a sweep's C_P
/// or θ_l, for messages (NaN where there is none).
fn neighbour(s: &Swept, what: &str, i: usize, side: isize) -> f64 {
    let y = if what == "C_P" {
        s.cp()
    } else {
        s.theta_lower_deg()
    };
    let k = i as isize + side;
    if k < 0 || k as usize + 1 >= y.len() {
        return f64::NAN;
    }
    let k = k as usize;
    y[k + 1] - y[k]
}

/// The lower tip radius sweep: points that did not trim, isolated jumps in
/// C_P.
fn tip_sweep_violations(model: &'static str, edge: Edge) -> Vec<String> {
    let swept = tip_sweep(
        Variant::new(model, edge),
        CT,
        0.1,
        &lin_space(0.90, 1.02, TIP_POINTS),
    );
    let mut out: Vec<String> = swept
        .failures
        .iter()
        .map(|(r, e)| format!("{model}: not trimmed at lower tip radius {r:.4}: {e}"))
        .collect();
    let cp = swept.cp();
    out.extend(isolated_jumps(&cp, CP_FLOOR).into_iter().map(|j| {
        format!(
            "{model}: C_P jumps {:+.4} % between lower tip radius {:.4} and {:.4}",
            100.0 * j.relative,
            swept.x[j.index],
            swept.x[j.index + 1]
        )
    }));
    out
}

/// 50 stations against 400 at [`GRID_Z`]: C_P beyond 0.2 %, θ_l beyond
/// 0.05°.
fn grid_violations(model: &'static str, edge: Edge) -> Vec<String> {
    let coarse = z_sweep(&Variant::new(model, edge).case(), CT, &GRID_Z);
    let fine = z_sweep(&Variant::new(model, edge).stations(400).case(), CT, &GRID_Z);
    coarse.all_trimmed(&format!("{model}, 50 stations"));
    fine.all_trimmed(&format!("{model}, 400 stations"));
    let mut out = Vec::new();
    for ((z, c), f) in GRID_Z.iter().zip(&coarse.points).zip(&fine.points) {
        let dcp = (c.cp - f.cp) / f.cp;
        let dtheta = c.theta_lower_deg - f.theta_lower_deg;
        if dcp.abs() > 2e-3 || dtheta.abs() > 0.05 {
            out.push(format!(
                "{model} Z/d {z}: 50 stations against 400: C_P {:+.4} %, θ_l {dtheta:+.4}°",
                100.0 * dcp
            ));
        }
    }
    out
}

/// The exact sensitivities against the wide central differences: beyond
/// 5 % of the difference (and a floor far below every derivative here:
/// 1e-7 in C_P, 1e-3° in θ_l, per unit of the parameter, for the models
/// where C_P does not depend on Z/d at all).
fn sensitivity_violations(model: &'static str, edge: Edge) -> Vec<String> {
    let mut out = Vec::new();
    for at in sensitivity_points(SENSITIVITY_SEED, SENSITIVITY_POINTS) {
        let checks = match sensitivity_at(model, edge, at) {
            Ok(c) => c,
            Err(e) => {
                out.push(e);
                continue;
            }
        };
        for c in checks {
            let floor = if c.output == "cp" { 1e-7 } else { 1e-3 };
            if (c.exact - c.secant).abs() > 0.05 * c.secant.abs() + floor {
                out.push(format!(
                    "{model} C_T {:.5} Z/d {:.4} lower tip {:.4}: d {} / d {}: exact {:.5e}, \
                     central difference {:.5e} (ratio {:.4}){}",
                    c.ct,
                    c.z_over_d,
                    c.variant.lower_tip.unwrap_or(1.0),
                    c.output,
                    c.parameter,
                    c.exact,
                    c.secant,
                    c.ratio(),
                    if c.non_differentiable.is_empty() {
                        String::new()
                    } else {
                        format!("; non-differentiable: {:?}", c.non_differentiable)
                    }
                ));
            }
        }
    }
    out
}

/// The checks the default edge does not meet yet, by model and check,
/// with what was measured (docs/VALIDATION.md, "The wake's edge"). Their
/// tests hold that they still fail, so that one that starts to pass is
/// moved out of this list and held from then on.
const OPEN: [(&str, &str, &str); 3] = [
    (
        "vortex",
        "sensitivities",
        "d C_P / d lower tip radius 5.3 % from the central difference at C_T 0.00837, Z/d 0.42 (the other 15 within 1.2 %): C_P's slope along the lower tip radius swings with one lower station's period by 6 % of itself at 50 stations, 3.8 % at 100 and 2.3 % at 200 (with the other rotor's mean slipstream F λ_i it converges; with the blade's own λ_i it swung by about 10 % at any station count)",
    ),
    (
        "coplanar",
        "sensitivities",
        "along the lower tip radius, θ_l 5.7 % and C_P 4.1 % (with the upper station at the lower span's edge split; a factor 3.6-6.5 before): θ_l's slope a sawtooth with a step at each upper annulus boundary the lower tip passes: the lower stations sample the upper rotor, whose inflow jumps at the lower tip in the sharp model, through a cubic over four upper stations, one beyond the tip (the remedy is not settled; see docs/VALIDATION.md)",
    ),
    (
        "biot-savart",
        "sensitivities",
        "d θ_l / d Z/d at C_T 0.01192, Z/d 0.177: exact 7.4e-3 °/unit against the ±0.004 secant's 1.16e-2 (ratio 0.64; the other 15 within 3.3 %): the derivative crosses zero at Z/d 0.1777 and runs from +0.075 to −0.036 over the secant's span, so the wide secant is its mean there, not its value (a ±0.00025 secant gives 7.4e-3)",
    ),
];

/// Panics listing `violations` if there are any; for a check in [`OPEN`],
/// panics if there are none (it is met: move it out of the list).
fn assert_holds(what: &str, violations: Vec<String>) {
    let open = OPEN
        .iter()
        .find(|(model, check, _)| what.starts_with(&format!("{model}: {check}")));
    if let Some((_, _, measured)) = open {
        eprintln!("{what} (open: {measured}):\n{}", violations.join("\n"));
        assert!(
            !violations.is_empty(),
            "{what}: met, though listed as open ({measured}); take it out of OPEN"
        );
        return;
    }
    assert!(
        violations.is_empty(),
        "{what}: {} violations:\n{}",
        violations.len(),
        violations.join("\n")
    );
}

// ---------------------------------------------------------------------------
// The checks on the default edge, one test per model and check.

macro_rules! continuity_tests {
    ($($name:ident: $model:literal),* $(,)?) => {
        $(
            mod $name {
                use super::*;

                #[test]
                fn z_sweep_has_no_jumps() {
                    let edge = Edge::from_env();
                    let mut v = z_sweep_violations($model, edge, CT);
                    v.extend(z_sweep_violations($model, edge, CT_LIGHT));
                    assert_holds(concat!($model, ": Z/d sweep"), v);
                }

                #[test]
                fn lower_tip_radius_sweep_has_no_jumps() {
                    assert_holds(
                        concat!($model, ": lower tip radius sweep"),
                        tip_sweep_violations($model, Edge::from_env()),
                    );
                }

                #[test]
                fn fifty_stations_agree_with_four_hundred() {
                    assert_holds(concat!($model, ": grid"), grid_violations($model, Edge::from_env()));
                }

                #[test]
                fn sensitivities_agree_with_wide_central_differences() {
                    assert_holds(
                        concat!($model, ": sensitivities"),
                        sensitivity_violations($model, Edge::from_env()),
                    );
                }
            }
        )*
    };
}

continuity_tests! {
    paper: "paper",
    leishman: "leishman",
    independent: "independent",
    coplanar: "coplanar",
    vortex: "vortex",
    biot_savart: "biot-savart",
}

#[test]
fn every_model_is_checked() {
    // The test modules above cover `MODELS` (add a line there with a model).
    assert_eq!(
        MODELS,
        [
            "paper",
            "leishman",
            "independent",
            "coplanar",
            "vortex",
            "biot-savart"
        ]
    );
}

// ---------------------------------------------------------------------------
// The checks can fail: today's step edge (wake_edge = "midpoint", kept
// byte for byte) fails each of them on some model.

#[test]
fn the_checks_fail_on_the_midpoint_edge() {
    let edge = Edge::Midpoint;
    // (a) the paper's model: the edge crosses about a dozen lower-station
    // midpoints over the sweep.
    let a = z_sweep_violations("paper", edge, CT);
    assert!(a.iter().any(|v| v.contains("C_P jumps")), "(a): {a:?}");
    // (b) Leishman's model (one-way: only the wake edge moves C_P).
    let b = tip_sweep_violations("leishman", edge);
    assert!(b.iter().any(|v| v.contains("C_P jumps")), "(b): {b:?}");
    // (c) the vortex model, 0.36 % apart in C_P.
    let c = grid_violations("vortex", edge);
    assert!(!c.is_empty(), "(c): 50 and 400 stations agree");
    // (d) the paper's model: d C_P / d tip radius is the branch's, the
    // central difference crosses stairs.
    let d = sensitivity_violations("paper", edge);
    assert!(
        d.iter().any(|v| v.contains("d cp / d lower.tip_radius")),
        "(d): {d:?}"
    );
}

#[test]
fn the_default_edge_is_the_area_edge_and_the_midpoint_edge_differs() {
    // Where the edge sits between two lower midpoints the two edges differ.
    let (ct, z) = (CT, 0.1);
    let default = point(Variant::new("paper", Edge::Default), ct, z);
    let area = point(Variant::new("paper", Edge::Area), ct, z);
    let midpoint = point(Variant::new("paper", Edge::Midpoint), ct, z);
    assert_eq!(default, area, "the default edge is wake_edge = \"area\"");
    assert!(
        (area.cp - midpoint.cp).abs() > 1e-9 * area.cp,
        "area and midpoint agree: {area:?}"
    );
}

/// The upper station whose annulus the lower span's edge crosses is split
/// into its two parts: `coplanar`'s C_P along the lower tip radius has no
/// kink as the lower tip passes an upper annulus boundary (three of them
/// in 0.93-0.97 at 50 stations). Blended into one balance, the slope
/// jumped there from −5e-4 to +2e-3 (neighbouring secants 1.2e-3 apart);
/// split, the secants of 0.0005 steps stay within 1.5e-4 of each other.
#[test]
fn coplanar_has_no_kink_where_the_lower_tip_passes_an_upper_annulus_bound() {
    let tips = lin_space(0.93, 0.97, 81);
    let s = tip_sweep(Variant::new("coplanar", Edge::Default), 0.01192, 0.177, &tips);
    let cp = s.all_trimmed("coplanar, lower tip radius").cp();
    let slopes: Vec<f64> = (1..cp.len())
        .map(|i| (cp[i] - cp[i - 1]) / (tips[i] - tips[i - 1]))
        .collect();
    let worst = slopes.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    assert!(worst < 1.5e-4, "neighbouring secants of C_P differ by {worst:e}");
    // The slope itself stays of one sign and size (1e-4 to 2.5e-4 here).
    assert!(slopes.iter().all(|d| (0.5e-4..3e-4).contains(d)), "{slopes:?}");
}

/// Both solution methods split the upper station that the lower span's
/// edge crosses alike: on `coplanar` with the lower tip at 0.9555 R the
/// split moves C_Tu by 1.4e-5 (0.25 %) and C_P by 0.27 %, and the nested
/// solve agrees with Newton to its own convergence error (2.2e-8 in C_Tu
/// and 2e-5° in θ_l measured), far inside that (without the nested pass's
/// split, 1.4e-5 and 0.016°: the test fails).
#[test]
fn both_methods_split_the_upper_station_at_the_lower_tip_alike() {
    use coax_bemt::solve::CoaxialMethod;
    let case = Variant::new("coplanar", Edge::Default).lower_tip(0.9555).case();
    let trim = |method| {
        let mut s = case.settings;
        s.method = method;
        case.coaxial.trim(0.01192, 0.177, 0.0, &s).unwrap().solution
    };
    let (newton, nested) = (trim(CoaxialMethod::Newton), trim(CoaxialMethod::Nested));
    let dct = (newton.upper.ct - nested.upper.ct).abs();
    let dtheta = (newton.lower.collective_deg - nested.lower.collective_deg).abs();
    assert!(dct < 2e-7 && dtheta < 2e-4, "ΔC_Tu {dct:e}, Δθ_l {dtheta:e}°");
}

#[test]
fn vortex_slopes_along_the_lower_tip_radius_converge_with_the_stations() {
    // dC_P/dr_tip,l over 81 tip radii 0.92..0.96 at C_T 0.01096, Z/d
    // 0.1643: its swing about a cubic fit (the swing with one lower
    // station's period) measured 3.5 %, 2.0 % and 1.0 % at 50, 100 and 200
    // stations. With the other rotor's blade-local λ_i = T/(4Fλ) in place
    // of its annulus mean F λ_i it was 8.0 %, 10.3 % and 11.9 %, and this
    // test failed.
    let tips = lin_space(0.92, 0.96, 81);
    let swing = |stations| {
        let variant = Variant::new("vortex", Edge::from_env()).stations(stations);
        let o = tip_sweep(variant, 0.01096, 0.1643, &tips);
        o.all_trimmed("vortex, the lower tip radius sweep");
        slope_swing(&o.x, &o.cp())
    };
    let (coarse, fine) = (swing(50), swing(200));
    eprintln!("vortex: dC_P/dr_tip,l swings by {coarse:.2} % at 50 stations, {fine:.2} % at 200");
    assert!(
        fine < 0.5 * coarse && fine < 2.0,
        "{coarse} % at 50 stations, {fine} % at 200"
    );
}
