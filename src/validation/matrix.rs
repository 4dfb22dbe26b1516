//! The validation matrix: every coupling model against every
//! coaxial data set, with the paper's constants and with its constants
//! fitted to the other Harrington rotor (leave one rotor out), and the
//! goal the issue sets: within 5 % RMS in total C_Q on both Harrington sets
//! and within 5 % in the T-Motor pair's lower-to-upper thrust ratio.

use super::{
    CouplingOption, ErrorSummary, Harrington, PointError, calibrate_coupling, harrington_coaxial, summarise,
    tmotor_coaxial,
};
use crate::fit::FitResult;
use serde::{Deserialize, Serialize};

/// One model's row of the matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatrixRow {
    /// The coupling model.
    pub coupling: CouplingOption,
    /// Whose constants: "paper" or "fitted on rotor N" (leave one out).
    pub constants: String,
    /// Harrington rotor 1, total C_Q.
    pub harrington1: ErrorSummary,
    /// Harrington rotor 2, total C_Q.
    pub harrington2: ErrorSummary,
    /// T-Motor upper and lower thrust.
    pub tmotor_thrust: [ErrorSummary; 2],
    /// T-Motor upper and lower power.
    pub tmotor_power: [ErrorSummary; 2],
    /// T-Motor lower-to-upper thrust ratio, per RPM point.
    pub tmotor_ratio: ErrorSummary,
    /// The mean predicted lower-to-upper thrust ratio.
    pub tmotor_ratio_mean: Option<f64>,
}

impl MatrixRow {
    /// Whether the row meets the goal: RMS ≤ 5 % on both Harrington sets,
    /// every point converged, and the thrust ratio within 5 % (RMS).
    pub fn meets_goal(&self) -> bool {
        let ok = |s: &ErrorSummary| s.failed == 0 && s.points > 0 && s.rms_relative <= 0.05;
        ok(&self.harrington1) && ok(&self.harrington2) && ok(&self.tmotor_ratio)
    }
}

/// The lower-to-upper thrust ratio at each T-Motor RPM point, predicted
/// (each rotor made dimensional with its own RPM) against measured.
fn thrust_ratio(upper: &[PointError], lower: &[PointError]) -> Vec<PointError> {
    upper
        .iter()
        .zip(lower)
        .map(|(u, l)| PointError {
            x: u.x,
            measured: l.measured / u.measured,
            predicted: u.predicted.zip(l.predicted).map(|(pu, pl)| pl / pu),
        })
        .collect()
}

/// One row: `coupling` with constants (A, B, K_t) on every data set.
fn row(
    coupling: CouplingOption,
    constants: &str,
    polars: &[(Harrington, Vec<f64>)],
    abk: [f64; 3],
) -> MatrixRow {
    let [a, b, kt] = abk;
    let h = |r: Harrington| {
        let polar = polars
            .iter()
            .find(|(x, _)| *x == r)
            .map(|(_, p)| p.clone())
            .unwrap_or_default();
        summarise(&harrington_coaxial(r, &polar, coupling, a, b, kt))
    };
    let [up, low] = tmotor_coaxial(coupling, a, b, kt);
    let ratio = thrust_ratio(&up.thrust, &low.thrust);
    let predicted: Vec<f64> = ratio.iter().filter_map(|p| p.predicted).collect();
    MatrixRow {
        coupling,
        constants: constants.into(),
        harrington1: h(Harrington::Rotor1),
        harrington2: h(Harrington::Rotor2),
        tmotor_thrust: [summarise(&up.thrust), summarise(&low.thrust)],
        tmotor_power: [summarise(&up.power), summarise(&low.power)],
        tmotor_ratio: summarise(&ratio),
        tmotor_ratio_mean: (!predicted.is_empty())
            .then(|| predicted.iter().sum::<f64>() / predicted.len() as f64),
    }
}

/// The matrix with the paper's constants (A = 0.5, B = 0.12, K_t = 0.78)
/// for every model, on the single-rotor polars `polars` (Harrington rotor
/// 1 and 2).
pub fn validation_matrix(polars: &[(Harrington, Vec<f64>)]) -> Vec<MatrixRow> {
    CouplingOption::ALL
        .iter()
        .map(|&c| row(c, "paper's", polars, [0.5, 0.12, 0.78]))
        .collect()
}

/// Leave one rotor out: for each model with constants, A, B and K_t fitted
/// to one Harrington rotor's coaxial C_Q (its single-rotor polar held),
/// then the whole row evaluated with them; the fitted rotor's column is
/// then no check, the other rotor's and the T-Motor pair's are.
pub fn leave_one_rotor_out(polars: &[(Harrington, Vec<f64>)]) -> Vec<(MatrixRow, FitResult)> {
    let mut out = Vec::new();
    for c in CouplingOption::ALL.into_iter().filter(|c| c.has_constants()) {
        for fit_on in [Harrington::Rotor1, Harrington::Rotor2] {
            let polar = polars
                .iter()
                .find(|(x, _)| *x == fit_on)
                .map(|(_, p)| p.clone())
                .unwrap_or_default();
            let fit = calibrate_coupling(fit_on, &polar, c);
            let v = [fit.values[0], fit.values[1], fit.values[2]];
            let r = row(c, &format!("fitted on {}", fit_on.name()), polars, v);
            out.push((r, fit));
        }
    }
    out
}

fn cell(s: &ErrorSummary) -> String {
    if s.points == 0 {
        return "-".into();
    }
    let failed = if s.failed > 0 {
        format!(" ({} not conv.)", s.failed)
    } else {
        String::new()
    };
    format!(
        "{:.1} / {:+.1} %{failed}",
        100.0 * s.rms_relative,
        100.0 * s.mean_relative
    )
}

/// The matrix as a Markdown table (RMS / bias in each cell).
pub(super) fn matrix_table(md: &mut String, rows: &[MatrixRow]) {
    md.push_str("| coupling | constants | Harrington 1 C_Q | Harrington 2 C_Q | T-Motor upper T | T-Motor lower T | T-Motor upper P | T-Motor lower P | T_l/T_u (mean) | T_l/T_u error | goal |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.coupling.name(),
            r.constants,
            cell(&r.harrington1),
            cell(&r.harrington2),
            cell(&r.tmotor_thrust[0]),
            cell(&r.tmotor_thrust[1]),
            cell(&r.tmotor_power[0]),
            cell(&r.tmotor_power[1]),
            r.tmotor_ratio_mean
                .map(|v| format!("{v:.3}"))
                .unwrap_or("-".into()),
            cell(&r.tmotor_ratio),
            if r.meets_goal() { "met" } else { "missed" },
        ));
    }
    md.push('\n');
}
