//! The pair map, written once for both solution methods: how a station of
//! one rotor samples the other rotor at the contracted radius (contract §6).
//!
//! An upper station at r_u sees the lower rotor at r_l = K_u r_u; a lower
//! station at r_l inside the upper wake (r_l ≤ K_u r_tip,u) sees the upper
//! rotor at r_u = r_l / K_u, and outside it sees nothing of the upper rotor.
//! The other rotor's inflow, tip loss and loading density q = dC_T/dr are
//! linear between its station midpoints and held at the end stations'
//! values beyond them (midpoint edge), or (area edge) a cubic Hermite
//! curve through the station values with centred slopes, C¹ across every
//! station, its end segments continued straight to the span's edges; q is
//! zero outside the blade span. A station stands for its
//! annulus: with [`WakeEdge::Area`] (the default) it meets each edge (the
//! wake's, each span's) over the part of its area on either side, so that
//! the samples are continuous in K_u and the radii; with
//! [`WakeEdge::Midpoint`] its midpoint decides. The coupling model
//! ([`crate::traits::CoaxialCoupling`]) turns a sample into the station's
//! momentum coefficients (eqs. 18-19 for the paper's model).

use crate::inflow::RotorInflow;
use crate::models::StationGrid;
use crate::models::WakeEdge;
use crate::models::grid::{Weights, weights_from, weights_smooth};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Real, StationCoefficients, Tangent, UpperStationInput,
};

/// The state of both rotors' stations and K_u. Keep it to warm-start the
/// next solve.
#[derive(Debug, Clone, PartialEq)]
pub struct CoaxialState<T> {
    /// Upper rotor stations.
    pub upper: RotorInflow<T>,
    /// Lower rotor stations.
    pub lower: RotorInflow<T>,
    /// The contraction K_u of the last sweep.
    pub contraction: T,
}

impl<T: Real> CoaxialState<T> {
    /// Both rotors unloaded (contract §8's start).
    pub fn unloaded(upper_stations: usize, lower_stations: usize, climb: T) -> Self {
        Self {
            upper: RotorInflow::unloaded(upper_stations, climb),
            lower: RotorInflow::unloaded(lower_stations, climb),
            contraction: T::one(),
        }
    }
    /// Copies another state of the same sizes (no allocation).
    pub fn copy_from(&mut self, other: &Self) {
        self.upper.copy_from(&other.upper);
        self.lower.copy_from(&other.lower);
        self.contraction = other.contraction;
    }
}

/// The data of one rotor's stations that the other rotor samples.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RotorView<'a, T> {
    /// Its station grid.
    pub(crate) grid: &'a StationGrid<T>,
    /// Loading density q = dC_T/dr at each station.
    pub(crate) loading: &'a [T],
    /// Total inflow λ at each station.
    pub(crate) inflow: &'a [T],
    /// Tip-loss factor F at each station.
    pub(crate) tip_loss: &'a [T],
}

impl<'a, T> RotorView<'a, T> {
    /// The view of a solved rotor's stations.
    pub(crate) fn of(grid: &'a StationGrid<T>, state: &'a RotorInflow<T>) -> Self {
        Self {
            grid,
            loading: &state.loading,
            inflow: &state.inflow,
            tip_loss: &state.tip_loss,
        }
    }
}

/// What one station saw of the other rotor: the coupling model's input, the
/// interpolation into the other rotor, whether the sampled annulus reaches
/// the other blade's span, the other rotor's loading density there, and
/// the edge weights with their slopes in K_u.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample<I, T> {
    pub(crate) input: I,
    pub(crate) weights: Weights<T>,
    pub(crate) in_span: bool,
    pub(crate) loading_density: T,
    pub(crate) edges: EdgeWeights<T>,
    /// A lower station outside the upper wake that sampled the upper rotor
    /// at its tip all the same (`PairMap::beyond_wake`).
    pub(crate) at_upper_tip: bool,
}

/// How much of a station's annulus the other rotor's edges leave in: each
/// weight with its slope in K_u. With [`WakeEdge::Midpoint`] every weight
/// is 0 or 1, its slope 0, and the sample radius ρ is r / K_u (lower) or
/// K_u r (upper).
#[derive(Debug, Clone, Copy)]
pub(crate) struct EdgeWeights<T> {
    /// The fraction of the annulus's area inside the upper wake (1 for an
    /// upper station), and its slope in K_u.
    pub(crate) wake: (T, T),
    /// The fraction of that part's area on the other blade's span (the
    /// loading's coverage), and its slope in K_u.
    pub(crate) span: (T, T),
    /// The sampled radius in the other rotor's coordinates, and its slope
    /// in K_u.
    pub(crate) radius: (T, T),
}

/// The pair's operating state that every station's sample shares.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PairMap<T> {
    /// Climb inflow ratio λ_c.
    pub(crate) climb: T,
    /// Upper-to-lower contraction K_u.
    pub(crate) contraction: T,
    /// Far-wake contraction K_t.
    pub(crate) far_wake_contraction: T,
    /// Axial separation over the upper rotor's radius, ζ = Z/R.
    pub(crate) separation_over_radius: T,
    /// How an annulus sees the other rotor's edges.
    pub(crate) edge: WakeEdge,
    /// Whether a lower station outside the upper wake samples the upper
    /// rotor at its tip ([`crate::traits::CoaxialCoupling::samples_beyond_upper_wake`]).
    pub(crate) beyond_wake: bool,
}

/// The fraction by area of the annulus [a, b] (a < b) that lies in
/// [lo, hi]: (h² − l²)/(b² − a²) with l, h the bounds clamped to [a, b];
/// exactly 1 when [lo, hi] covers the annulus.
pub(crate) fn area_fraction<T: Real>(a: T, b: T, lo: T, hi: T) -> T {
    if lo <= a && hi >= b {
        return T::one();
    }
    let (l, h) = (lo.max(a).min(b), hi.max(a).min(b));
    if h <= l {
        T::zero()
    } else {
        (h * h - l * l) / (b * b - a * a)
    }
}

/// The coverage of the lower blade's span [root, tip] by an upper
/// station's annulus [r − h, r + h] mapped to the lower rotor, K_u (r ∓ h).
pub(crate) fn upper_span_coverage<T: Real>(r: T, h: T, k: T, root: T, tip: T) -> T {
    area_fraction(k * (r - h), k * (r + h), root, tip)
}

/// The midpoint of the part of [a, b] on the span [root, tip]; that of
/// [a, b] if none of it is.
pub(crate) fn covered_midpoint<T: Real>(a: T, b: T, root: T, tip: T) -> T {
    let (l, h) = (a.max(root), b.min(tip));
    let half = T::constant(0.5);
    if h > l { half * (l + h) } else { half * (a + b) }
}

/// The edge weights of a lower station's annulus [r − h, r + h] under the
/// upper wake of edge e = K_u r_tip,u: the area inside the wake, the
/// coverage of the upper blade's span [root, tip] by that inside part
/// [r − h, min(r + h, e)] seen at r_u = its radii over K_u, and the inside
/// part's midpoint in the upper rotor's coordinates (r / K_u for an
/// annulus wholly inside).
pub(crate) fn lower_edge_weights<T: Real>(r: T, h: T, k: T, root: T, tip: T) -> (T, T, T) {
    let (a, b, e) = (r - h, r + h, k * tip);
    let wake = area_fraction(a, b, T::zero(), e);
    if b <= e {
        return (wake, area_fraction(a / k, b / k, root, tip), r / k);
    }
    if wake <= T::zero() {
        return (wake, T::zero(), r / k);
    }
    let (a_u, b_u) = (a / k, tip);
    (
        wake,
        area_fraction(a_u, b_u, root, tip),
        T::constant(0.5) * (a_u + b_u),
    )
}

/// The mean over [a, b] (a < K r_tip < b) of the radius a lower station
/// outside the wake samples the upper rotor at, held at its tip,
/// min(ρ/K, r_tip): ((e² − a²)/(2K) + r_tip (b − e))/(b − a) with
/// e = K r_tip. It is r/K at e = b and r_tip at e = a, with the slopes in
/// K of either side there, so that the held sample is C¹ as the edge
/// crosses the annulus.
pub(crate) fn held_radius_mean<T: Real>(a: T, b: T, k: T, tip: T) -> T {
    let e = k * tip;
    ((e * e - a * a) / (T::constant(2.0) * k) + tip * (b - e)) / (b - a)
}

/// Whether radius `r` lies on the blade span [r_root, r_tip] of `grid`'s
/// rotor (the midpoint edge's test).
fn on_span<T: Real>(grid: &StationGrid<T>, r: T) -> bool {
    !(r < grid.root_radius || r > grid.tip_radius)
}

/// 1 where `b`, else 0.
fn unit<T: Real>(b: bool) -> T {
    if b { T::one() } else { T::zero() }
}

/// The other rotor's loading density at radius r: linear between station
/// midpoints, held at the end station's value between a span edge and the
/// nearest midpoint, zero outside the blade span (contract §6; the
/// midpoint edge).
fn sampled_loading<T: Real>(other: &RotorView<'_, T>, w: &Weights<T>, r: T) -> (bool, T) {
    let in_span = on_span(other.grid, r);
    (
        in_span,
        if in_span {
            w.value(other.loading)
        } else {
            T::zero()
        },
    )
}

impl<T: Real> PairMap<T> {
    /// The interpolation weights of the other rotor's station values at
    /// radius `rho`: linear between stations and held at the end stations
    /// with the midpoint edge (contract §6); with the area edge, a cubic
    /// Hermite curve through the station values ([`weights_smooth`]) with
    /// the end segments continued out to the span's edges, so that the
    /// reconstruction is C¹ across every station and a sample between an
    /// end station and its span edge sees the trend, not a constant.
    #[inline(always)]
    fn weights(&self, other: &StationGrid<T>, rho: T, hint: &mut usize) -> Weights<T> {
        match self.edge {
            WakeEdge::Midpoint => weights_from(&other.r, rho, hint),
            WakeEdge::Area => weights_smooth(&other.r, rho, (other.root_radius, other.tip_radius), hint),
        }
    }

    /// The other rotor's loading density at the sample: `coverage` times its
    /// reconstructed value ([`PairMap::weights`]; with the span's edge by
    /// the annulus's area).
    #[inline(always)]
    fn loading_at(&self, other: &RotorView<'_, T>, w: &Weights<T>, rho: T, coverage: T) -> (bool, T) {
        match self.edge {
            WakeEdge::Midpoint => sampled_loading(other, w, rho),
            WakeEdge::Area => {
                let in_span = coverage > T::zero();
                (
                    in_span,
                    if in_span {
                        coverage * w.value(other.loading)
                    } else {
                        T::zero()
                    },
                )
            }
        }
    }

    /// The upper station's edge weights (see [`EdgeWeights`]).
    fn upper_edges(&self, r: T, h: T, lower: &StationGrid<T>) -> EdgeWeights<T> {
        let k = self.contraction;
        let (root, tip) = (lower.root_radius, lower.tip_radius);
        match self.edge {
            WakeEdge::Midpoint => {
                let r_l = k * r;
                EdgeWeights {
                    wake: (T::one(), T::zero()),
                    span: (unit(on_span(lower, r_l)), T::zero()),
                    radius: (r_l, r),
                }
            }
            // An annulus wholly on the lower span (most are): coverage 1.
            WakeEdge::Area if k * (r - h) >= root && k * (r + h) <= tip => EdgeWeights {
                wake: (T::one(), T::zero()),
                span: (T::one(), T::zero()),
                radius: (k * r, r),
            },
            WakeEdge::Area => {
                let t = |v| Tangent::constant(v);
                let kt = Tangent::variable(k);
                let span = upper_span_coverage(t(r), t(h), kt, t(root), t(tip));
                let radius = covered_midpoint(kt * t(r - h), kt * t(r + h), t(root), t(tip));
                EdgeWeights {
                    wake: (T::one(), T::zero()),
                    span: (span.value, span.slope),
                    radius: (radius.value, radius.slope),
                }
            }
        }
    }

    /// The lower station's edge weights (see [`EdgeWeights`]), and whether
    /// the sample is held at the upper tip outside the wake.
    fn lower_edges(&self, r: T, h: T, upper: &StationGrid<T>) -> (EdgeWeights<T>, bool) {
        let k = self.contraction;
        let (root, tip) = (upper.root_radius, upper.tip_radius);
        if self.beyond_wake {
            return self.lower_edges_beyond_wake(r, h, upper);
        }
        let edges = match self.edge {
            WakeEdge::Midpoint => {
                let (r_u, inv_k) = (r / k, T::one() / k);
                let inside = r <= k * tip;
                EdgeWeights {
                    wake: (unit(inside), T::zero()),
                    span: (unit(inside && on_span(upper, r_u)), T::zero()),
                    radius: (r_u, -(r * inv_k) * inv_k),
                }
            }
            // An annulus wholly inside the wake and on the upper span, or
            // wholly outside the wake (most are): no edge to weigh.
            WakeEdge::Area if (r + h <= k * tip && r - h >= k * root) || r - h >= k * tip => {
                let inside = unit(r + h <= k * tip);
                let r_u = r / k;
                EdgeWeights {
                    wake: (inside, T::zero()),
                    span: (inside, T::zero()),
                    radius: (r_u, -r_u / k),
                }
            }
            WakeEdge::Area => {
                let t = |v| Tangent::constant(v);
                let (wake, span, radius) =
                    lower_edge_weights(t(r), t(h), Tangent::variable(k), t(root), t(tip));
                let pair = |v: Tangent<T>| (v.value, v.slope);
                EdgeWeights {
                    wake: pair(wake),
                    span: pair(span),
                    radius: pair(radius),
                }
            }
        };
        (edges, false)
    }

    /// The lower station's edge weights for a model whose slipstream has no
    /// sharp edge ([`PairMap::beyond_wake`]): the whole annulus counts, the
    /// sample at r_u = r / K_u held at the upper tip r_tip,u beyond it (K_u
    /// does not move it there), the loading's coverage of the upper span at
    /// its root only (by the annulus's area with the area edge).
    fn lower_edges_beyond_wake(&self, r: T, h: T, upper: &StationGrid<T>) -> (EdgeWeights<T>, bool) {
        let k = self.contraction;
        let (root, tip) = (upper.root_radius, upper.tip_radius);
        let (r_u, inv_k) = (r / k, T::one() / k);
        let at_tip = !(r <= k * tip);
        let radius = match self.edge {
            // The annulus that the edge crosses: the mean over its width of
            // the held radius min(ρ/K_u, r_tip,u), C¹ in K_u.
            WakeEdge::Area if r - h < k * tip && r + h > k * tip => {
                let t = |v| Tangent::constant(v);
                let mean = held_radius_mean(t(r - h), t(r + h), Tangent::variable(k), t(tip));
                (mean.value, mean.slope)
            }
            _ if at_tip => (tip, T::zero()),
            _ => (r_u, -(r * inv_k) * inv_k),
        };
        let span = match self.edge {
            WakeEdge::Midpoint => (unit(!(r_u < root)), T::zero()),
            WakeEdge::Area => {
                let t = |v| Tangent::constant(v);
                let kt = Tangent::variable(k);
                let (a, b) = (t(r - h) / kt, t(r + h) / kt);
                let c = area_fraction(a, b, t(root), b);
                (c.value, c.slope)
            }
        };
        let edges = EdgeWeights {
            wake: (T::one(), T::zero()),
            span,
            radius,
        };
        (edges, at_tip)
    }

    /// An upper station at radius `r` (annulus half-width `h`) with inflow
    /// `own_inflow` samples the lower rotor at r_l = K_u r. `hint` speeds
    /// up a pass over increasing radii ([`weights_from`]); any value gives
    /// the same sample.
    #[inline(always)]
    pub(crate) fn upper_sample(
        &self,
        (r, h): (T, T),
        own_inflow: T,
        lower: &RotorView<'_, T>,
        hint: &mut usize,
    ) -> Sample<UpperStationInput<T>, T> {
        let edges = self.upper_edges(r, h, lower.grid);
        let r_l = edges.radius.0;
        let w = self.weights(lower.grid, r_l, hint);
        let (in_span, q_at) = self.loading_at(lower, &w, r_l, edges.span.0);
        Sample {
            input: UpperStationInput {
                climb: self.climb,
                contraction: self.contraction,
                far_wake_contraction: self.far_wake_contraction,
                separation_over_radius: self.separation_over_radius,
                radius: r,
                other_tip_radius: lower.grid.tip_radius,
                own_induced_previous: own_inflow - self.climb,
                lower_loading: q_at / r_l,
                lower_inflow: w.value(lower.inflow),
                lower_tip_loss: w.value(lower.tip_loss),
            },
            weights: w,
            in_span,
            loading_density: q_at,
            edges,
            at_upper_tip: false,
        }
    }

    /// A lower station at radius `r` (annulus half-width `h`) samples the
    /// upper rotor inside its wake: at r_u = r / K_u, or, for an annulus
    /// that the edge K_u r_tip,u crosses, at the inside part's midpoint.
    /// A station wholly outside sees no loading, no induced inflow and
    /// F = 1 ([`outside_upper_wake`]); one that the edge crosses keeps the
    /// inside sample here and is blended by [`lower_coefficients`].
    #[inline(always)]
    pub(crate) fn lower_sample(
        &self,
        (r, h): (T, T),
        upper: &RotorView<'_, T>,
        hint: &mut usize,
    ) -> Sample<LowerStationInput<T>, T> {
        let k = self.contraction;
        let (edges, at_upper_tip) = self.lower_edges(r, h, upper.grid);
        let inside = edges.wake.0 > T::zero() && !at_upper_tip;
        let r_u = edges.radius.0;
        let w = self.weights(upper.grid, r_u, hint);
        let sampled = inside || at_upper_tip;
        let (in_span, q_at) = if sampled {
            self.loading_at(upper, &w, r_u, edges.span.0)
        } else {
            (false, T::zero())
        };
        let mut input = LowerStationInput {
            climb: self.climb,
            contraction: k,
            far_wake_contraction: self.far_wake_contraction,
            separation_over_radius: self.separation_over_radius,
            radius: r,
            other_tip_radius: upper.grid.tip_radius,
            inside_upper_wake: inside,
            upper_loading: T::zero(),
            upper_induced: T::zero(),
            upper_tip_loss: T::one(),
        };
        if sampled {
            input.upper_loading = q_at / r_u;
            input.upper_induced = w.value(upper.inflow) - self.climb;
            input.upper_tip_loss = w.value(upper.tip_loss);
        }
        Sample {
            input,
            weights: w,
            in_span,
            loading_density: q_at,
            edges,
            at_upper_tip,
        }
    }
}

/// The input of a lower station outside the upper wake: no loading, no
/// induced inflow and F = 1 of the upper rotor.
pub(crate) fn outside_upper_wake<T: Real>(inside: &LowerStationInput<T>) -> LowerStationInput<T> {
    LowerStationInput {
        inside_upper_wake: false,
        upper_loading: T::zero(),
        upper_induced: T::zero(),
        upper_tip_loss: T::one(),
        ..*inside
    }
}

/// A lower station's coefficients: the coupling model's at its sample,
/// and for an annulus that the upper wake's edge crosses, the inside and
/// outside coefficients weighted by the annulus's area inside, f P_in +
/// (1 − f) P_out and likewise D and E.
#[inline(always)]
pub(crate) fn lower_coefficients<T: Real, C: CoaxialCoupling<T>>(
    coupling: &C,
    sample: &Sample<LowerStationInput<T>, T>,
) -> StationCoefficients<T> {
    let f = sample.edges.wake.0;
    let own = coupling.lower_station(&sample.input);
    if f >= T::one() || f <= T::zero() {
        return own;
    }
    let out = coupling.lower_station(&outside_upper_wake(&sample.input));
    let g = T::one() - f;
    StationCoefficients {
        prefactor: f * own.prefactor + g * out.prefactor,
        offset: f * own.offset + g * out.offset,
        radicand: f * own.radicand + g * out.radicand,
    }
}

#[cfg(test)]
mod tests {
    use super::held_radius_mean;

    #[test]
    fn the_held_radius_mean_is_the_mean_of_the_clamp_and_c1_at_both_ends() {
        let (a, b, tip) = (0.80, 0.82, 1.0);
        let clamp = |rho: f64, k: f64| (rho / k).min(tip);
        // The mean over [a, b] by a fine midpoint rule, at edges inside.
        for k in [0.801, 0.807, 0.8133, 0.819] {
            let n = 200_000;
            let h = (b - a) / n as f64;
            let mean = (0..n).map(|i| clamp(a + (i as f64 + 0.5) * h, k)).sum::<f64>() / n as f64;
            let closed = held_radius_mean(a, b, k, tip);
            assert!((closed - mean).abs() < 1e-9, "K {k}: {closed} vs {mean}");
        }
        // At e = K r_tip = b it is r/K with its slope −r/K², at e = a it is
        // r_tip with slope 0: one-sided differences from inside the annulus.
        let (r, d) = (0.5 * (a + b), 1e-7);
        let (kb, ka) = (b / tip, a / tip);
        assert!((held_radius_mean(a, b, kb, tip) - r / kb).abs() < 1e-14);
        let slope_b = (held_radius_mean(a, b, kb, tip) - held_radius_mean(a, b, kb - d, tip)) / d;
        assert!((slope_b + r / (kb * kb)).abs() < 1e-5, "{slope_b}");
        assert!((held_radius_mean(a, b, ka, tip) - tip).abs() < 1e-14);
        let slope_a = (held_radius_mean(a, b, ka + d, tip) - held_radius_mean(a, b, ka, tip)) / d;
        assert!(slope_a.abs() < 1e-5, "{slope_a}");
    }
}
