//! Criterion benches of issue 6. Run with `cargo bench --bench bemt`.

use coax_bemt::models::{
    Chord, CoaxialMethod, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist,
};
use coax_bemt::{SolverSettings, cases};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn single_hover_40(c: &mut Criterion) {
    let rotor = RotorModel::new(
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
    );
    let s = SolverSettings::default();
    let theta = 8f64.to_radians();
    c.bench_function("single_hover_40", |b| {
        b.iter(|| {
            rotor
                .solve_isolated(black_box(theta), 0.0, &s)
                .unwrap()
                .performance
                .ct
        })
    });
}

fn coax_trim_ramasamy_50(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    c.bench_function("coax_trim_ramasamy_50", |b| {
        b.iter(|| {
            pair.trim(black_box(0.014), 0.25, 0.0, &s)
                .unwrap()
                .solution
                .upper
                .ct
        })
    });
}

/// The same trim by the monolithic Newton solve (issue 5's comparison),
/// and the Newton sweep.
fn coax_newton(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings {
        method: CoaxialMethod::Newton,
        ..SolverSettings::default()
    };
    c.bench_function("coax_trim_ramasamy_50_newton", |b| {
        b.iter(|| {
            pair.trim(black_box(0.014), 0.25, 0.0, &s)
                .unwrap()
                .solution
                .upper
                .ct
        })
    });
    let z = separations(50, 0.02, 1.0);
    c.bench_function("coax_sweep_ramasamy_50x50_newton", |b| {
        b.iter(|| pair.sweep(black_box(0.014), 0.0, &z, &s).unwrap().points.len())
    });
}

fn separations(n: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

fn coax_sweep_ramasamy_50x50(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    let z = separations(50, 0.02, 1.0);
    c.bench_function("coax_sweep_ramasamy_50x50", |b| {
        b.iter(|| pair.sweep(black_box(0.014), 0.0, &z, &s).unwrap().points.len())
    });
}

fn coax_sweep_parallel(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    let z = separations(50, 0.02, 1.0);
    let cts = separations(13, 0.004, 0.016);
    let threads = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let mut g = c.benchmark_group("coax_sweep_parallel");
    g.sample_size(10);
    for t in [1, threads] {
        g.bench_with_input(
            BenchmarkId::from_parameter(format!("{t}_threads")),
            &t,
            |b, &t| b.iter(|| pair.sweeps(black_box(&cts), 0.0, &z, &s, t).unwrap().len()),
        );
    }
    g.finish();
}

fn scaling_stations(c: &mut Criterion) {
    let s = SolverSettings::default();
    let mut g = c.benchmark_group("scaling_stations");
    for n in [25, 50, 100, 200, 400] {
        let pair = cases::ramasamy::<f64>(n).unwrap();
        g.bench_with_input(BenchmarkId::new("coax_trim_ramasamy", n), &n, |b, _| {
            b.iter(|| {
                pair.trim(black_box(0.014), 0.25, 0.0, &s)
                    .unwrap()
                    .solution
                    .upper
                    .ct
            })
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    single_hover_40,
    coax_trim_ramasamy_50,
    coax_sweep_ramasamy_50x50,
    coax_sweep_parallel,
    scaling_stations,
    coax_newton
);
criterion_main!(benches);
