//! How far the coupled models are from continuous in separation, lower tip
//! radius and grid: the numbers behind `tests/it/continuity.rs`, as a table.
//!
//! ```sh
//! cargo run --release --example continuity_baseline              # the default edge
//! cargo run --release --example continuity_baseline -- midpoint  # wake_edge = "midpoint"
//! cargo run --release --example continuity_baseline -- area      # wake_edge = "area"
//! cargo run --release --example continuity_baseline -- default vortex  # one model
//! ```
//!
//! Per coupling model: over the Z/d sweep (log-spaced 0.01..1, the tests'
//! point count) at C_T 0.0099 and 0.005, the isolated jumps (the tests'
//! criterion) in total C_P and θ_l and the largest of each; over the lower
//! tip radius sweep 0.90..1.02 at Z/d 0.1, the same in C_P; 50 against 400
//! stations over a handful of Z/d; and the exact sensitivities against the
//! wide central differences (the ratios, which the tests want within
//! 0.95..1.05); and how far the slopes along the lower tip radius swing
//! over a station's period, at 50, 100 and 200 stations.

#[path = "../tests/it/common/continuity.rs"]
mod continuity;

use continuity::*;

/// The largest |relative step| among `jumps` (0 if none), in per cent.
fn worst_percent(jumps: &[Jump]) -> f64 {
    100.0 * jumps.iter().map(|j| j.relative.abs()).fold(0.0, f64::max)
}

/// The largest |step| among `jumps` (0 if none).
fn worst(jumps: &[Jump]) -> f64 {
    jumps.iter().map(|j| j.step.abs()).fold(0.0, f64::max)
}

fn main() {
    let edge = match std::env::args().nth(1).as_deref() {
        None | Some("default") => Edge::Default,
        Some("area") => Edge::Area,
        Some("midpoint") => Edge::Midpoint,
        Some(other) => {
            eprintln!("unknown edge {other:?}: give default, area or midpoint");
            std::process::exit(2);
        }
    };
    // A second argument names the one model to measure (all by default).
    let only = std::env::args().nth(2);
    let models: Vec<&str> = MODELS
        .into_iter()
        .filter(|m| only.as_deref().is_none_or(|o| o == *m))
        .collect();
    println!(
        "edge {edge:?} (wake_edge key {}), ramasamy, 50 stations",
        if WAKE_EDGE_KEY { "exists" } else { "not yet" }
    );
    z_sweep_table(&models, edge);
    tip_sweep_table(&models, edge);
    grid_table(&models, edge);
    sensitivity_table(&models, edge);
    swing_table(&models, edge);
}

/// (a) The Z/d sweep's isolated jumps and largest steps.
fn z_sweep_table(models: &[&'static str], edge: Edge) {
    let zs = log_space(0.01, 1.0, Z_POINTS);
    println!(
        "\n(a) Z/d sweep, {Z_POINTS} points log-spaced 0.01..1: isolated jumps (count, largest) \
         and the largest step of any kind"
    );
    println!(
        "{:<12} {:>7} {:>6} {:>9} {:>9} {:>6} {:>9} {:>9} {:>7}",
        "model", "C_T", "C_P n", "C_P %", "step %", "θ_l n", "θ_l °", "step °", "failed"
    );
    for &model in models {
        let case = Variant::new(model, edge).case();
        for ct in [CT, CT_LIGHT] {
            let o = z_sweep(&case, ct, &zs);
            let (cp, th) = (o.cp(), o.theta_lower_deg());
            let (jc, jt) = (isolated_jumps(&cp, CP_FLOOR), isolated_jumps(&th, THETA_FLOOR));
            println!(
                "{:<12} {:>7} {:>6} {:>9.4} {:>9.4} {:>6} {:>9.4} {:>9.4} {:>7}{}",
                model,
                ct,
                jc.len(),
                worst_percent(&jc),
                100.0 * largest_relative_step(&cp),
                jt.len(),
                worst(&jt),
                largest_step(&th),
                o.failures.len(),
                failed_at(&o)
            );
        }
    }
}

/// (b) The lower tip radius sweep's isolated jumps and largest steps.
fn tip_sweep_table(models: &[&'static str], edge: Edge) {
    let tips = lin_space(0.90, 1.02, TIP_POINTS);
    println!("\n(b) lower tip radius sweep, {TIP_POINTS} points 0.90..1.02 at Z/d 0.1, C_T {CT}");
    println!(
        "{:<12} {:>6} {:>9} {:>9} {:>7}",
        "model", "C_P n", "C_P %", "step %", "failed"
    );
    for &model in models {
        let o = tip_sweep(Variant::new(model, edge), CT, 0.1, &tips);
        let cp = o.cp();
        let j = isolated_jumps(&cp, CP_FLOOR);
        println!(
            "{:<12} {:>6} {:>9.4} {:>9.4} {:>7}{}",
            model,
            j.len(),
            worst_percent(&j),
            100.0 * largest_relative_step(&cp),
            o.failures.len(),
            failed_at(&o)
        );
    }
}

/// (c) 50 against 400 stations.
fn grid_table(models: &[&'static str], edge: Edge) {
    println!("\n(c) 50 against 400 stations at C_T {CT}, Z/d {GRID_Z:?}: the largest differences");
    println!("{:<12} {:>10} {:>10}", "model", "C_P %", "θ_l °");
    for &model in models {
        let coarse = z_sweep(&Variant::new(model, edge).case(), CT, &GRID_Z);
        let fine = z_sweep(&Variant::new(model, edge).stations(400).case(), CT, &GRID_Z);
        if !coarse.failures.is_empty() || !fine.failures.is_empty() {
            println!(
                "{model:<12} not trimmed at {}{}",
                failed_at(&coarse),
                failed_at(&fine)
            );
            continue;
        }
        let (mut dcp, mut dth) = (0.0f64, 0.0f64);
        for (c, f) in coarse.points.iter().zip(&fine.points) {
            dcp = dcp.max(100.0 * (c.cp - f.cp).abs() / f.cp);
            dth = dth.max((c.theta_lower_deg - f.theta_lower_deg).abs());
        }
        println!("{model:<12} {dcp:>10.4} {dth:>10.4}");
    }
}

/// (d) The exact sensitivities against the wide central differences.
fn sensitivity_table(models: &[&'static str], edge: Edge) {
    println!(
        "\n(d) exact sensitivity / central difference (Z/d ± {Z_HALF_STEP}, lower tip ± {TIP_HALF_STEP}), \
         {SENSITIVITY_POINTS} points of seed {SENSITIVITY_SEED:#x}"
    );
    println!(
        "{:<12} {:>7} {:>6} {:>6} {:<17} {:<16} {:>11} {:>11} {:>8}",
        "model", "C_T", "Z/d", "tip", "parameter", "output", "exact", "secant", "ratio"
    );
    for &model in models {
        for at in sensitivity_points(SENSITIVITY_SEED, SENSITIVITY_POINTS) {
            let checks = match sensitivity_at(model, edge, at) {
                Ok(c) => c,
                Err(e) => {
                    println!("{model:<12} {e}");
                    continue;
                }
            };
            for c in &checks {
                println!(
                    "{:<12} {:>7.5} {:>6.4} {:>6.4} {:<17} {:<16} {:>11.4e} {:>11.4e} {:>8.4}{}",
                    model,
                    c.ct,
                    c.z_over_d,
                    c.variant.lower_tip.unwrap_or(1.0),
                    c.parameter,
                    c.output,
                    c.exact,
                    c.secant,
                    c.ratio(),
                    if c.non_differentiable.is_empty() {
                        ""
                    } else {
                        "  (non-differentiable)"
                    }
                );
            }
        }
    }
}

/// Where a sweep did not trim (empty if it trimmed everywhere).
fn failed_at(s: &Swept) -> String {
    if s.failures.is_empty() {
        String::new()
    } else {
        let at: Vec<String> = s.failures.iter().map(|f| format!("{:.4}", f.0)).collect();
        format!("  (not trimmed at {})", at.join(", "))
    }
}

/// (e) The slopes of C_P and θ_l along the lower tip radius (secants of
/// neighbouring points of a fine sweep over ten station widths at 200
/// stations): the largest deviation from a cubic least-squares fit of the
/// slopes over the sweep, in per cent of their mean, at each station count.
/// The fit takes the trend; what is left is the swing with the stations'
/// period, which shrinks as the stations are refined where the model's
/// derivatives converge.
fn swing_table(models: &[&'static str], edge: Edge) {
    const SWING_POINTS: usize = 81;
    let (ct, z_over_d) = (0.01096, 0.1643);
    let tips = lin_space(0.92, 0.96, SWING_POINTS);
    println!(
        "\n(e) slopes along the lower tip radius, {SWING_POINTS} points 0.92..0.96 at C_T {ct}, \
         Z/d {z_over_d}: largest deviation from a cubic fit, % of the mean slope"
    );
    println!(
        "{:<12} {:>8} {:>10} {:>10}",
        "model", "stations", "dC_P/dr", "dθ_l/dr"
    );
    for &model in models {
        for stations in [50, 100, 200] {
            let o = tip_sweep(Variant::new(model, edge).stations(stations), ct, z_over_d, &tips);
            if !o.failures.is_empty() {
                println!("{model:<12} {stations:>8} {}", failed_at(&o));
                continue;
            }
            let (cp, th) = (
                slope_swing(&o.x, &o.cp()),
                slope_swing(&o.x, &o.theta_lower_deg()),
            );
            println!("{model:<12} {stations:>8} {cp:>10.2} {th:>10.2}");
        }
    }
}
