//! `coax-bemt`: the command-line tool. See the README for the commands.

use clap::{Parser, Subcommand};
use coax_bemt::SolveError;
use coax_bemt::case::{self, Case, CaseError};
use coax_bemt::models::{CoaxialTrim, Sweep};
use coax_bemt::report::svg::{LinePlot, Series};
use coax_bemt::report::{self, SweepJson};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "coax-bemt",
    version,
    about = "Coaxial-rotor blade element momentum theory (hover and axial climb)"
)]
struct Cli {
    /// No progress bar.
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Trim over the case's Z/d list at each of its C_T values, print a
    /// summary and write a report folder (the default command).
    Run {
        /// Case file or built-in case name (default: the paper's case).
        case: Option<String>,
        /// Report folder.
        #[arg(long, default_value = "coax-bemt-report")]
        out: PathBuf,
    },
    /// One trimmed point.
    Trim {
        /// Case file or built-in case name.
        case: String,
        /// Separation (default: the case's first).
        #[arg(long)]
        z_over_d: Option<f64>,
        /// Required total C_T (default: the case's first).
        #[arg(long)]
        ct: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Add exact derivatives of C_P, each rotor's C_T and collective and
        /// the coaxial FM with respect to every model parameter (JSON).
        #[arg(long, requires = "json")]
        sensitivities: bool,
    },
    /// The case's Z/d list at each of its C_T values.
    Sweep {
        /// Case file or built-in case name.
        case: String,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Include radial distributions in the JSON.
        #[arg(long)]
        sections: bool,
    },
    /// The upper rotor alone, at a collective or trimmed to a thrust.
    Single {
        /// Case file or built-in case name.
        case: String,
        /// Collective (pitch at 0.75 R), degrees.
        #[arg(long, conflicts_with = "ct", required_unless_present = "ct")]
        pitch_deg: Option<f64>,
        /// Thrust coefficient to trim to.
        #[arg(long)]
        ct: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Reproduce the validation tables (docs/VALIDATION.md) and write their
    /// plots.
    Validate {
        /// Folder for the tables (VALIDATION.md) and SVG plots.
        #[arg(long, default_value = "coax-bemt-validation")]
        out: PathBuf,
    },
    /// Fit parameters of a case to measured coaxial data (C_Q, C_T rows, as
    /// in the Harrington files) by least squares.
    Calibrate {
        /// Case file or built-in case name (its first Z/d is used).
        case: String,
        /// Data file: rows `C_Q, C_T, ...`; `#` lines are comments.
        data: PathBuf,
        /// Parameters to fit, comma-separated: a, b, kt, lift_slope, cd0, cd1, cd2.
        #[arg(long, default_value = "a,b,kt")]
        params: String,
        /// Write the calibrated case file here.
        #[arg(long)]
        write: Option<PathBuf>,
    },
    /// List the built-in cases, or print one as a case file.
    Cases {
        /// Built-in case to print.
        name: Option<String>,
    },
}

/// A failure with its exit code: 2 bad input, 3 no convergence, 1 output.
struct Failure {
    code: u8,
    message: String,
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        Self {
            code: 2,
            message: e.to_string(),
        }
    }
}

impl From<SolveError> for Failure {
    fn from(e: SolveError) -> Self {
        let code = if matches!(e, SolveError::Input(_)) { 2 } else { 3 };
        Self {
            code,
            message: e.to_string(),
        }
    }
}

fn output_error(path: &Path, e: std::io::Error) -> Failure {
    Failure {
        code: 1,
        message: format!("cannot write {}: {e}", path.display()),
    }
}

/// A case file from a path (with its folder, for polar files), or a
/// built-in case by name.
fn case_file(arg: &str) -> Result<(case::CaseFile, Option<PathBuf>), Failure> {
    let path = Path::new(arg);
    if !path.exists() && case::BUILTIN.iter().any(|(n, _, _)| *n == arg) {
        return Ok((case::builtin(arg)?, None));
    }
    let text = std::fs::read_to_string(path).map_err(|source| CaseError::Io {
        path: path.display().to_string(),
        source,
    })?;
    Ok((
        case::CaseFile::from_toml(&text)?,
        path.parent().map(Path::to_path_buf),
    ))
}

/// A case from a file path, or a built-in case by name.
fn load_case(arg: Option<&str>) -> Result<Case, Failure> {
    let arg = arg.unwrap_or("ramasamy");
    let path = Path::new(arg);
    if !path.exists() && case::BUILTIN.iter().any(|(n, _, _)| *n == arg) {
        return Ok(case::builtin(arg)?.build()?);
    }
    Ok(case::load(path)?)
}

fn progress(total: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total as u64);
    if let Ok(style) = ProgressStyle::with_template("{bar:40} {pos}/{len} points {msg}") {
        bar.set_style(style);
    }
    bar
}

fn sweeps(case: &Case, quiet: bool) -> Result<Vec<Sweep<f64>>, Failure> {
    let thrusts = case.thrusts();
    let bar = progress(thrusts.len() * case.z_over_d.len(), quiet);
    let mut out = Vec::new();
    for ct in thrusts {
        bar.set_message(format!("C_T = {ct}"));
        out.push(case.sweep(ct, |_, _| bar.inc(1))?);
    }
    bar.finish_and_clear();
    Ok(out)
}

fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string_pretty(v).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

fn print_trim(p: &CoaxialTrim<f64>) {
    let s = &p.solution;
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
    println!(
        "Z/d = {}, C_T,req = {}, climb ratio = {}",
        s.z_over_d, p.ct_required, s.climb_ratio
    );
    println!("               upper       lower");
    println!(
        "collective°  {:>10.4}  {:>10.4}",
        s.upper.collective_deg, s.lower.collective_deg
    );
    println!("C_T          {:>10.6}  {:>10.6}", s.upper.ct, s.lower.ct);
    println!("C_P          {:>10.7}  {:>10.7}", s.upper.cp, s.lower.cp);
    println!(
        "C_P induced  {:>10.7}  {:>10.7}",
        s.upper.cp_induced, s.lower.cp_induced
    );
    println!(
        "C_P profile  {:>10.7}  {:>10.7}",
        s.upper.cp_profile, s.lower.cp_profile
    );
    println!("FM           {:>10}  {:>10}", opt(s.upper.fm), opt(s.lower.fm));
    println!(
        "κ_u/l        {:>10}  {:>10}",
        opt(p.losses.kappa_upper),
        opt(p.losses.kappa_lower)
    );
    println!(
        "K_u = {:.4}, K_l = {:.4}, thrust ratio = {}, FM eq.23 = {}, eq.24 = {}, κ_sep = {}, κ_int = {}",
        s.ku,
        s.kl,
        opt(s.thrust_ratio),
        opt(s.fm_coax_eq23),
        opt(s.fm_coax_eq24),
        opt(p.losses.kappa_sep),
        opt(p.losses.kappa_int)
    );
    println!(
        "trim: {} iterations, ‖F‖ = {:.2e}, {} coupling sweeps",
        p.trim.iterations, p.trim.residual_norm, p.trim.coupling_sweeps
    );
}

fn series<F: Fn(&CoaxialTrim<f64>) -> Option<f64>>(name: &str, sweep: &Sweep<f64>, f: F) -> Series {
    Series::solid(
        name,
        sweep
            .points
            .iter()
            .filter_map(|p| f(p).map(|y| (p.solution.z_over_d, y)))
            .collect(),
    )
}

fn dashed<F: Fn(&CoaxialTrim<f64>) -> Option<f64>>(name: &str, sweep: &Sweep<f64>, f: F) -> Series {
    Series {
        dashed: true,
        ..series(name, sweep, f)
    }
}

/// The paper's figures for one C_T: (file stem, plot).
fn figures(case: &Case, sweep: &Sweep<f64>) -> Result<Vec<(String, LinePlot)>, Failure> {
    let ct = sweep.ct_required;
    let zd = "Z/d (separation / diameter)";
    let tag = format!("C_T = {ct}");
    let mut figs = vec![
        (
            "fig09_ku".to_string(),
            LinePlot::new(format!("Upper-to-lower wake contraction, {tag}"), zd, "K_u (-)").with(series(
                "K_u (Landgrebe)",
                sweep,
                |p| Some(p.solution.ku),
            )),
        ),
        (
            "fig10_figure_of_merit".into(),
            LinePlot::new(format!("Figure of merit, {tag}"), zd, "FM (-)")
                .with(series("upper", sweep, |p| p.solution.upper.fm))
                .with(series("lower", sweep, |p| p.solution.lower.fm))
                .with(series("coaxial, eq. 23", sweep, |p| p.solution.fm_coax_eq23))
                .with(series("coaxial, eq. 24", sweep, |p| p.solution.fm_coax_eq24))
                .with(dashed("isolated rotor at C_T/2", sweep, |p| {
                    p.reference.fm_half_thrust
                })),
        ),
        (
            "fig11a_thrust_ratio".into(),
            LinePlot::new(
                format!("Lower-to-upper thrust ratio, {tag}"),
                zd,
                "C_Tl / C_Tu (-)",
            )
            .with(series("C_Tl / C_Tu", sweep, |p| p.solution.thrust_ratio)),
        ),
        (
            "fig11b_thrust".into(),
            LinePlot::new(format!("Rotor thrust, {tag}"), zd, "C_T (-)")
                .with(series("upper", sweep, |p| Some(p.solution.upper.ct)))
                .with(series("lower", sweep, |p| Some(p.solution.lower.ct))),
        ),
        (
            "fig12_power".into(),
            LinePlot::new(format!("Rotor power, {tag}"), zd, "C_P (-)")
                .with(series("upper total", sweep, |p| Some(p.solution.upper.cp)))
                .with(series("lower total", sweep, |p| Some(p.solution.lower.cp)))
                .with(dashed("upper induced", sweep, |p| {
                    Some(p.solution.upper.cp_induced)
                }))
                .with(dashed("lower induced", sweep, |p| {
                    Some(p.solution.lower.cp_induced)
                }))
                .with(series("upper profile", sweep, |p| {
                    Some(p.solution.upper.cp_profile)
                }))
                .with(series("lower profile", sweep, |p| {
                    Some(p.solution.lower.cp_profile)
                })),
        ),
        (
            "fig13_collectives".into(),
            LinePlot::new(format!("Collective pitch, {tag}"), zd, "θ_0 at 0.75 R (deg)")
                .with(series("upper", sweep, |p| Some(p.solution.upper.collective_deg)))
                .with(series("lower", sweep, |p| Some(p.solution.lower.collective_deg))),
        ),
        (
            "fig14_loss_factors".into(),
            LinePlot::new(format!("Coaxial loss factors, {tag}"), zd, "κ (-)")
                .with(series("κ_sep (vs 2N_b-blade rotor)", sweep, |p| {
                    p.losses.kappa_sep
                }))
                .with(series("κ_int (vs 2 rotors in one plane)", sweep, |p| {
                    p.losses.kappa_int
                })),
        ),
        (
            "fig15_interference".into(),
            LinePlot::new(
                format!("Rotor-to-rotor interference factors, {tag}"),
                zd,
                "κ_u/l (-)",
            )
            .with(series("κ_u", sweep, |p| p.losses.kappa_upper))
            .with(series("κ_l", sweep, |p| p.losses.kappa_lower)),
        ),
    ];
    // Figs. 16/19: radial distributions at three separations.
    let at = [0.08, 0.15, 0.5];
    let points: Vec<CoaxialTrim<f64>> = at.iter().map(|&z| case.point(ct, z)).collect::<Result<_, _>>()?;
    let radial = |title: &str, y: &str, pick: &dyn Fn(&coax_bemt::models::Sections<f64>) -> Vec<f64>| {
        let mut plot = LinePlot::new(format!("{title}, {tag}"), "r/R (-)", y);
        for (p, z) in points.iter().zip(at) {
            let s = &p.solution;
            let zip = |sec: &coax_bemt::models::Sections<f64>| sec.r.iter().copied().zip(pick(sec)).collect();
            plot = plot
                .with(Series::solid(format!("upper, Z/d = {z}"), zip(&s.upper_sections)))
                .with(Series::dashed(
                    format!("lower, Z/d = {z}"),
                    zip(&s.lower_sections),
                ));
        }
        plot
    };
    figs.push((
        "fig16a_dct_dr".into(),
        radial("Local thrust", "dC_T/dr (-)", &|s| s.dct_dr.clone()),
    ));
    figs.push((
        "fig16b_inflow".into(),
        radial("Total inflow ratio", "λ (-)", &|s| s.inflow.clone()),
    ));
    figs.push((
        "fig16c_alpha".into(),
        radial("Angle of attack", "α (deg)", &|s| s.alpha_deg.clone()),
    ));
    // Fig. 8: convergence history of cold trims at Z/d 0.08 and 1.0.
    let mut conv = LinePlot::new(
        format!("Convergence history, {tag}"),
        "coupling sweep (all trim evaluations)",
        "C_T (-)",
    );
    // Only the paper's nested solve has coupling sweeps to plot.
    let mut nested = case.clone();
    nested.settings.method = coax_bemt::models::CoaxialMethod::Nested;
    let (near, far) = (nested.point(ct, 0.08)?, nested.point(ct, 1.0)?);
    for (z, p) in [(0.08, &near), (1.0, &far)] {
        let h = &p.trim.coupling_history;
        conv = conv
            .with(Series::solid(
                format!("upper, Z/d = {z}"),
                h.iter()
                    .enumerate()
                    .map(|(i, s)| (i as f64, s.ct_upper))
                    .collect(),
            ))
            .with(Series::dashed(
                format!("lower, Z/d = {z}"),
                h.iter()
                    .enumerate()
                    .map(|(i, s)| (i as f64, s.ct_lower))
                    .collect(),
            ));
    }
    figs.push(("fig08_convergence".into(), conv));
    Ok(figs
        .into_iter()
        .map(|(stem, plot)| (format!("{stem}_ct{ct}"), plot))
        .collect())
}

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| output_error(path, e))
}

fn run(case: &Case, out: &Path, quiet: bool) -> Result<bool, Failure> {
    let all = sweeps(case, quiet)?;
    println!(
        "{}: {}",
        case.name,
        case.file.description.as_deref().unwrap_or("")
    );
    for s in &all {
        println!();
        print!("{}", report::sweep_table(s));
    }
    std::fs::create_dir_all(out).map_err(|e| output_error(out, e))?;
    write(&out.join("sweep.csv"), &report::sweep_csv(&all))?;
    write(
        &out.join("sweep.json"),
        &json(&SweepJson::new(&all, case.dimensions.as_ref(), true)),
    )?;
    let mut files = vec!["sweep.csv".to_string(), "sweep.json".to_string()];
    for s in all.iter().filter(|s| !s.points.is_empty()) {
        for (stem, plot) in figures(case, s)? {
            let name = format!("{stem}.svg");
            write(&out.join(&name), &plot.to_svg())?;
            files.push(name);
        }
    }
    println!("\nreport written to {}/ ({} files)", out.display(), files.len());
    Ok(all.iter().all(|s| s.failures.is_empty()))
}

fn execute(cli: Cli) -> Result<bool, Failure> {
    match cli.command.unwrap_or(Command::Run {
        case: None,
        out: PathBuf::from("coax-bemt-report"),
    }) {
        Command::Run { case, out } => run(&load_case(case.as_deref())?, &out, cli.quiet),
        Command::Trim {
            case,
            z_over_d,
            ct,
            json: as_json,
            sensitivities,
        } => {
            let c = load_case(Some(&case))?;
            let z = z_over_d.unwrap_or(c.z_over_d[0]);
            let ct = ct.unwrap_or(c.ct[0]);
            if as_json {
                let mut j = report::trim_json(&c, Some(ct), Some(z))?;
                if sensitivities {
                    use coax_bemt::sensitivity::{Parameter, trimmed_point};
                    let (file, _) = case_file(&case)?;
                    j.sensitivities = Some(trimmed_point(&file, ct, z, &Parameter::ALL)?.by_name());
                }
                println!("{}", json(&j));
            } else {
                print_trim(&c.point(ct, z)?);
            }
            Ok(true)
        }
        Command::Sweep {
            case,
            json: as_json,
            sections,
        } => {
            let c = load_case(Some(&case))?;
            let all = sweeps(&c, cli.quiet)?;
            if as_json {
                println!("{}", json(&SweepJson::new(&all, c.dimensions.as_ref(), sections)));
            } else {
                for s in &all {
                    print!("{}", report::sweep_table(s));
                }
            }
            Ok(all.iter().all(|s| s.failures.is_empty()))
        }
        Command::Single {
            case,
            pitch_deg,
            ct,
            json: as_json,
        } => {
            let c = load_case(Some(&case))?;
            if pitch_deg.is_none() && ct.is_none() {
                return Err(Failure {
                    code: 2,
                    message: "single: give --pitch-deg or --ct".into(),
                });
            }
            let j = report::single_json(&c, pitch_deg, ct)?;
            if as_json {
                println!("{}", json(&j));
            } else {
                let fm = j.fm.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
                println!(
                    "θ_0 = {:.4}°, C_T = {:.6}, C_P = {:.7} (induced {:.7}, profile {:.7}), FM = {fm}",
                    j.theta_deg, j.ct, j.cp, j.cp_induced, j.cp_profile
                );
            }
            Ok(true)
        }
        Command::Validate { out } => {
            if !cli.quiet {
                eprintln!("coax-bemt: running every validation case (about a minute)…");
            }
            let r = coax_bemt::validation::report()?;
            std::fs::create_dir_all(&out).map_err(|e| output_error(&out, e))?;
            write(&out.join("VALIDATION.md"), &r.markdown)?;
            for (stem, plot) in &r.plots {
                write(&out.join(format!("{stem}.svg")), &plot.to_svg())?;
            }
            print!("{}", r.markdown);
            println!(
                "\nwritten to {}/ (VALIDATION.md and {} plots)",
                out.display(),
                r.plots.len()
            );
            Ok(true)
        }
        Command::Calibrate {
            case: name,
            data,
            params,
            write: target,
        } => {
            use coax_bemt::validation::{CalibrationParameter, calibrate_case, harrington_points};
            let (file, dir) = case_file(&name)?;
            let text = std::fs::read_to_string(&data).map_err(|e| Failure {
                code: 2,
                message: format!("cannot read data file {}: {e}", data.display()),
            })?;
            let points = harrington_points(&text);
            let params: Vec<CalibrationParameter> = params
                .split(',')
                .map(|p| {
                    CalibrationParameter::parse(p).ok_or_else(|| Failure {
                        code: 2,
                        message: format!(
                            "--params: unknown parameter `{p}` (allowed: a, b, kt, lift_slope, cd0, cd1, cd2)"
                        ),
                    })
                })
                .collect::<Result<_, _>>()?;
            let (fit, fitted) = calibrate_case(&file, dir.as_deref(), &points, &params)?;
            println!(
                "{} points; RMS C_Q residual {:.4e} before, {:.4e} after ({:?}, {} iterations)",
                fit.residuals.len(),
                fit.rms_before,
                fit.rms_after,
                fit.stop,
                fit.iterations
            );
            println!(
                "{:<12} {:>12} {:>14} {:>14}",
                "parameter", "start", "fitted", "std. error"
            );
            for i in 0..fit.names.len() {
                let se = fit.std_errors[i]
                    .map(|v| format!("{v:.4e}"))
                    .unwrap_or_else(|| "-".into());
                println!(
                    "{:<12} {:>12.6} {:>14.6} {:>14}",
                    fit.names[i], fit.start[i], fit.values[i], se
                );
            }
            if let Some(t) = target {
                write(&t, &fitted.to_toml())?;
                println!("calibrated case written to {}", t.display());
            }
            Ok(matches!(fit.stop, coax_bemt::fit::FitStop::Converged))
        }
        Command::Cases { name: None } => {
            for (name, about, _) in case::BUILTIN {
                println!("{name:<14} {about}");
            }
            Ok(true)
        }
        Command::Cases { name: Some(n) } => {
            let (_, _, text) = case::BUILTIN
                .iter()
                .find(|(b, _, _)| *b == n)
                .ok_or_else(|| Failure::from(CaseError::UnknownBuiltin(n.clone())))?;
            print!("{text}");
            Ok(true)
        }
    }
}

fn main() -> ExitCode {
    std::panic::set_hook(Box::new(|info| {
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("coax-bemt: internal error{at}; this is a bug, please report it with the case file");
    }));
    let cli = Cli::parse();
    match execute(cli) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!("coax-bemt: some points could not be trimmed (see the table)");
            ExitCode::from(3)
        }
        Err(f) => {
            eprintln!("coax-bemt: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
