//! Newton's method with the problem's own Jacobian and a dense LU solve
//! (faer), safeguarded by backtracking on ‖F‖₂. Meant for large systems
//! with an exact Jacobian, such as the monolithic coaxial solve
//! ([`crate::models::MonolithicResidual`]); problems without one are
//! differenced.

use super::{all_finite, norm2};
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
    /// Relative forward-difference step, used only for problems without a
    /// Jacobian (default √ε).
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

impl<T: Real> Newton<T> {
    /// F at x and either the Newton step (the problem's own, `have_step`)
    /// or J: the problem's Jacobian, or forward differences.
    #[allow(clippy::too_many_arguments)]
    fn linearize<R: Residual<T>>(
        &self,
        problem: &mut R,
        x: &[T],
        f: &mut [T],
        jacobian: &mut Vec<T>,
        step: &mut [T],
        have_step: &mut bool,
        evaluations: &mut usize,
    ) -> bool {
        let n = x.len();
        *evaluations += 1;
        let needed_above = self.tolerance.max(problem.noise_floor());
        match problem.evaluate_with_step(x, f, step, needed_above) {
            Ok(true) => {
                *have_step = true;
                return all_finite(f) && all_finite(step);
            }
            Ok(false) => *have_step = false,
            Err(_) => return false,
        }
        // The dense Jacobian is allocated only when the structured step is
        // not available (n² entries).
        if jacobian.len() != n * n {
            jacobian.clear();
            jacobian.resize(n * n, T::zero());
        }
        match problem.evaluate_with_jacobian(x, f, jacobian) {
            Ok(true) => return all_finite(f) && all_finite(jacobian),
            Ok(false) => {}
            Err(_) => return false,
        }
        if problem.evaluate(x, f).is_err() || !all_finite(f) {
            return false;
        }
        let mut xp = x.to_vec();
        let mut fp = vec![T::zero(); n];
        for j in 0..n {
            let h = self.fd_step * T::one().max(x[j].abs());
            xp[j] = x[j] + h;
            *evaluations += 1;
            if problem.evaluate(&xp, &mut fp).is_err() || !all_finite(&fp) {
                return false;
            }
            for i in 0..n {
                jacobian[i * n + j] = (fp[i] - f[i]) / h;
            }
            xp[j] = x[j];
        }
        true
    }

    /// The Newton step −J⁻¹F by a partially pivoted LU (in f64, whatever T);
    /// `None` when it is not finite (a singular Jacobian).
    fn newton_step(n: usize, jacobian: &[T], f: &[T]) -> Option<Vec<T>> {
        let a = Mat::<f64>::from_fn(n, n, |i, j| jacobian[i * n + j].to_f64());
        let b = Mat::<f64>::from_fn(n, 1, |i, _| -f[i].to_f64());
        let x = a.partial_piv_lu().solve(&b);
        let step: Vec<T> = (0..n).map(|i| T::constant(x[(i, 0)])).collect();
        all_finite(&step).then_some(step)
    }
}

impl<T: Real> TrimSolver<T> for Newton<T> {
    fn tolerance(&self) -> T {
        self.tolerance
    }

    fn solve<R: Residual<T>>(&self, problem: &mut R, x0: &[T]) -> TrimOutcome<T> {
        let n = problem.dim();
        let mut x = x0.to_vec();
        let mut f = vec![T::zero(); n];
        if n > self.max_dimension || x.len() != n {
            let why = format!(
                "{n} unknowns ({} given) exceed the dense solver's max_dimension {}",
                x.len(),
                self.max_dimension
            );
            return TrimOutcome {
                residual_norm: T::zero(),
                x,
                residual: f,
                iterations: 0,
                evaluations: 0,
                history: vec![],
                stop: StopReason::StartFailed(why),
            };
        }
        let mut jacobian = Vec::new();
        let mut evaluations = 0;
        let outcome = |x: Vec<T>, f: Vec<T>, it, ev, history: Vec<T>, stop| TrimOutcome {
            residual_norm: norm2(&f),
            x,
            residual: f,
            iterations: it,
            evaluations: ev,
            history,
            stop,
        };
        if !all_finite(&x) {
            let stop = StopReason::StartFailed("non-finite start".into());
            return outcome(x, f, 0, 0, vec![], stop);
        }
        let mut step = vec![T::zero(); n];
        let mut have_step = false;
        if !self.linearize(
            problem,
            &x,
            &mut f,
            &mut jacobian,
            &mut step,
            &mut have_step,
            &mut evaluations,
        ) {
            let stop = StopReason::StartFailed("the residual could not be evaluated at the start".into());
            return outcome(x, f, 0, evaluations, vec![], stop);
        }
        let tolerance = self.tolerance.max(problem.noise_floor());
        let mut norm = norm2(&f);
        let mut history = vec![norm];
        let (mut xn, mut fnew) = (vec![T::zero(); n], vec![T::zero(); n]);
        // The trial point's own step (with the problem's structured step).
        let mut step_new = vec![T::zero(); n];
        for iteration in 0..self.max_iterations {
            if norm < tolerance {
                return outcome(x, f, iteration, evaluations, history, StopReason::Converged);
            }
            if !have_step {
                let Some(s) = Self::newton_step(n, &jacobian, &f) else {
                    let stop = StopReason::SingularJacobian;
                    return outcome(x, f, iteration, evaluations, history, stop);
                };
                step.copy_from_slice(&s);
            }
            let mut t = T::one();
            let mut accepted = false;
            // With the problem's own (structured) step, the full step's
            // trial linearizes at once: accepted, it is the next iterate's
            // F and step; rejected, little is lost.
            let mut linearized = false;
            let mut have_new = false;
            for attempt in 0..=self.max_backtracks {
                for i in 0..n {
                    xn[i] = x[i] + t * step[i];
                }
                let ok = if attempt == 0 && have_step {
                    linearized = self.linearize(
                        problem,
                        &xn,
                        &mut fnew,
                        &mut jacobian,
                        &mut step_new,
                        &mut have_new,
                        &mut evaluations,
                    );
                    linearized
                } else {
                    evaluations += 1;
                    linearized = false;
                    problem.evaluate(&xn, &mut fnew).is_ok() && all_finite(&fnew)
                };
                if ok && norm2(&fnew) < (T::one() - T::constant(1e-4) * t) * norm {
                    accepted = true;
                    break;
                }
                t *= T::constant(0.5);
            }
            if !accepted {
                return outcome(x, f, iteration, evaluations, history, StopReason::NoProgress);
            }
            x.copy_from_slice(&xn);
            if linearized && have_new {
                f.copy_from_slice(&fnew);
                step.copy_from_slice(&step_new);
                have_step = true;
            } else if linearized {
                // The trial fell back to the dense Jacobian (now in `jacobian`).
                f.copy_from_slice(&fnew);
                have_step = false;
            } else if !self.linearize(
                problem,
                &x,
                &mut f,
                &mut jacobian,
                &mut step,
                &mut have_step,
                &mut evaluations,
            ) {
                // The point evaluated a moment ago; keep its residual.
                f.copy_from_slice(&fnew);
                return outcome(x, f, iteration + 1, evaluations, history, StopReason::NoProgress);
            }
            norm = norm2(&f);
            history.push(norm);
        }
        let stop = if norm < tolerance {
            StopReason::Converged
        } else {
            StopReason::IterationCap
        };
        let it = self.max_iterations;
        outcome(x, f, it, evaluations, history, stop)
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
