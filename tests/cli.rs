//! The command-line tool, run as a user runs it.

use std::path::PathBuf;
use std::process::{Command, Output};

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

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("coax-bemt-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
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
