//! The monolithic system at the lower span's edges: the split of each
//! upper station whose annulus, mapped to the lower rotor, a lower blade's
//! span edge crosses (`inflow::edge`): its correction of the upper rotor's
//! sums, and the trim rows' slopes of it.

use super::edge::{add_through_contraction, add_to_rows, scaled, sum};
use super::{MonolithicResidual, UpperAt};
use crate::formulation::TrimTarget;
use crate::inflow::{CtCp, PartSlopes, off_lower_span, part_slopes, splits, upper_station_split_correction};
use crate::models::WakeEdge;
use crate::traits::{
    CoaxialCoupling, Polar, Real, StationCoefficients, TipLoss, UpperStationInput, WakeContraction,
};
use crate::trim::structured::StructuredJacobian;

/// ∂ of an upper station's split correction (C_T and C_P) along each of
/// its inputs: the station's own inflow (directly and as the coupling's
/// own induced input), θ_u, the coverage c, the lower rotor's loading
/// (the part on the span only), inflow and tip loss at the sample, and
/// K_u directly.
struct UpperSplitSlopes<T> {
    inflow: CtCp<T>,
    theta: CtCp<T>,
    cover: CtCp<T>,
    loading: CtCp<T>,
    lower_inflow: CtCp<T>,
    lower_tip_loss: CtCp<T>,
    contraction: CtCp<T>,
}

impl<T, P, L, W, C> MonolithicResidual<'_, T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// The lower loading T_l = q_l / r_l that the part of upper station
    /// `at`'s annulus on the lower span sees (the reconstruction's value,
    /// not weighted by the coverage).
    fn uncovered_loading(&self, at: &UpperAt<T>) -> T {
        at.sample.weights.value(&self.lower.q) / at.sample.edges.radius.0
    }

    /// The upper rotor's sums with each station whose mapped annulus a
    /// lower span's edge crosses split at the edge (`inflow::edge`), from
    /// the kept samples; the parts' roots of the last evaluation start
    /// this one's.
    pub(super) fn split_upper_sums(&mut self, lam_u: &[T], theta_u: T) {
        if self.rotor.wake_edge() != WakeEdge::Area {
            self.upper_split_roots.clear();
            return;
        }
        let mut roots = std::mem::take(&mut self.upper_split_roots);
        let before = roots.clone();
        roots.clear();
        for (i, at) in self.upper_at.iter().enumerate() {
            if !splits(at.sample.edges.span.0) {
                continue;
            }
            let starts = before.iter().find(|(k, _)| *k == i).map(|(_, r)| *r);
            let (d, parts) = upper_station_split_correction(
                &self.rotor.upper,
                &self.rotor.coupling,
                (&at.sample, self.uncovered_loading(at)),
                (i, lam_u[i], theta_u),
                starts,
            );
            roots.push((i, parts));
            self.upper.ct += d[0];
            self.upper.cp_induced += d[1];
            self.upper.cp_profile += d[2];
        }
        self.upper_split_roots = roots;
    }

    /// [`UpperSplitSlopes`] of upper station `i`, exact: each part's
    /// inflow λ_p the root of its residual R_p, dλ_p = −dR_p / ∂R_p/∂λ,
    /// and the correction c g(λ_on) + (1 − c) g(λ_off) − g(λ_b)
    /// differentiated through g's slopes (`part_slopes`). Both parts'
    /// coefficients see the station's own inflow, the lower inflow and tip
    /// loss and K_u; only the part on the span sees the lower loading.
    /// `None` for a coupling blind to the lower loading (nothing split).
    fn upper_split_slopes(
        &self,
        i: usize,
        at: &UpperAt<T>,
        (lam, theta): (T, T),
    ) -> Option<UpperSplitSlopes<T>> {
        let cover = at.sample.edges.span.0;
        let on = UpperStationInput {
            lower_loading: self.uncovered_loading(at),
            ..at.sample.input
        };
        let off = off_lower_span(&at.sample.input);
        let c = &self.rotor.coupling;
        let (c_on, c_off) = (c.upper_station(&on), c.upper_station(&off));
        if c_on == c_off {
            return None;
        }
        let [lam_on, lam_off] = match self.upper_split_roots.iter().find(|(k, _)| *k == i) {
            Some((_, roots)) => *roots,
            None => {
                let up = (&at.sample, on.lower_loading);
                upper_station_split_correction(&self.rotor.upper, c, up, (i, lam, theta), None).1
            }
        };
        let (d_on, d_off) = (c.upper_station_partials(&on), c.upper_station_partials(&off));
        let upper = &self.rotor.upper;
        let (p_on, p_off, p_b) = (
            part_slopes(upper, (i, lam_on, theta), &c_on),
            part_slopes(upper, (i, lam_off, theta), &c_off),
            part_slopes(upper, (i, lam, theta), &c_on),
        );
        let rest = T::one() - cover;
        // ∂Δ along a change of one part's coefficients: weight × g_λ × dλ_p.
        let along = |p: &PartSlopes<T>, weight: T, dc: &StationCoefficients<T>| {
            scaled(
                p.outputs_by_inflow,
                -weight * p.residual.along(dc) / p.residual_by_inflow,
            )
        };
        let both = |on: &StationCoefficients<T>, off: &StationCoefficients<T>| {
            sum(along(&p_on, cover, on), along(&p_off, rest, off))
        };
        let by_theta = |p: &PartSlopes<T>, weight: T| {
            let dl = -p.residual_by_theta / p.residual_by_inflow;
            scaled(sum(scaled(p.outputs_by_inflow, dl), p.outputs_by_theta), weight)
        };
        Some(UpperSplitSlopes {
            inflow: sum(
                both(&d_on.own_induced, &d_off.own_induced),
                scaled(p_b.outputs_by_inflow, -T::one()),
            ),
            theta: sum(
                sum(by_theta(&p_on, cover), by_theta(&p_off, rest)),
                scaled(p_b.outputs_by_theta, -T::one()),
            ),
            cover: sum(p_on.outputs, scaled(p_off.outputs, -T::one())),
            loading: along(&p_on, cover, &d_on.lower_loading),
            lower_inflow: both(&d_on.lower_inflow, &d_off.lower_inflow),
            lower_tip_loss: both(&d_on.lower_tip_loss, &d_off.lower_tip_loss),
            contraction: both(&d_on.contraction, &d_off.contraction),
        })
    }

    /// Adds the split upper stations' slopes to the trim rows (after
    /// `linearize_trim`): through their own inflow and θ_u, through the
    /// lower rotor's sampled stations and θ_l, and through K_u (the
    /// rank-one term's right vector).
    pub(super) fn linearize_upper_split(
        &self,
        target: TrimTarget<T>,
        x: &[T],
        lin: &mut StructuredJacobian<T>,
    ) {
        let zero = CtCp {
            ct: T::zero(),
            cp: T::zero(),
        };
        let speed = self.rotor.upper.grid().speed;
        let row = |d: CtCp<T>| target.residual(T::zero(), d.thrust_torque(speed), zero);
        self.upper_split_rows(x, lin, &row, None);
    }

    /// [`Self::linearize_upper_split`] for a trim by speed: the rows
    /// C_Qu − C_Pl/s and μ C_T − C_T,req; the lower data's slopes in s
    /// in the s column (and none in θ: the collectives are fixed).
    pub(super) fn linearize_upper_split_speed(&self, x: &[T], lin: &mut StructuredJacobian<T>) {
        let n = x.len();
        let (mu, s) = (x[n - 2], x[n - 1]);
        let [kq, kt] = self.speed.as_ref().map_or([T::one(); 2], |b| b.scales);
        let row = |d: CtCp<T>| [kq * d.cp, kt * mu * d.ct];
        self.upper_split_rows(x, lin, &row, Some(s));
    }

    /// The split upper stations' slopes through `row` (a change of the
    /// upper rotor's C_T and C_P into the two trim rows); with `speed` (a
    /// trim by speed at that s), the s column instead of the collectives'.
    fn upper_split_rows(
        &self,
        x: &[T],
        lin: &mut StructuredJacobian<T>,
        row: &dyn Fn(CtCp<T>) -> [T; 2],
        speed: Option<T>,
    ) {
        if self.rotor.wake_edge() != WakeEdge::Area {
            return;
        }
        let (lo, nu) = (&self.lower, self.upper.q.len());
        let [theta_u, _] = self.collectives(x);
        let lam_l = &x[nu..nu + lo.q.len()];
        let add = |lin: &mut StructuredJacobian<T>, col: usize, v: CtCp<T>| add_to_rows(lin, col, row(v));
        for (i, at) in self.upper_at.iter().enumerate() {
            let (cover, dcover) = at.sample.edges.span;
            if !splits(cover) {
                continue;
            }
            let Some(d) = self.upper_split_slopes(i, at, (x[i], theta_u)) else {
                continue;
            };
            let (w, (r_l, drl_dk)) = (&at.sample.weights, at.sample.edges.radius);
            add(lin, i, d.inflow);
            // The lower rotor's sampled stations, and θ_l (or s) through
            // their loading (and tip loss).
            let mut by_border = CtCp {
                ct: T::zero(),
                cp: T::zero(),
            };
            for (m, wm) in w.pairs() {
                let v = sum(
                    scaled(d.lower_inflow, wm),
                    sum(
                        scaled(d.lower_tip_loss, wm * lo.dtip_dinflow[m]),
                        scaled(d.loading, wm * lo.dq_dinflow[m] / r_l),
                    ),
                );
                add(lin, nu + m, v);
                let more = match speed {
                    Some(s) => {
                        let (dq_ds, dtip_ds) = lo.speed_slopes(m, lam_l[m], s);
                        sum(
                            scaled(d.loading, wm * dq_ds / r_l),
                            scaled(d.lower_tip_loss, wm * dtip_ds),
                        )
                    }
                    None => scaled(d.loading, wm * lo.dq_dtheta[m] / r_l),
                };
                by_border = sum(by_border, more);
            }
            let [a, b] = row(by_border);
            lin.corner[0][1] += a;
            lin.corner[1][1] += b;
            // K_u: directly, through the coverage and the sample radius.
            let dload_dr = (w.slope(&lo.q) - w.value(&lo.q) / r_l) / r_l;
            let by_k = sum(
                sum(d.contraction, scaled(d.cover, dcover)),
                scaled(
                    sum(
                        scaled(d.loading, dload_dr),
                        sum(
                            scaled(d.lower_inflow, w.slope(lam_l)),
                            scaled(d.lower_tip_loss, w.slope(&lo.tip)),
                        ),
                    ),
                    drl_dk,
                ),
            );
            // θ_u's column: the station's own, and K_u's through θ_u.
            let theta_u = speed.is_none().then(|| row(d.theta));
            add_through_contraction(lin, nu, row(by_k), theta_u);
        }
    }
}
