//! Validation against measured and peer-computed data (`validation/data/`,
//! embedded here so that `coax-bemt validate` runs anywhere). Each function
//! returns its table as data; [`report`] turns them into Markdown and plots.
//! Nothing is tuned to the coaxial data except by `calibrate`, which says so.
//!
//! Feature `validation` (on with the default `cli` feature): a front end
//! of the library, not needed to embed it. The case-file calibration the
//! `calibrate` command runs lives in [`crate::case::calibrate`] and is
//! re-exported here.

mod ccblade;
mod claims;
pub mod data;
mod harrington;
mod markdown;
mod matrix;
mod reynolds;
mod tmotor;

pub use crate::case::calibrate::{
    COUPLING_BOX, CalibrationParameter, SMALLEST_TRIMMED_CT, ThrustPower, calibrate_case, harrington_points,
};
pub use ccblade::{PeerRow, ccblade_crosscheck, ccblade_rotor};
pub use claims::{Claim, ramasamy_claims};
pub use harrington::{
    CouplingOption, HARRINGTON_LIFT_SLOPE, Harrington, calibrate_coupling, fit_single_polar,
    harrington_coaxial, harrington_coaxial_scaled,
};
pub use harrington::{DragScaling, HARRINGTON_AIR, HARRINGTON_RADIUS_M, harrington_reynolds};
pub use markdown::{Report, report};
pub use matrix::{MatrixRow, leave_one_rotor_out, validation_matrix};
pub use reynolds::{
    PRIOR_EXPONENT, coaxial_tip_speed, exponent_determined, fit_reynolds_exponent, fit_scaled_polar,
    fit_scaled_polar_at, ft_s, reference_reynolds, rotor2_single_at,
};
pub use tmotor::{
    RotorMeasurement, SpeedTrimRow, TMOTOR_DENSITY, TMOTOR_RADIUS, TmotorComparison, TmotorPair,
    tmotor_coaxial, tmotor_pair, tmotor_pair_measurements, tmotor_rotor, tmotor_single, tmotor_speed_trims,
};

use serde::{Deserialize, Serialize};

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
