//! The discretised blade: station radii, solidity and pitch law
//! ([`StationGrid`], built by [`crate::models::RotorGeometry::grid`]), a
//! station's fixed data ([`StationSetup`]), the polar of each station
//! ([`SectionPolars`]), and the linear interpolation between stations that
//! samples one rotor at another's radius.

use crate::traits::{Real, TipLossInput};

/// A station's fixed data: where it is and how it is pitched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationSetup<T> {
    /// Radius r.
    pub r: T,
    /// Local solidity σ(r).
    pub solidity: T,
    /// Blade pitch θ(r), radians.
    pub pitch: T,
    /// Blade count (for the tip loss).
    pub blades: T,
    /// Root cutout of this rotor.
    pub root_radius: T,
    /// Tip radius of this rotor.
    pub tip_radius: T,
    /// The rotor's rotational speed over the reference speed s = Ω/Ω_ref
    /// ([`StationGrid::speed`]).
    pub speed: T,
}

impl<T: Real> StationSetup<T> {
    /// The radius at which the blade element sees its speed: s r, its
    /// tangential speed by Ω_ref R ([`StationGrid::element_radius`]).
    pub fn element_radius(&self) -> T {
        self.speed * self.r
    }

    /// The tip-loss model's input at this station and `inflow` (by the
    /// reference speed): the rotor's own inflow ratio λ/s, which makes
    /// r φ = λ/s with φ = λ/(s r).
    pub fn tip_loss_input(&self, inflow: T) -> TipLossInput<T> {
        TipLossInput {
            r: self.r,
            inflow: inflow / self.speed,
            blades: self.blades,
            root_radius: self.root_radius,
            tip_radius: self.tip_radius,
        }
    }
}

/// A blade's polars by station: station i uses `polars[by_station[i]]`.
#[derive(Debug)]
pub struct SectionPolars<'a, P> {
    /// The distinct polars.
    pub polars: &'a [P],
    /// Index into `polars` for each station.
    pub by_station: &'a [usize],
}

impl<P> Clone for SectionPolars<'_, P> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<P> Copy for SectionPolars<'_, P> {}

impl<'a, P> SectionPolars<'a, P> {
    /// The polar of station `i`.
    pub fn at(&self, i: usize) -> &'a P {
        &self.polars[self.by_station[i]]
    }
}

/// The discretised blade: everything the station solver needs, precomputed.
#[derive(Debug, Clone, PartialEq)]
pub struct StationGrid<T> {
    /// Station radii (annulus midpoints).
    pub r: Vec<T>,
    /// Annulus width dr.
    pub dr: T,
    /// Root cutout (start of the blade span).
    pub root_radius: T,
    /// Tip radius (end of the blade span).
    pub tip_radius: T,
    /// Blade count as a number.
    pub blades: T,
    /// Local solidity σ(r) at each station.
    pub solidity: Vec<T>,
    /// θ(r) = θ_0 · pitch_scale + pitch_offset (radians).
    pub pitch_scale: Vec<T>,
    /// See `pitch_scale`.
    pub pitch_offset: Vec<T>,
    /// Least-squares slope over the stations of pitch_scale (per unit r;
    /// multiply by θ_0 in degrees).
    pub twist_slope_scale_deg: T,
    /// Least-squares slope over the stations of pitch_offset, degrees per unit r.
    pub twist_slope_offset_deg: T,
    /// The rotor's rotational speed over the reference speed, s = Ω/Ω_ref
    /// (1 unless set; a pair's reference is its upper rotor). Every inflow
    /// and coefficient is by Ω_ref R: a station at r sees the tangential
    /// speed s r, φ = λ/(s r), dC_T = ½ σ c_l (s r)² dr and
    /// dC_P = λ dC_T + ½ σ c_d (s r)³ dr, and its torque is C_P/s.
    pub speed: T,
}

impl<T: Real> StationGrid<T> {
    /// Number of stations.
    pub fn len(&self) -> usize {
        self.r.len()
    }
    /// Whether there are no stations (never, for a validated geometry).
    pub fn is_empty(&self) -> bool {
        self.r.is_empty()
    }
    /// Station `i`'s blade-element radius s r_i: the radius at which a rotor
    /// at reference speed would see the tangential speed this one sees
    /// ([`StationGrid::speed`]).
    pub fn element_radius(&self, i: usize) -> T {
        self.speed * self.r[i]
    }
    /// Pitch θ(r_i) at collective θ_0 (radians).
    pub fn pitch(&self, i: usize, collective: T) -> T {
        collective * self.pitch_scale[i] + self.pitch_offset[i]
    }
    /// Station `i`'s fixed data at collective θ_0 (radians).
    pub fn station_setup(&self, i: usize, collective: T) -> StationSetup<T> {
        StationSetup {
            r: self.r[i],
            solidity: self.solidity[i],
            pitch: self.pitch(i, collective),
            blades: self.blades,
            root_radius: self.root_radius,
            tip_radius: self.tip_radius,
            speed: self.speed,
        }
    }
    /// The linear twist θ_tw (degrees per unit r) that Landgrebe's model sees:
    /// the least-squares slope of θ(r) over the stations at this collective
    /// (exactly the `twist` of a linear law).
    pub fn equivalent_linear_twist_deg(&self, collective: T) -> T {
        collective.to_degrees() * self.twist_slope_scale_deg + self.twist_slope_offset_deg
    }
}

/// Linear interpolation in a table, held at the end values beyond it.
pub(crate) fn interp_held<T: Real>(xs: &[T], ys: &[T], x: T) -> T {
    weights(xs, x).value(ys)
}

/// Linear interpolation between stations as weights: the value is
/// `(1 − t) y[j0] + t y[j1]` and its derivative in x is
/// `(y[j1] − y[j0]) / width` (held ends: t = 0, width = 0, slope 0);
/// [`interp_held`] is its value. The inverse width is not formed, so the
/// value costs one division, as a plain interpolation does.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Weights<T> {
    /// The two stations.
    pub(crate) j0: usize,
    pub(crate) j1: usize,
    /// The weight of `j1`.
    pub(crate) t: T,
    /// x[j1] − x[j0] (0 where held or clamped at a span edge).
    width: T,
    /// Whether the end segments continue straight out to the span's edges
    /// ([`weights_on_span`]): then the end stations are no kinks.
    extends: bool,
}

pub(crate) fn weights<T: Real>(xs: &[T], x: T) -> Weights<T> {
    weights_from(xs, x, &mut 0)
}

/// [`weights`] for increasing `x` along a loop: the search for the
/// interval starts at `*hint` (the last call's) and walks up, so a whole
/// grid costs O(n); any hint gives the same weights.
#[inline(always)]
pub(crate) fn weights_from<T: Real>(xs: &[T], x: T, hint: &mut usize) -> Weights<T> {
    let n = xs.len();
    let held = |j| Weights {
        j0: j,
        j1: j,
        t: T::zero(),
        width: T::zero(),
        extends: false,
    };
    if x <= xs[0] {
        return held(0);
    }
    if x >= xs[n - 1] {
        return held(n - 1);
    }
    // The first j with xs[j] > x (1 ≤ j ≤ n − 1 here).
    let mut j = (*hint).clamp(1, n - 1);
    if xs[j - 1] > x {
        j = xs.partition_point(|&xi| xi <= x).clamp(1, n - 1);
    } else {
        while j < n - 1 && xs[j] <= x {
            j += 1;
        }
    }
    *hint = j;
    let width = xs[j] - xs[j - 1];
    Weights {
        j0: j - 1,
        j1: j,
        t: (x - xs[j - 1]) / width,
        width,
        extends: false,
    }
}

/// The weights of a C¹ reconstruction of station values over the blade
/// span [lo, hi]: linear between stations as [`weights_from`], and beyond
/// the end stations the end segment continued straight out to the span's
/// edge (so no kink at the end stations), held at the edge beyond it.
#[inline(always)]
pub(crate) fn weights_on_span<T: Real>(xs: &[T], x: T, (lo, hi): (T, T), hint: &mut usize) -> Weights<T> {
    let n = xs.len();
    if n < 2 || (x > xs[0] && x < xs[n - 1]) {
        let mut w = weights_from(xs, x, hint);
        w.extends = n >= 2;
        return w;
    }
    let (j0, at) = if x <= xs[0] {
        (0, x.max(lo))
    } else {
        (n - 2, x.min(hi))
    };
    let width = xs[j0 + 1] - xs[j0];
    let inside = at == x;
    Weights {
        j0,
        j1: j0 + 1,
        t: (at - xs[j0]) / width,
        width: if inside { width } else { T::zero() },
        extends: true,
    }
}

impl<T: Real> Weights<T> {
    /// The interpolated value of `y`.
    pub(crate) fn value(&self, y: &[T]) -> T {
        y[self.j0] + self.t * (y[self.j1] - y[self.j0])
    }
    /// Its derivative in x.
    pub(crate) fn slope(&self, y: &[T]) -> T {
        if self.width > T::zero() {
            (y[self.j1] - y[self.j0]) / self.width
        } else {
            T::zero()
        }
    }
    /// The station at which the reconstruction has a kink within
    /// `tolerance` (in weight) of the sample, if any: an interior station
    /// (and, when held, an end station) that t is near, of `n` stations.
    pub(crate) fn station_near(&self, tolerance: T, n: usize) -> Option<usize> {
        if self.j0 == self.j1 || self.width <= T::zero() {
            return None;
        }
        let first_open = !(self.extends && self.j0 == 0);
        let last_open = !(self.extends && self.j1 + 1 == n);
        if self.t.abs() <= tolerance && first_open {
            Some(self.j0)
        } else if (T::one() - self.t).abs() <= tolerance && last_open {
            Some(self.j1)
        } else {
            None
        }
    }
    /// The two stations with their weights.
    pub(crate) fn pairs(&self) -> [(usize, T); 2] {
        [(self.j0, T::one() - self.t), (self.j1, self.t)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_the_span_the_end_segments_continue_to_the_edges() {
        // Stations of a span [0.2, 1.0], values of a line: the
        // reconstruction is that line out to the span's edges (C¹ at the
        // end stations), then held at the edge's value.
        let xs = [0.3, 0.5, 0.7, 0.9];
        let line = |x: f64| 2.0 - 3.0 * x;
        let ys = xs.map(line);
        for x in [0.2, 0.25, 0.3, 0.4, 0.9, 0.95, 1.0] {
            let w = weights_on_span(&xs, x, (0.2, 1.0), &mut 0);
            assert!((w.value(&ys) - line(x)).abs() < 1e-14, "x = {x}");
            assert!((w.slope(&ys) + 3.0).abs() < 1e-14, "x = {x}");
        }
        for (x, edge) in [(0.1, 0.2), (1.05, 1.0)] {
            let w = weights_on_span(&xs, x, (0.2, 1.0), &mut 0);
            assert!((w.value(&ys) - line(edge)).abs() < 1e-14, "x = {x}");
            assert_eq!(w.slope(&ys), 0.0, "x = {x}");
        }
        // The end stations are no kinks; an interior station is.
        let near = |x: f64| weights_on_span(&xs, x, (0.2, 1.0), &mut 0).station_near(1e-9, 4);
        assert_eq!(near(0.9), None);
        assert_eq!(near(0.3), None);
        assert_eq!(near(0.5), Some(1));
        // Held (the midpoint edge's weights), the end stations are kinks.
        assert_eq!(weights(&xs, 0.9 - 1e-12).station_near(1e-9, 4), Some(3));
    }

    #[test]
    fn weights_from_a_hint_are_the_weights() {
        let xs = [0.1, 0.2, 0.35, 0.5, 0.8, 0.9];
        let mut hint = 0;
        // Increasing, then jumping back, then beyond either end.
        for x in [
            0.05, 0.1, 0.15, 0.2, 0.21, 0.6, 0.85, 0.9, 0.3, 0.31, 0.95, 0.12, 0.5,
        ] {
            let (a, b) = (weights(&xs, x), weights_from(&xs, x, &mut hint));
            assert_eq!((a.j0, a.j1, a.t, a.width), (b.j0, b.j1, b.t, b.width), "x = {x}");
        }
    }
}
