//! Property tests over the design envelope. The default case count
//! keeps the suite within a few minutes on 2 cores; set
//! `COAX_BEMT_PROPTEST_CASES=1000` (or any count) for a longer run.

use coax_bemt::inflow::{IndependentCoupling, PaperCoupling, VortexCoupling};
use coax_bemt::models::{Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};
use coax_bemt::solve::CoaxialTrim;
use coax_bemt::wake::Landgrebe;
use coax_bemt::{CoaxialRotor, Real, SolveError, SolverSettings};
use proptest::prelude::*;

type Pair<T> = CoaxialRotor<T, LinearPolar<T>, PrandtlTipLoss, Landgrebe<T>, PaperCoupling<T>>;

/// A rotor design inside the documented envelope.
#[derive(Debug, Clone)]
struct Design {
    blades: usize,
    root_cutout: f64,
    chord_root: f64,
    chord_tip: f64,
    twist_deg: f64,
    stations: usize,
    ct: f64,
    z_over_d: f64,
    climb: f64,
}

fn design() -> impl Strategy<Value = Design> {
    (
        2usize..=6,
        0.05..0.3f64,
        0.03..0.15f64,
        prop_oneof![Just(None), (0.03..0.15f64).prop_map(Some)],
        -20.0..0.0f64,
        20usize..=200,
        0.002..0.02f64,
        0.02..2.0f64,
        prop_oneof![Just(0.0), 0.0..0.05f64],
    )
        .prop_map(
            |(blades, root_cutout, c0, c1, twist_deg, stations, ct, z_over_d, climb)| Design {
                blades,
                root_cutout,
                chord_root: c0,
                chord_tip: c1.unwrap_or(c0),
                twist_deg,
                stations,
                ct,
                z_over_d,
                climb,
            },
        )
}

fn pair<T: Real>(d: &Design, stations: usize) -> Pair<T> {
    let chord = if d.chord_tip == d.chord_root {
        Chord::Constant(T::constant(d.chord_root))
    } else {
        Chord::Linear {
            root: T::constant(d.chord_root),
            tip: T::constant(d.chord_tip),
        }
    };
    let rotor = || {
        RotorModel::new(
            RotorGeometry::new(RotorSpec {
                blades: d.blades,
                root_cutout: T::constant(d.root_cutout),
                tip_radius: T::one(),
                chord: chord.clone(),
                twist: Twist::Linear(T::constant(d.twist_deg)),
                stations,
            })
            .expect("the envelope holds valid rotors"),
            LinearPolar {
                lift_slope: T::constant(5.73),
                drag: [T::constant(0.0087), T::constant(-0.0216), T::constant(0.4)],
            },
            PrandtlTipLoss,
        )
    };
    CoaxialRotor::new(
        rotor(),
        rotor(),
        Landgrebe::default(),
        PaperCoupling::default(),
        T::constant(0.78),
    )
    .unwrap()
}

fn cases() -> u32 {
    std::env::var("COAX_BEMT_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(32)
}

fn finite_everywhere(p: &CoaxialTrim<f64>) -> bool {
    let s = &p.solution;
    let rotors = [&s.upper, &s.lower];
    let secs = [&s.upper_sections, &s.lower_sections];
    rotors.iter().all(|r| {
        [r.ct, r.cp, r.cp_induced, r.cp_profile, r.collective_deg]
            .iter()
            .all(|x| x.is_finite())
    }) && secs.iter().all(|c| {
        c.dct_dr
            .iter()
            .chain(&c.inflow)
            .chain(&c.alpha_deg)
            .chain(&c.tip_loss)
            .all(|x| x.is_finite())
    }) && [s.ku, s.kl].iter().all(|x| x.is_finite())
        && p.losses.kappa_sep.is_some_and(f64::is_finite)
        && p.losses.kappa_int.is_some_and(f64::is_finite)
}

/// Errors that an honest solver may return inside the envelope: it could not
/// converge and says why. Input errors would be a bug in the envelope.
/// How far each rotor's distribution dC_T/dr, integrated over its equal
/// annuli, is from its C_T (the larger of the two): with the default
/// area edge a split station's dC_T/dr is its two parts' mean, so the
/// distributions integrate to C_T there too.
fn integration_gap(p: &CoaxialTrim<f64>) -> f64 {
    let s = &p.solution;
    [(&s.upper_sections, s.upper.ct), (&s.lower_sections, s.lower.ct)]
        .iter()
        .map(|(sec, ct)| (sec.dct_dr.iter().sum::<f64>() * (sec.r[1] - sec.r[0]) - ct).abs())
        .fold(0.0, f64::max)
}

fn acceptable(e: &SolveError) -> bool {
    !matches!(e, SolveError::Input(_))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn trims_are_finite_and_trimmed_or_say_why(d in design()) {
        let p = pair::<f64>(&d, d.stations);
        match p.trim(d.ct, d.z_over_d, d.climb, &SolverSettings::default()) {
            Ok(t) => {
                prop_assert!(finite_everywhere(&t));
                let (u, l) = (&t.solution.upper, &t.solution.lower);
                prop_assert!((u.cp - l.cp).abs() < 1e-8, "torque {} vs {}", u.cp, l.cp);
                prop_assert!((u.ct + l.ct - d.ct).abs() < 1e-8);
                prop_assert!(t.solution.ku >= 0.78 && t.solution.ku <= 1.0);
                prop_assert!(integration_gap(&t) < 1e-13, "{:e}", integration_gap(&t));
            }
            Err(e) => prop_assert!(acceptable(&e), "{e}"),
        }
    }

    #[test]
    fn the_vortex_coupling_trims_where_the_paper_model_does_or_says_why(d in design()) {
        // The vortex-theory coupling over the same envelope, with
        // default settings (Newton, the nested solve as its fallback): where
        // the paper's model trims, it trims too, finite and trimmed, or ends
        // in a typed convergence error. Not every time: of 1000 designs drawn
        // from this envelope (all trimmed by the paper's model) it trimmed 997
        // from the cold start; the 3 others (Z/d 0.08-0.23, C_T 0.005-0.014)
        // were trimmed by a sweep warm-started from Z/d = 0.3 in 2 cases.
        let p = pair::<f64>(&d, d.stations);
        let s = SolverSettings::default();
        if p.trim(d.ct, d.z_over_d, d.climb, &s).is_ok() {
            let q = CoaxialRotor::new(p.upper.clone(), p.lower.clone(), Landgrebe::default(), VortexCoupling, 0.78).unwrap();
            match q.trim(d.ct, d.z_over_d, d.climb, &s) {
                Ok(t) => {
                    prop_assert!(finite_everywhere(&t));
                    let (u, l) = (&t.solution.upper, &t.solution.lower);
                    prop_assert!((u.cp - l.cp).abs() < 1e-8, "torque {} vs {}", u.cp, l.cp);
                    prop_assert!((u.ct + l.ct - d.ct).abs() < 1e-8);
                    prop_assert!(t.solution.ku >= 0.78 && t.solution.ku <= 1.0);
                    prop_assert!(integration_gap(&t) < 1e-13, "{:e}", integration_gap(&t));
                }
                Err(e) => prop_assert!(acceptable(&e), "{e}"),
            }
        }
    }

    #[test]
    fn contraction_is_non_increasing_along_a_sweep(d in design()) {
        let p = pair::<f64>(&d, d.stations.min(60));
        let z = [0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6];
        let s = p.sweep(d.ct, d.climb, &z, &SolverSettings::default()).unwrap();
        for w in s.points.windows(2) {
            prop_assert!(w[1].solution.ku <= w[0].solution.ku + 1e-12,
                "K_u {} at Z/d {} then {} at {}", w[0].solution.ku, w[0].solution.z_over_d,
                w[1].solution.ku, w[1].solution.z_over_d);
        }
        for pt in &s.points {
            prop_assert!(pt.solution.ku >= 0.78 && pt.solution.ku <= 1.0);
        }
    }

    #[test]
    fn the_large_separation_limit_exists(d in design()) {
        let p = pair::<f64>(&d, d.stations.min(60));
        let s = SolverSettings::default();
        if let (Ok(a), Ok(b)) = (p.trim(d.ct, 2.0, d.climb, &s), p.trim(d.ct, 4.0, d.climb, &s)) {
            for (x, y) in [
                (a.solution.upper.collective_deg, b.solution.upper.collective_deg),
                (a.solution.lower.collective_deg, b.solution.lower.collective_deg),
                (a.solution.upper.ct, b.solution.upper.ct),
                (a.solution.upper.cp, b.solution.upper.cp),
            ] {
                prop_assert!(((x - y) / y).abs() < 1e-6, "{x} vs {y}");
            }
        }
    }

    #[test]
    fn independent_rotors_far_apart_are_isolated_rotors(d in design()) {
        // Where the theory says the pair tends to isolated rotors (no
        // interaction), the upper rotor at Z/d = 4 is the isolated rotor at
        // the same collective.
        let p = pair::<f64>(&d, d.stations.min(60));
        let q = CoaxialRotor::new(p.upper.clone(), p.lower.clone(), Landgrebe::default(), IndependentCoupling, 0.78).unwrap();
        let s = SolverSettings::default();
        if let Ok(t) = q.trim(d.ct, 4.0, d.climb, &s) {
            let theta = t.solution.upper.collective_deg.to_radians();
            let iso = q.upper.solve_isolated(theta, d.climb, &s).unwrap();
            prop_assert!((t.solution.upper.ct - iso.performance.ct).abs() < 1e-9 * (1.0 + iso.performance.ct.abs()) + 1e-12);
            prop_assert!((t.solution.upper.cp - iso.performance.cp).abs() < 1e-9);
        }
    }

    #[test]
    fn the_paper_model_far_apart_departs_from_the_isolated_rotor(d in design()) {
        // contract §6 keeps P_u = K_t² and the A λ_il term at every separation,
        // so the paper's upper rotor does not tend to the isolated rotor
        // (docs/MODEL.md, finding 3). Measured over the envelope: at the same
        // collective it carries between −8 % and 101 % of the isolated
        // thrust; the property pins that band.
        let p = pair::<f64>(&d, d.stations.min(60));
        let s = SolverSettings::default();
        if let Ok(t) = p.trim(d.ct, 4.0, d.climb, &s) {
            let theta = t.solution.upper.collective_deg.to_radians();
            let iso = p.upper.solve_isolated(theta, d.climb, &s).unwrap();
            let ratio = t.solution.upper.ct / iso.performance.ct;
            prop_assert!(ratio > -0.15 && ratio < 1.02, "C_T ratio {ratio}");
        }
    }

    #[test]
    fn f32_agrees_with_f64(d in design()) {
        let n = d.stations.min(80);
        let a = pair::<f64>(&d, n).trim(d.ct, d.z_over_d, d.climb, &SolverSettings::default());
        let b = pair::<f32>(&d, n).trim(d.ct as f32, d.z_over_d as f32, d.climb as f32, &SolverSettings::default());
        if let (Ok(a), Ok(b)) = (a, b) {
            for (x, y) in [
                (a.solution.upper.collective_deg, b.solution.upper.collective_deg as f64),
                (a.solution.lower.collective_deg, b.solution.lower.collective_deg as f64),
                (a.solution.upper.cp, b.solution.upper.cp as f64),
                (a.solution.upper.ct, b.solution.upper.ct as f64),
            ] {
                prop_assert!(((x - y) / x).abs() < 1e-3, "f64 {x} vs f32 {y}");
            }
        }
    }

    #[test]
    fn refining_the_stations_converges(d in design()) {
        // At fixed collectives (those trimmed at N stations), so that only
        // the discretisation changes. Successive changes need not shrink at
        // every doubling on coarse grids: the tip-loss boundary layer, the
        // no-root kink of a washed-out tip and, on the coaxial lower rotor,
        // the inflow jump at the wake edge r_l = K_u r_tip (eq. 19's two
        // branches) make the error change sign (docs/MODEL.md, finding 4).
        // What must hold is first-order convergence: the distance to the 16N
        // solution is within C_P / M at M = N, 2N and 4N stations, and it
        // shrinks from N to 4N unless it was already below C_P / (16 N).
        let s = SolverSettings::default();
        let n = 20 + d.stations % 30;
        let check = |cp: &dyn Fn(usize) -> Option<f64>| -> Result<(), TestCaseError> {
            let (Some(a), Some(b), Some(c), Some(fine)) = (cp(n), cp(2 * n), cp(4 * n), cp(16 * n)) else {
                return Ok(());
            };
            for (m, x) in [(n, a), (2 * n, b), (4 * n, c)] {
                prop_assert!((x - fine).abs() <= fine / m as f64, "C_P {x} at N = {m}, {fine} at {}", 16 * n);
            }
            prop_assert!((c - fine).abs() < (a - fine).abs() || (a - fine).abs() < fine / (16 * n) as f64,
                "C_P {a} (N = {n}), {c} (4N), {fine} (16N)");
            Ok(())
        };
        if let Ok(t) = pair::<f64>(&d, n).upper.trim_isolated(d.ct / 2.0, d.climb, &s) {
            let theta = t.performance.collective_deg.to_radians();
            check(&|k| pair::<f64>(&d, k).upper.solve_isolated(theta, d.climb, &s).ok().map(|t| t.performance.cp))?;
        }
        if let Ok(t) = pair::<f64>(&d, n).trim(d.ct, d.z_over_d, d.climb, &s) {
            let th = [t.solution.upper.collective_deg.to_radians(), t.solution.lower.collective_deg.to_radians()];
            check(&|k| {
                pair::<f64>(&d, k).solve_at_collectives(th, d.z_over_d, d.climb, &s).ok().map(|t| t.upper.cp + t.lower.cp)
            })?;
        }
    }
}
