//! The monolithic system at the edges (`inflow::pair`, `inflow::edge`): the
//! split of the lower station that the upper wake's edge crosses (its
//! sums, and the trim rows' slopes of it, beyond the blade-element slopes
//! the trim rows are built from), the slope of the area weight in K_u, and
//! where an edge meets an annulus boundary (the kinks).

use super::{LowerAt, MonolithicResidual};
use crate::formulation::TrimTarget;
use crate::inflow::{CtCp, outside_upper_wake, split_annulus_correction, station_split_correction};
use crate::models::{StationGrid, WakeEdge};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, StationCoefficients, TipLoss, WakeContraction,
    central_difference,
};
use crate::trim::structured::StructuredJacobian;

/// ∂ of the split's correction (C_T and C_P = C_P,i + C_P,0) along each of
/// its inputs: the station's inflow, θ_l, the area fraction f and the
/// sample's upper-rotor data and K_u.
struct SplitSlopes<T> {
    inflow: CtCp<T>,
    theta: CtCp<T>,
    wake: CtCp<T>,
    loading: CtCp<T>,
    induced: CtCp<T>,
    tip_loss: CtCp<T>,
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
    /// The split's correction of lower station `j` at inflow `lam`,
    /// collective `theta`, area fraction `wake` and sample `input`.
    fn split_at(&self, j: usize, (lam, theta, wake): (T, T, T), input: &LowerStationInput<T>) -> CtCp<T> {
        let c = &self.rotor.coupling;
        let (inside, outside) = (
            c.lower_station(input),
            c.lower_station(&outside_upper_wake(input)),
        );
        let [ct, cpi, cp0] =
            split_annulus_correction(&self.rotor.lower, (j, lam, theta), wake, &inside, &outside);
        CtCp { ct, cp: cpi + cp0 }
    }

    /// [`SplitSlopes`] of lower station `j` by central differences (the
    /// split solves each part's station equation, whose second derivatives
    /// the polar and tip-loss traits do not carry).
    fn split_slopes(&self, j: usize, at: &LowerAt<T>, lam: T, theta: T) -> SplitSlopes<T> {
        let (wake, s) = (at.sample.edges.wake.0, at.sample.input);
        let along = |f: &dyn Fn(T) -> CtCp<T>, x: T| CtCp {
            ct: central_difference(|v| f(v).ct, x),
            cp: central_difference(|v| f(v).cp, x),
        };
        let field = |set: &dyn Fn(&mut LowerStationInput<T>, T), x: T| {
            along(
                &|v| {
                    let mut moved = s;
                    set(&mut moved, v);
                    self.split_at(j, (lam, theta, wake), &moved)
                },
                x,
            )
        };
        SplitSlopes {
            inflow: along(&|v| self.split_at(j, (v, theta, wake), &s), lam),
            theta: along(&|v| self.split_at(j, (lam, v, wake), &s), theta),
            wake: along(&|v| self.split_at(j, (lam, theta, v), &s), wake),
            loading: field(&|m, v| m.upper_loading = v, s.upper_loading),
            induced: field(&|m, v| m.upper_induced = v, s.upper_induced),
            tip_loss: field(&|m, v| m.upper_tip_loss = v, s.upper_tip_loss),
            contraction: field(&|m, v| m.contraction = v, s.contraction),
        }
    }

    /// Adds the split stations' slopes to the trim rows (after
    /// `linearize_trim`): through their own inflow and θ_l, through the
    /// upper rotor's two sampled stations and θ_u, and through K_u (the
    /// rank-one term's right vector, C_Tu's and θ_u's).
    pub(super) fn linearize_split(&self, target: TrimTarget<T>, x: &[T], lin: &mut StructuredJacobian<T>) {
        let (up, nu) = (&self.upper, self.upper.q.len());
        let [_, theta_l] = self.collectives(x);
        let lam_u = &x[..nu];
        let zero = CtCp {
            ct: T::zero(),
            cp: T::zero(),
        };
        let row = |d: CtCp<T>| target.residual(T::zero(), zero, d);
        let scaled = |d: CtCp<T>, a: T| CtCp {
            ct: d.ct * a,
            cp: d.cp * a,
        };
        let sum = |a: CtCp<T>, b: CtCp<T>| CtCp {
            ct: a.ct + b.ct,
            cp: a.cp + b.cp,
        };
        for (j, at) in self.lower_at.iter().enumerate() {
            let (f, df) = at.sample.edges.wake;
            if !(f > T::zero() && f < T::one()) {
                continue;
            }
            let d = self.split_slopes(j, at, x[nu + j], theta_l);
            let w = &at.sample.weights;
            let ((cover, dcover), (r_u, dru_dk)) = (at.sample.edges.span, at.sample.edges.radius);
            let add = |lin: &mut StructuredJacobian<T>, col: usize, v: CtCp<T>| {
                let [a, b] = row(v);
                lin.border_rows[0][col] += a;
                lin.border_rows[1][col] += b;
            };
            add(lin, nu + j, d.inflow);
            let [a, b] = row(d.theta);
            lin.corner[0][1] += a;
            lin.corner[1][1] += b;
            // The upper rotor's sampled stations (and θ_u through its loading).
            let load = if at.sample.in_span { cover / r_u } else { T::zero() };
            let mut by_theta_u = zero;
            for (m, wm) in w.pairs() {
                let v = sum(
                    scaled(d.induced, wm),
                    sum(
                        scaled(d.tip_loss, wm * up.dtip_dinflow[m]),
                        scaled(d.loading, load * wm * up.dq_dinflow[m]),
                    ),
                );
                add(lin, m, v);
                by_theta_u = sum(by_theta_u, scaled(d.loading, load * wm * up.dq_dtheta[m]));
            }
            // K_u: directly, through f, the sample radius and the coverage.
            let dload_dr = if at.sample.in_span {
                (cover * w.slope(&up.q) - at.sample.loading_density / r_u) / r_u
            } else {
                T::zero()
            };
            let by_k = sum(
                sum(d.contraction, scaled(d.wake, df)),
                sum(
                    scaled(d.loading, dru_dk * dload_dr + w.value(&up.q) * dcover / r_u),
                    sum(
                        scaled(d.induced, dru_dk * w.slope(lam_u)),
                        scaled(d.tip_loss, dru_dk * w.slope(&up.tip)),
                    ),
                ),
            );
            let [ka, kb] = row(by_k);
            for i in 0..nu {
                let v = lin.rank_one_right[i];
                lin.border_rows[0][i] += ka * v;
                lin.border_rows[1][i] += kb * v;
            }
            let [ta, tb] = row(by_theta_u);
            let vb = lin.rank_one_right_border;
            lin.corner[0][0] += ta + ka * vb;
            lin.corner[1][0] += tb + kb * vb;
        }
    }

    /// The lower rotor's sums with the station that the upper wake's edge
    /// crosses split at the edge (`inflow::edge`), from the kept samples.
    pub(super) fn split_lower_sums(&mut self, lam_l: &[T], theta_l: T) {
        if self.rotor.wake_edge() != WakeEdge::Area {
            return;
        }
        let (rotor, lower) = (self.rotor, &mut self.lower);
        for (k, at) in self.lower_at.iter().enumerate() {
            let d =
                station_split_correction(&rotor.lower, &rotor.coupling, &at.sample, (k, lam_l[k], theta_l));
            lower.ct += d[0];
            lower.cp_induced += d[1];
            lower.cp_profile += d[2];
        }
    }

    /// ∂R/∂K_u of a lower station through its coefficients' own K_u
    /// (`own`, the partial at its sample) and, where the upper wake's edge
    /// crosses its annulus, through the area weight f of the blend
    /// f C_in + (1 − f) C_out ([`lower_coefficients`]).
    pub(super) fn lower_edge_slope(&self, at: &LowerAt<T>, own: &StationCoefficients<T>) -> T {
        let s = &at.residual;
        let (f, df) = at.sample.edges.wake;
        if f >= T::one() || f <= T::zero() {
            return s.along(own);
        }
        let c = &self.rotor.coupling;
        let outside = outside_upper_wake(&at.sample.input);
        let (c_in, c_out) = (c.lower_station(&at.sample.input), c.lower_station(&outside));
        let d_out = c.lower_station_partials(&outside).contraction;
        let jump = StationCoefficients {
            prefactor: c_in.prefactor - c_out.prefactor,
            offset: c_in.offset - c_out.offset,
            radicand: c_in.radicand - c_out.radicand,
        };
        f * s.along(own) + (T::one() - f) * s.along(&d_out) + df * s.along(&jump)
    }

    /// Whether, at the point last evaluated, a lower station's annulus is
    /// crossed by the upper wake's edge (split for its outputs,
    /// `inflow::edge`; its sums' slopes in x are not in the trim rows).
    #[cfg(feature = "derivatives")]
    pub(crate) fn has_split_station(&self) -> bool {
        self.lower_at.iter().any(|at| {
            let f = at.sample.edges.wake.0;
            f > T::zero() && f < T::one()
        })
    }

    /// With the area edge, the places where an edge meets an annulus
    /// boundary (the edge weights' kinks): the upper wake's edge
    /// K_u r_tip,u and a lower annulus's bound, and a blade's span edge and
    /// the other rotor's mapped annulus bound, each in words with the
    /// distance between the two (whose dual part says which parameters
    /// move them across).
    pub(super) fn edges_on_annulus_bounds(&self, tolerance: T) -> Vec<(String, T)> {
        let Some(k) = self.contraction_at.map(|k| k.value) else {
            return Vec::new();
        };
        let (gu, gl) = (self.rotor.upper.grid(), self.rotor.lower.grid());
        let mut found = Vec::new();
        let mut near = |what: String, gap: T| {
            if gap.abs() <= tolerance {
                found.push((what, gap));
            }
        };
        let bounds = |g: &StationGrid<T>, i: usize| {
            let half = T::constant(0.5) * g.dr;
            [g.r[i] - half, g.r[i] + half]
        };
        for j in 0..gl.len() {
            for b in bounds(gl, j) {
                near(
                    format!(
                        "lower station {j}'s annulus bound on the upper wake's edge (the area weight's kink)"
                    ),
                    k * gu.tip_radius - b,
                );
                let r_u = b / k;
                for edge in [gu.root_radius, gu.tip_radius] {
                    near(
                        format!(
                            "lower station {j}'s annulus bound on the upper blade's span edge (the coverage's kink)"
                        ),
                        edge - r_u,
                    );
                }
            }
        }
        for i in 0..gu.len() {
            for b in bounds(gu, i) {
                for edge in [gl.root_radius, gl.tip_radius] {
                    near(
                        format!(
                            "upper station {i}'s annulus bound on the lower blade's span edge (the coverage's kink)"
                        ),
                        edge - k * b,
                    );
                }
            }
        }
        found
    }
}
