//! Each rotor its own speed: the lower rotor's speed ratio Ω_l/Ω_u from a
//! case's `rpm_lower` or `speed_ratio`, and the trims by speed at fixed
//! pitch (`[trim] mode = "speeds"` and `"speed"`), as a coaxial drone's
//! motors trim it.
//!
//! A case's speed trim ([`crate::solve::trim_by_speeds`]) rebuilds the
//! case at each trial speed (so that Reynolds-dependent polars, the climb
//! ratio λ_c = V/(Ω_u R) and a thrust given by C_T follow the speed) and
//! solves it at its collectives by the case's solution method.

use super::{Case, CaseError, CaseFile, OneOrMany, TrimMode, TrimModeName};
use crate::checks::positive;
use crate::error::{InputError, SolveError};
use crate::solve::{CoaxialSolution, CoaxialTrim, SpeedTrimReport, trim_by_speeds};

/// The lower rotor's speed over the upper's from `operating.rpm_lower`
/// (over `rpm`, entry by entry for a list: the first pair here) or
/// `operating.speed_ratio`; 1 without either.
pub(super) fn speed_ratio(file: &CaseFile) -> Result<f64, CaseError> {
    let op = &file.operating;
    match (&op.rpm_lower, op.speed_ratio) {
        (Some(_), Some(_)) => Err(CaseError::BothForms {
            first: "operating.speed_ratio".into(),
            second: "operating.rpm_lower".into(),
        }),
        (None, Some(s)) => Ok(positive("operating.speed_ratio", s)?),
        (None, None) => Ok(1.0),
        (Some(lower), None) => {
            let upper = op.rpm.as_ref().ok_or_else(|| {
                InputError::new(
                    "operating.rpm_lower",
                    "needs operating.rpm (the upper rotor's speed) beside it",
                )
            })?;
            let (upper, lower) = (upper.to_vec(), lower.to_vec());
            if upper.len() != lower.len() {
                return Err(InputError::new(
                    "operating.rpm_lower",
                    format!(
                        "has {} entries and operating.rpm {}: a list of speeds pairs the rotors entry by entry",
                        lower.len(),
                        upper.len()
                    ),
                )
                .into());
            }
            for &v in &lower {
                positive("operating.rpm_lower", v)?;
            }
            Ok(lower[0] / positive("operating.rpm", upper[0])?)
        }
    }
}

/// The fixed-pitch case a speed trim solves at trial speeds `x` (multiples
/// of the case's own upper and lower speeds): speeds, C_T and λ_c scaled,
/// the lower rotor's speed written as a ratio, the trim mode collectives.
fn at_speeds(file: &CaseFile, collectives_deg: [f64; 2], ratio: f64, [xu, xl]: [f64; 2]) -> CaseFile {
    let mut f = file.clone();
    let op = &mut f.operating;
    if let Some(rpm) = &op.rpm {
        op.rpm = Some(OneOrMany::One(rpm.to_vec()[0] * xu));
    }
    op.tip_speed_m_s = op.tip_speed_m_s.map(|v| v * xu);
    op.rpm_lower = None;
    op.speed_ratio = Some(ratio * xl / xu);
    op.ct = op
        .ct
        .as_ref()
        .map(|ct| OneOrMany::Many(ct.to_vec().iter().map(|c| c / (xu * xu)).collect()));
    op.climb_ratio = op.climb_ratio.map(|l| l / xu);
    let trim = f.trim.get_or_insert_with(Default::default);
    trim.mode = Some(TrimModeName::Collectives);
    // Collectives from `collectives_deg` stay there; from pitch tables, in them.
    if trim.collectives_deg.is_some() {
        trim.collectives_deg = Some(collectives_deg);
    }
    f
}

/// One trial of a case's speed trim: the case at the trial speeds and its
/// point.
struct Trial {
    case: Case,
    point: CoaxialTrim<f64>,
}

impl AsRef<CoaxialSolution<f64>> for Trial {
    fn as_ref(&self) -> &CoaxialSolution<f64> {
        &self.point.solution
    }
}

/// A trim by speed: the speeds found and the case at them.
#[derive(Debug, Clone)]
pub struct SpeedTrim {
    /// The speeds found and how the root finder went: the speeds as
    /// multiples [upper, lower] of the case's own (the upper's `rpm` or
    /// `tip_speed_m_s`, the lower's `rpm_lower` or the upper's times
    /// `speed_ratio`).
    pub report: SpeedTrimReport,
    /// The case rebuilt at those speeds, at its collectives: its
    /// dimensions, speed ratio and coefficients are by the speeds found.
    pub case: Case,
    /// The required C_T by the upper rotor's speed found.
    pub ct_required: f64,
    /// The point at those speeds, its coefficients by the upper rotor's
    /// Ω R found.
    pub point: CoaxialTrim<f64>,
}

/// A case's speed trim at one C_T and Z/d: each trial the case rebuilt at
/// the trial speeds ([`at_speeds`]), so that Reynolds-dependent polars
/// follow them, and solved at its collectives.
fn trim_by_speed(
    case: &Case,
    dir: Option<&std::path::Path>,
    (collectives, hold_ratio): ([f64; 2], bool),
    ct_required: f64,
    z_over_d: f64,
) -> Result<SpeedTrim, SolveError> {
    let ratio = speed_ratio(&case.file).map_err(|e| InputError::new("operating", e.to_string()))?;
    let collectives_deg = collectives.map(f64::to_degrees);
    let (report, trial) = trim_by_speeds(ratio, ct_required, hold_ratio, |x, _| {
        let file = at_speeds(&case.file, collectives_deg, ratio, x);
        let case = file.build_in(dir).map_err(|e| e.to_string())?;
        let point = case
            .point(ct_required / (x[0] * x[0]), z_over_d)
            .map_err(|e| e.to_string())?;
        Ok(Trial { case, point })
    })?;
    let x = report.speeds[0];
    Ok(SpeedTrim {
        report,
        case: trial.case,
        ct_required: ct_required / (x * x),
        point: trial.point,
    })
}

impl Case {
    /// The point of a case trimmed by speed (`[trim] mode = "speeds"` or
    /// `"speed"`) at `ct` and `z_over_d`: the case rebuilt at the speeds
    /// found (a fixed-pitch case with `rpm`, `speed_ratio` and the
    /// thrust by its own speed), and its point. Polar files are read
    /// relative to `dir`. An error for a case of another trim mode.
    pub fn trim_speeds(
        &self,
        dir: Option<&std::path::Path>,
        ct: f64,
        z_over_d: f64,
    ) -> Result<SpeedTrim, SolveError> {
        match self.trim {
            TrimMode::Speeds {
                collectives,
                hold_ratio,
            } => trim_by_speed(self, dir, (collectives, hold_ratio), ct, z_over_d),
            _ => Err(InputError::new("trim.mode", "is not \"speeds\" or \"speed\"").into()),
        }
    }
}
