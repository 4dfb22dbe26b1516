//! The table of a sweep trimmed by speed (`sweep` and `run` on a case
//! with `[trim] mode = "speeds"` or `"speed"`): each separation's speeds
//! found, per-rotor thrust and the pair's power.

use super::sig;
use crate::SolveError;
use crate::case::{Case, SpeedSweep, TrimMode};
use std::path::Path;

/// What the speed-sweep table's columns mean.
pub const SPEED_TABLE_LEGEND: &str = "\
  Z m: the separation in metres; RPM_u, RPM_l: each rotor's speed found
  T_u, T_l: each rotor's thrust; P: the pair's power; Q: each rotor's torque (equal at torque balance)
  Ω_u/Ω_0, Ω_l/Ω_0 (a case without a size): each rotor's speed over the case's own upper speed;
         C_Tu, C_Tl, C_P then by the case's own upper Ω R
  FM23 = (C_Tu + C_Tl)^1.5/(√2 C_P) (eq. 23), the same by any speed
";

/// One row's cells: speeds, thrusts, power and torques in the case's
/// units (RPM, N, W, N·m) when it has a size and a speed, otherwise the
/// speeds over the case's own and the coefficients by its upper Ω R.
fn row(p: &crate::case::SpeedTrim) -> String {
    let s = &p.point.solution;
    let ratio = p.report.speed_ratio;
    let cp = s.upper.cp + s.lower.cp;
    let fm = s
        .fm_coax_eq23
        .map(|x| format!("{x:.4}"))
        .unwrap_or_else(|| "-".into());
    match p.case.dimensions.as_ref() {
        Some(d) => format!(
            "{:>6.3} {:>7.4} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>6}",
            s.z_over_d,
            s.z_over_d * 2.0 * d.radius_m,
            sig(d.rpm()),
            sig(d.rpm() * ratio),
            sig(d.thrust_n(s.upper.ct)),
            sig(d.thrust_n(s.lower.ct)),
            sig(d.power_w(cp)),
            sig(d.torque_n_m(s.upper.cp)),
            fm
        ),
        None => {
            let [xu, xl] = p.report.speeds;
            let (t, w) = (xu * xu, xu * xu * xu);
            format!(
                "{:>6.3} {:>8.5} {:>8.5} {:>9.6} {:>9.6} {:>9.7} {:>6}",
                s.z_over_d,
                xu,
                xl,
                s.upper.ct * t,
                s.lower.ct * t,
                cp * w,
                fm
            )
        }
    }
}

/// The table of one speed sweep: a heading with its thrust, then one row
/// per separation ([`row`]) and one per separation that did not trim.
/// `dimensional` is whether the case has a size and a speed.
pub fn speed_sweep_table(sweep: &SpeedSweep, dimensional: bool, hold_ratio: bool) -> String {
    let how = if hold_ratio {
        "both speeds scaled, their ratio held"
    } else {
        "both speeds, to torque balance"
    };
    let mut out = format!(
        "trim by speed ({how}) to C_T,req = {} by the case's own upper speed",
        sweep.ct
    );
    if let Some(first) = sweep.points.first()
        && let Some(d) = first.case.dimensions.as_ref()
    {
        out.push_str(&format!(
            " ({} N); R = {:.4} m, ρ = {} kg/m³",
            sig(d.thrust_n(first.ct_required)),
            d.radius_m,
            d.density_kg_m3
        ));
    }
    out.push('\n');
    out.push_str(&if dimensional {
        format!(
            "{:>6} {:>7} {:>8} {:>8} {:>9} {:>9} {:>9} {:>9} {:>6}\n",
            "Z/d", "Z m", "RPM_u", "RPM_l", "T_u N", "T_l N", "P W", "Q N·m", "FM23"
        )
    } else {
        format!(
            "{:>6} {:>8} {:>8} {:>9} {:>9} {:>9} {:>6}\n",
            "Z/d", "Ω_u/Ω_0", "Ω_l/Ω_0", "C_Tu", "C_Tl", "C_P", "FM23"
        )
    });
    for p in &sweep.points {
        out.push_str(&row(p));
        out.push('\n');
    }
    for (z, why) in &sweep.failures {
        out.push_str(&format!("{z:>6.3}  not trimmed: {why}\n"));
    }
    out
}

impl super::SweepJson {
    /// The JSON form of the speed sweeps of a case trimmed by speed: each
    /// point `trim --json`'s at its own speeds, and the separations that
    /// did not trim.
    pub fn for_speed_sweeps(sweeps: &[SpeedSweep], sections: bool) -> Self {
        let points = sweeps.iter().flat_map(|s| &s.points);
        Self {
            points: points
                .map(|p| super::TrimJson::for_case(&p.case, &p.point, sections))
                .collect(),
            failures: sweeps
                .iter()
                .flat_map(|s| {
                    s.failures.iter().map(|(z, why)| super::FailureJson {
                        ct_required: s.ct,
                        z_over_d: *z,
                        error: why.clone(),
                    })
                })
                .collect(),
        }
    }
}

/// [`super::trim_json`] with a case's folder `dir` (for its polar files):
/// a case trimmed by speed is trimmed by [`Case::trim_speeds`], its point
/// reported at the speeds found (C_T by the upper speed found).
pub fn trim_json_in(
    case: &Case,
    dir: Option<&Path>,
    ct: Option<f64>,
    z_over_d: Option<f64>,
) -> Result<super::TrimJson, SolveError> {
    let ct = ct.unwrap_or(case.ct[0]);
    let z = z_over_d.unwrap_or(case.z_over_d[0]);
    let (case, p) = match case.trim {
        TrimMode::Speeds { .. } => {
            let found = case.trim_speeds(dir, ct, z)?;
            (found.case, found.point)
        }
        _ => (case.clone(), case.point(ct, z)?),
    };
    Ok(super::TrimJson::for_case(&case, &p, true))
}

/// [`super::sweep_json`] with a case's folder `dir`: a case trimmed by
/// speed is swept by [`Case::sweep_speeds`] at each of its thrusts.
pub fn sweep_json_in(
    case: &Case,
    dir: Option<&Path>,
    sections: bool,
) -> Result<super::SweepJson, SolveError> {
    if !matches!(case.trim, TrimMode::Speeds { .. }) {
        return super::sweep_json(case, sections);
    }
    let all = case
        .thrusts()
        .into_iter()
        .map(|ct| case.sweep_speeds(dir, ct, |_, _| {}))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(super::SweepJson::for_speed_sweeps(&all, sections))
}
