//! Newton's method, safeguarded by backtracking on ‖F‖₂: with the
//! problem's own Newton step when it gives one, else its own Jacobian and
//! a dense LU solve (faer); problems with neither are differenced. Meant
//! for large systems with an exact Jacobian, such as the monolithic
//! formulation ([`crate::formulation::monolithic::MonolithicResidual`]).

use super::{Counter, all_finite, difference_jacobian, norm2, outcome};
use crate::traits::{Real, Residual, StopReason, TrimOutcome, TrimSolver};
use faer::Mat;
use faer::prelude::*;

/// Newton's method: x ← x − t J⁻¹F, t halved until ‖F‖₂ falls
/// (Armijo: by at least 1e-4 t of itself).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newton<T> {
    /// Converged when ‖F‖₂ is below this (default 1e-11).
    pub tolerance: T,
    /// Cap on accepted iterations (default 40).
    pub max_iterations: usize,
    /// Step halvings tried before giving up (default 30).
    pub max_backtracks: usize,
    /// Relative difference step (forward, or backward where the forward
    /// point fails), used only for problems without a Jacobian (default √ε).
    pub fd_step: T,
    /// The largest system attempted (default 1602 unknowns: 800 stations
    /// per rotor, a 20 MB Jacobian); larger ones stop at the start instead
    /// of allocating n² entries.
    pub max_dimension: usize,
}

impl<T: Real> Default for Newton<T> {
    fn default() -> Self {
        Self {
            tolerance: T::constant(1e-11),
            max_iterations: 40,
            max_backtracks: 30,
            fd_step: T::epsilon().sqrt(),
            max_dimension: 1602,
        }
    }
}

/// A point with its residual and the Newton step there: the problem's own
/// (`own_step`), or else one to be solved from the dense Jacobian.
struct Point<T> {
    x: Vec<T>,
    f: Vec<T>,
    step: Vec<T>,
    own_step: bool,
}

impl<T: Real> Point<T> {
    fn new(x: Vec<T>) -> Self {
        let n = x.len();
        Self {
            x,
            f: vec![T::zero(); n],
            step: vec![T::zero(); n],
            own_step: false,
        }
    }

    /// The solver's outcome at this point.
    fn outcome(
        self,
        iterations: usize,
        evaluations: usize,
        history: Vec<T>,
        stop: StopReason,
    ) -> TrimOutcome<T> {
        outcome(self.x, self.f, iterations, evaluations, history, stop)
    }
}

impl<T: Real> Newton<T> {
    /// F at the point and either the Newton step (the problem's own) or J
    /// into `jacobian`: the problem's Jacobian, or one-sided differences.
    fn linearize<R: Residual<T>>(
        &self,
        c: &mut Counter<'_, T, R>,
        jacobian: &mut Vec<T>,
        point: &mut Point<T>,
    ) -> bool {
        let (x, f) = (&point.x, &mut point.f);
        let n = x.len();
        c.evaluations += 1;
        let needed_above = self.tolerance.max(c.problem.noise_floor());
        match c.problem.evaluate_with_step(x, f, &mut point.step, needed_above) {
            Ok(true) => {
                point.own_step = true;
                return all_finite(f) && all_finite(&point.step);
            }
            Ok(false) => point.own_step = false,
            Err(_) => return false,
        }
        // The dense Jacobian is allocated only when the problem gives no
        // step of its own (n² entries).
        if jacobian.len() != n * n {
            jacobian.clear();
            jacobian.resize(n * n, T::zero());
        }
        match c.problem.evaluate_with_jacobian(x, f, jacobian) {
            Ok(true) => return all_finite(f) && all_finite(jacobian),
            Ok(false) => {}
            Err(_) => return false,
        }
        if c.problem.evaluate(x, f).is_err() || !all_finite(f) {
            return false;
        }
        difference_jacobian(c, x, f, self.fd_step, jacobian)
    }

    /// The Newton step −J⁻¹F by a partially pivoted LU (in f64, whatever T);
    /// `None` when it is not finite (a singular Jacobian).
    fn newton_step(n: usize, jacobian: &[T], f: &[T]) -> Option<Vec<T>> {
        let a = Mat::<f64>::from_fn(n, n, |i, j| jacobian[i * n + j].to_f64());
        let b = Mat::<f64>::from_fn(n, 1, |i, _| -f[i].to_f64());
        let solution = a.partial_piv_lu().solve(&b);
        let step: Vec<T> = (0..n).map(|i| T::constant(solution[(i, 0)])).collect();
        all_finite(&step).then_some(step)
    }

    /// Backtracking from `at` (residual norm `norm`) along its step: t = 1,
    /// halved up to max_backtracks times, until F evaluates at x + t step
    /// and ‖F‖₂ falls below (1 − 1e-4 t) `norm`; the accepted point is left
    /// in `trial`. With the problem's own step, the full step's trial is
    /// linearized at once: accepted, it is the next iterate's F and step;
    /// rejected, little is lost. `Some(whether the accepted trial was
    /// linearized)`, `None` when no trial is accepted.
    fn backtrack<R: Residual<T>>(
        &self,
        c: &mut Counter<'_, T, R>,
        jacobian: &mut Vec<T>,
        at: &Point<T>,
        norm: T,
        trial: &mut Point<T>,
    ) -> Option<bool> {
        let mut t = T::one();
        for attempt in 0..=self.max_backtracks {
            for i in 0..at.x.len() {
                trial.x[i] = at.x[i] + t * at.step[i];
            }
            let linearized = attempt == 0 && at.own_step;
            let ok = if linearized {
                self.linearize(c, jacobian, trial)
            } else {
                c.eval(&trial.x, &mut trial.f)
            };
            if ok && norm2(&trial.f) < (T::one() - T::constant(1e-4) * t) * norm {
                return Some(linearized);
            }
            t *= T::constant(0.5);
        }
        None
    }

    /// Moves to the accepted `trial`, taking its F and step when it was
    /// `linearized` (by swapping the two points' buffers: the old
    /// iterate's become the next trial's, whose entries are all written
    /// before they are read) and linearizing afresh otherwise; false when
    /// that fails (the iterate then keeps the trial's residual).
    fn accept<R: Residual<T>>(
        &self,
        c: &mut Counter<'_, T, R>,
        jacobian: &mut Vec<T>,
        iterate: &mut Point<T>,
        trial: &mut Point<T>,
        linearized: bool,
    ) -> bool {
        if linearized {
            // With the problem's own step, the trial's F and step; else its F,
            // the dense Jacobian (now in `jacobian`) giving the step.
            std::mem::swap(iterate, trial);
            return true;
        }
        iterate.x.copy_from_slice(&trial.x);
        if !self.linearize(c, jacobian, iterate) {
            // The point evaluated a moment ago; keep its residual.
            iterate.f.copy_from_slice(&trial.f);
            return false;
        }
        true
    }
}

impl<T: Real> TrimSolver<T> for Newton<T> {
    fn tolerance(&self) -> T {
        self.tolerance
    }

    fn solve<R: Residual<T>>(&self, problem: &mut R, x0: &[T]) -> TrimOutcome<T> {
        let n = problem.dim();
        if n > self.max_dimension || x0.len() != n {
            let why = format!(
                "{n} unknowns ({} given) exceed the dense solver's max_dimension {}",
                x0.len(),
                self.max_dimension
            );
            return TrimOutcome {
                residual_norm: T::zero(),
                x: x0.to_vec(),
                residual: vec![T::zero(); n],
                iterations: 0,
                evaluations: 0,
                history: vec![],
                stop: StopReason::StartFailed(why),
            };
        }
        let mut c = Counter::new(problem);
        let mut jacobian = Vec::new();
        let mut iterate = Point::new(x0.to_vec());
        if !all_finite(&iterate.x) {
            let stop = StopReason::StartFailed("non-finite start".into());
            return iterate.outcome(0, 0, vec![], stop);
        }
        if !self.linearize(&mut c, &mut jacobian, &mut iterate) {
            let stop = StopReason::StartFailed("the residual could not be evaluated at the start".into());
            return iterate.outcome(0, c.evaluations, vec![], stop);
        }
        let tolerance = self.tolerance.max(c.problem.noise_floor());
        let mut norm = norm2(&iterate.f);
        let mut history = vec![norm];
        let mut trial = Point::new(vec![T::zero(); n]);
        for iteration in 0..self.max_iterations {
            if norm < tolerance {
                return iterate.outcome(iteration, c.evaluations, history, StopReason::Converged);
            }
            if !iterate.own_step {
                let Some(step) = Self::newton_step(n, &jacobian, &iterate.f) else {
                    let stop = StopReason::SingularJacobian;
                    return iterate.outcome(iteration, c.evaluations, history, stop);
                };
                iterate.step.copy_from_slice(&step);
            }
            let Some(linearized) = self.backtrack(&mut c, &mut jacobian, &iterate, norm, &mut trial) else {
                return iterate.outcome(iteration, c.evaluations, history, StopReason::NoProgress);
            };
            if !self.accept(&mut c, &mut jacobian, &mut iterate, &mut trial, linearized) {
                return iterate.outcome(iteration + 1, c.evaluations, history, StopReason::NoProgress);
            }
            norm = norm2(&iterate.f);
            history.push(norm);
        }
        let stop = if norm < tolerance {
            StopReason::Converged
        } else {
            StopReason::IterationCap
        };
        iterate.outcome(self.max_iterations, c.evaluations, history, stop)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traits::ResidualFailure;

    /// x² + y − 3 = 0, x − y² + 3 = 0 (root (1, 2)), with its Jacobian.
    struct Quadratic {
        exact: bool,
    }
    impl Residual<f64> for Quadratic {
        fn dim(&self) -> usize {
            2
        }
        fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
            f[0] = x[0] * x[0] + x[1] - 3.0;
            f[1] = x[0] - x[1] * x[1] + 3.0;
            Ok(())
        }
        fn evaluate_with_jacobian(
            &mut self,
            x: &[f64],
            f: &mut [f64],
            j: &mut [f64],
        ) -> Result<bool, ResidualFailure> {
            if !self.exact {
                return Ok(false);
            }
            self.evaluate(x, f)?;
            j.copy_from_slice(&[2.0 * x[0], 1.0, 1.0, -2.0 * x[1]]);
            Ok(true)
        }
    }

    #[test]
    fn converges_quadratically_with_an_exact_jacobian() {
        let out = Newton::default().solve(&mut Quadratic { exact: true }, &[1.3, 1.6]);
        assert_eq!(out.stop, StopReason::Converged, "{out:?}");
        assert!((out.x[0] - 1.0).abs() < 1e-11 && (out.x[1] - 2.0).abs() < 1e-11);
        // Quadratic convergence: each residual at most C times the square
        // of the last once close (C ≈ ‖J⁻¹‖ ‖F''‖, below 10 here).
        let h = &out.history;
        for k in 1..h.len() {
            if h[k - 1] < 1e-2 {
                assert!(h[k] <= 10.0 * h[k - 1] * h[k - 1], "{h:?}");
            }
        }
        let fd = Newton::default().solve(&mut Quadratic { exact: false }, &[1.3, 1.6]);
        assert_eq!(fd.stop, StopReason::Converged);
        assert!(fd.evaluations > out.evaluations, "{fd:?} {out:?}");
    }

    struct Singular;
    impl Residual<f64> for Singular {
        fn dim(&self) -> usize {
            2
        }
        fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
            // Both equations depend on x + y only: J is singular everywhere.
            f[0] = x[0] + x[1] - 1.0;
            f[1] = 2.0 * (x[0] + x[1]) - 3.0;
            Ok(())
        }
    }

    #[test]
    fn stops_with_a_reason_on_singular_or_rootless_problems() {
        let out = Newton::default().solve(&mut Singular, &[0.0, 0.0]);
        assert!(
            matches!(out.stop, StopReason::SingularJacobian | StopReason::NoProgress),
            "{out:?}"
        );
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
        let out = Newton::default().solve(&mut NoRoot, &[0.3]);
        assert_ne!(out.stop, StopReason::Converged);
        assert!(out.iterations <= Newton::<f64>::default().max_iterations);
        let small = Newton {
            max_dimension: 1,
            ..Newton::default()
        };
        let out = small.solve(&mut Quadratic { exact: true }, &[1.3, 1.6]);
        assert!(
            matches!(out.stop, StopReason::StartFailed(ref w) if w.contains("max_dimension")),
            "{out:?}"
        );
    }
}
