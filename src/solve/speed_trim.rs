//! The trim by speed at fixed pitch, as a coaxial drone's motors trim it:
//! both rotors' speeds to torque balance and a total thrust, or one scale
//! on both (their ratio held) to the thrust.
//!
//! The unknowns are the two rotors' speeds as multiples x_u, x_l of a
//! reference pair of speeds (Ω_0 for the upper rotor, s_0 Ω_0 for the
//! lower). Each evaluation is a whole fixed-pitch solve at the trial
//! speeds, which the caller supplies (a pair with speed ratio s = s_0 x_l/x_u
//! at climb ratio λ_c/x_u, or a case rebuilt at those speeds where its
//! polars depend on the Reynolds number). With the trial's coefficients by
//! its own upper Ω_u R = x_u Ω_0 R, the residual is
//!
//! ```text
//! F_1 = (C_Qu − C_Ql)/(|C_Qu| + |C_Ql|),  F_2 = (x_u² (C_Tu + C_Tl) − C_T,req)/C_T,req,
//! ```
//!
//! C_Q = C_P/s for the lower rotor, C_T,req by Ω_0 R (x_u² C_T is a thrust
//! coefficient by Ω_0 R). `hold_ratio` keeps x_l = x_u and solves F_2
//! alone. Where the coefficients depend on the speeds only through their
//! ratio (`scale_free`: hover, polars without a Reynolds number), F_2 is
//! solved exactly by x_u² = C_T,req/(C_Tu + C_Tl) once F_1 is, so only
//! F_1 is iterated, in x_l/x_u (and nothing is, with the ratio held).
//! Both residuals are relative, solved to ‖F‖₂ < [`SPEED_TRIM_TOLERANCE`]
//! by the trim layer's [`Broyden`] from x = 1, its first Jacobian the
//! isolated-propeller scaling (each rotor's C_T and C_Q by its own Ω R
//! fixed: C_Ql ∝ s², C_Tl ∝ s², [`scaling_jacobian`]), then updated.

use super::CoaxialSolution;
use crate::error::{InputError, SolveError};
use crate::traits::{Residual, ResidualFailure, StopReason, TrimSolver};
use crate::trim::Broyden;

/// The speed trim's ‖F‖₂ tolerance: its residuals are relative, the torque
/// difference over the torques' sum and the thrust error over the thrust,
/// so both are met to about 1e-10 of their size.
pub const SPEED_TRIM_TOLERANCE: f64 = 1e-10;

/// What a speed trim is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTarget {
    /// The reference speeds' ratio s_0 = Ω_l/Ω_u.
    pub ratio: f64,
    /// The total thrust coefficient by the reference upper speed Ω_0 R.
    pub ct_required: f64,
    /// Keep x_l = x_u (the ratio s_0) and solve the thrust alone.
    pub hold_ratio: bool,
    /// The trial's coefficients depend on the speeds only through their
    /// ratio (hover, polars without a Reynolds number): the thrust is then
    /// met by scaling both speeds, without iterating on it.
    pub scale_free: bool,
}

/// A speed trim's outcome: the speeds found and how the root finder went.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedTrimReport {
    /// The speeds found as multiples [x_u, x_l] of the reference speeds.
    pub speeds: [f64; 2],
    /// The lower rotor's speed over the upper's at the speeds found.
    pub speed_ratio: f64,
    /// Accepted iterations of the root finder.
    pub iterations: usize,
    /// Residual evaluations: each a whole fixed-pitch solve, or with
    /// `monolithic` one evaluation of the Newton system.
    pub evaluations: usize,
    /// Whether the speeds were found inside the monolithic Newton system
    /// (hover: the speed ratio and the thrust's scale as its border
    /// unknowns) rather than by fixed-pitch trials.
    pub monolithic: bool,
}

/// What a speed trim asks of one trial.
struct SpeedResidual<F, S> {
    solve: F,
    target: SpeedTarget,
    /// The last solved trial: its speeds and what the caller's solve gave.
    last: Option<([f64; 2], S)>,
    /// Why the last failed trial failed.
    failure: Option<String>,
}

/// The trial's torque balance F_1 and thrust F_2 residuals, and the
/// slopes of F_1 in ln s and of x_u² C_T/C_T,req in ln x_u and ln x_l
/// (the scaling model of [`scaling_jacobian`]).
struct TrialResiduals {
    torque: f64,
    thrust: f64,
    torque_by_ln_ratio: f64,
    thrust_by_ln_speeds: [f64; 2],
}

/// F_1, F_2 and their isolated-propeller slopes at a trial: at fixed
/// coefficients by each rotor's own Ω R, C_Ql and C_Tl by the upper Ω R
/// grow as s², so ∂F_1/∂ln s = −4 C_Qu C_Ql/(|C_Qu| + |C_Ql|)²; by Ω_0 R
/// the upper thrust is x_u² C_Tu and the lower x_l² s_0² C_Tl,own, so
/// x_u² C_T/C_T,req has slopes 2 x_u² C_Tu/C_T,req in ln x_u and
/// 2 x_u² C_Tl/C_T,req in ln x_l.
fn trial_residuals(sol: &CoaxialSolution<f64>, s: f64, xu: f64, ct_required: f64) -> TrialResiduals {
    let (u, l) = (&sol.upper, &sol.lower);
    let (qu, ql) = (u.cp, l.cp / s);
    let sum = (qu.abs() + ql.abs()).max(f64::MIN_POSITIVE);
    let scale = xu * xu / ct_required;
    TrialResiduals {
        torque: (qu - ql) / sum,
        thrust: scale * (u.ct + l.ct) - 1.0,
        torque_by_ln_ratio: -4.0 * qu * ql / (sum * sum),
        thrust_by_ln_speeds: [2.0 * scale * u.ct, 2.0 * scale * l.ct],
    }
}

/// The first Jacobian of the speed trim's unknowns (row-major) from the
/// slopes of [`trial_residuals`]: in x_l/x_u alone (scale-free), in x
/// with the ratio held, or in (x_u, x_l), with s = s_0 x_l/x_u.
fn scaling_jacobian(t: &TrialResiduals, target: &SpeedTarget, x: &[f64], jacobian: &mut [f64]) {
    let [tu, tl] = t.thrust_by_ln_speeds;
    match (target.scale_free, target.hold_ratio) {
        (true, _) => jacobian[0] = t.torque_by_ln_ratio / x[0],
        (false, true) => jacobian[0] = (tu + tl) / x[0],
        (false, false) => {
            let q = t.torque_by_ln_ratio;
            jacobian.copy_from_slice(&[-q / x[0], q / x[1], tu / x[0], tl / x[1]]);
        }
    }
}

impl<F, S> SpeedResidual<F, S>
where
    F: FnMut([f64; 2], f64) -> Result<S, String>,
    S: AsRef<CoaxialSolution<f64>>,
{
    /// The trial speeds at unknowns `x`: scale-free trials at x_u = 1.
    fn speeds(&self, x: &[f64]) -> [f64; 2] {
        match (self.target.scale_free, self.target.hold_ratio) {
            (true, true) => [1.0, 1.0],
            (true, false) => [1.0, x[0]],
            (false, true) => [x[0], x[0]],
            (false, false) => [x[0], x[1]],
        }
    }

    fn solve_at(&mut self, x: [f64; 2]) -> Result<S, String> {
        if !(x[0] > 0.0 && x[1] > 0.0) {
            return Err(format!("a trial speed multiple {x:?} is not positive"));
        }
        (self.solve)(x, self.target.ratio * x[1] / x[0])
    }

    /// Solves the trial at `x` into `f`, returning its residuals.
    fn trial(&mut self, x: &[f64], f: &mut [f64]) -> Result<TrialResiduals, ResidualFailure> {
        let speeds = self.speeds(x);
        let solved = self.solve_at(speeds).map_err(|reason| {
            self.failure = Some(reason.clone());
            ResidualFailure { reason }
        })?;
        let s = self.target.ratio * speeds[1] / speeds[0];
        let t = trial_residuals(solved.as_ref(), s, speeds[0], self.target.ct_required);
        match (self.target.scale_free, self.target.hold_ratio) {
            (true, true) => {}
            (true, false) => f[0] = t.torque,
            (false, true) => f[0] = t.thrust,
            (false, false) => f.copy_from_slice(&[t.torque, t.thrust]),
        }
        self.last = Some((speeds, solved));
        Ok(t)
    }
}

impl<F, S> Residual<f64> for SpeedResidual<F, S>
where
    F: FnMut([f64; 2], f64) -> Result<S, String>,
    S: AsRef<CoaxialSolution<f64>>,
{
    fn dim(&self) -> usize {
        match (self.target.scale_free, self.target.hold_ratio) {
            (true, true) => 0,
            (false, false) => 2,
            _ => 1,
        }
    }

    fn evaluate(&mut self, x: &[f64], f: &mut [f64]) -> Result<(), ResidualFailure> {
        self.trial(x, f).map(|_| ())
    }

    fn evaluate_with_jacobian(
        &mut self,
        x: &[f64],
        f: &mut [f64],
        jacobian: &mut [f64],
    ) -> Result<bool, ResidualFailure> {
        let t = self.trial(x, f)?;
        scaling_jacobian(&t, &self.target, x, jacobian);
        Ok(true)
    }
}

/// Trims a fixed-pitch pair by its speeds to `target`; `solve(x, s)`
/// solves the pair at speed multiples x = [x_u, x_l] (speed ratio s = s_0
/// x_l/x_u), its coefficients by x_u Ω_0 R. Returns the report and the
/// last solve, at the speeds found: for a scale-free target, the trial at
/// x_u = 1 and the speeds found, whose coefficients are the same.
pub fn trim_by_speeds<F, S>(target: SpeedTarget, solve: F) -> Result<(SpeedTrimReport, S), SolveError>
where
    F: FnMut([f64; 2], f64) -> Result<S, String>,
    S: AsRef<CoaxialSolution<f64>>,
{
    crate::checks::positive("speed trim: thrust", target.ct_required)?;
    crate::checks::positive("speed trim: speed ratio", target.ratio)?;
    let mut problem = SpeedResidual {
        solve,
        target,
        last: None,
        failure: None,
    };
    let solver = Broyden {
        tolerance: SPEED_TRIM_TOLERANCE,
        max_step: 0.2,
        problem_jacobian: true,
        ..Broyden::default()
    };
    let start = vec![1.0; problem.dim()];
    let out = if start.is_empty() {
        // Nothing to iterate: the one trial at the reference ratio.
        let mut none = [];
        problem.evaluate(&[], &mut none).map(|()| None)
    } else {
        Ok(Some(solver.solve(&mut problem, &start)))
    };
    let start_failed = |why: &Option<String>| {
        let why = why.as_deref().unwrap_or("the trial did not solve");
        InputError::new(
            "speed trim",
            format!("cannot solve the pair at its starting speeds: {why}"),
        )
    };
    let out = match out {
        Err(_) => return Err(start_failed(&problem.failure).into()),
        Ok(Some(out)) if matches!(out.stop, StopReason::StartFailed(_)) => {
            return Err(start_failed(&problem.failure).into());
        }
        Ok(Some(out)) => Some(super::converged("speed", out, SPEED_TRIM_TOLERANCE)?),
        Ok(None) => None,
    };
    let x = out.as_ref().map_or(vec![], |o| o.x.clone());
    let trial = problem.speeds(&x);
    let solved = match problem.last.take() {
        Some((at, s)) if at == trial => s,
        _ => problem
            .solve_at(trial)
            .map_err(|e| SolveError::from(InputError::new("speed trim", e)))?,
    };
    let speeds = found_speeds(&target, trial, solved.as_ref())?;
    let report = SpeedTrimReport {
        speeds,
        speed_ratio: target.ratio * speeds[1] / speeds[0],
        iterations: out.as_ref().map_or(0, |o| o.iterations),
        evaluations: out.as_ref().map_or(1, |o| o.evaluations),
        monolithic: false,
    };
    Ok((report, solved))
}

/// The speeds found from the last trial's: scale-free, both scaled by
/// x_u = √(C_T,req/(C_Tu + C_Tl)) to meet the thrust.
fn found_speeds(
    target: &SpeedTarget,
    trial: [f64; 2],
    sol: &CoaxialSolution<f64>,
) -> Result<[f64; 2], SolveError> {
    if !target.scale_free {
        return Ok(trial);
    }
    let ct = sol.upper.ct + sol.lower.ct;
    if !(ct > 0.0) {
        let why =
            format!("the pair's total C_T at these pitches is {ct:.4e}: no speed makes the thrust asked for");
        return Err(InputError::new("speed trim", why).into());
    }
    let xu = (target.ct_required / ct).sqrt();
    Ok([xu * trial[0], xu * trial[1]])
}

impl AsRef<CoaxialSolution<f64>> for CoaxialSolution<f64> {
    fn as_ref(&self) -> &CoaxialSolution<f64> {
        self
    }
}

impl AsRef<CoaxialSolution<f64>> for super::CoaxialTrim<f64> {
    fn as_ref(&self) -> &CoaxialSolution<f64> {
        &self.solution
    }
}

/// A fixed-pitch trial's solution and which solve produced it.
struct FixedPitch {
    solution: CoaxialSolution<f64>,
    solved_by: super::SolvedBy,
}

impl AsRef<CoaxialSolution<f64>> for FixedPitch {
    fn as_ref(&self) -> &CoaxialSolution<f64> {
        &self.solution
    }
}

impl<P, L, W, C> crate::models::CoaxialRotor<f64, P, L, W, C>
where
    P: crate::traits::Polar<f64> + Clone,
    L: crate::traits::TipLoss<f64> + Clone,
    W: crate::traits::WakeContraction<f64> + Clone,
    C: crate::traits::CoaxialCoupling<f64> + Clone,
{
    /// Trims the pair at fixed `collectives` (radians) by its speeds
    /// ([`trim_by_speeds`]) to `ct_required` (by the upper rotor's present
    /// Ω R) at Z/d and climb ratio λ_c (by the same Ω R; the climb speed
    /// is held as the speeds change): both speeds to torque balance, or
    /// with `hold_ratio` one scale on both. The reference speeds are the
    /// pair's present ones (its [`speed_ratio`](Self::speed_ratio)). For
    /// polars that do not depend on the Reynolds number (the speeds then
    /// enter only through their ratio and λ_c, and in hover only through
    /// their ratio); a case whose polars do is rebuilt at each trial speed
    /// by [`crate::case::Case::trim_speeds`]. Each trial starts from the
    /// previous one's coupling state. Returns the report and the point at
    /// the speeds found, reported like [`Self::at_collectives`]'s (its
    /// coefficients by the upper rotor's Ω R found, the loss factors by
    /// reference rotors at its thrust), with the speed trim's iterations
    /// and fixed-pitch solves in its trim report.
    pub fn trim_speeds<S>(
        &self,
        collectives: [f64; 2],
        ct_required: f64,
        (z_over_d, climb): (f64, f64),
        hold_ratio: bool,
        settings: &super::SolverSettings<f64, S>,
    ) -> Result<(SpeedTrimReport, super::CoaxialTrim<f64>), SolveError>
    where
        S: TrimSolver<f64>,
    {
        super::point::check_point(z_over_d, climb)?;
        let target = SpeedTarget {
            ratio: self.speed_ratio(),
            ct_required,
            hold_ratio,
            scale_free: climb == 0.0,
        };
        let newton_first = matches!(
            settings.method,
            super::CoaxialMethod::Newton | super::CoaxialMethod::NewtonThenNested
        );
        if target.scale_free && !hold_ratio && newton_first {
            crate::checks::positive("speed trim: thrust", ct_required)?;
            if let Ok((report, pair, last)) = self.speed_newton(collectives, ct_required, z_over_d, settings)
            {
                let mut trim = pair.fixed_pitch_point(last, super::SolvedBy::Newton, settings)?;
                trim.trim.iterations = report.iterations;
                trim.trim.evaluations = report.evaluations;
                return Ok((report, trim));
            }
        }
        let mut warm = None;
        let (report, last) = trim_by_speeds(target, |x, s| {
            let pair = self.clone().with_speed_ratio(s).map_err(|e| e.to_string())?;
            let point = (z_over_d, climb / x[0]);
            let ((solution, state), solved_by) = pair
                .solve_at_collectives_from(collectives, point, settings, warm.as_ref())
                .map_err(|e| e.to_string())?;
            warm = Some(state);
            Ok(FixedPitch { solution, solved_by })
        })?;
        let pair = self.clone().with_speed_ratio(report.speed_ratio)?;
        let mut trim = pair.fixed_pitch_point(last.solution, last.solved_by, settings)?;
        trim.trim.iterations = report.iterations;
        trim.trim.evaluations = report.evaluations;
        Ok((report, trim))
    }

    /// The hover speed trim by both speeds as one Newton solve of the
    /// inflows with μ = x_u² and the speed ratio s as its border unknowns
    /// ([`crate::formulation::monolithic::MonolithicResidual::speed_trimmed`]),
    /// from [`Self::speed_trim_start`]. Returns the report, the pair at
    /// the speed ratio found and its solution there (coefficients by the
    /// upper rotor's Ω R found, as the scale-free trial's); an error where
    /// Newton does not converge (the caller then trims by
    /// [`trim_by_speeds`]).
    fn speed_newton<S>(
        &self,
        collectives: [f64; 2],
        ct_required: f64,
        z_over_d: f64,
        settings: &super::SolverSettings<f64, S>,
    ) -> Result<(SpeedTrimReport, Self, CoaxialSolution<f64>), SolveError>
    where
        S: TrimSolver<f64>,
    {
        use crate::formulation::monolithic::MonolithicResidual;
        let ratio = self.speed_ratio();
        // The upper rotor the speed reference (its speed ratio 1).
        let pair = self.clone().with_speed_ratio(ratio)?;
        let (out, state) = {
            let mut problem = MonolithicResidual::speed_trimmed(&pair, collectives, ct_required, z_over_d);
            let x0 = pair.speed_trim_start(collectives, ct_required, settings)?;
            let out = Self::run_newton(&mut problem, &x0, settings)?;
            let state = Self::monolithic_state(&mut problem, &out.x)?;
            (out, state)
        };
        let n = out.x.len();
        let (mu, s) = (out.x[n - 2], out.x[n - 1]);
        if !(mu > 0.0 && s > 0.0) {
            return Err(InputError::new("speed trim", format!("μ {mu} and s {s} must be positive")).into());
        }
        let at_speed = pair.with_speed_ratio(s)?;
        let solution =
            Self::finite(at_speed.solution(z_over_d, 0.0, collectives, &state, Self::no_sweeps()))?;
        let xu = mu.sqrt();
        let report = SpeedTrimReport {
            speeds: [xu, xu * s / ratio],
            speed_ratio: s,
            iterations: out.iterations,
            evaluations: out.evaluations,
            monolithic: true,
        };
        Ok((report, at_speed, solution))
    }

    /// The speed trim's start: both rotors at the inflow of the upper
    /// rotor with twice its blades at its collective, alone (nearer the
    /// pair's than each rotor alone, whose lower rotor would see none of
    /// the upper wake), μ = C_T,req over that rotor's C_T (the pair's
    /// total at equal speeds) and s at the pair's ratio.
    fn speed_trim_start<S>(
        &self,
        collectives: [f64; 2],
        ct_required: f64,
        settings: &super::SolverSettings<f64, S>,
    ) -> Result<Vec<f64>, SolveError>
    where
        S: TrimSolver<f64>,
    {
        let doubled = self.upper.with_blades(2 * self.upper.geometry().blades())?;
        let alone = doubled.solve_isolated(collectives[0], 0.0, settings)?;
        let ct = alone.performance.ct;
        let mu = if ct > 0.0 { ct_required / ct } else { 1.0 };
        let mut x = alone.sections.inflow.clone();
        if x.len() == self.lower.grid().len() {
            x.extend_from_within(..);
        } else {
            let lower = self.lower.solve_isolated(collectives[1], 0.0, settings)?;
            x.extend_from_slice(&lower.sections.inflow);
        }
        x.extend([mu, self.speed_ratio()]);
        Ok(x)
    }
}
