//! The C ABI: the header agrees with `src/capi.rs`, and a C
//! program compiled with the system C compiler trims the built-in case
//! through the shared library and agrees with the CLI to 1e-12.
//!
//! The shared library is built by this test with
//! `cargo rustc --release --lib --features capi --crate-type cdylib`, in the
//! same target directory (only this crate is recompiled).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::temp::TempDir;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(p: &str) -> String {
    std::fs::read_to_string(root().join(p)).unwrap()
}

/// `name → parameter count` of the functions declared by `pattern`.
fn functions(text: &str, rust: bool) -> BTreeMap<String, usize> {
    let mut out = BTreeMap::new();
    let marker = if rust { "extern \"C\" fn " } else { "coax_" };
    let mut rest = text;
    while let Some(i) = rest.find(marker) {
        let after = &rest[i + marker.len()..];
        let Some(open) = after.find('(') else { break };
        let name = if rust {
            after[..open].trim().to_string()
        } else {
            format!("coax_{}", &after[..open])
        };
        let close = after.find(')').unwrap();
        let params = after[open + 1..close].trim();
        let valid_name = name.chars().all(|c| c.is_alphanumeric() || c == '_');
        // In the header, only declarations: `... coax_name(args);`.
        let is_decl = rust
            || after[close..]
                .trim_start_matches(')')
                .trim_start()
                .starts_with(';');
        if valid_name && is_decl {
            let n = if params.is_empty() || params == "void" {
                0
            } else {
                params.split(',').filter(|p| !p.trim().is_empty()).count()
            };
            out.insert(name, n);
        }
        rest = &after[close..];
    }
    out
}

/// Field names, in order, of each struct.
fn structs(text: &str, rust: bool) -> BTreeMap<String, Vec<String>> {
    let mut out = BTreeMap::new();
    let marker = if rust {
        "pub struct Coax"
    } else {
        "typedef struct Coax"
    };
    let mut rest = text;
    while let Some(i) = rest.find(marker) {
        let after = &rest[i + marker.len() - 4..];
        let open = after.find('{').unwrap();
        let name = after[..open].trim().to_string();
        let close = after.find('}').unwrap();
        let body = &after[open + 1..close];
        let fields = body
            .lines()
            .map(|l| l.split("//").next().unwrap().split("/*").next().unwrap().trim())
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .map(|l| {
                if rust {
                    l.trim_start_matches("pub ")
                        .split(':')
                        .next()
                        .unwrap()
                        .trim()
                        .to_string()
                } else {
                    l.trim_end_matches(';')
                        .split_whitespace()
                        .last()
                        .unwrap()
                        .trim_start_matches('*')
                        .to_string()
                }
            })
            .collect();
        out.insert(name, fields);
        rest = &after[close..];
    }
    out
}

/// `COAX_* → value` of the constants.
fn constants(text: &str, rust: bool) -> BTreeMap<String, u64> {
    let eval = |e: &str| -> u64 {
        let e = e
            .trim()
            .trim_start_matches('(')
            .trim_end_matches(')')
            .replace("1u", "1");
        match e.split_once("<<") {
            Some((a, b)) => a.trim().parse::<u64>().unwrap() << b.trim().parse::<u64>().unwrap(),
            None => e.trim().parse().unwrap(),
        }
    };
    text.lines()
        .filter_map(|l| {
            let l = l.trim();
            if rust {
                let l = l.strip_prefix("pub const COAX_")?;
                let (name, rest) = l.split_once(':')?;
                let value = rest.split_once('=')?.1.trim_end_matches(';');
                Some((format!("COAX_{name}"), eval(value)))
            } else {
                let l = l.strip_prefix("#define COAX_")?;
                let (name, value) = l.split_once(' ')?;
                (name != "BEMT_H").then(|| (format!("COAX_{name}"), eval(value)))
            }
        })
        .collect()
}

#[test]
fn the_header_matches_the_rust_declarations() {
    let (rs, h) = (read("src/capi.rs"), read("include/coax_bemt.h"));
    let (fr, fh) = (functions(&rs, true), functions(&h, false));
    assert!(fr.len() >= 12, "{fr:?}");
    assert_eq!(fr, fh, "functions and their parameter counts");
    assert_eq!(structs(&rs, true), structs(&h, false), "struct fields, in order");
    let (cr, ch) = (constants(&rs, true), constants(&h, false));
    assert!(cr.len() >= 17, "{cr:?}");
    assert_eq!(cr, ch, "constants");
}

fn build_shared_library() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"));
    let status = Command::new(env!("CARGO"))
        .current_dir(root())
        .args([
            "rustc",
            "--release",
            "--lib",
            "--features",
            "capi",
            "--crate-type",
            "cdylib",
            "--quiet",
        ])
        .arg("--target-dir")
        .arg(&target)
        .status()
        .expect("cargo runs");
    assert!(status.success(), "building the shared library failed");
    target.join("release")
}

fn numbers(v: &serde_json::Value, path: &str, out: &mut BTreeMap<String, f64>) {
    match v {
        serde_json::Value::Number(n) => {
            out.insert(path.to_string(), n.as_f64().unwrap());
        }
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| numbers(x, &format!("{path}[{i}]"), out)),
        serde_json::Value::Object(m) => m
            .iter()
            .for_each(|(k, x)| numbers(x, &format!("{path}.{k}"), out)),
        _ => {}
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300)
}

/// Compiles the C program `source` (relative to the crate root) against the
/// header and the shared library in `lib` into `exe`, with `libs` added.
fn compile_c(source: &str, lib: &Path, exe: &Path, libs: &[&str]) {
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let out = Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-I"])
        .arg(root().join("include"))
        .arg(root().join(source))
        .arg("-L")
        .arg(lib)
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-lcoax_bemt")
        .args(libs)
        .arg("-o")
        .arg(exe)
        .output()
        .expect("the system C compiler runs");
    assert!(
        out.status.success(),
        "cc: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_c_program_trims_the_builtin_case_and_agrees_with_the_cli() {
    let lib = build_shared_library();
    let dir = TempDir::new("capi");
    let exe = dir.join("trim_ramasamy");
    compile_c("tests/c/trim_ramasamy.c", &lib, &exe, &["-lm"]);
    let run = Command::new(&exe).args(["0.014", "0.25"]).output().unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout).to_string();
    assert!(
        run.status.success(),
        "C program: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (scalars, json) = stdout.split_at(stdout.find('{').unwrap());

    let cli = Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args([
            "trim",
            "ramasamy",
            "--ct",
            "0.014",
            "--z-over-d",
            "0.25",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(cli.status.success());
    let cli: serde_json::Value = serde_json::from_slice(&cli.stdout).unwrap();
    let from_c: serde_json::Value = serde_json::from_str(json).unwrap();
    let (mut a, mut b) = (BTreeMap::new(), BTreeMap::new());
    numbers(&cli, "", &mut a);
    numbers(&from_c, "", &mut b);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(a.len() > 300, "{} numbers", a.len());
    for (k, x) in &a {
        assert!(close(*x, b[k]), "{k}: CLI {x} vs C {}", b[k]);
    }
    // The C struct's scalars, printed with %.17g, against the CLI's JSON.
    let want = |line: &str| -> f64 {
        match line {
            "theta_upper_deg" | "theta_lower_deg" | "ku" | "fm_coax_eq23" | "kappa_int" => {
                cli[line].as_f64().unwrap()
            }
            "ct_upper" => cli["upper"]["ct"].as_f64().unwrap(),
            "ct_lower" => cli["lower"]["ct"].as_f64().unwrap(),
            "cp_upper" => cli["upper"]["cp"].as_f64().unwrap(),
            "cp_lower" => cli["lower"]["cp"].as_f64().unwrap(),
            "sweep_points" => 16.0, // the built-in case's Z/d list
            other => panic!("unexpected key {other}"),
        }
    };
    let mut seen = 0;
    for l in scalars.lines().filter(|l| !l.trim().is_empty()) {
        let (k, v) = l.split_once(' ').unwrap();
        let v: f64 = v.parse().unwrap();
        assert!(close(v, want(k)), "{k}: C {v} vs CLI {}", want(k));
        seen += 1;
    }
    assert_eq!(seen, 10);
}

/// The files of a folder, by name.
fn folder(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect()
}

#[test]
fn a_c_program_writes_the_report_folder_the_cli_writes() {
    let lib = build_shared_library();
    let dir = TempDir::new("capi-report");
    let exe = dir.join("write_report");
    compile_c("tests/c/write_report.c", &lib, &exe, &[]);
    let (from_c, from_cli) = (dir.join("from-c"), dir.join("from-cli"));
    let run = Command::new(&exe)
        .arg("harrington-1")
        .arg(&from_c)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "C program: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let cli = Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args(["run", "harrington-1", "--quiet", "--out"])
        .arg(&from_cli)
        .output()
        .unwrap();
    assert!(cli.status.success(), "{}", String::from_utf8_lossy(&cli.stderr));
    let (a, b) = (folder(&from_c), folder(&from_cli));
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert_eq!(
        a.len(),
        3 + 5 * 12,
        "sweep.csv, sweep.json, index.html and 12 figures at each of 5 C_T"
    );
    for (name, bytes) in &a {
        assert!(bytes == &b[name], "{name} differs from the CLI's");
    }
    drop(dir);
}

/// The fenced block of `lang` that follows `after` in the README.
fn readme_block(after: &str, lang: &str) -> String {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let from = readme.find(after).expect("the README's C section");
    let rest = &readme[from..];
    let open = format!("```{lang}\n");
    let start = rest.find(&open).expect("a fenced block") + open.len();
    let end = start + rest[start..].find("```").unwrap();
    rest[start..end].to_string()
}

#[test]
fn the_readme_c_example_compiles_and_runs_as_written() {
    let lib = build_shared_library();
    let dir = TempDir::new("readme-c");
    // The README's commands run from the repository's root: here the
    // folder holds the program and links to the root's include/ and to the
    // target folder just built (the README's first command).
    std::os::unix::fs::symlink(root().join("include"), dir.join("include")).unwrap();
    std::os::unix::fs::symlink(lib.parent().unwrap(), dir.join("target")).unwrap();
    let stdout = run_readme_c_commands(dir.path(), None);
    assert!(stdout.starts_with("collectives "), "{stdout}");
    assert!(stdout.contains("\"theta_upper_deg\""), "{stdout}");
    assert_eq!(stdout.matches("Z/d ").count(), 16, "the sweep: {stdout}");
}

/// The README's C commands after its first (the build, which
/// [`build_shared_library`] ran), in one shell in `dir` with `my_program.c`
/// written there, `CARGO_TARGET_DIR` set to `target_dir` or unset; the
/// program's stdout.
fn run_readme_c_commands(dir: &Path, target_dir: Option<&Path>) -> String {
    std::fs::write(dir.join("my_program.c"), readme_block("**C and C++**", "c")).unwrap();
    let commands = readme_block("**C and C++**", "sh");
    let lines: Vec<&str> = commands.lines().collect();
    assert!(lines[0].starts_with("cargo rustc --release --lib --features capi --crate-type cdylib"));
    let script = format!("set -e\n{}", lines[1..].join("\n"));
    let mut sh = Command::new("sh");
    sh.arg("-c")
        .arg(&script)
        .current_dir(dir)
        .env_remove("LD_LIBRARY_PATH")
        .env_remove("CARGO_TARGET_DIR");
    if let Some(t) = target_dir {
        sh.env("CARGO_TARGET_DIR", t);
    }
    let o = sh.output().unwrap();
    assert!(
        o.status.success(),
        "`{script}` failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn the_readme_c_build_line_follows_cargo_target_dir() {
    let lib = build_shared_library();
    let dir = TempDir::new("readme-c-target-dir");
    // No `target` folder here: the library is found through
    // CARGO_TARGET_DIR alone.
    std::os::unix::fs::symlink(root().join("include"), dir.join("include")).unwrap();
    let stdout = run_readme_c_commands(dir.path(), Some(lib.parent().unwrap()));
    assert!(stdout.starts_with("collectives "), "{stdout}");
    assert!(!dir.join("target").exists());
}

#[test]
fn the_c_abi_carries_the_clis_sensitivities() {
    let lib = build_shared_library();
    let dir = TempDir::new("capi-sens");
    let exe = dir.join("trim_sensitivities");
    compile_c("tests/c/trim_sensitivities.c", &lib, &exe, &[]);
    let run = Command::new(&exe).args(["0.014", "0.25"]).output().unwrap();
    assert!(
        run.status.success(),
        "C program: {}",
        String::from_utf8_lossy(&run.stderr)
    );
    let cli = Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args([
            "trim",
            "ramasamy",
            "--ct",
            "0.014",
            "--z-over-d",
            "0.25",
            "--json",
            "--sensitivities",
        ])
        .output()
        .unwrap();
    assert!(cli.status.success());
    let cli: serde_json::Value = serde_json::from_slice(&cli.stdout).unwrap();
    let from_c: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    let (mut a, mut b) = (BTreeMap::new(), BTreeMap::new());
    numbers(&cli["sensitivities"], "", &mut a);
    numbers(&from_c["sensitivities"], "", &mut b);
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    assert!(
        a.contains_key(".upper.cp.lower.twist_deg"),
        "per-rotor parameters"
    );
    assert!(a.len() > 400, "{} numbers", a.len());
    for (k, x) in &a {
        assert!(close(*x, b[k]), "{k}: CLI {x} vs C {}", b[k]);
    }
    assert_eq!(cli["non_differentiable"], from_c["non_differentiable"]);
    drop(dir);
}
