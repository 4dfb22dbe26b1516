//! The criterion benches' workloads, for instruction counts under callgrind
//! (docs/PERFORMANCE.md): `workloads NAME COUNT` runs bench NAME's body
//! COUNT times. Counting COUNT and 0 runs and subtracting removes the
//! process's start-up and the case set-up.

use coax_bemt::models::{Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};
use coax_bemt::solve::CoaxialMethod;
use coax_bemt::{SolverSettings, cases};
use std::hint::black_box;

fn hover_rotor() -> RotorModel<f64, LinearPolar<f64>, PrandtlTipLoss> {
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
        PrandtlTipLoss,
    )
}

fn separations(n: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (name, count) = match (args.get(1), args.get(2).and_then(|c| c.parse::<usize>().ok())) {
        (Some(n), Some(c)) => (n.as_str(), c),
        _ => {
            eprintln!("usage: workloads NAME COUNT");
            std::process::exit(2);
        }
    };
    let default = SolverSettings::default();
    let newton = SolverSettings {
        method: CoaxialMethod::Newton,
        ..SolverSettings::default()
    };
    let mut sink = 0.0;
    match name {
        "single_hover_40" => {
            let rotor = hover_rotor();
            let theta = 8f64.to_radians();
            for _ in 0..count {
                sink += rotor
                    .solve_isolated(black_box(theta), 0.0, &default)
                    .unwrap()
                    .performance
                    .ct;
            }
        }
        "coax_trim_ramasamy_50" | "coax_trim_ramasamy_50_newton" | "coax_trim_ramasamy_400" => {
            let n = if name.ends_with("400") { 400 } else { 50 };
            let pair = cases::ramasamy::<f64>(n).unwrap();
            let s = if name.ends_with("newton") {
                &newton
            } else {
                &default
            };
            for _ in 0..count {
                sink += pair
                    .trim(black_box(0.014), 0.25, 0.0, s)
                    .unwrap()
                    .solution
                    .upper
                    .ct;
            }
        }
        "coax_sweep_ramasamy_50x50" | "coax_sweep_ramasamy_50x50_newton" => {
            let pair = cases::ramasamy::<f64>(50).unwrap();
            let s = if name.ends_with("newton") {
                &newton
            } else {
                &default
            };
            let z = separations(50, 0.02, 1.0);
            for _ in 0..count {
                sink += pair.sweep(black_box(0.014), 0.0, &z, s).unwrap().points.len() as f64;
            }
        }
        _ => {
            eprintln!("unknown workload {name}");
            std::process::exit(2);
        }
    }
    println!("{sink}");
}
