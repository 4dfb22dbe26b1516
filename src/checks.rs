//! Input checks shared by every layer: each names the field it rejects and
//! why ([`InputError`]). The solvers' own guards (a collective beyond ±90°
//! met inside an iteration) use the same rule as the input checks.

use crate::error::InputError;
use crate::traits::{Real, ResidualFailure};

/// Fails unless `v` is finite.
pub(crate) fn finite<T: Real>(field: &str, v: T) -> Result<T, InputError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(InputError::new(
            field,
            format!("must be a finite number, got {:?}", v.to_f64()),
        ))
    }
}

/// Fails unless `v` is finite and > 0.
pub(crate) fn positive<T: Real>(field: &str, v: T) -> Result<T, InputError> {
    finite(field, v)?;
    if v > T::zero() {
        Ok(v)
    } else {
        Err(InputError::new(field, format!("must be > 0, got {}", v.to_f64())))
    }
}

/// Rejects a non-finite climb ratio or a descent.
pub(crate) fn check_climb<T: Real>(climb: T) -> Result<(), InputError> {
    finite("climb_ratio", climb)?;
    if climb < T::zero() {
        return Err(InputError::new(
            "climb_ratio",
            format!(
                "must be ≥ 0 (hover or climb; descent is outside momentum theory), got {}",
                climb.to_f64()
            ),
        ));
    }
    Ok(())
}

/// The smallest required thrust accepted: far below any rotor in use, and
/// far above the subnormal numbers where ratios of powers stop being finite.
pub const MIN_THRUST: f64 = 1e-6;

/// Rejects a required thrust that is not finite and in [1e-6, 0.2].
pub(crate) fn check_thrust<T: Real>(ct: T) -> Result<(), InputError> {
    finite("ct", ct)?;
    if !(ct >= T::constant(MIN_THRUST)) {
        return Err(InputError::new(
            "ct",
            format!("must be ≥ {MIN_THRUST} (and > 0), got {}", ct.to_f64()),
        ));
    }
    if ct > T::constant(0.2) {
        return Err(InputError::new(
            "ct",
            format!(
                "must be ≤ 0.2 (far beyond any hovering rotor), got {}",
                ct.to_f64()
            ),
        ));
    }
    Ok(())
}

/// Rejects a separation Z/d that is not finite and ≥ 0.
pub(crate) fn check_separation<T: Real>(z_over_d: T) -> Result<(), InputError> {
    finite("z_over_d", z_over_d)?;
    if z_over_d < T::zero() {
        return Err(InputError::new(
            "z_over_d",
            format!("must be ≥ 0, got {}", z_over_d.to_f64()),
        ));
    }
    Ok(())
}

/// The collective rule: |θ_0| ≤ 90° (false for NaN).
fn collective_in_range<T: Real>(theta: T) -> bool {
    theta.abs() <= T::PI() / T::constant(2.0)
}

/// Rejects a non-finite collective or one beyond ±90°.
pub(crate) fn check_collective<T: Real>(field: &str, theta: T) -> Result<(), InputError> {
    finite(field, theta)?;
    if !collective_in_range(theta) {
        return Err(InputError::new(
            field,
            format!("must lie within ±90°, got {}°", theta.to_degrees().to_f64()),
        ));
    }
    Ok(())
}

/// The same rule met inside a solve: a residual does not exist at a
/// collective beyond ±90°.
pub(crate) fn collectives_in_range<T: Real>(collectives: &[T]) -> Result<(), ResidualFailure> {
    if collectives.iter().all(|&theta| collective_in_range(theta)) {
        Ok(())
    } else {
        Err(ResidualFailure {
            reason: "collective beyond ±90°".into(),
        })
    }
}
