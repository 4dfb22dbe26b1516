//! The criterion benches (docs/PERFORMANCE.md). Run with `cargo bench --bench bemt`.

mod common;
use common::{HoverFloor, cold_trim, hover_rotor, ramasamy_with, separations, speed_trim_pitch};

use coax_bemt::inflow::{BiotSavartCoupling, VortexCoupling, WakeEdge, solve_linear_lift};
use coax_bemt::models::PrandtlTipLoss;
use coax_bemt::solve::CoaxialMethod;
use coax_bemt::traits::TipLoss;
use coax_bemt::traits::kernels::LANES;
use coax_bemt::{SolverSettings, cases};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn single_hover_40(c: &mut Criterion) {
    let rotor = hover_rotor(PrandtlTipLoss);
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

/// The floor under `single_hover_40` ([`common::HoverFloor`]): the tip-loss
/// evaluations that solve makes, replayed as independent batches of `LANES`
/// (and one by one) so that nothing waits on anything; libm's exp and acos
/// of the same inputs alone; and the closed-form station roots at the same
/// tip-loss factors. What the solve costs beyond these is the iteration and
/// the outputs.
fn single_hover_40_floor(c: &mut Criterion) {
    let HoverFloor {
        inputs,
        batches,
        exponents,
        roots,
        coefficients,
    } = HoverFloor::recorded();
    let mut g = c.benchmark_group("single_hover_40_floor");
    g.bench_function(format!("tip_loss_{}_evaluations", inputs.len()), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for (lanes, active) in black_box(&batches) {
                let mut out = [0.0; LANES];
                PrandtlTipLoss.factor_lanes(lanes, active, &mut out);
                sum += out.iter().sum::<f64>();
            }
            sum
        })
    });
    g.bench_function(format!("tip_loss_{}_one_by_one", inputs.len()), |b| {
        b.iter(|| {
            black_box(&inputs)
                .iter()
                .map(|i| PrandtlTipLoss.factor(i))
                .sum::<f64>()
        })
    });
    g.bench_function(format!("exp_acos_{}", exponents.len()), |b| {
        b.iter(|| {
            black_box(&exponents)
                .iter()
                .map(|f| (-f).exp().acos())
                .sum::<f64>()
        })
    });
    g.bench_function(format!("roots_{}", roots.len()), |b| {
        b.iter(|| {
            black_box(&roots)
                .iter()
                .map(|(setup, f)| solve_linear_lift(setup, &coefficients, 5.73, 0.0, *f).0)
                .sum::<f64>()
        })
    });
    g.finish();
}

fn coax_trim_ramasamy_50(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    c.bench_function("coax_trim_ramasamy_50", |b| b.iter(|| cold_trim(&pair, &s)));
}

/// The same cold trim with the `vortex` and `biot-savart` couplings and
/// with the station-midpoint wake edge, in one criterion run with the
/// default's.
fn coax_trim_ramasamy_50_couplings(c: &mut Criterion) {
    let s = SolverSettings::default();
    let mut g = c.benchmark_group("coax_trim_ramasamy_50_by");
    let vortex = ramasamy_with(VortexCoupling);
    g.bench_function("vortex", |b| b.iter(|| cold_trim(&vortex, &s)));
    let biot_savart = ramasamy_with(BiotSavartCoupling);
    g.bench_function("biot_savart", |b| b.iter(|| cold_trim(&biot_savart, &s)));
    let midpoint = cases::ramasamy::<f64>(50)
        .unwrap()
        .with_wake_edge(WakeEdge::Midpoint);
    g.bench_function("midpoint_edge", |b| b.iter(|| cold_trim(&midpoint, &s)));
    g.finish();
}

/// The same pair at one fixed pitch (`speed_trim_pitch`) trimmed by the
/// two rotors' speeds to the same thrust with torque balance: the drone's
/// trim beside the collective trim above, in one criterion run.
fn coax_speed_trim_ramasamy_50(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    let pitch = speed_trim_pitch(&pair);
    c.bench_function("coax_speed_trim_ramasamy_50", |b| {
        b.iter(|| {
            pair.trim_speeds(pitch, black_box(0.014), (0.25, 0.0), false, &s)
                .unwrap()
                .1
                .solution
                .upper
                .ct
        })
    });
}

/// The same point trimmed with its reference rotors held by the caller
/// (`trim_references` once, outside the loop): the coaxial solve alone, as
/// at every separation after the first at one thrust. Not a cold trim.
fn coax_trim_ramasamy_50_held_references(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings::default();
    let references = pair.trim_references(0.014, 0.0, &s).unwrap();
    c.bench_function("coax_trim_ramasamy_50_held_references", |b| {
        b.iter(|| {
            pair.trim_with_references(&references, black_box(0.25), &s)
                .unwrap()
                .solution
                .upper
                .ct
        })
    });
}

/// The same trim by the monolithic Newton solve,
/// and the Newton sweep.
fn coax_newton(c: &mut Criterion) {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    let s = SolverSettings {
        method: CoaxialMethod::Newton,
        ..SolverSettings::default()
    };
    c.bench_function("coax_trim_ramasamy_50_newton", |b| {
        b.iter(|| cold_trim(&pair, &s))
    });
    let z = separations(50, 0.02, 1.0);
    c.bench_function("coax_sweep_ramasamy_50x50_newton", |b| {
        b.iter(|| pair.sweep(black_box(0.014), 0.0, &z, &s).unwrap().points.len())
    });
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

/// All sensitivities of one trimmed point of the built-in Ramasamy case
/// (50 stations; every parameter that applies: 19) by the implicit function
/// theorem, against the case's own trim of that point (the same models
/// through the case's run-time choices) in the same run.
fn trim_sensitivities_ramasamy_50(c: &mut Criterion) {
    use coax_bemt::sensitivity::{Parameter, of_trim};
    let case = coax_bemt::case::builtin("ramasamy").unwrap().build().unwrap();
    let params = Parameter::applicable(&case);
    let trim = case.point(0.014, 0.25).unwrap();
    c.bench_function("trim_sensitivities_ramasamy_50", |b| {
        b.iter(|| of_trim(&case, black_box(&trim), &params).unwrap().rows.len())
    });
    c.bench_function("case_trim_ramasamy_50", |b| {
        b.iter(|| case.point(black_box(0.014), 0.25).unwrap().solution.upper.ct)
    });
}

/// The Python batch's core (`sensitivity::batch::trim_batch`, one thread,
/// no sensitivities) over the 50 separations of `coax_sweep_ramasamy_50x50`
/// on the built-in Ramasamy case, against that case's own sweep (the same
/// models through the case's run-time choices) in the same run.
fn trim_batch_ramasamy_50(c: &mut Criterion) {
    use coax_bemt::sensitivity::batch::{OperatingPoint, trim_batch};
    let case = coax_bemt::case::builtin("ramasamy").unwrap().build().unwrap();
    let points: Vec<OperatingPoint> = separations(50, 0.02, 1.0)
        .into_iter()
        .map(|z| OperatingPoint {
            ct_required: 0.014,
            z_over_d: z,
            climb_ratio: 0.0,
        })
        .collect();
    c.bench_function("trim_batch_ramasamy_50", |b| {
        b.iter(|| trim_batch(&case, black_box(&points), &[], 1).len())
    });
    let mut swept = case.clone();
    swept.z_over_d = separations(50, 0.02, 1.0);
    c.bench_function("case_sweep_ramasamy_50", |b| {
        b.iter(|| swept.sweep(black_box(0.014), |_, _| {}).unwrap().points.len())
    });
}

fn scaling_stations(c: &mut Criterion) {
    let s = SolverSettings::default();
    let mut g = c.benchmark_group("scaling_stations");
    for n in [25, 50, 100, 200, 400] {
        let pair = cases::ramasamy::<f64>(n).unwrap();
        g.bench_with_input(BenchmarkId::new("coax_trim_ramasamy", n), &n, |b, _| {
            b.iter(|| cold_trim(&pair, &s))
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    single_hover_40,
    single_hover_40_floor,
    coax_trim_ramasamy_50,
    coax_trim_ramasamy_50_couplings,
    coax_speed_trim_ramasamy_50,
    coax_trim_ramasamy_50_held_references,
    coax_sweep_ramasamy_50x50,
    coax_sweep_parallel,
    scaling_stations,
    coax_newton,
    trim_sensitivities_ramasamy_50,
    trim_batch_ramasamy_50
);
criterion_main!(benches);
