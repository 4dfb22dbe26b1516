//! Nonlinear least squares (Levenberg-Marquardt, dense linear algebra by
//! faer) with standard errors from the Jacobian at the optimum. Used to fit
//! polars to single-rotor data and to calibrate coupling constants.

use faer::Mat;
use faer::linalg::solvers::DenseSolveCore;
use faer::prelude::*;
use serde::{Deserialize, Serialize};

/// Why the fit stopped.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FitStop {
    /// The relative change of the cost fell below the tolerance.
    Converged,
    /// The iteration cap was reached.
    IterationCap,
    /// No damped step reduced the cost.
    NoProgress,
    /// The residual could not be evaluated at the start.
    StartFailed(String),
}

/// A fitted parameter set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitResult {
    /// Parameter names.
    pub names: Vec<String>,
    /// Starting values.
    pub start: Vec<f64>,
    /// Fitted values.
    pub values: Vec<f64>,
    /// Standard errors, s √diag((JᵀJ)⁻¹) with s² = RSS/(m − n); `None` when
    /// JᵀJ is singular or there are no spare data points.
    pub std_errors: Vec<Option<f64>>,
    /// RMS residual at the start.
    pub rms_before: f64,
    /// RMS residual at the fit.
    pub rms_after: f64,
    /// Residuals at the fit.
    pub residuals: Vec<f64>,
    /// Iterations done.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: FitStop,
}

fn rms(r: &[f64]) -> f64 {
    (r.iter().map(|x| x * x).sum::<f64>() / r.len().max(1) as f64).sqrt()
}

/// Forward-difference Jacobian (m × n) of `res` at `p` with residual `r0`,
/// relative steps of 1e-4 (at least 1e-4 × `scale`).
fn jacobian<F>(res: &mut F, p: &[f64], r0: &[f64], scale: &[f64]) -> Option<Mat<f64>>
where
    F: FnMut(&[f64], &mut [f64]) -> bool,
{
    let (m, n) = (r0.len(), p.len());
    let mut j = Mat::<f64>::zeros(m, n);
    let mut q = p.to_vec();
    let mut r = vec![0.0; m];
    for k in 0..n {
        let h = 1e-4 * p[k].abs().max(scale[k]);
        q[k] = p[k] + h;
        if !res(&q, &mut r) {
            q[k] = p[k] - h;
            if !res(&q, &mut r) {
                return None;
            }
        }
        let step = q[k] - p[k];
        for i in 0..m {
            j[(i, k)] = (r[i] - r0[i]) / step;
        }
        q[k] = p[k];
    }
    Some(j)
}

/// A fit has converged when an accepted step moves every parameter by less
/// than this fraction of its standard error (or the cost by less than a
/// relative 1e-10): in a flat valley (parameters the data barely tell
/// apart) the cost keeps falling by tiny amounts along it, and further
/// steps are far inside the parameters' uncertainty.
pub const STEP_BY_UNCERTAINTY: f64 = 1e-3;

/// Minimises ½‖r(p)‖² from `start` by Levenberg-Marquardt. `res(p, r)`
/// writes the m residuals and returns false where they do not exist (a
/// rejected point). `scale` is each parameter's typical size (for
/// finite-difference steps). Always terminates.
pub fn levenberg_marquardt<F>(names: &[&str], start: &[f64], scale: &[f64], m: usize, res: F) -> FitResult
where
    F: FnMut(&[f64], &mut [f64]) -> bool,
{
    minimise(names, start, scale, m, res, false)
}

/// As [`levenberg_marquardt`], and also converged when a step is
/// negligible against the parameters' uncertainty
/// ([`STEP_BY_UNCERTAINTY`]): the `calibrate` command's fit, whose
/// parameters (A, B, K_t) the data often barely tell apart.
pub fn levenberg_marquardt_within_uncertainty<F>(
    names: &[&str],
    start: &[f64],
    scale: &[f64],
    m: usize,
    res: F,
) -> FitResult
where
    F: FnMut(&[f64], &mut [f64]) -> bool,
{
    minimise(names, start, scale, m, res, true)
}

fn minimise<F>(
    names: &[&str],
    start: &[f64],
    scale: &[f64],
    m: usize,
    mut res: F,
    by_uncertainty: bool,
) -> FitResult
where
    F: FnMut(&[f64], &mut [f64]) -> bool,
{
    let n = start.len();
    let mut p = start.to_vec();
    let mut r = vec![0.0; m];
    let base = |stop, r: &[f64], p: Vec<f64>, it, before: f64, se: Vec<Option<f64>>| FitResult {
        names: names.iter().map(|s| s.to_string()).collect(),
        start: start.to_vec(),
        values: p,
        std_errors: se,
        rms_before: before,
        rms_after: rms(r),
        residuals: r.to_vec(),
        iterations: it,
        stop,
    };
    if !res(&p, &mut r) || r.iter().any(|x| !x.is_finite()) {
        return base(
            FitStop::StartFailed("residuals undefined at the start".into()),
            &r,
            p,
            0,
            f64::NAN,
            vec![None; n],
        );
    }
    let before = rms(&r);
    let mut cost = r.iter().map(|x| x * x).sum::<f64>();
    let mut lambda = 1e-3;
    let mut stop = FitStop::IterationCap;
    let mut it = 0;
    let mut trial = vec![0.0; m];
    let mut last_j = None;
    while it < 60 {
        it += 1;
        let Some(j) = jacobian(&mut res, &p, &r, scale) else {
            stop = FitStop::NoProgress;
            break;
        };
        let jt = j.transpose();
        let a = jt * &j;
        let rv = Mat::<f64>::from_fn(m, 1, |i, _| r[i]);
        let g = jt * &rv;
        // The parameters' current uncertainty: a step far below it changes
        // nothing the data can tell apart.
        let uncertainty = if by_uncertainty {
            standard_errors(Some(j.clone()), cost, m, n)
        } else {
            vec![None; n]
        };
        last_j = Some(j);
        let state = (&mut p, &mut r[..], &mut cost, &mut lambda);
        match damped_step(&mut res, (&a, &g), &uncertainty, state, &mut trial) {
            Some(true) => stop = FitStop::Converged,
            Some(false) => {}
            None => {
                // No damped step lowers the cost: a (local) minimum to the
                // precision of the residuals.
                stop = FitStop::Converged;
                break;
            }
        }
        if stop == FitStop::Converged {
            break;
        }
    }
    // Standard errors from the Jacobian at the optimum.
    let j = jacobian(&mut res, &p, &r, scale).or(last_j);
    let se = standard_errors(j, cost, m, n);
    base(stop, &r, p, it, before, se)
}

/// One Levenberg-Marquardt step from the parameters `p` with residuals `r`
/// and cost Σr², normal matrix JᵀJ `a` and gradient Jᵀr `g`: the damping
/// `lambda` raised fourfold (at most 12 times) until a step lowers the
/// cost. An accepted step updates `p`, `r`, the cost and the damping and
/// says whether the fit has converged (a relative gain below 1e-10, or
/// every step below [`STEP_BY_UNCERTAINTY`] of its parameter's
/// uncertainty); `None` when no step lowers the cost.
fn damped_step<F>(
    res: &mut F,
    (a, g): (&Mat<f64>, &Mat<f64>),
    uncertainty: &[Option<f64>],
    (p, r, cost, lambda): (&mut Vec<f64>, &mut [f64], &mut f64, &mut f64),
    trial: &mut [f64],
) -> Option<bool>
where
    F: FnMut(&[f64], &mut [f64]) -> bool,
{
    let n = p.len();
    for _ in 0..12 {
        let step = damped(a, *lambda).partial_piv_lu().solve(g);
        let q: Vec<f64> = (0..n).map(|k| p[k] - step[(k, 0)]).collect();
        if q.iter().all(|x| x.is_finite()) && res(&q, trial) && trial.iter().all(|x| x.is_finite()) {
            let c = trial.iter().map(|x| x * x).sum::<f64>();
            if c < *cost {
                let q_step: Vec<f64> = (0..n).map(|k| q[k] - p[k]).collect();
                let gain = (*cost - c) / cost.max(1e-300);
                *p = q;
                r.copy_from_slice(trial);
                *cost = c;
                *lambda = (*lambda / 3.0).max(1e-12);
                let negligible = (0..n)
                    .all(|k| uncertainty[k].is_some_and(|se| (q_step[k]).abs() <= STEP_BY_UNCERTAINTY * se));
                return Some(gain < 1e-10 || negligible);
            }
        }
        *lambda *= 4.0;
    }
    None
}

/// JᵀJ with `lambda` times its diagonal (at least 1e-300) added to the
/// diagonal: the damped normal matrix of a Levenberg-Marquardt step.
fn damped(a: &Mat<f64>, lambda: f64) -> Mat<f64> {
    let n = a.nrows();
    Mat::<f64>::from_fn(n, n, |i, k| {
        a[(i, k)]
            + if i == k {
                lambda * a[(i, i)].max(1e-300)
            } else {
                0.0
            }
    })
}

/// s √diag((JᵀJ)⁻¹) with s² = `cost` / (m − n), from the Jacobian `j` of
/// the m residuals in the n parameters; `None` where there is no Jacobian,
/// no spare data point or the value is not finite.
fn standard_errors(j: Option<Mat<f64>>, cost: f64, m: usize, n: usize) -> Vec<Option<f64>> {
    match j {
        Some(j) if m > n => {
            let a = j.transpose() * &j;
            let s2 = cost / (m - n) as f64;
            let inv = a.partial_piv_lu().inverse();
            (0..n)
                .map(|k| Some((s2 * inv[(k, k)]).sqrt()).filter(|v| v.is_finite()))
                .collect()
        }
        _ => vec![None; n],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fits_a_known_exponential() {
        // y = 2 e^{0.5 x} exactly: the fit recovers (2, 0.5) with zero residual.
        let xs: Vec<f64> = (0..10).map(|i| i as f64 * 0.3).collect();
        let ys: Vec<f64> = xs.iter().map(|x| 2.0 * (0.5 * x).exp()).collect();
        let f = levenberg_marquardt(&["a", "b"], &[1.0, 0.1], &[1.0, 1.0], xs.len(), |p, r| {
            for i in 0..xs.len() {
                r[i] = p[0] * (p[1] * xs[i]).exp() - ys[i];
            }
            true
        });
        assert_eq!(f.stop, FitStop::Converged);
        assert!(
            (f.values[0] - 2.0).abs() < 1e-6 && (f.values[1] - 0.5).abs() < 1e-6,
            "{:?}",
            f.values
        );
        assert!(f.rms_after < 1e-8 && f.rms_before > 0.1);
    }

    #[test]
    fn standard_errors_of_a_straight_line_by_hand() {
        // y = p0 + p1 x: the textbook
        // covariance s² (XᵀX)⁻¹.
        let xs = [0.0, 1.0, 2.0, 3.0];
        let ys = [0.1, 0.9, 2.1, 2.9];
        let f = levenberg_marquardt(&["p0", "p1"], &[0.0, 0.0], &[1.0, 1.0], 4, |p, r| {
            for i in 0..4 {
                r[i] = p[0] + p[1] * xs[i] - ys[i];
            }
            true
        });
        // OLS: slope = 0.96, intercept = 0.06; residuals −0.04, 0.12, −0.12,
        // 0.04, RSS = 0.032, s² = RSS/(4 − 2) = 0.016;
        // (XᵀX)⁻¹ = [[0.7, -0.3], [-0.3, 0.2]].
        assert!((f.values[1] - 0.96).abs() < 1e-8 && (f.values[0] - 0.06).abs() < 1e-8);
        let se0 = (0.016_f64 * 0.7).sqrt();
        let se1 = (0.016_f64 * 0.2).sqrt();
        assert!((f.std_errors[0].unwrap() - se0).abs() < 1e-5);
        assert!((f.std_errors[1].unwrap() - se1).abs() < 1e-5);
    }
}
