//! The report folder `coax-bemt run` writes: `sweep.csv`, `sweep.json`
//! (with radial distributions) and, for each C_T with trimmed points, the
//! SVG plots of the paper's figures.

use super::{FailureJson, SweepJson, figures, sweep_csv};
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
    write(&out.join("sweep.csv"), &sweep_csv(sweeps))?;
    let all = SweepJson::new(sweeps, case.dimensions.as_ref(), true);
    write(&out.join("sweep.json"), &json(&all))?;
    let mut files = vec!["sweep.csv".to_string(), "sweep.json".to_string()];
    for s in sweeps.iter().filter(|s| !s.points.is_empty()) {
        for (stem, plot) in figures(case, s)? {
            let name = format!("{stem}.svg");
            write(&out.join(&name), &plot.to_svg())?;
            files.push(name);
        }
    }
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
