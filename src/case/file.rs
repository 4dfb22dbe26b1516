//! The case file's tables as serde types: what a case file (TOML) or its
//! JSON form may hold, every key as written, before defaults and checks.

use super::{Case, CaseError, ChordMetresInput, PitchTableInput};
use crate::inflow::{UpperPrefactor, WakeEdge};
use serde::{Deserialize, Serialize};
use serde_json::Value;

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
    pub(super) fn to_vec(&self) -> Vec<f64> {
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
///
/// Twist is relative to the collective θ_0 (the pitch at 0.75 R, trimmed or
/// given by `collectives_deg`): a linear twist is a slope, and a table's
/// absolute offset is dropped. A blade at 20° at its root (r/R = 0.15) and
/// 8° at its tip is `twist_deg = (8 - 20) / (1 - 0.15) = -14.12`, or the
/// table `{ r = [0.15, 1.0], deg = [20, 8] }`; either way its absolute
/// pitch, 11.53° at 0.75 R, is the collective's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a number (degrees per unit r), \"ideal\" or { r = [..], deg = [..] }"
)]
pub enum TwistInput {
    /// θ(r) = θ_0 + twist_deg (r − 0.75): degrees per R, a slope.
    Linear(f64),
    /// θ r constant.
    Named(IdealTwist),
    /// Tabulated, degrees: θ(r) = θ_0 + t(r) − t(0.75) (only the
    /// differences count).
    Table {
        /// Radii r/R.
        r: Vec<f64>,
        /// Twist t(r) in degrees.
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
    /// c_l = lift_slope α, c_d = `cd[0] + cd[1] α + cd[2] α²`.
    Linear {
        /// Per radian.
        lift_slope: f64,
        /// Drag polynomial in α (radians).
        cd: [f64; 3],
        /// Reynolds scaling of the profile drag, c_d(α, Re) = c_d(α)
        /// (Re/Re_ref)^(−n), each station at its own Re = ρ ΩR r c R / μ
        /// (needs `radius_m` and `tip_speed_m_s`); give `n` and `Re_ref`
        /// together. Off by default (no scaling).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        n: Option<f64>,
        /// The Reynolds number at which `cd` holds (with `n`).
        #[serde(default, rename = "Re_ref", skip_serializing_if = "Option::is_none")]
        re_ref: Option<f64>,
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
    /// Chord law, c/R.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chord: Option<ChordInput>,
    /// Chord law in metres (instead of `chord`; needs the radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chord_m: Option<ChordMetresInput>,
    /// Twist law (default 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub twist_deg: Option<TwistInput>,
    /// The blade's absolute pitch, degrees, at radii in metres or r/R
    /// (instead of `twist_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_deg: Option<PitchTableInput>,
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

impl RotorTable {
    /// One rotor's keys: `own`'s (`[upper]` or `[lower]`) where it sets
    /// them, else these (`[rotor]`'s). The two forms of one quantity
    /// (`chord` and `chord_m`, `twist_deg` and `pitch_deg`) go together: a
    /// table setting either form replaces both.
    pub fn merged_with(&self, own: Option<&RotorTable>) -> RotorTable {
        let Some(o) = own else { return self.clone() };
        let chord_from = if o.chord.is_some() || o.chord_m.is_some() {
            o
        } else {
            self
        };
        let pitch_from = if o.twist_deg.is_some() || o.pitch_deg.is_some() {
            o
        } else {
            self
        };
        RotorTable {
            chord: chord_from.chord.clone(),
            chord_m: chord_from.chord_m.clone(),
            twist_deg: pitch_from.twist_deg.clone(),
            pitch_deg: pitch_from.pitch_deg.clone(),
            blades: o.blades.or(self.blades),
            root_cutout: o.root_cutout.or(self.root_cutout),
            tip_radius: o.tip_radius.or(self.tip_radius),
            stations: o.stations.or(self.stations),
            tip_loss: o.tip_loss.or(self.tip_loss),
            airfoil: o.airfoil.clone().or_else(|| self.airfoil.clone()),
        }
    }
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

/// The coupling model of a case without `[coupling] model`: the one
/// docs/VALIDATION.md ("Which coupling model to use") ranks best for total
/// power at a total thrust, `vortex` (no fitted constant). The built-in
/// cases write `model = "paper"`, so that they reproduce the paper.
pub const DEFAULT_COUPLING: CouplingName = CouplingName::Vortex;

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
    /// The two-way vortex-theory coupling: each rotor sees the other's
    /// induced velocity (no empirical constant).
    Vortex,
    /// The vortex coupling seen off the axis by Biot-Savart (`"biot-savart"`).
    #[serde(rename = "biot-savart")]
    BiotSavart,
}

impl CouplingName {
    /// The name as a case file writes it (`"vortex"`, `"biot-savart"`, ...).
    pub fn key(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Leishman => "leishman",
            Self::Independent => "independent",
            Self::Coplanar => "coplanar",
            Self::Vortex => "vortex",
            Self::BiotSavart => "biot-savart",
        }
    }
}

/// `[coupling]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingTable {
    /// `"vortex"` (default, [`DEFAULT_COUPLING`]), `"paper"`,
    /// `"leishman"`, `"independent"`, `"coplanar"` or `"biot-savart"`.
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
    /// How a station's annulus sees the upper wake's edge and the other
    /// blade's span: `"area"` (default: weighted by the annulus's area
    /// inside, continuous) or `"midpoint"` (the station midpoint decides:
    /// outputs step as the edge crosses a station).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wake_edge: Option<WakeEdge>,
}

/// `[operating]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingTable {
    /// Required total C_T, one or several (or `thrust_n`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ct: Option<OneOrMany>,
    /// Required total thrust in newtons, one or several (instead of `ct`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_n: Option<OneOrMany>,
    /// Separations Z/d, one or several (or `separation_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z_over_d: Option<OneOrMany>,
    /// Separations in metres, one or several (instead of `z_over_d`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub separation_m: Option<OneOrMany>,
    /// Climb inflow ratio λ_c (default 0, hover).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub climb_ratio: Option<f64>,
    /// Upper rotor radius in metres (for dimensional thrust and power).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_m: Option<f64>,
    /// Tip speed ΩR in m/s (for dimensional thrust and power).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tip_speed_m_s: Option<f64>,
    /// Upper rotor diameter in metres (instead of `radius_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Rotational speed in revolutions per minute (instead of
    /// `tip_speed_m_s`): one, or a list run as one case per speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm: Option<OneOrMany>,
    /// The lower rotor's rotational speed in revolutions per minute, with
    /// `rpm` the upper rotor's (a list pairs with `rpm`'s entry by entry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpm_lower: Option<OneOrMany>,
    /// The lower rotor's rotational speed over the upper's, Ω_l/Ω_u
    /// (default 1; instead of `rpm_lower`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_ratio: Option<f64>,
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
    /// Fixed pitch (`collectives_deg` or pitch tables) trimmed by both
    /// rotors' speeds to C_Qu = C_Ql and the total thrust, as a coaxial
    /// drone's motors trim it; `rpm` and `rpm_lower` (or `speed_ratio`)
    /// are the start.
    Speeds,
    /// Fixed pitch trimmed to the total thrust by one speed scale on both
    /// rotors, their ratio held (`rpm_lower`/`rpm` or `speed_ratio`).
    Speed,
}

/// `[trim] solver`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrimSolverName {
    /// The paper's method: safeguarded Broyden around the coupling
    /// iteration (contract §8-9), with the monolithic Newton solve as the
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

/// `[solver]`: tolerances (defaults: the paper's and the model contract's, docs/MODEL.md).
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
    /// Newton ‖R‖₂ tolerance (1e-11): the default solve's, for the coaxial
    /// points and the isolated rotors; raised to the residual's noise floor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub newton_tolerance: Option<f64>,
    /// Cap on Newton iterations (40).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub newton_max_iterations: Option<usize>,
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

impl CaseFile {
    /// Parses TOML text (unknown keys and wrong types name line and column).
    pub fn from_toml(text: &str) -> Result<Self, CaseError> {
        toml::from_str(text).map_err(|e| CaseError::Parse(e.to_string()))
    }

    /// Parses a case given as JSON, with the same keys and tables as the
    /// TOML form (for embedding: a Python dict or a C string).
    /// A key or value that does not fit is named by its path in the
    /// user's own tables (`rotor.bladez: unknown field ...`), not by a
    /// line and column of JSON text the user may never have written (a
    /// Python dict, say).
    pub fn from_json(text: &str) -> Result<Self, CaseError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| CaseError::Parse(format!("case JSON: {e}")))?;
        Self::deserialize(&value).map_err(|e| {
            let at = json_error_path(&value)
                .map(|p| format!("{p}: "))
                .unwrap_or_default();
            CaseError::Parse(format!("case: {at}{e}"))
        })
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
}

/// Whether `v` deserializes as `T`.
fn fits<T: for<'de> Deserialize<'de>>(v: &Value) -> bool {
    T::deserialize(v).is_ok()
}

/// The path (`rotor.airfoil`, `operating.ct`) of the first key of a case
/// given as JSON that does not deserialize: each key of a table is tried
/// alone (every key of these tables is optional but `operating`'s ct and
/// z_over_d, which are supplied when another key is tried).
fn json_error_path(case: &Value) -> Option<String> {
    let Value::Object(top) = case else {
        return None;
    };
    for (key, v) in top {
        let table_fits = |alone: &Value| match key.as_str() {
            "rotor" | "upper" | "lower" => fits::<RotorTable>(alone),
            "coupling" => fits::<CouplingTable>(alone),
            "operating" => fits::<OperatingTable>(alone),
            "trim" => fits::<TrimTable>(alone),
            "solver" => fits::<SolverTable>(alone),
            "name" | "description" => fits::<Option<String>>(alone),
            _ => false,
        };
        if table_fits(v) {
            continue;
        }
        let Value::Object(keys) = v else {
            return Some(key.clone());
        };
        for (k, x) in keys {
            let mut alone = serde_json::Map::new();
            if key == "operating" {
                alone.insert("ct".into(), Value::from(0.01));
                alone.insert("z_over_d".into(), Value::from(0.1));
            }
            alone.insert(k.clone(), x.clone());
            if !table_fits(&Value::Object(alone)) {
                return Some(format!("{key}.{k}"));
            }
        }
        return Some(key.clone());
    }
    None
}
