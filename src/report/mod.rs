//! Reports: the stable JSON and CSV forms of results, SVG plots of the
//! paper's figures ([`figures()`]) and the report folder of `coax-bemt run`
//! ([`write_report`]).
//!
//! The layer above the case files: it reads a [`Case`] and its results and
//! never the other way round; the front ends (the CLI, the C ABI, Python)
//! call it.

mod figures;
mod folder;
pub mod svg;

pub use figures::figures;
pub use folder::{ReportError, ReportFolder, write_report, write_report_folder};

use crate::SolveError;
use crate::case::{Case, Dimensions};
use crate::solve::{CoaxialTrim, IsolatedSolution, RotorPerformance, Sections, SolvedBy, Sweep};
use serde::{Deserialize, Serialize};

/// One rotor in the JSON output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotorJson {
    /// Thrust coefficient.
    pub ct: f64,
    /// Power (torque) coefficient.
    pub cp: f64,
    /// Induced part of C_P.
    pub cp_induced: f64,
    /// Profile part of C_P.
    pub cp_profile: f64,
    /// Figure of merit (null where undefined).
    pub fm: Option<f64>,
    /// Stations without an admissible momentum root.
    pub stations_without_root: usize,
    /// Thrust, N (when the case gives dimensions).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub thrust_n: Option<f64>,
    /// Power, W (when the case gives dimensions).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub power_w: Option<f64>,
}

impl RotorJson {
    fn new(p: &RotorPerformance<f64>, dims: Option<&Dimensions>) -> Self {
        Self {
            ct: p.ct,
            cp: p.cp,
            cp_induced: p.cp_induced,
            cp_profile: p.cp_profile,
            fm: p.fm,
            stations_without_root: p.stations_without_root,
            thrust_n: dims.map(|d| d.thrust_n(p.ct)),
            power_w: dims.map(|d| d.power_w(p.cp)),
        }
    }
}

/// Radial distributions in the JSON output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SectionsJson {
    /// Station radii r/R.
    pub r: Vec<f64>,
    /// dC_T/dr.
    pub dct_dr: Vec<f64>,
    /// Total inflow ratio λ.
    pub inflow: Vec<f64>,
    /// Angle of attack, degrees.
    pub alpha_deg: Vec<f64>,
    /// Tip-loss factor F.
    pub tip_loss: Vec<f64>,
}

impl From<&Sections<f64>> for SectionsJson {
    fn from(s: &Sections<f64>) -> Self {
        Self {
            r: s.r.clone(),
            dct_dr: s.dct_dr.clone(),
            inflow: s.inflow.clone(),
            alpha_deg: s.alpha_deg.clone(),
            tip_loss: s.tip_loss.clone(),
        }
    }
}

/// Both rotors' distributions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairSectionsJson {
    /// Upper rotor.
    pub upper: SectionsJson,
    /// Lower rotor.
    pub lower: SectionsJson,
}

/// A trimmed point in the JSON output (stable key names, see the README).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimJson {
    /// Separation Z/d.
    pub z_over_d: f64,
    /// Required total C_T.
    pub ct_required: f64,
    /// Climb ratio λ_c.
    pub climb_ratio: f64,
    /// Upper collective, degrees.
    pub theta_upper_deg: f64,
    /// Lower collective, degrees.
    pub theta_lower_deg: f64,
    /// Upper-to-lower contraction K_u.
    pub ku: f64,
    /// Lower-to-far-wake contraction K_l.
    pub kl: f64,
    /// C_Tl / C_Tu.
    pub thrust_ratio: Option<f64>,
    /// Upper rotor.
    pub upper: RotorJson,
    /// Lower rotor.
    pub lower: RotorJson,
    /// FM by eq. 23.
    pub fm_coax_eq23: Option<f64>,
    /// FM by eq. 24.
    pub fm_coax_eq24: Option<f64>,
    /// κ_sep.
    pub kappa_sep: Option<f64>,
    /// κ_int.
    pub kappa_int: Option<f64>,
    /// κ_u (eq. 26).
    pub kappa_upper: Option<f64>,
    /// κ_l (eq. 26).
    pub kappa_lower: Option<f64>,
    /// Induced-power ratio of the upper rotor (eq. 27).
    pub induced_power_ratio_upper: Option<f64>,
    /// Induced-power ratio of the lower rotor (eq. 27).
    pub induced_power_ratio_lower: Option<f64>,
    /// Which solve produced the point: "nested", "newton" or
    /// "newton-fallback".
    pub solved_by: SolvedBy,
    /// Coupling sweeps over the whole trim (0 for a Newton solve).
    pub coupling_sweeps: usize,
    /// Trim iterations.
    pub trim_iterations: usize,
    /// Final trim residual ‖F‖₂.
    pub trim_residual: f64,
    /// Distributions (with `--sections`, always for `trim`).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sections: Option<PairSectionsJson>,
    /// With `trim --sensitivities`: output → parameter → derivative.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sensitivities: Option<std::collections::BTreeMap<String, std::collections::BTreeMap<String, f64>>>,
    /// With `trim --sensitivities`: why the point is not differentiable
    /// (empty when it is; the sensitivities are then one-sided).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub non_differentiable: Option<Vec<String>>,
}

impl TrimJson {
    /// The JSON form of a trimmed point.
    pub fn new(p: &CoaxialTrim<f64>, dims: Option<&Dimensions>, sections: bool) -> Self {
        let s = &p.solution;
        Self {
            z_over_d: s.z_over_d,
            ct_required: p.ct_required,
            climb_ratio: s.climb_ratio,
            theta_upper_deg: s.upper.collective_deg,
            theta_lower_deg: s.lower.collective_deg,
            ku: s.ku,
            kl: s.kl,
            thrust_ratio: s.thrust_ratio,
            upper: RotorJson::new(&s.upper, dims),
            lower: RotorJson::new(&s.lower, dims),
            fm_coax_eq23: s.fm_coax_eq23,
            fm_coax_eq24: s.fm_coax_eq24,
            kappa_sep: p.losses.kappa_sep,
            kappa_int: p.losses.kappa_int,
            kappa_upper: p.losses.kappa_upper,
            kappa_lower: p.losses.kappa_lower,
            induced_power_ratio_upper: p.losses.induced_power_ratio_upper,
            induced_power_ratio_lower: p.losses.induced_power_ratio_lower,
            solved_by: p.trim.solved_by,
            coupling_sweeps: p.trim.coupling_sweeps,
            trim_iterations: p.trim.iterations,
            trim_residual: p.trim.residual_norm,
            sections: sections.then(|| PairSectionsJson {
                upper: (&s.upper_sections).into(),
                lower: (&s.lower_sections).into(),
            }),
            sensitivities: None,
            non_differentiable: None,
        }
    }
}

/// A sweep in the JSON output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepJson {
    /// Trimmed points, by C_T then Z/d.
    pub points: Vec<TrimJson>,
    /// Points that could not be trimmed.
    pub failures: Vec<FailureJson>,
}

/// A point that could not be trimmed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailureJson {
    /// Required C_T.
    pub ct_required: f64,
    /// Separation.
    pub z_over_d: f64,
    /// Why.
    pub error: String,
}

impl SweepJson {
    /// The JSON form of several sweeps.
    pub fn new(sweeps: &[Sweep<f64>], dims: Option<&Dimensions>, sections: bool) -> Self {
        Self {
            points: sweeps
                .iter()
                .flat_map(|s| s.points.iter().map(|p| TrimJson::new(p, dims, sections)))
                .collect(),
            failures: sweeps
                .iter()
                .flat_map(|s| {
                    s.failures.iter().map(|f| FailureJson {
                        ct_required: s.ct_required,
                        z_over_d: f.z_over_d,
                        error: f.error.clone(),
                    })
                })
                .collect(),
        }
    }
}

/// The isolated rotor in the JSON output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SingleJson {
    /// Collective, degrees.
    pub theta_deg: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Power coefficient.
    pub cp: f64,
    /// Induced part.
    pub cp_induced: f64,
    /// Profile part.
    pub cp_profile: f64,
    /// Figure of merit.
    pub fm: Option<f64>,
    /// Climb ratio.
    pub climb_ratio: f64,
    /// Distributions.
    pub sections: SectionsJson,
}

impl From<&IsolatedSolution<f64>> for SingleJson {
    fn from(s: &IsolatedSolution<f64>) -> Self {
        let p = &s.performance;
        Self {
            theta_deg: p.collective_deg,
            ct: p.ct,
            cp: p.cp,
            cp_induced: p.cp_induced,
            cp_profile: p.cp_profile,
            fm: p.fm,
            climb_ratio: s.climb_ratio,
            sections: (&s.sections).into(),
        }
    }
}

/// The point `trim CASE --json` prints: the case trimmed at `ct` and
/// `z_over_d` (each defaulting to the case's first), with radial
/// distributions.
pub fn trim_json(case: &Case, ct: Option<f64>, z_over_d: Option<f64>) -> Result<TrimJson, SolveError> {
    let ct = ct.unwrap_or(case.ct[0]);
    let z = z_over_d.unwrap_or(case.z_over_d[0]);
    let p = case.point(ct, z)?;
    Ok(TrimJson::new(&p, case.dimensions.as_ref(), true))
}

/// Every sweep of the case (its Z/d list at each C_T), as `sweep --json`
/// prints them.
pub fn sweep_json(case: &Case, sections: bool) -> Result<SweepJson, SolveError> {
    let all = case.sweeps()?;
    Ok(SweepJson::new(&all, case.dimensions.as_ref(), sections))
}

/// The case's upper rotor alone at a collective (degrees) or trimmed to a
/// thrust, as `single --json` prints it. Exactly one of the two must be
/// given.
pub fn single_json(case: &Case, pitch_deg: Option<f64>, ct: Option<f64>) -> Result<SingleJson, SolveError> {
    Ok(SingleJson::from(&case.single(pitch_deg, ct)?))
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.10e}")).unwrap_or_default()
}

/// The CSV header of [`sweep_csv`].
pub const CSV_HEADER: &str = "ct_required,z_over_d,climb_ratio,theta_upper_deg,theta_lower_deg,ku,kl,\
thrust_ratio,ct_upper,ct_lower,cp_upper,cp_lower,cp_induced_upper,cp_induced_lower,cp_profile_upper,\
cp_profile_lower,fm_upper,fm_lower,fm_coax_eq23,fm_coax_eq24,kappa_sep,kappa_int,kappa_upper,kappa_lower,\
coupling_sweeps,trim_iterations,trim_residual,solved_by";

/// One row per trimmed point; empty cells where a value is undefined.
pub fn sweep_csv(sweeps: &[Sweep<f64>]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for p in sweeps.iter().flat_map(|s| &s.points) {
        let s = &p.solution;
        let cells = [
            cell(Some(p.ct_required)),
            cell(Some(s.z_over_d)),
            cell(Some(s.climb_ratio)),
            cell(Some(s.upper.collective_deg)),
            cell(Some(s.lower.collective_deg)),
            cell(Some(s.ku)),
            cell(Some(s.kl)),
            cell(s.thrust_ratio),
            cell(Some(s.upper.ct)),
            cell(Some(s.lower.ct)),
            cell(Some(s.upper.cp)),
            cell(Some(s.lower.cp)),
            cell(Some(s.upper.cp_induced)),
            cell(Some(s.lower.cp_induced)),
            cell(Some(s.upper.cp_profile)),
            cell(Some(s.lower.cp_profile)),
            cell(s.upper.fm),
            cell(s.lower.fm),
            cell(s.fm_coax_eq23),
            cell(s.fm_coax_eq24),
            cell(p.losses.kappa_sep),
            cell(p.losses.kappa_int),
            cell(p.losses.kappa_upper),
            cell(p.losses.kappa_lower),
            p.trim.coupling_sweeps.to_string(),
            p.trim.iterations.to_string(),
            cell(Some(p.trim.residual_norm)),
            match p.trim.solved_by {
                SolvedBy::Nested => "nested",
                SolvedBy::Newton => "newton",
                SolvedBy::NewtonFallback => "newton-fallback",
                SolvedBy::NestedFallback => "nested-fallback",
            }
            .to_string(),
        ];
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// The summary table printed by `run` and `sweep`.
pub fn sweep_table(sweep: &Sweep<f64>) -> String {
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
    let mut out = format!(
        "C_T,req = {}, climb ratio = {}\n",
        sweep.ct_required, sweep.climb_ratio
    );
    out.push_str(&format!(
        "{:>6} {:>6} {:>6} {:>7} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n",
        "Z/d",
        "K_u",
        "Tl/Tu",
        "θu°",
        "θl°",
        "FM_u",
        "FM_l",
        "FMeq23",
        "FMeq24",
        "κ_sep",
        "κ_int",
        "κ_u",
        "κ_l"
    ));
    for p in &sweep.points {
        let s = &p.solution;
        let l = &p.losses;
        out.push_str(&format!(
            "{:>6.3} {:>6.4} {:>6} {:>7.3} {:>7.3} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n",
            s.z_over_d,
            s.ku,
            opt(s.thrust_ratio),
            s.upper.collective_deg,
            s.lower.collective_deg,
            opt(s.upper.fm),
            opt(s.lower.fm),
            opt(s.fm_coax_eq23),
            opt(s.fm_coax_eq24),
            opt(l.kappa_sep),
            opt(l.kappa_int),
            opt(l.kappa_upper),
            opt(l.kappa_lower),
        ));
    }
    for f in &sweep.failures {
        out.push_str(&format!("{:>6.3}  not trimmed: {}\n", f.z_over_d, f.error));
    }
    out
}
