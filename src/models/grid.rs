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
    /// The C¹ reconstruction's correction of the linear one
    /// ([`weights_smooth`]), where it is not the linear one.
    smooth: Option<Smooth<T>>,
}

/// The C¹ reconstruction's share of the second differences at the
/// sample's two stations j0 = i and j1 = i + 1 ([`weights_smooth`]):
/// −½ t (1 − t)² of D_i = y_{i+1} − 2 y_i + y_{i−1} and −½ t² (1 − t) of
/// D_{i+1}, and the outer stations i − 1 and i + 2 (`outer`), each clamped
/// to the grid: where one is clamped (i or i + 1 an end station) its
/// difference's share is zero.
#[derive(Debug, Clone, Copy)]
struct Smooth<T> {
    curvature: [T; 2],
    outer: [usize; 2],
}

impl<T: Real> Smooth<T> {
    /// The second differences D_i and D_{i+1} of `y` at stations i, i + 1
    /// (finite at an end, where their shares are zero).
    #[inline(always)]
    fn differences(&self, y: &[T], i: usize) -> [T; 2] {
        let (a, b) = (y[i], y[i + 1]);
        [y[self.outer[0]] - (a + a) + b, y[self.outer[1]] - (b + b) + a]
    }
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
        smooth: None,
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
        smooth: None,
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
        smooth: None,
    }
}

/// The weights of a C¹ reconstruction of station values over the blade
/// span [lo, hi] on a uniform grid of spacing H: between stations i and
/// i + 1, at t = (x − x_i)/H, the cubic Hermite curve through y_i and
/// y_{i+1} with the centred slopes (y_{i+1} − y_{i−1})/(2H) (Catmull-Rom),
/// written as the linear interpolation less a share of the second
/// differences D_i = y_{i+1} − 2 y_i + y_{i−1},
///
/// ```text
/// y(x) = (1 − t) y_i + t y_{i+1} − ½ t (1 − t) [(1 − t) D_i + t D_{i+1}],
/// ```
///
/// with D_0 = D_{n−1} = 0 (the stations beyond the ends on the end
/// segments' lines, y_{−1} = 2 y_0 − y_1), so that the end slopes are the
/// end segments' and the curve joins [`weights_on_span`]'s end segments,
/// continued straight to the span's edges, with a continuous slope. It
/// passes through every station's value (the limits that sample a rotor at
/// its own stations stay exact), is exact for a line, and is C¹ in x
/// across every station, so that a sample moving with K_u or the geometry
/// has no kink there.
#[inline(always)]
pub(crate) fn weights_smooth<T: Real>(xs: &[T], x: T, span: (T, T), hint: &mut usize) -> Weights<T> {
    let mut w = weights_on_span(xs, x, span, hint);
    let n = xs.len();
    if n < 3 || !(x > xs[0] && x < xs[n - 1]) {
        return w;
    }
    let t = w.t;
    let k = T::constant(0.5) * t * (T::one() - t);
    let (below, above) = (w.j0 > 0, w.j1 + 1 < n);
    w.smooth = Some(Smooth {
        curvature: [
            if below { -k * (T::one() - t) } else { T::zero() },
            if above { -k * t } else { T::zero() },
        ],
        outer: [w.j0.saturating_sub(1), (w.j1 + 1).min(n - 1)],
    });
    w
}

impl<T: Real> Weights<T> {
    /// The interpolated value of `y`.
    #[inline(always)]
    pub(crate) fn value(&self, y: &[T]) -> T {
        let linear = y[self.j0] + self.t * (y[self.j1] - y[self.j0]);
        match &self.smooth {
            Some(s) => {
                let [d0, d1] = s.differences(y, self.j0);
                linear + s.curvature[0] * d0 + s.curvature[1] * d1
            }
            None => linear,
        }
    }
    /// Its derivative in x.
    #[inline(always)]
    pub(crate) fn slope(&self, y: &[T]) -> T {
        if self.width <= T::zero() {
            return T::zero();
        }
        let linear = (y[self.j1] - y[self.j0]) / self.width;
        match &self.smooth {
            Some(s) => {
                let [d0, d1] = s.differences(y, self.j0);
                let [c0, c1] = self.curvature_slopes(s);
                linear + (c0 * d0 + c1 * d1) / self.width
            }
            None => linear,
        }
    }
    /// d/dt of the shares of D_i and D_{i+1}: −½ (1 − t)(1 − 3t) and
    /// −½ t (2 − 3t) (zero where the outer station is clamped to an end).
    #[inline(always)]
    fn curvature_slopes(&self, s: &Smooth<T>) -> [T; 2] {
        let (t, half, three) = (self.t, T::constant(0.5), T::constant(3.0));
        [
            if s.outer[0] < self.j0 {
                -half * (T::one() - t) * (T::one() - three * t)
            } else {
                T::zero()
            },
            if s.outer[1] > self.j1 {
                -half * t * (T::constant(2.0) - three * t)
            } else {
                T::zero()
            },
        ]
    }
    /// The station at which the reconstruction has a kink within
    /// `tolerance` (in weight) of the sample, if any: an interior station
    /// (and, when held, an end station) that t is near, of `n` stations.
    pub(crate) fn station_near(&self, tolerance: T, n: usize) -> Option<usize> {
        if self.j0 == self.j1 || self.width <= T::zero() || self.smooth.is_some() {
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
    /// The stations with their weights in the value: the linear
    /// reconstruction's two, and for the C¹ one the second differences'
    /// shares spread over stations i − 1 to i + 2 (an unused slot, or an
    /// outer station clamped to an end, has weight zero).
    #[inline(always)]
    pub(crate) fn pairs(&self) -> [(usize, T); 4] {
        let (i, j, t) = (self.j0, self.j1, self.t);
        let mut out = [(i, T::one() - t), (j, t), (i, T::zero()), (j, T::zero())];
        if let Some(s) = &self.smooth {
            let [c0, c1] = s.curvature;
            // c0 (y_{i−1} − 2 y_i + y_{i+1}) + c1 (y_i − 2 y_{i+1} + y_{i+2}).
            out[0].1 += c1 - (c0 + c0);
            out[1].1 += c0 - (c1 + c1);
            out[2] = (s.outer[0], c0);
            out[3] = (s.outer[1], c1);
        }
        out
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
    fn the_smooth_weights_interpolate_are_exact_for_lines_and_c1_at_stations() {
        // A uniform grid of 6 stations on the span [0.2, 0.8].
        let xs: Vec<f64> = (0..6).map(|i| 0.25 + 0.1 * i as f64).collect();
        let span = (0.2, 0.8);
        let at = |x: f64| weights_smooth(&xs, x, span, &mut 0);
        let f = |x: f64| (3.0 * x).sin() + x * x;
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let line: Vec<f64> = xs.iter().map(|&x| 1.0 - 2.0 * x).collect();
        for k in 0..=120 {
            let x = 0.2 + 0.6 * k as f64 / 120.0;
            let w = at(x);
            assert!((w.value(&line) - (1.0 - 2.0 * x)).abs() < 1e-13, "line at {x}");
            assert!((w.slope(&line) + 2.0).abs() < 1e-12, "line slope at {x}");
            // The slope is the value's derivative (a centred difference;
            // C¹, not C², at the stations: 1e-5).
            let d = 1e-6;
            let fd = (at(x + d).value(&ys) - at(x - d).value(&ys)) / (2.0 * d);
            if x > 0.2 + d && x < 0.8 - d {
                assert!(
                    (w.slope(&ys) - fd).abs() < 1e-5,
                    "slope at {x}: {} vs {fd}",
                    w.slope(&ys)
                );
            }
        }
        // Through every station's value; value and slope continuous across
        // each station (from either side).
        for (j, &x) in xs.iter().enumerate() {
            assert!((at(x).value(&ys) - ys[j]).abs() < 1e-14, "station {j}");
            let (l, r) = (at(x - 1e-12), at(x + 1e-12));
            assert!((l.value(&ys) - r.value(&ys)).abs() < 1e-10, "station {j}");
            assert!((l.slope(&ys) - r.slope(&ys)).abs() < 1e-9, "slope at station {j}");
            assert_eq!(at(x).station_near(1e-9, xs.len()), None);
        }
        // Third order for a smooth function: a tenth of the linear error.
        let linear = |x: f64| weights_on_span(&xs, x, span, &mut 0).value(&ys);
        let mid = 0.25 + 0.1 * 2.5;
        assert!((at(mid).value(&ys) - f(mid)).abs() < 0.1 * (linear(mid) - f(mid)).abs());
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
