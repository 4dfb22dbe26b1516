//! The monolithic system at the edges (`inflow::pair`, `inflow::edge`): the
//! split of the lower station that the upper wake's edge crosses (its
//! sums, and the trim rows' slopes of it, beyond the blade-element slopes
//! the trim rows are built from), the slope of the area weight in K_u, and
//! where an edge meets an annulus boundary (the kinks).

use super::{LowerAt, MonolithicResidual};
use crate::formulation::TrimTarget;
use crate::inflow::{
    CtCp, PartSlopes, outside_upper_wake, part_slopes, split_annulus_correction, splits,
    station_split_correction,
};
use crate::models::{StationGrid, WakeEdge};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, StationCoefficients, TipLoss, WakeContraction,
};
use crate::trim::structured::StructuredJacobian;

/// ∂ of the split's correction (C_T and C_P = C_P,i + C_P,0) along each of
/// its inputs: the station's inflow, θ_l, the area fraction f and the
/// sample's upper-rotor data and K_u, and the lower rotor's speed ratio
/// (zero unless asked for).
struct SplitSlopes<T> {
    inflow: CtCp<T>,
    theta: CtCp<T>,
    speed: CtCp<T>,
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
    /// collective `theta`, area fraction `wake` and sample `input`, its
    /// parts' roots sought from `starts`; with the roots.
    fn split_at(
        &self,
        j: usize,
        (lam, theta, wake): (T, T, T),
        input: &LowerStationInput<T>,
        starts: [T; 2],
    ) -> (CtCp<T>, [T; 2]) {
        let c = &self.rotor.coupling;
        let (inside, outside) = (
            c.lower_station(input),
            c.lower_station(&outside_upper_wake(input)),
        );
        let ([ct, cpi, cp0], roots) = split_annulus_correction(
            self.lower_model(),
            (j, lam, theta),
            (wake, starts),
            &inside,
            &outside,
        );
        (CtCp { ct, cp: cpi + cp0 }, roots)
    }

    /// [`SplitSlopes`] of lower station `j`, exact: with each part's
    /// inflow λ_p the root of its residual R_p, dλ_p = −dR_p / ∂R_p/∂λ (the
    /// implicit function theorem), and the correction f g(λ_in) + (1 − f)
    /// g(λ_out) − g(λ_b) differentiated through g's slopes (`part_slopes`).
    /// The outside coefficients see none of the upper rotor's data (only
    /// K_u).
    fn split_slopes(
        &self,
        j: usize,
        at: &LowerAt<T>,
        (lam, theta): (T, T),
        speed: Option<T>,
    ) -> SplitSlopes<T> {
        let (f, s) = (at.sample.edges.wake.0, at.sample.input);
        // The parts' roots as the residual at this point found them.
        let [lam_in, lam_out] = match self.split_roots {
            Some((k, roots)) if k == j => roots,
            _ => self.split_at(j, (lam, theta, f), &s, [lam, lam]).1,
        };
        let c = &self.rotor.coupling;
        let outside = outside_upper_wake(&s);
        let (c_in, c_out) = (c.lower_station(&s), c.lower_station(&outside));
        let (d_in, d_out) = (c.lower_station_partials(&s), c.lower_station_partials(&outside));
        let lower = self.lower_model();
        let (p_in, p_out, p_b) = (
            part_slopes(lower, (j, lam_in, theta), &c_in),
            part_slopes(lower, (j, lam_out, theta), &c_out),
            part_slopes(lower, (j, lam, theta), &c_in),
        );
        // ∂Δ along a change of one part's coefficients: weight × g_λ × dλ_p.
        let along_part = |p: &PartSlopes<T>, weight: T, dc: &StationCoefficients<T>| {
            scaled(
                p.outputs_by_inflow,
                -weight * p.residual.along(dc) / p.residual_by_inflow,
            )
        };
        let by_theta = |p: &PartSlopes<T>, weight: T| {
            let dl = -p.residual_by_theta / p.residual_by_inflow;
            scaled(sum(scaled(p.outputs_by_inflow, dl), p.outputs_by_theta), weight)
        };
        let rest = T::one() - f;
        let by_speed = |s: T| {
            let part = |p: &PartSlopes<T>, c: &StationCoefficients<T>, lam_p: T, weight: T| {
                let dl = -part_residual_by_speed(p, c, lam_p, s) / p.residual_by_inflow;
                scaled(
                    sum(scaled(p.outputs_by_inflow, dl), outputs_by_speed(p, lam_p, s)),
                    weight,
                )
            };
            sum(
                sum(part(&p_in, &c_in, lam_in, f), part(&p_out, &c_out, lam_out, rest)),
                scaled(outputs_by_speed(&p_b, lam, s), -T::one()),
            )
        };
        SplitSlopes {
            inflow: scaled(p_b.outputs_by_inflow, -T::one()),
            speed: speed.map_or(
                CtCp {
                    ct: T::zero(),
                    cp: T::zero(),
                },
                by_speed,
            ),
            theta: sum(
                sum(by_theta(&p_in, f), by_theta(&p_out, rest)),
                scaled(p_b.outputs_by_theta, -T::one()),
            ),
            wake: sum(p_in.outputs, scaled(p_out.outputs, -T::one())),
            loading: along_part(&p_in, f, &d_in.upper_loading),
            induced: along_part(&p_in, f, &d_in.upper_induced),
            tip_loss: along_part(&p_in, f, &d_in.upper_tip_loss),
            contraction: sum(
                along_part(&p_in, f, &d_in.contraction),
                along_part(&p_out, rest, &d_out.contraction),
            ),
        }
    }

    /// Adds the split stations' slopes to the trim rows (after
    /// `linearize_trim`): through their own inflow and θ_l, through the
    /// upper rotor's sampled stations and θ_u, and through K_u (the
    /// rank-one term's right vector, C_Tu's and θ_u's).
    pub(super) fn linearize_split(&self, target: TrimTarget<T>, x: &[T], lin: &mut StructuredJacobian<T>) {
        let zero = CtCp {
            ct: T::zero(),
            cp: T::zero(),
        };
        let speed = self.lower_model().grid().speed;
        let row = |d: CtCp<T>| target.residual(T::zero(), zero, d.thrust_torque(speed));
        self.split_rows(x, lin, &row, None);
    }

    /// [`Self::linearize_split`] for a trim by speed: the rows C_Qu −
    /// C_Pl/s and μ C_T − C_T,req, the split's slope in s in the s column
    /// (and none in θ: the collectives are fixed).
    pub(super) fn linearize_split_speed(&self, x: &[T], lin: &mut StructuredJacobian<T>) {
        let n = x.len();
        let (mu, s) = (x[n - 2], x[n - 1]);
        let [kq, kt] = self.speed.as_ref().map_or([T::one(); 2], |b| b.scales);
        let row = |d: CtCp<T>| [-kq * d.cp / s, kt * mu * d.ct];
        self.split_rows(x, lin, &row, Some(s));
    }

    /// The split stations' slopes through `row` (a change of the lower
    /// rotor's C_T and C_P into the two trim rows); with `speed` (a trim
    /// by speed at that s), the s column instead of the collectives'.
    fn split_rows(
        &self,
        x: &[T],
        lin: &mut StructuredJacobian<T>,
        row: &dyn Fn(CtCp<T>) -> [T; 2],
        speed: Option<T>,
    ) {
        let (up, nu) = (&self.upper, self.upper.q.len());
        let [_, theta_l] = self.collectives(x);
        let lam_u = &x[..nu];
        let zero = CtCp {
            ct: T::zero(),
            cp: T::zero(),
        };
        for (j, at) in self.lower_at.iter().enumerate() {
            let (f, df) = at.sample.edges.wake;
            if !splits(f) {
                continue;
            }
            let d = self.split_slopes(j, at, (x[nu + j], theta_l), speed);
            let w = &at.sample.weights;
            let ((cover, dcover), (r_u, dru_dk)) = (at.sample.edges.span, at.sample.edges.radius);
            let add = |lin: &mut StructuredJacobian<T>, col: usize, v: CtCp<T>| add_to_rows(lin, col, row(v));
            add(lin, nu + j, d.inflow);
            let [a, b] = row(if speed.is_some() { d.speed } else { d.theta });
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
            // θ_u's column (fixed, and μ's slot, with a trim by speed).
            let theta_u = speed.is_none().then(|| row(by_theta_u));
            add_through_contraction(lin, nu, row(by_k), theta_u);
        }
    }

    /// The lower rotor's sums with the station that the upper wake's edge
    /// crosses split at the edge (`inflow::edge`), from the kept samples.
    pub(super) fn split_lower_sums(&mut self, lam_l: &[T], theta_l: T) {
        self.split_correction = [T::zero(); 3];
        if self.rotor.wake_edge() != WakeEdge::Area {
            return;
        }
        let (rotor, lower) = (self.rotor, &mut self.lower);
        let model = self.speed.as_ref().map_or(&rotor.lower, |b| &b.lower);
        for (k, at) in self.lower_at.iter().enumerate() {
            let f = at.sample.edges.wake.0;
            if !splits(f) {
                continue;
            }
            // The parts' roots of the last evaluation start this one's.
            let starts = self.split_roots.filter(|(j, _)| *j == k).map(|(_, r)| r);
            let (d, roots) =
                station_split_correction(model, &rotor.coupling, &at.sample, (k, lam_l[k], theta_l), starts);
            self.split_roots = Some((k, roots));
            lower.ct += d[0];
            lower.cp_induced += d[1];
            lower.cp_profile += d[2];
            for (c, dk) in self.split_correction.iter_mut().zip(d) {
                *c += dk;
            }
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

    /// K_u at the point last evaluated: the wake model's at the upper
    /// rotor's blade-element C_T (its stations' sums, without the split's
    /// correction).
    #[cfg(feature = "derivatives")]
    pub(crate) fn contraction_value(&self) -> Option<T> {
        self.contraction_at.map(|k| k.value)
    }

    /// Whether, at the point last evaluated, a lower station's annulus is
    /// crossed by the upper wake's edge, or an upper station's mapped
    /// annulus by a lower span's edge (split for its outputs,
    /// `inflow::edge`; the blade-element sums' slopes do not carry the
    /// split's correction).
    #[cfg(feature = "derivatives")]
    pub(crate) fn has_split_station(&self) -> bool {
        self.lower_at.iter().any(|at| splits(at.sample.edges.wake.0))
            || self.upper_at.iter().any(|at| splits(at.sample.edges.span.0))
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

/// Adds a split station's slope `[a, b]` in the trim rows to column `col`.
pub(super) fn add_to_rows<T: Real>(lin: &mut StructuredJacobian<T>, col: usize, [a, b]: [T; 2]) {
    lin.border_rows[0][col] += a;
    lin.border_rows[1][col] += b;
}

/// Adds a split station's slope along K_u in the trim rows, `by_k`, through
/// K_u's right vector (the `nu` upper columns and θ_u's), and, with a trim
/// by the collectives, its slope in θ_u directly, `theta_u`.
pub(super) fn add_through_contraction<T: Real>(
    lin: &mut StructuredJacobian<T>,
    nu: usize,
    [ka, kb]: [T; 2],
    theta_u: Option<[T; 2]>,
) {
    for i in 0..nu {
        let v = lin.rank_one_right[i];
        lin.border_rows[0][i] += ka * v;
        lin.border_rows[1][i] += kb * v;
    }
    if let Some([ta, tb]) = theta_u {
        let vb = lin.rank_one_right_border;
        lin.corner[0][0] += ta + ka * vb;
        lin.corner[1][0] += tb + kb * vb;
    }
}

/// `d` times `a`, both coefficients.
pub(super) fn scaled<T: Real>(d: CtCp<T>, a: T) -> CtCp<T> {
    CtCp {
        ct: d.ct * a,
        cp: d.cp * a,
    }
}

/// `a + b`, both coefficients.
pub(super) fn sum<T: Real>(a: CtCp<T>, b: CtCp<T>) -> CtCp<T> {
    CtCp {
        ct: a.ct + b.ct,
        cp: a.cp + b.cp,
    }
}

/// ∂R/∂s of a part's residual R = λ − D − P √(E + L) at its root `lam`,
/// L = q/(r F) of degree 2 in (λ, s) (the element at s r, F at λ/s): s
/// ∂L/∂s = 2L − λ ∂L/∂λ, and ∂R/∂λ = 1 + (∂R/∂S) ∂L/∂λ, so s ∂R/∂s =
/// 2 (∂R/∂S) L − λ (∂R/∂λ − 1).
pub(super) fn part_residual_by_speed<T: Real>(
    p: &PartSlopes<T>,
    c: &StationCoefficients<T>,
    lam: T,
    s: T,
) -> T {
    let loading = p.residual.radicand - c.radicand;
    (T::constant(2.0) * p.residual.dr_ds * loading - lam * (p.residual_by_inflow - T::one())) / s
}

/// ∂g/∂s of a part's outputs g = (q dr, λ q dr + profile) at inflow `lam`
/// held: g of degree 2 (C_T) and 3 (C_P) in (λ, s), s ∂g/∂s = k g − λ ∂g/∂λ.
pub(super) fn outputs_by_speed<T: Real>(p: &PartSlopes<T>, lam: T, s: T) -> CtCp<T> {
    CtCp {
        ct: (T::constant(2.0) * p.outputs.ct - lam * p.outputs_by_inflow.ct) / s,
        cp: (T::constant(3.0) * p.outputs.cp - lam * p.outputs_by_inflow.cp) / s,
    }
}
