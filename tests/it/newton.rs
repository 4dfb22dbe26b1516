//! The monolithic Newton solve: its exact Jacobian against central
//! differences, and its solution against the reference nested solve, for
//! every built-in coupling, wake, tip-loss model and both polar kinds; the
//! fallback; `[trim] solver = "newton"`.

use coax_bemt::case::{Case, CaseFile};
use coax_bemt::formulation::TrimTarget;
use coax_bemt::formulation::monolithic::MonolithicResidual;
use coax_bemt::inflow::BiotSavartCoupling;
use coax_bemt::solve::{CoaxialMethod, SolvedBy};
use coax_bemt::traits::Residual;

const POLAR: &str = "validation/data/airfoils/naca0012v2.txt";

/// The built-in Ramasamy case at 24 stations with the given model keys
/// spliced in (TOML lines under `[rotor]` and `[coupling]`).
fn case(rotor: &str, coupling: &str, airfoil: &str) -> Case {
    let text = format!(
        "[rotor]\nblades = 3\nroot_cutout = 0.191\nchord = 0.088\ntwist_deg = {twist}\nstations = 24\n{rotor}\n\
         [rotor.airfoil]\n{airfoil}\n[coupling]\n{coupling}\n[operating]\nct = 0.012\nz_over_d = 0.25\n",
        twist = if rotor.contains("twist") { "" } else { "-8.0" },
    );
    let text = text.replace("twist_deg = \n", "");
    let file = CaseFile::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    file.build_in(Some(dir)).unwrap_or_else(|e| panic!("{e}"))
}

const LINEAR: &str = "kind = \"linear\"\nlift_slope = 5.73\ncd = [0.0087, -0.0216, 0.4]";

fn combinations() -> Vec<(String, Case)> {
    let table = format!("kind = \"table\"\nfile = \"{POLAR}\"");
    let mut out = Vec::new();
    for coupling in [
        "model = \"paper\"",
        "model = \"paper\"\nupper_prefactor = \"kl2\"",
        "model = \"leishman\"",
        "model = \"independent\"",
        "model = \"coplanar\"",
        "model = \"vortex\"",
        "model = \"vortex\"\nwake = \"ideal\"",
        "model = \"biot-savart\"",
        "model = \"paper\"\nwake = \"ideal\"",
        "model = \"paper\"\nwake = { constant = 0.85 }",
    ] {
        out.push((
            coupling.replace('\n', ", "),
            case("tip_loss = \"prandtl\"", coupling, LINEAR),
        ));
    }
    out.push((
        "prandtl-tip-root".into(),
        case("tip_loss = \"prandtl-tip-root\"", "", LINEAR),
    ));
    out.push(("no tip loss".into(), case("tip_loss = \"none\"", "", LINEAR)));
    out.push(("table polar".into(), case("tip_loss = \"prandtl\"", "", &table)));
    out.push((
        "ideal twist".into(),
        case("tip_loss = \"prandtl\"\ntwist_deg = \"ideal\"", "", LINEAR),
    ));
    out
}

fn nested(c: &Case) -> coax_bemt::solve::CoaxialTrim<f64> {
    let mut s = c.settings;
    s.method = CoaxialMethod::Nested;
    c.coaxial.trim(0.012, 0.25, 0.0, &s).unwrap()
}

/// The monolithic unknowns of a trimmed point, moved off the solution by up
/// to 1 % so that every term of the Jacobian is exercised.
fn off_solution(t: &coax_bemt::solve::CoaxialTrim<f64>) -> Vec<f64> {
    let sol = &t.solution;
    let mut x: Vec<f64> = sol.upper_sections.inflow.clone();
    x.extend_from_slice(&sol.lower_sections.inflow);
    x.push(sol.upper.collective_deg.to_radians());
    x.push(sol.lower.collective_deg.to_radians());
    for (i, v) in x.iter_mut().enumerate() {
        *v *= 1.0 + 0.01 * ((i as f64) * 0.7).sin();
    }
    x
}

/// The largest |J − J_fd| / (|J_fd| + 1e-4 max|J|), J_fd by central
/// differences at h = 1e-7 (their rounding is ≈ ε |R| / h ≈ 1e-10) or at
/// h = 1e-6, the smaller: the Biot-Savart model's lower rows amplify the
/// rounding of K_u by ∂λ_ext/∂K_u ≈ λ_i/ε (its steep profile across the
/// wake's wall), 4e-5 at h = 1e-7, 2e-6 at h = 1e-6.
fn jacobian_error<R: Residual<f64>>(r: &mut R, x: &[f64]) -> f64 {
    jacobian_error_at(r, x, 1e-7).min(jacobian_error_at(r, x, 1e-6))
}

fn jacobian_error_at<R: Residual<f64>>(r: &mut R, x: &[f64], h: f64) -> f64 {
    let n = x.len();
    let (mut f, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
    assert!(r.evaluate_with_jacobian(x, &mut f, &mut jac).unwrap());
    let scale = jac.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    let mut worst = 0.0f64;
    for col in 0..n {
        let mut xp = x.to_vec();
        xp[col] += h;
        r.evaluate(&xp, &mut fp).unwrap();
        xp[col] -= 2.0 * h;
        r.evaluate(&xp, &mut fm).unwrap();
        for row in 0..n {
            let fd = (fp[row] - fm[row]) / (2.0 * h);
            worst = worst.max((jac[row * n + col] - fd).abs() / (fd.abs() + 1e-4 * scale));
        }
    }
    worst
}

#[test]
fn exact_jacobian_matches_central_differences_for_every_model() {
    for (name, c) in combinations() {
        let x = off_solution(&nested(&c));
        let mut r = MonolithicResidual::trimmed(&c.coaxial, TrimTarget::TorqueBalance, 0.012, 0.25, 0.0);
        let e = jacobian_error(&mut r, &x);
        eprintln!("{name:40} worst Jacobian error {e:.2e}");
        assert!(e < 1e-5, "{name}: worst relative Jacobian error {e:e}");
    }
}

#[test]
fn newton_and_the_nested_solve_agree_for_every_model() {
    for (name, c) in combinations() {
        let reference = nested(&c);
        let mut s = c.settings;
        s.method = CoaxialMethod::Newton;
        let newton = c
            .coaxial
            .trim(0.012, 0.25, 0.0, &s)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(newton.trim.solved_by, SolvedBy::Newton);
        let (a, b) = (&reference.solution, &newton.solution);
        // The nested solve stops at the paper's thresholds (|ΔC_T| < 7e-10
        // per sweep, ‖F‖ < 1e-8), Newton at ‖R‖ < 1e-11: they agree to the
        // nested solve's own error (largest for the thrust split of the
        // coplanar pair, whose two rotors are nearly interchangeable:
        // 1.1e-6 measured; 1.2e-6 in C_P for the kl2 pair, whose coupling
        // iteration takes 135 sweeps).
        let dtheta = (a.upper.collective_deg - b.upper.collective_deg)
            .abs()
            .max((a.lower.collective_deg - b.lower.collective_deg).abs());
        let dcp = ((a.upper.cp + a.lower.cp) - (b.upper.cp + b.lower.cp)).abs() / (a.upper.cp + a.lower.cp);
        let dct = (a.upper.ct - b.upper.ct).abs() / a.upper.ct;
        eprintln!(
            "{name:40} Newton {} it, nested {} it / {} sweeps; Δθ {dtheta:.1e}°, ΔC_P/C_P {dcp:.1e}, ΔC_Tu/C_Tu {dct:.1e}",
            newton.trim.iterations, reference.trim.iterations, reference.trim.coupling_sweeps
        );
        assert!(
            dtheta < 1e-4 && dcp < 2e-6 && dct < 1e-5,
            "{name}: Δθ {dtheta}, ΔC_P {dcp}, ΔC_T {dct}"
        );
        // Newton's own trim equations hold to its tolerance.
        assert!((b.upper.cp - b.lower.cp).abs() < 1e-11);
        assert!((b.upper.ct + b.lower.ct - 0.012).abs() < 1e-11);
        assert!(
            newton.trim.iterations <= 15,
            "{name}: {} iterations",
            newton.trim.iterations
        );
    }
}

#[test]
fn newton_takes_over_where_the_coupling_iteration_does_not_settle() {
    let c = case("tip_loss = \"prandtl\"", "", LINEAR);
    // Three sweeps cannot settle the coupling: the nested solve fails.
    let mut s = c.settings;
    s.coupling.max_sweeps = 3;
    s.method = CoaxialMethod::Nested;
    assert!(c.coaxial.trim(0.012, 0.25, 0.0, &s).is_err());
    s.method = CoaxialMethod::NestedThenNewton;
    let fallback = c.coaxial.trim(0.012, 0.25, 0.0, &s).unwrap();
    assert_eq!(fallback.trim.solved_by, SolvedBy::NewtonFallback);
    let reference = nested(&c);
    let d = (fallback.solution.upper.collective_deg - reference.solution.upper.collective_deg).abs();
    assert!(d < 1e-4, "{d}");
    // And at prescribed collectives.
    let theta = [
        reference.solution.upper.collective_deg.to_radians(),
        reference.solution.lower.collective_deg.to_radians(),
    ];
    let at = c.coaxial.at_collectives(theta, 0.25, 0.0, &s).unwrap();
    assert_eq!(at.trim.solved_by, SolvedBy::NewtonFallback);
    assert!((at.solution.upper.ct - reference.solution.upper.ct).abs() < 1e-8);
}

#[test]
fn a_newton_sweep_matches_the_nested_sweep() {
    let c = case("tip_loss = \"prandtl\"", "", LINEAR);
    let z = [0.02, 0.1, 0.5, 1.0];
    let mut s = c.settings;
    s.method = CoaxialMethod::Nested;
    let a = c.coaxial.sweep(0.012, 0.0, &z, &s).unwrap();
    s.method = CoaxialMethod::Newton;
    let b = c.coaxial.sweep(0.012, 0.0, &z, &s).unwrap();
    assert!(
        a.failures.is_empty() && b.failures.is_empty(),
        "{:?} {:?}",
        a.failures,
        b.failures
    );
    for (p, q) in a.points.iter().zip(&b.points) {
        let d = (p.solution.lower.collective_deg - q.solution.lower.collective_deg).abs();
        assert!(d < 1e-4, "Z/d {}: {d}", p.solution.z_over_d);
        eprintln!(
            "Z/d {}: warm Newton {} iterations",
            q.solution.z_over_d, q.trim.iterations
        );
        assert!(
            q.trim.iterations <= 10,
            "warm Newton: {} iterations",
            q.trim.iterations
        );
    }
}

#[test]
fn the_structured_newton_step_equals_the_dense_one() {
    use coax_bemt::{CoaxialRotor, cases};
    // Equal grids, and unequal ones (20 upper, 33 lower stations) whose
    // Schur band is wider.
    let equal = cases::ramasamy::<f64>(24).unwrap();
    let a = cases::ramasamy::<f64>(20).unwrap();
    let b = cases::ramasamy::<f64>(33).unwrap();
    let unequal = CoaxialRotor::new(a.upper.clone(), b.lower.clone(), a.wake, a.coupling, 0.78).unwrap();
    for (name, pair, ct, z) in [
        ("equal", &equal, 0.012, 0.25),
        ("equal, close", &equal, 0.014, 0.02),
        ("unequal", &unequal, 0.012, 0.25),
    ] {
        let s = coax_bemt::SolverSettings {
            method: CoaxialMethod::Nested,
            ..Default::default()
        };
        let x = off_solution(&pair.trim(ct, z, 0.0, &s).unwrap());
        let n = x.len();
        let mut r = MonolithicResidual::trimmed(pair, TrimTarget::TorqueBalance, ct, z, 0.0);
        let (mut f, mut step) = (vec![0.0; n], vec![0.0; n]);
        assert!(
            r.evaluate_with_step(&x, &mut f, &mut step, 0.0).unwrap(),
            "{name}: structured step refused"
        );
        let mut jac = vec![0.0; n * n];
        let mut f2 = vec![0.0; n];
        assert!(r.evaluate_with_jacobian(&x, &mut f2, &mut jac).unwrap());
        assert_eq!(f, f2);
        assert!(coax_bemt::trim::invert_in_place(n, &mut jac));
        let scale = step.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            let dense = -(0..n).map(|k| jac[i * n + k] * f[k]).sum::<f64>();
            assert!(
                (dense - step[i]).abs() <= 1e-9 * scale,
                "{name}: entry {i}: dense {dense} structured {}",
                step[i]
            );
        }
    }
}

/// The 128 corners of the property tests' envelope (docs/ROBUSTNESS.md),
/// 20 stations: how many each method trims. Every `Ok` must be trimmed.
#[test]
fn the_fallback_trims_envelope_corners_the_nested_solve_cannot() {
    use coax_bemt::inflow::PaperCoupling;
    use coax_bemt::models::{
        Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist,
    };
    use coax_bemt::wake::Landgrebe;
    use coax_bemt::{CoaxialRotor, SolverSettings};
    let mut counts = [0usize; 4];
    let mut rescued = Vec::new();
    for bits in 0..128u32 {
        let pick = |k: u32, a: f64, b: f64| if bits >> k & 1 == 0 { a } else { b };
        let geometry = RotorGeometry::new(RotorSpec {
            blades: pick(0, 2.0, 6.0) as usize,
            root_cutout: pick(1, 0.05, 0.3),
            tip_radius: 1.0,
            chord: Chord::Constant(pick(2, 0.03, 0.15)),
            twist: Twist::Linear(pick(3, -20.0, 0.0)),
            stations: 20,
        })
        .unwrap();
        let polar = LinearPolar {
            lift_slope: 5.73,
            drag: [0.0087, -0.0216, 0.4],
        };
        let rotor = RotorModel::new(geometry, polar, PrandtlTipLoss);
        let pair = CoaxialRotor::new(
            rotor.clone(),
            rotor,
            Landgrebe::default(),
            PaperCoupling::default(),
            0.78,
        )
        .unwrap();
        let (ct, z, climb) = (pick(4, 0.002, 0.02), pick(5, 0.02, 2.0), pick(6, 0.0, 0.05));
        let mut ok = [false; 4];
        for (m, method) in [
            CoaxialMethod::Nested,
            CoaxialMethod::NestedThenNewton,
            CoaxialMethod::Newton,
            CoaxialMethod::NewtonThenNested,
        ]
        .into_iter()
        .enumerate()
        {
            let s = SolverSettings {
                method,
                ..SolverSettings::default()
            };
            if let Ok(t) = pair.trim(ct, z, climb, &s) {
                let (u, l) = (&t.solution.upper, &t.solution.lower);
                assert!(
                    (u.cp - l.cp).abs() < 1e-8 && (u.ct + l.ct - ct).abs() < 1e-8,
                    "corner {bits}"
                );
                assert!(t.solution.is_finite());
                ok[m] = true;
                counts[m] += 1;
            }
        }
        if ok[1] && !ok[0] {
            rescued.push(bits);
        }
        // A fallback never loses a point its first solve trims, and the
        // default trims whatever either solve trims.
        assert!(!ok[0] || ok[1], "corner {bits}");
        assert!(!(ok[0] || ok[2]) || ok[3], "corner {bits}");
    }
    eprintln!(
        "trimmed of 128: nested {}, nested then Newton {}, Newton {}, Newton then nested (default) {}; \
         rescued corners {rescued:?}",
        counts[0], counts[1], counts[2], counts[3]
    );
    assert!(counts[1] > counts[0], "the fallback rescues some corner");
    // Regression snapshot (measured when the fallbacks landed): every corner.
    assert_eq!(counts[1], 128);
    assert_eq!(counts[3], 128);
}

/// The isolated rotor's bordered Newton system: its exact
/// Jacobian against central differences, its O(N) step against the dense
/// inverse, and its trim against the Broyden trim over full station solves
/// (the method of `CoaxialMethod::Nested`), for every tip-loss model, both
/// polar kinds, hover and climb.
#[test]
fn the_isolated_newton_trim_agrees_with_the_broyden_trim() {
    use coax_bemt::formulation::isolated::IsolatedSystem;
    let mut worst = [0.0f64; 4];
    for (name, c) in combinations() {
        let rotor = &c.coaxial.upper;
        for (ct, climb) in [(0.006, 0.0), (0.003, 0.0), (0.007, 0.04)] {
            let mut s = c.settings;
            s.method = CoaxialMethod::Nested;
            let broyden = rotor.trim_isolated(ct, climb, &s).unwrap();
            s.method = CoaxialMethod::default();
            let newton = rotor.trim_isolated(ct, climb, &s).unwrap();
            let dtheta = (newton.performance.collective_deg - broyden.performance.collective_deg).abs();
            let dct = (newton.performance.ct - ct).abs();
            let dcp = ((newton.performance.cp - broyden.performance.cp) / broyden.performance.cp).abs();
            // Broyden stops at |C_T − C_T,req| < 1e-8: its collective is
            // that far off, about 1e-8 / (dC_T/dθ ≈ 0.03) rad ≈ 2e-5°.
            assert!(dtheta < 1e-4, "{name} {ct} {climb}: Δθ {dtheta}°");
            assert!(dct < 1e-11, "{name}: |C_T − C_T,req| = {dct}");
            assert!(dcp < 1e-5, "{name}: C_P relative {dcp}");
            worst[0] = worst[0].max(dtheta);
            worst[1] = worst[1].max(dcp);
            // Off the solution: the Jacobian and the bordered step.
            let mut x: Vec<f64> = newton.sections.inflow.iter().map(|v| v * 1.05).collect();
            x.push(newton.performance.collective_deg.to_radians() + 0.01);
            let mut r = IsolatedSystem::new(rotor, ct, climb);
            let e = jacobian_error(&mut r, &x);
            assert!(e < 1e-5, "{name}: Jacobian error {e}");
            worst[2] = worst[2].max(e);
            let n = x.len();
            let (mut f, mut step) = (vec![0.0; n], vec![0.0; n]);
            assert!(r.evaluate_with_step(&x, &mut f, &mut step, 0.0).unwrap());
            let mut jac = vec![0.0; n * n];
            r.evaluate_with_jacobian(&x, &mut f, &mut jac).unwrap();
            assert!(coax_bemt::trim::invert_in_place(n, &mut jac));
            let scale = step.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..n {
                let dense = -(0..n).map(|k| jac[i * n + k] * f[k]).sum::<f64>();
                let d = (dense - step[i]).abs() / scale;
                assert!(d <= 1e-9, "{name}: entry {i}: dense {dense} bordered {}", step[i]);
                worst[3] = worst[3].max(d);
            }
        }
    }
    eprintln!(
        "isolated Newton vs Broyden: worst Δθ {:.1e}°, C_P {:.1e}; Jacobian error {:.1e}; step {:.1e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

/// The default Newton tolerance's own error (docs/MODEL.md, "How far the
/// default solve is from the root"): each built-in case's first point
/// solved at the default ‖R‖₂ < 1e-11 against the same point driven to the
/// residual's noise floor (`solver.newton_tolerance = 1e-15`, raised to
/// that floor). Measured: C_T, C_P and collectives within
/// 1.3e-12 relative, the distributions (λ, dC_T/dr, α) within 3.7e-11 of
/// their largest entry; the bounds are ten times those.
#[test]
fn the_default_tolerance_leaves_outputs_near_the_converged_root() {
    for name in ["ramasamy", "harrington-1", "harrington-2"] {
        let file = coax_bemt::case::builtin(name).unwrap();
        let default = file.build().unwrap();
        let mut tight_file = file.clone();
        let mut solver = tight_file.solver.take().unwrap_or_default();
        solver.newton_tolerance = Some(1e-15);
        tight_file.solver = Some(solver);
        let tight = tight_file.build().unwrap();
        let (ct, z) = (default.thrusts()[0], default.z_over_d[0]);
        let (a, b) = (default.point(ct, z).unwrap(), tight.point(ct, z).unwrap());
        assert!(
            b.trim.residual_norm < a.trim.residual_norm && b.trim.iterations >= a.trim.iterations,
            "{name}: the tight solve went no further ({:?} vs {:?})",
            b.trim.residual_history,
            a.trim.residual_history
        );
        let relative = |x: f64, y: f64| (x - y).abs() / x.abs().max(y.abs()).max(1e-300);
        for (what, x, y) in [
            ("upper.ct", a.solution.upper.ct, b.solution.upper.ct),
            ("lower.ct", a.solution.lower.ct, b.solution.lower.ct),
            ("upper.cp", a.solution.upper.cp, b.solution.upper.cp),
            ("lower.cp", a.solution.lower.cp, b.solution.lower.cp),
            (
                "upper.collective",
                a.solution.upper.collective_deg,
                b.solution.upper.collective_deg,
            ),
            (
                "lower.collective",
                a.solution.lower.collective_deg,
                b.solution.lower.collective_deg,
            ),
        ] {
            assert!(relative(x, y) < 1.7e-10, "{name} {what}: {x} vs {y}");
        }
        for (rotor, sa, sb) in [
            ("upper", &a.solution.upper_sections, &b.solution.upper_sections),
            ("lower", &a.solution.lower_sections, &b.solution.lower_sections),
        ] {
            for (what, x, y) in [
                ("inflow", &sa.inflow, &sb.inflow),
                ("dct_dr", &sa.dct_dr, &sb.dct_dr),
                ("alpha_deg", &sa.alpha_deg, &sb.alpha_deg),
            ] {
                let largest = x.iter().fold(0f64, |m, v| m.max(v.abs()));
                let worst = x.iter().zip(y).fold(0f64, |m, (u, v)| m.max((u - v).abs()));
                assert!(
                    worst <= 1.9e-9 * largest,
                    "{name} {rotor} {what}: {worst:e} of {largest:e}"
                );
            }
        }
    }
}

/// The trim by speed's system: its exact Jacobian (the s column by the
/// blade elements' homogeneity in (λ, s), the split station's parts by
/// the implicit function theorem) against central differences, at the
/// inflows of a torque-balanced point moved off it, μ = 1.1 and s = 1.04.
#[test]
fn the_speed_trims_jacobian_matches_central_differences_for_every_model() {
    for (name, c) in combinations() {
        let t = nested(&c);
        let mut x = off_solution(&t);
        let n = x.len();
        (x[n - 2], x[n - 1]) = (1.1, 1.04);
        let collectives = [
            t.solution.upper.collective_deg.to_radians(),
            t.solution.lower.collective_deg.to_radians(),
        ];
        let mut r = MonolithicResidual::speed_trimmed(&c.coaxial, collectives, 0.012, 0.25);
        let e = jacobian_error(&mut r, &x);
        eprintln!("{name:40} worst speed-trim Jacobian error {e:.2e}");
        assert!(e < 1e-5, "{name}: worst relative Jacobian error {e:e}");
    }
}

/// A trim by speed to no thrust, or at a speed ratio that is not
/// positive, is a residual failure with its reason, not a NaN.
#[test]
fn the_speed_trims_residual_refuses_what_it_cannot_evaluate() {
    let (_, c) = &combinations()[0];
    let t = nested(c);
    let mut x = off_solution(&t);
    let n = x.len();
    (x[n - 2], x[n - 1]) = (1.0, 1.0);
    let collectives = [0.15, 0.15];
    let mut f = vec![0.0; n];
    let mut r = MonolithicResidual::speed_trimmed(&c.coaxial, collectives, 0.0, 0.25);
    let e = r.evaluate(&x, &mut f).unwrap_err();
    assert!(e.reason.contains("C_T,req"), "{}", e.reason);
    let mut r = MonolithicResidual::speed_trimmed(&c.coaxial, collectives, 0.012, 0.25);
    x[n - 1] = -1.0;
    let e = r.evaluate(&x, &mut f).unwrap_err();
    assert!(e.reason.contains("speed ratio"), "{}", e.reason);
    x[n - 1] = 1.0;
    assert!(r.evaluate(&x, &mut f).is_ok() && f.iter().all(|v| v.is_finite()));
}

/// A user coupling that samples the upper rotor beyond its wake, at its
/// tip (`CoaxialCoupling::samples_beyond_upper_wake`): the Biot-Savart
/// coupling's stations, whose slipstream profile acts outside the tube.
/// No built-in model does; this keeps the pair map's held sample, its
/// area-edge mean and its Jacobian entries exercised.
#[derive(Debug, Clone, Copy)]
struct HeldAtTheUpperTip;

impl coax_bemt::traits::CoaxialCoupling<f64> for HeldAtTheUpperTip {
    fn upper_station(
        &self,
        s: &coax_bemt::traits::UpperStationInput<f64>,
    ) -> coax_bemt::traits::StationCoefficients<f64> {
        BiotSavartCoupling.upper_station(s)
    }
    fn lower_station(
        &self,
        s: &coax_bemt::traits::LowerStationInput<f64>,
    ) -> coax_bemt::traits::StationCoefficients<f64> {
        BiotSavartCoupling.lower_station(s)
    }
    fn samples_beyond_upper_wake(&self) -> bool {
        true
    }
    fn upper_station_partials(
        &self,
        s: &coax_bemt::traits::UpperStationInput<f64>,
    ) -> coax_bemt::traits::UpperStationPartials<f64> {
        BiotSavartCoupling.upper_station_partials(s)
    }
    fn lower_station_partials(
        &self,
        s: &coax_bemt::traits::LowerStationInput<f64>,
    ) -> coax_bemt::traits::LowerStationPartials<f64> {
        BiotSavartCoupling.lower_station_partials(s)
    }
}

#[test]
fn a_coupling_that_samples_beyond_the_upper_wake_has_an_exact_jacobian_and_both_methods_agree() {
    let base = coax_bemt::cases::ramasamy::<f64>(24).unwrap();
    let pair = coax_bemt::CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        coax_bemt::wake::Landgrebe::default(),
        HeldAtTheUpperTip,
        0.78,
    )
    .unwrap();
    let plain = coax_bemt::CoaxialRotor::new(
        base.upper,
        base.lower,
        coax_bemt::wake::Landgrebe::default(),
        BiotSavartCoupling,
        0.78,
    )
    .unwrap();
    let mut s = coax_bemt::SolverSettings {
        method: CoaxialMethod::Nested,
        ..coax_bemt::SolverSettings::default()
    };
    let reference = pair.trim(0.012, 0.25, 0.0, &s).unwrap();
    let x = off_solution(&reference);
    let mut r = MonolithicResidual::trimmed(&pair, TrimTarget::TorqueBalance, 0.012, 0.25, 0.0);
    let e = jacobian_error(&mut r, &x);
    assert!(e < 1e-5, "worst relative Jacobian error {e:e}");
    s.method = CoaxialMethod::Newton;
    let newton = pair.trim(0.012, 0.25, 0.0, &s).unwrap();
    let (a, b) = (&reference.solution, &newton.solution);
    let dtheta = (a.lower.collective_deg - b.lower.collective_deg).abs();
    let dcp = ((a.upper.cp + a.lower.cp) - (b.upper.cp + b.lower.cp)).abs() / (b.upper.cp + b.lower.cp);
    assert!(dtheta < 1e-4 && dcp < 2e-6, "Δθ_l {dtheta}, ΔC_P {dcp}");
    // The held sample acts: outside the wake the lower stations see the
    // profile times the upper rotor's mean slipstream at its tip.
    let other = plain.trim(0.012, 0.25, 0.0, &s).unwrap().solution;
    assert_ne!(b.lower.cp, other.lower.cp);
}
