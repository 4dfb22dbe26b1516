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
    check_with(browser, dir, CHECKER)
}

/// Loads `dir/index.html` through the page `checker`; its JSON.
fn check_with(browser: &Path, dir: &Path, checker: &str) -> serde_json::Value {
    std::fs::write(dir.join("check.html"), checker).unwrap();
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

/// A page that loads `index.html` in a 1280-px-wide frame and writes each
/// figure's displayed width over its natural width, by file name.
const SIZES: &str = r#"<!DOCTYPE html>
<html><body style="margin:0">
<iframe id="f" src="index.html" width="1280" height="900" style="border:0"></iframe>
<pre id="out">pending</pre>
<script>
document.getElementById('f').addEventListener('load', () => {
  const d = document.getElementById('f').contentDocument;
  const imgs = Array.from(d.querySelectorAll('figure img'));
  const wait = imgs.map(i => i.complete ? Promise.resolve()
      : new Promise(r => { i.addEventListener('load', r); i.addEventListener('error', r); }));
  Promise.all(wait).then(() => {
    const out = {};
    for (const i of imgs) {
      out[i.getAttribute('src')] = [i.getBoundingClientRect().width, i.naturalWidth];
    }
    document.getElementById('out').textContent = 'RESULT' + JSON.stringify(out) + 'END';
  });
});
</script>
</body></html>
"#;

/// The smallest displayed-over-natural width of the report's figures in a
/// 1280-px-wide window, with the figure it belongs to.
fn smallest_scale(browser: &Path, dir: &Path) -> (f64, String) {
    let v = check_with(browser, dir, SIZES);
    let sizes = v.as_object().unwrap();
    assert_eq!(sizes.len(), 24, "{v}");
    sizes
        .iter()
        .map(|(name, wn)| {
            let (shown, natural) = (wn[0].as_f64().unwrap(), wn[1].as_f64().unwrap());
            assert!(natural > 0.0, "{name} did not load: {v}");
            (shown / natural, name.clone())
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap()
}

#[test]
fn the_report_figures_show_near_their_natural_size_in_chromium() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("COAX_BEMT_REQUIRE_CHROMIUM").is_none(),
            "COAX_BEMT_REQUIRE_CHROMIUM is set but no chromium is on PATH"
        );
        eprintln!("report_html: no chromium on PATH; the figure-size check did not run");
        return;
    };
    let dir = TempDir::new("report-html-sizes");
    let out = dir.join("report");
    let o = Command::new(env!("CARGO_BIN_EXE_coax-bemt"))
        .args(["run", "ramasamy", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The figures' text is 13 px at their natural size: at 0.8 of it, at
    // least 10.4 px.
    let (scale, name) = smallest_scale(&browser, &out);
    assert!(scale >= 0.8, "{name} is shown at {scale:.3} of its natural width");

    // The check can fail: figures squeezed to 48 % of the page are found.
    let index = out.join("index.html");
    let html = std::fs::read_to_string(&index).unwrap();
    let squeezed = html.replace("</style>", "figure{width:48%}figure img{width:100%}</style>");
    std::fs::write(&index, squeezed).unwrap();
    let (scale, name) = smallest_scale(&browser, &out);
    assert!(scale < 0.6 && name.starts_with("fig12"), "{name} at {scale:.3}");
}
