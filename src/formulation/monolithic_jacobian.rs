//! The monolithic system's Jacobian ∂R/∂x in its structured form
//! ([`StructuredJacobian`]): each station's own inflow on the diagonal, the
//! other rotor's interpolated stations (two, or four with the area edge's
//! C¹ reconstruction), K_u as a rank-one term, the
//! collectives' columns and the trim rows, by the chain rule from the
//! models' exact partials and the data [`MonolithicResidual::residual`]
//! kept; and the tangent solves of the implicit function theorem on it.

use super::{Contraction, MonolithicResidual};
use crate::formulation::TrimTarget;
use crate::inflow::{CtCp, RotorLocals};
use crate::models::WakeEdge;
use crate::traits::{CoaxialCoupling, Polar, Real, ResidualFailure, TipLoss, WakeContraction};
use crate::trim::structured::StructuredJacobian;

impl<T, P, L, W, C> MonolithicResidual<'_, T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// ∂R/∂x at the point [`Self::residual`] last evaluated (`x`), into
    /// `self.lin`, from the data it kept.
    pub(super) fn linearize(&mut self, x: &[T]) {
        let (nu, nl) = self.sizes();
        let Some(k) = self.contraction_at else {
            return;
        };
        let (lam_u, lam_l) = (&x[..nu], &x[nu..nu + nl]);
        let mut lin = std::mem::take(&mut self.lin);
        // Every entry is written below (`StructuredJacobian::size_for`).
        lin.size_for(nu, nl, self.bordered());
        // ∂K_u/∂x: through C_Tu (every upper λ and θ_u) and the twist;
        // K_u does not depend on the lower rotor.
        let (up, gu) = (&self.upper, self.rotor.upper.grid());
        for i in 0..nu {
            lin.rank_one_right[i] = k.dthrust * up.dct_dinflow(i, gu);
        }
        lin.rank_one_right[nu..].fill(T::zero());
        lin.rank_one_right_border = k.dthrust * up.dct_dtheta + k.dtheta;
        // With a trim by speed, the stations' border columns are μ's (zero)
        // and s's in place of the collectives'.
        // (Each a copy of its own, so that a trim by the collectives
        // runs no test of it.)
        if self.speed.is_some() {
            let s = x[nu + nl + 1];
            self.linearize_upper::<true>(lam_l, s, &mut lin);
            self.linearize_lower::<true>(&k, (lam_u, lam_l), s, &mut lin);
        } else {
            self.linearize_upper::<false>(lam_l, T::zero(), &mut lin);
            self.linearize_lower::<false>(&k, (lam_u, lam_l), T::zero(), &mut lin);
        }
        if let Some((target, _)) = self.trim {
            self.linearize_trim(target, &mut lin);
            self.linearize_split(target, x, &mut lin);
            self.linearize_upper_split(target, x, &mut lin);
        } else if self.speed.is_some() {
            self.linearize_speed(x, &mut lin);
        }
        self.lin = lin;
    }

    /// A trim by speed's border beyond the stations' columns (which
    /// [`Self::linearize_upper`] and [`Self::linearize_lower`] give μ's,
    /// zero, and s's): K_u's border entry zero (θ_u is fixed), the trim
    /// rows ([`Self::linearize_speed_rows`]) and the split station's slopes
    /// in them.
    fn linearize_speed(&self, x: &[T], lin: &mut StructuredJacobian<T>) {
        lin.rank_one_right_border = T::zero();
        self.linearize_speed_rows(x, lin);
        self.linearize_split_speed(x, lin);
        self.linearize_upper_split_speed(x, lin);
    }

    /// A trim by speed's rows: the torque balance C_Qu − C_Pl/s and the
    /// thrust μ (C_Tu + C_Tl) − C_T,req along each station's λ, μ and s.
    /// The lower rotor's sums without the split's correction are
    /// homogeneous in (λ, s), of degree 2 (C_T) and 3 (C_P): s ∂C/∂s =
    /// k C − Σ λ_j ∂C/∂λ_j; the split's correction adds its own slope
    /// ([`Self::linearize_split_speed`]).
    fn linearize_speed_rows(&self, x: &[T], lin: &mut StructuredJacobian<T>) {
        let (up, lo) = (&self.upper, &self.lower);
        let (gu, gl) = (self.rotor.upper.grid(), self.rotor.lower.grid());
        let (nu, nl) = (up.q.len(), lo.q.len());
        let (mu, s) = (x[nu + nl], x[nu + nl + 1]);
        let [kq, kt] = self.speed.as_ref().map_or([T::one(); 2], |b| b.scales);
        for i in 0..nu {
            lin.border_rows[0][i] = kq * up.dcp_dinflow[i];
            lin.border_rows[1][i] = kt * mu * up.dq_dinflow[i] * gu.dr;
        }
        let (mut by_ct, mut by_cp) = (T::zero(), T::zero());
        for j in 0..nl {
            let (dct, dcp) = (lo.dq_dinflow[j] * gl.dr, lo.dcp_dinflow[j]);
            lin.border_rows[0][nu + j] = -kq * dcp / s;
            lin.border_rows[1][nu + j] = kt * mu * dct;
            let lam = x[nu + j];
            (by_ct, by_cp) = (by_ct + lam * dct, by_cp + lam * dcp);
        }
        let [dct, dcpi, dcp0] = self.split_correction;
        let (ct_l, cp_l) = (lo.ct, lo.cp_induced + lo.cp_profile);
        let dct_ds = (T::constant(2.0) * (ct_l - dct) - by_ct) / s;
        let dcp_ds = (T::constant(3.0) * (cp_l - dcpi - dcp0) - by_cp) / s;
        lin.corner = [
            [T::zero(), kq * (-dcp_ds / s + cp_l / (s * s))],
            [kt * (up.ct + lo.ct), kt * mu * dct_ds],
        ];
    }

    /// The upper rows: own inflow, the lower rotor's interpolated
    /// stations, θ_l through the lower loading, and K_u (directly, through
    /// r_l = K_u r and through the lower span's coverage of the annulus).
    /// With a trim by speed (`SPEED`, at speed ratio `speed`), the border
    /// columns are μ's (zero) and s's, through the lower loading and tip
    /// loss.
    fn linearize_upper<const SPEED: bool>(&self, lam_l: &[T], speed: T, lin: &mut StructuredJacobian<T>) {
        let (up, lo) = (&self.upper, &self.lower);
        let nu = up.q.len();
        // Every per-station slice cut to nu, so that the loop's index
        // checks fold into these.
        let (stations, radii) = (&self.upper_at[..nu], &self.rotor.upper.grid().r[..nu]);
        let own = up.own_slope_data(nu);
        let (diag, columns) = (&mut lin.diag[..nu], &mut lin.border_columns[..nu]);
        let (off_block, left) = (&mut lin.off_block[..nu], &mut lin.rank_one_left[..nu]);
        for i in 0..nu {
            let (at, r) = (&stations[i], radii[i]);
            let (s, w) = (&at.residual, &at.sample.weights);
            let ((cover, dcover), (r_l, drl_dk)) = (at.sample.edges.span, at.sample.edges.radius);
            let d = self.rotor.coupling.upper_station_partials(&at.sample.input);
            // Own inflow: directly, through T/F, and as the own induced input.
            let (dl, dt) = own.at(i, r, s);
            diag[i] = T::one() + s.along(&d.own_induced) + dl;
            // θ_l's column accumulates from zero over the sampled stations.
            let mut column = [dt, T::zero()];
            // The lower rotor's data at r_l.
            let (a_load, a_inflow, a_tip) = (
                s.along(&d.lower_loading),
                s.along(&d.lower_inflow),
                s.along(&d.lower_tip_loss),
            );
            let inv_rl = T::one() / r_l;
            // The loading enters as (coverage q)/r_l.
            let a_load_rl = a_load * inv_rl * cover;
            let mut entries = [(0, T::zero()); 4];
            let mut by_speed = T::zero();
            for (entry, (j, wj)) in entries.iter_mut().zip(w.pairs()) {
                let mut v = a_inflow * wj + a_tip * wj * lo.dtip_dinflow[j];
                if at.sample.in_span {
                    v += a_load_rl * wj * lo.dq_dinflow[j];
                    column[1] += a_load_rl * wj * lo.dq_dtheta[j];
                }
                if SPEED {
                    let (dq_ds, dtip_ds) = lo.speed_slopes(j, lam_l[j], speed);
                    by_speed += a_tip * wj * dtip_ds;
                    if at.sample.in_span {
                        by_speed += a_load_rl * wj * dq_ds;
                    }
                }
                *entry = (nu + j, v);
            }
            columns[i] = if SPEED { [T::zero(), by_speed] } else { column };
            off_block[i] = entries;
            // K_u: directly, through r_l = K_u r, and through the coverage.
            let dq_at = if at.sample.in_span {
                cover * w.slope(&lo.q)
            } else {
                T::zero()
            };
            let dload_dr = (dq_at - at.sample.loading_density * inv_rl) * inv_rl;
            left[i] = s.along(&d.contraction)
                + drl_dk * (a_load * dload_dr + a_inflow * w.slope(lam_l) + a_tip * w.slope(&lo.tip));
            if dcover != T::zero() {
                left[i] += a_load * w.value(&lo.q) * dcover * inv_rl;
            }
        }
    }

    /// The lower rows: own inflow, the upper rotor's interpolated
    /// stations inside its wake, θ_u through the upper loading, and K_u.
    /// With a trim by speed (`SPEED`, at speed ratio `speed`), the border
    /// columns are μ's (zero) and s's, through the station's own loading
    /// and tip loss.
    fn linearize_lower<const SPEED: bool>(
        &self,
        k: &Contraction<T>,
        (lam_u, lam_l): (&[T], &[T]),
        speed: T,
        lin: &mut StructuredJacobian<T>,
    ) {
        let (up, lo) = (&self.upper, &self.lower);
        let (nu, nl) = (up.q.len(), lo.q.len());
        // Every per-station slice cut to nl (the lower rows start at nu).
        let (stations, radii) = (&self.lower_at[..nl], &self.rotor.lower.grid().r[..nl]);
        let own = lo.own_slope_data(nl);
        let rows = nu..nu + nl;
        let (diag, columns) = (&mut lin.diag[rows.clone()], &mut lin.border_columns[rows.clone()]);
        let (off_block, left) = (&mut lin.off_block[rows.clone()], &mut lin.rank_one_left[rows]);
        for j in 0..nl {
            let (at, r) = (&stations[j], radii[j]);
            let (s, w) = (&at.residual, &at.sample.weights);
            let d = self.rotor.coupling.lower_station_partials(&at.sample.input);
            let (dl, dt) = own.at(j, r, s);
            diag[j] = T::one() + dl;
            // θ_u's column accumulates from zero over the sampled stations.
            let mut column = [T::zero(), dt];
            // Outside the upper wake the row has no entries in E.
            let mut entries = [(0, T::zero()); 4];
            let (wake, _) = at.sample.edges.wake;
            let mut g_k = self.lower_edge_slope(at, &d.contraction);
            // A sample held at the upper tip (outside the wake, for a model
            // that samples there) has r_u = r_tip,u, which K_u does not move
            // (its `edges.radius` slope is zero).
            let tip = at.sample.at_upper_tip;
            if at.sample.input.inside_upper_wake || tip {
                let ((cover, dcover), (r_u, dru_dk)) = (at.sample.edges.span, at.sample.edges.radius);
                // The inside part's coefficients weigh `wake` of the row.
                let (a_load, a_ind, a_tip) = (
                    wake * s.along(&d.upper_loading),
                    wake * s.along(&d.upper_induced),
                    wake * s.along(&d.upper_tip_loss),
                );
                // The midpoint edge forms 1/r_u as K_u/r, as it always has
                // (its outputs byte for byte).
                let inv_ru = match self.rotor.wake_edge() {
                    WakeEdge::Midpoint if !tip => k.value / r,
                    _ => T::one() / r_u,
                };
                // The loading enters as (coverage q)/r_u.
                let a_load_ru = a_load * inv_ru * cover;
                for (entry, (m, wm)) in entries.iter_mut().zip(w.pairs()) {
                    let mut v = a_ind * wm + a_tip * wm * up.dtip_dinflow[m];
                    if at.sample.in_span {
                        v += a_load_ru * wm * up.dq_dinflow[m];
                        column[0] += a_load_ru * wm * up.dq_dtheta[m];
                    }
                    *entry = (m, v);
                }
                let dq_at = if at.sample.in_span {
                    cover * w.slope(&up.q)
                } else {
                    T::zero()
                };
                let dload_dr = (dq_at - at.sample.loading_density * inv_ru) * inv_ru;
                g_k += dru_dk * (a_load * dload_dr + a_ind * w.slope(lam_u) + a_tip * w.slope(&up.tip));
                if dcover != T::zero() {
                    g_k += a_load * w.value(&up.q) * dcover * inv_ru;
                }
            }
            columns[j] = if SPEED {
                [
                    T::zero(),
                    own.speed_slope(j, r, s, lo.speed_slopes(j, lam_l[j], speed)),
                ]
            } else {
                column
            };
            off_block[j] = entries;
            left[j] = g_k;
        }
    }

    /// The trim rows (eq. 22's Jacobian): the trim residual
    /// ([`TrimTarget::residual`]) applied
    /// to the derivatives of each rotor's C_T and C_P, with C_T,req = 0
    /// (the equations are linear in them).
    fn linearize_trim(&self, target: TrimTarget<T>, lin: &mut StructuredJacobian<T>) {
        let (up, lo) = (&self.upper, &self.lower);
        let (gu, gl) = (self.rotor.upper.grid(), self.rotor.lower.grid());
        let nu = up.q.len();
        let zero = CtCp {
            ct: T::zero(),
            cp: T::zero(),
        };
        let row = |upper, lower| target.residual(T::zero(), upper, lower);
        for i in 0..nu {
            let d = CtCp {
                ct: up.dq_dinflow[i] * gu.dr,
                cp: up.dcp_dinflow[i],
            };
            [lin.border_rows[0][i], lin.border_rows[1][i]] = row(d.thrust_torque(gu.speed), zero);
        }
        for j in 0..lo.q.len() {
            let d = CtCp {
                ct: lo.dq_dinflow[j] * gl.dr,
                cp: lo.dcp_dinflow[j],
            };
            [lin.border_rows[0][nu + j], lin.border_rows[1][nu + j]] = row(zero, d.thrust_torque(gl.speed));
        }
        let by_theta = |l: &RotorLocals<T>| CtCp {
            ct: l.dct_dtheta,
            cp: l.dcp_dtheta,
        };
        let (du, dl) = (
            row(by_theta(up).thrust_torque(gu.speed), zero),
            row(zero, by_theta(lo).thrust_torque(gl.speed)),
        );
        lin.corner = [[du[0], dl[0]], [du[1], dl[1]]];
    }

    /// The tangent solves of the implicit function theorem at `x`: each
    /// right-hand side g (∂R/∂p along one parameter direction) is replaced
    /// by −J⁻¹ g, with J = ∂R/∂x at `x` (the linearization Newton steps
    /// with). The structured factors are formed once and reused for every
    /// right-hand side, each solve refined once and accepted only when
    /// J·y + g is at rounding level; otherwise the dense Jacobian is
    /// inverted (once) and used instead. An error when J is singular.
    pub fn tangent_solves(&mut self, x: &[T], rhs: &mut [Vec<T>]) -> Result<(), ResidualFailure> {
        let n = x.len();
        // The last evaluation (a Newton solve's convergence test) is
        // usually at `x` already, with what the linearization needs.
        if self.values_only || self.assembled_at != x {
            let mut f = vec![T::zero(); n];
            self.residual(x, &mut f)?;
        }
        self.linearize(x);
        self.factored_at_norm = None;
        // The first right-hand side factors J (the structured step); the
        // others, and then the refinements, go through the factors together.
        let factored = rhs.first().map(|g| {
            let mut y = vec![T::zero(); n];
            let ok = self.lin.step(g, &mut y);
            (ok, y)
        });
        let mut steps: Vec<Vec<T>> = Vec::with_capacity(rhs.len());
        let mut stepped = vec![false; rhs.len()];
        if let Some((ok, y)) = factored {
            stepped[0] = ok;
            steps.push(y);
            if ok {
                let mut rest = vec![vec![T::zero(); n]; rhs.len() - 1];
                let flags = self.lin.chord_steps(&rhs[1..], &mut rest);
                stepped[1..].copy_from_slice(&flags);
                steps.extend(rest);
            } else {
                steps.extend((1..rhs.len()).map(|_| vec![T::zero(); n]));
            }
        }
        // J y + g, once a right-hand side: the acceptance test (that of
        // `StructuredJacobian::solves`: ‖J y + g‖ ≤ 1e-9 ‖g‖ + ε/1000) and
        // the refinement's right-hand side.
        let norm = |v: &[T]| v.iter().fold(T::zero(), |a, v| a + *v * *v).sqrt();
        let mut checks: Vec<Vec<T>> = Vec::new();
        let mut accepted = Vec::new();
        for (k, g) in rhs.iter().enumerate() {
            if !stepped[k] {
                continue;
            }
            let mut check = vec![T::zero(); n];
            self.lin.apply(&steps[k], &mut check);
            check.iter_mut().zip(g.iter()).for_each(|(c, gi)| *c += *gi);
            if norm(&check) <= T::constant(1e-9) * norm(g) + T::epsilon() * T::constant(1e-3) {
                checks.push(check);
                accepted.push(k);
            }
        }
        // One step of refinement: y += −J⁻¹ (J y + g).
        let mut corrections = vec![vec![T::zero(); n]; checks.len()];
        let refined = self.lin.chord_steps(&checks, &mut corrections);
        let mut structured = vec![false; rhs.len()];
        for ((&k, c), ok) in accepted.iter().zip(&corrections).zip(refined) {
            if ok {
                steps[k].iter_mut().zip(c).for_each(|(yi, ci)| *yi += *ci);
            }
            structured[k] = true;
        }
        let mut y = vec![T::zero(); n];
        let mut dense: Option<Vec<T>> = None;
        for (k, g) in rhs.iter_mut().enumerate() {
            if structured[k] {
                g.copy_from_slice(&steps[k]);
                continue;
            }
            if dense.is_none() {
                let mut jac = vec![T::zero(); n * n];
                self.lin.expand(&mut jac);
                if !crate::trim::invert_in_place(n, &mut jac) {
                    return Err(ResidualFailure {
                        reason: "the monolithic Jacobian is singular at the trimmed point".into(),
                    });
                }
                dense = Some(jac);
            }
            let inv = dense.as_deref().unwrap_or_default();
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = -inv[i * n..(i + 1) * n]
                    .iter()
                    .zip(g.iter())
                    .fold(T::zero(), |a, (m, v)| a + *m * *v);
            }
            g.copy_from_slice(&y);
        }
        Ok(())
    }
}
