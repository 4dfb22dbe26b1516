//! The pair map, written once for both solution methods: how a station of
//! one rotor samples the other rotor at the contracted radius (contract §6).
//!
//! An upper station at r_u sees the lower rotor at r_l = K_u r_u; a lower
//! station at r_l inside the upper wake (r_l ≤ K_u r_tip,u) sees the upper
//! rotor at r_u = r_l / K_u, and outside it sees nothing of the upper rotor.
//! The other rotor's inflow and tip loss are linear between its station
//! midpoints and held at the end stations' values; its loading density
//! q = dC_T/dr is zero outside its blade span. The coupling model
//! ([`crate::traits::CoaxialCoupling`]) turns a sample into the station's
//! momentum coefficients (eqs. 18-19 for the paper's model).

use crate::inflow::RotorInflow;
use crate::models::StationGrid;
use crate::models::grid::{Weights, weights_from};
use crate::traits::{LowerStationInput, Real, UpperStationInput};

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
/// interpolation into the other rotor, whether the sampled radius lies on
/// the other blade's span, and the other rotor's loading density there.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample<I, T> {
    pub(crate) input: I,
    pub(crate) weights: Weights<T>,
    pub(crate) in_span: bool,
    pub(crate) loading_density: T,
    /// A lower station outside the upper wake that sampled the upper rotor
    /// at its tip all the same (`PairMap::beyond_wake`).
    pub(crate) at_upper_tip: bool,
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
    /// Whether a lower station outside the upper wake samples the upper
    /// rotor at its tip ([`crate::traits::CoaxialCoupling::samples_beyond_upper_wake`]).
    pub(crate) beyond_wake: bool,
}

/// The other rotor's loading density at radius r: linear between station
/// midpoints, held at the end station's value between a span edge and the
/// nearest midpoint, zero outside the blade span (contract §6).
fn sampled_loading<T: Real>(other: &RotorView<'_, T>, w: &Weights<T>, r: T) -> (bool, T) {
    let g = other.grid;
    let in_span = !(r < g.root_radius || r > g.tip_radius);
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
    /// An upper station at radius `r` with inflow `own_inflow` samples the
    /// lower rotor at r_l = K_u r. `hint` speeds up a pass over increasing
    /// radii ([`weights_from`]); any value gives the same sample.
    #[inline(always)]
    pub(crate) fn upper_sample(
        &self,
        r: T,
        own_inflow: T,
        lower: &RotorView<'_, T>,
        hint: &mut usize,
    ) -> Sample<UpperStationInput<T>, T> {
        let r_l = self.contraction * r;
        let w = weights_from(&lower.grid.r, r_l, hint);
        let (in_span, q_at) = sampled_loading(lower, &w, r_l);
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
            at_upper_tip: false,
        }
    }

    /// A lower station at radius `r` samples the upper rotor at
    /// r_u = r / K_u when inside the upper wake, r ≤ K_u r_tip,u; outside,
    /// it sees no loading, no induced inflow and F = 1, unless the map
    /// samples `beyond_wake`: then the upper rotor at its tip, r_u = r_tip,u.
    #[inline(always)]
    pub(crate) fn lower_sample(
        &self,
        r: T,
        upper: &RotorView<'_, T>,
        hint: &mut usize,
    ) -> Sample<LowerStationInput<T>, T> {
        let k = self.contraction;
        let inside = r <= k * upper.grid.tip_radius;
        let at_upper_tip = !inside && self.beyond_wake;
        let r_u = if at_upper_tip {
            upper.grid.tip_radius
        } else {
            r / k
        };
        let w = weights_from(&upper.grid.r, r_u, hint);
        let sampled = inside || at_upper_tip;
        let (in_span, q_at) = if sampled {
            sampled_loading(upper, &w, r_u)
        } else {
            (false, T::zero())
        };
        let (upper_loading, upper_induced, upper_tip_loss) = if sampled {
            (
                q_at / r_u,
                w.value(upper.inflow) - self.climb,
                w.value(upper.tip_loss),
            )
        } else {
            (T::zero(), T::zero(), T::one())
        };
        Sample {
            input: LowerStationInput {
                climb: self.climb,
                contraction: k,
                far_wake_contraction: self.far_wake_contraction,
                separation_over_radius: self.separation_over_radius,
                radius: r,
                other_tip_radius: upper.grid.tip_radius,
                inside_upper_wake: inside,
                upper_loading,
                upper_induced,
                upper_tip_loss,
            },
            weights: w,
            in_span,
            loading_density: q_at,
            at_upper_tip,
        }
    }
}
