//! Each rotor its own speed: a rotor at s times the reference speed against
//! the same rotor at its own speed rescaled (the dimensional-analysis
//! identity C_T = s² C_T', C_P = s³ C_P', λ = s λ', by the reference Ω R),
//! the torque balance at unequal speeds, both solution methods against each
//! other, the trims by speed, and the case keys.

use coax_bemt::case::{CaseFile, TrimMode};
use coax_bemt::formulation::TrimTarget;
use coax_bemt::solve::{CoaxialMethod, SolverSettings};
use std::process::Command;

/// A drone pair in coefficients (c/R 0.118, 2 + 2 blades, linear twist).
fn pair_case(model: &str, extra: &str) -> CaseFile {
    CaseFile::from_toml(&format!(
        r#"
[rotor]
blades = 2
root_cutout = 0.15
chord = 0.118
twist_deg = -14.0
stations = 40
[rotor.airfoil]
kind = "linear"
lift_slope = 5.73
cd = [0.0087, -0.0216, 0.4]
[coupling]
model = "{model}"
[operating]
ct = 0.0125
z_over_d = 0.13
{extra}
"#
    ))
    .unwrap()
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

#[test]
fn a_rotor_at_speed_s_is_the_rotor_at_its_own_speed_rescaled() {
    let case = pair_case("independent", "").build_in(None).unwrap();
    let own = case.coaxial.lower.clone();
    let settings = SolverSettings::default();
    for s in [0.8, 1.13] {
        let fast = own.clone().with_speed_ratio(s).unwrap();
        let climb = 0.02;
        // At a collective (the station pass in lockstep).
        let theta = 9f64.to_radians();
        let a = own.solve_isolated(theta, climb / s, &settings).unwrap();
        let b = fast.solve_isolated(theta, climb, &settings).unwrap();
        assert!(close(b.performance.ct, s * s * a.performance.ct, 1e-12), "{s}");
        assert!(
            close(b.performance.cp, s.powi(3) * a.performance.cp, 1e-12),
            "{s}"
        );
        for k in 0..a.sections.r.len() {
            assert!(close(b.sections.inflow[k], s * a.sections.inflow[k], 1e-12));
            assert!(close(b.sections.tip_loss[k], a.sections.tip_loss[k], 1e-12));
            assert!((b.sections.alpha_deg[k] - a.sections.alpha_deg[k]).abs() < 1e-10);
        }
        // Trimmed to a thrust (the monolithic Newton system's slopes).
        let a = own.trim_isolated(0.006, climb / s, &settings).unwrap();
        let b = fast.trim_isolated(0.006 * s * s, climb, &settings).unwrap();
        let (ta, tb) = (a.performance.collective_deg, b.performance.collective_deg);
        assert!((ta - tb).abs() < 1e-8, "{s}: {ta} {tb}");
        assert!(close(b.performance.cp, s.powi(3) * a.performance.cp, 1e-9), "{s}");
    }
}

#[test]
fn without_interference_the_lower_rotor_is_itself_at_its_own_speed_and_balances_torque() {
    let s = 1.08;
    let case = pair_case("independent", &format!("speed_ratio = {s}"))
        .build_in(None)
        .unwrap();
    assert_eq!(case.coaxial.speed_ratio(), s);
    let p = case
        .coaxial
        .at_collectives([0.16, 0.15], 0.13, 0.0, &case.settings)
        .unwrap();
    let alone = case.coaxial.lower.clone().with_speed_ratio(1.0).unwrap();
    let a = alone.solve_isolated(0.15, 0.0, &case.settings).unwrap();
    let l = &p.solution.lower;
    assert!(
        close(l.ct, s * s * a.performance.ct, 1e-10),
        "{} {}",
        l.ct,
        a.performance.ct
    );
    assert!(close(l.cp, s.powi(3) * a.performance.cp, 1e-10));
    // The torque balance compares torques: C_Q,l = C_P,l / s.
    let t = case
        .coaxial
        .trim_to(TrimTarget::TorqueBalance, 0.0125, 0.13, 0.0, &case.settings)
        .unwrap();
    let (u, l) = (&t.solution.upper, &t.solution.lower);
    assert!((u.cp - l.cp / s).abs() < 1e-10, "{} {}", u.cp, l.cp / s);
    assert!((u.ct + l.ct - 0.0125).abs() < 1e-10);
    assert!(l.cp > u.cp, "the faster rotor takes more power at equal torque");
}

#[test]
fn both_solution_methods_agree_at_unequal_speeds() {
    for model in ["vortex", "paper", "biot-savart"] {
        let case = pair_case(model, "speed_ratio = 1.07").build_in(None).unwrap();
        let newton = SolverSettings {
            method: CoaxialMethod::Newton,
            ..case.settings
        };
        let nested = SolverSettings {
            method: CoaxialMethod::Nested,
            ..case.settings
        };
        let a = case
            .coaxial
            .trim_to(TrimTarget::TorqueBalance, 0.0125, 0.13, 0.0, &newton)
            .unwrap();
        let b = case
            .coaxial
            .trim_to(TrimTarget::TorqueBalance, 0.0125, 0.13, 0.0, &nested)
            .unwrap();
        for (x, y) in [
            (&a.solution.upper, &b.solution.upper),
            (&a.solution.lower, &b.solution.lower),
        ] {
            // The nested solve stops at its coupling and trim tolerances
            // (about 1e-6 of C_T at one speed); a speed scaling wrong in
            // either method's blade element would differ by percents.
            assert!(close(x.ct, y.ct, 1e-5), "{model}: {} {}", x.ct, y.ct);
            assert!(close(x.cp, y.cp, 1e-5), "{model}: {} {}", x.cp, y.cp);
            assert!((x.collective_deg - y.collective_deg).abs() < 1e-4, "{model}");
        }
        let l = &a.solution.lower;
        assert!((a.solution.upper.cp - l.cp / 1.07).abs() < 1e-10, "{model}");
        let l = &b.solution.lower;
        assert!((b.solution.upper.cp - l.cp / 1.07).abs() < 1e-8, "{model}");
    }
}

/// The drone of the README in physical units, trimmed by `mode`.
fn drone(mode: &str, extra: &str) -> CaseFile {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drone.toml")).unwrap();
    CaseFile::from_toml(&format!("{text}\n{extra}\n[trim]\nmode = \"{mode}\"\n")).unwrap()
}

#[test]
fn the_speed_trim_balances_torque_and_meets_the_thrust_in_newtons() {
    let case = drone("speeds", "").build_in(None).unwrap();
    assert!(matches!(
        case.trim,
        TrimMode::Speeds {
            hold_ratio: false,
            ..
        }
    ));
    let found = case.trim_speeds(None, case.ct[0], case.z_over_d[0]).unwrap();
    let d = found.case.dimensions.unwrap();
    let ratio = found.case.coaxial.speed_ratio();
    let (u, l) = (&found.point.solution.upper, &found.point.solution.lower);
    // By hand: T = C_T ρ A (Ω_u R)², Q = P / Ω, P = C_P ρ A (Ω_u R)³.
    let area = std::f64::consts::PI * 0.381f64.powi(2);
    let omega_u = d.rpm() * std::f64::consts::TAU / 60.0;
    let (vt, rho) = (omega_u * 0.381, 1.225);
    let thrust = (u.ct + l.ct) * rho * area * vt * vt;
    let (qu, ql) = (
        u.cp * rho * area * vt.powi(3) / omega_u,
        l.cp * rho * area * vt.powi(3) / (omega_u * ratio),
    );
    assert!((thrust - 60.0).abs() < 60.0 * 1e-8, "{thrust}");
    assert!((qu - ql).abs() < 1e-8 * qu, "{qu} {ql}");
    assert!(
        (found.report.speeds[0] * 3000.0 - d.rpm()).abs() < 1e-9 * d.rpm(),
        "the upper speed found is the case's times the multiple"
    );
    // The fixed pitch is kept.
    assert!((u.collective_deg - l.collective_deg).abs() < 1e-12);
    // The upper rotor, which would take more torque at one speed, turns slower.
    assert!(ratio > 1.0, "{ratio}");

    // The case's trim, whose polar here does not depend on the Reynolds
    // number, iterates on the speed ratio alone and scales both speeds to
    // the thrust.
    let TrimMode::Speeds { collectives, .. } = case.trim else {
        unreachable!()
    };
    // The same trim iterated on both speeds and the thrust (not reduced to
    // the ratio alone, each trial from a cold start) finds the same speeds.
    let target = coax_bemt::solve::SpeedTarget {
        ratio: case.coaxial.speed_ratio(),
        ct_required: case.ct[0],
        hold_ratio: false,
        scale_free: false,
    };
    let (report, _) = coax_bemt::solve::trim_by_speeds(target, |_, s| {
        let pair = case
            .coaxial
            .clone()
            .with_speed_ratio(s)
            .map_err(|e| e.to_string())?;
        pair.solve_at_collectives(collectives, case.z_over_d[0], 0.0, &case.settings)
            .map_err(|e| e.to_string())
    })
    .unwrap();
    assert!(report.iterations >= 2, "{report:?}");
    for k in 0..2 {
        assert!(
            (report.speeds[k] - found.report.speeds[k]).abs() < 1e-9,
            "{report:?} {:?}",
            found.report
        );
    }

    // A held ratio: one scale on both speeds to the thrust.
    let held = drone("speed", "").build_in(None).unwrap();
    let found = held.trim_speeds(None, held.ct[0], held.z_over_d[0]).unwrap();
    assert_eq!(found.report.speeds[0], found.report.speeds[1]);
    assert_eq!(found.case.coaxial.speed_ratio(), 1.0);
    let (u, l) = (&found.point.solution.upper, &found.point.solution.lower);
    let vt = found.case.dimensions.unwrap().tip_speed_m_s;
    let thrust = (u.ct + l.ct) * rho * area * vt * vt;
    assert!((thrust - 60.0).abs() < 60.0 * 1e-8, "{thrust}");
}

#[test]
fn equal_speeds_give_the_single_speed_results_byte_for_byte() {
    let dir = crate::common::temp::TempDir::new("equal-speeds");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drone.toml")).unwrap();
    let one = dir.path().join("one.toml");
    let two = dir.path().join("two.toml");
    std::fs::write(&one, &text).unwrap();
    std::fs::write(&two, text.replace("rpm = 3000", "rpm = 3000\nrpm_lower = 3000")).unwrap();
    let run = |p: &std::path::Path| {
        let o = Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
            .args(["trim", p.to_str().unwrap(), "--json"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    assert_eq!(run(&one), run(&two));
}

#[test]
fn the_two_forms_of_the_lower_speed_are_refused_together_and_checked_alone() {
    let err = |extra: &str| {
        drone("collectives", extra)
            .build_in(None)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    let both = err("rpm_lower = 3100\nspeed_ratio = 1.03");
    assert!(
        both.contains("operating.speed_ratio") && both.contains("operating.rpm_lower"),
        "{both}"
    );
    let bad = err("speed_ratio = -1");
    assert!(bad.contains("operating.speed_ratio"), "{bad}");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drone.toml")).unwrap();
    let lists = text.replace("rpm = 3000", "rpm = 3000\nrpm_lower = [3100, 3500]");
    let e = CaseFile::from_toml(&lists)
        .unwrap()
        .build_in(None)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("operating.rpm_lower") && e.contains("entry by entry"),
        "{e}"
    );
    let alone = text.replace("rpm = 3000", "tip_speed_m_s = 120\nrpm_lower = 3100");
    let e = CaseFile::from_toml(&alone)
        .unwrap()
        .build_in(None)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("operating.rpm_lower") && e.contains("operating.rpm"),
        "{e}"
    );
}

/// The drone example trimmed by speed, its thrust and separation keys
/// replaced by `operating`, written into `dir`; the file's path.
fn drone_by_speed(dir: &crate::common::temp::TempDir, name: &str, operating: &str) -> String {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drone.toml")).unwrap();
    let text = text.replace("thrust_n = 60\nseparation_m = 0.1", operating);
    let path = dir.path().join(name);
    std::fs::write(&path, format!("{text}\n[trim]\nmode = \"speeds\"\n")).unwrap();
    path.to_str().unwrap().to_string()
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_speed_trim_case_is_trimmed_and_swept_by_the_commands() {
    let dir = crate::common::temp::TempDir::new("speed-trim-cli");
    let p = drone_by_speed(&dir, "speeds.toml", "thrust_n = 60\nseparation_m = 0.1");
    let o = cli(&["trim", &p]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let rpm: Vec<f64> = out
        .lines()
        .find(|l| l.starts_with("speed (RPM)"))
        .unwrap()
        .split_whitespace()
        .skip(2)
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(rpm[1] > rpm[0], "{out}");
    assert!(out.contains("speed trim:"), "{out}");
    // `sweep`'s one row is the same point: its speeds as `trim` found them.
    let o = cli(&["sweep", &p]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let row: Vec<f64> = out
        .lines()
        .find(|l| l.trim_start().starts_with("0.131"))
        .unwrap_or_else(|| panic!("{out}"))
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!((row[1], row[2], row[3]), (0.1, rpm[0], rpm[1]), "{out}");
    // Per-rotor thrusts (four figures) add up to the 60 N asked for.
    assert!((row[4] + row[5] - 60.0).abs() < 0.02, "{out}");
    // Sensitivities are refused for a trim by speed, naming the key.
    let o = cli(&["trim", &p, "--sensitivities"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("trim.mode") && e.contains("trim by speed"), "{e}");
}

#[test]
fn a_speed_sweep_meets_each_thrust_with_torque_balance_at_every_separation() {
    let dir = crate::common::temp::TempDir::new("speed-sweep");
    let p = drone_by_speed(
        &dir,
        "sweep.toml",
        "thrust_n = [40, 60]\nseparation_m = [0.05, 0.1, 0.2]",
    );
    let o = cli(&["sweep", &p, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sweep: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(sweep["failures"].as_array().unwrap().is_empty());
    let points = sweep["points"].as_array().unwrap();
    assert_eq!(points.len(), 6);
    for (i, pt) in points.iter().enumerate() {
        let (u, l) = (&pt["upper"], &pt["lower"]);
        let f = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {pt}"));
        let thrust = f(u, "thrust_n") + f(l, "thrust_n");
        let wanted = [40.0, 60.0][i / 3];
        assert!((thrust / wanted - 1.0).abs() < 1e-8, "point {i}: {thrust} N");
        let (qu, ql) = (f(u, "torque_n_m"), f(l, "torque_n_m"));
        assert!((qu / ql - 1.0).abs() < 1e-8, "point {i}: torques {qu} {ql}");
        // Each rotor's torque is its power over its own speed.
        let omega = |v: &serde_json::Value| f(v, "rpm") * std::f64::consts::TAU / 60.0;
        assert!((f(l, "power_w") / omega(l) / ql - 1.0).abs() < 1e-12);
        assert!((f(u, "power_w") / omega(u) / qu - 1.0).abs() < 1e-12);
    }
    // Wider apart, the lower rotor leaves the upper wake's core: less power.
    let power = |i: usize| {
        points[i]["upper"]["power_w"].as_f64().unwrap() + points[i]["lower"]["power_w"].as_f64().unwrap()
    };
    assert!(power(3) > power(4) && power(4) > power(5));
    // `run` prints the tables and writes every point's trim.
    let out = dir.path().join("report");
    let o = cli(&["run", &p, "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("RPM_l"));
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(written["points"].as_array().unwrap().len(), 6);
    // An RPM list beside a trim by speed is refused, naming the key.
    let p = drone_by_speed(&dir, "rpms.toml", "thrust_n = 60\nseparation_m = 0.1");
    let text = std::fs::read_to_string(&p)
        .unwrap()
        .replace("rpm = 3000", "rpm = [2500, 3000]");
    std::fs::write(&p, text).unwrap();
    let o = cli(&["sweep", &p]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("operating.rpm"));
}

#[test]
fn the_sweep_table_and_csv_give_the_lower_rotor_its_own_speed() {
    let dir = crate::common::temp::TempDir::new("speed-csv");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/drone.toml")).unwrap();
    let text = text.replace("rpm = 3000", "rpm = 3000\nrpm_lower = 3300");
    let text = format!("{text}\n[trim]\nmode = \"collectives\"\n");
    let path = dir.path().join("own-speeds.toml");
    std::fs::write(&path, text).unwrap();
    let out = dir.path().join("report");
    let o = cli(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("the lower rotor at 3300 RPM"));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<f64> = csv
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|c| c.parse().unwrap_or(f64::NAN))
        .collect();
    let at = |k: &str| row[header.iter().position(|h| *h == k).unwrap()];
    assert!((at("rpm_lower") - 3300.0).abs() < 1e-9);
    let omega_l = 3300.0 * std::f64::consts::TAU / 60.0;
    assert!((at("power_lower_w") / omega_l / at("torque_lower_n_m") - 1.0).abs() < 1e-9);
}

/// The hover speed trim inside the monolithic Newton system (the speed
/// ratio and the thrust's scale as its border unknowns) against the same
/// trim by fixed-pitch trials (`solve::trim_by_speeds`, each trial a
/// Newton solve of the pair at its speed ratio), for every coupling
/// model and both wake edges: the same speeds and the same point.
#[test]
fn the_speed_trim_in_the_newton_system_is_the_trim_by_fixed_pitch_trials() {
    use coax_bemt::models::WakeEdge;
    use coax_bemt::solve::{SpeedTarget, trim_by_speeds};
    for model in [
        "vortex",
        "paper",
        "leishman",
        "coplanar",
        "independent",
        "biot-savart",
    ] {
        for edge in [WakeEdge::Area, WakeEdge::Midpoint] {
            let case = pair_case(model, "speed_ratio = 1.03").build_in(None).unwrap();
            let pair = case.coaxial.clone().with_wake_edge(edge);
            let s = case.settings;
            let pitch = [10f64.to_radians(), 10.5f64.to_radians()];
            let (fast, point) = pair.trim_speeds(pitch, 0.0125, (0.13, 0.0), false, &s).unwrap();
            assert!(fast.monolithic, "{model}: the Newton system was not used");
            let target = SpeedTarget {
                ratio: pair.speed_ratio(),
                ct_required: 0.0125,
                hold_ratio: false,
                scale_free: true,
            };
            let (trials, last) = trim_by_speeds(target, |_, ratio| {
                let at = pair.clone().with_speed_ratio(ratio).map_err(|e| e.to_string())?;
                at.solve_at_collectives(pitch, 0.13, 0.0, &s)
                    .map_err(|e| e.to_string())
            })
            .unwrap();
            assert!(!trials.monolithic);
            let at = format!("{model}, {edge:?}");
            for k in 0..2 {
                assert!(
                    close(fast.speeds[k], trials.speeds[k], 1e-9),
                    "{at}: {fast:?} {trials:?}"
                );
            }
            let (a, b) = (&point.solution, &last);
            for (x, y) in [(&a.upper, &b.upper), (&a.lower, &b.lower)] {
                assert!(
                    close(x.ct, y.ct, 1e-8) && close(x.cp, y.cp, 1e-8),
                    "{at}: {x:?} {y:?}"
                );
            }
            // Torque balance and the thrust, each to 1e-10 of its size.
            let s_found = fast.speed_ratio;
            assert!(close(a.upper.cp, a.lower.cp / s_found, 1e-10), "{at}");
            let x_u = fast.speeds[0];
            assert!(
                close(x_u * x_u * (a.upper.ct + a.lower.ct), 0.0125, 1e-10),
                "{at}"
            );
            // Fewer evaluations than the trials' fixed-pitch solves' Newton steps.
            assert!(fast.evaluations <= 12, "{at}: {fast:?}");
        }
    }
}
