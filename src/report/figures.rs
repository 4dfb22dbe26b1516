//! The paper's figures for one sweep of a case: its results against Z/d
//! (Figs. 9-15), radial distributions at three separations (Fig. 16) and
//! the convergence history of the nested solve (Fig. 8).

use super::svg::{LinePlot, Series};
use crate::SolveError;
use crate::case::Case;
use crate::solve::{CoaxialMethod, CoaxialTrim, Sections, Sweep};

/// A solid line of `f` over the sweep's points against Z/d (points where
/// `f` is undefined left out).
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

/// As [`series`], dashed.
fn dashed<F: Fn(&CoaxialTrim<f64>) -> Option<f64>>(name: &str, sweep: &Sweep<f64>, f: F) -> Series {
    Series {
        dashed: true,
        ..series(name, sweep, f)
    }
}

const ZD: &str = "Z/d (separation / diameter)";

/// Figs. 9-11: wake contraction, figures of merit, thrust ratio and thrusts.
fn wake_merit_and_thrust(sweep: &Sweep<f64>, tag: &str) -> Vec<(String, LinePlot)> {
    vec![
        (
            "fig09_ku".to_string(),
            LinePlot::new(format!("Upper-to-lower wake contraction, {tag}"), ZD, "K_u (-)").with(series(
                "K_u (Landgrebe)",
                sweep,
                |p| Some(p.solution.ku),
            )),
        ),
        (
            "fig10_figure_of_merit".into(),
            LinePlot::new(format!("Figure of merit, {tag}"), ZD, "FM (-)")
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
                ZD,
                "C_Tl / C_Tu (-)",
            )
            .with(series("C_Tl / C_Tu", sweep, |p| p.solution.thrust_ratio)),
        ),
        (
            "fig11b_thrust".into(),
            LinePlot::new(format!("Rotor thrust, {tag}"), ZD, "C_T (-)")
                .with(series("upper", sweep, |p| Some(p.solution.upper.ct)))
                .with(series("lower", sweep, |p| Some(p.solution.lower.ct))),
        ),
    ]
}

/// Figs. 12-15: powers, collectives, loss and interference factors.
fn power_trim_and_losses(sweep: &Sweep<f64>, tag: &str) -> Vec<(String, LinePlot)> {
    vec![
        (
            "fig12_power".into(),
            LinePlot::new(format!("Rotor power, {tag}"), ZD, "C_P (-)")
                .with(
                    series(
                        "upper total (wide: equal to the lower at torque balance)",
                        sweep,
                        |p| Some(p.solution.upper.cp),
                    )
                    .wide(),
                )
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
            LinePlot::new(format!("Collective pitch, {tag}"), ZD, "θ_0 at 0.75 R (deg)")
                .with(series("upper", sweep, |p| Some(p.solution.upper.collective_deg)))
                .with(series("lower", sweep, |p| Some(p.solution.lower.collective_deg))),
        ),
        (
            "fig14_loss_factors".into(),
            LinePlot::new(format!("Coaxial loss factors, {tag}"), ZD, "κ (-)")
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
                ZD,
                "κ_u/l (-)",
            )
            .with(series("κ_u", sweep, |p| p.losses.kappa_upper))
            .with(series("κ_l", sweep, |p| p.losses.kappa_lower)),
        ),
    ]
}

/// The paper's separations for Fig. 16.
pub const FIG16_PAPER_Z_OVER_D: [f64; 3] = [0.08, 0.15, 0.5];

/// The separations of Fig. 16 from the case's own list: all of them when
/// it has at most three, otherwise those nearest the paper's 0.08, 0.15
/// and 0.5 (in order, without repeats).
pub fn fig16_separations(z_over_d: &[f64]) -> Vec<f64> {
    let mut sorted: Vec<f64> = z_over_d.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    if sorted.len() <= 3 {
        return sorted;
    }
    let mut picked: Vec<f64> = FIG16_PAPER_Z_OVER_D
        .iter()
        .filter_map(|&want| {
            sorted
                .iter()
                .copied()
                .min_by(|a, b| (a - want).abs().total_cmp(&(b - want).abs()))
        })
        .collect();
    picked.dedup();
    picked
}

/// Fig. 16: radial distributions of both rotors at up to three of the
/// sweep's separations ([`fig16_separations`]), taken from the sweep's
/// points (a separation that could not be trimmed is left out).
fn radial_figures(case: &Case, sweep: &Sweep<f64>, tag: &str) -> Result<Vec<(String, LinePlot)>, SolveError> {
    let at: Vec<f64> = fig16_separations(&case.z_over_d);
    let points: Vec<(&CoaxialTrim<f64>, f64)> = at
        .iter()
        .filter_map(|&z| {
            sweep
                .points
                .iter()
                .find(|p| p.solution.z_over_d == z)
                .map(|p| (p, z))
        })
        .collect();
    let radial = |title: &str, y: &str, pick: &dyn Fn(&Sections<f64>) -> Vec<f64>| {
        let mut plot = LinePlot::new(format!("{title}, {tag}"), "r/R (-)", y);
        for (i, &(p, z)) in points.iter().enumerate() {
            let s = &p.solution;
            let zip = |sec: &Sections<f64>| sec.r.iter().copied().zip(pick(sec)).collect();
            plot = plot
                .with(Series::solid(format!("upper, Z/d = {z}"), zip(&s.upper_sections)).in_color(i))
                .with(Series::dashed(format!("lower, Z/d = {z}"), zip(&s.lower_sections)).in_color(i));
        }
        plot
    };
    Ok(vec![
        (
            "fig16a_dct_dr".into(),
            radial("Local thrust", "dC_T/dr (-)", &|s| s.dct_dr.clone()),
        ),
        (
            "fig16b_inflow".into(),
            radial("Total inflow ratio", "λ (-)", &|s| s.inflow.clone()),
        ),
        (
            "fig16c_alpha".into(),
            radial("Angle of attack", "α (deg)", &|s| s.alpha_deg.clone()),
        ),
    ])
}

/// Fig. 8: the convergence history of cold trims at Z/d 0.08 and 1.0 by
/// the paper's nested solve (the only method with coupling sweeps to plot).
fn convergence_figure(case: &Case, ct: f64, tag: &str) -> Result<LinePlot, SolveError> {
    let mut conv = LinePlot::new(
        format!("Convergence history, {tag}"),
        "coupling sweep (all trim evaluations)",
        "C_T (-)",
    );
    let mut nested = case.clone();
    nested.settings.method = CoaxialMethod::Nested;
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
    Ok(conv)
}

/// The paper's figures for one sweep of the case, as (file stem, plot):
/// Figs. 9-15 against the sweep's Z/d, then Fig. 16 and Fig. 8 from extra
/// points solved at the sweep's C_T. Each stem ends in `_ct{C_T}`.
pub fn figures(case: &Case, sweep: &Sweep<f64>) -> Result<Vec<(String, LinePlot)>, SolveError> {
    let ct = sweep.ct_required;
    let tag = format!("C_T = {ct}");
    let mut figs = wake_merit_and_thrust(sweep, &tag);
    figs.extend(power_trim_and_losses(sweep, &tag));
    figs.extend(radial_figures(case, sweep, &tag)?);
    figs.push(("fig08_convergence".into(), convergence_figure(case, ct, &tag)?));
    Ok(figs
        .into_iter()
        .map(|(stem, plot)| (format!("{stem}_ct{ct}"), plot))
        .collect())
}
