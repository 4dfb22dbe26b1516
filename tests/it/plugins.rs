//! The plug-in design: a user's own polar, tip loss, wake and coupling
//! models and trim solver, defined outside the crate, run through the full
//! trim.

use coax_bemt::inflow::{PaperCoupling, isolated_coefficients};
use coax_bemt::models::{LinearPolar, NoTipLoss, PrandtlTipLoss, RotorGeometry, RotorModel};
use coax_bemt::solve::SolvedBy;
use coax_bemt::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, Residual, StationCoefficients, StopReason, TipLoss,
    TipLossInput, TrimOutcome, TrimSolver, UpperStationInput, WakeContraction, WakeInput,
};
use coax_bemt::wake::Landgrebe;
use coax_bemt::{CoaxialMethod, CoaxialRotor, CoaxialTrim, SolverSettings, cases};
use std::cell::{Cell, RefCell};
use std::rc::Rc;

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

/// A user's tip loss with nothing but `factor`: F = 1 everywhere, counting
/// its calls (clones share the count, so it counts both rotors).
#[derive(Clone, Default)]
struct CountedUnity(Rc<Cell<usize>>);
impl TipLoss<f64> for CountedUnity {
    fn factor(&self, _: &TipLossInput<f64>) -> f64 {
        self.0.set(self.0.get() + 1);
        1.0
    }
}

/// A user's tip loss with nothing but `factor`, giving Prandtl's F: the
/// default solve must then difference it for ∂F/∂λ (the built-in model
/// gives the slope exactly).
#[derive(Clone)]
struct FactorOnlyPrandtl;
impl TipLoss<f64> for FactorOnlyPrandtl {
    fn factor(&self, input: &TipLossInput<f64>) -> f64 {
        PrandtlTipLoss.factor(input)
    }
}

/// The Ramasamy pair (30 stations) with tip loss `tip` on both rotors.
fn pair_with<L: TipLoss<f64> + Clone>(
    tip: L,
) -> CoaxialRotor<f64, LinearPolar<f64>, L, Landgrebe<f64>, PaperCoupling<f64>> {
    let rotor = || RotorModel::new(geometry(30), cases::ramasamy_polar(), tip.clone());
    CoaxialRotor::new(
        rotor(),
        rotor(),
        Landgrebe::default(),
        PaperCoupling::default(),
        0.78,
    )
    .unwrap()
}

/// Largest difference in collectives (degrees) and in C_T and C_P of the
/// two rotors between two trimmed points.
fn largest_differences(a: &CoaxialTrim<f64>, b: &CoaxialTrim<f64>) -> (f64, f64) {
    let (mut angle, mut coefficient) = (0.0_f64, 0.0_f64);
    for (x, y) in [
        (&a.solution.upper, &b.solution.upper),
        (&a.solution.lower, &b.solution.lower),
    ] {
        angle = angle.max((x.collective_deg - y.collective_deg).abs());
        coefficient = coefficient.max((x.ct - y.ct).abs()).max((x.cp - y.cp).abs());
    }
    (angle, coefficient)
}

#[test]
fn a_user_tip_loss_with_only_a_factor_runs_in_the_default_solve() {
    let s = SolverSettings::default();
    assert_eq!(s.method, CoaxialMethod::NewtonThenNested);
    let (ct, z_over_d) = (0.014, 0.25);

    // F = 1 written by the user: the same point as the built-in NoTipLoss.
    let unity = CountedUnity::default();
    let pair = pair_with(unity.clone());
    pair.reference_rotors(ct, 0.0, &s).unwrap();
    let by_reference_rotors = unity.0.get();
    assert!(
        by_reference_rotors > 0,
        "the isolated trims never called the user's model"
    );
    let mine = pair.trim(ct, z_over_d, 0.0, &s).unwrap();
    // The trim solves the reference rotors again, then the coaxial point:
    // the coaxial solve itself called the model too.
    assert!(
        unity.0.get() > 2 * by_reference_rotors,
        "{} calls in all, {by_reference_rotors} for the reference rotors alone",
        unity.0.get()
    );
    assert_eq!(mine.trim.solved_by, SolvedBy::Newton);
    assert!(mine.solution.upper_sections.tip_loss.iter().all(|&f| f == 1.0));
    let none = pair_with(NoTipLoss).trim(ct, z_over_d, 0.0, &s).unwrap();
    assert_eq!(none.trim.solved_by, SolvedBy::Newton);
    let (angle, coefficient) = largest_differences(&mine, &none);
    assert!(angle <= 1e-12 && coefficient <= 1e-12, "{angle}° {coefficient}");
    assert!((mine.solution.ku - none.solution.ku).abs() <= 1e-12);

    // Prandtl's loss costs power at the same total thrust: the user's F = 1
    // really replaced it.
    let prandtl = pair_with(PrandtlTipLoss).trim(ct, z_over_d, 0.0, &s).unwrap();
    let power = |p: &CoaxialTrim<f64>| p.solution.upper.cp + p.solution.lower.cp;
    assert!(
        power(&prandtl) > power(&mine) * 1.05,
        "{} vs {}",
        power(&prandtl),
        power(&mine)
    );

    // Prandtl's F written by the user with only `factor`: the default solve
    // differences it for its Jacobian and reaches the built-in model's point
    // to Newton's tolerance.
    let differenced = pair_with(FactorOnlyPrandtl).trim(ct, z_over_d, 0.0, &s).unwrap();
    assert_eq!(differenced.trim.solved_by, SolvedBy::Newton);
    let (angle, coefficient) = largest_differences(&differenced, &prandtl);
    assert!(angle < 1e-7 && coefficient < 1e-10, "{angle}° {coefficient}");
    assert!(
        differenced
            .solution
            .lower_sections
            .tip_loss
            .iter()
            .any(|&f| f < 0.9)
    );
}

/// A user's trim solver: Newton's method with a forward-difference Jacobian,
/// steps limited to 0.05 in any unknown and halved until ‖F‖₂ falls, for a
/// residual of any size. It logs the size and outcome of every problem it
/// is given.
struct DampedDifferenceNewton {
    tolerance: f64,
    max_iterations: usize,
    log: SolveLog,
}

/// Each problem's size and the solver's outcome on it, in order.
type SolveLog = Rc<RefCell<Vec<(usize, TrimOutcome<f64>)>>>;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// Solves a x = b by Gaussian elimination with partial pivoting (`a`
/// row-major n × n); `None` when a pivot vanishes.
fn solve_linear(n: usize, mut a: Vec<f64>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))?;
        if a[p * n + k] == 0.0 || !a[p * n + k].is_finite() {
            return None;
        }
        for j in 0..n {
            a.swap(k * n + j, p * n + j);
        }
        b.swap(k, p);
        for i in k + 1..n {
            let m = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] -= m * a[k * n + j];
            }
            b[i] -= m * b[k];
        }
    }
    for k in (0..n).rev() {
        let known: f64 = (k + 1..n).map(|j| a[k * n + j] * b[j]).sum();
        b[k] = (b[k] - known) / a[k * n + k];
    }
    b.iter().all(|v| v.is_finite()).then_some(b)
}

impl DampedDifferenceNewton {
    /// F at `x`, or `None` where it cannot be evaluated or is not finite.
    fn evaluate<R: Residual<f64>>(problem: &mut R, x: &[f64], evaluations: &mut usize) -> Option<Vec<f64>> {
        *evaluations += 1;
        let mut f = vec![0.0; problem.dim()];
        let ok = problem.evaluate(x, &mut f).is_ok() && f.iter().all(|v| v.is_finite());
        ok.then_some(f)
    }

    /// One damped Newton step from (x, f): the new point, or why not.
    fn step<R: Residual<f64>>(
        problem: &mut R,
        x: &[f64],
        f: &[f64],
        evaluations: &mut usize,
    ) -> Result<(Vec<f64>, Vec<f64>), StopReason> {
        let n = x.len();
        let mut jacobian = vec![0.0; n * n];
        for j in 0..n {
            let h = 1e-6 * x[j].abs().max(1.0);
            let mut xp = x.to_vec();
            xp[j] += h;
            let fp = Self::evaluate(problem, &xp, evaluations).ok_or(StopReason::NoProgress)?;
            for i in 0..n {
                jacobian[i * n + j] = (fp[i] - f[i]) / h;
            }
        }
        let step =
            solve_linear(n, jacobian, f.iter().map(|v| -v).collect()).ok_or(StopReason::SingularJacobian)?;
        let largest = step.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
        let mut t = (0.05 / largest).min(1.0);
        for _ in 0..20 {
            let xt: Vec<f64> = x.iter().zip(&step).map(|(a, s)| a + t * s).collect();
            if let Some(ft) = Self::evaluate(problem, &xt, evaluations)
                && norm(&ft) < norm(f)
            {
                return Ok((xt, ft));
            }
            t *= 0.5;
        }
        Err(StopReason::NoProgress)
    }
}

impl TrimSolver<f64> for DampedDifferenceNewton {
    fn tolerance(&self) -> f64 {
        self.tolerance
    }

    fn solve<R: Residual<f64>>(&self, problem: &mut R, x0: &[f64]) -> TrimOutcome<f64> {
        let n = problem.dim();
        let tolerance = self.tolerance.max(problem.noise_floor());
        let (mut x, mut evaluations, mut iterations) = (x0.to_vec(), 0, 0);
        let mut history = Vec::new();
        let (f, stop) = match Self::evaluate(problem, &x, &mut evaluations) {
            None => (
                vec![f64::NAN; n],
                StopReason::StartFailed("no residual at the start".into()),
            ),
            Some(mut f) => {
                history.push(norm(&f));
                let stop = loop {
                    if norm(&f) < tolerance {
                        break StopReason::Converged;
                    }
                    if iterations == self.max_iterations {
                        break StopReason::IterationCap;
                    }
                    match Self::step(problem, &x, &f, &mut evaluations) {
                        Ok((xt, ft)) => (x, f) = (xt, ft),
                        Err(reason) => break reason,
                    }
                    iterations += 1;
                    history.push(norm(&f));
                };
                (f, stop)
            }
        };
        let outcome = TrimOutcome {
            residual_norm: norm(&f),
            x,
            residual: f,
            iterations,
            evaluations,
            history,
            stop,
        };
        self.log.borrow_mut().push((n, outcome.clone()));
        outcome
    }
}

#[test]
fn a_user_trim_solver_does_the_nested_trim() {
    let log = SolveLog::default();
    let solver = DampedDifferenceNewton {
        tolerance: 1e-8,
        max_iterations: 30,
        log: Rc::clone(&log),
    };
    let s = SolverSettings::nested(solver);
    let defaults = SolverSettings::<f64>::default();
    assert_eq!(s.method, CoaxialMethod::Nested);
    assert_eq!(
        (s.station, s.coupling, s.newton),
        (defaults.station, defaults.coupling, defaults.newton)
    );

    let (ct, z_over_d) = (0.014, 0.25);
    let pair = cases::ramasamy::<f64>(30).unwrap();
    let p = pair.trim(ct, z_over_d, 0.0, &s).unwrap();
    let log = log.borrow();
    // The isolated reference rotors (one unknown each: the N_b-blade rotor
    // at C_T,req/2 and the 2N_b-blade one at C_T,req) and the coaxial trim
    // (two unknowns, once: a cold start, no fallback) were all this solver's.
    assert!(log.iter().filter(|(n, _)| *n == 1).count() >= 2);
    assert!(log.iter().all(|(_, out)| out.stop == StopReason::Converged));
    let coaxial: Vec<&TrimOutcome<f64>> = log.iter().filter(|(n, _)| *n == 2).map(|(_, o)| o).collect();
    assert_eq!(coaxial.len(), 1);
    let out = coaxial[0];
    assert_eq!(p.trim.solved_by, SolvedBy::Nested);
    assert_eq!(
        (p.trim.iterations, p.trim.evaluations),
        (out.iterations, out.evaluations)
    );
    assert_eq!(p.trim.residual_history, out.history);
    assert!(out.iterations > 0 && p.trim.coupling_sweeps > out.evaluations);
    // The trimmed point is at the collectives this solver returned.
    assert!((p.solution.upper.collective_deg - out.x[0].to_degrees()).abs() < 1e-12);
    assert!((p.solution.lower.collective_deg - out.x[1].to_degrees()).abs() < 1e-12);

    // Torque balance and total thrust, to the solver's tolerance.
    let (u, l) = (&p.solution.upper, &p.solution.lower);
    assert!((u.cp - l.cp).abs() < 1e-8, "C_Pu − C_Pl = {}", u.cp - l.cp);
    assert!(
        (u.ct + l.ct - ct).abs() < 1e-8,
        "C_Tu + C_Tl − C_T,req = {}",
        u.ct + l.ct - ct
    );
    // And the default solve's point, to the nested solve's accuracy.
    let d = pair.trim(ct, z_over_d, 0.0, &defaults).unwrap();
    assert_eq!(d.trim.solved_by, SolvedBy::Newton);
    let (angle, coefficient) = largest_differences(&p, &d);
    assert!(angle < 1e-5 && coefficient < 1e-9, "{angle}° {coefficient}");
}
