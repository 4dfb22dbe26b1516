//! Trim solvers. [`Broyden`] is the paper's method (eq. 22 and steps 1-10)
//! with the safeguards contract §9 asks for.

mod dense;
mod newton;
pub(crate) mod structured;

pub use dense::invert_in_place;
pub use newton::Newton;

use crate::traits::{Real, Residual, StopReason, TrimOutcome, TrimSolver};

/// Broyden's method with a finite-difference initial Jacobian and the
/// inverse update A⁻¹ ← A⁻¹ + (s − A⁻¹y) sᵀA⁻¹ / (sᵀA⁻¹y) (contract §9),
/// safeguarded by a step limit, backtracking on ‖F‖₂, and a fresh
/// finite-difference Jacobian whenever a step fails or progress stalls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Broyden<T> {
    /// Converged when ‖F‖₂ is below this (reference 1e-8).
    pub tolerance: T,
    /// Cap on accepted iterations.
    pub max_iterations: usize,
    /// Cap on residual evaluations (finite differences included).
    pub max_evaluations: usize,
    /// Largest step in any one unknown, in the unknowns' units.
    pub max_step: T,
    /// Relative finite-difference step for the Jacobian.
    pub fd_step: T,
    /// Step halvings tried before a fresh Jacobian.
    pub max_backtracks: usize,
    /// Start from the problem's own Jacobian
    /// ([`Residual::evaluate_with_jacobian`], one evaluation with F) where
    /// it offers one, instead of differencing F; later fresh Jacobians are
    /// differenced. Default false.
    pub problem_jacobian: bool,
}

impl<T: Real> Default for Broyden<T> {
    /// tolerance 1e-8, 50 iterations, 400 evaluations, steps of
    /// at most 0.05 (≈ 2.9° for collectives), finite-difference step
    /// max(1e-5, 10 √ε), 10 halvings, a differenced initial Jacobian.
    fn default() -> Self {
        let eps = T::epsilon();
        Self {
            tolerance: T::constant(1e-8),
            max_iterations: 50,
            max_evaluations: 400,
            max_step: T::constant(0.05),
            fd_step: T::constant(1e-5).max(T::constant(10.0) * eps.sqrt()),
            max_backtracks: 10,
            problem_jacobian: false,
        }
    }
}

/// Euclidean norm ‖v‖₂.
pub fn norm2<T: Real>(v: &[T]) -> T {
    v.iter().fold(T::zero(), |a, &b| a + b * b).sqrt()
}

/// Whether every number in a slice is finite (the solvers' and the
/// results' guard).
pub(crate) fn all_finite<T: Real>(v: &[T]) -> bool {
    // Every entry tested, the answers and-ed without a branch (no early
    // exit: a non-finite one is rare), so that the loop vectorizes.
    v.iter().fold(true, |all, x| all & x.is_finite())
}

/// The problem with a count of its evaluations.
struct Counter<'a, T: Real, R: Residual<T>> {
    problem: &'a mut R,
    evaluations: usize,
    _t: std::marker::PhantomData<T>,
}

impl<'a, T: Real, R: Residual<T>> Counter<'a, T, R> {
    fn new(problem: &'a mut R) -> Self {
        Self {
            problem,
            evaluations: 0,
            _t: std::marker::PhantomData,
        }
    }

    /// Evaluates F; a failure or a non-finite F counts as no value.
    fn eval(&mut self, x: &[T], f: &mut [T]) -> bool {
        self.evaluations += 1;
        self.problem.evaluate(x, f).is_ok() && all_finite(f)
    }

    /// Evaluates F and, where the problem has one, its own Jacobian into
    /// `jacobian`: `Some(true)` with a finite Jacobian, `Some(false)` with
    /// F only, `None` when F has no value.
    fn eval_with_jacobian(&mut self, x: &[T], f: &mut [T], jacobian: &mut [T]) -> Option<bool> {
        self.evaluations += 1;
        match self.problem.evaluate_with_jacobian(x, f, jacobian) {
            Ok(true) => all_finite(f).then(|| all_finite(jacobian)),
            Ok(false) => {
                self.evaluations -= 1;
                self.eval(x, f).then_some(false)
            }
            Err(_) => None,
        }
    }
}

/// A solver's outcome at the point x with residual f.
fn outcome<T: Real>(
    x: Vec<T>,
    f: Vec<T>,
    iterations: usize,
    evaluations: usize,
    history: Vec<T>,
    stop: StopReason,
) -> TrimOutcome<T> {
    let residual_norm = norm2(&f);
    TrimOutcome {
        x,
        residual: f,
        residual_norm,
        iterations,
        evaluations,
        history,
        stop,
    }
}

/// J at (x, f) by one-sided differences, column by column, into the
/// row-major `jacobian` (n × n): column j steps x_j by h = `step`·max(1, |x_j|)
/// forward, and backward where the forward point fails; false when both fail.
fn difference_jacobian<T: Real, R: Residual<T>>(
    c: &mut Counter<'_, T, R>,
    x: &[T],
    f: &[T],
    step: T,
    jacobian: &mut [T],
) -> bool {
    let n = x.len();
    let mut xp = x.to_vec();
    let mut fp = vec![T::zero(); n];
    for j in 0..n {
        let h = step * T::one().max(x[j].abs());
        let mut ok = false;
        for sign in [T::one(), -T::one()] {
            xp[j] = x[j] + sign * h;
            if c.eval(&xp, &mut fp) {
                for i in 0..n {
                    jacobian[i * n + j] = (fp[i] - f[i]) / (sign * h);
                }
                ok = true;
                break;
            }
        }
        xp[j] = x[j];
        if !ok {
            return false;
        }
    }
    true
}

impl<T: Real> Broyden<T> {
    /// The inverse of a forward-difference Jacobian at (x, f), column by
    /// column (eq. 22; [`difference_jacobian`]).
    fn finite_difference_inverse<R: Residual<T>>(
        &self,
        c: &mut Counter<'_, T, R>,
        x: &[T],
        f: &[T],
        inverse: &mut [T],
    ) -> bool {
        difference_jacobian(c, x, f, self.fd_step, inverse) && invert_in_place(x.len(), inverse)
    }

    /// Broyden's inverse update (step 8); false when sᵀA⁻¹y vanishes.
    fn update_inverse(n: usize, inverse: &mut [T], s: &[T], y: &[T]) -> bool {
        let hy: Vec<T> = (0..n)
            .map(|i| (0..n).fold(T::zero(), |a, k| a + inverse[i * n + k] * y[k]))
            .collect();
        let sth: Vec<T> = (0..n)
            .map(|j| (0..n).fold(T::zero(), |a, k| a + s[k] * inverse[k * n + j]))
            .collect();
        let denom = (0..n).fold(T::zero(), |a, k| a + s[k] * hy[k]);
        let scale = norm2(s) * norm2(&hy);
        if !(denom.abs() > T::epsilon() * scale) || !denom.is_finite() {
            return false;
        }
        for i in 0..n {
            for j in 0..n {
                inverse[i * n + j] += (s[i] - hy[i]) * sth[j] / denom;
            }
        }
        all_finite(inverse)
    }

    /// Steps 4 and 9: the step −A⁻¹F, scaled down to at most max_step in
    /// any one unknown.
    fn limited_step(&self, inverse: &[T], f: &[T], step: &mut [T]) {
        let n = f.len();
        for i in 0..n {
            step[i] = -(0..n).fold(T::zero(), |a, k| a + inverse[i * n + k] * f[k]);
        }
        let biggest = step.iter().fold(T::zero(), |a, v| a.max(v.abs()));
        if biggest > self.max_step {
            let shrink = self.max_step / biggest;
            step.iter_mut().for_each(|v| *v *= shrink);
        }
    }

    /// Backtracking from x (residual norm `norm`) along `step`: t = 1,
    /// halved up to max_backtracks times, until F evaluates at x + t step
    /// and ‖F‖₂ falls below (1 − 1e-4 t) `norm`. The accepted point and
    /// its residual are left in `trial` and `f_trial`; false when none is.
    fn backtrack<R: Residual<T>>(
        &self,
        c: &mut Counter<'_, T, R>,
        x: &[T],
        norm: T,
        step: &[T],
        trial: &mut [T],
        f_trial: &mut [T],
    ) -> bool {
        let mut t = T::one();
        for _ in 0..=self.max_backtracks {
            for i in 0..x.len() {
                trial[i] = x[i] + t * step[i];
            }
            if c.eval(trial, f_trial) && norm2(f_trial) < (T::one() - T::constant(1e-4) * t) * norm {
                return true;
            }
            t *= T::constant(0.5);
        }
        false
    }
}

impl<T: Real> TrimSolver<T> for Broyden<T> {
    fn tolerance(&self) -> T {
        self.tolerance
    }

    fn solve<R: Residual<T>>(&self, problem: &mut R, x0: &[T]) -> TrimOutcome<T> {
        let n = problem.dim();
        let mut c = Counter::new(problem);
        let mut x = x0.to_vec();
        let mut f = vec![T::zero(); n];
        if !all_finite(&x) {
            let stop = StopReason::StartFailed("non-finite start".into());
            return outcome(x, f, 0, 0, vec![], stop);
        }
        let mut inverse = vec![T::zero(); n * n];
        let start = if self.problem_jacobian {
            c.eval_with_jacobian(&x, &mut f, &mut inverse)
        } else {
            c.eval(&x, &mut f).then_some(false)
        };
        let Some(own_jacobian) = start else {
            let stop = StopReason::StartFailed("the residual could not be evaluated at the start".into());
            return outcome(x, f, 0, c.evaluations, vec![], stop);
        };
        let tolerance = self.tolerance.max(c.problem.noise_floor());
        let mut norm = norm2(&f);
        let mut history = vec![norm];
        if norm < tolerance {
            return outcome(x, f, 0, c.evaluations, history, StopReason::Converged);
        }
        let own_inverse = own_jacobian && invert_in_place(n, &mut inverse);
        if !own_inverse && !self.finite_difference_inverse(&mut c, &x, &f, &mut inverse) {
            return outcome(x, f, 0, c.evaluations, history, StopReason::SingularJacobian);
        }
        // Whether `inverse` is a finite-difference one from the current x
        // (the problem's own is not: it gets a differenced one on failure).
        let mut fresh = !own_inverse;
        let mut iterations = 0;
        let (mut trial, mut f_trial, mut step) = (vec![T::zero(); n], vec![T::zero(); n], vec![T::zero(); n]);
        let (mut s, mut y) = (vec![T::zero(); n], vec![T::zero(); n]);
        while iterations < self.max_iterations && c.evaluations < self.max_evaluations {
            self.limited_step(&inverse, &f, &mut step);
            let accepted = self.backtrack(&mut c, &x, norm, &step, &mut trial, &mut f_trial);
            if accepted {
                // Steps 6-8: y = ΔF, s = Δx, rank-one update of the inverse.
                for i in 0..n {
                    s[i] = trial[i] - x[i];
                    y[i] = f_trial[i] - f[i];
                }
                x.copy_from_slice(&trial);
                f.copy_from_slice(&f_trial);
                let previous = norm;
                norm = norm2(&f);
                history.push(norm);
                iterations += 1;
                if norm < tolerance {
                    return outcome(x, f, iterations, c.evaluations, history, StopReason::Converged);
                }
                // A poor Broyden direction (little progress or a failed
                // update) gets a fresh Jacobian; otherwise update.
                let stalled = norm > T::constant(0.9) * previous;
                fresh = stalled || !Self::update_inverse(n, &mut inverse, &s, &y);
            } else if fresh {
                // Not even a fresh Jacobian's direction descends.
                return outcome(x, f, iterations, c.evaluations, history, StopReason::NoProgress);
            } else {
                fresh = true;
            }
            if fresh && !self.finite_difference_inverse(&mut c, &x, &f, &mut inverse) {
                return outcome(
                    x,
                    f,
                    iterations,
                    c.evaluations,
                    history,
                    StopReason::SingularJacobian,
                );
            }
        }
        outcome(x, f, iterations, c.evaluations, history, StopReason::IterationCap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traits::ResidualFailure;

    struct Quadratic;
    impl Residual<f64> for Quadratic {
        fn dim(&self) -> usize {
            2
        }
        fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
            f[0] = x[0] * x[0] + x[1] - 3.0;
            f[1] = x[0] - x[1] * x[1] + 1.0;
            Ok(())
        }
    }

    #[test]
    fn solves_a_small_nonlinear_system() {
        let out = Broyden::default().solve(&mut Quadratic, &[1.2, 1.2]);
        assert_eq!(out.stop, StopReason::Converged, "{out:?}");
        let (a, b) = (out.x[0], out.x[1]);
        assert!((a * a + b - 3.0).abs() < 1e-8 && (a - b * b + 1.0).abs() < 1e-8);
        assert!(out.residual_norm < 1e-8);
        assert_eq!(out.history.len(), out.iterations + 1);
    }

    struct NoRoot;
    impl Residual<f64> for NoRoot {
        fn dim(&self) -> usize {
            1
        }
        fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
            f[0] = x[0] * x[0] + 1.0;
            Ok(())
        }
    }

    #[test]
    fn reports_no_solution_instead_of_looping() {
        let out = Broyden::default().solve(&mut NoRoot, &[0.3]);
        assert_ne!(out.stop, StopReason::Converged);
        assert!(out.evaluations <= Broyden::<f64>::default().max_evaluations + 10);
    }

    struct FailsFar;
    impl Residual<f64> for FailsFar {
        fn dim(&self) -> usize {
            1
        }
        fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
            if x[0] > 0.6 {
                return Err(ResidualFailure {
                    reason: "out of range".into(),
                });
            }
            f[0] = x[0] - 0.5;
            Ok(())
        }
    }

    #[test]
    fn backs_off_from_points_where_the_residual_fails() {
        let out = Broyden {
            max_step: 10.0,
            ..Broyden::default()
        }
        .solve(&mut FailsFar, &[-5.0]);
        assert_eq!(out.stop, StopReason::Converged);
        assert!((out.x[0] - 0.5).abs() < 1e-8);
    }

    #[test]
    fn start_failure_is_reported() {
        let out = Broyden::default().solve(&mut FailsFar, &[1.0]);
        assert!(matches!(out.stop, StopReason::StartFailed(_)));
    }
}
