//! The isolated rotor (contract §5) in both formulations: the station pass at
//! a collective ([`isolated_pass`]), the trim to a thrust as a residual in
//! the collective alone for any trim solver (`IsolatedTrim`), and every
//! station inflow with the collective as one bordered Newton system
//! ([`IsolatedSystem`]).

use crate::checks::collectives_in_range;
use crate::inflow::{
    RotorInflow, RotorLocals, StationTolerance, isolated_coefficients, rotor_locals, rotor_values,
    solve_rotor_stations, station_residual,
};
use crate::models::RotorModel;
use crate::traits::{Polar, Real, Residual, ResidualFailure, TipLoss};
use crate::trim::norm2;
use crate::trim::structured::station_sums_noise_floor;

/// One pass over the isolated rotor's stations at collective `collective`
/// and climb ratio λ_c, into `state` (warm-started from its inflow).
pub fn isolated_pass<T: Real, P: Polar<T>, L: TipLoss<T>>(
    rotor: &RotorModel<T, P, L>,
    collective: T,
    climb: T,
    tolerance: &StationTolerance<T>,
    state: &mut RotorInflow<T>,
) {
    let coefficients = isolated_coefficients(climb);
    solve_rotor_stations(
        rotor.grid(),
        rotor.section_polars(),
        &rotor.tip_loss,
        collective,
        tolerance,
        state,
        |_, _| coefficients,
    );
}

/// The isolated trim residual F(θ) = C_T(θ) − C_T,req.
pub(crate) struct IsolatedTrim<'a, T: Real, P, L> {
    pub(crate) rotor: &'a RotorModel<T, P, L>,
    pub(crate) ct: T,
    pub(crate) climb: T,
    pub(crate) station: StationTolerance<T>,
    pub(crate) state: RotorInflow<T>,
}

impl<T: Real, P: Polar<T>, L: TipLoss<T>> Residual<T> for IsolatedTrim<'_, T, P, L> {
    fn dim(&self) -> usize {
        1
    }

    /// Rounding of a sum of station thrusts: 64 ε C_T (only above 1e-8 in f32).
    fn noise_floor(&self) -> T {
        T::constant(64.0) * T::epsilon() * self.ct
    }
    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        collectives_in_range(&x[..1])?;
        isolated_pass(self.rotor, x[0], self.climb, &self.station, &mut self.state);
        f[0] = self.state.ct - self.ct;
        if f[0].is_finite() {
            Ok(())
        } else {
            Err(ResidualFailure {
                reason: "non-finite thrust".into(),
            })
        }
    }
}

/// The isolated rotor trimmed to a thrust as one Newton system (contract §5):
/// unknowns x = [λ_1 … λ_N, θ_0], equations R_i = λ_i − D − P √(max(0,
/// E + T_i/F_i)) with the isolated coefficients, and C_T − C_T,req. Its
/// Jacobian is diagonal in the inflows, bordered by the collective's
/// column and the thrust row, so the Newton step costs O(N)
/// (`IsolatedSystem::bordered_step`).
pub struct IsolatedSystem<'a, T: Real, P, L> {
    rotor: &'a RotorModel<T, P, L>,
    ct_required: T,
    climb: T,
    locals: RotorLocals<T>,
    /// ∂R_i/∂λ_i and ∂R_i/∂θ_0.
    diag: Vec<T>,
    column: Vec<T>,
    /// The point the locals were last assembled at (empty: none).
    assembled_at: Vec<T>,
    /// Evaluations without the blade-element slopes ([`Self::values_only`]).
    values_only: bool,
}

impl<'a, T: Real, P: Polar<T>, L: TipLoss<T>> IsolatedSystem<'a, T, P, L> {
    /// The system of `rotor` trimmed to `ct_required` at climb ratio `climb`.
    pub fn new(rotor: &'a RotorModel<T, P, L>, ct_required: T, climb: T) -> Self {
        Self {
            rotor,
            ct_required,
            climb,
            locals: RotorLocals::empty(),
            diag: Vec::new(),
            column: Vec::new(),
            assembled_at: Vec::new(),
            values_only: false,
        }
    }

    /// The same system for evaluations only, never linearized (the
    /// sensitivities' dual-number passes): the blade-element slopes that
    /// only the Jacobian needs are not computed.
    pub fn values_only(mut self) -> Self {
        self.values_only = true;
        self
    }

    /// The same system working in the station buffers `locals` (kept from
    /// an earlier system; nothing of their content is used: every
    /// assembly writes every entry it reads).
    pub(crate) fn with_locals(mut self, locals: RotorLocals<T>) -> Self {
        self.locals = locals;
        self
    }

    /// The station buffers, for the next system ([`Self::with_locals`]).
    pub(crate) fn into_locals(self) -> RotorLocals<T> {
        self.locals
    }

    /// Evaluates R at `x`; with `linearize`, also the diagonal and the
    /// collective column (the thrust row is in `self.locals`).
    fn assemble(&mut self, x: &[T], f: &mut [T], linearize: bool) -> Result<(), ResidualFailure> {
        let n = self.rotor.grid().len();
        let theta = x[n];
        collectives_in_range(&[theta])?;
        self.assembled_at.clear();
        if self.values_only && !linearize {
            rotor_values(self.rotor, &x[..n], theta, &mut self.locals);
        } else {
            rotor_locals(self.rotor, &x[..n], theta, &mut self.locals);
        }
        self.stations(x, f, linearize);
        self.assembled_at.extend_from_slice(x);
        Ok(())
    }

    /// The stations' residuals and the thrust row from the locals at `x`
    /// (their last assembly); with `linearize`, also the diagonal and the
    /// collective column.
    fn stations(&mut self, x: &[T], f: &mut [T], linearize: bool) {
        let n = self.rotor.grid().len();
        let (g, loc) = (self.rotor.grid(), &mut self.locals);
        let c = isolated_coefficients(self.climb);
        if linearize {
            // Sized only: the loop writes every entry.
            self.diag.resize(n, T::zero());
            self.column.resize(n, T::zero());
        }
        let mut roots = std::mem::take(&mut loc.has_root);
        // The slopes are read only when linearizing (a values-only
        // assembly leaves them unsized).
        let own = linearize.then(|| loc.own_slope_data(n));
        for i in 0..n {
            let (r, tip) = (g.r[i], loc.tip[i]);
            let s = station_residual(x[i], &c, loc.q[i], r, tip);
            f[i] = s.value;
            roots[i] = !(s.radicand < T::zero());
            if let Some(own) = &own {
                let (dl, dt) = own.at(i, r, &s);
                self.diag[i] = T::one() + dl;
                self.column[i] = dt;
            }
        }
        loc.has_root = roots;
        f[n] = loc.ct - self.ct_required;
    }

    /// The Newton step of the bordered diagonal system
    /// [[diag(d), c], [tᵀ, t_θ]] Δx = −f: Δθ = (Σ t_i f_i/d_i − f_N) /
    /// (t_θ − Σ t_i c_i/d_i), Δλ_i = −(f_i + c_i Δθ)/d_i. `None` when a
    /// pivot vanishes.
    fn bordered_step(&self, f: &[T], step: &mut [T]) -> Option<()> {
        let n = self.diag.len();
        let dr = self.rotor.grid().dr;
        let (mut num, mut den) = (-f[n], self.locals.dct_dtheta);
        #[allow(clippy::needless_range_loop)] // i indexes four per-station arrays
        for i in 0..n {
            let d = self.diag[i];
            if !(d.abs() > T::zero()) {
                return None;
            }
            let t = self.locals.dq_dinflow[i] * dr;
            num += t * f[i] / d;
            den -= t * self.column[i] / d;
        }
        if !(den.abs() > T::zero()) {
            return None;
        }
        let dtheta = num / den;
        for (i, s) in step[..n].iter_mut().enumerate() {
            *s = -(f[i] + self.column[i] * dtheta) / self.diag[i];
        }
        step[n] = dtheta;
        step.iter().all(|v| v.is_finite()).then_some(())
    }

    /// The tangent solves of the implicit function theorem at `x`: each
    /// right-hand side g (∂R/∂p along one parameter direction) replaced by
    /// −J⁻¹ g by the bordered step. An error when a pivot vanishes.
    pub fn tangent_solves(&mut self, x: &[T], rhs: &mut [Vec<T>]) -> Result<(), ResidualFailure> {
        let mut f = vec![T::zero(); x.len()];
        // The last assembly (a Newton solve's convergence test) is usually
        // at `x`, its locals with their slopes: only the stations again.
        if !self.values_only && self.assembled_at == x {
            self.stations(x, &mut f, true);
        } else {
            self.assemble(x, &mut f, true)?;
        }
        let mut y = vec![T::zero(); x.len()];
        for g in rhs.iter_mut() {
            self.bordered_step(g, &mut y).ok_or_else(|| ResidualFailure {
                reason: "the isolated rotor's Jacobian is singular at the trimmed point".into(),
            })?;
            g.copy_from_slice(&y);
        }
        Ok(())
    }

    /// The rotor's C_T, C_P,i and C_P,0 at the point last evaluated.
    #[cfg(feature = "derivatives")]
    pub(crate) fn sums(&self) -> [T; 3] {
        [self.locals.ct, self.locals.cp_induced, self.locals.cp_profile]
    }

    /// The rotor's stations at `x` as the isolated solve leaves them.
    pub fn state(&mut self, x: &[T]) -> Result<RotorInflow<T>, ResidualFailure> {
        // The solver's last evaluation is usually at `x` already.
        if self.assembled_at != x {
            let mut f = vec![T::zero(); x.len()];
            self.assemble(x, &mut f, false)?;
        }
        Ok(self.locals.to_inflow(&x[..self.rotor.grid().len()]))
    }
}

impl<T: Real, P: Polar<T>, L: TipLoss<T>> Residual<T> for IsolatedSystem<'_, T, P, L> {
    fn dim(&self) -> usize {
        self.rotor.grid().len() + 1
    }

    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        self.assemble(x, f, false)
    }

    fn noise_floor(&self) -> T {
        station_sums_noise_floor(self.dim())
    }

    fn evaluate_with_jacobian(
        &mut self,
        x: &[T],
        f: &mut [T],
        jacobian: &mut [T],
    ) -> Result<bool, ResidualFailure> {
        self.assemble(x, f, true)?;
        let n = self.diag.len();
        let w = n + 1;
        jacobian.iter_mut().for_each(|v| *v = T::zero());
        let dr = self.rotor.grid().dr;
        for i in 0..n {
            jacobian[i * w + i] = self.diag[i];
            jacobian[i * w + n] = self.column[i];
            jacobian[n * w + i] = self.locals.dq_dinflow[i] * dr;
        }
        jacobian[n * w + n] = self.locals.dct_dtheta;
        Ok(true)
    }

    fn evaluate_with_step(
        &mut self,
        x: &[T],
        f: &mut [T],
        step: &mut [T],
        needed_above: T,
    ) -> Result<bool, ResidualFailure> {
        self.assemble(x, f, true)?;
        Ok(norm2(f) < needed_above || self.bordered_step(f, step).is_some())
    }
}
