//! Reports: the stable JSON and CSV forms of results, SVG plots of the
//! paper's figures ([`figures()`]) and the report folder of `coax-bemt run`
//! ([`write_report`]).
//!
//! The layer above the case files: it reads a [`Case`] and its results and
//! never the other way round; the front ends (the CLI, the C ABI, Python)
//! call it.

mod figures;
mod folder;
mod speed_table;
pub mod svg;
pub mod warnings;

pub use figures::figures;
pub use folder::{ReportError, ReportFolder, write_report, write_report_folder};
pub use speed_table::{SPEED_TABLE_LEGEND, speed_sweep_table, sweep_json_in, trim_json_in};

use crate::SolveError;
use crate::case::{Case, Dimensions, power_loading_n_w};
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
    /// Shaft torque, N·m (when the case gives dimensions).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub torque_n_m: Option<f64>,
    /// Rotational speed, revolutions per minute (when the case gives
    /// dimensions).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub rpm: Option<f64>,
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
            torque_n_m: dims.map(|d| d.torque_n_m(p.cp)),
            rpm: dims.map(|d| d.rpm()),
        }
    }

    /// The same rotor turning at `speed_ratio` times the reference speed:
    /// its torque P/(s Ω) and its own RPM (the coefficients stay by the
    /// reference Ω R).
    fn at_speed_ratio(&mut self, speed_ratio: f64, dims: Option<&Dimensions>) {
        if let Some(d) = dims {
            self.torque_n_m = Some(d.torque_at_speed_n_m(self.cp, speed_ratio));
            self.rpm = Some(d.rpm() * speed_ratio);
        }
    }
}

/// The dimensional totals of a point (present when the case gives a size
/// and a speed): what a designer sizes with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DimensionalJson {
    /// Upper rotor radius R, m.
    pub radius_m: f64,
    /// Tip speed ΩR, m/s.
    pub tip_speed_m_s: f64,
    /// Rotational speed, revolutions per minute.
    pub rpm: f64,
    /// Air density, kg/m³.
    pub density_kg_m3: f64,
    /// Total thrust (both rotors), N.
    pub thrust_n: f64,
    /// Total thrust in grams-force (T / 9.80665 m/s²), g.
    pub thrust_gf: f64,
    /// Total shaft power (both rotors), W.
    pub power_w: f64,
    /// Disk loading: total thrust over one disk area π R², N/m².
    pub disk_loading_n_m2: f64,
    /// Power loading T / P, N/W (null where P ≤ 0).
    pub power_loading_n_w: Option<f64>,
}

impl DimensionalJson {
    /// The totals for a total C_T and C_P (each on one disk).
    pub fn new(d: &Dimensions, ct: f64, cp: f64) -> Self {
        let (t, p) = (d.thrust_n(ct), d.power_w(cp));
        Self {
            radius_m: d.radius_m,
            tip_speed_m_s: d.tip_speed_m_s,
            rpm: d.rpm(),
            density_kg_m3: d.density_kg_m3,
            thrust_n: t,
            thrust_gf: d.thrust_gf(ct),
            power_w: p,
            disk_loading_n_m2: d.disk_loading_n_m2(ct),
            power_loading_n_w: power_loading_n_w(t, p),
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
    /// The coupling model that produced it (`"vortex"`, `"paper"`, ...;
    /// absent where no case is known).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub coupling: Option<String>,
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
    /// The lower rotor's speed over the upper's, Ω_l/Ω_u (every
    /// coefficient is by the upper rotor's Ω R).
    #[serde(default = "one")]
    pub speed_ratio: f64,
    /// Dimensional totals (when the case gives a size and a speed).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub dimensional: Option<DimensionalJson>,
    /// What a user should know about the point's validity (stations
    /// past stall on a polar without stall, collectives outside the
    /// model's range, ...); empty when there is nothing to say.
    #[serde(default)]
    pub warnings: Vec<String>,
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
            coupling: None,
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
            speed_ratio: 1.0,
            dimensional: dims
                .map(|d| DimensionalJson::new(d, s.upper.ct + s.lower.ct, s.upper.cp + s.lower.cp)),
            warnings: Vec::new(),
            sections: sections.then(|| PairSectionsJson {
                upper: (&s.upper_sections).into(),
                lower: (&s.lower_sections).into(),
            }),
            sensitivities: None,
            non_differentiable: None,
        }
    }
}

impl TrimJson {
    /// The JSON form of a point of `case`: its dimensions and its validity
    /// warnings ([`warnings::point`]).
    pub fn for_case(case: &Case, p: &CoaxialTrim<f64>, sections: bool) -> Self {
        let mut j = Self::new(p, case.dimensions.as_ref(), sections);
        j.coupling = Some(case.coupling_name().into());
        j.warnings = warnings::point(case, p);
        j.at_speed_ratio(case);
        j
    }

    /// The lower rotor at the case's speed ratio ([`RotorJson`]'s torque
    /// and RPM).
    fn at_speed_ratio(&mut self, case: &Case) {
        self.speed_ratio = case.coaxial.speed_ratio();
        self.lower
            .at_speed_ratio(self.speed_ratio, case.dimensions.as_ref());
    }
}

fn one() -> f64 {
    1.0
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
    /// The JSON form of several sweeps of `case`, with dimensions and
    /// validity warnings.
    pub fn for_case(case: &Case, sweeps: &[Sweep<f64>], sections: bool) -> Self {
        let mut j = Self::new(sweeps, case.dimensions.as_ref(), sections);
        let points = sweeps.iter().flat_map(|s| &s.points);
        for (json, p) in j.points.iter_mut().zip(points) {
            json.coupling = Some(case.coupling_name().into());
            json.warnings = warnings::point(case, p);
            json.at_speed_ratio(case);
        }
        j
    }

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
    /// Shaft torque, N·m (when the case gives dimensions).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub torque_n_m: Option<f64>,
    /// Dimensional totals (when the case gives a size and a speed).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub dimensional: Option<DimensionalJson>,
    /// Validity warnings (see [`TrimJson::warnings`]).
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Distributions.
    pub sections: SectionsJson,
}

impl SingleJson {
    /// The JSON form of an isolated solution, with dimensions when the
    /// case gives them.
    pub fn new(s: &IsolatedSolution<f64>, dims: Option<&Dimensions>) -> Self {
        let mut j = Self::from(s);
        j.torque_n_m = dims.map(|d| d.torque_n_m(j.cp));
        j.dimensional = dims.map(|d| DimensionalJson::new(d, j.ct, j.cp));
        j
    }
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
            torque_n_m: None,
            dimensional: None,
            warnings: Vec::new(),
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
    Ok(TrimJson::for_case(case, &p, true))
}

/// Every sweep of the case (its Z/d list at each C_T), as `sweep --json`
/// prints them.
pub fn sweep_json(case: &Case, sections: bool) -> Result<SweepJson, SolveError> {
    let all = case.sweeps()?;
    Ok(SweepJson::for_case(case, &all, sections))
}

/// The case's upper rotor alone at a collective (degrees) or trimmed to a
/// thrust, as `single --json` prints it. Exactly one of the two must be
/// given.
pub fn single_json(case: &Case, pitch_deg: Option<f64>, ct: Option<f64>) -> Result<SingleJson, SolveError> {
    let s = case.single(pitch_deg, ct)?;
    let mut j = SingleJson::new(&s, case.dimensions.as_ref());
    j.warnings = warnings::isolated(case, j.theta_deg, j.ct, &s.sections);
    Ok(j)
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.10e}")).unwrap_or_default()
}

/// The CSV header of [`sweep_csv`]: the nondimensional columns, then the
/// dimensional ones (empty cells when the case gives no size and speed).
pub const CSV_HEADER: &str = "ct_required,z_over_d,climb_ratio,theta_upper_deg,theta_lower_deg,ku,kl,\
thrust_ratio,ct_upper,ct_lower,cp_upper,cp_lower,cp_induced_upper,cp_induced_lower,cp_profile_upper,\
cp_profile_lower,fm_upper,fm_lower,fm_coax_eq23,fm_coax_eq24,kappa_sep,kappa_int,kappa_upper,kappa_lower,\
coupling_sweeps,trim_iterations,trim_residual,solved_by,\
rpm,tip_speed_m_s,thrust_n,thrust_upper_n,thrust_lower_n,power_w,power_upper_w,power_lower_w,\
torque_upper_n_m,torque_lower_n_m,disk_loading_n_m2,power_loading_n_w,rpm_lower";

/// One row per trimmed point; empty cells where a value is undefined (and
/// in the dimensional columns when `dims` is `None`), the lower rotor at
/// `speed_ratio` times the upper's speed (`rpm` is the upper rotor's,
/// `rpm_lower` the lower's).
pub fn sweep_csv(sweeps: &[Sweep<f64>], dims: Option<&Dimensions>, speed_ratio: f64) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    for p in sweeps.iter().flat_map(|s| &s.points) {
        let s = &p.solution;
        let (ct, cp) = (s.upper.ct + s.lower.ct, s.upper.cp + s.lower.cp);
        let d = |f: &dyn Fn(&Dimensions) -> Option<f64>| cell(dims.and_then(f));
        let mut cells = vec![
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
        cells.extend([
            d(&|d| Some(d.rpm())),
            d(&|d| Some(d.tip_speed_m_s)),
            d(&|d| Some(d.thrust_n(ct))),
            d(&|d| Some(d.thrust_n(s.upper.ct))),
            d(&|d| Some(d.thrust_n(s.lower.ct))),
            d(&|d| Some(d.power_w(cp))),
            d(&|d| Some(d.power_w(s.upper.cp))),
            d(&|d| Some(d.power_w(s.lower.cp))),
            d(&|d| Some(d.torque_n_m(s.upper.cp))),
            d(&|d| Some(d.torque_at_speed_n_m(s.lower.cp, speed_ratio))),
            d(&|d| Some(d.disk_loading_n_m2(ct))),
            d(&|d| power_loading_n_w(d.thrust_n(ct), d.power_w(cp))),
            d(&|d| Some(d.rpm() * speed_ratio)),
        ]);
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// What the columns of [`sweep_table`] mean, printed under it.
pub const SWEEP_TABLE_LEGEND: &str = "\
  C_Tu, C_Tl: each rotor's thrust coefficient (on its own disk); C_P = C_Pu + C_Pl, the pair's power
  θu, θl: collectives (pitch at 0.75 R), degrees; K_u: wake contraction at the lower rotor (eqs. 20-21)
  FM_u, FM_l: each rotor's figure of merit C_T^1.5/(√2 C_P)
  FM23 = (C_Tu + C_Tl)^1.5/(√2 C_P) (eq. 23; it can exceed 1, its bound is √2 for two ideal rotors
         on one disk each); FM24 = (C_Tu^1.5 + C_Tl^1.5)/(√2 C_P) (eq. 24, Ramasamy's, at most 1)
  κ_sep, κ_int: the pair's induced power over one 2N_b-blade rotor / over two N_b-blade rotors at
         C_T/2; κ_u, κ_l: each rotor's interference factor (eq. 26); - : undefined
";

/// The sweep table's first line: its thrust, climb ratio and, for a
/// dimensional case, size, speeds and density.
fn sweep_table_heading(sweep: &Sweep<f64>, dims: Option<&Dimensions>, speed_ratio: f64) -> String {
    let climb = if sweep.climb_ratio == 0.0 {
        "0 (hover)".to_string()
    } else {
        sweep.climb_ratio.to_string()
    };
    let mut out = format!("C_T,req = {}, climb ratio λ_c = {climb}", sweep.ct_required);
    if let Some(d) = dims {
        out.push_str(&format!(
            "; R = {:.4} m, ΩR = {:.2} m/s = {:.0} RPM, ρ = {} kg/m³",
            d.radius_m,
            d.tip_speed_m_s,
            d.rpm(),
            d.density_kg_m3
        ));
        if speed_ratio != 1.0 {
            out.push_str(&format!(", the lower rotor at {:.0} RPM", d.rpm() * speed_ratio));
        }
    } else if speed_ratio != 1.0 {
        out.push_str(&format!(
            "; the lower rotor at {speed_ratio} times the upper's speed"
        ));
    }
    out
}

/// The summary table printed by `run` and `sweep`: per-rotor thrust, the
/// pair's power, collectives, figures of merit and loss factors for each
/// separation, and, when the case gives a size and a speed (`dims`), the
/// total thrust (N), power (W), each rotor's torque (N·m), the power
/// loading (N/W) and the disk loading (N/m²), the lower rotor's torque
/// at `speed_ratio` times the upper rotor's speed.
pub fn sweep_table(sweep: &Sweep<f64>, dims: Option<&Dimensions>, speed_ratio: f64) -> String {
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
    let mut out = sweep_table_heading(sweep, dims, speed_ratio);
    out.push('\n');
    let mut head = format!(
        "{:>6} {:>6} {:>8} {:>8} {:>9} {:>7} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
        "Z/d",
        "K_u",
        "C_Tu",
        "C_Tl",
        "C_P",
        "θu°",
        "θl°",
        "FM_u",
        "FM_l",
        "FM23",
        "FM24",
        "κ_sep",
        "κ_int",
        "κ_u",
        "κ_l"
    );
    if dims.is_some() {
        head.push_str(&format!(
            " {:>9} {:>9} {:>9} {:>9} {:>7} {:>8}",
            "T N", "P W", "Qu N·m", "Ql N·m", "T/P N/W", "DL N/m²"
        ));
    }
    out.push_str(&head);
    out.push('\n');
    for p in &sweep.points {
        let s = &p.solution;
        let l = &p.losses;
        out.push_str(&format!(
            "{:>6.3} {:>6.4} {:>8.6} {:>8.6} {:>9.7} {:>7.3} {:>7.3} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
            s.z_over_d,
            s.ku,
            s.upper.ct,
            s.lower.ct,
            s.upper.cp + s.lower.cp,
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
        if let Some(d) = dims {
            let (ct, cp) = (s.upper.ct + s.lower.ct, s.upper.cp + s.lower.cp);
            let (t, pw) = (d.thrust_n(ct), d.power_w(cp));
            out.push_str(&format!(
                " {:>9} {:>9} {:>9} {:>9} {:>7} {:>8}",
                sig(t),
                sig(pw),
                sig(d.torque_n_m(s.upper.cp)),
                sig(d.torque_at_speed_n_m(s.lower.cp, speed_ratio)),
                power_loading_n_w(t, pw)
                    .map(|x| format!("{x:.4}"))
                    .unwrap_or_else(|| "-".into()),
                sig(d.disk_loading_n_m2(ct)),
            ));
        }
        out.push('\n');
    }
    for f in &sweep.failures {
        out.push_str(&format!("{:>6.3}  not trimmed: {}\n", f.z_over_d, f.error));
    }
    out
}

/// A dimensional value with four significant figures (no exponent for the
/// usual range of a rotor's newtons and watts).
pub fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    if x.abs() >= 1e7 {
        format!("{x:.3e}")
    } else {
        format!("{x:.digits$}")
    }
}
