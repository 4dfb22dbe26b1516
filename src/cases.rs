//! Built-in cases.

use crate::error::InputError;
use crate::inflow::PaperCoupling;
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist,
};
use crate::traits::Real;
use crate::wake::Landgrebe;

/// The paper's reference pair: Landgrebe wake, the paper's coupling, linear
/// polar, Prandtl tip loss.
pub type PaperCoaxial<T> = CoaxialRotor<T, LinearPolar<T>, PrandtlTipLoss, Landgrebe<T>, PaperCoupling<T>>;

/// Ramasamy's rotor as the paper gives it: 3 blades, R = 2.17 ft, chord
/// 2.29 in (c/R = 2.29 / 26.04), root cutout 19.1 %, untwisted NACA 0012.
pub fn ramasamy_geometry<T: Real>(stations: usize) -> RotorSpec<T> {
    RotorSpec {
        blades: 3,
        root_cutout: T::constant(0.191),
        tip_radius: T::one(),
        chord: Chord::Constant(T::constant(2.29 / (2.17 * 12.0))),
        twist: Twist::Linear(T::zero()),
        stations,
    }
}

/// The built-in polar until calibrated polars exist: a = 5.73,
/// c_d = 0.0087 − 0.0216 α + 0.400 α².
pub fn ramasamy_polar<T: Real>() -> LinearPolar<T> {
    LinearPolar {
        lift_slope: T::constant(5.73),
        drag: [T::constant(0.0087), T::constant(-0.0216), T::constant(0.400)],
    }
}

/// The paper's coaxial Ramasamy case: both rotors alike, A = 0.5, B = 0.12,
/// K_t = 0.78, P_u = K_t², Landgrebe wake, `stations` per rotor (≥ 2).
pub fn ramasamy<T: Real>(stations: usize) -> Result<PaperCoaxial<T>, InputError> {
    let geometry = RotorGeometry::new(ramasamy_geometry(stations))?;
    let rotor = RotorModel::new(geometry, ramasamy_polar(), PrandtlTipLoss);
    CoaxialRotor::new(
        rotor.clone(),
        rotor,
        Landgrebe::default(),
        PaperCoupling::default(),
        T::constant(0.78),
    )
}
