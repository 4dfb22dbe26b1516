//! The solver on arbitrary numbers, NaN, infinities, zeros, huge and tiny
//! values included: construction rejects or accepts; an accepted rotor gives
//! finite results or a typed error; never a panic or a hang. Both the
//! paper's coupling and the vortex-theory one.
#![no_main]

use arbitrary::Arbitrary;
use coax_bemt::case::CouplingChoice;
use coax_bemt::inflow::{PaperCoupling, UpperPrefactor};
use coax_bemt::models::{Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};
use coax_bemt::solve::CoaxialMethod;
use coax_bemt::wake::Landgrebe;
use coax_bemt::{CoaxialRotor, SolverSettings};
use libfuzzer_sys::fuzz_target;

#[derive(Debug, Arbitrary)]
struct Input {
    blades: u8,
    root_cutout: f64,
    tip_radius: f64,
    chord_root: f64,
    chord_tip: f64,
    tapered: bool,
    twist_deg: f64,
    stations: u8,
    lift_slope: f64,
    cd: [f64; 3],
    a: f64,
    b: f64,
    kt: f64,
    literal_kl2: bool,
    /// The vortex-theory coupling instead of the paper's.
    vortex: bool,
    ct: f64,
    z_over_d: f64,
    climb: f64,
    collectives: [f64; 2],
    method: u8,
}

fuzz_target!(|inp: Input| {
    let chord = if inp.tapered {
        Chord::Linear { root: inp.chord_root, tip: inp.chord_tip }
    } else {
        Chord::Constant(inp.chord_root)
    };
    let Ok(geometry) = RotorGeometry::new(RotorSpec {
        blades: inp.blades as usize,
        root_cutout: inp.root_cutout,
        tip_radius: inp.tip_radius,
        chord,
        twist: Twist::Linear(inp.twist_deg),
        stations: inp.stations as usize,
    }) else {
        return;
    };
    let Ok(polar) = LinearPolar::new(inp.lift_slope, inp.cd) else { return };
    let coupling = PaperCoupling {
        lower_on_upper: inp.a,
        upper_on_lower: inp.b,
        upper_prefactor: if inp.literal_kl2 { UpperPrefactor::Kl2 } else { UpperPrefactor::Kt2 },
    };
    if coupling.validate().is_err() {
        return;
    }
    let coupling = if inp.vortex { CouplingChoice::Vortex } else { CouplingChoice::Paper(coupling) };
    let rotor = RotorModel::new(geometry, polar, PrandtlTipLoss);
    let Ok(pair) = CoaxialRotor::new(rotor.clone(), rotor, Landgrebe::default(), coupling, inp.kt) else { return };
    let mut settings = SolverSettings::default();
    settings.coupling.max_sweeps = 60;
    settings.trim.max_iterations = 6;
    settings.trim.max_evaluations = 40;
    settings.newton.max_iterations = 10;
    settings.method = match inp.method % 4 {
        0 => CoaxialMethod::NestedThenNewton,
        1 => CoaxialMethod::Newton,
        2 => CoaxialMethod::NewtonThenNested,
        _ => CoaxialMethod::Nested,
    };
    if let Ok(s) = pair.solve_at_collectives(inp.collectives, inp.z_over_d, inp.climb, &settings) {
        assert!(s.upper.ct.is_finite() && s.lower.ct.is_finite() && s.upper.cp.is_finite());
        assert!(s.upper_sections.inflow.iter().all(|x| x.is_finite()));
    }
    if let Ok(t) = pair.trim(inp.ct, inp.z_over_d, inp.climb, &settings) {
        assert!(t.solution.is_finite());
        assert!(t.losses.kappa_int.is_none_or(f64::is_finite) && t.losses.kappa_sep.is_none_or(f64::is_finite));
    }
    if let Ok(i) = pair.upper.trim_isolated(inp.ct, inp.climb, &settings) {
        assert!(i.performance.cp.is_finite());
    }
});
