//! The report folder's `index.html`, loaded in a real headless Chromium:
//! every figure renders (each `<img>` loads with a natural width), every
//! figure is captioned with the paper's figure it reproduces, and the page
//! holds the summary table, the validity warnings and the case file.
//!
//! Needs Chromium (`chromium`, Debian's package; `.ci/run` installs it).
//! Without it the test says so and passes, unless
//! `COAX_BEMT_REQUIRE_CHROMIUM=1` (set by `.ci/run`) makes it fail.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::temp::TempDir;

fn chromium() -> Option<PathBuf> {
    let names = [
        "chromium",
        "chromium-browser",
        "google-chrome",
        "google-chrome-stable",
    ];
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| names.iter().map(move |n| d.join(n)))
        .find(|p| p.is_file())
}

/// A page that loads `index.html` in a frame and writes what it finds in
/// it into `<pre id="out">` as JSON.
const CHECKER: &str = r#"<!DOCTYPE html>
<html><body>
<iframe id="f" src="index.html" width="1200" height="900"></iframe>
<pre id="out">pending</pre>
<script>
document.getElementById('f').addEventListener('load', () => {
  const d = document.getElementById('f').contentDocument;
  const imgs = Array.from(d.images);
  const wait = imgs.map(i => i.complete ? Promise.resolve()
      : new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); }));
  Promise.all(wait).then(() => {
    const figures = Array.from(d.querySelectorAll('figure'));
    const out = {
      images: imgs.length,
      broken: imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.getAttribute('src')),
      figures: figures.length,
      captioned: figures.filter(f => /the paper's Fig\. \d+/.test((f.querySelector('figcaption') || {}).textContent || '')).length,
      summary_rows: d.querySelectorAll('#summary ~ table tr').length,
      warnings: !!d.getElementById('warnings'),
      case_file: d.body.textContent.includes('[operating]'),
    };
    document.getElementById('out').textContent = 'RESULT' + JSON.stringify(out) + 'END';
  });
});
</script>
</body></html>
"#;

/// Loads `dir/index.html` through the checker page; the checker's JSON.
fn check_in_chromium(browser: &Path, dir: &Path) -> serde_json::Value {
    std::fs::write(dir.join("check.html"), CHECKER).unwrap();
    let profile = dir.join("chromium-profile");
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--allow-file-access-from-files",
            "--virtual-time-budget=20000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", dir.join("check.html").display()))
        .output()
        .expect("chromium runs");
    let dom = String::from_utf8_lossy(&out.stdout);
    let start = dom.find("RESULT").unwrap_or_else(|| {
        panic!(
            "the checker page did not finish: {dom}\n{}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    let json = &dom[start + 6..dom[start..].find("END").unwrap() + start];
    serde_json::from_str(&json.replace("&amp;", "&")).unwrap()
}

#[test]
fn the_report_index_renders_every_figure_in_chromium() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("COAX_BEMT_REQUIRE_CHROMIUM").is_none(),
            "COAX_BEMT_REQUIRE_CHROMIUM is set but no chromium is on PATH"
        );
        eprintln!("report_html: no chromium on PATH; the browser check did not run");
        return;
    };
    let dir = TempDir::new("report-html");
    let out = dir.join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args(["run", "ramasamy", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svgs = std::fs::read_dir(&out)
        .unwrap()
        .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "svg"))
        .count();
    assert_eq!(svgs, 24);
    let v = check_in_chromium(&browser, &out);
    assert_eq!(v["images"].as_u64(), Some(svgs as u64), "{v}");
    assert_eq!(v["broken"].as_array().unwrap().len(), 0, "{v}");
    assert_eq!(v["figures"].as_u64(), Some(svgs as u64), "{v}");
    assert_eq!(v["captioned"].as_u64(), Some(svgs as u64), "{v}");
    // Header + 16 separations at each of the 2 C_T.
    assert_eq!(v["summary_rows"].as_u64(), Some(2 * 17), "{v}");
    assert_eq!(v["warnings"], true, "{v}");
    assert_eq!(v["case_file"], true, "{v}");

    // The check can fail: a figure that does not load is found.
    let svg = out.join("fig09_ku_ct0.014.svg");
    std::fs::write(&svg, "not an svg").unwrap();
    let v = check_in_chromium(&browser, &out);
    assert_eq!(
        v["broken"].as_array().unwrap(),
        &vec![serde_json::Value::from("fig09_ku_ct0.014.svg")],
        "{v}"
    );
}
