//! The plug-ins and their assembly: the reference polar and other polars,
//! the tip-loss models, rotor geometry with its station grid, and the rotor
//! and the coaxial pair that combine them. Nothing here solves anything.

mod geometry;
pub(crate) mod grid;
mod pair;
mod polar;
mod rotor;
mod tabulated;
mod tip_loss;

pub use geometry::{Chord, RotorGeometry, RotorSpec, Twist};
pub use grid::{SectionPolars, StationGrid, StationSetup};
pub use pair::{CoaxialRotor, ContractionSlopes, WakeEdge};
pub use polar::{LinearPolar, reynolds_drag_factor};
pub use rotor::RotorModel;
pub use tabulated::{ReynoldsTables, TableError, TabulatedPolar};
pub use tip_loss::{NoTipLoss, PrandtlTipLoss, PrandtlTipRootLoss};
