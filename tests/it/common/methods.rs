//! What the coupling models' tests share: both solution methods, their
//! settings with the nested solve's tolerances tightened, and the largest
//! difference between two trims (`crate::common::methods`).

#![allow(dead_code)]

use coax_bemt::SolverSettings;
use coax_bemt::solve::{CoaxialMethod, CoaxialTrim};

/// Both solution methods.
pub const METHODS: [CoaxialMethod; 2] = [CoaxialMethod::Nested, CoaxialMethod::Newton];

/// Settings of `method` with the nested solve's coupling and trim
/// tolerances tightened so that both solves stop well inside 1e-10.
pub fn settings(method: CoaxialMethod) -> SolverSettings<f64> {
    let mut s = SolverSettings::<f64> {
        method,
        ..SolverSettings::default()
    };
    s.coupling.ct = 1e-14;
    s.coupling.cp = 1e-15;
    s.coupling.max_sweeps = 5000;
    s.trim.tolerance = 1e-13;
    s
}

/// |a − b| for every number two trims report: both rotors' C_T, C_P and
/// collective (radians), the largest.
pub fn largest_difference(a: &CoaxialTrim<f64>, b: &CoaxialTrim<f64>) -> f64 {
    let (a, b) = (&a.solution, &b.solution);
    [
        a.upper.ct - b.upper.ct,
        a.lower.ct - b.lower.ct,
        a.upper.cp - b.upper.cp,
        a.lower.cp - b.lower.cp,
        (a.upper.collective_deg - b.upper.collective_deg).to_radians(),
        (a.lower.collective_deg - b.lower.collective_deg).to_radians(),
    ]
    .iter()
    .fold(0.0f64, |m, d| m.max(d.abs()))
}
