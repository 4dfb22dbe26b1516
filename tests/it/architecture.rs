//! The crate's layering (docs/MODEL.md, "Architecture"), checked on the
//! source: each top-level module uses only the modules its layer allows,
//! and no module imports a module that imports it back. Unit-test modules
//! (`#[cfg(test)]`) and comments are not counted.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// What each top-level module of the library may use (besides itself).
fn allowed() -> BTreeMap<&'static str, Vec<&'static str>> {
    let contracts = vec!["traits"];
    let base = vec!["traits", "error", "checks"];
    let plugins = [base.clone(), vec!["models", "wake"]].concat();
    let physics = [plugins.clone(), vec!["inflow"]].concat();
    let formulation = [physics.clone(), vec!["trim", "formulation"]].concat();
    let drivers = [formulation.clone(), vec!["solve", "dual"]].concat();
    let front = [
        drivers.clone(),
        vec!["cases", "fit", "case", "sensitivity", "report", "validation"],
    ]
    .concat();
    BTreeMap::from([
        ("traits", vec![]),
        ("error", contracts.clone()),
        ("checks", vec!["traits", "error"]),
        ("dual", contracts.clone()),
        ("models", base.clone()),
        ("wake", base.clone()),
        ("inflow", plugins.clone()),
        ("trim", contracts),
        ("formulation", [physics, vec!["trim"]].concat()),
        ("solve", formulation),
        ("cases", drivers.clone()),
        ("fit", vec![]),
        ("case", [drivers.clone(), vec!["cases", "fit"]].concat()),
        ("sensitivity", [drivers.clone(), vec!["cases", "case"]].concat()),
        ("report", [drivers.clone(), vec!["cases", "case"]].concat()),
        ("validation", front.clone()),
        ("capi", front),
    ])
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).expect("src/ is readable") {
        let path = entry.expect("a directory entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file under src/ (`inflow::pair` for src/inflow/pair.rs).
fn module_of(src: &Path, file: &Path) -> Option<Vec<String>> {
    let rel = file.strip_prefix(src).ok()?.with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    match parts.first().map(String::as_str) {
        None | Some("lib") | Some("main") | Some("cli") | Some("bin") => None,
        _ => Some(parts),
    }
}

/// The code of a file without comments and unit-test modules.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start() == "#[cfg(test)]" {
            break;
        }
        let code = line.split("//").next().unwrap_or("");
        out.push_str(code);
        out.push('\n');
    }
    out
}

/// Every `crate::a::b` path and every `super::a` (resolved against `module`).
fn uses(code: &str, module: &[String], is_mod_rs: bool) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let ident = |s: &str| -> Vec<String> {
        s.split("::")
            .map(|p| {
                p.chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect::<String>()
            })
            .take_while(|p| !p.is_empty() && p.chars().next().is_some_and(|c| c.is_lowercase()))
            .collect()
    };
    for (i, _) in code.match_indices("crate::") {
        found.push(ident(&code[i + "crate::".len()..]));
    }
    for (i, _) in code.match_indices("super::") {
        let parent = if is_mod_rs {
            module
        } else {
            &module[..module.len() - 1]
        };
        let mut path = parent[..parent.len().saturating_sub(if is_mod_rs { 1 } else { 0 })].to_vec();
        path.extend(ident(&code[i + "super::".len()..]));
        found.push(path);
    }
    found
}

fn graph() -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut modules = BTreeMap::new();
    for file in &files {
        if let Some(m) = module_of(&src, file) {
            let text = std::fs::read_to_string(file).expect("a readable source file");
            let is_mod_rs = file.file_name().is_some_and(|n| n == "mod.rs");
            modules.insert(m.clone(), (code_of(&text), is_mod_rs));
        }
    }
    let known: BTreeSet<Vec<String>> = modules.keys().cloned().collect();
    // A path names the longest known module it starts with.
    let resolve = |path: &[String]| {
        (1..=path.len())
            .rev()
            .map(|k| path[..k].to_vec())
            .find(|p| known.contains(p))
    };
    modules
        .iter()
        .map(|(m, (code, is_mod_rs))| {
            let deps = uses(code, m, *is_mod_rs)
                .iter()
                .filter_map(|p| resolve(p))
                .filter(|d| d != m)
                .collect();
            (m.clone(), deps)
        })
        .collect()
}

#[test]
fn each_layer_uses_only_the_layers_before_it() {
    let allowed = allowed();
    let mut wrong = Vec::new();
    for (module, deps) in graph() {
        let top = module[0].as_str();
        let Some(may) = allowed.get(top) else {
            wrong.push(format!("{} is in no layer", module.join("::")));
            continue;
        };
        for dep in deps {
            let to = dep[0].as_str();
            if to != top && !may.contains(&to) {
                wrong.push(format!("{} uses {}", module.join("::"), dep.join("::")));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "imports against the layering:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn no_module_imports_a_module_that_imports_it_back() {
    let g = graph();
    // Depth-first search for a cycle, reporting its path.
    fn visit(
        node: &Vec<String>,
        g: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        path: &mut Vec<Vec<String>>,
        done: &mut BTreeSet<Vec<String>>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == node) {
            return Some(path[i..].iter().map(|p| p.join("::")).collect());
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.clone());
        for next in g.get(node).into_iter().flatten() {
            if let Some(cycle) = visit(next, g, path, done) {
                return Some(cycle);
            }
        }
        path.pop();
        done.insert(node.clone());
        None
    }
    let mut done = BTreeSet::new();
    for node in g.keys() {
        if let Some(cycle) = visit(node, &g, &mut Vec::new(), &mut done) {
            panic!("import cycle: {}", cycle.join(" → "));
        }
    }
}

#[test]
fn the_checker_sees_imports() {
    // The graph is not empty and knows the layers it checks.
    let g = graph();
    let inflow_pair = vec!["inflow".to_string(), "pair".to_string()];
    let deps = g.get(&inflow_pair).expect("inflow::pair is a module");
    assert!(deps.iter().any(|d| d[0] == "models"), "{deps:?}");
    assert!(g.keys().any(|m| m[0] == "solve"));
}

/// The README's test command (the `cargo test` line of its "Two commands").
fn readme_test_command() -> String {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let block = readme
        .split("## Two commands")
        .nth(1)
        .and_then(|s| s.split("```sh\n").nth(1))
        .and_then(|s| s.split("```").next())
        .expect("the README's two commands");
    let line = block
        .lines()
        .find(|l| l.starts_with("cargo test"))
        .expect("a cargo test line");
    line.split('#').next().unwrap().trim().to_string()
}

#[test]
fn ci_runs_the_readmes_test_command_with_every_feature() {
    // Every feature's tests: src/capi/tests.rs runs only with `capi`, which
    // no default feature turns on.
    let command = readme_test_command();
    assert_eq!(command, "cargo test --release --all-features");
    let ci = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/.ci/run")).unwrap();
    // CI adds only --no-fail-fast (every failing test binary reported).
    assert!(
        ci.lines()
            .any(|l| l.trim() == command || l.trim() == format!("{command} --no-fail-fast")),
        ".ci/run does not run `{command}`"
    );
    assert!(
        !ci.lines().any(|l| l.trim() == "cargo test --release"),
        ".ci/run still runs the default features only"
    );
}
