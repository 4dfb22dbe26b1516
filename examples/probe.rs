use coax_bemt::models::*;
use coax_bemt::{CoaxialRotor, SolverSettings, inflow::PaperCoupling, wake::Landgrebe};
fn main() {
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
    let c = PaperCoupling {
        lower_on_upper: 1.7612850261246126e-307,
        upper_on_lower: 0.0,
        upper_prefactor: coax_bemt::inflow::UpperPrefactor::Kt2,
    };
    let r = RotorModel::new(g, polar, PrandtlTipLoss);
    let pair = CoaxialRotor::new(r.clone(), r, Landgrebe::default(), c, 9.66951042027055e-310).unwrap();
    let s = SolverSettings::default();
    let out = pair.solve_at_collectives(
        [2.47e-322, 8.691694759794e-311],
        8.289044e-317,
        3.77715250792e-312,
        &s,
    );
    match out {
        Ok(s) => println!(
            "ct {} {} cp {} {} ku {}",
            s.upper.ct, s.lower.ct, s.upper.cp, s.lower.cp, s.ku
        ),
        Err(e) => println!("{e}"),
    }
}
