//! The criterion benches' workloads, for instruction counts under callgrind
//! (docs/PERFORMANCE.md): `workloads NAME COUNT` runs bench NAME's body
//! COUNT times. Counting COUNT and 0 runs and subtracting removes the
//! process's start-up and the case set-up.

mod common;
use common::{HoverFloor, cold_trim, hover_rotor, ramasamy_with, separations, speed_trim_pitch};

use coax_bemt::inflow::{BiotSavartCoupling, VortexCoupling, WakeEdge, solve_linear_lift};
use coax_bemt::models::CoaxialRotor;
use coax_bemt::models::PrandtlTipLoss;
use coax_bemt::solve::CoaxialMethod;
use coax_bemt::traits::TipLoss;
use coax_bemt::traits::kernels::LANES;
use coax_bemt::traits::{CoaxialCoupling, Polar, WakeContraction};
use coax_bemt::{SolverSettings, cases};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (name, count) = match (args.get(1), args.get(2).and_then(|c| c.parse::<usize>().ok())) {
        (Some(n), Some(c)) => (n.as_str(), c),
        _ => {
            eprintln!("usage: workloads NAME COUNT");
            std::process::exit(2);
        }
    };
    let sink = hover_workloads(name, count)
        .or_else(|| trim_workloads(name, count))
        .or_else(|| sweep_workloads(name, count))
        .or_else(|| case_workloads(name, count));
    match sink {
        Some(sink) => println!("{sink}"),
        None => {
            eprintln!("unknown workload {name}");
            std::process::exit(2);
        }
    }
}

/// The isolated hover and its floor, or `None` for a name it does not know.
fn hover_workloads(name: &str, count: usize) -> Option<f64> {
    let default = SolverSettings::<f64>::default();
    let mut sink = 0.0;
    match name {
        "single_hover_40" => {
            let rotor = hover_rotor(PrandtlTipLoss);
            let theta = 8f64.to_radians();
            for _ in 0..count {
                sink += rotor
                    .solve_isolated(black_box(theta), 0.0, &default)
                    .unwrap()
                    .performance
                    .ct;
            }
        }
        "single_hover_40_floor/tip_loss" => {
            // The floor bench `tip_loss_N_evaluations`: the solve's tip-loss
            // inputs as independent batches.
            let floor = HoverFloor::recorded();
            for _ in 0..count {
                for (lanes, active) in black_box(&floor.batches) {
                    let mut out = [0.0; LANES];
                    PrandtlTipLoss.factor_lanes(lanes, active, &mut out);
                    sink += out.iter().sum::<f64>();
                }
            }
        }
        "single_hover_40_floor/roots" => {
            // The floor bench `roots_N`: the closed-form station roots.
            let floor = HoverFloor::recorded();
            for _ in 0..count {
                for (setup, f) in black_box(&floor.roots) {
                    sink += solve_linear_lift(setup, &floor.coefficients, 5.73, 0.0, *f).0;
                }
            }
        }
        _ => return None,
    }
    Some(sink)
}

/// The coaxial trims (and the nested and tight sweeps), or `None` for a name it does not know.
fn trim_workloads(name: &str, count: usize) -> Option<f64> {
    let default = SolverSettings::default();
    let newton = SolverSettings {
        method: CoaxialMethod::Newton,
        ..SolverSettings::default()
    };
    let mut sink = 0.0;
    match name {
        "coax_trim_ramasamy_50" | "coax_trim_ramasamy_50_newton" | "coax_trim_ramasamy_400" => {
            let n = if name.ends_with("400") { 400 } else { 50 };
            let pair = cases::ramasamy::<f64>(n).unwrap();
            let s = if name.ends_with("newton") {
                &newton
            } else {
                &default
            };
            sink += cold_trims(&pair, count, s);
        }
        "coax_trim_ramasamy_50_nested" | "coax_sweep_ramasamy_50x50_nested" => {
            // The paper's nested solve alone (no Newton).
            let nested = SolverSettings {
                method: CoaxialMethod::Nested,
                ..SolverSettings::default()
            };
            sink += trims_or_sweeps(name, count, &nested);
        }
        "coax_trim_ramasamy_50_tight" | "coax_sweep_ramasamy_50x50_tight" => {
            // Newton to ‖R‖₂ < 1e-13 instead of the default 1e-11.
            let mut tight = SolverSettings::default();
            tight.newton.tolerance = 1e-13;
            sink += trims_or_sweeps(name, count, &tight);
        }
        "coax_trim_ramasamy_50_midpoint" => {
            let pair = cases::ramasamy::<f64>(50)
                .unwrap()
                .with_wake_edge(WakeEdge::Midpoint);
            sink += cold_trims(&pair, count, &default);
        }
        "coax_trim_ramasamy_50_vortex" | "coax_trim_ramasamy_50_vortex_midpoint" => {
            let edge = if name.ends_with("midpoint") {
                WakeEdge::Midpoint
            } else {
                WakeEdge::Area
            };
            sink += cold_trims(
                &ramasamy_with(VortexCoupling).with_wake_edge(edge),
                count,
                &default,
            );
        }
        "coax_trim_ramasamy_50_biot_savart" => {
            sink += cold_trims(&ramasamy_with(BiotSavartCoupling), count, &default);
        }
        "coax_trim_ramasamy_50_held_references" => {
            // The trim with reference rotors the caller holds
            // (`trim_with_references`), made once outside the loop.
            let pair = cases::ramasamy::<f64>(50).unwrap();
            let references = pair.trim_references(0.014, 0.0, &default).unwrap();
            for _ in 0..count {
                sink += pair
                    .trim_with_references(black_box(&references), 0.25, &default)
                    .unwrap()
                    .solution
                    .upper
                    .ct;
            }
        }
        "coax_speed_trim_ramasamy_50" => {
            sink += speed_trims(&cases::ramasamy::<f64>(50).unwrap(), count, &default);
        }
        "coax_speed_trim_ramasamy_50_vortex" => {
            sink += speed_trims(&ramasamy_with(VortexCoupling), count, &default);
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
        _ => return None,
    }
    Some(sink)
}

/// The default and `vortex` sweeps, or `None` for a name it does not know.
fn sweep_workloads(name: &str, count: usize) -> Option<f64> {
    let default = SolverSettings::default();
    let mut sink = 0.0;
    match name {
        "coax_sweep_ramasamy_50x50_vortex" => {
            let pair = ramasamy_with(VortexCoupling);
            let z = separations(50, 0.02, 1.0);
            for _ in 0..count {
                sink += pair
                    .sweep(black_box(0.014), 0.0, &z, &default)
                    .unwrap()
                    .points
                    .len() as f64;
            }
        }
        _ => return None,
    }
    Some(sink)
}

/// The case-level trims, sensitivities and batches, or `None` for a name it does not know.
fn case_workloads(name: &str, count: usize) -> Option<f64> {
    let mut sink = 0.0;
    match name {
        "trim_sensitivities_ramasamy_50" | "case_trim_ramasamy_50" => {
            use coax_bemt::sensitivity::{Parameter, of_trim};
            let case = coax_bemt::case::builtin("ramasamy").unwrap().build().unwrap();
            let params = Parameter::applicable(&case);
            let trim = case.point(0.014, 0.25).unwrap();
            for _ in 0..count {
                sink += if name.starts_with("trim_sens") {
                    of_trim(&case, black_box(&trim), &params).unwrap().rows.len() as f64
                } else {
                    case.point(black_box(0.014), 0.25).unwrap().solution.upper.ct
                };
            }
        }
        "trim_batch_ramasamy_50" | "case_sweep_ramasamy_50" => {
            use coax_bemt::sensitivity::batch::{OperatingPoint, trim_batch};
            let mut case = coax_bemt::case::builtin("ramasamy").unwrap().build().unwrap();
            let z = separations(50, 0.02, 1.0);
            let points: Vec<OperatingPoint> = z
                .iter()
                .map(|&z| OperatingPoint {
                    ct_required: 0.014,
                    z_over_d: z,
                    climb_ratio: 0.0,
                })
                .collect();
            case.z_over_d = z;
            for _ in 0..count {
                sink += if name.starts_with("trim_batch") {
                    trim_batch(&case, black_box(&points), &[], 1).len() as f64
                } else {
                    case.sweep(black_box(0.014), |_, _| {}).unwrap().points.len() as f64
                };
            }
        }
        _ => return None,
    }
    Some(sink)
}

/// `count` cold trims (a `coax_trim…` `name`) or 50-point sweeps (a
/// `coax_sweep…` one) of the built-in Ramasamy pair by `settings`.
fn trims_or_sweeps(name: &str, count: usize, settings: &SolverSettings<f64>) -> f64 {
    let pair = cases::ramasamy::<f64>(50).unwrap();
    if !name.starts_with("coax_sweep") {
        return cold_trims(&pair, count, settings);
    }
    let z = separations(50, 0.02, 1.0);
    (0..count)
        .map(|_| {
            pair.sweep(black_box(0.014), 0.0, &z, settings)
                .unwrap()
                .points
                .len() as f64
        })
        .sum()
}

/// `count` cold trims of `pair` at C_T 0.014, Z/d 0.25 (the sum of C_Tu).
fn cold_trims<P: Polar<f64> + Clone, W: WakeContraction<f64>, C: CoaxialCoupling<f64>>(
    pair: &CoaxialRotor<f64, P, PrandtlTipLoss, W, C>,
    count: usize,
    settings: &SolverSettings<f64>,
) -> f64 {
    (0..count).map(|_| cold_trim(pair, settings)).sum()
}

/// `count` speed trims of `pair` at one fixed pitch (`speed_trim_pitch`)
/// to the thrust and separation of [`cold_trims`] (the sum of C_Tu).
fn speed_trims<P: Polar<f64> + Clone, W: WakeContraction<f64> + Clone, C: CoaxialCoupling<f64> + Clone>(
    pair: &CoaxialRotor<f64, P, PrandtlTipLoss, W, C>,
    count: usize,
    settings: &SolverSettings<f64>,
) -> f64 {
    let pitch = speed_trim_pitch(pair);
    (0..count)
        .map(|_| {
            let (_, trim) = pair
                .trim_speeds(pitch, black_box(0.014), (0.25, 0.0), false, settings)
                .unwrap();
            trim.solution.upper.ct
        })
        .sum()
}
