//! The peer cross-check: the isolated rotor of CCBlade.jl's hover
//! regression test, against CCBlade's C_T and C_Q.

use super::data;
use crate::error::SolveError;
use crate::models::{Chord, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, TabulatedPolar, Twist};
use crate::solve::SolverSettings;
use serde::{Deserialize, Serialize};

/// The CCBlade.jl cross-check rotor: 3 blades, hub 0.19 R, chord
/// 0.060/0.656 R, untwisted, 30 stations, NACA 0012 table + 0.014 c_d.
pub fn ccblade_rotor() -> RotorModel<f64, TabulatedPolar<f64>, PrandtlTipLoss> {
    let polar = TabulatedPolar::parse(data::NACA0012)
        .expect("the shipped NACA 0012 table parses")
        .with_added_drag(0.014);
    let geometry = RotorGeometry::new(RotorSpec {
        blades: 3,
        root_cutout: 0.19,
        tip_radius: 1.0,
        chord: Chord::Constant(0.060 / 0.656),
        twist: Twist::Linear(0.0),
        stations: 30,
    })
    .expect("valid geometry");
    RotorModel::new(geometry, polar, PrandtlTipLoss)
}

/// A CCBlade comparison row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PeerRow {
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// CCBlade C_T.
    pub ct_peer: f64,
    /// Our C_T.
    pub ct: f64,
    /// CCBlade C_Q.
    pub cq_peer: f64,
    /// Our C_Q.
    pub cq: f64,
}

/// Our isolated rotor at CCBlade's pitches.
pub fn ccblade_crosscheck() -> Result<Vec<PeerRow>, SolveError> {
    let rotor = ccblade_rotor();
    let s = SolverSettings::default();
    data::CCBLADE
        .lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() == 3).then_some(v)
        })
        .map(|v| {
            let sol = rotor.solve_isolated(v[0], 0.0, &s)?;
            Ok(PeerRow {
                pitch_deg: v[0].to_degrees(),
                ct_peer: v[1],
                ct: sol.performance.ct,
                cq_peer: v[2],
                cq: sol.performance.cp,
            })
        })
        .collect()
}
