//! Validation against measured and peer-computed data (`validation/data/`,
//! embedded here so that `coax-bemt validate` runs anywhere). Each function
//! returns its table as data; `report` turns them into Markdown and plots.
//! Nothing is tuned to the coaxial data except by `calibrate`, which says so.

pub use crate::case::calibrate::{
    COUPLING_BOX, CalibrationParameter, SMALLEST_TRIMMED_CT, ThrustPower, calibrate_case, harrington_points,
};
use crate::error::SolveError;
use crate::fit::{FitResult, levenberg_marquardt};
use crate::inflow::{IndependentCoupling, PaperCoupling, UpperPrefactor};
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, SolverSettings,
    TabulatedPolar, Twist,
};
use crate::traits::CoaxialCoupling;
use crate::wake::Landgrebe;
use serde::{Deserialize, Serialize};

/// The embedded data files.
pub mod data {
    /// Harrington rotor 1, coaxial, 500 ft/s.
    pub const R1_COAX: &str = include_str!("../validation/data/harrington/R1_coax_500.csv");
    /// Harrington rotor 1, single upper, 500 ft/s.
    pub const R1_SINGLE_UPPER: &str = include_str!("../validation/data/harrington/R1_single_upper_500.csv");
    /// Harrington rotor 1, single lower, 500 ft/s.
    pub const R1_SINGLE_LOWER: &str = include_str!("../validation/data/harrington/R1_single_lower_500.csv");
    /// Harrington rotor 2, coaxial, 392 ft/s.
    pub const R2_COAX: &str = include_str!("../validation/data/harrington/R2_coax_392.csv");
    /// Harrington rotor 2, single lower, 262 ft/s.
    pub const R2_SINGLE_262: &str = include_str!("../validation/data/harrington/R2_single_lower_262.csv");
    /// Harrington rotor 2, single lower, 392 ft/s.
    pub const R2_SINGLE_392: &str = include_str!("../validation/data/harrington/R2_single_lower_392.csv");
    /// CCBlade.jl hover regression.
    pub const CCBLADE: &str = include_str!("../validation/data/ccblade-hover/ramasamy_3blade_hover.csv");
    /// NACA 0012 polar (CCBlade format).
    pub const NACA0012: &str = include_str!("../validation/data/airfoils/naca0012v2.txt");
    /// T-Motor coaxial measurements.
    pub const TMOTOR_COAX: &str = include_str!("../validation/data/tmotor28/tmotor28_coaxial_data.csv");
    /// T-Motor single-rotor measurements.
    pub const TMOTOR_SINGLE: &str = include_str!("../validation/data/tmotor28/tmotor28_data.csv");
    /// GOE 408 polar (AeroDyn).
    pub const GOE408: &str = include_str!("../validation/data/tmotor28/GOE_408.dat");
    /// GOE 450 polar (AeroDyn).
    pub const GOE450: &str = include_str!("../validation/data/tmotor28/GOE_450.dat");
    /// NACA 4412 polar (AeroDyn).
    pub const NACA4412: &str = include_str!("../validation/data/tmotor28/NACA_4412.dat");
}

/// Harrington's rotors (data/harrington/README.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Harrington {
    /// Rotor 1: tapered, 2 blades, Z/d = 0.093.
    Rotor1,
    /// Rotor 2: constant chord, 2 blades, Z/d = 0.08.
    Rotor2,
}

impl Harrington {
    /// Its geometry (50 stations, untwisted).
    pub fn geometry(self) -> RotorSpec<f64> {
        match self {
            Self::Rotor1 => RotorSpec {
                blades: 2,
                root_cutout: 20.0 / 150.0,
                tip_radius: 1.0,
                // c = 12.4 − 0.054 r inches, r in inches, R = 150 in.
                chord: Chord::Linear {
                    root: (12.4 - 0.054 * 20.0) / 150.0,
                    tip: (12.4 - 0.054 * 150.0) / 150.0,
                },
                twist: Twist::Linear(0.0),
                stations: 50,
            },
            Self::Rotor2 => RotorSpec {
                blades: 2,
                root_cutout: 0.2,
                tip_radius: 1.0,
                chord: Chord::Constant(18.0 / 150.0),
                twist: Twist::Linear(0.0),
                stations: 50,
            },
        }
    }
    /// The report's separation Z/d.
    pub fn z_over_d(self) -> f64 {
        match self {
            Self::Rotor1 => 0.093,
            Self::Rotor2 => 0.08,
        }
    }
    /// Single-rotor data (all tip speeds).
    pub fn single(self) -> Vec<ThrustPower> {
        match self {
            Self::Rotor1 => [data::R1_SINGLE_UPPER, data::R1_SINGLE_LOWER]
                .iter()
                .flat_map(|t| harrington_points(t))
                .collect(),
            Self::Rotor2 => [data::R2_SINGLE_262, data::R2_SINGLE_392]
                .iter()
                .flat_map(|t| harrington_points(t))
                .collect(),
        }
    }
    /// Coaxial data.
    pub fn coaxial(self) -> Vec<ThrustPower> {
        harrington_points(match self {
            Self::Rotor1 => data::R1_COAX,
            Self::Rotor2 => data::R2_COAX,
        })
    }
    /// Name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::Rotor1 => "Harrington rotor 1",
            Self::Rotor2 => "Harrington rotor 2",
        }
    }
}

fn linear_rotor(
    spec: RotorSpec<f64>,
    p: &[f64],
) -> Option<RotorModel<f64, LinearPolar<f64>, PrandtlTipLoss>> {
    let polar = LinearPolar::new(p[0], [p[1], p[2], p[3]]).ok()?;
    Some(RotorModel::new(
        RotorGeometry::new(spec).ok()?,
        polar,
        PrandtlTipLoss,
    ))
}

/// The lift slope held in the polar fit: Harrington's own theory used
/// a = 5.73 per rad (data/harrington/README.md).
pub const HARRINGTON_LIFT_SLOPE: f64 = 5.73;

/// Fits a polar to a rotor's single-rotor data: each measured C_T is
/// trimmed in isolation and the residual is predicted minus measured C_Q
/// (SPEC §5). With `fit_slope` the lift slope is fitted too (parameters a,
/// d_0, d_1, d_2); otherwise a = 5.73 is held and only c_d = d_0 + d_1 α +
/// d_2 α² is fitted. C_Q(C_T) alone barely separates a from d_1 and d_2:
/// the four-parameter fit is reported to show that (its standard errors).
pub fn fit_single_polar(rotor: Harrington, fit_slope: bool) -> FitResult {
    let pts: Vec<ThrustPower> = rotor
        .single()
        .into_iter()
        .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
        .collect();
    let s = SolverSettings::default();
    let spec = rotor.geometry();
    let residual = |p: &[f64], r: &mut [f64]| {
        let Some(model) = linear_rotor(spec.clone(), p) else {
            return false;
        };
        for (i, pt) in pts.iter().enumerate() {
            match model.trim_isolated(pt.ct, 0.0, &s) {
                Ok(sol) => r[i] = sol.performance.cp - pt.cq,
                Err(_) => return false,
            }
        }
        true
    };
    if fit_slope {
        let mut residual = residual;
        levenberg_marquardt(
            &["lift_slope", "cd0", "cd1", "cd2"],
            &[HARRINGTON_LIFT_SLOPE, 0.0087, -0.0216, 0.4],
            &[1.0, 0.01, 0.01, 0.1],
            pts.len(),
            &mut residual,
        )
    } else {
        let mut fit = levenberg_marquardt(
            &["cd0", "cd1", "cd2"],
            &[0.0087, -0.0216, 0.4],
            &[0.01, 0.01, 0.1],
            pts.len(),
            |p, r| residual(&[HARRINGTON_LIFT_SLOPE, p[0], p[1], p[2]], r),
        );
        fit.names.insert(0, "lift_slope (held)".into());
        fit.start.insert(0, HARRINGTON_LIFT_SLOPE);
        fit.values.insert(0, HARRINGTON_LIFT_SLOPE);
        fit.std_errors.insert(0, None);
        fit
    }
}

/// Coupling options compared on measured coaxial data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CouplingOption {
    /// The reference: eqs. 17-19 with P_u = K_t².
    PaperKt2,
    /// The literal print of eq. 18, P_u = K_l².
    PaperKl2,
    /// No interaction.
    Independent,
}

impl CouplingOption {
    /// All options.
    pub const ALL: [CouplingOption; 3] = [Self::PaperKt2, Self::PaperKl2, Self::Independent];
    /// Name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::PaperKt2 => "paper, kt2 (reference)",
            Self::PaperKl2 => "paper, kl2 (literal print)",
            Self::Independent => "independent rotors",
        }
    }
    fn model(self, a: f64, b: f64) -> Box<dyn CoaxialCoupling<f64>> {
        match self {
            Self::PaperKt2 => Box::new(PaperCoupling {
                lower_on_upper: a,
                upper_on_lower: b,
                upper_prefactor: UpperPrefactor::Kt2,
            }),
            Self::PaperKl2 => Box::new(PaperCoupling {
                lower_on_upper: a,
                upper_on_lower: b,
                upper_prefactor: UpperPrefactor::Kl2,
            }),
            Self::Independent => Box::new(IndependentCoupling),
        }
    }
}

/// One predicted point against its measurement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointError {
    /// The measured abscissa (C_T, RPM or pitch).
    pub x: f64,
    /// Measured value.
    pub measured: f64,
    /// Predicted value (`None` where the model did not converge).
    pub predicted: Option<f64>,
}

impl PointError {
    /// (predicted − measured) / measured.
    pub fn relative(&self) -> Option<f64> {
        self.predicted.map(|p| (p - self.measured) / self.measured)
    }
}

/// RMS and largest relative error over the points that converged, and how
/// many did not.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorSummary {
    /// RMS of the relative errors.
    pub rms_relative: f64,
    /// Largest |relative error|.
    pub max_relative: f64,
    /// Mean relative error (the bias).
    pub mean_relative: f64,
    /// Points compared.
    pub points: usize,
    /// Points where the model did not converge.
    pub failed: usize,
}

/// Summarises point errors.
pub fn summarise(points: &[PointError]) -> ErrorSummary {
    let rel: Vec<f64> = points.iter().filter_map(PointError::relative).collect();
    let n = rel.len().max(1) as f64;
    ErrorSummary {
        rms_relative: (rel.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
        max_relative: rel.iter().fold(0.0, |m: f64, e| m.max(e.abs())),
        mean_relative: rel.iter().sum::<f64>() / n,
        points: rel.len(),
        failed: points.len() - rel.len(),
    }
}

/// A Harrington pair with a coupling chosen at run time.
type HarringtonPair =
    CoaxialRotor<f64, LinearPolar<f64>, PrandtlTipLoss, Landgrebe<f64>, Box<dyn CoaxialCoupling<f64>>>;

/// The pair of a Harrington rotor with a given polar and coupling.
fn harrington_pair(
    rotor: Harrington,
    polar: &[f64],
    coupling: CouplingOption,
    a: f64,
    b: f64,
    kt: f64,
) -> Option<HarringtonPair> {
    let r = linear_rotor(rotor.geometry(), polar)?;
    CoaxialRotor::new(r.clone(), r, Landgrebe::default(), coupling.model(a, b), kt).ok()
}

/// Trims the pair at each measured total C_T at the report's separation
/// and compares the total C_Q.
pub fn harrington_coaxial(
    rotor: Harrington,
    polar: &[f64],
    coupling: CouplingOption,
    a: f64,
    b: f64,
    kt: f64,
) -> Vec<PointError> {
    let s = SolverSettings::default();
    let pair = harrington_pair(rotor, polar, coupling, a, b, kt);
    rotor
        .coaxial()
        .into_iter()
        .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
        .map(|p| PointError {
            x: p.ct,
            measured: p.cq,
            predicted: pair
                .as_ref()
                .and_then(|pair| pair.trim(p.ct, rotor.z_over_d(), 0.0, &s).ok())
                .map(|t| t.solution.upper.cp + t.solution.lower.cp),
        })
        .collect()
}

/// The CCBlade.jl cross-check rotor: 3 blades, hub 0.19 R, chord
/// 0.060/0.656 R, untwisted, 30 stations, NACA 0012 table + 0.014 c_d.
pub fn ccblade_rotor() -> RotorModel<f64, TabulatedPolar<f64>, PrandtlTipLoss> {
    let polar = TabulatedPolar::parse(data::NACA0012)
        .expect("the shipped NACA 0012 table parses")
        .with_added_drag(0.014);
    let geometry = RotorGeometry::new(RotorSpec {
        blades: 3,
        root_cutout: 0.19,
        tip_radius: 1.0,
        chord: Chord::Constant(0.060 / 0.656),
        twist: Twist::Linear(0.0),
        stations: 30,
    })
    .expect("valid geometry");
    RotorModel::new(geometry, polar, PrandtlTipLoss)
}

/// A CCBlade comparison row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeerRow {
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// CCBlade C_T.
    pub ct_peer: f64,
    /// Our C_T.
    pub ct: f64,
    /// CCBlade C_Q.
    pub cq_peer: f64,
    /// Our C_Q.
    pub cq: f64,
}

/// Our isolated rotor at CCBlade's pitches.
pub fn ccblade_crosscheck() -> Result<Vec<PeerRow>, SolveError> {
    let rotor = ccblade_rotor();
    let s = SolverSettings::default();
    data::CCBLADE
        .lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() == 3).then_some(v)
        })
        .map(|v| {
            let sol = rotor.solve_isolated(v[0], 0.0, &s)?;
            Ok(PeerRow {
                pitch_deg: v[0].to_degrees(),
                ct_peer: v[1],
                ct: sol.performance.ct,
                cq_peer: v[2],
                cq: sol.performance.cp,
            })
        })
        .collect()
}

/// T-Motor 28-inch rotor radius, m.
pub const TMOTOR_RADIUS: f64 = 0.7112 / 2.0;
/// Air density of the T-Motor tests, kg/m³.
pub const TMOTOR_DENSITY: f64 = 1.225;

type TmotorRotor = RotorModel<f64, TabulatedPolar<f64>, PrandtlTipLoss>;

/// The T-Motor blade of `tmotor28_coaxial.ini` (`coaxial`) or `tmotor28.ini`:
/// chord and pitch tables at r = 0.1 … 0.9 R, GOE 450 inboard of 0.75 R
/// and GOE 408 outboard (and NACA 4412 inboard of 0.25 R on the single
/// rotor); hub 0.07 m (coaxial) or 0.03 m. Returns the rotor and its
/// collective (the table's pitch at 0.75 R), radians.
pub fn tmotor_rotor(coaxial: bool) -> (TmotorRotor, f64) {
    let r: Vec<f64> = (1..=9).map(|i| i as f64 / 10.0).collect();
    let chord = [0.031, 0.056, 0.07, 0.07, 0.065, 0.058, 0.05, 0.043, 0.034].map(|c| c / TMOTOR_RADIUS);
    let pitch = [0.0, 19.6, 17.9, 14.4, 11.6, 9.7, 8.4, 7.2, 6.7];
    let (r, chord, pitch) = if coaxial {
        (r, chord.to_vec(), pitch.to_vec())
    } else {
        (r[1..].to_vec(), chord[1..].to_vec(), pitch[1..].to_vec())
    };
    let hub = if coaxial { 0.07 } else { 0.03 };
    let geometry = RotorGeometry::new(RotorSpec {
        blades: 2,
        root_cutout: hub / TMOTOR_RADIUS,
        tip_radius: 1.0,
        chord: Chord::Table { r: r.clone(), chord },
        twist: Twist::Table {
            r: r.clone(),
            deg: pitch.clone(),
        },
        stations: 50,
    })
    .expect("valid geometry");
    let polar = |t: &str| TabulatedPolar::parse(t).expect("the shipped polars parse");
    let mut sections = vec![(0.0, polar(data::GOE450)), (0.75, polar(data::GOE408))];
    if !coaxial {
        sections.insert(0, (0.0, polar(data::NACA4412)));
        sections[1].0 = 0.25;
    }
    let rotor = RotorModel::with_sections(geometry, sections, PrandtlTipLoss).expect("valid sections");
    let collective = crate::models::geometry::interp_held(&r, &pitch, 0.75).to_radians();
    (rotor, collective)
}

/// A T-Motor measurement: one rotor's RPM, thrust and power.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotorMeasurement {
    /// RPM.
    pub rpm: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Power, W.
    pub power_w: f64,
}

/// T-Motor comparison rows for one rotor: thrust and power against RPM.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TmotorComparison {
    /// Which rotor.
    pub rotor: String,
    /// Thrust, N.
    pub thrust: Vec<PointError>,
    /// Power, W.
    pub power: Vec<PointError>,
}

fn omega_r(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0 * TMOTOR_RADIUS
}

fn dimensional(m: &RotorMeasurement, ct: f64, cp: f64) -> (f64, f64) {
    let area = std::f64::consts::PI * TMOTOR_RADIUS * TMOTOR_RADIUS;
    let v = omega_r(m.rpm);
    (
        ct * TMOTOR_DENSITY * area * v * v,
        cp * TMOTOR_DENSITY * area * v * v * v,
    )
}

fn compare(name: &str, meas: &[RotorMeasurement], ct: Option<f64>, cp: Option<f64>) -> TmotorComparison {
    let rows = |pick: fn(&RotorMeasurement) -> f64, which: usize| {
        meas.iter()
            .map(|m| PointError {
                x: m.rpm,
                measured: pick(m),
                predicted: ct.zip(cp).map(|(t, p)| {
                    let d = dimensional(m, t, p);
                    if which == 0 { d.0 } else { d.1 }
                }),
            })
            .collect()
    };
    TmotorComparison {
        rotor: name.into(),
        thrust: rows(|m| m.thrust_n, 0),
        power: rows(|m| m.power_w, 1),
    }
}

/// The single T-Motor rotor (fixed pitch): C_T and C_P do not depend on RPM
/// in this model (no Reynolds dependence), so thrust ∝ RPM², power ∝ RPM³.
pub fn tmotor_single() -> TmotorComparison {
    let meas: Vec<RotorMeasurement> = data::TMOTOR_SINGLE
        .lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(';').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() >= 6).then(|| RotorMeasurement {
                rpm: v[0],
                thrust_n: v[3],
                power_w: v[5],
            })
        })
        .collect();
    let (rotor, theta) = tmotor_rotor(false);
    let sol = rotor.solve_isolated(theta, 0.0, &SolverSettings::default()).ok();
    compare(
        "isolated rotor",
        &meas,
        sol.as_ref().map(|s| s.performance.ct),
        sol.as_ref().map(|s| s.performance.cp),
    )
}

/// The T-Motor pair at fixed pitch (prescribed collectives, no trim) and
/// Z/d = 0.115/0.7112. The model is solved once in nondimensional form,
/// which assumes both rotors at the same tip speed; each rotor's thrust and
/// power are then made dimensional with its own measured RPM. The two RPMs
/// differ by about 1 % (the upper runs faster), a tip-speed mismatch the
/// nondimensional coupling leaves out.
pub fn tmotor_coaxial(coupling: CouplingOption, a: f64, b: f64, kt: f64) -> [TmotorComparison; 2] {
    let mut lower = vec![];
    let mut upper = vec![];
    for l in data::TMOTOR_COAX.lines().skip(1) {
        let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
        if v.len() == 8 {
            lower.push(RotorMeasurement {
                rpm: v[0],
                thrust_n: v[1],
                power_w: v[3],
            });
            upper.push(RotorMeasurement {
                rpm: v[7],
                thrust_n: v[4],
                power_w: v[6],
            });
        }
    }
    let (rotor, theta) = tmotor_rotor(true);
    let pair = CoaxialRotor::new(
        rotor.clone(),
        rotor,
        Landgrebe::default(),
        coupling.model(a, b),
        kt,
    )
    .expect("valid pair");
    let sol = pair
        .solve_at_collectives([theta, theta], 0.115 / 0.7112, 0.0, &SolverSettings::default())
        .ok();
    let pick = |up: bool| {
        sol.as_ref().map(|s| {
            if up {
                (s.upper.ct, s.upper.cp)
            } else {
                (s.lower.ct, s.lower.cp)
            }
        })
    };
    [
        compare(
            &format!("upper ({})", coupling.name()),
            &upper,
            pick(true).map(|p| p.0),
            pick(true).map(|p| p.1),
        ),
        compare(
            &format!("lower ({})", coupling.name()),
            &lower,
            pick(false).map(|p| p.0),
            pick(false).map(|p| p.1),
        ),
    ]
}

/// Calibrates A, B and K_t of the reference coupling (P_u = K_t²) to a
/// rotor's coaxial C_Q data, with its single-rotor polar held fixed.
pub fn calibrate_coupling(rotor: Harrington, polar: &[f64]) -> FitResult {
    let pts: Vec<ThrustPower> = rotor
        .coaxial()
        .into_iter()
        .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
        .collect();
    let s = SolverSettings::default();
    let mut s = s;
    s.coupling.max_sweeps = 200;
    levenberg_marquardt(
        &["a", "b", "kt"],
        &[0.5, 0.12, 0.78],
        &[0.1, 0.1, 0.1],
        pts.len(),
        |p, r| {
            // The plausible box: outside it the coupling iteration crawls or
            // diverges, and a step there is simply rejected.
            if !(COUPLING_BOX.iter().zip(p).all(|((lo, hi), v)| v >= lo && v <= hi)) {
                return false;
            }
            let Some(pair) = harrington_pair(rotor, polar, CouplingOption::PaperKt2, p[0], p[1], p[2]) else {
                return false;
            };
            for (i, pt) in pts.iter().enumerate() {
                match pair.trim(pt.ct, rotor.z_over_d(), 0.0, &s) {
                    Ok(t) => r[i] = t.solution.upper.cp + t.solution.lower.cp - pt.cq,
                    Err(_) => return false,
                }
            }
            true
        },
    )
}

/// One of the paper's claims about the Ramasamy rotor, and what the model
/// gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// The paper's figure.
    pub figure: &'static str,
    /// What the paper says.
    pub paper: &'static str,
    /// What the model gives (numbers).
    pub model: String,
    /// Whether the model reproduces it.
    pub holds: bool,
}

/// Separations of the claims sweep.
const CLAIM_Z: [f64; 12] = [0.02, 0.04, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1.0, 1.25, 1.5];

/// Where dC_T/dr of the lower rotor first exceeds the upper's, outboard of
/// r = 0.5 (`None` if it never does).
fn crossing(t: &crate::models::CoaxialTrim<f64>) -> Option<f64> {
    let (u, l) = (&t.solution.upper_sections, &t.solution.lower_sections);
    u.r.iter()
        .zip(u.dct_dr.iter().zip(&l.dct_dr))
        .find(|(r, (a, b))| **r > 0.5 && b > a)
        .map(|(r, _)| *r)
}

/// The paper's claims for the Ramasamy rotor (its Figs. 9-19 text) against
/// the built-in case.
pub fn ramasamy_claims() -> Result<Vec<Claim>, SolveError> {
    let pair = crate::cases::ramasamy::<f64>(50)?;
    let s = SolverSettings::default();
    let hi = pair.sweep(0.014, 0.0, &CLAIM_Z, &s)?;
    let lo = pair.sweep(0.007, 0.0, &CLAIM_Z, &s)?;
    let at =
        |sw: &crate::models::Sweep<f64>, z: f64| sw.points.iter().find(|p| p.solution.z_over_d == z).cloned();
    let need = |sw: &crate::models::Sweep<f64>, z: f64| {
        at(sw, z).ok_or_else(|| SolveError::NonFinite {
            what: format!("claims sweep point Z/d = {z}"),
            sweeps: 0,
        })
    };
    let (near, far, mid) = (need(&hi, 0.02)?, need(&hi, 1.5)?, need(&hi, 1.0)?);
    let half = need(&hi, 0.5)?;
    let f = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let range = |sw: &crate::models::Sweep<f64>, pick: &dyn Fn(&crate::models::CoaxialTrim<f64>) -> f64| {
        sw.points
            .iter()
            .map(pick)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            })
    };
    let mut c = Vec::new();
    let (su, sl) = (&near.solution, &far.solution);
    c.push(Claim {
        figure: "9",
        paper: "K_u converges to 0.78 at large separation",
        model: format!("K_u = {:.4} at Z/d = 1.5, {:.4} at 0.02", sl.ku, su.ku),
        holds: (sl.ku - 0.78).abs() < 1e-3,
    });
    c.push(Claim {
        figure: "10",
        paper: "upper FM decreases as the separation goes to zero",
        model: format!(
            "FM_u = {:.3} at Z/d = 1.5, {:.3} at 0.02",
            f(sl.upper.fm),
            f(su.upper.fm)
        ),
        holds: f(su.upper.fm) < f(sl.upper.fm),
    });
    c.push(Claim {
        figure: "10",
        paper: "lower FM much lower than upper, constant except a slight increase near zero separation",
        model: format!(
            "FM_l = {:.3} (1.5), {:.3} (0.5), {:.3} (0.02); FM_u = {:.3} at 1.5",
            f(sl.lower.fm),
            f(half.solution.lower.fm),
            f(su.lower.fm),
            f(sl.upper.fm)
        ),
        holds: f(sl.lower.fm) < 0.8 * f(sl.upper.fm) && f(su.lower.fm) >= f(sl.lower.fm),
    });
    c.push(Claim {
        figure: "10",
        paper: "upper FM converges to the isolated rotor's for Z/d > 0.5",
        model: format!(
            "FM_u = {:.3} at Z/d = 1.0; isolated rotor at C_T/2: {:.3}",
            f(mid.solution.upper.fm),
            f(mid.reference.fm_half_thrust)
        ),
        holds: (f(mid.solution.upper.fm) - f(mid.reference.fm_half_thrust)).abs() < 0.03,
    });
    c.push(Claim {
        figure: "11",
        paper: "lower carries about 70 % of the upper thrust beyond Z/d = 0.5 (the paper's prediction about 77 %)",
        model: format!("C_Tl/C_Tu = {:.3} at Z/d = 1.0", f(mid.solution.thrust_ratio)),
        holds: (f(mid.solution.thrust_ratio) - 0.7).abs() < 0.1,
    });
    c.push(Claim {
        figure: "11",
        paper: "the thrust ratio rises towards 1 as the separation goes to zero",
        model: format!("C_Tl/C_Tu = {:.3} at Z/d = 0.02", f(su.thrust_ratio)),
        holds: f(su.thrust_ratio) > 0.9,
    });
    let (pu0, pu1) = range(&hi, &|p| p.solution.upper.cp_profile);
    let (pl0, pl1) = range(&hi, &|p| p.solution.lower.cp_profile);
    c.push(Claim {
        figure: "12",
        paper: "profile powers stay constant over the separation range",
        model: format!(
            "C_P0 upper {:.3e}…{:.3e}, lower {:.3e}…{:.3e}",
            pu0, pu1, pl0, pl1
        ),
        holds: (pu1 - pu0) / pu1 < 0.05 && (pl1 - pl0) / pl1 < 0.05,
    });
    let pi = |t: &crate::models::CoaxialTrim<f64>| t.solution.upper.cp_induced + t.solution.lower.cp_induced;
    c.push(Claim {
        figure: "12",
        paper: "induced powers increase as the separation decreases",
        model: format!(
            "C_Pi total {:.4e} at Z/d = 1.5, {:.4e} at 0.02",
            pi(&far),
            pi(&near)
        ),
        holds: pi(&near) > pi(&far),
    });
    let dtheta = mid.solution.lower.collective_deg - mid.solution.upper.collective_deg;
    c.push(Claim {
        figure: "13",
        paper: "the lower collective is about 1° above the upper beyond Z/d = 0.5",
        model: format!("θ_l − θ_u = {dtheta:.2}° at Z/d = 1.0"),
        holds: (dtheta - 1.0).abs() < 0.5,
    });
    let dnear = su.lower.collective_deg - su.upper.collective_deg;
    c.push(Claim {
        figure: "13",
        paper: "as the separation decreases both collectives increase and reach the same value",
        model: format!(
            "θ_u {:.2}° → {:.2}°, θ_l {:.2}° → {:.2}° (Z/d 1.5 → 0.02); difference {dnear:.2}° at 0.02",
            sl.upper.collective_deg,
            su.upper.collective_deg,
            sl.lower.collective_deg,
            su.lower.collective_deg
        ),
        holds: su.upper.collective_deg > sl.upper.collective_deg
            && su.lower.collective_deg > sl.lower.collective_deg
            && dnear.abs() < 0.3,
    });
    let ks = |t: &crate::models::CoaxialTrim<f64>| f(t.losses.kappa_sep);
    c.push(Claim {
        figure: "14a",
        paper: "κ_sep < 1 at large separation (coaxial better than a 2N_b-blade rotor)",
        model: format!("κ_sep = {:.3} at Z/d = 1.5", ks(&far)),
        holds: ks(&far) < 1.0,
    });
    c.push(Claim {
        figure: "14a",
        paper: "κ_sep approaches 1 (slightly above) at zero separation",
        model: format!("κ_sep = {:.3} at Z/d = 0.02", ks(&near)),
        holds: (ks(&near) - 1.0).abs() < 0.1,
    });
    let (ki0, ki1) = range(&hi, &|p| f(p.losses.kappa_int));
    c.push(Claim {
        figure: "14b",
        paper: "κ_int: 20-30 % more induced power than two rotors in one plane",
        model: format!("κ_int {ki0:.3} … {ki1:.3}"),
        holds: ki0 > 1.15 && ki1 < 1.35,
    });
    c.push(Claim {
        figure: "14b",
        paper: "κ_int increases as the separation decreases",
        model: format!(
            "κ_int = {:.3} at Z/d = 1.5, {:.3} at 0.02",
            f(far.losses.kappa_int),
            f(near.losses.kappa_int)
        ),
        holds: f(near.losses.kappa_int) > f(far.losses.kappa_int),
    });
    let (kuf, klf) = (f(far.losses.kappa_upper), f(far.losses.kappa_lower));
    c.push(Claim {
        figure: "15",
        paper: "κ_l is about 60 % higher than κ_u at large separation",
        model: format!(
            "κ_u = {kuf:.3}, κ_l = {klf:.3} at Z/d = 1.5 (ratio {:.2})",
            klf / kuf
        ),
        holds: (klf / kuf - 1.6).abs() < 0.2,
    });
    c.push(Claim {
        figure: "15",
        paper: "κ_u rises rapidly as the separation decreases",
        model: format!("κ_u = {kuf:.3} at 1.5, {:.3} at 0.02", f(near.losses.kappa_upper)),
        holds: f(near.losses.kappa_upper) > 1.1 * kuf,
    });
    c.push(Claim {
        figure: "15",
        paper: "κ_l decreases slightly as the separation decreases",
        model: format!("κ_l = {klf:.3} at 1.5, {:.3} at 0.02", f(near.losses.kappa_lower)),
        holds: f(near.losses.kappa_lower) < klf && f(near.losses.kappa_lower) > 0.8 * klf,
    });
    for z in [0.08, 0.15] {
        let t = need(&hi, z)?;
        let x = crossing(&t);
        c.push(Claim {
            figure: "16",
            paper: "at Z/d = 0.08 and 0.15 the upper rotor loads more up to r ≈ 0.8, the lower beyond",
            model: format!(
                "Z/d = {z}: lower dC_T/dr first exceeds upper at r = {}",
                x.map(|r| format!("{r:.3}")).unwrap_or("never".into())
            ),
            holds: x.is_some_and(|r| (r - 0.8).abs() < 0.08),
        });
    }
    let x = crossing(&half);
    c.push(Claim {
        figure: "16",
        paper: "at Z/d = 0.5 the upper rotor loads more over the whole blade",
        model: format!(
            "Z/d = 0.5: lower exceeds upper at r = {}",
            x.map(|r| format!("{r:.3}")).unwrap_or("never".into())
        ),
        holds: x.is_none(),
    });
    let m7 = need(&lo, 1.0)?;
    c.push(Claim {
        figure: "17",
        paper: "at C_T = 0.007 the lower rotor carries about 70 % beyond Z/d = 0.5 and approaches the upper below",
        model: format!("C_Tl/C_Tu = {:.3} at Z/d = 1.0, {:.3} at 0.02", f(m7.solution.thrust_ratio), f(need(&lo, 0.02)?.solution.thrust_ratio)),
        holds: (f(m7.solution.thrust_ratio) - 0.7).abs() < 0.1,
    });
    Ok(c)
}

/// Everything `coax-bemt validate` produces.
#[derive(Debug, Clone)]
pub struct Report {
    /// The tables, as Markdown.
    pub markdown: String,
    /// SVG plots: (file stem, plot).
    pub plots: Vec<(String, crate::report::svg::LinePlot)>,
}

fn pct(x: f64) -> String {
    format!("{:+.1} %", 100.0 * x)
}

fn opt_pct(x: Option<f64>) -> String {
    x.map(pct).unwrap_or_else(|| "no convergence".into())
}

fn fit_table(md: &mut String, f: &FitResult) {
    md.push_str("| parameter | start | fitted | standard error |\n|---|---|---|---|\n");
    for i in 0..f.names.len() {
        let se = f.std_errors[i]
            .map(|v| format!("{v:.3e}"))
            .unwrap_or_else(|| "-".into());
        md.push_str(&format!(
            "| {} | {} | {:.5} | {} |\n",
            f.names[i], f.start[i], f.values[i], se
        ));
    }
    md.push_str(&format!(
        "\nRMS C_Q residual {:.3e} before, {:.3e} after ({} iterations, {:?}).\n\n",
        f.rms_before, f.rms_after, f.iterations, f.stop
    ));
}

/// Runs every validation case and formats the tables and plots.
pub fn report() -> Result<Report, SolveError> {
    use crate::report::svg::{LinePlot, Series};
    let mut md = String::new();
    let mut plots = Vec::new();

    // 1. CCBlade.jl cross-check.
    let rows = ccblade_crosscheck()?;
    md.push_str("## 1. Peer cross-check: CCBlade.jl hover regression\n\n");
    md.push_str("Same rotor and polar as CCBlade.jl's test (3 blades, hub 0.19 R, c = 0.0915 R, untwisted, NACA 0012 table + 0.014 c_d), 30 stations.\n\n");
    md.push_str("| pitch (deg) | C_T CCBlade | C_T here | ΔC_T | C_Q CCBlade | C_Q here | ΔC_Q |\n|---|---|---|---|---|---|---|\n");
    for r in rows.iter().step_by(4) {
        md.push_str(&format!(
            "| {:.2} | {:.5e} | {:.5e} | {} | {:.5e} | {:.5e} | {} |\n",
            r.pitch_deg,
            r.ct_peer,
            r.ct,
            if r.ct_peer > 1e-4 {
                pct((r.ct - r.ct_peer) / r.ct_peer)
            } else {
                "-".into()
            },
            r.cq_peer,
            r.cq,
            pct((r.cq - r.cq_peer) / r.cq_peer)
        ));
    }
    let dct: Vec<f64> = rows
        .iter()
        .filter(|r| r.ct_peer > 1e-3)
        .map(|r| (r.ct - r.ct_peer) / r.ct_peer)
        .collect();
    let dcq: Vec<f64> = rows.iter().map(|r| (r.cq - r.cq_peer) / r.cq_peer).collect();
    let stats = |v: &[f64]| {
        let n = v.len().max(1) as f64;
        (
            (v.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            v.iter().fold(0.0f64, |m, e| m.max(e.abs())),
        )
    };
    let (rct, mct) = stats(&dct);
    let (rcq, mcq) = stats(&dcq);
    md.push_str(&format!(
        "\nOver all {} pitches: C_T differs by {:.2} % RMS ({:.2} % max, C_T > 0.001), C_Q by {:.2} % RMS ({:.2} % max).\n\n",
        rows.len(),
        100.0 * rct,
        100.0 * mct,
        100.0 * rcq,
        100.0 * mcq
    ));
    let xy = |f: &dyn Fn(&PeerRow) -> f64| rows.iter().map(|r| (r.pitch_deg, f(r))).collect::<Vec<_>>();
    plots.push((
        "ccblade_ct".into(),
        LinePlot::new(
            "Isolated rotor C_T against pitch: CCBlade.jl and coax-bemt",
            "pitch (deg)",
            "C_T (-)",
        )
        .with(Series::dashed("CCBlade.jl", xy(&|r| r.ct_peer)))
        .with(Series::solid("coax-bemt", xy(&|r| r.ct))),
    ));
    plots.push((
        "ccblade_cq".into(),
        LinePlot::new(
            "Isolated rotor C_Q against pitch: CCBlade.jl and coax-bemt",
            "pitch (deg)",
            "C_Q (-)",
        )
        .with(Series::dashed("CCBlade.jl", xy(&|r| r.cq_peer)))
        .with(Series::solid("coax-bemt", xy(&|r| r.cq))),
    ));

    // 2-3. Harrington.
    md.push_str("## 2. Harrington single rotors: polar fitted to single-rotor data\n\n");
    let mut fits = Vec::new();
    for rotor in [Harrington::Rotor1, Harrington::Rotor2] {
        let f = fit_single_polar(rotor, false);
        let g = fit_single_polar(rotor, true);
        md.push_str(&format!(
            "### {}\n\nDrag polynomial fitted, lift slope held at 5.73:\n\n",
            rotor.name()
        ));
        fit_table(&mut md, &f);
        md.push_str("Lift slope fitted too (to show that C_Q(C_T) does not determine it):\n\n");
        fit_table(&mut md, &g);
        let single = rotor.single();
        let model = linear_rotor(rotor.geometry(), &f.values);
        let s = SolverSettings::default();
        let curve: Vec<(f64, f64)> = (1..=30)
            .filter_map(|i| {
                let ct = i as f64 * 0.00025;
                model
                    .as_ref()?
                    .trim_isolated(ct, 0.0, &s)
                    .ok()
                    .map(|t| (ct, t.performance.cp))
            })
            .collect();
        plots.push((
            format!(
                "harrington{}_single",
                if rotor == Harrington::Rotor1 { 1 } else { 2 }
            ),
            LinePlot::new(
                format!("{}: single rotor, fitted polar", rotor.name()),
                "C_T (-)",
                "C_Q (-)",
            )
            .with(Series::dashed(
                "measured (NACA TN 2318)",
                single.iter().map(|p| (p.ct, p.cq)).collect(),
            ))
            .with(Series::solid("coax-bemt, fitted polar", curve)),
        ));
        fits.push((rotor, f));
    }
    md.push_str(
        "## 3. Harrington coaxial rotors: predicted with the single-rotor polar, no further fitting\n\n",
    );
    md.push_str("Each measured total C_T is trimmed (torque balance) at the report's separation; the table gives predicted minus measured total C_Q, relative. Points with C_T < 1e-4 are left out (a thrust of zero cannot be trimmed to).\n\n");
    md.push_str("| rotor | coupling | points | RMS | max | mean (bias) | not converged |\n|---|---|---|---|---|---|---|\n");
    let mut per_point = Vec::new();
    for (rotor, f) in &fits {
        let mut plot = LinePlot::new(
            format!("{}: coaxial pair at Z/d = {}", rotor.name(), rotor.z_over_d()),
            "C_T total (-)",
            "C_Q total (-)",
        )
        .with(Series::dashed(
            "measured (NACA TN 2318)",
            rotor.coaxial().iter().map(|p| (p.ct, p.cq)).collect(),
        ));
        for c in CouplingOption::ALL {
            let e = harrington_coaxial(*rotor, &f.values, c, 0.5, 0.12, 0.78);
            let s = summarise(&e);
            if c == CouplingOption::PaperKt2 {
                per_point.push((*rotor, e.clone()));
            }
            md.push_str(&format!(
                "| {} | {} | {} | {:.1} % | {:.1} % | {} | {} |\n",
                rotor.name(),
                c.name(),
                s.points,
                100.0 * s.rms_relative,
                100.0 * s.max_relative,
                pct(s.mean_relative),
                s.failed
            ));
            plot = plot.with(Series::solid(
                c.name(),
                e.iter().filter_map(|p| p.predicted.map(|v| (p.x, v))).collect(),
            ));
        }
        plots.push((
            format!(
                "harrington{}_coaxial",
                if *rotor == Harrington::Rotor1 { 1 } else { 2 }
            ),
            plot,
        ));
    }
    md.push('\n');
    for (rotor, errors) in &per_point {
        md.push_str(&format!("Per point, {} (reference coupling):\n\n| C_T | C_Q measured | C_Q predicted | error |\n|---|---|---|---|\n", rotor.name()));
        for p in errors {
            md.push_str(&format!(
                "| {:.5} | {:.4e} | {} | {} |\n",
                p.x,
                p.measured,
                p.predicted.map(|v| format!("{v:.4e}")).unwrap_or("-".into()),
                opt_pct(p.relative())
            ));
        }
        md.push('\n');
    }

    // 4. T-Motor.
    md.push_str("## 4. T-Motor 28-inch pair: fixed pitch, GOE polars, each rotor against RPM\n\n");
    md.push_str("Prescribed collectives (the blade's pitch table at 0.75 R, 7.8°), no trim, Z/d = 0.162. The model's C_T and C_P do not depend on RPM (no Reynolds or Mach dependence), so it predicts thrust ∝ RPM² and power ∝ RPM³; each rotor is made dimensional with its own measured RPM. The nondimensional coupling assumes equal tip speeds: the upper rotor's RPM is about 1.3 % above the lower's, which the coupling leaves out (a thrust effect of order 2.5 %).\n\n");
    md.push_str("| rotor | thrust RMS | thrust bias | power RMS | power bias |\n|---|---|---|---|---|\n");
    let single = tmotor_single();
    let mut rowsum = |r: &TmotorComparison| {
        let (t, p) = (summarise(&r.thrust), summarise(&r.power));
        md.push_str(&format!(
            "| {} | {:.1} % | {} | {:.1} % | {} |\n",
            r.rotor,
            100.0 * t.rms_relative,
            pct(t.mean_relative),
            100.0 * p.rms_relative,
            pct(p.mean_relative)
        ));
    };
    rowsum(&single);
    let mut reference = None;
    for c in CouplingOption::ALL {
        let both = tmotor_coaxial(c, 0.5, 0.12, 0.78);
        for r in &both {
            rowsum(r);
        }
        if c == CouplingOption::PaperKt2 {
            reference = Some(both);
        }
    }
    if let Some([up, low]) = &reference {
        for (name, pick, unit) in [("thrust", 0usize, "N"), ("power", 1, "W")] {
            let series = |r: &TmotorComparison, measured: bool| {
                let v = if pick == 0 { &r.thrust } else { &r.power };
                v.iter()
                    .filter_map(|p| {
                        if measured {
                            Some((p.x, p.measured))
                        } else {
                            p.predicted.map(|y| (p.x, y))
                        }
                    })
                    .collect()
            };
            plots.push((
                format!("tmotor_{name}"),
                LinePlot::new(
                    format!("T-Motor 28-inch pair: {name} against RPM (reference coupling)"),
                    "RPM",
                    format!("{name} ({unit})"),
                )
                .with(Series::dashed("upper, measured", series(up, true)))
                .with(Series::solid("upper, coax-bemt", series(up, false)))
                .with(Series::dashed("lower, measured", series(low, true)))
                .with(Series::solid("lower, coax-bemt", series(low, false)))
                .with(Series::dashed("isolated, measured", series(&single, true)))
                .with(Series::solid("isolated, coax-bemt", series(&single, false))),
            ));
        }
    }
    md.push('\n');

    // 5. Ramasamy claims.
    md.push_str("## 5. The paper's claims for the Ramasamy rotor, against the built-in case\n\n");
    md.push_str(
        "| fig. | the paper | the model (built-in linear polar, 50 stations) | holds |\n|---|---|---|---|\n",
    );
    for c in ramasamy_claims()? {
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            c.figure,
            c.paper,
            c.model,
            if c.holds { "yes" } else { "no" }
        ));
    }
    md.push('\n');

    // 6. Calibration.
    let Some(reference_t) = reference else {
        return Err(SolveError::NonFinite {
            what: "T-Motor reference comparison".into(),
            sweeps: 0,
        });
    };
    md.push_str(
        "## 6. Calibration: A, B and K_t fitted to one rotor's coaxial data, checked on the other\n\n",
    );
    for (fit_on, check) in [
        (Harrington::Rotor1, Harrington::Rotor2),
        (Harrington::Rotor2, Harrington::Rotor1),
    ] {
        let polar = &fits
            .iter()
            .find(|(r, _)| *r == fit_on)
            .map(|(_, f)| f.values.clone())
            .unwrap_or_default();
        let c = calibrate_coupling(fit_on, polar);
        md.push_str(&format!("### Fitted on {}\n\n", fit_on.name()));
        fit_table(&mut md, &c);
        let check_polar = &fits
            .iter()
            .find(|(r, _)| *r == check)
            .map(|(_, f)| f.values.clone())
            .unwrap_or_default();
        let s = summarise(&harrington_coaxial(
            check,
            check_polar,
            CouplingOption::PaperKt2,
            c.values[0],
            c.values[1],
            c.values[2],
        ));
        let s0 = summarise(&harrington_coaxial(
            check,
            check_polar,
            CouplingOption::PaperKt2,
            0.5,
            0.12,
            0.78,
        ));
        md.push_str(&format!(
            "Checked on {} (not used in the fit): RMS C_Q error {:.1} % (bias {}, {} of {} points not converged), against {:.1} % with the paper's constants.\n\n",
            check.name(),
            100.0 * s.rms_relative,
            pct(s.mean_relative),
            s.failed,
            s.points + s.failed,
            100.0 * s0.rms_relative
        ));
        let [up, low] = tmotor_coaxial(CouplingOption::PaperKt2, c.values[0], c.values[1], c.values[2]);
        md.push_str(&format!(
            "Checked on the T-Motor pair: thrust bias upper {}, lower {}; power bias upper {}, lower {} (paper's constants: thrust {} / {}, power {} / {}).\n\n",
            pct(summarise(&up.thrust).mean_relative),
            pct(summarise(&low.thrust).mean_relative),
            pct(summarise(&up.power).mean_relative),
            pct(summarise(&low.power).mean_relative),
            pct(summarise(&reference_t[0].thrust).mean_relative),
            pct(summarise(&reference_t[1].thrust).mean_relative),
            pct(summarise(&reference_t[0].power).mean_relative),
            pct(summarise(&reference_t[1].power).mean_relative),
        ));
    }
    Ok(Report { markdown: md, plots })
}
