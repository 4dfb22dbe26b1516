//! The plug-in design: a user's own polar, tip loss, wake and coupling
//! models, defined outside the crate, run through the full trim.

use coax_bemt::inflow::{PaperCoupling, isolated_coefficients};
use coax_bemt::models::{LinearPolar, NoTipLoss, PrandtlTipLoss, RotorGeometry, RotorModel};
use coax_bemt::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, StationCoefficients, TipLoss, TipLossInput,
    UpperStationInput, WakeContraction, WakeInput,
};
use coax_bemt::wake::Landgrebe;
use coax_bemt::{CoaxialRotor, SolverSettings, cases};

/// The reference polar behind a type that does not say it is linear: every
/// station is then solved by the bracketed root finder.
#[derive(Clone)]
struct Opaque<T>(LinearPolar<T>);
impl<T: Real> Polar<T> for Opaque<T> {
    fn cl(&self, alpha: T) -> T {
        self.0.cl(alpha)
    }
    fn cd(&self, alpha: T) -> T {
        self.0.cd(alpha)
    }
}

fn geometry(stations: usize) -> RotorGeometry<f64> {
    RotorGeometry::new(cases::ramasamy_geometry::<f64>(stations)).unwrap()
}

#[test]
fn a_polar_without_closed_form_gives_the_closed_form_answer() {
    let s = SolverSettings::default();
    let a = cases::ramasamy::<f64>(30)
        .unwrap()
        .trim(0.014, 0.1, 0.0, &s)
        .unwrap();
    let rotor = || RotorModel::new(geometry(30), Opaque(cases::ramasamy_polar()), PrandtlTipLoss);
    let pair = CoaxialRotor::new(
        rotor(),
        rotor(),
        Landgrebe::default(),
        PaperCoupling::default(),
        0.78,
    )
    .unwrap();
    let b = pair.trim(0.014, 0.1, 0.0, &s).unwrap();
    let d = (a.solution.upper.collective_deg - b.solution.upper.collective_deg).abs()
        + (a.solution.lower.collective_deg - b.solution.lower.collective_deg).abs();
    assert!(d < 1e-6, "collectives differ by {d}°");
    assert!((a.solution.upper.ct - b.solution.upper.ct).abs() < 1e-10);
    assert!((a.solution.lower.cp - b.solution.lower.cp).abs() < 1e-10);
}

/// Independent rotors: each station sees only its own rotor (a user's
/// coupling model).
struct Independent;
impl<T: Real> CoaxialCoupling<T> for Independent {
    fn upper_station(&self, s: &UpperStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }
    fn lower_station(&self, s: &LowerStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }
}

/// A user's tip loss: a constant factor.
#[derive(Clone)]
struct Uniform(f64);
impl TipLoss<f64> for Uniform {
    fn factor(&self, _: &TipLossInput<f64>) -> f64 {
        self.0
    }
    fn is_constant(&self) -> bool {
        true
    }
}

#[test]
fn independent_identical_rotors_split_the_thrust_evenly() {
    // Two identical rotors that do not interact trim to equal collectives,
    // each carrying C_T/2 exactly as the isolated rotor does.
    let s = SolverSettings::default();
    let rotor = || RotorModel::new(geometry(40), cases::ramasamy_polar(), Uniform(0.97));
    let pair = CoaxialRotor::new(rotor(), rotor(), Landgrebe::default(), Independent, 0.78).unwrap();
    let p = pair.trim(0.012, 0.3, 0.0, &s).unwrap();
    let single = rotor().trim_isolated(0.006, 0.0, &s).unwrap();
    let (u, l) = (&p.solution.upper, &p.solution.lower);
    assert!((u.collective_deg - l.collective_deg).abs() < 1e-6);
    assert!((u.ct - 0.006).abs() < 1e-8 && (l.ct - 0.006).abs() < 1e-8);
    assert!((u.collective_deg - single.performance.collective_deg).abs() < 1e-5);
    // κ_int is then exactly 1: two rotors at half thrust, no interference.
    assert!((p.losses.kappa_int.unwrap() - 1.0).abs() < 1e-6);
    assert!(p.solution.upper_sections.tip_loss.iter().all(|&f| f == 0.97));
}

/// A user's wake model: contraction falling linearly to 0.8 by Z/R = 1.
struct Linear;
impl WakeContraction<f64> for Linear {
    fn upper_to_lower_contraction(&self, w: &WakeInput<f64>) -> f64 {
        1.0 - 0.2 * w.separation_over_radius.min(1.0)
    }
}

#[test]
fn a_user_wake_model_sets_the_contraction() {
    let s = SolverSettings::default();
    let rotor = || RotorModel::new(geometry(40), cases::ramasamy_polar(), NoTipLoss);
    let pair = CoaxialRotor::new(rotor(), rotor(), Linear, PaperCoupling::default(), 0.78).unwrap();
    let p = pair.trim(0.01, 0.25, 0.0, &s).unwrap();
    assert!((p.solution.ku - 0.9).abs() < 1e-15);
    let (u, l) = (&p.solution.upper, &p.solution.lower);
    assert!((u.cp - l.cp).abs() < 1e-8 && (u.ct + l.ct - 0.01).abs() < 1e-8);
}
