//! `coax-bemt`: the command-line tool. See the README for the commands.

use clap::{Parser, Subcommand};
use coax_bemt::SolveError;
use coax_bemt::case::calibrate::{CalibrationParameter, calibrate_case, harrington_points};
use coax_bemt::case::{self, Case, CaseError};
use coax_bemt::report::{self, ReportError, SweepJson};
use coax_bemt::solve::Sweep;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::Ordering;

#[macro_use]
#[path = "cli/stdout.rs"]
mod stdout;
use stdout::{CLOSED_STDOUT_EXIT, STDOUT_CLOSED};

#[path = "cli/print.rs"]
mod print;
use print::print_trim;
#[path = "cli/speeds.rs"]
mod speeds;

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
        #[arg(long, allow_negative_numbers = true)]
        z_over_d: Option<f64>,
        /// Required total C_T (default: the case's first).
        #[arg(long, allow_negative_numbers = true)]
        ct: Option<f64>,
        /// Rotational speed, RPM (default: the case's first).
        #[arg(long, allow_negative_numbers = true)]
        rpm: Option<f64>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Add exact derivatives of C_P, each rotor's C_T and collective and
        /// the coaxial FM with respect to every model parameter (printed
        /// as JSON, so this implies --json).
        #[arg(long)]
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
    /// The upper rotor alone, at a collective or trimmed to a thrust
    /// (give exactly one of --pitch-deg and --ct).
    #[command(group(clap::ArgGroup::new("point").required(true).args(["pitch_deg", "ct"])))]
    Single {
        /// Case file or built-in case name.
        case: String,
        /// Collective (pitch at 0.75 R), degrees.
        #[arg(long, allow_negative_numbers = true)]
        pitch_deg: Option<f64>,
        /// Thrust coefficient to trim to.
        #[arg(long, allow_negative_numbers = true)]
        ct: Option<f64>,
        /// Rotational speed, RPM (default: the case's first).
        #[arg(long, allow_negative_numbers = true)]
        rpm: Option<f64>,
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

/// A failure with its exit code: 2 bad input, 3 no convergence, 1 output
/// (a report file, or stdout other than closed: see [`CLOSED_STDOUT_EXIT`]).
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

impl From<ReportError> for Failure {
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::Solve(e) => e.into(),
            ReportError::Write { .. } => Self {
                code: 1,
                message: e.to_string(),
            },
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
    Ok(case::resolve(arg)?)
}

/// A case from a file path, or a built-in case by name, at `rpm` (default:
/// the case's first speed).
fn load_case_at(arg: &str, rpm: Option<f64>) -> Result<Case, Failure> {
    let (file, dir) = case_file(arg)?;
    let file = match rpm {
        Some(rpm) => file.at_rpm(rpm),
        None => file.at_first_rpm(),
    };
    Ok(file.build_in(dir.as_deref())?)
}

/// Every case of a file path or built-in case: one per entry of its RPM
/// list (one when it has one speed or none).
fn load_cases(arg: Option<&str>) -> Result<Vec<Case>, Failure> {
    let (file, dir) = case_file(arg.unwrap_or("ramasamy"))?;
    Ok(case::build_each_rpm(&file, dir.as_deref())?)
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

/// Validity warnings on stderr (the results stand; see `report::warnings`).
fn warn(what: &str, warnings: &[String]) {
    for w in warnings {
        eprintln!("coax-bemt: warning{what}: {w}");
    }
}

fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| output_error(path, e))
}

/// `run` on every case of a file: one report folder, or with an RPM list
/// one per speed (`out/rpm-<rpm>`).
fn run_each(arg: Option<&str>, out: &Path, quiet: bool) -> Result<bool, Failure> {
    let cases = load_cases(arg)?;
    if let Some(case) = speeds::speed_case(&cases) {
        let (case, dir) = (case?, case_file(arg.unwrap_or("ramasamy"))?.1);
        return speeds::speed_sweep(case, dir.as_deref(), (false, Some(out), quiet));
    }
    if let [case] = cases.as_slice() {
        return run(case, out, quiet);
    }
    let mut all_ok = true;
    for (i, case) in cases.iter().enumerate() {
        if i > 0 {
            outln!();
        }
        let rpm = match &case.file.operating.rpm {
            Some(case::OneOrMany::One(rpm)) => rpm.to_string(),
            _ => (i + 1).to_string(),
        };
        all_ok &= run(case, &out.join(format!("rpm-{rpm}")), quiet)?;
    }
    Ok(all_ok)
}

/// `run`: the sweeps' tables on stdout and the report folder in `out`.
fn run(case: &Case, out: &Path, quiet: bool) -> Result<bool, Failure> {
    let all = sweeps(case, quiet)?;
    outln!(
        "{}: {}",
        case.name,
        case.file.description.as_deref().unwrap_or("")
    );
    outln!("coupling model: {}", case.coupling_name());
    for s in &all {
        outln!();
        out!(
            "{}",
            report::sweep_table(s, case.dimensions.as_ref(), case.coaxial.speed_ratio())
        );
    }
    outln!("\n{}", report::SWEEP_TABLE_LEGEND.trim_end());
    sweep_warnings(case, &all);
    let folder = report::write_report_folder(case, &all, out)?;
    outln!(
        "\nreport written to {}/ ({} files)",
        out.display(),
        folder.files.len()
    );
    Ok(folder.failures.is_empty())
}

/// Every point's validity warnings, on stderr.
fn sweep_warnings(case: &Case, all: &[Sweep<f64>]) {
    warn("", &report::warnings::case_inputs(case));
    for s in all {
        for p in &s.points {
            let at = format!(" (C_T = {}, Z/d = {})", p.ct_required, p.solution.z_over_d);
            warn(&at, &report::warnings::point_results(case, p));
        }
    }
}

/// `trim`: one point, printed as a table or as JSON (optionally with
/// sensitivities).
fn trim(
    case_arg: &str,
    z_over_d: Option<f64>,
    (ct, rpm): (Option<f64>, Option<f64>),
    as_json: bool,
    sensitivities: bool,
) -> Result<bool, Failure> {
    let c = load_case_at(case_arg, rpm)?;
    let z = z_over_d.unwrap_or(c.z_over_d[0]);
    let ct = ct.unwrap_or(c.ct[0]);
    if sensitivities && speeds::speed_mode(&c).is_some() {
        let why = "sensitivities are computed for a trim by the collectives (torque balance or a \
                   thrust ratio), not for a trim by speed";
        return Err(SolveError::from(coax_bemt::InputError::new("trim.mode", why)).into());
    }
    // A trim by speed: the case at the speeds found, its thrust by them,
    // and the point found there.
    let (c, ct, found) = if let case::TrimMode::Speeds { .. } = c.trim {
        let dir = case_file(case_arg)?.1;
        let found = c.trim_speeds(dir.as_deref(), ct, z)?;
        let r = &found.report;
        let how = if r.monolithic {
            format!(
                "speed trim: {} Newton iterations with the speeds in the system, {} evaluations",
                r.iterations, r.evaluations
            )
        } else {
            format!(
                "speed trim: {} iterations, {} fixed-pitch solves",
                r.iterations, r.evaluations
            )
        };
        (found.case, found.ct_required, Some((found.point, how)))
    } else {
        (c, ct, None)
    };
    let (p, by_speed) = match found {
        Some((p, how)) => (p, Some(how)),
        None => (c.point(ct, z)?, None),
    };
    if as_json || sensitivities {
        let mut j = report::TrimJson::for_case(&c, &p, true);
        warn("", &j.warnings);
        if sensitivities {
            use coax_bemt::sensitivity::{Parameter, of_trim};
            let s = of_trim(&c, &p, &Parameter::applicable(&c))?;
            j.sensitivities = Some(s.by_name());
            j.non_differentiable = Some(s.non_differentiable);
        }
        outln!("{}", json(&j));
    } else {
        outln!("coupling model: {}", c.coupling_name());
        print_trim(&p, &c)?;
        if let Some(how) = by_speed {
            outln!("{how}");
        }
        warn("", &report::warnings::point(&c, &p));
    }
    Ok(true)
}

/// `sweep`: the case's sweeps as tables or JSON; with an RPM list, each
/// speed's in turn (tables headed by their RPM; JSON as an array, one
/// entry per speed).
fn sweep(case_arg: &str, as_json: bool, sections: bool, quiet: bool) -> Result<bool, Failure> {
    let cases = load_cases(Some(case_arg))?;
    if let Some(case) = speeds::speed_case(&cases) {
        let (case, dir) = (case?, case_file(case_arg)?.1);
        return speeds::speed_sweep(case, dir.as_deref(), (as_json, None, quiet));
    }
    let mut all_ok = true;
    let mut jsons = Vec::new();
    for c in &cases {
        let all = sweeps(c, quiet)?;
        if as_json {
            jsons.push(SweepJson::for_case(c, &all, sections));
        } else {
            outln!("coupling model: {}", c.coupling_name());
            for s in &all {
                out!(
                    "{}",
                    report::sweep_table(s, c.dimensions.as_ref(), c.coaxial.speed_ratio())
                );
            }
        }
        sweep_warnings(c, &all);
        all_ok &= all.iter().all(|s| s.failures.is_empty());
    }
    match jsons.as_slice() {
        [] => outln!("{}", report::SWEEP_TABLE_LEGEND.trim_end()),
        [one] => outln!("{}", json(one)),
        many => outln!("{}", json(&many)),
    }
    Ok(all_ok)
}

/// `single`: the upper rotor alone.
fn single(
    case_arg: &str,
    (pitch_deg, ct): (Option<f64>, Option<f64>),
    rpm: Option<f64>,
    as_json: bool,
) -> Result<bool, Failure> {
    let c = load_case_at(case_arg, rpm)?;
    if pitch_deg.is_none() && ct.is_none() {
        return Err(Failure {
            code: 2,
            message: "single: give --pitch-deg or --ct".into(),
        });
    }
    let j = report::single_json(&c, pitch_deg, ct)?;
    if as_json {
        outln!("{}", json(&j));
    } else {
        let fm = j.fm.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
        outln!(
            "θ_0 = {:.4}°, C_T = {:.6}, C_P = {:.7} (induced {:.7}, profile {:.7}), FM = {fm}",
            j.theta_deg,
            j.ct,
            j.cp,
            j.cp_induced,
            j.cp_profile
        );
        if let Some(d) = &j.dimensional {
            outln!(
                "R = {:.4} m, {:.0} RPM: thrust {} N ({} g), power {} W, torque {} N·m, \
                 power loading {} N/W, disk loading {} N/m²",
                d.radius_m,
                d.rpm,
                report::sig(d.thrust_n),
                report::sig(d.thrust_gf),
                report::sig(d.power_w),
                report::sig(j.torque_n_m.unwrap_or(f64::NAN)),
                d.power_loading_n_w
                    .map(|x| format!("{x:.4}"))
                    .unwrap_or_else(|| "-".into()),
                report::sig(d.disk_loading_n_m2)
            );
        }
    }
    warn("", &j.warnings);
    Ok(true)
}

/// `validate`: every validation case, its tables on stdout and in `out`
/// with the plots.
fn validate(out: &Path, quiet: bool) -> Result<bool, Failure> {
    if !quiet {
        eprintln!("coax-bemt: running every validation case (about a minute)…");
    }
    let r = coax_bemt::validation::report()?;
    std::fs::create_dir_all(out).map_err(|e| output_error(out, e))?;
    write(&out.join("VALIDATION.md"), &r.markdown)?;
    for (stem, plot) in &r.plots {
        write(&out.join(format!("{stem}.svg")), &plot.to_svg())?;
    }
    out!("{}", r.markdown);
    outln!(
        "\nwritten to {}/ (VALIDATION.md and {} plots)",
        out.display(),
        r.plots.len()
    );
    Ok(true)
}

/// The parameters of `calibrate --params`.
fn calibration_parameters(list: &str) -> Result<Vec<CalibrationParameter>, Failure> {
    list.split(',')
        .map(|p| {
            CalibrationParameter::parse(p).ok_or_else(|| Failure {
                code: 2,
                message: format!(
                    "--params: unknown parameter `{p}` (allowed: a, b, kt, lift_slope, cd0, cd1, cd2)"
                ),
            })
        })
        .collect()
}

/// `calibrate`: fits a case's parameters to a data file, prints the fit and
/// optionally writes the calibrated case file.
fn calibrate(name: &str, data: &Path, params: &str, target: Option<&Path>) -> Result<bool, Failure> {
    let (file, dir) = case_file(name)?;
    let text = case::read_text(data, "data file")?;
    let points = harrington_points(&text);
    let params = calibration_parameters(params)?;
    let (fit, fitted) = calibrate_case(&file, dir.as_deref(), &points, &params)?;
    outln!(
        "{} points; RMS C_Q residual {:.4e} before, {:.4e} after ({:?}, {} iterations)",
        fit.residuals.len(),
        fit.rms_before,
        fit.rms_after,
        fit.stop,
        fit.iterations
    );
    outln!(
        "{:<12} {:>12} {:>14} {:>14}",
        "parameter",
        "start",
        "fitted",
        "std. error"
    );
    for i in 0..fit.names.len() {
        let se = fit.std_errors[i]
            .map(|v| format!("{v:.4e}"))
            .unwrap_or_else(|| "-".into());
        outln!(
            "{:<12} {:>12.6} {:>14.6} {:>14}",
            fit.names[i],
            fit.start[i],
            fit.values[i],
            se
        );
    }
    // A fitted polar with negative drag inside the α range the fitted
    // points use is accepted, and said.
    if let Ok(c) = fitted.build_in(dir.as_deref()) {
        let z = c.z_over_d[0];
        let mut range = (f64::INFINITY, f64::NEG_INFINITY);
        for p in points
            .iter()
            .filter(|p| p.ct >= case::calibrate::SMALLEST_TRIMMED_CT)
        {
            if let Ok(t) = c.point(p.ct, z) {
                let s = &t.solution;
                for a in s
                    .upper_sections
                    .alpha_deg
                    .iter()
                    .chain(&s.lower_sections.alpha_deg)
                {
                    range = (range.0.min(*a), range.1.max(*a));
                }
            }
        }
        if range.0 <= range.1
            && let Some(w) = report::warnings::negative_drag(&fitted, range)
        {
            warn("", &[w]);
        }
    }
    if let Some(t) = target {
        write(t, &fitted.to_toml())?;
        outln!("calibrated case written to {}", t.display());
    }
    use coax_bemt::fit::FitStop;
    let why = match &fit.stop {
        FitStop::Converged => return Ok(true),
        FitStop::IterationCap => format!(
            "the fit stopped at its iteration cap ({} iterations) before the cost settled",
            fit.iterations
        ),
        FitStop::NoProgress => "no damped step lowered the cost (the residuals could not be \
                                evaluated near the current values)"
            .to_string(),
        FitStop::StartFailed(e) => format!("the fit could not start: {e}"),
    };
    Err(Failure {
        code: 3,
        message: format!(
            "calibrate: {why}; the values printed{} are the best found, not a converged fit",
            if target.is_some() { " (and written)" } else { "" }
        ),
    })
}

/// `cases`: the built-in cases, or one of them as a case file.
fn cases(name: Option<&str>) -> Result<bool, Failure> {
    let Some(n) = name else {
        for (name, about, _) in case::BUILTIN {
            outln!("{name:<14} {about}");
        }
        return Ok(true);
    };
    let (_, _, text) = case::BUILTIN
        .iter()
        .find(|(b, _, _)| *b == n)
        .ok_or_else(|| Failure::from(CaseError::UnknownBuiltin(n.to_string())))?;
    out!("{text}");
    Ok(true)
}

fn execute(cli: Cli) -> Result<bool, Failure> {
    match cli.command.unwrap_or(Command::Run {
        case: None,
        out: PathBuf::from("coax-bemt-report"),
    }) {
        Command::Run { case, out } => run_each(case.as_deref(), &out, cli.quiet),
        Command::Trim {
            case,
            z_over_d,
            ct,
            rpm,
            json,
            sensitivities,
        } => trim(&case, z_over_d, (ct, rpm), json, sensitivities),
        Command::Sweep { case, json, sections } => sweep(&case, json, sections, cli.quiet),
        Command::Single {
            case,
            pitch_deg,
            ct,
            rpm,
            json,
        } => single(&case, (pitch_deg, ct), rpm, json),
        Command::Validate { out } => validate(&out, cli.quiet),
        Command::Calibrate {
            case,
            data,
            params,
            write,
        } => calibrate(&case, &data, &params, write.as_deref()),
        Command::Cases { name } => cases(name.as_deref()),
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
        Ok(true) if STDOUT_CLOSED.load(Ordering::Relaxed) => ExitCode::from(CLOSED_STDOUT_EXIT),
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => {
            eprintln!(
                "coax-bemt: some points could not be trimmed (the \"not trimmed\" rows of the table, or `failures` in the JSON)"
            );
            ExitCode::from(3)
        }
        Err(f) => {
            eprintln!("coax-bemt: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
