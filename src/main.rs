//! `coax-bemt`: runs the built-in Ramasamy case of the paper, trimmed at
//! C_T = 0.014 over Z/d from 0.02 to 1.5, and prints the sweep table.

use coax_bemt::models::{CoaxialTrim, Sweep};
use coax_bemt::{SolverSettings, cases};
use std::process::ExitCode;

fn opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "  -   ".into())
}

fn row(p: &CoaxialTrim<f64>) -> String {
    let s = &p.solution;
    let l = &p.losses;
    format!(
        "{:>6.3} {:>6.4} {:>6} {:>7.3} {:>7.3} {:>6} {:>6} {:>6} {:>6} {:>6.3} {:>6.3} {:>6} {:>6}",
        s.z_over_d,
        s.ku,
        opt(s.thrust_ratio),
        s.upper.collective_deg,
        s.lower.collective_deg,
        opt(s.upper.fm),
        opt(s.lower.fm),
        opt(s.fm_coax_eq23),
        opt(s.fm_coax_eq24),
        l.kappa_sep,
        l.kappa_int,
        opt(l.kappa_upper),
        opt(l.kappa_lower),
    )
}

fn print_sweep(sweep: &Sweep<f64>) {
    println!(
        "Ramasamy coaxial rotor (paper case), C_T = {}, hover, 50 stations per rotor",
        sweep.ct_required
    );
    println!(
        "{:>6} {:>6} {:>6} {:>7} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
        "Z/d",
        "K_u",
        "Tl/Tu",
        "θu deg",
        "θl deg",
        "FM_u",
        "FM_l",
        "FMeq23",
        "FMeq24",
        "κ_sep",
        "κ_int",
        "κ_u",
        "κ_l"
    );
    for p in &sweep.points {
        println!("{}", row(p));
    }
    for f in &sweep.failures {
        println!("{:>6.3}  not trimmed: {}", f.z_over_d, f.error);
    }
}

fn main() -> ExitCode {
    let pair = cases::ramasamy::<f64>(50);
    let settings = SolverSettings::default();
    let z: Vec<f64> = [
        0.02, 0.04, 0.06, 0.08, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75, 1.0, 1.25, 1.5,
    ]
    .to_vec();
    match pair.sweep(0.014, 0.0, &z, &settings) {
        Ok(sweep) => {
            print_sweep(&sweep);
            if sweep.failures.is_empty() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(3)
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(match e {
                coax_bemt::SolveError::Input(_) => 2,
                _ => 3,
            })
        }
    }
}
