//! Case files (TOML): a coaxial rotor, its models and its operating points.
//!
//! `[rotor]` holds the keys shared by both rotors; `[upper]` and `[lower]`
//! override any of them (a table such as `airfoil` is replaced as a whole).
//! Unknown keys are rejected. See the README for the full format.

use crate::checks::{finite, positive};
use crate::error::InputError;
use crate::formulation::TrimTarget;
use crate::formulation::nested::CouplingTolerance;
use crate::inflow::{CoplanarCoupling, IndependentCoupling, LeishmanCoupling, PaperCoupling, UpperPrefactor};
use crate::models::PrandtlTipRootLoss;
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, NoTipLoss, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist,
};
use crate::models::{ReynoldsTables, TableError, TabulatedPolar};
use crate::solve::{CoaxialMethod, SolverSettings};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, LowerStationPartials, StationCoefficients, UpperStationInput,
    UpperStationPartials, WakeSlopes,
};
use crate::traits::{LinearLift, Polar, TipLoss, TipLossInput, WakeContraction, WakeInput};
use crate::trim::Broyden;
use crate::wake::IdealContraction;
use crate::wake::{ConstantContraction, Landgrebe};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a case could not be read.
#[derive(Debug, Error)]
pub enum CaseError {
    /// The file could not be read.
    #[error("cannot read case file {path}: {source}")]
    Io {
        /// The path given.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The TOML is malformed, has an unknown key or a wrong type (the
    /// message names the line and column).
    #[error("{0}")]
    Parse(String),
    /// A value is out of range.
    #[error("invalid case: {0}")]
    Invalid(#[from] InputError),
    /// A polar file is malformed.
    #[error("polar file {path}: {error}")]
    Polar {
        /// The file.
        path: String,
        /// What is wrong with it.
        error: TableError,
    },
    /// No built-in case of that name.
    #[error("no built-in case named `{0}` (try `coax-bemt cases`)")]
    UnknownBuiltin(String),
}

/// One number or a list of numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, expecting = "a number or a list of numbers")]
pub enum OneOrMany {
    /// One number.
    One(f64),
    /// A list.
    Many(Vec<f64>),
}

impl OneOrMany {
    fn to_vec(&self) -> Vec<f64> {
        match self {
            Self::One(x) => vec![*x],
            Self::Many(v) => v.clone(),
        }
    }
}

/// `chord = 0.08`, `{ root = .., tip = .. }` or `{ r = [..], c = [..] }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a number (c/R), { root = .., tip = .. } or { r = [..], c = [..] }"
)]
pub enum ChordInput {
    /// Constant c/R.
    Constant(f64),
    /// Linear from the root cutout to the tip.
    Linear {
        /// c/R at the root cutout.
        root: f64,
        /// c/R at the tip.
        tip: f64,
    },
    /// Tabulated.
    Table {
        /// Radii r/R.
        r: Vec<f64>,
        /// c/R at those radii.
        c: Vec<f64>,
    },
}

/// `twist_deg = -8.0` (linear, degrees per unit r), `"ideal"`, or
/// `{ r = [..], deg = [..] }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a number (degrees per unit r), \"ideal\" or { r = [..], deg = [..] }"
)]
pub enum TwistInput {
    /// θ(r) = θ_0 + twist_deg (r − 0.75).
    Linear(f64),
    /// θ r constant.
    Named(IdealTwist),
    /// Tabulated, degrees.
    Table {
        /// Radii r/R.
        r: Vec<f64>,
        /// Twist in degrees.
        deg: Vec<f64>,
    },
}

/// The word `ideal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IdealTwist {
    /// θ(r) = θ_0 · 0.75 / r.
    Ideal,
}

/// One radial section of a blade whose polar changes along r.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionInput {
    /// The section starts here (r/R) and runs to the next one's start.
    pub r_from: f64,
    /// Polar file (CCBlade or AeroDyn format), relative to the case file.
    pub file: String,
    /// Added to every c_d of the table (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cd_add: Option<f64>,
}

/// `[rotor.airfoil]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum AirfoilInput {
    /// c_l = lift_slope α, c_d = cd[0] + cd[1] α + cd[2] α².
    Linear {
        /// Per radian.
        lift_slope: f64,
        /// Drag polynomial in α (radians).
        cd: [f64; 3],
    },
    /// A tabulated polar from a file (CCBlade or AeroDyn format, told apart
    /// by the header), relative to the case file.
    Table {
        /// The polar file.
        file: String,
        /// Added to every c_d of the table (default 0).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cd_add: Option<f64>,
    },
    /// One airfoil tabulated at several Reynolds numbers: each station uses
    /// the table interpolated (linearly in ln Re) at its own Reynolds number
    /// ρ ΩR r c R / μ, which needs `radius_m` and `tip_speed_m_s`.
    Reynolds {
        /// Polar files, one per Reynolds number.
        files: Vec<String>,
        /// Their Reynolds numbers, increasing.
        reynolds: Vec<f64>,
        /// Added to every c_d (default 0).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        cd_add: Option<f64>,
    },
    /// Tabulated polars by radial range.
    Sections {
        /// The sections, r_from strictly increasing.
        sections: Vec<SectionInput>,
    },
}

/// `tip_loss = "prandtl" | "prandtl-tip-root" | "none"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TipLossName {
    /// Prandtl's tip loss.
    Prandtl,
    /// Prandtl's tip and root loss.
    PrandtlTipRoot,
    /// F = 1.
    None,
}

/// `[rotor]`, `[upper]`, `[lower]`: every key optional here; merged, then
/// checked for completeness.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorTable {
    /// Blade count.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blades: Option<usize>,
    /// Root cutout r/R.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub root_cutout: Option<f64>,
    /// Tip radius by the upper rotor's radius (default 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip_radius: Option<f64>,
    /// Chord law.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chord: Option<ChordInput>,
    /// Twist law (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub twist_deg: Option<TwistInput>,
    /// Station count (default 50).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stations: Option<usize>,
    /// Tip-loss model (default prandtl).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tip_loss: Option<TipLossName>,
    /// Airfoil polar.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub airfoil: Option<AirfoilInput>,
}

/// `wake = "landgrebe"` or `wake = { constant = 0.85 }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, expecting = "\"landgrebe\", \"ideal\" or { constant = K_u }")]
pub enum WakeChoiceInput {
    /// By name.
    Named(WakeName),
    /// A constant K_u.
    Constant {
        /// The contraction.
        constant: f64,
    },
}

/// Wake models by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WakeName {
    /// Landgrebe's prescribed wake (eqs. 20-21).
    Landgrebe,
    /// The ideal-momentum contraction (→ 1/√2).
    Ideal,
}

/// Coupling models by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum CouplingName {
    /// The paper's eqs. 17-19 (the reference).
    Paper,
    /// Leishman's one-way model.
    Leishman,
    /// No interaction.
    Independent,
    /// Both rotors in one plane.
    Coplanar,
}

/// `[coupling]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingTable {
    /// `"paper"` (default), `"leishman"`, `"independent"` or `"coplanar"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub model: Option<CouplingName>,
    /// `"kt2"` (reference) or `"kl2"` (the literal print).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub upper_prefactor: Option<UpperPrefactor>,
    /// Lower-on-upper constant of eq. 18 (default 0.5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub a: Option<f64>,
    /// Upper-on-lower constant of eq. 19 (default 0.12).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub b: Option<f64>,
    /// Far-wake contraction K_t (default 0.78).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kt: Option<f64>,
    /// Wake-contraction model (default landgrebe).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wake: Option<WakeChoiceInput>,
}

/// `[operating]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingTable {
    /// Required total C_T, one or several.
    pub ct: OneOrMany,
    /// Separations Z/d, one or several.
    pub z_over_d: OneOrMany,
    /// Climb inflow ratio λ_c (default 0, hover).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub climb_ratio: Option<f64>,
    /// Upper rotor radius in metres (for dimensional thrust and power).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Tip speed ΩR in m/s (for dimensional thrust and power).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_speed_m_s: Option<f64>,
    /// Air density in kg/m³ (default 1.225 when dimensions are given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_kg_m3: Option<f64>,
    /// Dynamic viscosity in Pa s (default 1.81e-5), for Reynolds tables.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_pa_s: Option<f64>,
}

/// `[trim] mode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrimModeName {
    /// C_Qu = C_Ql and total thrust (the paper's trim).
    TorqueBalance,
    /// C_Tu / C_Tl = `thrust_ratio` and total thrust.
    ThrustRatio,
    /// No trim: `collectives_deg` prescribed (the `ct` list is ignored).
    Collectives,
}

/// `[trim] solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrimSolverName {
    /// The paper's method: safeguarded Broyden around the coupling
    /// iteration (SPEC §8-9), with the monolithic Newton solve as the
    /// fallback where it fails. Without `solver`, a case uses the
    /// monolithic Newton solve with this one as its fallback.
    Broyden,
    /// The monolithic Newton solve only: every station inflow and both
    /// collectives at once, with the exact Jacobian.
    Newton,
}

/// `[trim]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimTable {
    /// Default `"torque-balance"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<TrimModeName>,
    /// Upper-to-lower thrust ratio, for `mode = "thrust-ratio"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thrust_ratio: Option<f64>,
    /// [upper, lower] collectives in degrees, for `mode = "collectives"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collectives_deg: Option<[f64; 2]>,
    /// Default `"broyden"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solver: Option<TrimSolverName>,
}

/// How a case's points are solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrimMode {
    /// Trimmed to a target at each C_T.
    Trim(TrimTarget<f64>),
    /// Prescribed collectives, radians.
    Collectives([f64; 2]),
}

/// `[solver]`: tolerances (defaults: the paper's and SPEC's).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverTable {
    /// Coupling |ΔC_T| tolerance (7e-10).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coupling_ct_tolerance: Option<f64>,
    /// Coupling |ΔC_P| tolerance (7e-11).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coupling_cp_tolerance: Option<f64>,
    /// Cap on coupling sweeps (500).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_sweeps: Option<usize>,
    /// Trim ‖F‖₂ tolerance (1e-8).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_tolerance: Option<f64>,
    /// Cap on trim iterations (50).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trim_max_iterations: Option<usize>,
}

/// A whole case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// A name for reports.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Keys shared by both rotors.
    #[serde(default)]
    pub rotor: RotorTable,
    /// Upper-rotor overrides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upper: Option<RotorTable>,
    /// Lower-rotor overrides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower: Option<RotorTable>,
    /// Coupling and wake.
    #[serde(default)]
    pub coupling: CouplingTable,
    /// Operating points.
    pub operating: OperatingTable,
    /// Trim mode and solver.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trim: Option<TrimTable>,
    /// Solver tolerances.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<SolverTable>,
}

/// The polar a case selects.
#[derive(Debug, Clone, PartialEq)]
pub enum PolarChoice {
    /// The linear polar.
    Linear(LinearPolar<f64>),
    /// A tabulated polar.
    Table(TabulatedPolar<f64>),
}

impl Polar<f64> for PolarChoice {
    fn cl(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cl(alpha),
            Self::Table(p) => p.cl(alpha),
        }
    }
    fn cd(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cd(alpha),
            Self::Table(p) => p.cd(alpha),
        }
    }
    fn linear_lift(&self) -> Option<LinearLift<f64>> {
        match self {
            Self::Linear(p) => p.linear_lift(),
            Self::Table(_) => None,
        }
    }
    fn cl_slope(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cl_slope(alpha),
            Self::Table(p) => p.cl_slope(alpha),
        }
    }
    fn cd_slope(&self, alpha: f64) -> f64 {
        match self {
            Self::Linear(p) => p.cd_slope(alpha),
            Self::Table(p) => p.cd_slope(alpha),
        }
    }
}

/// The tip-loss model a case selects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TipLossChoice {
    /// Prandtl.
    Prandtl,
    /// Prandtl tip and root.
    PrandtlTipRoot,
    /// None.
    None,
}

impl TipLoss<f64> for TipLossChoice {
    fn factor(&self, input: &TipLossInput<f64>) -> f64 {
        match self {
            Self::Prandtl => PrandtlTipLoss.factor(input),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.factor(input),
            Self::None => TipLoss::<f64>::factor(&NoTipLoss, input),
        }
    }
    fn is_constant(&self) -> bool {
        matches!(self, Self::None)
    }
    fn inflow_slope(&self, input: &TipLossInput<f64>) -> f64 {
        match self {
            Self::Prandtl => PrandtlTipLoss.inflow_slope(input),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.inflow_slope(input),
            Self::None => 0.0,
        }
    }
    fn factor_and_slope(&self, input: &TipLossInput<f64>) -> (f64, f64) {
        match self {
            Self::Prandtl => PrandtlTipLoss.factor_and_slope(input),
            Self::PrandtlTipRoot => PrandtlTipRootLoss.factor_and_slope(input),
            Self::None => (1.0, 0.0),
        }
    }
}

/// The wake model a case selects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WakeChoice {
    /// Landgrebe.
    Landgrebe(Landgrebe<f64>),
    /// Ideal momentum.
    Ideal,
    /// Constant.
    Constant(ConstantContraction<f64>),
}

impl WakeContraction<f64> for WakeChoice {
    fn upper_to_lower_contraction(&self, input: &WakeInput<f64>) -> f64 {
        match self {
            Self::Landgrebe(w) => w.upper_to_lower_contraction(input),
            Self::Ideal => IdealContraction.upper_to_lower_contraction(input),
            Self::Constant(w) => w.upper_to_lower_contraction(input),
        }
    }
    fn contraction_slopes(&self, input: &WakeInput<f64>) -> WakeSlopes<f64> {
        match self {
            Self::Landgrebe(w) => w.contraction_slopes(input),
            Self::Ideal => IdealContraction.contraction_slopes(input),
            Self::Constant(w) => w.contraction_slopes(input),
        }
    }
}

/// The coupling model a case selects.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CouplingChoice {
    /// The paper's.
    Paper(PaperCoupling<f64>),
    /// Leishman's one-way.
    Leishman,
    /// Independent rotors.
    Independent,
    /// Coplanar.
    Coplanar,
}

impl CoaxialCoupling<f64> for CouplingChoice {
    fn upper_station(&self, s: &UpperStationInput<f64>) -> StationCoefficients<f64> {
        match self {
            Self::Paper(c) => c.upper_station(s),
            Self::Leishman => LeishmanCoupling.upper_station(s),
            Self::Independent => IndependentCoupling.upper_station(s),
            Self::Coplanar => CoplanarCoupling.upper_station(s),
        }
    }
    fn lower_station(&self, s: &LowerStationInput<f64>) -> StationCoefficients<f64> {
        match self {
            Self::Paper(c) => c.lower_station(s),
            Self::Leishman => LeishmanCoupling.lower_station(s),
            Self::Independent => IndependentCoupling.lower_station(s),
            Self::Coplanar => CoplanarCoupling.lower_station(s),
        }
    }
    fn fixed_contraction(&self) -> Option<f64> {
        match self {
            Self::Coplanar => CoaxialCoupling::<f64>::fixed_contraction(&CoplanarCoupling),
            _ => None,
        }
    }
    fn upper_station_partials(&self, s: &UpperStationInput<f64>) -> UpperStationPartials<f64> {
        match self {
            Self::Paper(c) => c.upper_station_partials(s),
            Self::Leishman => LeishmanCoupling.upper_station_partials(s),
            Self::Independent => IndependentCoupling.upper_station_partials(s),
            Self::Coplanar => CoplanarCoupling.upper_station_partials(s),
        }
    }
    fn lower_station_partials(&self, s: &LowerStationInput<f64>) -> LowerStationPartials<f64> {
        match self {
            Self::Paper(c) => c.lower_station_partials(s),
            Self::Leishman => LeishmanCoupling.lower_station_partials(s),
            Self::Independent => IndependentCoupling.lower_station_partials(s),
            Self::Coplanar => CoplanarCoupling.lower_station_partials(s),
        }
    }
}

/// The coaxial pair a case builds.
pub type CaseCoaxial = CoaxialRotor<f64, PolarChoice, TipLossChoice, WakeChoice, CouplingChoice>;

/// Dimensional reference quantities, when the case gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dimensions {
    /// Radius, m.
    pub radius_m: f64,
    /// Tip speed, m/s.
    pub tip_speed_m_s: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic viscosity, Pa s (for station Reynolds numbers).
    pub viscosity_pa_s: f64,
}

impl Dimensions {
    /// The Reynolds number of a section at r (by R) with chord c (by R):
    /// ρ (ΩR r) (c R) / μ; the inflow's share of the local speed is left out.
    pub fn reynolds(&self, r: f64, chord: f64) -> f64 {
        self.density_kg_m3 * self.tip_speed_m_s * r * chord * self.radius_m / self.viscosity_pa_s
    }

    /// Thrust in newtons for a C_T.
    pub fn thrust_n(&self, ct: f64) -> f64 {
        ct * self.density_kg_m3 * std::f64::consts::PI * self.radius_m.powi(2) * self.tip_speed_m_s.powi(2)
    }
    /// Power in watts for a C_P.
    pub fn power_w(&self, cp: f64) -> f64 {
        cp * self.density_kg_m3 * std::f64::consts::PI * self.radius_m.powi(2) * self.tip_speed_m_s.powi(3)
    }
}

/// A case ready to run.
#[derive(Debug, Clone)]
pub struct Case {
    /// Name for reports.
    pub name: String,
    /// The pair.
    pub coaxial: CaseCoaxial,
    /// Required thrusts.
    pub ct: Vec<f64>,
    /// Separations.
    pub z_over_d: Vec<f64>,
    /// Climb ratio.
    pub climb_ratio: f64,
    /// Dimensional quantities, if given.
    pub dimensions: Option<Dimensions>,
    /// Trim mode.
    pub trim: TrimMode,
    /// Solver settings.
    pub settings: SolverSettings<f64>,
    /// The file it came from (normalised).
    pub file: CaseFile,
}

fn merged(base: &RotorTable, over: Option<&RotorTable>) -> RotorTable {
    let Some(o) = over else { return base.clone() };
    RotorTable {
        blades: o.blades.or(base.blades),
        root_cutout: o.root_cutout.or(base.root_cutout),
        tip_radius: o.tip_radius.or(base.tip_radius),
        chord: o.chord.clone().or_else(|| base.chord.clone()),
        twist_deg: o.twist_deg.clone().or_else(|| base.twist_deg.clone()),
        stations: o.stations.or(base.stations),
        tip_loss: o.tip_loss.or(base.tip_loss),
        airfoil: o.airfoil.clone().or_else(|| base.airfoil.clone()),
    }
}

fn required<T>(v: Option<T>, which: &str, key: &str) -> Result<T, InputError> {
    v.ok_or_else(|| {
        InputError::new(
            format!("{which}.{key}"),
            format!("missing: set `{key}` in [rotor] or in [{which}]"),
        )
    })
}

fn build_rotor(
    t: &RotorTable,
    which: &str,
    dir: Option<&Path>,
    dims: Option<&Dimensions>,
) -> Result<RotorModel<f64, PolarChoice, TipLossChoice>, CaseError> {
    let chord = match required(t.chord.clone(), which, "chord")? {
        ChordInput::Constant(c) => Chord::Constant(c),
        ChordInput::Linear { root, tip } => Chord::Linear { root, tip },
        ChordInput::Table { r, c } => Chord::Table { r, chord: c },
    };
    let twist = match t.twist_deg.clone().unwrap_or(TwistInput::Linear(0.0)) {
        TwistInput::Linear(d) => Twist::Linear(d),
        TwistInput::Named(IdealTwist::Ideal) => Twist::Ideal,
        TwistInput::Table { r, deg } => Twist::Table { r, deg },
    };
    let spec = RotorSpec {
        blades: required(t.blades, which, "blades")?,
        root_cutout: required(t.root_cutout, which, "root_cutout")?,
        tip_radius: t.tip_radius.unwrap_or(1.0),
        chord,
        twist,
        stations: t.stations.unwrap_or(50),
    };
    let geometry = RotorGeometry::new(spec).map_err(|e| e.within(which))?;
    let field = format!("{which}.airfoil");
    let table = |file: &str, cd_add: Option<f64>| -> Result<TabulatedPolar<f64>, CaseError> {
        let path = match dir {
            Some(d) => d.join(file),
            None => PathBuf::from(file),
        };
        let text = std::fs::read_to_string(&path).map_err(|source| CaseError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let polar = TabulatedPolar::parse(&text).map_err(|error| CaseError::Polar {
            path: path.display().to_string(),
            error,
        })?;
        let add = finite(&format!("{field}.cd_add"), cd_add.unwrap_or(0.0))?;
        Ok(polar.with_added_drag(add))
    };
    let sections: Vec<(f64, PolarChoice)> = match required(t.airfoil.clone(), which, "airfoil")? {
        AirfoilInput::Linear { lift_slope, cd } => {
            vec![(
                0.0,
                PolarChoice::Linear(LinearPolar::new(lift_slope, cd).map_err(|e| e.within(&field))?),
            )]
        }
        AirfoilInput::Table { file, cd_add } => vec![(0.0, PolarChoice::Table(table(&file, cd_add)?))],
        AirfoilInput::Reynolds {
            files,
            reynolds,
            cd_add,
        } => {
            let dims = dims.ok_or_else(|| {
                InputError::new(
                    format!("{field}.reynolds"),
                    "needs operating.radius_m and operating.tip_speed_m_s (for station Reynolds numbers)",
                )
            })?;
            let tables: Vec<TabulatedPolar<f64>> = files
                .iter()
                .map(|f| table(f, cd_add))
                .collect::<Result<_, CaseError>>()?;
            let by_re = ReynoldsTables::new(reynolds, tables).map_err(|error| CaseError::Polar {
                path: format!("{field}.files"),
                error,
            })?;
            let grid = geometry.grid();
            grid.r
                .iter()
                .map(|&r| {
                    (
                        r - 0.5 * grid.dr,
                        PolarChoice::Table(by_re.at(dims.reynolds(r, geometry.chord_at(r)))),
                    )
                })
                .collect()
        }
        AirfoilInput::Sections { sections } => sections
            .iter()
            .map(|sec| Ok((sec.r_from, PolarChoice::Table(table(&sec.file, sec.cd_add)?))))
            .collect::<Result<_, CaseError>>()?,
    };
    let tip = match t.tip_loss.unwrap_or(TipLossName::Prandtl) {
        TipLossName::Prandtl => TipLossChoice::Prandtl,
        TipLossName::PrandtlTipRoot => TipLossChoice::PrandtlTipRoot,
        TipLossName::None => TipLossChoice::None,
    };
    Ok(RotorModel::with_sections(geometry, sections, tip).map_err(|e| e.within(which))?)
}

fn check_list(field: &str, v: &[f64], min_exclusive: Option<f64>) -> Result<(), InputError> {
    if v.is_empty() {
        return Err(InputError::new(field, "must hold at least one value"));
    }
    for (i, &x) in v.iter().enumerate() {
        let f = if v.len() == 1 {
            field.to_string()
        } else {
            format!("{field}[{i}]")
        };
        finite(&f, x)?;
        match min_exclusive {
            Some(m) if !(x > m) => return Err(InputError::new(f, format!("must be > {m}, got {x}"))),
            None if x < 0.0 => return Err(InputError::new(f, format!("must be ≥ 0, got {x}"))),
            _ => {}
        }
    }
    Ok(())
}

impl CaseFile {
    /// Parses TOML text (unknown keys and wrong types name line and column).
    pub fn from_toml(text: &str) -> Result<Self, CaseError> {
        toml::from_str(text).map_err(|e| CaseError::Parse(e.to_string()))
    }

    /// Parses a case given as JSON, with the same keys and tables as the
    /// TOML form (for embedding: a Python dict or a C string).
    pub fn from_json(text: &str) -> Result<Self, CaseError> {
        serde_json::from_str(text).map_err(|e| CaseError::Parse(format!("case JSON: {e}")))
    }

    /// The case file as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }

    /// Builds and validates the case; polar files are relative to the
    /// working directory.
    pub fn build(&self) -> Result<Case, CaseError> {
        self.build_in(None)
    }

    /// Dimensional quantities, when `radius_m` and `tip_speed_m_s` are given.
    fn dimensions(&self) -> Result<Option<Dimensions>, CaseError> {
        let op = &self.operating;
        let dimensions = match (op.radius_m, op.tip_speed_m_s) {
            (Some(r), Some(v)) => Some(Dimensions {
                radius_m: positive("operating.radius_m", r)?,
                tip_speed_m_s: positive("operating.tip_speed_m_s", v)?,
                density_kg_m3: positive("operating.density_kg_m3", op.density_kg_m3.unwrap_or(1.225))?,
                viscosity_pa_s: positive("operating.viscosity_pa_s", op.viscosity_pa_s.unwrap_or(1.81e-5))?,
            }),
            (None, None) => None,
            (Some(_), None) => {
                return Err(
                    InputError::new("operating.tip_speed_m_s", "missing: needed with radius_m").into(),
                );
            }
            (None, Some(_)) => {
                return Err(
                    InputError::new("operating.radius_m", "missing: needed with tip_speed_m_s").into(),
                );
            }
        };
        Ok(dimensions)
    }

    /// Builds and validates the case; polar files are relative to `dir`.
    pub fn build_in(&self, dir: Option<&Path>) -> Result<Case, CaseError> {
        let dimensions = self.dimensions()?;
        let upper = build_rotor(
            &merged(&self.rotor, self.upper.as_ref()),
            "upper",
            dir,
            dimensions.as_ref(),
        )?;
        let lower = build_rotor(
            &merged(&self.rotor, self.lower.as_ref()),
            "lower",
            dir,
            dimensions.as_ref(),
        )?;
        let c = &self.coupling;
        let coupling = PaperCoupling {
            lower_on_upper: c.a.unwrap_or(0.5),
            upper_on_lower: c.b.unwrap_or(0.12),
            upper_prefactor: c.upper_prefactor.unwrap_or_default(),
        };
        coupling.validate()?;
        let coupling = match c.model.unwrap_or(CouplingName::Paper) {
            CouplingName::Paper => CouplingChoice::Paper(coupling),
            CouplingName::Leishman => CouplingChoice::Leishman,
            CouplingName::Independent => CouplingChoice::Independent,
            CouplingName::Coplanar => CouplingChoice::Coplanar,
        };
        let wake = match c
            .wake
            .clone()
            .unwrap_or(WakeChoiceInput::Named(WakeName::Landgrebe))
        {
            WakeChoiceInput::Named(WakeName::Landgrebe) => WakeChoice::Landgrebe(Landgrebe::default()),
            WakeChoiceInput::Named(WakeName::Ideal) => WakeChoice::Ideal,
            WakeChoiceInput::Constant { constant } => {
                WakeChoice::Constant(ConstantContraction::new(constant)?)
            }
        };
        let coaxial = CoaxialRotor::new(upper, lower, wake, coupling, c.kt.unwrap_or(0.78))?;
        let op = &self.operating;
        let ct = op.ct.to_vec();
        check_list("operating.ct", &ct, Some(0.0))?;
        for (i, &x) in ct.iter().enumerate() {
            let field = if ct.len() == 1 {
                "operating.ct".to_string()
            } else {
                format!("operating.ct[{i}]")
            };
            crate::checks::check_thrust(x).map_err(|e| InputError::new(field, e.problem))?;
        }
        let z_over_d = op.z_over_d.to_vec();
        check_list("operating.z_over_d", &z_over_d, None)?;
        let climb_ratio = op.climb_ratio.unwrap_or(0.0);
        finite("operating.climb_ratio", climb_ratio)?;
        if climb_ratio < 0.0 {
            return Err(InputError::new("operating.climb_ratio", "must be ≥ 0 (hover or climb)").into());
        }
        let mut settings = SolverSettings::<f64>::default();
        if let Some(s) = &self.solver {
            let d = CouplingTolerance::<f64>::default();
            settings.coupling = CouplingTolerance {
                ct: positive(
                    "solver.coupling_ct_tolerance",
                    s.coupling_ct_tolerance.unwrap_or(d.ct),
                )?,
                cp: positive(
                    "solver.coupling_cp_tolerance",
                    s.coupling_cp_tolerance.unwrap_or(d.cp),
                )?,
                max_sweeps: s.max_sweeps.unwrap_or(d.max_sweeps).clamp(1, 100_000),
                station_iterations: d.station_iterations,
            };
            let b = Broyden::<f64>::default();
            settings.trim = Broyden {
                tolerance: positive("solver.trim_tolerance", s.trim_tolerance.unwrap_or(b.tolerance))?,
                max_iterations: s.trim_max_iterations.unwrap_or(b.max_iterations).clamp(1, 10_000),
                ..b
            };
        }
        let t = self.trim.clone().unwrap_or_default();
        settings.method = match t.solver {
            None => CoaxialMethod::NewtonThenNested,
            Some(TrimSolverName::Broyden) => CoaxialMethod::NestedThenNewton,
            Some(TrimSolverName::Newton) => CoaxialMethod::Newton,
        };
        let trim = match t.mode.unwrap_or(TrimModeName::TorqueBalance) {
            TrimModeName::TorqueBalance => TrimMode::Trim(TrimTarget::TorqueBalance),
            TrimModeName::ThrustRatio => {
                let r = t.thrust_ratio.ok_or_else(|| {
                    InputError::new(
                        "trim.thrust_ratio",
                        "missing: needed with mode = \"thrust-ratio\"",
                    )
                })?;
                TrimMode::Trim(TrimTarget::ThrustRatio(positive("trim.thrust_ratio", r)?))
            }
            TrimModeName::Collectives => {
                let [u, l] = t.collectives_deg.ok_or_else(|| {
                    InputError::new(
                        "trim.collectives_deg",
                        "missing: needed with mode = \"collectives\"",
                    )
                })?;
                for (f, v) in [("trim.collectives_deg[0]", u), ("trim.collectives_deg[1]", l)] {
                    finite(f, v)?;
                    if v.abs() > 90.0 {
                        return Err(InputError::new(f, format!("must lie within ±90°, got {v}")).into());
                    }
                }
                TrimMode::Collectives([u.to_radians(), l.to_radians()])
            }
        };
        Ok(Case {
            name: self.name.clone().unwrap_or_else(|| "case".into()),
            trim,
            coaxial,
            ct,
            z_over_d,
            climb_ratio,
            dimensions,
            settings,
            file: self.clone(),
        })
    }
}

impl Case {
    /// The point `trim CASE --json` prints: trimmed at `ct` and `z_over_d`
    /// (each defaulting to the case's first), with radial distributions.
    pub fn trim_json(
        &self,
        ct: Option<f64>,
        z_over_d: Option<f64>,
    ) -> Result<crate::report::TrimJson, crate::SolveError> {
        let ct = ct.unwrap_or(self.ct[0]);
        let z = z_over_d.unwrap_or(self.z_over_d[0]);
        let p = self.point(ct, z)?;
        Ok(crate::report::TrimJson::new(&p, self.dimensions.as_ref(), true))
    }

    /// Every sweep of the case (its Z/d list at each C_T), as `sweep
    /// --json` prints them.
    pub fn sweep_json(&self, sections: bool) -> Result<crate::report::SweepJson, crate::SolveError> {
        let all = self
            .thrusts()
            .into_iter()
            .map(|ct| self.sweep(ct, |_, _| {}))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(crate::report::SweepJson::new(
            &all,
            self.dimensions.as_ref(),
            sections,
        ))
    }

    /// The upper rotor alone at a collective (degrees) or trimmed to a
    /// thrust, as `single --json` prints it. Exactly one of the two must be
    /// given.
    pub fn single_json(
        &self,
        pitch_deg: Option<f64>,
        ct: Option<f64>,
    ) -> Result<crate::report::SingleJson, crate::SolveError> {
        let rotor = &self.coaxial.upper;
        let sol = match (pitch_deg, ct) {
            (Some(p), None) => {
                finite("pitch_deg", p)?;
                rotor.solve_isolated(p.to_radians(), self.climb_ratio, &self.settings)?
            }
            (None, Some(t)) => rotor.trim_isolated(t, self.climb_ratio, &self.settings)?,
            _ => {
                return Err(InputError::new("pitch_deg", "give exactly one of pitch_deg and ct").into());
            }
        };
        Ok(crate::report::SingleJson::from(&sol))
    }

    /// One point: trimmed to `ct` (or at the prescribed collectives, where
    /// `ct` is ignored) at separation `z_over_d`.
    pub fn point(&self, ct: f64, z_over_d: f64) -> Result<crate::solve::CoaxialTrim<f64>, crate::SolveError> {
        match self.trim {
            TrimMode::Trim(target) => {
                self.coaxial
                    .trim_to(target, ct, z_over_d, self.climb_ratio, &self.settings)
            }
            TrimMode::Collectives(c) => {
                self.coaxial
                    .at_collectives(c, z_over_d, self.climb_ratio, &self.settings)
            }
        }
    }

    /// The case's Z/d list at one C_T, calling `observe` after each point.
    pub fn sweep(
        &self,
        ct: f64,
        observe: impl FnMut(usize, bool),
    ) -> Result<crate::solve::Sweep<f64>, crate::SolveError> {
        match self.trim {
            TrimMode::Trim(target) => self.coaxial.sweep_observed(
                target,
                ct,
                self.climb_ratio,
                &self.z_over_d,
                &self.settings,
                observe,
            ),
            TrimMode::Collectives(c) => {
                let mut observe = observe;
                let mut sweep = crate::solve::Sweep {
                    ct_required: ct,
                    climb_ratio: self.climb_ratio,
                    points: vec![],
                    failures: vec![],
                };
                for (i, &z) in self.z_over_d.iter().enumerate() {
                    match self
                        .coaxial
                        .at_collectives(c, z, self.climb_ratio, &self.settings)
                    {
                        Ok(p) => {
                            observe(i, true);
                            sweep.points.push(p);
                        }
                        Err(e) => {
                            observe(i, false);
                            sweep.failures.push(crate::solve::SweepFailure {
                                z_over_d: z,
                                error: e.to_string(),
                            });
                        }
                    }
                }
                Ok(sweep)
            }
        }
    }

    /// The C_T values to run: the case's list, or one entry (ignored) with
    /// prescribed collectives.
    pub fn thrusts(&self) -> Vec<f64> {
        match self.trim {
            TrimMode::Trim(_) => self.ct.clone(),
            TrimMode::Collectives(_) => vec![self.ct[0]],
        }
    }
}

/// Reads and builds a case file from disk.
pub fn load(path: &std::path::Path) -> Result<Case, CaseError> {
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
        path: path.display().to_string(),
        source,
    })?;
    CaseFile::from_toml(&text)?.build_in(path.parent())
}

/// The built-in cases: (name, one-line description, TOML text).
pub const BUILTIN: [(&str, &str, &str); 3] = [
    (
        "ramasamy",
        "the paper's Ramasamy coaxial rotor (3+3 blades, untwisted)",
        include_str!("builtin/ramasamy.toml"),
    ),
    (
        "harrington-1",
        "Harrington rotor 1 (NACA TN 2318): tapered, 2+2 blades",
        include_str!("builtin/harrington-1.toml"),
    ),
    (
        "harrington-2",
        "Harrington rotor 2 (NACA TN 2318): constant chord, 2+2 blades",
        include_str!("builtin/harrington-2.toml"),
    ),
];

/// A built-in case by name.
pub fn builtin(name: &str) -> Result<CaseFile, CaseError> {
    let (_, _, text) = BUILTIN
        .iter()
        .find(|(n, _, _)| *n == name)
        .ok_or_else(|| CaseError::UnknownBuiltin(name.into()))?;
    CaseFile::from_toml(text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse_and_build() {
        for (name, _, _) in BUILTIN {
            let case = builtin(name).unwrap().build().unwrap();
            assert!(!case.ct.is_empty() && !case.z_over_d.is_empty(), "{name}");
        }
    }

    #[test]
    fn builtin_ramasamy_is_the_library_case() {
        let case = builtin("ramasamy").unwrap().build().unwrap();
        let lib = crate::cases::ramasamy::<f64>(50).unwrap();
        assert_eq!(case.coaxial.upper.geometry(), lib.upper.geometry());
        assert_eq!(case.coaxial.lower.solidity(), lib.lower.solidity());
    }

    #[test]
    fn round_trip_through_toml() {
        let file = builtin("harrington-1").unwrap();
        let again = CaseFile::from_toml(&file.to_toml()).unwrap();
        assert_eq!(file, again);
    }

    #[test]
    fn upper_and_lower_override_rotor() {
        let text = r#"
            [rotor]
            blades = 3
            root_cutout = 0.2
            chord = 0.08
            [rotor.airfoil]
            kind = "linear"
            lift_slope = 5.73
            cd = [0.01, 0.0, 0.0]
            [lower]
            blades = 4
            chord = { root = 0.1, tip = 0.05 }
            [operating]
            ct = 0.01
            z_over_d = [0.1, 0.2]
        "#;
        let case = CaseFile::from_toml(text).unwrap().build().unwrap();
        assert_eq!(case.coaxial.upper.geometry().blades(), 3);
        assert_eq!(case.coaxial.lower.geometry().blades(), 4);
        assert_eq!(case.z_over_d, vec![0.1, 0.2]);
    }

    #[test]
    fn errors_name_line_key_and_range() {
        let e =
            CaseFile::from_toml("[rotor]\nblade = 3\n[operating]\nct = 0.01\nz_over_d = 0.1\n").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("line 2") && m.contains("blade"), "{m}");
        let text = builtin("ramasamy")
            .unwrap()
            .to_toml()
            .replace("root_cutout = 0.191", "root_cutout = 1.5");
        let m = CaseFile::from_toml(&text)
            .unwrap()
            .build()
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("upper.root_cutout") && m.contains("[0, tip_radius"),
            "{m}"
        );
        let m = CaseFile::from_toml("[operating]\nct = 0.01\nz_over_d = 0.1\n")
            .unwrap()
            .build()
            .unwrap_err()
            .to_string();
        assert!(m.contains("upper.chord") && m.contains("missing"), "{m}");
        // The case file applies the solver's own thrust range (C_T,req ≥ 1e-6).
        let mut file = builtin("ramasamy").unwrap();
        file.operating.ct = OneOrMany::Many(vec![0.014, 1e-7]);
        let m = file.build().unwrap_err().to_string();
        assert!(m.contains("operating.ct[1]") && m.contains("≥ 0.000001"), "{m}");
    }
}
