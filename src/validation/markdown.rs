//! The validation report: every validation case run and formatted as the
//! Markdown tables of docs/VALIDATION.md and their SVG plots.

use super::harrington::linear_rotor;
use super::matrix::{MatrixRow, leave_one_rotor_out, matrix_table, validation_matrix};
use super::{
    CouplingOption, Harrington, PeerRow, PointError, TmotorComparison, calibrate_coupling,
    ccblade_crosscheck, fit_single_polar, harrington_coaxial, ramasamy_claims, summarise, tmotor_coaxial,
    tmotor_single, tmotor_speed_trims,
};
use crate::error::SolveError;
use crate::fit::FitResult;
use crate::report::svg::{LinePlot, Series};
use crate::solve::SolverSettings;

/// Everything `coax-bemt validate` produces.
#[derive(Debug, Clone)]
pub struct Report {
    /// The tables, as Markdown.
    pub markdown: String,
    /// SVG plots: (file stem, plot).
    pub plots: Vec<(String, LinePlot)>,
}

fn pct(x: f64) -> String {
    format!("{:+.1} %", 100.0 * x)
}

fn opt_pct(x: Option<f64>) -> String {
    x.map(pct).unwrap_or_else(|| "no convergence".into())
}

fn fit_table(md: &mut String, f: &FitResult) {
    md.push_str("| parameter | start | fitted | standard error |\n|---|---|---|---|\n");
    for i in 0..f.names.len() {
        let se = f.std_errors[i]
            .map(|v| format!("{v:.3e}"))
            .unwrap_or_else(|| "-".into());
        md.push_str(&format!(
            "| {} | {} | {:.5} | {} |\n",
            f.names[i], f.start[i], f.values[i], se
        ));
    }
    md.push_str(&format!(
        "\nRMS C_Q residual {:.3e} before, {:.3e} after ({} iterations, {:?}).\n\n",
        f.rms_before, f.rms_after, f.iterations, f.stop
    ));
}

type Plots = Vec<(String, LinePlot)>;

/// Section 1: the CCBlade.jl cross-check.
fn ccblade_section(md: &mut String, plots: &mut Plots) -> Result<(), SolveError> {
    let rows = ccblade_crosscheck()?;
    md.push_str("## 1. Peer cross-check: CCBlade.jl hover regression\n\n");
    md.push_str("Same rotor and polar as CCBlade.jl's test (3 blades, hub 0.19 R, c = 0.0915 R, untwisted, NACA 0012 table + 0.014 c_d), 30 stations.\n\n");
    md.push_str("| pitch (deg) | C_T CCBlade | C_T here | ΔC_T | C_Q CCBlade | C_Q here | ΔC_Q |\n|---|---|---|---|---|---|---|\n");
    for r in rows.iter().step_by(4) {
        md.push_str(&format!(
            "| {:.2} | {:.5e} | {:.5e} | {} | {:.5e} | {:.5e} | {} |\n",
            r.pitch_deg,
            r.ct_peer,
            r.ct,
            if r.ct_peer > 1e-4 {
                pct((r.ct - r.ct_peer) / r.ct_peer)
            } else {
                "-".into()
            },
            r.cq_peer,
            r.cq,
            pct((r.cq - r.cq_peer) / r.cq_peer)
        ));
    }
    let dct: Vec<f64> = rows
        .iter()
        .filter(|r| r.ct_peer > 1e-3)
        .map(|r| (r.ct - r.ct_peer) / r.ct_peer)
        .collect();
    let dcq: Vec<f64> = rows.iter().map(|r| (r.cq - r.cq_peer) / r.cq_peer).collect();
    let stats = |v: &[f64]| {
        let n = v.len().max(1) as f64;
        (
            (v.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
            v.iter().fold(0.0f64, |m, e| m.max(e.abs())),
        )
    };
    let (rct, mct) = stats(&dct);
    let (rcq, mcq) = stats(&dcq);
    md.push_str(&format!(
        "\nOver all {} pitches: C_T differs by {:.2} % RMS ({:.2} % max, C_T > 0.001), C_Q by {:.2} % RMS ({:.2} % max).\n\n",
        rows.len(),
        100.0 * rct,
        100.0 * mct,
        100.0 * rcq,
        100.0 * mcq
    ));
    let xy = |pick: &dyn Fn(&PeerRow) -> f64| rows.iter().map(|r| (r.pitch_deg, pick(r))).collect::<Vec<_>>();
    plots.push((
        "ccblade_ct".into(),
        LinePlot::new(
            "Isolated rotor C_T against pitch: CCBlade.jl and coax-bemt",
            "pitch (deg)",
            "C_T (-)",
        )
        .with(Series::dashed("CCBlade.jl", xy(&|r| r.ct_peer)))
        .with(Series::solid("coax-bemt", xy(&|r| r.ct))),
    ));
    plots.push((
        "ccblade_cq".into(),
        LinePlot::new(
            "Isolated rotor C_Q against pitch: CCBlade.jl and coax-bemt",
            "pitch (deg)",
            "C_Q (-)",
        )
        .with(Series::dashed("CCBlade.jl", xy(&|r| r.cq_peer)))
        .with(Series::solid("coax-bemt", xy(&|r| r.cq))),
    ));
    Ok(())
}

/// Section 2: polars fitted to Harrington's single-rotor data; returns the
/// fits (drag polynomial, lift slope held) by rotor.
fn harrington_single_section(md: &mut String, plots: &mut Plots) -> Vec<(Harrington, FitResult)> {
    md.push_str("## 2. Harrington single rotors: polar fitted to single-rotor data\n\n");
    let mut fits = Vec::new();
    for rotor in [Harrington::Rotor1, Harrington::Rotor2] {
        let f = fit_single_polar(rotor, false);
        let g = fit_single_polar(rotor, true);
        md.push_str(&format!(
            "### {}\n\nDrag polynomial fitted, lift slope held at 5.73:\n\n",
            rotor.name()
        ));
        fit_table(md, &f);
        md.push_str("Lift slope fitted too (to show that C_Q(C_T) does not determine it):\n\n");
        fit_table(md, &g);
        let single = rotor.single();
        let model = linear_rotor(rotor.geometry(), &f.values);
        let s = SolverSettings::default();
        let curve: Vec<(f64, f64)> = (1..=30)
            .filter_map(|i| {
                let ct = i as f64 * 0.00025;
                model
                    .as_ref()?
                    .trim_isolated(ct, 0.0, &s)
                    .ok()
                    .map(|t| (ct, t.performance.cp))
            })
            .collect();
        plots.push((
            format!(
                "harrington{}_single",
                if rotor == Harrington::Rotor1 { 1 } else { 2 }
            ),
            LinePlot::new(
                format!("{}: single rotor, fitted polar", rotor.name()),
                "C_T (-)",
                "C_Q (-)",
            )
            .with(Series::measured(
                "measured (NACA TN 2318)",
                single.iter().map(|p| (p.ct, p.cq)).collect(),
            ))
            .with(Series::solid("coax-bemt, fitted polar", curve).in_color(0)),
        ));
        fits.push((rotor, f));
    }
    fits
}

/// Section 3: Harrington's coaxial pairs predicted with the fitted polars.
fn harrington_coaxial_section(md: &mut String, plots: &mut Plots, fits: &[(Harrington, FitResult)]) {
    md.push_str(
        "## 3. Harrington coaxial rotors: predicted with the single-rotor polar, no further fitting\n\n",
    );
    md.push_str("Each measured total C_T is trimmed (torque balance) at the report's separation; the table gives predicted minus measured total C_Q, relative. Points with C_T < 1e-4 are left out (a thrust of zero cannot be trimmed to).\n\n");
    md.push_str("| rotor | coupling | points | RMS | max | mean (bias) | not converged |\n|---|---|---|---|---|---|---|\n");
    let mut per_point = Vec::new();
    for (rotor, f) in fits {
        let mut plot = LinePlot::new(
            format!("{}: coaxial pair at Z/d = {}", rotor.name(), rotor.z_over_d()),
            "C_T total (-)",
            "C_Q total (-)",
        )
        .with(Series::measured(
            "measured (NACA TN 2318)",
            rotor.coaxial().iter().map(|p| (p.ct, p.cq)).collect(),
        ));
        for c in CouplingOption::ALL {
            let e = harrington_coaxial(*rotor, &f.values, c, 0.5, 0.12, 0.78);
            let s = summarise(&e);
            if c == CouplingOption::PaperKt2 {
                per_point.push((*rotor, e.clone()));
            }
            md.push_str(&format!(
                "| {} | {} | {} | {:.1} % | {:.1} % | {} | {} |\n",
                rotor.name(),
                c.name(),
                s.points,
                100.0 * s.rms_relative,
                100.0 * s.max_relative,
                pct(s.mean_relative),
                s.failed
            ));
            plot = plot.with(Series::solid(
                c.name(),
                e.iter().filter_map(|p| p.predicted.map(|v| (p.x, v))).collect(),
            ));
        }
        plots.push((
            format!(
                "harrington{}_coaxial",
                if *rotor == Harrington::Rotor1 { 1 } else { 2 }
            ),
            plot,
        ));
    }
    md.push('\n');
    per_point_tables(md, &per_point);
}

/// Section 3's per-point tables (reference coupling).
fn per_point_tables(md: &mut String, per_point: &[(Harrington, Vec<PointError>)]) {
    for (rotor, errors) in per_point {
        md.push_str(&format!("Per point, {} (reference coupling):\n\n| C_T | C_Q measured | C_Q predicted | error |\n|---|---|---|---|\n", rotor.name()));
        for p in errors {
            md.push_str(&format!(
                "| {:.5} | {:.4e} | {} | {} |\n",
                p.x,
                p.measured,
                p.predicted.map(|v| format!("{v:.4e}")).unwrap_or("-".into()),
                opt_pct(p.relative())
            ));
        }
        md.push('\n');
    }
}

/// Section 4: the T-Motor pair; returns the reference coupling's
/// comparisons (upper, lower).
fn tmotor_section(md: &mut String, plots: &mut Plots) -> Option<[TmotorComparison; 2]> {
    md.push_str("## 4. T-Motor 28-inch pair: fixed pitch, GOE polars, each rotor against RPM\n\n");
    md.push_str("Prescribed collectives (the blade's pitch table at 0.75 R, 7.8°), no trim, Z/d = 0.162. Each measured row is solved at its own two speeds: the lower rotor at Ω_l/Ω_u = RPM_l/RPM_u (0.987 at the slowest row, 1.007 at the fastest), the coefficients by the upper rotor's Ω R and made dimensional with its measured RPM. The polars do not depend on the Reynolds number, so apart from that ratio the model predicts thrust ∝ RPM² and power ∝ RPM³.\n\n");
    md.push_str("| rotor | thrust RMS | thrust bias | power RMS | power bias |\n|---|---|---|---|---|\n");
    let single = tmotor_single();
    let mut rowsum = |r: &TmotorComparison| {
        let (t, p) = (summarise(&r.thrust), summarise(&r.power));
        md.push_str(&format!(
            "| {} | {:.1} % | {} | {:.1} % | {} |\n",
            r.rotor,
            100.0 * t.rms_relative,
            pct(t.mean_relative),
            100.0 * p.rms_relative,
            pct(p.mean_relative)
        ));
    };
    rowsum(&single);
    let mut reference = None;
    for c in CouplingOption::ALL {
        let both = tmotor_coaxial(c, 0.5, 0.12, 0.78);
        for r in &both {
            rowsum(r);
        }
        if c == CouplingOption::PaperKt2 {
            reference = Some(both);
        }
    }
    if let Some([up, low]) = &reference {
        tmotor_plots(plots, up, low, &single);
    }
    md.push('\n');
    tmotor_speed_trim_table(md);
    reference
}

/// Section 4's speed trim: the pair (the default coupling model) trimmed
/// by its two speeds to each row's measured total thrust with torque
/// balance, the speeds found against the measured ones.
fn tmotor_speed_trim_table(md: &mut String) {
    md.push_str("Trimmed by speed (`[trim] mode = \"speeds\"`, the default model `vortex`): both RPMs found for each row's measured total thrust with equal torques, against the RPMs measured. The measured pair was not flown torque-balanced (its torques differ by the percentage shown), so the speeds found differ from the measured ones by about what balancing those torques takes.\n\n");
    md.push_str("| measured RPM (upper, lower) | thrust (N) | measured torque (N·m, upper, lower) | torque gap | RPM found (upper, lower) | torque at the trim (N·m) |\n|---|---|---|---|---|---|\n");
    for r in tmotor_speed_trims(CouplingOption::Vortex) {
        let [qu, ql] = r.measured_torque_n_m;
        let found = r
            .trimmed_rpm
            .map_or("did not trim".into(), |[u, l]| format!("{u:.0}, {l:.0}"));
        let q = r.trimmed_torque_n_m.map_or("-".into(), |q| format!("{q:.3}"));
        md.push_str(&format!(
            "| {:.0}, {:.0} | {:.2} | {qu:.3}, {ql:.3} | {} | {found} | {q} |\n",
            r.measured_rpm[0],
            r.measured_rpm[1],
            r.thrust_n,
            pct((ql - qu) / qu),
        ));
    }
    md.push('\n');
}

/// Section 4's plots: thrust and power against RPM, measured and predicted.
fn tmotor_plots(plots: &mut Plots, up: &TmotorComparison, low: &TmotorComparison, single: &TmotorComparison) {
    for (name, pick, unit) in [("thrust", 0usize, "N"), ("power", 1, "W")] {
        let series = |r: &TmotorComparison, measured: bool| {
            let v = if pick == 0 { &r.thrust } else { &r.power };
            v.iter()
                .filter_map(|p| {
                    if measured {
                        Some((p.x, p.measured))
                    } else {
                        p.predicted.map(|y| (p.x, y))
                    }
                })
                .collect()
        };
        plots.push((
            format!("tmotor_{name}"),
            LinePlot::new(
                format!("T-Motor 28-inch pair: {name} against RPM (reference coupling)"),
                "RPM",
                format!("{name} ({unit})"),
            )
            .with(Series::measured("upper, measured", series(up, true)).in_color(0))
            .with(Series::solid("upper, coax-bemt", series(up, false)).in_color(0))
            .with(Series::measured("lower, measured", series(low, true)).in_color(1))
            .with(Series::solid("lower, coax-bemt", series(low, false)).in_color(1))
            .with(Series::measured("isolated, measured", series(single, true)).in_color(2))
            .with(Series::solid("isolated, coax-bemt", series(single, false)).in_color(2)),
        ));
    }
}

/// Section 5: the paper's claims for the Ramasamy rotor.
fn claims_section(md: &mut String) -> Result<(), SolveError> {
    md.push_str("## 5. The paper's claims for the Ramasamy rotor, against the built-in case\n\n");
    md.push_str(
        "| fig. | the paper | the model (built-in linear polar, 50 stations) | holds |\n|---|---|---|---|\n",
    );
    for c in ramasamy_claims()? {
        md.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            c.figure,
            c.paper,
            c.model,
            if c.holds { "yes" } else { "no" }
        ));
    }
    md.push('\n');
    Ok(())
}

/// Section 6: the coupling calibrated on one Harrington rotor, checked on
/// the other and on the T-Motor pair (`reference_t`: the paper's constants).
fn calibration_section(
    md: &mut String,
    fits: &[(Harrington, FitResult)],
    reference_t: &[TmotorComparison; 2],
) {
    md.push_str(
        "## 6. Calibration: A, B and K_t fitted to one rotor's coaxial data, checked on the other\n\n",
    );
    for (fit_on, check) in [
        (Harrington::Rotor1, Harrington::Rotor2),
        (Harrington::Rotor2, Harrington::Rotor1),
    ] {
        let polar = &fits
            .iter()
            .find(|(r, _)| *r == fit_on)
            .map(|(_, f)| f.values.clone())
            .unwrap_or_default();
        let c = calibrate_coupling(fit_on, polar, CouplingOption::PaperKt2);
        md.push_str(&format!("### Fitted on {}\n\n", fit_on.name()));
        fit_table(md, &c);
        let check_polar = &fits
            .iter()
            .find(|(r, _)| *r == check)
            .map(|(_, f)| f.values.clone())
            .unwrap_or_default();
        let s = summarise(&harrington_coaxial(
            check,
            check_polar,
            CouplingOption::PaperKt2,
            c.values[0],
            c.values[1],
            c.values[2],
        ));
        let s0 = summarise(&harrington_coaxial(
            check,
            check_polar,
            CouplingOption::PaperKt2,
            0.5,
            0.12,
            0.78,
        ));
        md.push_str(&format!(
            "Checked on {} (not used in the fit): RMS C_Q error {:.1} % (bias {}, {} of {} points not converged), against {:.1} % with the paper's constants.\n\n",
            check.name(),
            100.0 * s.rms_relative,
            pct(s.mean_relative),
            s.failed,
            s.points + s.failed,
            100.0 * s0.rms_relative
        ));
        let [up, low] = tmotor_coaxial(CouplingOption::PaperKt2, c.values[0], c.values[1], c.values[2]);
        md.push_str(&format!(
            "Checked on the T-Motor pair: thrust bias upper {}, lower {}; power bias upper {}, lower {} (paper's constants: thrust {} / {}, power {} / {}).\n\n",
            pct(summarise(&up.thrust).mean_relative),
            pct(summarise(&low.thrust).mean_relative),
            pct(summarise(&up.power).mean_relative),
            pct(summarise(&low.power).mean_relative),
            pct(summarise(&reference_t[0].thrust).mean_relative),
            pct(summarise(&reference_t[1].thrust).mean_relative),
            pct(summarise(&reference_t[0].power).mean_relative),
            pct(summarise(&reference_t[1].power).mean_relative),
        ));
    }
}

/// Runs every validation case and formats the tables and plots.
pub fn report() -> Result<Report, SolveError> {
    let mut md = String::new();
    let mut plots = Vec::new();
    ccblade_section(&mut md, &mut plots)?;
    let fits = harrington_single_section(&mut md, &mut plots);
    harrington_coaxial_section(&mut md, &mut plots, &fits);
    let reference = tmotor_section(&mut md, &mut plots);
    claims_section(&mut md)?;
    let Some(reference_t) = reference else {
        return Err(SolveError::NonFinite {
            what: "T-Motor reference comparison".into(),
            sweeps: 0,
        });
    };
    calibration_section(&mut md, &fits, &reference_t);
    let polars: Vec<(Harrington, Vec<f64>)> = fits.iter().map(|(r, f)| (*r, f.values.clone())).collect();
    let mut head = String::new();
    matrix_section(&mut head, &mut plots, &polars);
    Ok(Report {
        markdown: head + &md,
        plots,
    })
}

/// Section 0: which model to use, and the matrix behind it.
fn matrix_section(md: &mut String, plots: &mut Plots, polars: &[(Harrington, Vec<f64>)]) {
    let rows = validation_matrix(polars);
    let reynolds = reynolds_section(polars);
    md.push_str(include_str!("which_model.md"));
    md.push_str(
        "## 0. The validation matrix: every coupling model against every coaxial data set

",
    );
    md.push_str("Each cell: RMS / mean (bias) of the relative error, predicted − measured. Harrington: total C_Q at each measured total C_T ≥ 1e-4 (torque-balance trim, the report's separation, the single-rotor polar of section 2, no further fitting). T-Motor: each rotor's thrust and power against RPM at the prescribed collectives (section 4), and the lower-to-upper thrust ratio per RPM point (measured 0.59-0.64; the polars' common bias cancels from it). Constants A = 0.5, B = 0.12, K_t = 0.78 where a model has them; the vortex model has none. Goal: RMS ≤ 5 % on both Harrington sets and in the thrust ratio, every point converged.\n\n");
    matrix_table(md, &rows);
    md.push_str("### Leave one rotor out: the paper's constants fitted to one Harrington rotor\n\nA, B and K_t fitted (Levenberg-Marquardt, section 6's method) to one rotor's coaxial C_Q, then every data set predicted with them: the fitted rotor's column is a fit, not a check; the other rotor's and the T-Motor columns are checks. Only the paper's model has constants; no constant of any other model is fitted to coaxial data.\n\n");
    let loo = leave_one_rotor_out(polars);
    md.push_str("| coupling | fitted on | A | B | K_t | stop |\n|---|---|---|---|---|---|\n");
    for (r, f) in &loo {
        md.push_str(&format!(
            "| {} | {} | {:.3} | {:.3} | {:.3} | {:?} |\n",
            r.coupling.name(),
            r.constants,
            f.values[0],
            f.values[1],
            f.values[2],
            f.stop
        ));
    }
    md.push('\n');
    let loo_rows: Vec<MatrixRow> = loo.into_iter().map(|(r, _)| r).collect();
    matrix_table(md, &loo_rows);
    // The matrix as a plot: each model's RMS error on each data set.
    let mut plot = LinePlot::new(
        "Validation matrix: RMS error by data set (1 Harrington 1 C_Q, 2 Harrington 2 C_Q, 3 T-Motor T_l/T_u)",
        "data set",
        "RMS relative error (%)",
    );
    for r in &rows {
        plot = plot.with(Series::solid(
            r.coupling.name(),
            vec![
                (1.0, 100.0 * r.harrington1.rms_relative),
                (2.0, 100.0 * r.harrington2.rms_relative),
                (3.0, 100.0 * r.tmotor_ratio.rms_relative),
            ],
        ));
    }
    plots.push(("matrix_rms".into(), plot));
    md.push_str(&reynolds);
}

/// Section 0b: the Reynolds scaling of the profile drag, its exponent
/// fitted to rotor 2's two tip speeds, and the Harrington columns of the
/// matrix with it.
fn reynolds_section(polars: &[(Harrington, Vec<f64>)]) -> String {
    use super::{
        CouplingOption, DragScaling, PRIOR_EXPONENT, coaxial_tip_speed, exponent_determined,
        fit_reynolds_exponent, fit_scaled_polar, fit_scaled_polar_at, ft_s, harrington_coaxial_scaled,
        reference_reynolds, rotor2_single_at,
    };
    let mut md = String::from(
        "### Reynolds-scaled profile drag\n\nc_d(α, Re) = c_d(α) (Re/Re_ref)^(−n), each station at its own Re = ρ ΩR r c R / μ (sea-level air; the fit depends on Re ratios only), Re_ref at 0.75 R at the coaxial data's tip speed. Case keys `n` and `Re_ref` of a linear `[rotor.airfoil]` (off by default). The exponent n is fitted together with d_0, d_1, d_2 (a = 5.73 held) to Harrington rotor 2's single-rotor C_Q at 262 and 392 ft/s, the only data at two tip speeds:\n\n",
    );
    let fit = fit_reynolds_exponent();
    fit_table(&mut md, &fit);
    let determined = exponent_determined(&fit);
    let n = if determined { fit.values[4] } else { PRIOR_EXPONENT };
    md.push_str(&format!(
        "n = {:.3} ± {} (standard error). {}\n\n",
        fit.values[4],
        fit.std_errors[4].map(|e| format!("{e:.3}")).unwrap_or("-".into()),
        if determined {
            format!("The data determine n (more than two standard errors from 0, inside 0-1); n = {n:.3} is used below.")
        } else {
            format!("The data cannot determine n (its standard error is more than half its value, or it falls outside 0-1): the prior n = {PRIOR_EXPONENT} (turbulent flat plate, c_f ∝ Re^(−1/5)) is used below.")
        }
    ));
    // One tip speed predicted from the other, with and without the scaling.
    md.push_str("Rotor 2 single-rotor C_Q at one tip speed predicted from a polar fitted at the other (RMS / bias):\n\n| fitted at | predicted at | unscaled (n = 0) | scaled (n used) |\n|---|---|---|---|\n");
    for (at, other) in [(392.0, 262.0), (262.0, 392.0)] {
        let mut cells = Vec::new();
        for exponent in [0.0, n] {
            let f = fit_scaled_polar_at(Harrington::Rotor2, exponent, Some(at));
            let scaling = DragScaling {
                exponent,
                reference_reynolds: reference_reynolds(
                    Harrington::Rotor2,
                    coaxial_tip_speed(Harrington::Rotor2),
                ),
                tip_speed_m_s: ft_s(other),
            };
            let e = summarise(&rotor2_single_at(other, &f.values, Some(scaling)));
            cells.push(format!(
                "{:.1} / {} ",
                100.0 * e.rms_relative,
                pct(e.mean_relative)
            ));
        }
        md.push_str(&format!(
            "| {at} ft/s | {other} ft/s | {} | {} |\n",
            cells[0], cells[1]
        ));
    }
    md.push_str("\nThe Harrington columns of the matrix with the scaling (each rotor's polar refitted to its single-rotor data with n held; the T-Motor pair uses tabulated polars, which the scaling does not touch):\n\n| coupling | Harrington 1 C_Q | Harrington 2 C_Q |\n|---|---|---|\n");
    let scaled: Vec<(Harrington, Vec<f64>, DragScaling)> = [Harrington::Rotor1, Harrington::Rotor2]
        .into_iter()
        .map(|r| {
            let v = coaxial_tip_speed(r);
            let f = fit_scaled_polar(r, n);
            (
                r,
                f.values,
                DragScaling {
                    exponent: n,
                    reference_reynolds: reference_reynolds(r, v),
                    tip_speed_m_s: v,
                },
            )
        })
        .collect();
    let _ = polars;
    for c in CouplingOption::ALL {
        let cells: Vec<String> = scaled
            .iter()
            .map(|(r, p, sc)| {
                let s = summarise(&harrington_coaxial_scaled(*r, p, c, [0.5, 0.12, 0.78], Some(*sc)));
                format!("{:.1} / {}", 100.0 * s.rms_relative, pct(s.mean_relative))
            })
            .collect();
        md.push_str(&format!("| {} | {} | {} |\n", c.name(), cells[0], cells[1]));
    }
    md.push('\n');
    md
}
