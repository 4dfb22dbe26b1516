//! Each rotor its own speed: the lower rotor's speed ratio Ω_l/Ω_u from a
//! case's `rpm_lower` or `speed_ratio`, and the trims by speed at fixed
//! pitch (`[trim] mode = "speeds"` and `"speed"`), as a coaxial drone's
//! motors trim it.
//!
//! A case's speed trim ([`crate::solve::trim_by_speeds`]) rebuilds the
//! case at each trial speed (so that Reynolds-dependent polars, the climb
//! ratio λ_c = V/(Ω_u R) and a thrust given by C_T follow the speed) and
//! solves it at its collectives by the case's solution method.

use super::{AirfoilInput, Case, CaseError, CaseFile, OneOrMany, TrimMode, TrimModeName};
use crate::checks::positive;
use crate::error::{InputError, SolveError};
use crate::solve::{CoaxialSolution, CoaxialTrim, SpeedTarget, SpeedTrimReport, trim_by_speeds};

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

/// Whether the upper (`lower` false) or lower rotor's polars in `file`
/// depend on the station Reynolds number (interpolated tables, or the
/// linear polar's drag scaling `n`, `re_ref`), which moves with the
/// rotor's speed and geometry.
pub fn follows_reynolds(file: &CaseFile, lower: bool) -> bool {
    let own = if lower {
        file.lower.as_ref()
    } else {
        file.upper.as_ref()
    };
    matches!(
        file.rotor.merged_with(own).airfoil,
        Some(AirfoilInput::Reynolds { .. })
            | Some(AirfoilInput::Linear { n: Some(_), .. })
            | Some(AirfoilInput::Linear { re_ref: Some(_), .. })
    )
}

/// A case's speed trim at one C_T and Z/d. Where the polars depend on the
/// Reynolds number, each trial is the case rebuilt at the trial speeds
/// ([`at_speeds`]) and solved at its collectives; otherwise the speeds
/// enter only through their ratio and λ_c, and the case's pair is trimmed
/// by [`crate::models::CoaxialRotor::trim_speeds`], the case rebuilt once
/// at the speeds found.
fn trim_by_speed(
    case: &Case,
    dir: Option<&std::path::Path>,
    (collectives, hold_ratio): ([f64; 2], bool),
    ct_required: f64,
    z_over_d: f64,
) -> Result<SpeedTrim, SolveError> {
    let ratio = speed_ratio(&case.file).map_err(|e| InputError::new("operating", e.to_string()))?;
    let collectives_deg = collectives.map(f64::to_degrees);
    let rebuilt = |x: [f64; 2]| at_speeds(&case.file, collectives_deg, ratio, x).build_in(dir);
    if !(follows_reynolds(&case.file, false) || follows_reynolds(&case.file, true)) {
        let point = (z_over_d, case.climb_ratio);
        let (report, point) =
            case.coaxial
                .trim_speeds(collectives, ct_required, point, hold_ratio, &case.settings)?;
        let case = rebuilt(report.speeds).map_err(|e| InputError::new("speed trim", e.to_string()))?;
        let x = report.speeds[0];
        let ct_required = ct_required / (x * x);
        return Ok(SpeedTrim {
            report,
            case,
            ct_required,
            point,
        });
    }
    let target = SpeedTarget {
        ratio,
        ct_required,
        hold_ratio,
        scale_free: false,
    };
    let (report, trial) = trim_by_speeds(target, |x, _| {
        let case = rebuilt(x).map_err(|e| e.to_string())?;
        let point = case
            .point(ct_required / (x[0] * x[0]), z_over_d)
            .map_err(|e| e.to_string())?;
        Ok(Trial { case, point })
    })?;
    let x = report.speeds[0];
    let mut point = trial.point;
    point.trim.iterations = report.iterations;
    point.trim.evaluations = report.evaluations;
    Ok(SpeedTrim {
        report,
        case: trial.case,
        ct_required: ct_required / (x * x),
        point,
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

/// A case's speed trims over its Z/d list at one thrust, each point with
/// its own speeds ([`Case::sweep_speeds`]).
#[derive(Debug, Clone)]
pub struct SpeedSweep {
    /// The required C_T by the case's own upper speed.
    pub ct: f64,
    /// The points that trimmed, in the case's Z/d order.
    pub points: Vec<SpeedTrim>,
    /// The separations that did not trim, with why.
    pub failures: Vec<(f64, String)>,
}

impl Case {
    /// The speed trims of a case trimmed by speed at `ct` over its Z/d
    /// list ([`Self::trim_speeds`] at each), `on_point(done, total)` after
    /// each. A point that does not trim goes into the failures and the
    /// sweep goes on; an error for a case of another trim mode.
    pub fn sweep_speeds(
        &self,
        dir: Option<&std::path::Path>,
        ct: f64,
        mut on_point: impl FnMut(usize, usize),
    ) -> Result<SpeedSweep, SolveError> {
        if !matches!(self.trim, TrimMode::Speeds { .. }) {
            return Err(InputError::new("trim.mode", "is not \"speeds\" or \"speed\"").into());
        }
        let total = self.z_over_d.len();
        let mut sweep = SpeedSweep {
            ct,
            points: Vec::with_capacity(total),
            failures: Vec::new(),
        };
        for (done, &z) in self.z_over_d.iter().enumerate() {
            match self.trim_speeds(dir, ct, z) {
                Ok(point) => sweep.points.push(point),
                Err(e) => sweep.failures.push((z, e.to_string())),
            }
            on_point(done + 1, total);
        }
        Ok(sweep)
    }
}
