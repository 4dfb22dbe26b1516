//! Inputs the fuzzers found, kept as regression tests. Each was a
//! crash before its fix; each must now give an error or finite numbers.

use coax_bemt::inflow::{PaperCoupling, UpperPrefactor};
use coax_bemt::models::{Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};
use coax_bemt::wake::Landgrebe;
use coax_bemt::{CoaxialRotor, SolveError, SolverSettings};

/// fuzz/solver, crash-d8a617…: a subnormal C_T,req (2.5e-322) trimmed "Ok"
/// with κ_int = 0/0. Fixed by the C_T,req floor of 1e-6, `None` for loss
/// factors with a degenerate reference, and a last all-finite guard.
#[test]
fn subnormal_thrust_and_extreme_polar() {
    let g = RotorGeometry::new(RotorSpec {
        blades: 3,
        root_cutout: 0.191,
        tip_radius: 1.0,
        chord: Chord::Constant(4.124040892281533e-306),
        twist: Twist::Linear(1.2370746172519172e-20),
        stations: 78,
    })
    .unwrap();
    let polar = LinearPolar::new(
        6.325142884322195e74,
        [-2.3534373745571342e-185, 2.0674044e-317, 4.2769798324712063e86],
    )
    .unwrap();
    let coupling = PaperCoupling {
        lower_on_upper: 1.7612850261246126e-307,
        upper_on_lower: 0.0,
        upper_prefactor: UpperPrefactor::Kt2,
    };
    let r = RotorModel::new(g, polar, PrandtlTipLoss);
    let pair = CoaxialRotor::new(
        r.clone(),
        r,
        Landgrebe::default(),
        coupling,
        9.66951042027055e-310,
    )
    .unwrap();
    let s = SolverSettings::default();
    let e = pair
        .trim(2.47e-322, 8.289044e-317, 3.77715250792e-312, &s)
        .unwrap_err();
    assert!(matches!(e, SolveError::Input(ref i) if i.field == "ct"), "{e}");
    if let Ok(t) = pair.trim(1e-6, 8.289044e-317, 3.77715250792e-312, &s) {
        assert!(t.solution.is_finite());
        assert!(t.losses.kappa_int.is_none_or(f64::is_finite));
    }
}
