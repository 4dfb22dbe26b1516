//! Rotor geometry (contract §2), validated on construction, and the station
//! grid it discretises to ([`StationGrid`]).

use crate::checks::{finite, positive};
use crate::error::InputError;
use crate::models::grid::{StationGrid, interp_held};
use crate::traits::Real;
use serde::{Deserialize, Serialize};

/// Chord distribution c(r)/R.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Chord<T> {
    /// The same chord everywhere.
    Constant(T),
    /// Linear from `root` (at the root cutout) to `tip` (at the tip radius).
    Linear {
        /// c/R at the root cutout.
        root: T,
        /// c/R at the tip.
        tip: T,
    },
    /// A table of (r, c/R), linear between entries, held beyond them.
    Table {
        /// Radii, strictly increasing.
        r: Vec<T>,
        /// Chords, positive.
        chord: Vec<T>,
    },
}

/// Twist distribution: θ(r) relative to the collective θ_0 (the pitch at 0.75 R).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Twist<T> {
    /// θ(r) = θ_0 + θ_tw (r − 0.75), θ_tw in degrees per unit r.
    Linear(T),
    /// The ideal twist θ(r) = θ_0 · 0.75 / r (θ r constant), which gives
    /// uniform inflow without tip loss.
    Ideal,
    /// θ(r) = θ_0 + t(r) − t(0.75), t tabulated in degrees, linear between
    /// entries, held beyond them.
    Table {
        /// Radii, strictly increasing.
        r: Vec<T>,
        /// Twist in degrees.
        deg: Vec<T>,
    },
}

/// The unchecked description of a rotor, as written in a case file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorSpec<T> {
    /// Blade count N_b (≥ 1).
    pub blades: usize,
    /// Root cutout r_root, by R, in [0, tip_radius).
    pub root_cutout: T,
    /// Tip radius r_tip, by R of the reference rotor (1 for it).
    pub tip_radius: T,
    /// Chord distribution.
    pub chord: Chord<T>,
    /// Twist distribution.
    pub twist: Twist<T>,
    /// Number of equal annuli from root to tip (≥ 2).
    pub stations: usize,
}

/// A validated rotor geometry. Construct with [`RotorGeometry::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RotorSpec<T>", into = "RotorSpec<T>")]
#[serde(bound(serialize = "T: Real + Serialize", deserialize = "T: Real + Deserialize<'de>"))]
pub struct RotorGeometry<T: Real> {
    spec: RotorSpec<T>,
}

impl<T: Real> From<RotorGeometry<T>> for RotorSpec<T> {
    fn from(g: RotorGeometry<T>) -> Self {
        g.spec
    }
}

impl<T: Real> TryFrom<RotorSpec<T>> for RotorGeometry<T> {
    type Error = InputError;
    fn try_from(spec: RotorSpec<T>) -> Result<Self, InputError> {
        RotorGeometry::new(spec)
    }
}

fn check_table<T: Real>(field: &str, r: &[T], values: &[T], value_name: &str) -> Result<(), InputError> {
    if r.len() < 2 {
        return Err(InputError::new(format!("{field}.r"), "needs at least 2 entries"));
    }
    if r.len() != values.len() {
        return Err(InputError::new(
            format!("{field}.{value_name}"),
            format!("has {} entries but r has {}", values.len(), r.len()),
        ));
    }
    for (i, &x) in r.iter().enumerate() {
        finite(&format!("{field}.r[{i}]"), x)?;
        if i > 0 && !(x > r[i - 1]) {
            return Err(InputError::new(
                format!("{field}.r"),
                "must be strictly increasing",
            ));
        }
    }
    for (i, &v) in values.iter().enumerate() {
        finite(&format!("{field}.{value_name}[{i}]"), v)?;
    }
    Ok(())
}

/// Rejects a blade count below one.
fn check_blades(blades: usize) -> Result<(), InputError> {
    if blades < 1 {
        return Err(InputError::new("blades", format!("must be ≥ 1, got {blades}")));
    }
    Ok(())
}

/// Rejects a grid whose solidity is not positive and finite at some station
/// (the chord law must be positive at every station actually used).
fn check_station_solidity<T: Real>(grid: &StationGrid<T>) -> Result<(), InputError> {
    if let Some(i) = grid
        .solidity
        .iter()
        .position(|s| !(*s > T::zero()) || !s.is_finite())
    {
        return Err(InputError::new(
            "chord",
            format!(
                "must be positive at every station; not at r = {}",
                grid.r[i].to_f64()
            ),
        ));
    }
    Ok(())
}

impl<T: Real> RotorGeometry<T> {
    /// Validates a rotor description.
    ///
    /// Rejected: blades < 1, non-finite numbers, tip radius ≤ 0, root cutout
    /// outside [0, tip), a chord that is not positive at some station or
    /// table entry, fewer than 2 stations, malformed tables.
    pub fn new(spec: RotorSpec<T>) -> Result<Self, InputError> {
        Self::new_with_grid(spec).map(|(geometry, _)| geometry)
    }

    /// [`RotorGeometry::new`], with the station grid its checks build
    /// ([`RotorGeometry::grid`]), for a caller that needs both.
    pub fn new_with_grid(spec: RotorSpec<T>) -> Result<(Self, StationGrid<T>), InputError> {
        check_blades(spec.blades)?;
        let tip = positive("tip_radius", spec.tip_radius)?;
        let root = finite("root_cutout", spec.root_cutout)?;
        if !(root >= T::zero() && root < tip) {
            return Err(InputError::new(
                "root_cutout",
                format!(
                    "must lie in [0, tip_radius = {}), got {}",
                    tip.to_f64(),
                    root.to_f64()
                ),
            ));
        }
        if spec.stations < 2 {
            return Err(InputError::new(
                "stations",
                format!("must be ≥ 2, got {}", spec.stations),
            ));
        }
        if spec.stations > 100_000 {
            return Err(InputError::new(
                "stations",
                format!("must be ≤ 100000, got {}", spec.stations),
            ));
        }
        match &spec.chord {
            Chord::Constant(c) => {
                positive("chord", *c)?;
            }
            Chord::Linear { root: cr, tip: ct } => {
                positive("chord.root", *cr)?;
                positive("chord.tip", *ct)?;
            }
            Chord::Table { r, chord } => {
                check_table("chord", r, chord, "chord")?;
                for (i, &c) in chord.iter().enumerate() {
                    positive(&format!("chord.chord[{i}]"), c)?;
                }
            }
        }
        match &spec.twist {
            Twist::Linear(t) => {
                finite("twist", *t)?;
            }
            Twist::Ideal => {}
            Twist::Table { r, deg } => check_table("twist", r, deg, "deg")?,
        }
        let geometry = Self { spec };
        // The chord law must be positive at every station actually used.
        let grid = geometry.grid();
        check_station_solidity(&grid)?;
        Ok((geometry, grid))
    }

    /// The description this geometry was built from.
    pub fn spec(&self) -> &RotorSpec<T> {
        &self.spec
    }
    /// Blade count N_b.
    pub fn blades(&self) -> usize {
        self.spec.blades
    }
    /// Root cutout r_root.
    pub fn root_cutout(&self) -> T {
        self.spec.root_cutout
    }
    /// Tip radius r_tip.
    pub fn tip_radius(&self) -> T {
        self.spec.tip_radius
    }
    /// Station count N.
    pub fn stations(&self) -> usize {
        self.spec.stations
    }

    /// The same rotor with another blade count (used for the 2N_b reference
    /// rotor of κ_sep).
    pub fn with_blades(&self, blades: usize) -> Result<Self, InputError> {
        let mut spec = self.spec.clone();
        spec.blades = blades;
        Self::new(spec)
    }

    /// [`Self::with_blades`] together with its grid, from this geometry's
    /// `grid`: the station radii and the pitch law do not depend on N_b, so
    /// only the blade count and σ(r) are formed again (the same numbers
    /// [`Self::grid`] would give), and only what N_b changes is checked.
    pub(crate) fn with_blades_and_grid(
        &self,
        grid: &StationGrid<T>,
        blades: usize,
    ) -> Result<(Self, StationGrid<T>), InputError> {
        check_blades(blades)?;
        let mut spec = self.spec.clone();
        spec.blades = blades;
        let geometry = Self { spec };
        let mut grid = grid.clone();
        grid.blades = T::from_count(blades);
        for (s, &r) in grid.solidity.iter_mut().zip(&grid.r) {
            *s = geometry.local_solidity(r);
        }
        check_station_solidity(&grid)?;
        Ok((geometry, grid))
    }

    /// Chord c(r)/R, the law extended beyond the blade where needed.
    pub fn chord_at(&self, r: T) -> T {
        match &self.spec.chord {
            Chord::Constant(c) => *c,
            Chord::Linear { root, tip } => {
                let (r0, r1) = (self.spec.root_cutout, self.spec.tip_radius);
                *root + (*tip - *root) * (r - r0) / (r1 - r0)
            }
            Chord::Table { r: rs, chord } => interp_held(rs, chord, r),
        }
    }

    /// Local solidity σ(r) = N_b c(r) / π (contract §2).
    pub fn local_solidity(&self, r: T) -> T {
        T::from_count(self.spec.blades) * self.chord_at(r) / T::PI()
    }

    /// Thrust-weighted solidity 3 ∫₀^{r_tip} σ(r) r² dr (contract §2), by
    /// composite Simpson (exact for constant and linear chord).
    pub fn thrust_weighted_solidity(&self) -> T {
        let n = 1000;
        let h = self.spec.tip_radius / T::from_count(n);
        let f = |r: T| self.local_solidity(r) * r * r;
        let mut sum = f(T::zero()) + f(self.spec.tip_radius);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            sum += T::constant(w) * f(h * T::from_count(i));
        }
        T::constant(3.0) * sum * h / T::constant(3.0)
    }

    /// Twist θ(r) − θ_0 in radians, for the additive twist laws; and the
    /// multiplicative factor on θ_0. Pitch: θ(r) = θ_0 · scale + offset.
    fn pitch_law(&self, r: T) -> (T, T) {
        let three_quarters = T::constant(0.75);
        match &self.spec.twist {
            Twist::Linear(tw) => (T::one(), (*tw * (r - three_quarters)).to_radians()),
            Twist::Ideal => (three_quarters / r, T::zero()),
            Twist::Table { r: rs, deg } => (
                T::one(),
                (interp_held(rs, deg, r) - interp_held(rs, deg, three_quarters)).to_radians(),
            ),
        }
    }

    /// The station grid: N equal annuli from root to tip, stations at their
    /// midpoints (contract §2).
    pub fn grid(&self) -> StationGrid<T> {
        let n = self.spec.stations;
        let (r0, r1) = (self.spec.root_cutout, self.spec.tip_radius);
        let dr = (r1 - r0) / T::from_count(n);
        let half = T::constant(0.5);
        let mut grid = StationGrid {
            r: Vec::with_capacity(n),
            dr,
            root_radius: r0,
            tip_radius: r1,
            blades: T::from_count(self.spec.blades),
            solidity: Vec::with_capacity(n),
            pitch_scale: Vec::with_capacity(n),
            pitch_offset: Vec::with_capacity(n),
            twist_slope_scale_deg: T::zero(),
            twist_slope_offset_deg: T::zero(),
            speed: T::one(),
        };
        for i in 0..n {
            let r = r0 + (T::from_count(i) + half) * dr;
            let (scale, offset) = self.pitch_law(r);
            grid.r.push(r);
            grid.solidity.push(self.local_solidity(r));
            grid.pitch_scale.push(scale);
            grid.pitch_offset.push(offset);
        }
        // Least-squares slope of θ(r) over the stations, for Landgrebe's θ_tw.
        let mean = |v: &[T]| v.iter().fold(T::zero(), |a, &b| a + b) / T::from_count(n);
        let rm = mean(&grid.r);
        let slope = |v: &[T]| {
            let vm = mean(v);
            let mut num = T::zero();
            let mut den = T::zero();
            for (x, y) in grid.r.iter().zip(v) {
                num += (*x - rm) * (*y - vm);
                den += (*x - rm) * (*x - rm);
            }
            num / den
        };
        grid.twist_slope_scale_deg = slope(&grid.pitch_scale);
        grid.twist_slope_offset_deg = slope(&grid.pitch_offset).to_degrees();
        grid
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec() -> RotorSpec<f64> {
        RotorSpec {
            blades: 3,
            root_cutout: 0.191,
            tip_radius: 1.0,
            chord: Chord::Constant(0.0879),
            twist: Twist::Linear(0.0),
            stations: 50,
        }
    }

    #[test]
    fn stations_are_annulus_midpoints() {
        let g = RotorGeometry::new(spec()).unwrap().grid();
        let dr = (1.0 - 0.191) / 50.0;
        assert!((g.dr - dr).abs() < 1e-15);
        assert!((g.r[0] - (0.191 + dr / 2.0)).abs() < 1e-15);
        assert!((g.r[49] - (1.0 - dr / 2.0)).abs() < 1e-14);
    }

    #[test]
    fn thrust_weighted_solidity_of_constant_chord_is_nb_c_over_pi() {
        let g = RotorGeometry::new(spec()).unwrap();
        let expect = 3.0 * 0.0879 / std::f64::consts::PI;
        assert!((g.thrust_weighted_solidity() - expect).abs() < 1e-14);
    }

    #[test]
    fn thrust_weighted_solidity_of_linear_taper_by_hand() {
        // c(r) = c0 + c1 r: 3 ∫0^1 σ r² dr = (N_b/π)(c0 + 3 c1 / 4).
        let mut s = spec();
        s.root_cutout = 0.2;
        s.chord = Chord::Linear { root: 0.1, tip: 0.05 };
        let c1 = (0.05 - 0.1) / 0.8;
        let c0 = 0.1 - c1 * 0.2;
        let expect = 3.0 / std::f64::consts::PI * (c0 + 0.75 * c1);
        let g = RotorGeometry::new(s).unwrap();
        assert!((g.thrust_weighted_solidity() - expect).abs() < 1e-13);
    }

    #[test]
    fn linear_twist_pitch_is_collective_at_three_quarters() {
        let mut s = spec();
        s.twist = Twist::Linear(-10.0);
        let g = RotorGeometry::new(s).unwrap().grid();
        let i = 10;
        let expect = 0.2 + (-10.0_f64 * (g.r[i] - 0.75)).to_radians();
        assert!((g.pitch(i, 0.2) - expect).abs() < 1e-15);
        assert!((g.equivalent_linear_twist_deg(0.2) + 10.0).abs() < 1e-12);
    }

    #[test]
    fn ideal_twist_has_constant_pitch_times_radius() {
        let mut s = spec();
        s.twist = Twist::Ideal;
        let g = RotorGeometry::new(s).unwrap().grid();
        for i in 0..g.len() {
            assert!((g.pitch(i, 0.1) * g.r[i] - 0.075).abs() < 1e-15);
        }
    }
}
