//! The command-line tool, run as a user runs it.

use std::process::{Command, Output};

use crate::common::temp::TempDir;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(name: &str) -> TempDir {
    TempDir::new(name)
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "stderr: {}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("valid JSON")
}

const TRIM_KEYS: [&str; 21] = [
    "z_over_d",
    "ct_required",
    "climb_ratio",
    "theta_upper_deg",
    "theta_lower_deg",
    "ku",
    "kl",
    "upper",
    "lower",
    "fm_coax_eq23",
    "fm_coax_eq24",
    "kappa_sep",
    "kappa_int",
    "kappa_upper",
    "kappa_lower",
    "coupling_sweeps",
    "trim_iterations",
    "thrust_ratio",
    "trim_residual",
    "solved_by",
    "sections",
];

#[test]
fn cases_lists_and_prints_the_builtins() {
    let o = run(&["cases"]);
    assert!(o.status.success());
    for name in ["ramasamy", "harrington-1", "harrington-2"] {
        assert!(stdout(&o).contains(name));
        let o = run(&["cases", name]);
        assert!(o.status.success());
        assert!(stdout(&o).contains("[operating]"));
    }
    let o = run(&["cases", "nope"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn trim_json_holds_every_key_and_is_trimmed() {
    let v = json(&run(&[
        "trim",
        "ramasamy",
        "--z-over-d",
        "0.25",
        "--ct",
        "0.014",
        "--json",
    ]));
    for k in TRIM_KEYS {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    for rotor in ["upper", "lower"] {
        for k in ["ct", "cp", "cp_induced", "cp_profile", "fm"] {
            assert!(v[rotor][k].is_number(), "{rotor}.{k}");
        }
        for k in ["r", "dct_dr", "inflow", "alpha_deg", "tip_loss"] {
            assert_eq!(
                v["sections"][rotor][k].as_array().unwrap().len(),
                50,
                "{rotor}.{k}"
            );
        }
    }
    let (cpu, cpl) = (
        v["upper"]["cp"].as_f64().unwrap(),
        v["lower"]["cp"].as_f64().unwrap(),
    );
    let ct = v["upper"]["ct"].as_f64().unwrap() + v["lower"]["ct"].as_f64().unwrap();
    assert!((cpu - cpl).abs() < 1e-8 && (ct - 0.014).abs() < 1e-8);
    assert_eq!(v["z_over_d"].as_f64(), Some(0.25));
}

#[test]
fn the_printed_case_file_runs() {
    let dir = temp_dir("printed");
    let path = dir.join("h2.toml");
    std::fs::write(&path, stdout(&run(&["cases", "harrington-2"]))).unwrap();
    let v = json(&run(&["trim", path.to_str().unwrap(), "--json"]));
    assert_eq!(v["z_over_d"].as_f64(), Some(0.08));
    assert!(
        v["upper"]["thrust_n"].as_f64().unwrap() > 0.0,
        "dimensional thrust present"
    );
    let o = run(&["trim", path.to_str().unwrap()]);
    assert!(o.status.success() && stdout(&o).contains("collective"));
}

#[test]
fn sweep_json_has_a_point_per_separation_and_thrust() {
    let v = json(&run(&["sweep", "harrington-1", "--json"]));
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    assert!(points.iter().all(|p| p.get("sections").is_none()));
    assert!(v["failures"].as_array().unwrap().is_empty());
    let v = json(&run(&["sweep", "harrington-1", "--json", "--sections"]));
    assert!(v["points"][0]["sections"]["upper"]["r"].is_array());
    let o = run(&["sweep", "harrington-1"]);
    assert!(stdout(&o).contains("κ_sep"));
}

#[test]
fn single_at_a_pitch_and_at_a_thrust() {
    let v = json(&run(&["single", "ramasamy", "--pitch-deg", "10", "--json"]));
    for k in ["theta_deg", "ct", "cp", "cp_induced", "cp_profile", "fm"] {
        assert!(v[k].is_number(), "{k}");
    }
    assert!((v["theta_deg"].as_f64().unwrap() - 10.0).abs() < 1e-12);
    let v = json(&run(&["single", "ramasamy", "--ct", "0.007", "--json"]));
    assert!((v["ct"].as_f64().unwrap() - 0.007).abs() < 1e-8);
    assert_eq!(run(&["single", "ramasamy"]).status.code(), Some(2));
}

#[test]
fn run_writes_the_report_folder() {
    let dir = temp_dir("report");
    let out = dir.join("report");
    let o = run(&["run", "ramasamy", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("Z/d"));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 16, "header + 16 Z/d at 2 C_T");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 32);
    let figs = [
        ("fig08_convergence", 4),
        ("fig09_ku", 1),
        ("fig10_figure_of_merit", 5),
        ("fig11a_thrust_ratio", 1),
        ("fig11b_thrust", 2),
        ("fig12_power", 6),
        ("fig13_collectives", 2),
        ("fig14_loss_factors", 2),
        ("fig15_interference", 2),
        ("fig16a_dct_dr", 6),
        ("fig16b_inflow", 6),
        ("fig16c_alpha", 6),
    ];
    for ct in ["0.014", "0.007"] {
        for (stem, n_series) in figs {
            let path = out.join(format!("{stem}_ct{ct}.svg"));
            let svg = std::fs::read_to_string(&path).unwrap_or_else(|_| panic!("{} missing", path.display()));
            assert!(
                svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
                "{stem}"
            );
            assert_eq!(svg.matches("<svg").count(), 1);
            assert_eq!(svg.matches("class=\"series\"").count(), n_series, "{stem}");
            // Every series carries data.
            assert!(!svg.contains("points=\"\""), "{stem} has an empty series");
            assert!(!svg.contains("NaN"), "{stem}");
            assert!(
                svg.contains("Z/d") || svg.contains("r/R") || svg.contains("sweep"),
                "{stem} axis label"
            );
        }
    }
}

#[test]
fn trim_solver_in_a_case_file_picks_the_solve_and_they_agree() {
    let dir = temp_dir("newton");
    let args = ["--z-over-d", "0.25", "--ct", "0.014", "--json"];
    let with_solver = |name: &str| {
        let path = dir.join(format!("{name}.toml"));
        let text = format!("{}\n[trim]\nsolver = \"{name}\"\n", ramasamy_text());
        std::fs::write(&path, text).unwrap();
        json(&run(&[&["trim", path.to_str().unwrap()][..], &args[..]].concat()))
    };
    let newton = with_solver("newton");
    let nested = with_solver("broyden");
    let default = json(&run(&[&["trim", "ramasamy"][..], &args[..]].concat()));
    assert_eq!(newton["solved_by"], "newton");
    assert_eq!(default["solved_by"], "newton");
    assert_eq!(nested["solved_by"], "nested");
    assert_eq!(newton["coupling_sweeps"], 0);
    assert!(nested["coupling_sweeps"].as_u64().unwrap() > 10);
    for k in ["theta_upper_deg", "theta_lower_deg"] {
        let (a, b) = (newton[k].as_f64().unwrap(), nested[k].as_f64().unwrap());
        assert!((a - b).abs() < 1e-4, "{k}: {a} vs {b}");
        assert_eq!(newton[k], default[k]);
    }
}

fn broken(name: &str, text: &str) -> Output {
    let dir = temp_dir(name);
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    run(&["trim", path.to_str().unwrap()])
}

fn ramasamy_text() -> String {
    stdout(&run(&["cases", "ramasamy"]))
}

#[test]
fn broken_inputs_give_their_message_and_exit_code() {
    let base = ramasamy_text();
    let cases: Vec<(&str, String, i32, Vec<&str>)> = vec![
        (
            "malformed",
            base.replace("blades = 3", "blades = = 3"),
            2,
            vec!["line"],
        ),
        (
            "unknown-key",
            base.replace("blades = 3", "blades = 3\nbladez = 3"),
            2,
            vec!["bladez", "line"],
        ),
        (
            "wrong-type",
            base.replace("blades = 3", "blades = \"three\""),
            2,
            vec!["blades"],
        ),
        (
            "root-cutout",
            base.replace("root_cutout = 0.191", "root_cutout = 1.2"),
            2,
            vec!["root_cutout", "[0"],
        ),
        (
            "chord",
            base.replace("chord = 0.08794162826420891", "chord = -0.1"),
            2,
            vec!["chord", "> 0"],
        ),
        (
            "stations",
            base.replace("stations = 50", "stations = 1"),
            2,
            vec!["stations", "≥ 2"],
        ),
        (
            "ct",
            base.replace("ct = [0.014, 0.007]", "ct = -0.01"),
            2,
            vec!["operating.ct", "> 0"],
        ),
        (
            "z",
            base.replace("z_over_d = [0.02,", "z_over_d = [-0.02,"),
            2,
            vec!["z_over_d", "≥ 0"],
        ),
        (
            "wake",
            base.replace("wake = \"landgrebe\"", "wake = \"vortex\""),
            2,
            vec!["landgrebe"],
        ),
        (
            "prefactor",
            base.replace("\"kt2\"", "\"k2\""),
            2,
            vec!["upper_prefactor"],
        ),
        (
            "no-operating",
            base.split("[operating]").next().unwrap().to_string(),
            2,
            vec!["operating"],
        ),
        (
            "a-b-zero",
            base.replace("a = 0.5", "a = 0.0").replace("b = 0.12", "b = 0.0"),
            3,
            vec!["converge"],
        ),
        ("binary", "\u{0}\u{1}garbage".to_string(), 2, vec![]),
    ];
    for (name, text, code, needles) in cases {
        let o = broken(name, &text);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{name}: {err}");
        for n in needles {
            assert!(err.contains(n), "{name}: `{n}` not in: {err}");
        }
        assert!(
            !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
            "{name}: {err}"
        );
    }
    let o = run(&["trim", "/no/such/case.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cannot read case file"));
}

#[test]
fn trim_sensitivities_name_every_output_and_parameter() {
    let v = json(&run(&[
        "trim",
        "ramasamy",
        "--z-over-d",
        "0.25",
        "--ct",
        "0.014",
        "--json",
        "--sensitivities",
    ]));
    let s = &v["sensitivities"];
    for o in [
        "cp",
        "ct",
        "upper.ct",
        "lower.ct",
        "upper.cp",
        "lower.fm",
        "theta_upper_deg",
        "theta_lower_deg",
        "fm_coax_eq23",
        "fm_coax_eq24",
        "kappa_sep",
        "kappa_upper",
        "ku",
    ] {
        for p in [
            "z_over_d",
            "ct_required",
            "climb_ratio",
            "a",
            "b",
            "kt",
            "upper.chord_scale",
            "upper.taper",
            "upper.twist_deg",
            "upper.root_cutout",
            "lower.chord_scale",
            "lower.taper",
            "lower.twist_deg",
            "lower.root_cutout",
            "lower.tip_radius",
            "lift_slope",
            "cd0",
            "cd1",
            "cd2",
        ] {
            assert!(s[o][p].is_number(), "{o}/{p}");
        }
    }
    assert_eq!(v["non_differentiable"], serde_json::json!([]));
    // d(C_Tu + C_Tl)/dC_T,req = 1 exactly (the thrust trim equation).
    let sum = s["upper.ct"]["ct_required"].as_f64().unwrap() + s["lower.ct"]["ct_required"].as_f64().unwrap();
    assert!((sum - 1.0).abs() < 1e-9, "{sum}");
    assert!(v.get("sensitivities").is_some());
    let plain = json(&run(&["trim", "ramasamy", "--json"]));
    assert!(plain.get("sensitivities").is_none());
}

#[test]
fn the_vortex_coupling_runs_from_a_case_file() {
    // [coupling] model = "vortex" through the CLI, trimmed; a
    // different split from the paper's model at the same point.
    let dir = temp_dir("vortex");
    let path = dir.join("vortex.toml");
    let text = crate::common::without_model_line(&ramasamy_text())
        .replace("[coupling]\n", "[coupling]\nmodel = \"vortex\"\n");
    assert!(text.contains("model = \"vortex\""), "{text}");
    std::fs::write(&path, text).unwrap();
    let args = ["--z-over-d", "0.25", "--ct", "0.014", "--json"];
    let v = json(&run(&[&["trim", path.to_str().unwrap()][..], &args[..]].concat()));
    let p = json(&run(&[&["trim", "ramasamy"][..], &args[..]].concat()));
    let (vu, vl) = (
        v["upper"]["ct"].as_f64().unwrap(),
        v["lower"]["ct"].as_f64().unwrap(),
    );
    assert!((vu + vl - 0.014).abs() < 1e-8);
    let ratio =
        |j: &serde_json::Value| j["lower"]["ct"].as_f64().unwrap() / j["upper"]["ct"].as_f64().unwrap();
    assert!(
        (ratio(&v) - ratio(&p)).abs() > 0.01,
        "{} vs {}",
        ratio(&v),
        ratio(&p)
    );
    // A misspelt model is named.
    let bad = broken(
        "vortexx",
        &crate::common::without_model_line(&ramasamy_text())
            .replace("[coupling]\n", "[coupling]\nmodel = \"vortexx\"\n"),
    );
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("`vortex`"), "{}", stderr(&bad));
}

#[test]
fn temp_folders_are_removed_on_drop_pass_or_panic() {
    let kept = TempDir::new("guard-pass");
    let path = kept.join("x.txt");
    std::fs::write(&path, "x").unwrap();
    drop(kept);
    assert!(!path.exists() && !path.parent().unwrap().exists());
    let mut inside = None;
    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let d = TempDir::new("guard-panic");
        inside = Some(d.to_path_buf());
        std::fs::write(d.join("y.txt"), "y").unwrap();
        panic!("a failing test");
    }));
    assert!(r.is_err());
    assert!(!inside.unwrap().exists(), "removed although the test panicked");
}

#[test]
fn no_test_makes_a_temp_folder_without_the_guard() {
    let tests = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it");
    for entry in std::fs::read_dir(&tests).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "rs") {
            let text = std::fs::read_to_string(&path).unwrap();
            let needle = ["std::env::", "temp_dir()"].concat();
            assert!(
                !text.contains(&needle),
                "{} makes a temp folder without tests/it/common/temp.rs's TempDir",
                path.display()
            );
        }
    }
}

fn case_file(dir: &TempDir, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

// Item 1: a fit that converged exits 0 and a fit that did not says why,
// never "some points could not be trimmed".
#[test]
fn calibrate_the_readme_fit_converges_and_exits_0() {
    let o = run(&[
        "calibrate",
        "harrington-1",
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/validation/data/harrington/R1_coax_500.csv"
        ),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("Converged"), "{}", stdout(&o));
    assert!(!stderr(&o).contains("could not be trimmed"), "{}", stderr(&o));
}

// Item 3: a radius in metres is not read as r/R; negative numbers are
// values, not flags.
#[test]
fn tip_radius_is_only_the_lower_rotors_and_in_range() {
    let dir = temp_dir("tip-radius");
    let base = ramasamy_text();
    for (name, text, needles) in [
        (
            "metres",
            base.replace("tip_radius = 1.0", "tip_radius = 0.18"),
            vec!["rotor.tip_radius", "radius_m"],
        ),
        (
            "half",
            base.replace("tip_radius = 1.0", "tip_radius = 0.5"),
            vec!["rotor.tip_radius", "unit of length"],
        ),
        (
            "upper",
            format!("{base}\n[upper]\ntip_radius = 0.9\n"),
            vec!["upper.tip_radius"],
        ),
        (
            "lower",
            format!("{base}\n[lower]\ntip_radius = 0.18\n"),
            vec!["lower.tip_radius", "[0.5, 2]"],
        ),
    ] {
        let o = run(&["trim", &case_file(&dir, &format!("{name}.toml"), &text)]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", stderr(&o));
        for n in needles {
            assert!(stderr(&o).contains(n), "{name}: `{n}` not in {}", stderr(&o));
        }
    }
    let ok = format!("{base}\n[lower]\ntip_radius = 0.95\n");
    let o = run(&["trim", &case_file(&dir, "ok.toml", &ok), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (arg, value) in [("--ct", "-0.001"), ("--z-over-d", "-0.1")] {
        let o = run(&["trim", "ramasamy", arg, value]);
        assert_eq!(o.status.code(), Some(2));
        let e = stderr(&o);
        assert!(
            !e.contains("unexpected argument") && e.contains(value),
            "{arg} {value}: {e}"
        );
    }
}

// Item 2: newtons, watts, N·m, RPM and the loadings wherever the case has
// dimensions; a case in RPM and diameter.
#[test]
fn dimensional_results_everywhere_and_rpm_diameter_inputs() {
    let dir = temp_dir("dimensions");
    let rpm = ramasamy_text().replace(
        "climb_ratio = 0.0",
        "climb_ratio = 0.0\ndiameter_m = 1.322\nrpm = 800\ndensity_kg_m3 = 1.225",
    );
    let speed = ramasamy_text().replace(
        "climb_ratio = 0.0",
        "climb_ratio = 0.0\nradius_m = 0.661\ntip_speed_m_s = 55.375",
    );
    let (rpm, speed) = (
        case_file(&dir, "rpm.toml", &rpm),
        case_file(&dir, "speed.toml", &speed),
    );
    let a = json(&run(&[
        "trim",
        &rpm,
        "--ct",
        "0.014",
        "--z-over-d",
        "0.25",
        "--json",
    ]));
    let b = json(&run(&[
        "trim",
        &speed,
        "--ct",
        "0.014",
        "--z-over-d",
        "0.25",
        "--json",
    ]));
    // 800 RPM on R = 0.661 m: ΩR = 800·2π/60·0.661 = 55.3757 m/s.
    let d = &a["dimensional"];
    assert!((d["rpm"].as_f64().unwrap() - 800.0).abs() < 1e-9);
    assert!((d["tip_speed_m_s"].as_f64().unwrap() - 55.375807).abs() < 1e-5);
    assert!((b["dimensional"]["rpm"].as_f64().unwrap() - 799.99).abs() < 0.02);
    // T = C_T ρ π R² (ΩR)², by hand from the JSON's own C_T.
    let (r, v, rho) = (0.661_f64, 800.0 * std::f64::consts::TAU / 60.0 * 0.661, 1.225);
    let ct = a["upper"]["ct"].as_f64().unwrap() + a["lower"]["ct"].as_f64().unwrap();
    let cp = a["upper"]["cp"].as_f64().unwrap() + a["lower"]["cp"].as_f64().unwrap();
    let area = std::f64::consts::PI * r * r;
    let t = ct * rho * area * v * v;
    let p = cp * rho * area * v.powi(3);
    assert!((d["thrust_n"].as_f64().unwrap() - t).abs() < 1e-9 * t);
    assert!((d["power_w"].as_f64().unwrap() - p).abs() < 1e-9 * p);
    assert!((d["disk_loading_n_m2"].as_f64().unwrap() - t / area).abs() < 1e-9 * t);
    assert!((d["power_loading_n_w"].as_f64().unwrap() - t / p).abs() < 1e-9);
    let q = a["upper"]["cp"].as_f64().unwrap() * rho * area * v * v * r;
    assert!((a["upper"]["torque_n_m"].as_f64().unwrap() - q).abs() < 1e-9 * q);
    // Text tables.
    let o = run(&["trim", &rpm, "--ct", "0.014", "--z-over-d", "0.25"]);
    for n in [
        "thrust (N)",
        "power (W)",
        "torque (N·m)",
        "800 RPM",
        "N/W",
        "N/m²",
    ] {
        assert!(stdout(&o).contains(n), "trim text lacks {n}: {}", stdout(&o));
    }
    let o = run(&["sweep", &rpm]);
    for n in ["T N", "P W", "Qu N·m", "T/P N/W", "DL N/m²", "800 RPM"] {
        assert!(stdout(&o).contains(n), "sweep text lacks {n}");
    }
    let s = json(&run(&["single", &rpm, "--ct", "0.007", "--json"]));
    assert!(s["dimensional"]["thrust_n"].as_f64().unwrap() > 0.0);
    assert!(s["torque_n_m"].as_f64().unwrap() > 0.0);
    let s = stdout(&run(&["single", &rpm, "--ct", "0.007"]));
    assert!(s.contains(" N (") && s.contains(" W, torque"), "{s}");
    let sweep = json(&run(&["sweep", &rpm, "--json"]));
    assert!(sweep["points"][0]["dimensional"]["thrust_n"].is_number());
    // The report's CSV.
    let out = dir.join("report");
    let o = run(&["run", &rpm, "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    for k in [
        "rpm",
        "thrust_n",
        "power_w",
        "torque_upper_n_m",
        "disk_loading_n_m2",
        "power_loading_n_w",
    ] {
        let i = header
            .iter()
            .position(|h| *h == k)
            .unwrap_or_else(|| panic!("no {k} column"));
        assert!(row[i].parse::<f64>().unwrap() > 0.0, "{k}");
    }
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("T (N)") && html.contains("P (W)"));
    // Both size keys, or a size without a speed, are errors naming them.
    let both = rpm.replace("rpm.toml", "both.toml");
    std::fs::write(
        &both,
        ramasamy_text().replace(
            "climb_ratio = 0.0",
            "climb_ratio = 0.0\nradius_m = 1\ndiameter_m = 2\nrpm = 5",
        ),
    )
    .unwrap();
    let o = run(&["trim", &both]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("diameter_m") && stderr(&o).contains("not both"));
}

// Item 5: the printed summary has each rotor's thrust and the power, and
// says what its columns mean.
#[test]
fn the_run_summary_has_power_per_rotor_thrust_and_a_legend() {
    let o = run(&["sweep", "ramasamy"]);
    let out = stdout(&o);
    assert_eq!(out.lines().next(), Some("coupling model: paper"), "{out}");
    let head = out.lines().nth(2).unwrap();
    for col in ["C_Tu", "C_Tl", "C_P", "FM23"] {
        assert!(head.split_whitespace().any(|c| c == col), "{col} not in {head}");
    }
    for meaning in ["C_P = C_Pu + C_Pl", "eq. 23", "√2", "κ_sep, κ_int:"] {
        assert!(out.contains(meaning), "legend lacks {meaning}");
    }
}

// Item 8: warnings on stderr and in the JSON.
#[test]
fn points_outside_the_models_validity_warn() {
    let dir = temp_dir("warnings");
    let o = run(&["trim", "ramasamy", "--ct", "0.03", "--z-over-d", "0.25", "--json"]);
    let v = json(&o);
    let w = v["warnings"].as_array().unwrap();
    assert!(
        w.iter()
            .any(|w| w.as_str().unwrap().contains("linear polar without stall")),
        "{w:?}"
    );
    assert!(stderr(&o).contains("warning"), "{}", stderr(&o));
    let v = json(&run(&[
        "trim",
        "ramasamy",
        "--ct",
        "0.007",
        "--z-over-d",
        "0.25",
        "--json",
    ]));
    assert!(v["warnings"].as_array().unwrap().is_empty(), "{}", v["warnings"]);
    let o = run(&["single", "ramasamy", "--pitch-deg", "60", "--json"]);
    assert!(stderr(&o).contains("collective 60.0°"), "{}", stderr(&o));
    // A fitted polar with negative drag in the α range used.
    let negative = stdout(&run(&["cases", "harrington-1"])).replace(
        "cd = [0.011348841914662665, -0.01994333476038598, 0.760787115770809]",
        "cd = [0.011, -0.02, -0.5]",
    );
    let o = run(&[
        "calibrate",
        &case_file(&dir, "negative.toml", &negative),
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/validation/data/harrington/R1_coax_500.csv"
        ),
        "--params",
        "a",
    ]);
    assert!(
        stderr(&o).contains("drag") && stderr(&o).contains("negative"),
        "{}",
        stderr(&o)
    );
}

// Item 10: messages that say what the user got wrong.
#[test]
fn small_messages_say_what_is_wrong() {
    let o = run(&["trim", "ramasamyy"]);
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        !e.contains("cannot read case file")
            && e.contains("did you mean `ramasamy`")
            && e.contains("harrington-1"),
        "{e}"
    );
    let o = run(&["single", "ramasamy"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--pitch-deg") && stderr(&o).contains("--ct"),
        "{}",
        stderr(&o)
    );
    let v = json(&run(&["trim", "ramasamy", "--sensitivities"]));
    assert!(v["sensitivities"]["cp"]["a"].is_number());
    let dir = temp_dir("messages");
    let polar = ramasamy_text().replace(
        "kind = \"linear\"\nlift_slope = 5.73\ncd = [0.0087, -0.0216, 0.4]",
        "kind = \"table\"\nfile = \"no-such-polar.dat\"",
    );
    let o = run(&["trim", &case_file(&dir, "polar.toml", &polar)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("cannot read polar file") && stderr(&o).contains("no-such-polar.dat"),
        "{}",
        stderr(&o)
    );
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(!readme.contains("names the key, line and allowed range"));
    for f in ["ramasamy", "harrington-1", "harrington-2"] {
        assert!(!stdout(&run(&["cases", f])).contains("SPEC"), "{f} cites SPEC");
    }
}

// Item 11: a file that never ends is refused at a size cap, fast.
#[test]
fn endless_files_are_refused_with_exit_2() {
    let dir = temp_dir("endless");
    let polar = ramasamy_text().replace(
        "kind = \"linear\"\nlift_slope = 5.73\ncd = [0.0087, -0.0216, 0.4]",
        "kind = \"table\"\nfile = \"/dev/zero\"",
    );
    let polar = case_file(&dir, "endless.toml", &polar);
    for args in [
        vec!["trim", polar.as_str()],
        vec!["trim", "/dev/zero"],
        vec!["calibrate", "harrington-1", "/dev/zero"],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("too large"), "{args:?}: {}", stderr(&o));
    }
}

/// The `width` attribute of an SVG document.
fn svg_width(svg: &str) -> f64 {
    svg.split("width=\"")
        .nth(1)
        .and_then(|w| w.split('"').next())
        .and_then(|w| w.parse().ok())
        .expect("an SVG width")
}

// Item 9: markers for measured data, nothing clipped or hidden, fig16 at
// the case's separations, subscripts.
#[test]
fn figures_show_everything_at_the_cases_separations() {
    let dir = temp_dir("figures");
    let out = dir.join("report");
    let o = run(&["run", "harrington-1", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let read = |stem: &str| std::fs::read_to_string(out.join(format!("{stem}_ct0.003.svg"))).unwrap();
    // Harrington rotor 1 is run at its one separation, 0.093.
    let fig16 = read("fig16a_dct_dr");
    assert!(
        fig16.contains("Z/d = 0.093") && !fig16.contains("Z/d = 0.15"),
        "fig16"
    );
    assert_eq!(fig16.matches("class=\"series\"").count(), 2);
    // Every legend label fits inside the SVG (13 px text, at most 7.6 px a
    // character, starting 46 px right of the 546 px plot area at x = 84).
    for stem in ["fig14_loss_factors", "fig10_figure_of_merit", "fig12_power"] {
        let svg = read(stem);
        let longest = svg
            .split("data-name=\"")
            .skip(1)
            .map(|s| s.split('"').next().unwrap().replace("&amp;", "&").chars().count())
            .max()
            .unwrap();
        assert!(
            svg_width(&svg) >= 84.0 + 546.0 + 46.0 + 7.6 * longest as f64,
            "{stem}: legend clipped"
        );
    }
    // fig12: the upper total is drawn wide under the equal lower total.
    assert!(read("fig12_power").contains("stroke-width=\"6\""));
    // Subscripts, not underscores.
    let fig11 = read("fig11b_thrust");
    assert!(
        fig11.contains("baseline-shift=\"sub\"") && !fig11.contains(">C_T"),
        "subscripts"
    );
    // Measured data as markers (no line), coloured like their model.
    let val = dir.join("validation");
    let o = run(&["validate", "--quiet", "--out", val.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tm = std::fs::read_to_string(val.join("tmotor_thrust.svg")).unwrap();
    let line_of = |name: &str| {
        let at = tm.find(&format!("data-name=\"{name}\"")).unwrap();
        tm[at..].split('>').next().unwrap().to_string()
    };
    assert!(line_of("upper, measured").contains("stroke=\"none\""));
    let colour = |s: &str| {
        s.split("stroke=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .to_string()
    };
    let measured = &tm[tm.find("data-name=\"upper, measured\"").unwrap()..];
    let marker_colour = measured
        .split("stroke=\"")
        .nth(2)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert_eq!(
        marker_colour,
        colour(&line_of("upper, coax-bemt")),
        "model and data share a colour"
    );
}

/// Runs `args` with stdout a pipe that is closed after `lines` lines have
/// been read (0: closed before the command writes anything); its exit code
/// and stderr.
fn with_stdout_closed_after(args: &[&str], lines: usize) -> (Option<i32>, String) {
    use std::io::{BufRead, BufReader, Read};
    use std::process::Stdio;
    let mut child = bin()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut reader = BufReader::new(child.stdout.take().unwrap());
    for _ in 0..lines {
        let mut line = String::new();
        assert!(
            reader.read_line(&mut line).unwrap() > 0,
            "{args:?}: fewer than {lines} lines"
        );
    }
    drop(reader);
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (child.wait().unwrap().code(), err)
}

#[test]
fn a_closed_stdout_ends_every_command_quietly_with_exit_0() {
    let dir = temp_dir("closed-pipe");
    let out = dir.join("report");
    let out = out.to_str().unwrap();
    // 550 kB of JSON: the command blocks on the full pipe, which is then
    // closed after one line; the others find it closed before they write.
    let cases: [(&[&str], usize); 6] = [
        (&["sweep", "ramasamy", "--json", "--sections"], 1),
        (&["sweep", "ramasamy"], 0),
        (&["trim", "ramasamy"], 0),
        (&["trim", "ramasamy", "--sensitivities"], 0),
        (&["run", "ramasamy", "--quiet", "--out", out], 0),
        (&["cases", "ramasamy"], 0),
    ];
    for (args, lines) in cases {
        let (code, err) = with_stdout_closed_after(args, lines);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(!err.contains("internal error"), "{args:?}: {err}");
        assert!(!err.contains("cannot write"), "{args:?}: {err}");
    }
    // `run` still wrote its report folder.
    assert!(dir.join("report").join("index.html").is_file());
    // Closed after its first line, the way `| head -1` does it.
    for args in [["sweep", "ramasamy"], ["trim", "ramasamy"]] {
        let (code, err) = with_stdout_closed_after(&args, 1);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(!err.contains("internal error"), "{args:?}: {err}");
    }
}

#[test]
fn a_stdout_that_cannot_be_written_is_exit_1() {
    let full = std::fs::File::create("/dev/full").expect("/dev/full");
    let o = bin().args(["cases", "ramasamy"]).stdout(full).output().unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write to stdout"), "{}", stderr(&o));
}

/// A coaxial drone pair (2 + 2 blades, R = 0.381 m, 20° root to 8° tip,
/// 0.1 m apart, 3000 RPM, 60 N) with `chord` (c/R; 0.045 m is 0.118) and
/// `radius_m`.
fn drone(chord: &str, radius_m: &str) -> String {
    format!(
        r#"name = "drone"
[rotor]
blades = 2
root_cutout = 0.15
chord = {chord}
twist_deg = -14.12
stations = 50
[rotor.airfoil]
kind = "linear"
lift_slope = 5.73
cd = [0.0087, -0.0216, 0.4]
[coupling]
model = "paper"
[operating]
ct = 0.0075
z_over_d = 0.131
radius_m = {radius_m}
rpm = 3000
"#
    )
}

/// What marks the warnings on a case's inputs and a point's loading.
const INPUT_WARNINGS: [&str; 7] = [
    "chord c/R",
    "solidity",
    "radius R =",
    "tip Mach",
    "disk loading",
    "negative at the torque-balanced trim",
    "Reynolds numbers outside",
];

/// The warnings of `trim --json` on a case file of `text`, and the stderr
/// of the plain `trim`.
fn trim_warnings(dir: &TempDir, name: &str, text: &str) -> (Vec<String>, String) {
    let path = case_file(dir, name, text);
    let v = json(&run(&["trim", &path, "--json"]));
    let w = v["warnings"].as_array().unwrap();
    let w = w.iter().map(|x| x.as_str().unwrap().to_string()).collect();
    let o = run(&["trim", &path]);
    assert!(o.status.success(), "{}", stderr(&o));
    (w, stderr(&o))
}

fn has(warnings: &[String], parts: &[&str]) -> bool {
    warnings.iter().any(|w| parts.iter().all(|p| w.contains(p)))
}

#[test]
fn a_chord_out_of_range_warns_with_its_value_and_key() {
    let dir = temp_dir("warn-chord");
    // c/R = 45 (a chord in millimetres): chord and solidity.
    let (w, err) = trim_warnings(&dir, "c45.toml", &drone("45", "0.381"));
    assert!(
        has(
            &w,
            &["upper rotor: chord c/R = 45.0000", "rotor.chord", "[0.01, 0.5]"]
        ),
        "{w:?}"
    );
    assert!(
        has(&w, &["lower rotor: solidity σ = ", "rotor.chord", "[0.01, 0.3]"]),
        "{w:?}"
    );
    assert!(err.contains("warning: upper rotor: chord c/R = 45.0000"), "{err}");
    // Too slender, and only where the file says so.
    let text = drone("0.118", "0.381").replace("[operating]", "[lower]\nchord = 0.005\n[operating]");
    let (w, _) = trim_warnings(&dir, "c0005.toml", &text);
    assert!(
        has(&w, &["lower rotor: chord c/R = 0.0050", "(lower.chord)"]),
        "{w:?}"
    );
    assert!(!has(&w, &["upper rotor: chord"]), "{w:?}");
}

#[test]
fn a_lower_rotor_pushing_down_at_the_torque_balance_warns() {
    let dir = temp_dir("warn-negative-thrust");
    // A lower blade three times the upper's chord at a light total thrust:
    // its profile torque alone outweighs the upper rotor's, so the torque
    // balance needs it to push down (C_T,l ≈ −0.0007).
    let text = drone("0.1", "0.381")
        .replace("ct = 0.0075", "ct = 0.002")
        .replace("[operating]", "[lower]\nchord = 0.3\n[operating]");
    let (w, err) = trim_warnings(&dir, "negative.toml", &text);
    let marks = [
        "lower rotor thrust C_T = -",
        "negative at the torque-balanced trim",
    ];
    assert!(has(&w, &marks), "{w:?}");
    assert!(err.contains("warning: lower rotor thrust C_T = -"), "{err}");
    // The same pair at its design thrust pushes up: no such warning.
    let (w, _) = trim_warnings(&dir, "positive.toml", &drone("0.1", "0.381"));
    assert!(!has(&w, &marks), "{w:?}");
}

#[test]
fn a_radius_in_inches_warns_by_tip_mach_and_disk_loading() {
    let dir = temp_dir("warn-radius");
    // 15 (inches typed as metres) at 3000 RPM: ΩR = 4712 m/s.
    let (w, _) = trim_warnings(&dir, "r15.toml", &drone("0.118", "15"));
    assert!(
        has(&w, &["tip Mach number 13.8", "operating.rpm = 3000", "340.3 m/s"]),
        "{w:?}"
    );
    assert!(has(&w, &["disk loading ", "N/m²", "above 1500"]), "{w:?}");
    // A radius no rotor has.
    let (w, _) = trim_warnings(&dir, "r20.toml", &drone("0.118", "20"));
    assert!(
        has(&w, &["radius R = 20 m (operating.radius_m)", "[0.01, 16]"]),
        "{w:?}"
    );
    // In the report (the case's warnings once, above the points') and the
    // single rotor's JSON too.
    let path = case_file(
        &dir,
        "r20-run.toml",
        &drone("0.118", "20").replace("z_over_d = 0.131", "z_over_d = [0.131, 0.2]"),
    );
    let out = dir.join("report");
    let o = run(&["run", &path, "--quiet", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert_eq!(html.matches("radius R = 20 m").count(), 1, "said once");
    assert_eq!(html.matches("disk loading ").count(), 2, "at each point");
    assert_eq!(
        stderr(&o).matches("radius R = 20 m").count(),
        1,
        "said once: {}",
        stderr(&o)
    );
    let v = json(&run(&["single", &path, "--pitch-deg", "8", "--json"]));
    assert!(v["warnings"].to_string().contains("radius R = 20 m"), "{v}");
    let text = drone("0.118", "0.381").replace("radius_m = 0.381", "diameter_m = 0.01");
    let (w, _) = trim_warnings(&dir, "d001.toml", &text);
    assert!(has(&w, &["radius R = 0.005 m (operating.diameter_m)"]), "{w:?}");
    // The same pair at its real size warns of none of them.
    let (w, _) = trim_warnings(&dir, "drone.toml", &drone("0.118", "0.381"));
    for m in INPUT_WARNINGS {
        assert!(!has(&w, &[m]), "{m}: {w:?}");
    }
}

#[test]
fn a_chord_in_metres_where_c_over_r_is_expected_is_in_range() {
    // 0.045 m typed as c/R is c/R = 0.045 (solidity 0.029): a slender but
    // real blade, so none of the input warnings (the slip shows only as
    // stations past stall).
    let dir = temp_dir("warn-chord-m");
    let (w, _) = trim_warnings(&dir, "c0045.toml", &drone("0.045", "0.381"));
    for m in INPUT_WARNINGS {
        assert!(!has(&w, &[m]), "{m}: {w:?}");
    }
}

#[test]
fn stations_outside_the_reynolds_tables_warn() {
    let dir = temp_dir("warn-reynolds");
    let root = env!("CARGO_MANIFEST_DIR");
    let case = |re: &str| {
        format!(
            "[rotor]\nblades = 2\nroot_cutout = 0.2\nchord = 0.12\nstations = 30\n[rotor.airfoil]\n\
             kind = \"reynolds\"\nfiles = [\"{root}/validation/data/tmotor28/GOE_450.dat\", \
             \"{root}/validation/data/tmotor28/NACA_4412.dat\"]\nreynolds = {re}\n\
             [operating]\nct = 0.006\nz_over_d = 0.1\nradius_m = 1.0\ntip_speed_m_s = 50.0\n"
        )
    };
    // Re = ρ ΩR r c R / μ from 8e4 to 4e5 along the blade.
    let (w, _) = trim_warnings(&dir, "re.toml", &case("[1e5, 1e6]"));
    assert!(
        has(
            &w,
            &[
                "upper rotor: ",
                "outside the polar tables' 1.000e5 to 1.000e6",
                "airfoil.reynolds"
            ]
        ),
        "{w:?}"
    );
    let (w, _) = trim_warnings(&dir, "re-wide.toml", &case("[5e4, 1e6]"));
    assert!(!has(&w, &["Reynolds numbers outside"]), "{w:?}");
}

#[test]
fn the_builtin_cases_raise_none_of_the_input_warnings() {
    let list = stdout(&run(&["cases"]));
    let names: Vec<&str> = list.lines().filter_map(|l| l.split_whitespace().next()).collect();
    assert!(names.len() >= 3, "{list}");
    for name in names {
        let v = json(&run(&["sweep", name, "--json"]));
        let points = v["points"].as_array().unwrap();
        assert!(!points.is_empty(), "{name}");
        for p in points {
            let w = p["warnings"].to_string();
            for m in INPUT_WARNINGS {
                assert!(!w.contains(m), "{name}: {m}: {w}");
            }
        }
    }
}

#[test]
fn a_case_without_a_model_line_runs_vortex_and_every_output_names_its_model() {
    let dir = temp_dir("default-model");
    // The built-in cases write model = "paper"; without the line, vortex.
    let builtin = ramasamy_text();
    assert!(builtin.contains("model = \"paper\""), "{builtin}");
    let bare = case_file(&dir, "bare.toml", &crate::common::without_model_line(&builtin));
    let vortex = case_file(
        &dir,
        "vortex.toml",
        &crate::common::without_model_line(&builtin)
            .replace("[coupling]\n", "[coupling]\nmodel = \"vortex\"\n"),
    );
    let trim = |case: &str| json(&run(&["trim", case, "--json"]));
    let (b, v, p) = (trim(&bare), trim(&vortex), trim("ramasamy"));
    assert_eq!(b["coupling"], "vortex");
    assert_eq!(p["coupling"], "paper");
    assert_eq!(b["theta_lower_deg"], v["theta_lower_deg"]);
    assert_ne!(b["theta_lower_deg"], p["theta_lower_deg"]);
    let sweep = json(&run(&["sweep", &bare, "--json"]));
    let points = sweep["points"].as_array().unwrap();
    assert!(points.iter().all(|q| q["coupling"] == "vortex"));
    for args in [vec!["trim", bare.as_str()], vec!["sweep", bare.as_str()]] {
        let out = stdout(&run(&args));
        assert!(
            out.lines().any(|l| l == "coupling model: vortex"),
            "{args:?}: {out}"
        );
    }
    let report = dir.path().join("report");
    run(&["run", &bare, "--quiet", "--out", report.to_str().unwrap()]);
    let index = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(index.contains("Coupling model: <code>vortex</code>"));
}

/// The fenced block of `lang` that follows `after` in the README.
fn readme_block(after: &str, lang: &str) -> String {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let from = readme.find(after).expect("the README's section");
    let fence = format!("```{lang}\n");
    let start = readme[from..].find(&fence).expect("a fenced block") + from + fence.len();
    let end = readme[start..].find("```").unwrap() + start;
    readme[start..end].to_string()
}

/// Runs the `cargo run --release -- …` command of the README's `section`
/// (its first `sh` block) as the binary from the repository's root and
/// asserts that it succeeds and prints every line of the section's first
/// `text` block; the command's arguments.
fn run_readme_command(section: &str) -> Vec<String> {
    let root = env!("CARGO_MANIFEST_DIR");
    let command = readme_block(section, "sh");
    let args: Vec<String> = command
        .trim()
        .strip_prefix("cargo run --release -- ")
        .expect("the README's command")
        .split_whitespace()
        .map(str::to_string)
        .collect();
    let o = bin().current_dir(root).args(&args).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    for line in readme_block(section, "text").lines() {
        assert!(out.lines().any(|l| l == line), "{line:?} not in\n{out}");
    }
    args
}

#[test]
fn the_readmes_drone_example_runs_as_written_and_prints_what_it_shows() {
    let root = env!("CARGO_MANIFEST_DIR");
    let case = std::fs::read_to_string(format!("{root}/examples/drone.toml")).unwrap();
    assert_eq!(readme_block("### A coaxial drone", "toml"), case);
    let args = run_readme_command("### A coaxial drone");
    // 60 N in all, equal torques (hand check of the printed rows).
    let v = json(
        &bin()
            .current_dir(root)
            .args([args[0].as_str(), args[1].as_str(), "--json"])
            .output()
            .unwrap(),
    );
    let (tu, tl) = (
        v["upper"]["thrust_n"].as_f64().unwrap(),
        v["lower"]["thrust_n"].as_f64().unwrap(),
    );
    assert!((tu + tl - 60.0).abs() < 1e-6, "{tu} + {tl}");
    let (qu, ql) = (
        v["upper"]["torque_n_m"].as_f64().unwrap(),
        v["lower"]["torque_n_m"].as_f64().unwrap(),
    );
    assert!((qu - ql).abs() < 1e-8 * qu, "{qu} {ql}");
}

#[test]
fn the_readmes_speed_trim_example_runs_as_written_and_prints_what_it_shows() {
    let root = env!("CARGO_MANIFEST_DIR");
    let section = "### Each rotor its own speed, and trims by speed";
    let drone = std::fs::read_to_string(format!("{root}/examples/drone.toml")).unwrap();
    let case = std::fs::read_to_string(format!("{root}/examples/drone-speeds.toml")).unwrap();
    assert_eq!(case, format!("{drone}\n{}", readme_block(section, "toml")));
    run_readme_command(section);
}

#[test]
fn the_readmes_speed_sweep_example_runs_as_written_and_prints_what_it_shows() {
    let root = env!("CARGO_MANIFEST_DIR");
    let section = "#### Sweeping a drone trimmed by speed";
    let one = std::fs::read_to_string(format!("{root}/examples/drone-speeds.toml")).unwrap();
    let lists = readme_block(section, "toml");
    let swept = one
        .replace("name = \"drone-pair\"", "name = \"drone-pair-sweep\"")
        .replace("thrust_n = 60\nseparation_m = 0.1\n", &lists);
    let case = std::fs::read_to_string(format!("{root}/examples/drone-speed-sweep.toml")).unwrap();
    assert_eq!(case, swept);
    run_readme_command(section);
}
