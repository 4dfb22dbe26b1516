//! One rotor as the plug-ins make it: a validated geometry, its station
//! grid, the polar of each station and a tip-loss model. How it is solved
//! is the formulations' and drivers' business ([`crate::solve`]).

use crate::checks::finite;
use crate::error::InputError;
use crate::models::geometry::RotorGeometry;
use crate::models::grid::{SectionPolars, StationGrid};
use crate::traits::{Polar, Real, TipLoss};

/// A rotor ready to solve: validated geometry, its station grid, a polar and
/// a tip-loss model.
#[derive(Debug, Clone)]
pub struct RotorModel<T: Real, P, L> {
    geometry: RotorGeometry<T>,
    grid: StationGrid<T>,
    solidity: T,
    /// Section polars; station i uses `polars[station_polar[i]]`.
    polars: Vec<P>,
    station_polar: Vec<usize>,
    /// Tip-loss model.
    pub tip_loss: L,
}

impl<T: Real, P: Polar<T>, L: TipLoss<T>> RotorModel<T, P, L> {
    /// A rotor from a validated geometry, one polar along the whole blade.
    pub fn new(geometry: RotorGeometry<T>, polar: P, tip_loss: L) -> Self {
        let grid = geometry.grid();
        let solidity = geometry.thrust_weighted_solidity();
        let station_polar = vec![0; grid.len()];
        Self {
            geometry,
            grid,
            solidity,
            polars: vec![polar],
            station_polar,
            tip_loss,
        }
    }

    /// A rotor whose polar changes along the blade: `sections` lists
    /// (r_from, polar) with r_from strictly increasing; each station uses the
    /// last section whose r_from is at or inboard of it (the first section
    /// also covers any station inboard of its r_from).
    pub fn with_sections(
        geometry: RotorGeometry<T>,
        sections: Vec<(T, P)>,
        tip_loss: L,
    ) -> Result<Self, InputError> {
        if sections.is_empty() {
            return Err(InputError::new("airfoil.sections", "needs at least one section"));
        }
        for (i, (r, _)) in sections.iter().enumerate() {
            finite(&format!("airfoil.sections[{i}].r_from"), *r)?;
            if i > 0 && !(*r > sections[i - 1].0) {
                return Err(InputError::new(
                    "airfoil.sections",
                    "r_from must increase strictly",
                ));
            }
        }
        let grid = geometry.grid();
        let station_polar = grid
            .r
            .iter()
            .map(|&r| sections.iter().rposition(|(from, _)| *from <= r).unwrap_or(0))
            .collect();
        let solidity = geometry.thrust_weighted_solidity();
        let polars = sections.into_iter().map(|(_, p)| p).collect();
        Ok(Self {
            geometry,
            grid,
            solidity,
            polars,
            station_polar,
            tip_loss,
        })
    }
}

impl<T: Real, P, L> RotorModel<T, P, L> {
    /// The polar at station `i`.
    pub fn polar_at(&self, i: usize) -> &P {
        &self.polars[self.station_polar[i]]
    }

    /// The distinct polars, in section order.
    pub fn polars(&self) -> &[P] {
        &self.polars
    }

    /// Which polar each station uses.
    pub fn station_polars(&self) -> &[usize] {
        &self.station_polar
    }

    /// The polars by station, as the station solver takes them.
    pub fn section_polars(&self) -> SectionPolars<'_, P> {
        SectionPolars {
            polars: &self.polars,
            by_station: &self.station_polar,
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &RotorGeometry<T> {
        &self.geometry
    }
    /// The station grid.
    pub fn grid(&self) -> &StationGrid<T> {
        &self.grid
    }
    /// Thrust-weighted solidity (contract §2).
    pub fn solidity(&self) -> T {
        self.solidity
    }

    /// The same rotor over another geometry with as many stations (in
    /// another number type, say), each section polar mapped by `polar`
    /// and the tip-loss model `tip_loss`: every station keeps its section.
    /// An error when the station counts differ.
    pub fn mapped<U: Real, Q, M>(
        &self,
        geometry: RotorGeometry<U>,
        polar: impl Fn(&P) -> Q,
        tip_loss: M,
    ) -> Result<RotorModel<U, Q, M>, InputError> {
        let solidity = geometry.thrust_weighted_solidity();
        let grid = geometry.grid();
        self.mapped_with(geometry, grid, solidity, polar, tip_loss)
    }

    /// [`RotorModel::mapped`] with the geometry's grid and thrust-weighted
    /// solidity given (from [`RotorGeometry::new_with_grid`], and computed
    /// by the caller, e.g. in closed form where the chord law allows it,
    /// instead of by the 1000-point integral).
    pub fn mapped_with<U: Real, Q, M>(
        &self,
        geometry: RotorGeometry<U>,
        grid: StationGrid<U>,
        solidity: U,
        polar: impl Fn(&P) -> Q,
        tip_loss: M,
    ) -> Result<RotorModel<U, Q, M>, InputError> {
        if grid.len() != self.grid.len() {
            return Err(InputError::new(
                "stations",
                format!(
                    "the mapped rotor has {} stations, not {}",
                    grid.len(),
                    self.grid.len()
                ),
            ));
        }
        let mut grid = grid;
        grid.speed = U::constant(self.grid.speed.to_f64());
        Ok(RotorModel {
            geometry,
            grid,
            solidity,
            polars: self.polars.iter().map(polar).collect(),
            station_polar: self.station_polar.clone(),
            tip_loss,
        })
    }

    /// The same rotor with each section polar mapped by `polar` (geometry,
    /// grid and tip loss kept).
    pub fn with_polars<Q>(&self, polar: impl Fn(&P) -> Q) -> RotorModel<T, Q, L>
    where
        L: Clone,
    {
        RotorModel {
            geometry: self.geometry.clone(),
            grid: self.grid.clone(),
            solidity: self.solidity,
            polars: self.polars.iter().map(polar).collect(),
            station_polar: self.station_polar.clone(),
            tip_loss: self.tip_loss.clone(),
        }
    }

    /// The rotor's rotational speed over the reference speed, s = Ω/Ω_ref
    /// ([`StationGrid::speed`]; 1 unless set).
    pub fn speed_ratio(&self) -> T {
        self.grid.speed
    }

    /// The same rotor turning at `speed` times the reference speed: every
    /// inflow and coefficient stays by the reference Ω R, the blade
    /// elements see s r, the torque is C_P/s ([`StationGrid::speed`]). An
    /// error unless `speed` is finite and positive.
    pub fn with_speed_ratio(mut self, speed: T) -> Result<Self, InputError> {
        crate::checks::positive("speed_ratio", speed)?;
        self.grid.speed = speed;
        Ok(self)
    }

    /// Sets the rotor's speed ratio in place (a trim that solves for it;
    /// the caller keeps it positive).
    pub(crate) fn set_speed_ratio(&mut self, speed: T) {
        self.grid.speed = speed;
    }

    /// The same rotor with another blade count.
    pub fn with_blades(&self, blades: usize) -> Result<Self, InputError>
    where
        P: Clone,
        L: Clone,
    {
        // A new blade count changes the grid's solidity and blade count
        // only: the station radii, the pitch law and so the polar of each
        // station stay the same.
        let (geometry, grid) = self.geometry.with_blades_and_grid(&self.grid, blades)?;
        // σ is proportional to N_b: scale the thrust-weighted solidity
        // rather than integrate it again (1000 Simpson points).
        let solidity = self.solidity * T::from_count(blades) / T::from_count(self.geometry.blades());
        Ok(Self {
            geometry,
            grid,
            solidity,
            polars: self.polars.clone(),
            station_polar: self.station_polar.clone(),
            tip_loss: self.tip_loss.clone(),
        })
    }
}
