//! `run` and `sweep` on a case trimmed by speed: each separation's own
//! speeds, as a table (or, for `sweep --json`, one trim JSON per point).

use crate::{Failure, progress, warn, write};
use coax_bemt::case::{Case, SpeedSweep, TrimMode};
use coax_bemt::report::{self, SweepJson};
use std::path::Path;

/// Whether a case is trimmed by speed, and if so whether its speed ratio
/// is held.
pub(crate) fn speed_mode(case: &Case) -> Option<bool> {
    match case.trim {
        TrimMode::Speeds { hold_ratio, .. } => Some(hold_ratio),
        _ => None,
    }
}

/// The one case of a file trimmed by speed, or why not: an RPM list
/// there is refused (the trim finds the speeds; a thrust list sweeps).
/// `None` when the file's cases are not trimmed by speed.
pub(crate) fn speed_case(cases: &[Case]) -> Option<Result<&Case, Failure>> {
    match cases {
        [] => None,
        [case] => speed_mode(case).map(|_| Ok(case)),
        [first, ..] => speed_mode(first).map(|_| {
            let why = "is a list, and a trim by speed finds the speeds: give one rpm (the \
                       reference for a C_T) and sweep the thrust by a list of thrust_n or ct";
            Err(coax_bemt::SolveError::from(coax_bemt::InputError::new("operating.rpm", why)).into())
        }),
    }
}

/// The case's speed sweeps, one per thrust, with a progress bar.
fn speed_sweeps(case: &Case, dir: Option<&Path>, quiet: bool) -> Result<Vec<SpeedSweep>, Failure> {
    let thrusts = case.thrusts();
    let bar = progress(thrusts.len() * case.z_over_d.len(), quiet);
    let mut out = Vec::new();
    for ct in thrusts {
        bar.set_message(format!("C_T = {ct}"));
        out.push(case.sweep_speeds(dir, ct, |_, _| bar.inc(1))?);
    }
    bar.finish_and_clear();
    Ok(out)
}

/// Each point's validity warnings, on stderr.
fn speed_warnings(case: &Case, all: &[SpeedSweep]) {
    warn("", &report::warnings::case_inputs(case));
    for s in all {
        for p in &s.points {
            let at = format!(" (C_T = {}, Z/d = {})", s.ct, p.point.solution.z_over_d);
            warn(&at, &report::warnings::point_results(&p.case, &p.point));
        }
    }
}

/// The speed sweeps of `case` on stdout, as tables or as `sweep --json`'s
/// points and failures (each point `trim --json`'s at its own speeds);
/// with `out`, that JSON written there too (`sweep.json`, with radial
/// distributions). Whether every point trimmed.
pub(crate) fn speed_sweep(
    case: &Case,
    dir: Option<&Path>,
    (as_json, out, quiet): (bool, Option<&Path>, bool),
) -> Result<bool, Failure> {
    let hold_ratio = speed_mode(case).unwrap_or(false);
    let all = speed_sweeps(case, dir, quiet)?;
    if as_json {
        outln!("{}", crate::json(&SweepJson::for_speed_sweeps(&all, false)));
    } else {
        outln!("coupling model: {}", case.coupling_name());
        for s in &all {
            out!(
                "{}",
                report::speed_sweep_table(s, case.dimensions.is_some(), hold_ratio)
            );
        }
        outln!("{}", report::SPEED_TABLE_LEGEND.trim_end());
    }
    speed_warnings(case, &all);
    if let Some(folder) = out {
        std::fs::create_dir_all(folder).map_err(|e| crate::output_error(folder, e))?;
        let path = folder.join("sweep.json");
        write(&path, &crate::json(&SweepJson::for_speed_sweeps(&all, true)))?;
        outln!("\nevery point written to {}", path.display());
    }
    Ok(all.iter().all(|s| s.failures.is_empty()))
}
