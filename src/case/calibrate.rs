//! Calibration of a case file: parameters of its coupling or polar fitted
//! to measured coaxial (C_T, C_Q) data by least squares (the `calibrate`
//! command).

use super::{AirfoilInput, CaseError, CaseFile};
use crate::error::InputError;
use crate::fit::{FitResult, levenberg_marquardt_within_uncertainty};
use serde::{Deserialize, Serialize};

/// A (C_T, C_Q) measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThrustPower {
    /// Thrust coefficient (a coaxial pair: total over one disk).
    pub ct: f64,
    /// Torque (= power) coefficient (a pair: total).
    pub cq: f64,
}

/// Rows `C_Q, C_T, ...` of a data file in the Harrington files' layout
/// (`#` comment lines and rows that do not start with two numbers skipped).
pub fn harrington_points(text: &str) -> Vec<ThrustPower> {
    text.lines()
        .filter(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| {
            let mut f = l.split(',').map(|s| s.trim().parse::<f64>());
            match (f.next(), f.next()) {
                (Some(Ok(cq)), Some(Ok(ct))) => Some(ThrustPower { ct, cq }),
                _ => None,
            }
        })
        .collect()
}

/// Points below this C_T are left out of trims (C_T = 0 cannot be trimmed
/// to a thrust; it is the profile-power point).
pub const SMALLEST_TRIMMED_CT: f64 = 1e-4;

/// Bounds on (A, B, K_t) in a calibration.
pub const COUPLING_BOX: [(f64, f64); 3] = [(0.0, 1.0), (0.0, 1.0), (0.6, 1.0)];

/// A parameter `calibrate` can fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CalibrationParameter {
    /// Lower-on-upper constant A (eq. 18).
    A,
    /// Upper-on-lower constant B (eq. 19).
    B,
    /// Far-wake contraction K_t.
    Kt,
    /// Lift slope of the linear polar (both rotors).
    LiftSlope,
    /// c_d's d_0 (both rotors).
    Cd0,
    /// c_d's d_1.
    Cd1,
    /// c_d's d_2.
    Cd2,
}

impl CalibrationParameter {
    /// From its name in `--params`.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name.trim() {
            "a" => Self::A,
            "b" => Self::B,
            "kt" => Self::Kt,
            "lift_slope" => Self::LiftSlope,
            "cd0" => Self::Cd0,
            "cd1" => Self::Cd1,
            "cd2" => Self::Cd2,
            _ => return None,
        })
    }
    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Self::A => "a",
            Self::B => "b",
            Self::Kt => "kt",
            Self::LiftSlope => "lift_slope",
            Self::Cd0 => "cd0",
            Self::Cd1 => "cd1",
            Self::Cd2 => "cd2",
        }
    }
    /// (typical size, lower bound, upper bound).
    fn scale_and_bounds(self) -> (f64, f64, f64) {
        match self {
            Self::A => (0.1, COUPLING_BOX[0].0, COUPLING_BOX[0].1),
            Self::B => (0.1, COUPLING_BOX[1].0, COUPLING_BOX[1].1),
            Self::Kt => (0.1, COUPLING_BOX[2].0, COUPLING_BOX[2].1),
            Self::LiftSlope => (1.0, 1.0, 10.0),
            Self::Cd0 => (0.01, -1.0, 1.0),
            Self::Cd1 => (0.01, -10.0, 10.0),
            Self::Cd2 => (0.1, -10.0, 10.0),
        }
    }
}

fn airfoils(file: &mut CaseFile) -> Vec<&mut AirfoilInput> {
    let mut v = vec![];
    if let Some(a) = file.rotor.airfoil.as_mut() {
        v.push(a);
    }
    for t in [file.upper.as_mut(), file.lower.as_mut()].into_iter().flatten() {
        if let Some(a) = t.airfoil.as_mut() {
            v.push(a);
        }
    }
    v
}

fn get(file: &mut CaseFile, p: CalibrationParameter) -> Result<f64, CaseError> {
    let c = &file.coupling;
    Ok(match p {
        CalibrationParameter::A => c.a.unwrap_or(0.5),
        CalibrationParameter::B => c.b.unwrap_or(0.12),
        CalibrationParameter::Kt => c.kt.unwrap_or(0.78),
        _ => match airfoils(file).into_iter().next() {
            Some(AirfoilInput::Linear { lift_slope, cd, .. }) => match p {
                CalibrationParameter::LiftSlope => *lift_slope,
                CalibrationParameter::Cd0 => cd[0],
                CalibrationParameter::Cd1 => cd[1],
                _ => cd[2],
            },
            _ => {
                return Err(InputError::new(
                    "rotor.airfoil",
                    format!("`{}` can only be calibrated on a linear polar", p.name()),
                )
                .into());
            }
        },
    })
}

fn set(file: &mut CaseFile, p: CalibrationParameter, v: f64) {
    match p {
        CalibrationParameter::A => file.coupling.a = Some(v),
        CalibrationParameter::B => file.coupling.b = Some(v),
        CalibrationParameter::Kt => file.coupling.kt = Some(v),
        _ => {
            for a in airfoils(file) {
                if let AirfoilInput::Linear { lift_slope, cd, .. } = a {
                    match p {
                        CalibrationParameter::LiftSlope => *lift_slope = v,
                        CalibrationParameter::Cd0 => cd[0] = v,
                        CalibrationParameter::Cd1 => cd[1] = v,
                        _ => cd[2] = v,
                    }
                }
            }
        }
    }
}

/// Fits `params` of a case so that its pair, trimmed at each measured total
/// C_T at the case's first Z/d, matches the measured total C_Q (least
/// squares, standard errors from the Jacobian). Returns the fit and the
/// case file with the fitted values.
pub fn calibrate_case(
    file: &CaseFile,
    dir: Option<&std::path::Path>,
    data: &[ThrustPower],
    params: &[CalibrationParameter],
) -> Result<(FitResult, CaseFile), CaseError> {
    let pts: Vec<ThrustPower> = data
        .iter()
        .copied()
        .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
        .collect();
    if pts.len() <= params.len() {
        return Err(InputError::new(
            "data",
            format!(
                "needs more points with C_T ≥ {SMALLEST_TRIMMED_CT} ({}) than parameters ({})",
                pts.len(),
                params.len()
            ),
        )
        .into());
    }
    let mut work = file.clone();
    let start: Vec<f64> = params
        .iter()
        .map(|&p| get(&mut work, p))
        .collect::<Result<_, _>>()?;
    let base = file.build_in(dir)?;
    let z = base.z_over_d[0];
    let mut settings = base.settings;
    settings.coupling.max_sweeps = settings.coupling.max_sweeps.min(200);
    let names: Vec<&str> = params.iter().map(|p| p.name()).collect();
    let scale: Vec<f64> = params.iter().map(|p| p.scale_and_bounds().0).collect();
    let fit = levenberg_marquardt_within_uncertainty(&names, &start, &scale, pts.len(), |v, r| {
        for (&p, &x) in params.iter().zip(v) {
            let (_, lo, hi) = p.scale_and_bounds();
            if !(x >= lo && x <= hi) {
                return false;
            }
            set(&mut work, p, x);
        }
        let Ok(case) = work.build_in(dir) else {
            return false;
        };
        for (i, pt) in pts.iter().enumerate() {
            match case.coaxial.trim(pt.ct, z, case.climb_ratio, &settings) {
                Ok(t) => r[i] = t.solution.upper.cp + t.solution.lower.cp - pt.cq,
                Err(_) => return false,
            }
        }
        true
    });
    let mut fitted = file.clone();
    for (&p, &x) in params.iter().zip(&fit.values) {
        set(&mut fitted, p, x);
    }
    Ok((fit, fitted))
}
