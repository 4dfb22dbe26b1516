//! Case files in physical units and pyBEMT's `.ini` case files: the
//! command-line tool run as a user runs it, and the library on the
//! published T-Motor file.

use std::process::{Command, Output};

use crate::common::temp::TempDir;

const TMOTOR_INI: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/validation/data/tmotor28/tmotor28_coaxial.ini"
);
const TMOTOR_TOML: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tmotor28.toml");

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A drone pair in physical units: R = 0.381 m, 0.045 m chord, 20° at the
/// root to 8° at the tip, 0.1 m apart, sea level, 60 N.
const DRONE: &str = r#"
name = "drone"
[rotor]
blades = 2
root_cutout = 0.15
chord_m = 0.045
pitch_deg = { r_m = [0.05715, 0.381], deg = [20, 8] }
[rotor.airfoil]
kind = "linear"
lift_slope = 5.73
cd = [0.0087, -0.0216, 0.4]
[operating]
radius_m = 0.381
separation_m = 0.1
thrust_n = 60
"#;

#[test]
fn trim_of_the_pybemt_ini_equals_its_toml_case() {
    let ini = run(&["trim", TMOTOR_INI, "--json"]);
    assert!(ini.status.success(), "{}", stderr(&ini));
    let toml = run(&["trim", TMOTOR_TOML, "--json"]);
    assert!(toml.status.success(), "{}", stderr(&toml));
    assert_eq!(stdout(&ini), stdout(&toml));
    let j: serde_json::Value = serde_json::from_slice(&ini.stdout).unwrap();
    // Fixed pitch at the table's 7.8° at 0.75 R, both rotors, 2200 RPM.
    assert!((j["theta_upper_deg"].as_f64().unwrap() - 7.8).abs() < 1e-9, "{j}");
    assert!(
        (j["dimensional"]["rpm"].as_f64().unwrap() - 2200.0).abs() < 1e-9,
        "{j}"
    );
    assert!(j["upper"]["thrust_n"].as_f64().unwrap() > 0.0);
    // The table form prints too, with the case's RPM.
    let table = run(&["trim", TMOTOR_INI]);
    assert!(table.status.success(), "{}", stderr(&table));
    assert!(stdout(&table).contains("2200 RPM"), "{}", stdout(&table));
}

#[test]
fn a_pybemt_ini_with_an_unread_key_exits_2_naming_it() {
    let dir = TempDir::new("pybemt-ini");
    let text = std::fs::read_to_string(TMOTOR_INI).unwrap();
    for (edit, says) in [
        (text.replace("rpm2 = 2200.0", "rpm2 = -1"), "[case] rpm2"),
        (
            text.replace("v_inf = 0.0", "v_inf = 0.0\r\ntwist3 = 1"),
            "[case] twist3",
        ),
    ] {
        let path = dir.join("case.ini");
        std::fs::write(&path, edit).unwrap();
        let o = run(&["trim", path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
    }
}

#[test]
fn a_pybemt_ini_with_two_speeds_runs_each_rotor_at_its_own() {
    let data = std::path::Path::new(TMOTOR_INI).parent().unwrap();
    let text = std::fs::read_to_string(TMOTOR_INI).unwrap();
    // Beside its polar files, as pyBEMT keeps them.
    let dir = TempDir::new("pybemt-two-speeds");
    for polar in ["GOE_450.dat", "GOE_408.dat"] {
        std::fs::copy(data.join(polar), dir.join(polar)).unwrap();
    }
    let path = dir.join("two-speeds.ini");
    std::fs::write(&path, text.replace("rpm2 = 2200.0", "rpm2 = 2244.0")).unwrap();
    let o = run(&["trim", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!((j["speed_ratio"].as_f64().unwrap() - 2244.0 / 2200.0).abs() < 1e-15);
    assert!((j["upper"]["rpm"].as_f64().unwrap() - 2200.0).abs() < 1e-9);
    assert!((j["lower"]["rpm"].as_f64().unwrap() - 2244.0).abs() < 1e-9);
    // The lower rotor's torque is its power over its own speed.
    let omega_l = 2244.0 * std::f64::consts::TAU / 60.0;
    let (p, q) = (
        j["lower"]["power_w"].as_f64().unwrap(),
        j["lower"]["torque_n_m"].as_f64().unwrap(),
    );
    assert!((q - p / omega_l).abs() < 1e-12 * q, "{q} {p}");
}

#[test]
fn an_rpm_list_sweeps_one_table_per_speed() {
    let dir = TempDir::new("rpm-list");
    let path = dir.join("drone.toml");
    std::fs::write(&path, format!("{DRONE}rpm = [2500, 3000, 3500]\n")).unwrap();
    let o = run(&["sweep", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for rpm in ["2500 RPM", "3000 RPM", "3500 RPM"] {
        assert_eq!(out.matches(rpm).count(), 1, "{rpm}: {out}");
    }
    // JSON: one entry per speed, each trimmed to 60 N.
    let o = run(&["sweep", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let speeds = j.as_array().expect("an array, one per speed");
    assert_eq!(speeds.len(), 3);
    // `trim` takes the first speed, or --rpm; 60 N at each.
    for (args, rpm) in [(vec![], 2500.0), (vec!["--rpm", "3500"], 3500.0)] {
        let mut all = vec!["trim", path.to_str().unwrap(), "--json"];
        all.extend(args);
        let o = run(&all);
        assert!(o.status.success(), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let d = &j["dimensional"];
        assert!((d["rpm"].as_f64().unwrap() - rpm).abs() < 1e-9, "{d}");
        assert!((d["thrust_n"].as_f64().unwrap() - 60.0).abs() < 1e-5, "{d}");
    }
    // `run` writes one report folder per speed.
    let out = dir.join("report");
    let o = run(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for rpm in ["2500", "3000", "3500"] {
        assert!(
            out.join(format!("rpm-{rpm}")).join("index.html").exists(),
            "rpm-{rpm}"
        );
    }
}

#[test]
fn mixed_forms_exit_2_naming_both_keys() {
    let dir = TempDir::new("mixed-forms");
    let path = dir.join("drone.toml");
    std::fs::write(&path, format!("{DRONE}rpm = 3000\nct = 0.0075\n")).unwrap();
    let o = run(&["trim", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("operating.ct") && e.contains("operating.thrust_n"),
        "{e}"
    );
}

/// The published T-Motor `.ini` read by the library gives the validation
/// module's prediction of that pair (its own blade tables, docs/VALIDATION.md)
/// when its `rpm` and `rpm2` are the first measured row's two speeds.
#[cfg(feature = "validation")]
#[test]
fn the_tmotor_ini_gives_the_validation_modules_prediction() {
    use coax_bemt::case::{CouplingName, from_pybemt_ini};
    use coax_bemt::validation::{
        CouplingOption, TMOTOR_DENSITY, TMOTOR_RADIUS, tmotor_coaxial, tmotor_pair_measurements,
    };
    let dir = std::path::Path::new(TMOTOR_INI).parent();
    let (lower_rows, upper_rows) = tmotor_pair_measurements();
    let (rpm_u, rpm_l) = (upper_rows[0].rpm, lower_rows[0].rpm);
    assert!((rpm_l / rpm_u - 1.0).abs() > 1e-3, "the row's speeds differ");
    let text = std::fs::read_to_string(TMOTOR_INI)
        .unwrap()
        .replace("rpm = 2200.0", &format!("rpm = {rpm_u}"))
        .replace("rpm2 = 2200.0", &format!("rpm2 = {rpm_l}"));
    let mut file = from_pybemt_ini(&text, dir).unwrap();
    file.coupling.model = Some(CouplingName::Paper);
    let case = file.build_in(dir).unwrap();
    let p = case.point(0.0, case.z_over_d[0]).unwrap().solution;
    let [upper, lower] = tmotor_coaxial(CouplingOption::PaperKt2, 0.5, 0.12, 0.78);
    // Both coefficients by the upper rotor's Ω R.
    let tip_speed = rpm_u * std::f64::consts::PI / 30.0 * TMOTOR_RADIUS;
    for (rows, ct) in [(&upper.thrust, p.upper.ct), (&lower.thrust, p.lower.ct)] {
        // The module's thrust at the row's speeds, T = C_T ρ π R² (Ω_u R)².
        let row = &rows[0];
        let thrust = ct * TMOTOR_DENSITY * std::f64::consts::PI * TMOTOR_RADIUS.powi(2) * tip_speed.powi(2);
        let expected = row.predicted.unwrap();
        assert!((thrust - expected).abs() < 1e-9 * expected, "{thrust} {expected}");
    }
}
