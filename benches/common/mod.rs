//! What the criterion benches and the instruction-count workloads share:
//! the rotor of `single_hover_40` and the separations of the sweeps.

use coax_bemt::models::{Chord, LinearPolar, RotorGeometry, RotorModel, RotorSpec, Twist};
use coax_bemt::traits::TipLoss;

/// The rotor of `single_hover_40`, with tip-loss model `tip`.
pub fn hover_rotor<L: TipLoss<f64>>(tip: L) -> RotorModel<f64, LinearPolar<f64>, L> {
    RotorModel::new(
        RotorGeometry::new(RotorSpec {
            blades: 2,
            root_cutout: 0.1,
            tip_radius: 1.0,
            chord: Chord::Constant(0.08),
            twist: Twist::Linear(0.0),
            stations: 40,
        })
        .unwrap(),
        LinearPolar {
            lift_slope: 5.73,
            drag: [0.011, 0.0, 0.0],
        },
        tip,
    )
}

/// `n` separations evenly from `lo` to `hi`.
pub fn separations(n: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}
