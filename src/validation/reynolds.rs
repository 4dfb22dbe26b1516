//! Reynolds-scaled profile drag on Harrington's rotors:
//! c_d(α, Re) = c_d(α) (Re/Re_ref)^(−n), the exponent n fitted to rotor
//! 2's single-rotor data at its two tip speeds (262 and 392 ft/s), with
//! its standard error, and then held for every other prediction.

use super::harrington::{DragScaling, harrington_reynolds, scaled_rotor};
use super::{Harrington, PointError, data};
use crate::case::calibrate::{SMALLEST_TRIMMED_CT, ThrustPower, harrington_points};
use crate::fit::{FitResult, levenberg_marquardt};
use crate::models::{RotorGeometry, RotorSpec};
use crate::solve::SolverSettings;

/// The prior exponent where the data cannot determine n: the turbulent
/// flat plate's skin friction, c_f ∝ Re^(−1/5).
pub const PRIOR_EXPONENT: f64 = 0.2;

/// Feet per second to metres per second.
pub fn ft_s(v: f64) -> f64 {
    v * 0.3048
}

/// The reference Reynolds number of a rotor: at 0.75 R at `tip_speed_m_s`.
pub fn reference_reynolds(rotor: Harrington, tip_speed_m_s: f64) -> f64 {
    let g = RotorGeometry::new(rotor.geometry()).expect("valid geometry");
    harrington_reynolds(tip_speed_m_s, 0.75, g.chord_at(0.75))
}

/// Rotor 2's single-rotor points at 262 and 392 ft/s (tip speed m/s, point).
fn rotor2_single() -> Vec<(f64, ThrustPower)> {
    [(262.0, data::R2_SINGLE_262), (392.0, data::R2_SINGLE_392)]
        .iter()
        .flat_map(|(v, t)| harrington_points(t).into_iter().map(move |p| (ft_s(*v), p)))
        .filter(|(_, p)| p.ct >= SMALLEST_TRIMMED_CT)
        .collect()
}

/// Fits d_0, d_1, d_2 and n (a = 5.73 held) to rotor 2's single-rotor C_Q
/// at both tip speeds together, Re_ref at 0.75 R at 392 ft/s. Returns the
/// fit with the lift slope inserted first (held) and n last.
pub fn fit_reynolds_exponent() -> FitResult {
    let pts = rotor2_single();
    let spec = Harrington::Rotor2.geometry();
    let re_ref = reference_reynolds(Harrington::Rotor2, ft_s(392.0));
    let s = SolverSettings::default();
    let fit = levenberg_marquardt(
        &["cd0", "cd1", "cd2", "n"],
        &[0.0087, -0.0216, 0.4, PRIOR_EXPONENT],
        &[0.01, 0.01, 0.1, 0.1],
        pts.len(),
        |p, r| cq_residuals(&pts, &spec, [p[0], p[1], p[2]], p[3], re_ref, &s, r),
    );
    with_held_lift_slope(fit)
}

/// The residuals C_P − C_Q of a rotor with the drag polynomial `drag`
/// (a = 5.73 held) scaled by `exponent` at each point's tip speed; false
/// when a rotor cannot be built or trimmed.
fn cq_residuals(
    pts: &[(f64, ThrustPower)],
    spec: &RotorSpec<f64>,
    drag: [f64; 3],
    exponent: f64,
    re_ref: f64,
    s: &SolverSettings<f64>,
    r: &mut [f64],
) -> bool {
    let polar = [super::HARRINGTON_LIFT_SLOPE, drag[0], drag[1], drag[2]];
    for (i, (v, pt)) in pts.iter().enumerate() {
        let scaling = DragScaling {
            exponent,
            reference_reynolds: re_ref,
            tip_speed_m_s: *v,
        };
        let Some(model) = scaled_rotor(spec.clone(), &polar, Some(scaling)) else {
            return false;
        };
        match model.trim_isolated(pt.ct, 0.0, s) {
            Ok(sol) => r[i] = sol.performance.cp - pt.cq,
            Err(_) => return false,
        }
    }
    true
}

/// A fit of d_0, d_1, d_2 (and n) with the held lift slope listed first.
fn with_held_lift_slope(mut fit: FitResult) -> FitResult {
    fit.names.insert(0, "lift_slope (held)".into());
    fit.start.insert(0, super::HARRINGTON_LIFT_SLOPE);
    fit.values.insert(0, super::HARRINGTON_LIFT_SLOPE);
    fit.std_errors.insert(0, None);
    fit
}

/// Whether a fitted n is determined by the data: its standard error known
/// and below half its value (n more than two standard errors from 0), and
/// inside the physical range 0 ≤ n ≤ 1.
pub fn exponent_determined(fit: &FitResult) -> bool {
    let (n, se) = (fit.values[4], fit.std_errors[4]);
    se.is_some_and(|se| se < 0.5 * n.abs()) && (0.0..=1.0).contains(&n)
}

/// Fits d_0, d_1, d_2 (a = 5.73 held) to a rotor's single-rotor data with
/// the drag scaled by `exponent` (Re_ref at 0.75 R at the data's tip
/// speed: rotor 1 at 500 ft/s, rotor 2 both speeds with Re_ref at 392).
pub fn fit_scaled_polar(rotor: Harrington, exponent: f64) -> FitResult {
    fit_scaled_polar_at(rotor, exponent, None)
}

/// [`fit_scaled_polar`] on one tip speed's data only (`Some(ft/s)`; rotor
/// 2: 262 or 392), for predicting the other speed.
pub fn fit_scaled_polar_at(rotor: Harrington, exponent: f64, only: Option<f64>) -> FitResult {
    let pts: Vec<(f64, ThrustPower)> = match rotor {
        Harrington::Rotor1 => rotor
            .single()
            .into_iter()
            .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
            .map(|p| (ft_s(500.0), p))
            .collect(),
        Harrington::Rotor2 => rotor2_single()
            .into_iter()
            .filter(|(v, _)| only.is_none_or(|o| (ft_s(o) - v).abs() < 1e-9))
            .collect(),
    };
    let re_ref = reference_reynolds(rotor, coaxial_tip_speed(rotor));
    let spec = rotor.geometry();
    let s = SolverSettings::default();
    let fit = levenberg_marquardt(
        &["cd0", "cd1", "cd2"],
        &[0.0087, -0.0216, 0.4],
        &[0.01, 0.01, 0.1],
        pts.len(),
        |p, r| cq_residuals(&pts, &spec, [p[0], p[1], p[2]], exponent, re_ref, &s, r),
    );
    with_held_lift_slope(fit)
}

/// The tip speed of a rotor's coaxial data, m/s (rotor 1 500 ft/s, rotor
/// 2 392 ft/s).
pub fn coaxial_tip_speed(rotor: Harrington) -> f64 {
    ft_s(match rotor {
        Harrington::Rotor1 => 500.0,
        Harrington::Rotor2 => 392.0,
    })
}

/// Rotor 2's single-rotor C_Q at one tip speed predicted with a polar
/// (scaled or not): the prediction of one tip speed from the other.
pub fn rotor2_single_at(tip_speed_ft_s: f64, polar: &[f64], scaling: Option<DragScaling>) -> Vec<PointError> {
    let s = SolverSettings::default();
    let text = if tip_speed_ft_s == 262.0 {
        data::R2_SINGLE_262
    } else {
        data::R2_SINGLE_392
    };
    let model = scaled_rotor(Harrington::Rotor2.geometry(), polar, scaling);
    harrington_points(text)
        .into_iter()
        .filter(|p| p.ct >= SMALLEST_TRIMMED_CT)
        .map(|p| PointError {
            x: p.ct,
            measured: p.cq,
            predicted: model
                .as_ref()
                .and_then(|m| m.trim_isolated(p.ct, 0.0, &s).ok())
                .map(|t| t.performance.cp),
        })
        .collect()
}
