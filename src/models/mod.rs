//! Models: rotor geometry, the reference polar and tip-loss models, the
//! isolated rotor, the coaxial pair, settings and results.

mod coaxial;
pub mod geometry;
mod monolithic;
mod polar;
mod results;
mod rotor;
mod settings;
mod tabulated;
mod tip_loss;

pub use coaxial::{CoaxialRotor, CoaxialState, TrimTarget, loading_density_at};
pub use geometry::{Chord, RotorGeometry, RotorSpec, StationGrid, Twist};
pub use monolithic::{IsolatedSystem, MonolithicResidual, MonolithicWorkspace};
pub use polar::LinearPolar;
pub use results::{
    CoaxialSolution, CoaxialTrim, CouplingReport, CouplingSample, IsolatedSolution, LossFactors,
    ReferenceRotors, RotorPerformance, Sections, SolvedBy, Sweep, SweepFailure, TrimReport,
    coaxial_figure_of_merit_eq23, coaxial_figure_of_merit_eq24, figure_of_merit, finite_value,
    positive_ratio,
};
pub(crate) use rotor::check_thrust;
pub use rotor::{RotorModel, collective_guess};
pub use settings::{CoaxialMethod, CouplingTolerance, SolverSettings};
pub use tabulated::{ReynoldsTables, TableError, TabulatedPolar};
pub use tip_loss::{NoTipLoss, PrandtlTipLoss, PrandtlTipRootLoss};
