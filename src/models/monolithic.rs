//! The monolithic coaxial system: every station inflow of both rotors and
//! (when trimmed) the two collectives as one unknown vector, with its exact
//! Jacobian, for Newton's method ([`crate::trim::Newton`]).
//!
//! Unknowns x = [λ_u,1 … λ_u,N_u, λ_l,1 … λ_l,N_l, θ_u, θ_l]. Equations:
//! at every station the momentum balance of the coupling model with the
//! other rotor's *current* data (no lag),
//!
//! ```text
//! R_i = λ_i − D_i − P_i √(max(0, E_i + T_i/F_i))
//! ```
//!
//! which is zero exactly at the coupling iteration's fixed point (a station
//! without an admissible root has λ = D and E + T/F < 0 there, SPEC §6),
//! then the trim equations: the target (torque balance or thrust ratio) and
//! C_Tu + C_Tl − C_T,req. K_u is the wake model's at the current C_Tu.
//!
//! The Jacobian is assembled by the chain rule from the models' exact
//! partial derivatives ([`crate::traits::Polar::cl_slope`],
//! [`crate::traits::TipLoss::inflow_slope`],
//! [`crate::traits::WakeContraction::contraction_slopes`],
//! [`crate::traits::CoaxialCoupling::upper_station_partials`]) and the
//! derivatives of the linear interpolation between stations. Two places
//! are not differentiable and are taken one-sided: the jump of a lower
//! station across the wake edge r = K_u r_tip (its `inside` flag is held),
//! and the root-to-no-root kink of a station (the branch at the current
//! point is differentiated).

use crate::inflow::{RotorInflow, angle_of_attack};
use crate::models::coaxial::{CoaxialRotor, CoaxialState, TrimTarget};
use crate::models::geometry::StationGrid;
use crate::models::rotor::RotorModel;
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, Residual, ResidualFailure, StationCoefficients, TipLoss,
    TipLossInput, UpperStationInput, WakeContraction, WakeInput,
};

/// Linear interpolation between stations as weights: the value is
/// `w0 y[j0] + w1 y[j1]` and its derivative in x is `(y[j1] − y[j0]) dw`
/// (held ends: w1 = 0, dw = 0), matching [`crate::models::geometry`]'s
/// held interpolation.
#[derive(Debug, Clone, Copy)]
struct Weights<T> {
    j0: usize,
    j1: usize,
    w0: T,
    w1: T,
    dw: T,
}

fn weights<T: Real>(xs: &[T], x: T) -> Weights<T> {
    let n = xs.len();
    let held = |j| Weights {
        j0: j,
        j1: j,
        w0: T::one(),
        w1: T::zero(),
        dw: T::zero(),
    };
    if x <= xs[0] {
        return held(0);
    }
    if x >= xs[n - 1] {
        return held(n - 1);
    }
    let j = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1);
    let width = xs[j] - xs[j - 1];
    let t = (x - xs[j - 1]) / width;
    Weights {
        j0: j - 1,
        j1: j,
        w0: T::one() - t,
        w1: t,
        dw: T::one() / width,
    }
}

impl<T: Real> Weights<T> {
    fn value(&self, y: &[T]) -> T {
        y[self.j0] + self.w1 * (y[self.j1] - y[self.j0])
    }
    fn slope(&self, y: &[T]) -> T {
        (y[self.j1] - y[self.j0]) * self.dw
    }
}

/// One rotor's station quantities at given inflows and collective, with
/// their derivatives (each station's depend only on its own λ and θ).
#[derive(Debug, Clone)]
struct RotorLocals<T> {
    /// Loading density q = dC_T/dr = ½ σ c_l r².
    q: Vec<T>,
    dq_dinflow: Vec<T>,
    dq_dtheta: Vec<T>,
    /// Tip-loss factor F and ∂F/∂λ.
    tip: Vec<T>,
    dtip_dinflow: Vec<T>,
    alpha: Vec<T>,
    /// ∂C_P/∂λ per station.
    dcp_dinflow: Vec<T>,
    /// Whether the station's momentum equation has an admissible root at
    /// the current point: at a solution λ = D + P√S with S ≥ 0 where it
    /// has one, and λ = D with S < 0 where it has not (SPEC §6).
    has_root: Vec<bool>,
    ct: T,
    dct_dtheta: T,
    cp_induced: T,
    cp_profile: T,
    dcp_dtheta: T,
}

fn rotor_locals<T, P, L>(rotor: &RotorModel<T, P, L>, inflow: &[T], theta: T, out: &mut RotorLocals<T>)
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
{
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let n = g.len();
    out.has_root.clear();
    out.has_root.resize(n, true);
    for v in [
        &mut out.q,
        &mut out.dq_dinflow,
        &mut out.dq_dtheta,
        &mut out.tip,
        &mut out.dtip_dinflow,
        &mut out.alpha,
        &mut out.dcp_dinflow,
    ] {
        v.clear();
        v.resize(n, T::zero());
    }
    let half = T::from_f64(0.5);
    let (mut ct, mut dct, mut cpi, mut cp0, mut dcp) =
        (T::zero(), T::zero(), T::zero(), T::zero(), T::zero());
    #[allow(clippy::needless_range_loop)] // k indexes eight per-station arrays
    for k in 0..n {
        let (r, sigma, lam) = (g.r[k], g.solidity[k], inflow[k]);
        let polar = polars.at(k);
        let alpha = angle_of_attack(g.pitch(k, theta), lam, r);
        let (cl, cl1) = (polar.cl(alpha), polar.cl_slope(alpha));
        let (cd, cd1) = (polar.cd(alpha), polar.cd_slope(alpha));
        // q = ½σ c_l r², ∂α/∂λ = −1/r, ∂α/∂θ = pitch_scale.
        let q = half * sigma * cl * r * r;
        let dq_dl = -half * sigma * cl1 * r;
        let dq_dt = half * sigma * cl1 * r * r * g.pitch_scale[k];
        let profile = half * sigma * cd * r * r * r * g.dr;
        let dprofile_dl = -half * sigma * cd1 * r * r * g.dr;
        let dprofile_dt = half * sigma * cd1 * r * r * r * g.dr * g.pitch_scale[k];
        let input = TipLossInput {
            r,
            inflow: lam,
            blades: g.blades,
            root_radius: g.root_radius,
            tip_radius: g.tip_radius,
        };
        out.q[k] = q;
        out.dq_dinflow[k] = dq_dl;
        out.dq_dtheta[k] = dq_dt;
        out.tip[k] = rotor.tip_loss.factor(&input);
        out.dtip_dinflow[k] = rotor.tip_loss.inflow_slope(&input);
        out.alpha[k] = alpha;
        out.has_root[k] = true;
        out.dcp_dinflow[k] = (q + lam * dq_dl) * g.dr + dprofile_dl;
        ct += q * g.dr;
        dct += dq_dt * g.dr;
        cpi += lam * q * g.dr;
        cp0 += profile;
        dcp += lam * dq_dt * g.dr + dprofile_dt;
    }
    out.ct = ct;
    out.dct_dtheta = dct;
    out.cp_induced = cpi;
    out.cp_profile = cp0;
    out.dcp_dtheta = dcp;
}

/// A station's momentum residual R = λ − D − P √(max(0, S)), S = E + T/F,
/// and the pieces of its derivative.
struct StationResidual<T> {
    value: T,
    /// √S where S > 0, else 0.
    root: T,
    /// ∂R/∂S = −P/(2√S) where S > 0, else 0.
    dr_ds: T,
    radicand: T,
}

fn station_residual<T: Real>(
    inflow: T,
    c: &StationCoefficients<T>,
    loading: T,
    tip: T,
) -> StationResidual<T> {
    let s = c.radicand + loading / tip;
    if s > T::zero() {
        let root = s.sqrt();
        StationResidual {
            value: inflow - c.offset - c.prefactor * root,
            root,
            dr_ds: -c.prefactor / (T::from_f64(2.0) * root),
            radicand: s,
        }
    } else {
        StationResidual {
            value: inflow - c.offset,
            root: T::zero(),
            dr_ds: T::zero(),
            radicand: s,
        }
    }
}

impl<T: Real> StationResidual<T> {
    /// ∂R along a change `d` of the coefficients (P, D, E).
    fn along(&self, d: &StationCoefficients<T>) -> T {
        -d.offset - self.root * d.prefactor + self.dr_ds * d.radicand
    }
}

/// The monolithic residual of a coaxial pair at one separation, for
/// [`crate::trim::Newton`] (or any [`crate::traits::TrimSolver`]).
pub struct MonolithicResidual<'a, T: Real, P, L, W, C> {
    rotor: &'a CoaxialRotor<T, P, L, W, C>,
    z_over_d: T,
    climb: T,
    /// `Some((target, C_T,req))`: trimmed, the last two unknowns are the
    /// collectives; `None`: collectives fixed at `collectives`.
    trim: Option<(TrimTarget<T>, T)>,
    collectives: [T; 2],
    upper: RotorLocals<T>,
    lower: RotorLocals<T>,
}

/// K_u and its derivatives with respect to C_Tu and θ_u.
struct Contraction<T> {
    value: T,
    dthrust: T,
    dtheta: T,
}

impl<'a, T, P, L, W, C> MonolithicResidual<'a, T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// The trimmed system (2N + 2 unknowns) to `target` and total thrust
    /// `ct_required`.
    pub fn trimmed(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
    ) -> Self {
        Self::new(
            rotor,
            Some((target, ct_required)),
            [T::zero(); 2],
            z_over_d,
            climb,
        )
    }

    /// The system at fixed collectives (2N unknowns).
    pub fn at_collectives(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
    ) -> Self {
        Self::new(rotor, None, collectives, z_over_d, climb)
    }

    fn new(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        trim: Option<(TrimTarget<T>, T)>,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
    ) -> Self {
        Self {
            rotor,
            z_over_d,
            climb,
            trim,
            collectives,
            upper: RotorLocals::empty(),
            lower: RotorLocals::empty(),
        }
    }

    fn sizes(&self) -> (usize, usize) {
        (self.rotor.upper.grid().len(), self.rotor.lower.grid().len())
    }

    /// The unknown vector of a coupling state (and collectives).
    pub fn unknowns(&self, state: &CoaxialState<T>, collectives: [T; 2]) -> Vec<T> {
        let mut x = state.upper.inflow.clone();
        x.extend_from_slice(&state.lower.inflow);
        if self.trim.is_some() {
            x.extend_from_slice(&collectives);
        }
        x
    }

    /// The collectives at `x`.
    pub fn collectives(&self, x: &[T]) -> [T; 2] {
        let n = x.len();
        if self.trim.is_some() {
            [x[n - 2], x[n - 1]]
        } else {
            self.collectives
        }
    }

    fn contraction(&self, ct_upper: T, theta_upper: T) -> Result<Contraction<T>, ResidualFailure> {
        let rotor = self.rotor;
        if let Some(k) = rotor.coupling.fixed_contraction() {
            return Ok(Contraction {
                value: k,
                dthrust: T::zero(),
                dtheta: T::zero(),
            });
        }
        let g = rotor.upper.grid();
        let input = WakeInput {
            separation_over_radius: T::from_f64(2.0) * self.z_over_d,
            upper_thrust: ct_upper,
            upper_solidity: rotor.upper.solidity(),
            upper_twist_deg: g.equivalent_linear_twist_deg(theta_upper),
            upper_blades: g.blades,
        };
        let value = rotor.wake.upper_to_lower_contraction(&input);
        if !(value.is_finite() && value > T::zero()) {
            return Err(ResidualFailure {
                reason: format!("wake contraction K_u = {}", value.to_f64()),
            });
        }
        let slopes = rotor.wake.contraction_slopes(&input);
        // θ_tw is linear in θ_u (degrees): d θ_tw / d θ_u [rad].
        let dtwist = T::one().to_degrees() * g.twist_slope_scale_deg;
        Ok(Contraction {
            value,
            dthrust: slopes.thrust,
            dtheta: slopes.twist_deg * dtwist,
        })
    }

    /// Evaluates R (and, when `jacobian` is given, ∂R/∂x row-major).
    fn assemble(
        &mut self,
        x: &[T],
        f: &mut [T],
        mut jacobian: Option<&mut [T]>,
    ) -> Result<(), ResidualFailure> {
        let rotor = self.rotor;
        let (nu, nl) = self.sizes();
        let n = x.len();
        let trimmed = self.trim.is_some();
        let [theta_u, theta_l] = self.collectives(x);
        let right_angle = T::pi() * T::from_f64(0.5);
        if !(theta_u.abs() <= right_angle && theta_l.abs() <= right_angle) {
            return Err(ResidualFailure {
                reason: "collective beyond ±90°".into(),
            });
        }
        let (lam_u, lam_l) = (&x[..nu], &x[nu..nu + nl]);
        rotor_locals(&rotor.upper, lam_u, theta_u, &mut self.upper);
        rotor_locals(&rotor.lower, lam_l, theta_l, &mut self.lower);
        let k = self.contraction(self.upper.ct, theta_u)?;
        let mut roots_u = std::mem::take(&mut self.upper.has_root);
        let mut roots_l = std::mem::take(&mut self.lower.has_root);
        let (up, lo) = (&self.upper, &self.lower);
        let (gu, gl) = (rotor.upper.grid(), rotor.lower.grid());
        let (climb, kt) = (self.climb, rotor.far_wake_contraction());
        let (iu, il) = (n.wrapping_sub(2), n.wrapping_sub(1)); // collective columns
        if let Some(j) = jacobian.as_deref_mut() {
            j.iter_mut().for_each(|v| *v = T::zero());
        }
        // ∂K_u/∂x: through C_Tu (every upper λ and θ_u) and the twist.
        let dk = |col: usize| -> T {
            if col < nu {
                k.dthrust * up.dct_dinflow(col, gu)
            } else if trimmed && col == iu {
                k.dthrust * up.dct_dtheta + k.dtheta
            } else {
                T::zero()
            }
        };
        // Upper stations (eq. 18 or the chosen model).
        for i in 0..nu {
            let r = gu.r[i];
            let r_l = k.value * r;
            let w = weights(&gl.r, r_l);
            let in_span = !(r_l < gl.root_radius || r_l > gl.tip_radius);
            let q_at = if in_span { w.value(&lo.q) } else { T::zero() };
            let dq_at = if in_span { w.slope(&lo.q) } else { T::zero() };
            let input = UpperStationInput {
                climb,
                contraction: k.value,
                far_wake_contraction: kt,
                own_induced_previous: lam_u[i] - climb,
                lower_loading: q_at / r_l,
                lower_inflow: w.value(lam_l),
                lower_tip_loss: w.value(&lo.tip),
            };
            let c = rotor.coupling.upper_station(&input);
            let loading = up.q[i] / r;
            let s = station_residual(lam_u[i], &c, loading, up.tip[i]);
            f[i] = s.value;
            roots_u[i] = !(s.radicand < T::zero());
            let Some(jac) = jacobian.as_deref_mut() else {
                continue;
            };
            let d = rotor.coupling.upper_station_partials(&input);
            let row = &mut jac[i * n..(i + 1) * n];
            // Own inflow: directly, through T/F, and as the own induced input.
            let (ti, fi) = (loading, up.tip[i]);
            let ds_dl = up.dq_dinflow[i] / r / fi - ti / (fi * fi) * up.dtip_dinflow[i];
            row[i] += T::one() + s.along(&d.own_induced) + s.dr_ds * ds_dl;
            if trimmed {
                row[iu] += s.dr_ds * up.dq_dtheta[i] / r / fi;
            }
            // The lower rotor's data at r_l.
            let (a_load, a_inflow, a_tip) = (
                s.along(&d.lower_loading),
                s.along(&d.lower_inflow),
                s.along(&d.lower_tip_loss),
            );
            for (j, wj) in [(w.j0, w.w0), (w.j1, w.w1)] {
                if in_span {
                    row[nu + j] += a_load * wj / r_l * lo.dq_dinflow[j];
                    if trimmed {
                        row[il] += a_load * wj / r_l * lo.dq_dtheta[j];
                    }
                }
                row[nu + j] += a_inflow * wj + a_tip * wj * lo.dtip_dinflow[j];
            }
            // K_u: directly and through r_l = K_u r.
            let dload_dr = (dq_at - q_at / r_l) / r_l;
            let g_k = s.along(&d.contraction)
                + r * (a_load * dload_dr + a_inflow * w.slope(lam_l) + a_tip * w.slope(&lo.tip));
            if g_k != T::zero() {
                for (col, v) in row.iter_mut().enumerate() {
                    *v += g_k * dk(col);
                }
            }
        }
        // Lower stations (eq. 19 or the chosen model).
        let wake_edge = k.value * gu.tip_radius;
        for j in 0..nl {
            let r = gl.r[j];
            let inside = r <= wake_edge;
            let r_u = r / k.value;
            let w = weights(&gu.r, r_u);
            let in_span = inside && !(r_u < gu.root_radius || r_u > gu.tip_radius);
            let q_at = if in_span { w.value(&up.q) } else { T::zero() };
            let dq_at = if in_span { w.slope(&up.q) } else { T::zero() };
            let input = if inside {
                LowerStationInput {
                    climb,
                    contraction: k.value,
                    far_wake_contraction: kt,
                    inside_upper_wake: true,
                    upper_loading: q_at / r_u,
                    upper_induced: w.value(lam_u) - climb,
                    upper_tip_loss: w.value(&up.tip),
                }
            } else {
                LowerStationInput {
                    climb,
                    contraction: k.value,
                    far_wake_contraction: kt,
                    inside_upper_wake: false,
                    upper_loading: T::zero(),
                    upper_induced: T::zero(),
                    upper_tip_loss: T::one(),
                }
            };
            let c = rotor.coupling.lower_station(&input);
            let loading = lo.q[j] / r;
            let s = station_residual(lam_l[j], &c, loading, lo.tip[j]);
            f[nu + j] = s.value;
            roots_l[j] = !(s.radicand < T::zero());
            let Some(jac) = jacobian.as_deref_mut() else {
                continue;
            };
            let d = rotor.coupling.lower_station_partials(&input);
            let row = &mut jac[(nu + j) * n..(nu + j + 1) * n];
            let (tj, fj) = (loading, lo.tip[j]);
            let ds_dl = lo.dq_dinflow[j] / r / fj - tj / (fj * fj) * lo.dtip_dinflow[j];
            row[nu + j] += T::one() + s.dr_ds * ds_dl;
            if trimmed {
                row[il] += s.dr_ds * lo.dq_dtheta[j] / r / fj;
            }
            let mut g_k = s.along(&d.contraction);
            if inside {
                let (a_load, a_ind, a_tip) = (
                    s.along(&d.upper_loading),
                    s.along(&d.upper_induced),
                    s.along(&d.upper_tip_loss),
                );
                for (m, wm) in [(w.j0, w.w0), (w.j1, w.w1)] {
                    if in_span {
                        row[m] += a_load * wm / r_u * up.dq_dinflow[m];
                        if trimmed {
                            row[iu] += a_load * wm / r_u * up.dq_dtheta[m];
                        }
                    }
                    row[m] += a_ind * wm + a_tip * wm * up.dtip_dinflow[m];
                }
                let dload_dr = (dq_at - q_at / r_u) / r_u;
                let dru_dk = -r / (k.value * k.value);
                g_k += dru_dk * (a_load * dload_dr + a_ind * w.slope(lam_u) + a_tip * w.slope(&up.tip));
            }
            if g_k != T::zero() {
                for (col, v) in row.iter_mut().enumerate() {
                    *v += g_k * dk(col);
                }
            }
        }
        self.upper.has_root = roots_u;
        self.lower.has_root = roots_l;
        let (up, lo) = (&self.upper, &self.lower);
        // The trim equations.
        if let Some((target, ct_required)) = self.trim {
            let (cpu, cpl) = (up.cp_induced + up.cp_profile, lo.cp_induced + lo.cp_profile);
            f[iu] = match target {
                TrimTarget::TorqueBalance => cpu - cpl,
                TrimTarget::ThrustRatio(ratio) => up.ct - ratio * lo.ct,
            };
            f[il] = up.ct + lo.ct - ct_required;
            if let Some(jac) = jacobian {
                let (a, b) = (iu * n, il * n);
                for i in 0..nu {
                    let dct = up.dq_dinflow[i] * gu.dr;
                    jac[a + i] = match target {
                        TrimTarget::TorqueBalance => up.dcp_dinflow[i],
                        TrimTarget::ThrustRatio(_) => dct,
                    };
                    jac[b + i] = dct;
                }
                for j in 0..nl {
                    let dct = lo.dq_dinflow[j] * gl.dr;
                    jac[a + nu + j] = match target {
                        TrimTarget::TorqueBalance => -lo.dcp_dinflow[j],
                        TrimTarget::ThrustRatio(ratio) => -ratio * dct,
                    };
                    jac[b + nu + j] = dct;
                }
                let (du, dl) = match target {
                    TrimTarget::TorqueBalance => (up.dcp_dtheta, -lo.dcp_dtheta),
                    TrimTarget::ThrustRatio(ratio) => (up.dct_dtheta, -ratio * lo.dct_dtheta),
                };
                jac[a + iu] = du;
                jac[a + il] = dl;
                jac[b + iu] = up.dct_dtheta;
                jac[b + il] = lo.dct_dtheta;
            }
        }
        Ok(())
    }

    /// The coupling state at `x` (inflow, tip loss, loading, α, roots and
    /// the integrated coefficients of both rotors, and K_u), as the
    /// coupling iteration would leave it at its fixed point.
    pub fn state(&mut self, x: &[T]) -> Result<CoaxialState<T>, ResidualFailure> {
        let mut f = vec![T::zero(); x.len()];
        self.assemble(x, &mut f, None)?;
        let (nu, nl) = self.sizes();
        let [theta_u, _] = self.collectives(x);
        let contraction = self.contraction(self.upper.ct, theta_u)?.value;
        let pack = |loc: &RotorLocals<T>, inflow: &[T]| RotorInflow {
            inflow: inflow.to_vec(),
            tip_loss: loc.tip.clone(),
            loading: loc.q.clone(),
            alpha: loc.alpha.clone(),
            has_root: loc.has_root.clone(),
            ct: loc.ct,
            cp_induced: loc.cp_induced,
            cp_profile: loc.cp_profile,
            stations_without_root: loc.has_root.iter().filter(|h| !**h).count(),
            stations_unconverged: 0,
        };
        Ok(CoaxialState {
            upper: pack(&self.upper, &x[..nu]),
            lower: pack(&self.lower, &x[nu..nu + nl]),
            contraction,
        })
    }
}

impl<T: Real> RotorLocals<T> {
    fn empty() -> Self {
        Self {
            q: Vec::new(),
            dq_dinflow: Vec::new(),
            dq_dtheta: Vec::new(),
            tip: Vec::new(),
            dtip_dinflow: Vec::new(),
            alpha: Vec::new(),
            dcp_dinflow: Vec::new(),
            has_root: Vec::new(),
            ct: T::zero(),
            dct_dtheta: T::zero(),
            cp_induced: T::zero(),
            cp_profile: T::zero(),
            dcp_dtheta: T::zero(),
        }
    }

    /// ∂C_T/∂λ_k = ∂q_k/∂λ dr.
    fn dct_dinflow(&self, k: usize, grid: &StationGrid<T>) -> T {
        self.dq_dinflow[k] * grid.dr
    }
}

impl<T, P, L, W, C> Residual<T> for MonolithicResidual<'_, T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    fn dim(&self) -> usize {
        let (nu, nl) = self.sizes();
        nu + nl + if self.trim.is_some() { 2 } else { 0 }
    }

    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        self.assemble(x, f, None)
    }

    /// Rounding of the station sums: 256 ε √n times a typical inflow (0.1).
    fn noise_floor(&self) -> T {
        T::from_f64(25.6) * T::epsilon() * T::from_usize(self.dim()).sqrt()
    }

    fn evaluate_with_jacobian(
        &mut self,
        x: &[T],
        f: &mut [T],
        jacobian: &mut [T],
    ) -> Result<bool, ResidualFailure> {
        self.assemble(x, f, Some(jacobian)).map(|_| true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::SolverSettings;
    use crate::traits::{StopReason, TrimSolver};
    use crate::trim::Newton;

    /// The largest |J − J_fd| / (|J_fd| + 1e-4 max|J|) over all entries,
    /// J_fd by central differences of the residual itself (step 1e-7).
    fn jacobian_error<R: Residual<f64>>(r: &mut R, x: &[f64]) -> f64 {
        let n = x.len();
        let mut f = vec![0.0; n];
        let mut jac = vec![0.0; n * n];
        assert!(r.evaluate_with_jacobian(x, &mut f, &mut jac).unwrap());
        let scale = jac.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        let mut worst = 0.0f64;
        for col in 0..n {
            let h = 1e-7;
            let mut xp = x.to_vec();
            xp[col] += h;
            r.evaluate(&xp, &mut fp).unwrap();
            xp[col] -= 2.0 * h;
            r.evaluate(&xp, &mut fm).unwrap();
            for row in 0..n {
                let fd = (fp[row] - fm[row]) / (2.0 * h);
                // Central differences carry rounding of about ε |R| / h
                // ≈ 1e-10 absolute (|R| ≤ 0.1 at h = 1e-7) beside their
                // relative truncation error.
                let e = (jac[row * n + col] - fd).abs() / (fd.abs() + 1e-4 * scale);
                worst = worst.max(e);
            }
        }
        worst
    }

    #[test]
    fn jacobian_matches_central_differences() {
        let pair = crate::cases::ramasamy::<f64>(20).unwrap();
        let s = SolverSettings::<f64>::default();
        let trim = pair.trim(0.014, 0.25, 0.0, &s).unwrap();
        let sol = &trim.solution;
        let mut x: Vec<f64> = sol.upper_sections.inflow.clone();
        x.extend_from_slice(&sol.lower_sections.inflow);
        x.push(sol.upper.collective_deg.to_radians());
        x.push(sol.lower.collective_deg.to_radians());
        // Off the solution, so that every term is exercised.
        for (i, v) in x.iter_mut().enumerate() {
            *v *= 1.0 + 0.01 * ((i as f64) * 0.7).sin();
        }
        let mut r = MonolithicResidual::trimmed(&pair, TrimTarget::TorqueBalance, 0.014, 0.25, 0.0);
        let e = jacobian_error(&mut r, &x);
        assert!(e < 1e-6, "worst relative Jacobian error {e:e}");
        eprintln!("worst relative Jacobian error {e:e}");
    }

    #[test]
    fn newton_reaches_the_nested_solution() {
        let pair = crate::cases::ramasamy::<f64>(20).unwrap();
        let s = SolverSettings::<f64>::default();
        let trim = pair.trim(0.014, 0.25, 0.0, &s).unwrap();
        let sol = &trim.solution;
        let mut r = MonolithicResidual::trimmed(&pair, TrimTarget::TorqueBalance, 0.014, 0.25, 0.0);
        let mut x: Vec<f64> = sol.upper_sections.inflow.iter().map(|v| v * 1.05).collect();
        x.extend(sol.lower_sections.inflow.iter().map(|v| v * 0.95));
        x.push(sol.upper.collective_deg.to_radians() + 0.01);
        x.push(sol.lower.collective_deg.to_radians() - 0.01);
        let out = Newton::default().solve(&mut r, &x);
        assert_eq!(out.stop, StopReason::Converged, "{:?}", out.history);
        let th = r.collectives(&out.x);
        assert!(
            (th[0].to_degrees() - sol.upper.collective_deg).abs() < 1e-5,
            "{th:?}"
        );
        assert!((th[1].to_degrees() - sol.lower.collective_deg).abs() < 1e-5);
        eprintln!("{:?}", out.history);
    }
}
