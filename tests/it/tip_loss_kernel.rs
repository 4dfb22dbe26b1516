//! The f64 tip-loss kernel (src/traits/kernels.rs) against libm in whole
//! solves: the same isolated solve, coaxial trim and sweep with Prandtl's
//! factor written here again on the platform's `exp` and `acos` give every
//! reported number within 1e-12 relative (absolute 1e-14 for numbers below
//! 0.01 in magnitude, where forming them cancels), residual norms aside
//! (they are the solver's rounding noise, not results).

// The guards are written as the library writes them: false for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use coax_bemt::SolverSettings;
use coax_bemt::cases;
use coax_bemt::models::{CoaxialRotor, LinearPolar, PrandtlTipLoss, RotorModel};
use coax_bemt::traits::{TipLoss, TipLossInput};
use serde_json::Value;

/// Prandtl's tip loss on libm: F = (2/π) acos(exp(−f)), f = (N_b/2)(r_tip −
/// r)/|λ|, F = 1 beyond f = 50 (and at λ = 0), the floor 1e-6 at the tip
/// (the library's model, contract §4), with its closed-form slope.
#[derive(Clone)]
struct LibmPrandtl;

impl LibmPrandtl {
    fn exponent(input: &TipLossInput<f64>) -> Result<f64, f64> {
        let num = 0.5 * input.blades * (input.tip_radius - input.r);
        let phi_r = input.inflow.abs();
        if !(num > 0.0) {
            return Err(1e-6);
        }
        if !(phi_r * 50.0 > num) {
            return Err(1.0);
        }
        Ok(num / phi_r)
    }
}

impl TipLoss<f64> for LibmPrandtl {
    fn factor(&self, input: &TipLossInput<f64>) -> f64 {
        match Self::exponent(input) {
            Ok(f) => (2.0 / std::f64::consts::PI * (-f).exp().acos()).max(1e-6),
            Err(v) => v,
        }
    }
    fn factor_and_slope(&self, input: &TipLossInput<f64>) -> (f64, f64) {
        let f = match Self::exponent(input) {
            Ok(f) => f,
            Err(v) => return (v, 0.0),
        };
        let u = (-f).exp();
        let factor = 2.0 / std::f64::consts::PI * u.acos();
        if !(factor > 1e-6) {
            return (1e-6, 0.0);
        }
        let slope = -2.0 / std::f64::consts::PI * u * f / (input.inflow * (1.0 - u * u).sqrt());
        (factor, slope)
    }
    fn inflow_slope(&self, input: &TipLossInput<f64>) -> f64 {
        self.factor_and_slope(input).1
    }
}

/// Every number of `a` against `b`; returns the count compared.
fn compare(a: &Value, b: &Value, path: &str, worst: &mut (f64, String)) -> usize {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => x
            .iter()
            .filter(|(k, _)| !k.contains("residual"))
            .map(|(k, v)| compare(v, &y[k], &format!("{path}.{k}"), worst))
            .sum(),
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            x.iter()
                .zip(y)
                .enumerate()
                .map(|(i, (u, v))| compare(u, v, &format!("{path}[{i}]"), worst))
                .sum()
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let size = x.abs().max(y.abs());
            let allowed = if size < 0.01 { 1e-14 } else { 1e-12 * size };
            assert!((x - y).abs() <= allowed, "{path}: {x} against libm's {y}");
            let used = (x - y).abs() / allowed;
            if used > worst.0 {
                *worst = (used, path.to_string());
            }
            1
        }
        _ => {
            assert_eq!(a, b, "{path}");
            0
        }
    }
}

fn json<S: serde::Serialize>(v: &S) -> Value {
    serde_json::to_value(v).unwrap()
}

#[test]
fn solves_with_the_kernel_match_solves_on_libm() {
    let kernel = cases::ramasamy::<f64>(50).unwrap();
    let rotor = |r: &RotorModel<f64, LinearPolar<f64>, PrandtlTipLoss>| {
        RotorModel::new(r.geometry().clone(), *r.polar_at(0), LibmPrandtl)
    };
    let libm = CoaxialRotor::new(
        rotor(&kernel.upper),
        rotor(&kernel.lower),
        kernel.wake,
        kernel.coupling,
        kernel.far_wake_contraction(),
    )
    .unwrap();
    let s = SolverSettings::<f64>::default();
    let mut compared = 0;
    let mut worst = (0.0, String::new());
    for theta in [4.0_f64, 8.0, 14.0] {
        let a = kernel.upper.solve_isolated(theta.to_radians(), 0.0, &s).unwrap();
        let b = libm.upper.solve_isolated(theta.to_radians(), 0.0, &s).unwrap();
        compared += compare(&json(&a), &json(&b), "single", &mut worst);
    }
    let a = kernel.trim(0.014, 0.25, 0.0, &s).unwrap();
    let b = libm.trim(0.014, 0.25, 0.0, &s).unwrap();
    compared += compare(&json(&a), &json(&b), "trim", &mut worst);
    let z: Vec<f64> = (0..12).map(|i| 0.02 + 0.08 * i as f64).collect();
    let a = kernel.sweep(0.007, 0.0, &z, &s).unwrap();
    let b = libm.sweep(0.007, 0.0, &z, &s).unwrap();
    assert!(a.failures.is_empty() && b.failures.is_empty());
    compared += compare(&json(&a), &json(&b), "sweep", &mut worst);
    assert!(compared > 5000, "{compared} numbers compared");
    println!("{compared} numbers; closest to the tolerance: {worst:?}");
}
