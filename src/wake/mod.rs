//! Wake-contraction models: K_u, the upper rotor's slipstream radius at the
//! lower rotor's plane; and the Biot-Savart kernels of axisymmetric vortex
//! wakes (rings and semi-infinite cylinders, `vortex_tube`).

mod vortex_tube;

pub use vortex_tube::{
    bulirsch_cel, carlson_rc, carlson_rd, carlson_rf, carlson_rj, elliptic_e, elliptic_k, elliptic_pi,
    ring_axial_velocity, tube_axial_velocity,
};

use crate::checks::positive;
use crate::error::InputError;
use crate::traits::{Real, Tangent, WakeContraction, WakeInput, WakeSlopes};
use serde::{Deserialize, Serialize};

/// A contraction that does not depend on separation or thrust.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ConstantContraction<T>(pub T);

impl<T: Real> ConstantContraction<T> {
    /// A validated constant contraction (finite, > 0).
    pub fn new(k: T) -> Result<Self, InputError> {
        positive("coupling.wake.constant", k).map(Self)
    }
}

impl<T: Real> WakeContraction<T> for ConstantContraction<T> {
    fn upper_to_lower_contraction(&self, _input: &WakeInput<T>) -> T {
        self.0
    }
    fn contraction_slopes(&self, _input: &WakeInput<T>) -> WakeSlopes<T> {
        WakeSlopes {
            thrust: T::zero(),
            twist_deg: T::zero(),
        }
    }
}

/// The ideal-momentum contraction of an actuator disk's slipstream: with
/// the axial velocity of a uniformly loaded vortex cylinder,
/// v(ζ) = v_i (1 + ζ/√(1 + ζ²)), ζ = Z/R, continuity gives
/// K_u = √(1 / (1 + ζ/√(1 + ζ²))): 1 at the disk, 1/√2 far downstream.
/// Independent of thrust.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct IdealContraction;

/// K_u = (1 + ζ/√(1 + ζ²))^(−1/2), ζ = Z/R ≥ 0.
pub fn ideal_contraction<T: Real>(z_over_r: T) -> T {
    let z = z_over_r.max(T::zero());
    (T::one() / (T::one() + z / (T::one() + z * z).sqrt())).sqrt()
}

impl<T: Real> WakeContraction<T> for IdealContraction {
    fn upper_to_lower_contraction(&self, input: &WakeInput<T>) -> T {
        ideal_contraction(input.separation_over_radius)
    }
    fn contraction_slopes(&self, _input: &WakeInput<T>) -> WakeSlopes<T> {
        WakeSlopes {
            thrust: T::zero(),
            twist_deg: T::zero(),
        }
    }
}

/// Landgrebe's prescribed tip-vortex geometry (eqs. 20-21, contract §7). The
/// asymptotic radius (the paper's second `A`, 0.78) is `asymptotic_radius`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Landgrebe<T> {
    /// Far-wake tip radius of eq. 21 (0.78).
    pub asymptotic_radius: T,
}

impl<T: Real> Default for Landgrebe<T> {
    fn default() -> Self {
        Self {
            asymptotic_radius: T::constant(0.78),
        }
    }
}

/// Axial rate of the tip vortex before the first blade passage (eq. 20):
/// k_1 = −0.25 (C_T/σ + 0.001 θ_tw).
pub fn landgrebe_k1<T: Real>(ct: T, solidity: T, twist_deg: T) -> T {
    -T::constant(0.25) * (ct / solidity + T::constant(0.001) * twist_deg)
}

/// Axial rate after the first blade passage (eq. 20):
/// k_2 = −(1.41 + 0.0141 θ_tw) √(C_T/2).
pub fn landgrebe_k2<T: Real>(ct: T, twist_deg: T) -> T {
    -(T::constant(1.41) + T::constant(0.0141) * twist_deg) * (ct / T::constant(2.0)).sqrt()
}

/// Contraction rate Λ = 0.145 + 27 C_T (eq. 21).
pub fn landgrebe_rate<T: Real>(ct: T) -> T {
    T::constant(0.145) + T::constant(27.0) * ct
}

/// The wake age ψ at which the tip vortex has descended `z_over_r` (eq. 20
/// inverted, contract §7); `None` when it never gets there (a rate is zero).
pub fn landgrebe_wake_age<T: Real>(z_over_r: T, k1: T, k2: T, blades: T) -> Option<T> {
    let (k1, k2) = (k1.abs(), k2.abs());
    if !(z_over_r > T::zero()) {
        return Some(T::zero());
    }
    let psi_b = T::constant(2.0) * T::PI() / blades;
    if !(k1 > T::zero()) {
        return None;
    }
    if z_over_r <= k1 * psi_b {
        return Some(z_over_r / k1);
    }
    if !(k2 > T::zero()) {
        return None;
    }
    Some(psi_b + (z_over_r - k1 * psi_b) / k2)
}

/// The contracted tip radius at wake age ψ (eq. 21):
/// r_tip = A_L + (1 − A_L) exp(−Λ ψ), A_L the asymptotic radius.
pub fn landgrebe_radius<T: Real>(asymptotic: T, rate: T, wake_age: Option<T>) -> T {
    match wake_age {
        Some(psi) => asymptotic + (T::one() - asymptotic) * (-rate * psi).exp(),
        None => asymptotic,
    }
}

impl<T: Real> WakeContraction<T> for Landgrebe<T> {
    /// K_u = r_tip(ψ) with ψ from the separation (contract §7). A negative thrust
    /// iterate is treated as zero thrust (the formulas need C_T ≥ 0).
    fn upper_to_lower_contraction(&self, w: &WakeInput<T>) -> T {
        let ct = w.upper_thrust.max(T::zero());
        let k1 = landgrebe_k1(ct, w.upper_solidity, w.upper_twist_deg);
        let k2 = landgrebe_k2(ct, w.upper_twist_deg);
        let psi = landgrebe_wake_age(w.separation_over_radius, k1, k2, w.upper_blades);
        landgrebe_radius(self.asymptotic_radius, landgrebe_rate(ct), psi)
    }

    /// Exact, by running eqs. 20-21 in [`Tangent`] numbers.
    fn contraction_slopes(&self, w: &WakeInput<T>) -> WakeSlopes<T> {
        let lifted = Landgrebe {
            asymptotic_radius: Tangent::constant(self.asymptotic_radius),
        };
        let c = Tangent::constant;
        let at = |thrust: bool| {
            lifted
                .upper_to_lower_contraction(&WakeInput {
                    separation_over_radius: c(w.separation_over_radius),
                    upper_thrust: Tangent::seeded(w.upper_thrust, thrust),
                    upper_solidity: c(w.upper_solidity),
                    upper_twist_deg: Tangent::seeded(w.upper_twist_deg, !thrust),
                    upper_blades: c(w.upper_blades),
                })
                .slope
        };
        WakeSlopes {
            thrust: at(true),
            twist_deg: at(false),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(z_over_d: f64, ct: f64) -> WakeInput<f64> {
        WakeInput {
            separation_over_radius: 2.0 * z_over_d,
            upper_thrust: ct,
            upper_solidity: 0.084,
            upper_twist_deg: 0.0,
            upper_blades: 3.0,
        }
    }

    fn ku(z_over_d: f64, ct: f64) -> f64 {
        Landgrebe::default().upper_to_lower_contraction(&input(z_over_d, ct))
    }

    #[test]
    fn one_at_zero_separation_and_asymptote_far_away() {
        assert_eq!(ku(0.0, 0.007), 1.0);
        assert!((ku(1e4, 0.007) - 0.78).abs() < 1e-12);
        assert_eq!(ku(0.5, 0.0), 0.78);
    }

    #[test]
    fn monotone_in_separation() {
        let mut last = 1.0;
        for i in 1..400 {
            let k = ku(i as f64 * 0.01, 0.007);
            assert!(k < last && k > 0.78);
            last = k;
        }
    }

    #[test]
    fn hand_evaluations_on_both_branches() {
        // σ = 0.084, θ_tw = 0, N_b = 3, C_T = 0.007: first blade passage at
        // ψ_b = 2π/3, |k1| = 0.25 · 0.007/0.084, z_b = |k1| ψ_b ≈ 0.04363.
        let (ct, sigma) = (0.007_f64, 0.084_f64);
        let k1 = 0.25 * ct / sigma;
        let k2 = 1.41 * (ct / 2.0).sqrt();
        let lam = 0.145 + 27.0 * ct;
        let psi_b = 2.0 * std::f64::consts::PI / 3.0;
        // Branch 1: Z/d = 0.01 → Z/R = 0.02 < z_b.
        let psi = 0.02 / k1;
        assert!(psi < psi_b);
        let expect = 0.78 + 0.22 * (-lam * psi).exp();
        assert!((ku(0.01, ct) - expect).abs() < 1e-14);
        // Branch 2: Z/d = 0.25 and 1.0.
        for zd in [0.25, 1.0] {
            let psi = psi_b + (2.0 * zd - k1 * psi_b) / k2;
            let expect = 0.78 + 0.22 * (-lam * psi).exp();
            assert!((ku(zd, ct) - expect).abs() < 1e-14, "{zd}");
        }
        // A hand number: Z/d = 0.25 → ψ = 2.0944 + (0.5 − 0.043633)/0.083417
        // = 7.5653, Λ = 0.334, K_u = 0.78 + 0.22 e^{−2.5268} = 0.79758.
        let k = ku(0.25, ct);
        assert!((k - 0.797_58).abs() < 5e-6, "{k}");
    }

    #[test]
    fn ideal_contraction_limits_and_a_hand_value() {
        assert_eq!(ideal_contraction(0.0_f64), 1.0);
        assert!((ideal_contraction(1e8_f64) - 0.5_f64.sqrt()).abs() < 1e-12);
        // ζ = 1: √(1/(1 + 1/√2)) = 0.765367.
        assert!((ideal_contraction(1.0_f64) - 0.765_366_864_7).abs() < 1e-9);
        let mut last = 1.0;
        for i in 1..100 {
            let k = ideal_contraction(i as f64 * 0.05);
            assert!(k < last);
            last = k;
        }
    }

    #[test]
    fn constant_is_constant() {
        let c = ConstantContraction::new(0.85).unwrap();
        assert_eq!(c.upper_to_lower_contraction(&input(0.3, 0.01)), 0.85);
        assert!(ConstantContraction::new(0.0).is_err());
        assert!(ConstantContraction::new(f64::NAN).is_err());
    }
}
