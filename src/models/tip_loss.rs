//! Tip-loss models (contract §4).

use crate::traits::kernels::LANES;
use crate::traits::{Real, Tangent, TipLoss, TipLossInput};
use serde::{Deserialize, Serialize};

/// No tip loss: F = 1.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NoTipLoss;

impl<T: Real> TipLoss<T> for NoTipLoss {
    fn factor(&self, _input: &TipLossInput<T>) -> T {
        T::one()
    }
    fn is_constant(&self) -> bool {
        true
    }
}

/// Prandtl's tip loss: F = (2/π) arccos(exp(−f)),
/// f = (N_b/2)(r_tip − r)/(r |φ|), φ = λ/r (contract §4).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PrandtlTipLoss;

/// Beyond this exponent, exp(−f) < 2e-22 and F = 1 to every precision; the
/// cut also keeps F defined at φ = 0 (the formula's limit, contract §4).
const PRANDTL_EXPONENT_CUT: f64 = 50.0;

/// Smallest F returned, so that T/F stays finite at a station on the tip.
const PRANDTL_FLOOR: f64 = 1e-6;

/// Prandtl's exponent times |λ|: (N_b/2)(r_tip − r), contract §4.
fn prandtl_exponent_numerator<T: Real>(blades: T, tip_radius: T, r: T) -> T {
    T::constant(0.5) * blades * (tip_radius - r)
}

/// Prandtl's exponent f = num/|λ| (num the exponent times |λ|), or
/// `Err(F)` where the formula's limits fix the factor: the floor where
/// num ≤ 0 (a station on the tip), 1 beyond the exponent cut (including
/// λ = 0, contract §4).
fn prandtl_exponent<T: Real>(num: T, inflow: T) -> Result<T, T> {
    let phi_r = inflow.abs(); // r |φ| = |λ|
    if !(num > T::zero()) {
        return Err(T::constant(PRANDTL_FLOOR));
    }
    if !(phi_r * T::constant(PRANDTL_EXPONENT_CUT) > num) {
        return Err(T::one());
    }
    Ok(num / phi_r)
}

/// Prandtl's factor from arccos(e^{−f}) ([`Real::decay_arccos`]):
/// (2/π) arccos(u).
fn prandtl_factor_from_arccos<T: Real>(arccos: T) -> T {
    T::constant(2.0) / T::PI() * arccos
}

/// Prandtl's factor at `num` and `inflow` ([`prandtl_exponent`]), held at
/// the floor.
fn prandtl_factor<T: Real>(num: T, inflow: T) -> T {
    match prandtl_exponent(num, inflow) {
        Ok(f) => prandtl_factor_from_arccos(f.decay_arccos().1).max(T::constant(PRANDTL_FLOOR)),
        Err(fixed) => fixed,
    }
}

impl<T: Real> TipLoss<T> for PrandtlTipLoss {
    fn factor(&self, input: &TipLossInput<T>) -> T {
        let num = prandtl_exponent_numerator(input.blades, input.tip_radius, input.r);
        prandtl_factor(num, input.inflow)
    }
    fn inflow_slope(&self, input: &TipLossInput<T>) -> T {
        self.factor_and_slope(input).1
    }
    /// The lanes' exponents first, then their decays and arc cosines as one
    /// batch ([`Real::arccos_of_decay_lanes`]; a lane whose factor the limits
    /// fix takes its fixed value and no exponential), so that each lane's
    /// factor is bit for bit [`TipLoss::factor`]'s.
    fn factor_lanes(&self, inputs: &[TipLossInput<T>; LANES], active: &[bool; LANES], out: &mut [T; LANES]) {
        let mut exponents = [T::one(); LANES];
        let mut needed = [false; LANES];
        for k in 0..LANES {
            if active[k] {
                let i = &inputs[k];
                let num = prandtl_exponent_numerator(i.blades, i.tip_radius, i.r);
                match prandtl_exponent(num, i.inflow) {
                    Ok(f) => (exponents[k], needed[k]) = (f, true),
                    Err(v) => out[k] = v,
                }
            }
        }
        let mut arccos = [T::zero(); LANES];
        T::arccos_of_decay_lanes(&exponents, &needed, &mut arccos);
        for k in 0..LANES {
            if needed[k] {
                out[k] = prandtl_factor_from_arccos(arccos[k]).max(T::constant(PRANDTL_FLOOR));
            }
        }
    }
    fn factor_and_slope(&self, input: &TipLossInput<T>) -> (T, T) {
        let num = prandtl_exponent_numerator(input.blades, input.tip_radius, input.r);
        let f = match prandtl_exponent(num, input.inflow) {
            Ok(f) => f,
            Err(fixed) => return (fixed, T::zero()),
        };
        let (u, arccos) = f.decay_arccos();
        let factor = prandtl_factor_from_arccos(arccos);
        if !(factor > T::constant(PRANDTL_FLOOR)) {
            return (T::constant(PRANDTL_FLOOR), T::zero());
        }
        (factor, prandtl_slope(u, f, input.inflow))
    }
    /// As [`TipLoss::factor_lanes`]: the exponents, then one batch of
    /// decays and arc cosines, then each lane's factor and slope as
    /// [`TipLoss::factor_and_slope`] forms them.
    fn factor_and_slope_lanes(
        &self,
        inputs: &[TipLossInput<T>; LANES],
        count: usize,
        out: &mut [(T, T); LANES],
    ) {
        let mut exponents = [T::one(); LANES];
        let mut needed = [false; LANES];
        for k in 0..count.min(LANES) {
            let i = &inputs[k];
            let num = prandtl_exponent_numerator(i.blades, i.tip_radius, i.r);
            match prandtl_exponent(num, i.inflow) {
                Ok(f) => (exponents[k], needed[k]) = (f, true),
                Err(v) => out[k] = (v, T::zero()),
            }
        }
        let (u, arccos) = T::decay_arccos_lanes(&exponents, &needed);
        for k in 0..LANES {
            if needed[k] {
                let factor = prandtl_factor_from_arccos(arccos[k]);
                out[k] = if factor > T::constant(PRANDTL_FLOOR) {
                    (factor, prandtl_slope(u[k], exponents[k], inputs[k].inflow))
                } else {
                    (T::constant(PRANDTL_FLOOR), T::zero())
                };
            }
        }
    }
}

/// ∂F/∂λ of Prandtl's factor from u = e^{−f} and f = c/|λ|:
/// dF/dλ = (2/π) (−1/√(1 − u²)) du/dλ, du/dλ = u f sgn(λ)/|λ| = u f/λ.
fn prandtl_slope<T: Real>(u: T, f: T, inflow: T) -> T {
    -T::constant(2.0) / T::PI() * u * f / (inflow * (T::one() - u * u).sqrt())
}

/// A tip-loss input in [`Tangent`] numbers with λ seeded (for ∂F/∂λ).
fn seeded_inflow<T: Real>(input: &TipLossInput<T>) -> TipLossInput<Tangent<T>> {
    let c = Tangent::constant;
    TipLossInput {
        r: c(input.r),
        inflow: Tangent::variable(input.inflow),
        blades: c(input.blades),
        root_radius: c(input.root_radius),
        tip_radius: c(input.tip_radius),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(r: f64, inflow: f64) -> TipLossInput<f64> {
        TipLossInput {
            r,
            inflow,
            blades: 3.0,
            root_radius: 0.2,
            tip_radius: 1.0,
        }
    }

    #[test]
    fn prandtl_by_hand() {
        // f = 1.5 · 0.1 / 0.05 = 3; F = (2/π) acos(e^-3).
        let f = PrandtlTipLoss.factor(&input(0.9, 0.05));
        let expect = 2.0 / std::f64::consts::PI * (-3.0_f64).exp().acos();
        assert!((f - expect).abs() < 1e-15);
    }

    #[test]
    fn prandtl_is_even_in_inflow_and_one_at_zero_inflow() {
        let a = PrandtlTipLoss.factor(&input(0.95, 0.04));
        let b = PrandtlTipLoss.factor(&input(0.95, -0.04));
        assert_eq!(a, b);
        assert_eq!(PrandtlTipLoss.factor(&input(0.95, 0.0)), 1.0);
        // f = 1.5 · 0.7 / 0.05 = 21: F = 1 − (2/π) e^{−21} to first order.
        let inboard = PrandtlTipLoss.factor(&input(0.3, 0.05));
        assert!((inboard - (1.0 - 2.0 / std::f64::consts::PI * (-21.0_f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn factor_and_slope_is_factor_and_inflow_slope() {
        for (r, inflow) in [(0.3, 0.05), (0.9, 0.05), (0.99, -0.02), (1.0, 0.05), (0.5, 0.0)] {
            let i = input(r, inflow);
            for model in [&PrandtlTipLoss as &dyn TipLoss<f64>, &PrandtlTipRootLoss] {
                let (f, d) = model.factor_and_slope(&i);
                assert_eq!(f, model.factor(&i));
                assert_eq!(d, model.inflow_slope(&i));
            }
        }
    }

    #[test]
    fn prandtl_closed_form_slope_is_the_dual_number_slope() {
        // The closed-form ∂F/∂λ against F evaluated in tangent numbers
        // (an independent differentiation of the same formula), including
        // negative inflow, and zero where F is cut to 1.
        for (r, inflow) in [(0.3, 0.05), (0.9, 0.05), (0.99, -0.02), (0.97, 0.2), (0.6, 0.011)] {
            let i = input(r, inflow);
            let (f, d) = PrandtlTipLoss.factor_and_slope(&i);
            let dual = PrandtlTipLoss.factor(&seeded_inflow(&i));
            assert_eq!(f, dual.value);
            assert!(
                (d - dual.slope).abs() <= 1e-12 * dual.slope.abs(),
                "{d} vs {}",
                dual.slope
            );
        }
        assert_eq!(PrandtlTipLoss.factor_and_slope(&input(0.5, 1e-4)), (1.0, 0.0));
    }

    #[test]
    fn lanes_are_the_one_station_results_exactly() {
        // Two batches: inboard and outboard stations, the cut (λ = 0, far
        // inboard), the floor's neighbourhood (r = 1) and upwash; in the
        // second, only some lanes active or counted.
        let cases = [
            [
                (0.3, 0.05),
                (0.9, 0.05),
                (0.99, -0.02),
                (1.0, 0.05),
                (0.5, 0.0),
                (0.97, 0.2),
                (0.6, 0.011),
                (0.5, 1e-4),
            ],
            [
                (0.999, 0.3),
                (0.95, 0.04),
                (0.95, -0.04),
                (0.2, 0.01),
                (0.99, 0.001),
                (0.7, 0.5),
                (0.8, 0.05),
                (0.9, 0.02),
            ],
        ];
        for (batch, pairs) in cases.iter().enumerate() {
            // The listed pairs repeated to fill the batch.
            let inputs: [TipLossInput<f64>; LANES] = std::array::from_fn(|k| {
                let (r, l) = pairs[k % pairs.len()];
                input(r, l)
            });
            let active: [bool; LANES] = std::array::from_fn(|k| batch == 0 || k % 3 != 1);
            let mut out = [-1.0; LANES];
            PrandtlTipLoss.factor_lanes(&inputs, &active, &mut out);
            let count = if batch == 0 { LANES } else { 5 };
            let mut with_slope = [(-1.0, -1.0); LANES];
            PrandtlTipLoss.factor_and_slope_lanes(&inputs, count, &mut with_slope);
            for k in 0..LANES {
                let alone = PrandtlTipLoss.factor(&inputs[k]);
                let expect = if active[k] { alone } else { -1.0 };
                assert_eq!(out[k].to_bits(), expect.to_bits(), "lane {k}");
                let expect = if k < count {
                    PrandtlTipLoss.factor_and_slope(&inputs[k])
                } else {
                    (-1.0, -1.0)
                };
                assert_eq!(with_slope[k], expect, "lane {k}");
            }
        }
    }

    #[test]
    fn prandtl_stays_positive_at_the_tip() {
        let f = PrandtlTipLoss.factor(&input(1.0, 0.05));
        assert!(f > 0.0 && f.is_finite());
    }
}

/// Prandtl's tip and root (hub) loss: F = F_tip F_root, with F_tip as in
/// [`PrandtlTipLoss`] and F_root = (2/π) arccos(exp(−f_r)),
/// f_r = (N_b/2)(r − r_root)/(r_root |φ|) (the hub-loss form of Glauert and
/// of CCBlade.jl, small angles: sin φ ≈ φ = λ/r).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PrandtlTipRootLoss;

impl<T: Real> TipLoss<T> for PrandtlTipRootLoss {
    fn factor(&self, input: &TipLossInput<T>) -> T {
        let tip = PrandtlTipLoss.factor(input);
        if !(input.root_radius > T::zero()) {
            return tip;
        }
        // f_r |λ| = (N_b/2)(r − r_root) r / r_root.
        let num =
            T::constant(0.5) * input.blades * (input.r - input.root_radius) * input.r / input.root_radius;
        tip * prandtl_factor(num, input.inflow)
    }
    fn inflow_slope(&self, input: &TipLossInput<T>) -> T {
        self.factor(&seeded_inflow(input)).slope
    }
    fn factor_and_slope(&self, input: &TipLossInput<T>) -> (T, T) {
        let f = self.factor(&seeded_inflow(input));
        (f.value, f.slope)
    }
}

#[cfg(test)]
mod root_tests {
    use super::*;

    #[test]
    fn root_loss_by_hand_and_tip_alone_far_from_the_root() {
        let i = TipLossInput {
            r: 0.25,
            inflow: 0.05,
            blades: 3.0,
            root_radius: 0.2,
            tip_radius: 1.0,
        };
        // f_r = 1.5 · 0.05 · 0.25 / (0.2 · 0.05) = 1.875.
        let fr = 2.0 / std::f64::consts::PI * (-1.875_f64).exp().acos();
        let expect = PrandtlTipLoss.factor(&i) * fr;
        assert!((PrandtlTipRootLoss.factor(&i) - expect).abs() < 1e-15);
        let mid = TipLossInput { r: 0.6, ..i };
        assert!((PrandtlTipRootLoss.factor(&mid) - PrandtlTipLoss.factor(&mid)).abs() < 1e-12);
        let no_root = TipLossInput {
            root_radius: 0.0,
            ..i
        };
        assert_eq!(
            PrandtlTipRootLoss.factor(&no_root),
            PrandtlTipLoss.factor(&no_root)
        );
    }
}
