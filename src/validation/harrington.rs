//! Harrington's rotors (NACA TN 2318): polars fitted to the single-rotor
//! data, the coaxial pairs predicted with them, and the coupling calibrated
//! to one rotor's coaxial data.

use super::{PointError, data};
use crate::case::calibrate::{COUPLING_BOX, SMALLEST_TRIMMED_CT, ThrustPower, harrington_points};
use crate::fit::{FitResult, levenberg_marquardt, levenberg_marquardt_within_uncertainty};
use crate::inflow::{
    BiotSavartCoupling, CoplanarCoupling, IndependentCoupling, LeishmanCoupling, PaperCoupling,
    UpperPrefactor, VortexCoupling,
};
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist,
    reynolds_drag_factor,
};
use crate::solve::SolverSettings;
use crate::traits::CoaxialCoupling;
use crate::wake::Landgrebe;
use serde::{Deserialize, Serialize};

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

pub(super) fn linear_rotor(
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
/// (contract §5). With `fit_slope` the lift slope is fitted too (parameters a,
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
        // Four parameters C_Q(C_T) barely tells apart: stop when a step is
        // negligible against their uncertainty, not at the iteration cap.
        let mut residual = residual;
        levenberg_marquardt_within_uncertainty(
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
    /// Leishman's one-way model.
    Leishman,
    /// Both rotors in one plane.
    Coplanar,
    /// The two-way vortex-theory coupling (no empirical constant).
    Vortex,
    /// The vortex coupling seen off the axis by Biot-Savart.
    BiotSavart,
}

impl CouplingOption {
    /// All options.
    pub const ALL: [CouplingOption; 7] = [
        Self::PaperKt2,
        Self::PaperKl2,
        Self::Independent,
        Self::Leishman,
        Self::Coplanar,
        Self::Vortex,
        Self::BiotSavart,
    ];
    /// Whether the model has constants a calibration can fit (A, B, K_t).
    pub fn has_constants(self) -> bool {
        matches!(self, Self::PaperKt2 | Self::PaperKl2)
    }
    /// Name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::PaperKt2 => "paper, kt2 (reference)",
            Self::PaperKl2 => "paper, kl2 (literal print)",
            Self::Independent => "independent rotors",
            Self::Leishman => "leishman (one-way)",
            Self::Coplanar => "coplanar",
            Self::Vortex => "vortex (two-way, no constant)",
            Self::BiotSavart => "biot-savart (off-axis, no constant)",
        }
    }
    pub(super) fn model(self, a: f64, b: f64) -> Box<dyn CoaxialCoupling<f64>> {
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
            Self::Leishman => Box::new(LeishmanCoupling),
            Self::Coplanar => Box::new(CoplanarCoupling),
            Self::Vortex => Box::new(VortexCoupling),
            Self::BiotSavart => Box::new(BiotSavartCoupling),
        }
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
    scaling: Option<DragScaling>,
) -> Option<HarringtonPair> {
    let r = scaled_rotor(rotor.geometry(), polar, scaling)?;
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
    harrington_coaxial_scaled(rotor, polar, coupling, [a, b, kt], None)
}

/// [`harrington_coaxial`] with the polar's drag Reynolds-scaled (or not).
pub fn harrington_coaxial_scaled(
    rotor: Harrington,
    polar: &[f64],
    coupling: CouplingOption,
    [a, b, kt]: [f64; 3],
    scaling: Option<DragScaling>,
) -> Vec<PointError> {
    let s = SolverSettings::default();
    let pair = harrington_pair(rotor, polar, coupling, a, b, kt, scaling);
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

/// Calibrates A, B and K_t of a coupling with constants (the paper's, with
/// either prefactor) to a rotor's coaxial C_Q data, with its single-rotor
/// polar held fixed.
pub fn calibrate_coupling(rotor: Harrington, polar: &[f64], coupling: CouplingOption) -> FitResult {
    let pts: Vec<ThrustPower> = rotor
        .coaxial()
        .into_iter()
        .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
        .collect();
    let s = SolverSettings::default();
    let mut s = s;
    s.coupling.max_sweeps = 200;
    // A, B and K_t are poorly determined by one rotor's C_Q (standard errors
    // of the order of the values): stop when a step is negligible against
    // that uncertainty, as `calibrate` does, instead of running along the
    // flat valley to the iteration cap (where the end point moved with any
    // rounding change).
    levenberg_marquardt_within_uncertainty(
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
            let Some(pair) = harrington_pair(rotor, polar, coupling, p[0], p[1], p[2], None) else {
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

/// Harrington's rotor radius, 12.5 ft, in metres.
pub const HARRINGTON_RADIUS_M: f64 = 3.81;
/// Air density and viscosity taken for Harrington's tests (sea-level
/// standard; the report's test-day values are not in the digitized data).
/// They set Re_ref only: the fit depends on Re ratios.
pub const HARRINGTON_AIR: (f64, f64) = (1.225, 1.81e-5);
/// A drag scaling: exponent n, reference Reynolds number, and the tip
/// speed at which the rotor runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DragScaling {
    /// n.
    pub exponent: f64,
    /// Re_ref.
    pub reference_reynolds: f64,
    /// Tip speed ΩR, m/s.
    pub tip_speed_m_s: f64,
}

/// A station's Reynolds number ρ ΩR r c R / μ on a Harrington rotor.
pub fn harrington_reynolds(tip_speed_m_s: f64, r: f64, chord: f64) -> f64 {
    let (rho, mu) = HARRINGTON_AIR;
    rho * tip_speed_m_s * r * chord * HARRINGTON_RADIUS_M / mu
}

/// The linear-polar rotor `p` = [a, d_0, d_1, d_2] with its drag scaled at
/// each station's Reynolds number, or unscaled without `scaling`.
pub(super) fn scaled_rotor(
    spec: RotorSpec<f64>,
    p: &[f64],
    scaling: Option<DragScaling>,
) -> Option<RotorModel<f64, LinearPolar<f64>, PrandtlTipLoss>> {
    let Some(s) = scaling else {
        return linear_rotor(spec, p);
    };
    let polar = LinearPolar::new(p[0], [p[1], p[2], p[3]]).ok()?;
    let geometry = RotorGeometry::new(spec).ok()?;
    let grid = geometry.grid();
    let sections = grid
        .r
        .iter()
        .map(|&r| {
            let re = harrington_reynolds(s.tip_speed_m_s, r, geometry.chord_at(r));
            let factor = reynolds_drag_factor(re, s.reference_reynolds, s.exponent);
            (r - 0.5 * grid.dr, polar.with_drag_scaled(factor))
        })
        .collect();
    RotorModel::with_sections(geometry, sections, PrandtlTipLoss).ok()
}
