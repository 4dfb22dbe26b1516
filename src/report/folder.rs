//! The report folder `coax-bemt run` writes: `sweep.csv`, `sweep.json`
//! (with radial distributions) and, for each C_T with trimmed points, the
//! SVG plots of the paper's figures.

use super::{FailureJson, SweepJson, figures, sweep_csv, warnings};
use crate::SolveError;
use crate::case::Case;
use crate::solve::Sweep;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a report folder could not be written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// A point of the figures (or of the sweeps, for [`write_report`])
    /// could not be solved.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// The folder or one of its files could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The folder or file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
}

/// What a report folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportFolder {
    /// The files written, by name within the folder, in the order written.
    pub files: Vec<String>,
    /// The points of the sweeps that could not be trimmed (left out of the
    /// CSV, the JSON and the plots).
    pub failures: Vec<FailureJson>,
}

fn write(path: &Path, text: &str) -> Result<(), ReportError> {
    std::fs::write(path, text).map_err(|source| ReportError::Write {
        path: path.to_path_buf(),
        source,
    })
}

fn json<T: Serialize>(v: &T) -> String {
    serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// Writes the report folder of already computed `sweeps` of `case` (as
/// [`Case::sweeps`] gives them) to `out`, creating it: `sweep.csv`,
/// `sweep.json` and the SVG figures of each sweep with trimmed points
/// ([`figures()`], which solves a few more points). Files are written as
/// they are ready, so after an error the folder may hold some of them.
pub fn write_report_folder(
    case: &Case,
    sweeps: &[Sweep<f64>],
    out: &Path,
) -> Result<ReportFolder, ReportError> {
    std::fs::create_dir_all(out).map_err(|source| ReportError::Write {
        path: out.to_path_buf(),
        source,
    })?;
    write(
        &out.join("sweep.csv"),
        &sweep_csv(sweeps, case.dimensions.as_ref(), case.coaxial.speed_ratio()),
    )?;
    let all = SweepJson::for_case(case, sweeps, true);
    write(&out.join("sweep.json"), &json(&all))?;
    let mut files = vec!["sweep.csv".to_string(), "sweep.json".to_string()];
    let mut figure_names = Vec::new();
    for s in sweeps.iter().filter(|s| !s.points.is_empty()) {
        for (stem, plot) in figures(case, s)? {
            let name = format!("{stem}.svg");
            write(&out.join(&name), &plot.to_svg())?;
            figure_names.push((s.ct_required, stem, plot.title.clone()));
            files.push(name);
        }
    }
    write(&out.join("index.html"), &index_html(case, sweeps, &figure_names))?;
    files.push("index.html".to_string());
    Ok(ReportFolder {
        files,
        failures: all.failures,
    })
}

/// Runs every sweep of `case` and writes its report folder to `out`, the
/// folder `coax-bemt run CASE --out OUT` writes (the same files, byte for
/// byte). Points that cannot be trimmed are listed in
/// [`ReportFolder::failures`], not errors.
pub fn write_report(case: &Case, out: &Path) -> Result<ReportFolder, ReportError> {
    let sweeps = case.sweeps()?;
    write_report_folder(case, &sweeps, out)
}

/// Text made safe for HTML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The paper's figure a report figure reproduces (the paper shows the
/// lower C_T of a case in Figs. 17-19, the higher in Figs. 9-16).
pub fn paper_figure(stem: &str, lower_thrust: bool) -> String {
    let fig = stem.split('_').next().unwrap_or(stem);
    let (number, what) = match fig {
        "fig08" => (
            "8",
            "convergence of the iterative (nested) solution, upper and lower C_T per coupling sweep",
        ),
        "fig09" => ("9", "upper-to-lower wake contraction K_u against separation"),
        "fig10" => (
            "10",
            "figures of merit of each rotor and of the pair (eqs. 23 and 24)",
        ),
        "fig11a" => ("11(a)", "lower-to-upper thrust ratio"),
        "fig11b" if lower_thrust => ("17", "each rotor's thrust coefficient, lower C_T"),
        "fig11b" => ("11(b)", "each rotor's thrust coefficient"),
        "fig12" if lower_thrust => ("18", "induced, profile and total power of each rotor, lower C_T"),
        "fig12" => ("12", "induced, profile and total power of each rotor"),
        "fig13" => ("13", "upper and lower collective pitch at torque balance"),
        "fig14" => ("14", "coaxial loss factors κ_sep and κ_int"),
        "fig15" => ("15", "rotor-to-rotor interference factors κ_u and κ_l"),
        "fig16a" if lower_thrust => ("19(a)", "radial distribution of dC_T/dr, lower C_T"),
        "fig16b" if lower_thrust => ("19(b)", "radial distribution of the inflow ratio, lower C_T"),
        "fig16c" if lower_thrust => ("19(c)", "radial distribution of the angle of attack, lower C_T"),
        "fig16a" => ("16(a)", "radial distribution of dC_T/dr"),
        "fig16b" => ("16(b)", "radial distribution of the inflow ratio"),
        "fig16c" => ("16(c)", "radial distribution of the angle of attack"),
        _ => return "a figure of this report".into(),
    };
    format!("the paper's Fig. {number}: {what}")
}

/// The report's `index.html`: the summary table of every sweep, every
/// figure with a caption naming the paper figure it reproduces, the
/// validity warnings and the case file. Self-contained (the SVG files are
/// beside it), no scripts.
fn index_html(case: &Case, sweeps: &[Sweep<f64>], figs: &[(f64, String, String)]) -> String {
    let mut h = html_head(case);
    h.push_str(&warnings_html(case, sweeps));
    h.push_str(&summary_html(case, sweeps));
    h.push_str(&figures_html(sweeps, figs));
    h.push_str(&format!(
        "<h2 id=\"case\">The case file</h2>\n<pre>{}</pre>\n</body>\n</html>\n",
        escape(&case.file.to_toml())
    ));
    h
}

/// The page's head, title, description, coupling model and file links.
fn html_head(case: &Case) -> String {
    let mut h = String::new();
    let title = escape(&case.name);
    h.push_str(&format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>coax-bemt report: {title}</title>\n\
<style>body{{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em}}\
table{{border-collapse:collapse;font-size:0.85em}}td,th{{border:1px solid #ccc;padding:2px 5px;text-align:right}}\
figure{{display:inline-block;box-sizing:border-box;max-width:100%;margin:0 0 1em;padding-right:1em;vertical-align:top}}\
figure img{{display:block;max-width:100%;height:auto}}figcaption{{font-size:0.85em;width:0;min-width:100%}}pre{{background:#f4f4f4;padding:0.5em;overflow-x:auto}}\
.warn{{color:#a33}}</style>\n</head>\n<body>\n<h1>coax-bemt report: {title}</h1>\n"
    ));
    if let Some(d) = &case.file.description {
        h.push_str(&format!("<p>{}</p>\n", escape(d)));
    }
    h.push_str(&format!(
        "<p>Coupling model: <code>{}</code>.</p>\n",
        case.coupling_name()
    ));
    h.push_str("<p>Files: <a href=\"sweep.csv\">sweep.csv</a>, <a href=\"sweep.json\">sweep.json</a> (with radial distributions).</p>\n");
    h
}

/// The validity warnings of the case and of every point, and the points
/// that did not trim.
fn warnings_html(case: &Case, sweeps: &[Sweep<f64>]) -> String {
    let mut h = String::new();
    // Warnings first: they qualify everything below.
    let mut warned = warnings::case_inputs(case);
    for s in sweeps {
        for p in &s.points {
            for w in warnings::point_results(case, p) {
                warned.push(format!(
                    "C_T = {}, Z/d = {}: {w}",
                    s.ct_required, p.solution.z_over_d
                ));
            }
        }
        for f in &s.failures {
            warned.push(format!(
                "C_T = {}, Z/d = {}: not trimmed: {}",
                s.ct_required, f.z_over_d, f.error
            ));
        }
    }
    h.push_str("<h2 id=\"warnings\">Validity warnings</h2>\n");
    if warned.is_empty() {
        h.push_str("<p>None: the case and every point stay within the model's stated ranges (chord, solidity, radius, tip Mach number and disk loading within those of rotors flown, stations below the linear polar's stall angle, collectives within the small-angle range).</p>\n");
    } else {
        h.push_str("<ul class=\"warn\">\n");
        for w in &warned {
            h.push_str(&format!("<li>{}</li>\n", escape(w)));
        }
        h.push_str("</ul>\n");
    }
    h
}

/// The summary table of every sweep.
fn summary_html(case: &Case, sweeps: &[Sweep<f64>]) -> String {
    let mut h = String::new();
    h.push_str("<h2 id=\"summary\">Summary</h2>\n");
    let (dims, ratio) = (case.dimensions.as_ref(), case.coaxial.speed_ratio());
    for s in sweeps {
        h.push_str(&format!(
            "<h3>C_T,req = {}, climb ratio = {}</h3>\n<table>\n<tr>",
            s.ct_required, s.climb_ratio
        ));
        let mut head = vec![
            "Z/d",
            "K_u",
            "C_Tu",
            "C_Tl",
            "C_P",
            "θu (°)",
            "θl (°)",
            "FM_u",
            "FM_l",
            "FM eq. 23",
            "FM eq. 24",
            "κ_sep",
            "κ_int",
            "κ_u",
            "κ_l",
        ];
        if dims.is_some() {
            head.extend([
                "T (N)",
                "P (W)",
                "Q_u (N·m)",
                "Q_l (N·m)",
                "T/P (N/W)",
                "DL (N/m²)",
            ]);
        }
        for c in head {
            h.push_str(&format!("<th>{}</th>", escape(c)));
        }
        h.push_str("</tr>\n");
        let opt = |v: Option<f64>| v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "–".into());
        for p in &s.points {
            let q = &p.solution;
            let (ct, cp) = (q.upper.ct + q.lower.ct, q.upper.cp + q.lower.cp);
            let mut cells = vec![
                format!("{:.3}", q.z_over_d),
                format!("{:.4}", q.ku),
                format!("{:.6}", q.upper.ct),
                format!("{:.6}", q.lower.ct),
                format!("{cp:.7}"),
                format!("{:.3}", q.upper.collective_deg),
                format!("{:.3}", q.lower.collective_deg),
                opt(q.upper.fm),
                opt(q.lower.fm),
                opt(q.fm_coax_eq23),
                opt(q.fm_coax_eq24),
                opt(p.losses.kappa_sep),
                opt(p.losses.kappa_int),
                opt(p.losses.kappa_upper),
                opt(p.losses.kappa_lower),
            ];
            if let Some(d) = dims {
                let (t, pw) = (d.thrust_n(ct), d.power_w(cp));
                cells.extend([
                    super::sig(t),
                    super::sig(pw),
                    super::sig(d.torque_n_m(q.upper.cp)),
                    super::sig(d.torque_at_speed_n_m(q.lower.cp, ratio)),
                    opt(crate::case::power_loading_n_w(t, pw)),
                    super::sig(d.disk_loading_n_m2(ct)),
                ]);
            }
            h.push_str("<tr>");
            for c in cells {
                h.push_str(&format!("<td>{c}</td>"));
            }
            h.push_str("</tr>\n");
        }
        h.push_str("</table>\n");
    }
    h
}

/// The table legend and every figure with its caption.
fn figures_html(sweeps: &[Sweep<f64>], figs: &[(f64, String, String)]) -> String {
    let mut h = String::new();
    h.push_str(&format!("<pre>{}</pre>\n", escape(super::SWEEP_TABLE_LEGEND)));
    h.push_str("<h2 id=\"figures\">Figures</h2>\n");
    let lowest = sweeps.iter().map(|s| s.ct_required).fold(f64::INFINITY, f64::min);
    let several = sweeps.len() > 1;
    for (ct, stem, title) in figs {
        let caption = paper_figure(stem, several && *ct == lowest);
        h.push_str(&format!(
            "<figure><img src=\"{0}.svg\" alt=\"{1}\"><figcaption><b>{1}</b>. Reproduces {2}. <a href=\"{0}.svg\">{0}.svg</a></figcaption></figure>\n",
            escape(stem),
            escape(title),
            escape(&caption)
        ));
    }
    h
}
