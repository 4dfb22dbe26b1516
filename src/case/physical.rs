//! A case's physical-unit keys (thrust in N, separation and chord in m, a
//! pitch table at radii in m, a list of RPM) turned into the coefficient
//! forms the model works in: one function per conversion, each on the
//! case's radius R, rotational speed Ω = 2π rpm / 60 and density ρ.

use super::{Case, CaseError, CaseFile, ChordInput, Dimensions, OneOrMany, RotorTable, TrimMode, TwistInput};
use super::{TrimModeName, TrimTable};
use crate::error::InputError;
use crate::models::grid::interp_held;
use serde::{Deserialize, Serialize};

/// `chord_m = 0.045`, `{ root_m = .., tip_m = .. }` or
/// `{ r_m = [..], c_m = [..] }`: the chord in metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a number (m), { root_m = .., tip_m = .. } or { r_m = [..], c_m = [..] }"
)]
pub enum ChordMetresInput {
    /// Constant chord, m.
    Constant(f64),
    /// Linear from the root cutout to the tip.
    Linear {
        /// Chord at the root cutout, m.
        root_m: f64,
        /// Chord at the tip, m.
        tip_m: f64,
    },
    /// Tabulated.
    Table {
        /// Radii, m.
        r_m: Vec<f64>,
        /// Chords at those radii, m.
        c_m: Vec<f64>,
    },
}

/// `pitch_deg = { r_m = [..], deg = [..] }` (radii in metres) or
/// `{ r = [..], deg = [..] }` (radii r/R): the blade's absolute pitch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "{ r_m = [..], deg = [..] } (radii in m) or { r = [..], deg = [..] } (radii r/R)"
)]
pub enum PitchTableInput {
    /// Radii in metres.
    Metres {
        /// Radii, m.
        r_m: Vec<f64>,
        /// Pitch at those radii, degrees.
        deg: Vec<f64>,
    },
    /// Radii by the upper rotor's radius.
    ByRadius {
        /// Radii r/R.
        r: Vec<f64>,
        /// Pitch at those radii, degrees.
        deg: Vec<f64>,
    },
}

/// Rotational speed Ω = 2π rpm / 60, rad/s.
pub fn omega_from_rpm(rpm: f64) -> f64 {
    rpm * std::f64::consts::TAU / 60.0
}

/// Tip speed ΩR = (2π rpm / 60) R, m/s.
pub fn tip_speed_from_rpm(rpm: f64, radius_m: f64) -> f64 {
    omega_from_rpm(rpm) * radius_m
}

/// Thrust coefficient C_T = T / (ρ π R² (ΩR)²) of a thrust T in newtons.
pub fn thrust_coefficient(thrust_n: f64, dims: &Dimensions) -> f64 {
    thrust_n
        / (dims.density_kg_m3 * std::f64::consts::PI * dims.radius_m.powi(2) * dims.tip_speed_m_s.powi(2))
}

/// Separation by diameter Z/d = z / (2R) of a separation z in metres.
pub fn separation_by_diameter(separation_m: f64, radius_m: f64) -> f64 {
    separation_m / (2.0 * radius_m)
}

/// A length by the rotor radius, l / R (chords c/R and radii r/R).
pub fn length_by_radius(length_m: f64, radius_m: f64) -> f64 {
    length_m / radius_m
}

/// Climb inflow ratio λ_c = V / (ΩR) of a climb speed V in m/s.
pub fn climb_ratio_from_speed(speed_m_s: f64, tip_speed_m_s: f64) -> f64 {
    speed_m_s / tip_speed_m_s
}

/// The pitch of a table at 0.75 R (held at its end values beyond it),
/// degrees: the collective its blade has.
pub fn pitch_at_three_quarters(r: &[f64], deg: &[f64]) -> f64 {
    interp_held(r, deg, 0.75)
}

/// The error for a quantity given in both forms, naming both keys.
fn both(first: String, second: String) -> CaseError {
    CaseError::BothForms { first, second }
}

/// Refuses a table or `[operating]` that gives one quantity in both forms.
pub(super) fn check_one_form(file: &CaseFile) -> Result<(), CaseError> {
    for (name, t) in [
        ("rotor", Some(&file.rotor)),
        ("upper", file.upper.as_ref()),
        ("lower", file.lower.as_ref()),
    ] {
        let Some(t) = t else { continue };
        if t.chord.is_some() && t.chord_m.is_some() {
            return Err(both(format!("{name}.chord"), format!("{name}.chord_m")));
        }
        if t.twist_deg.is_some() && t.pitch_deg.is_some() {
            return Err(both(format!("{name}.twist_deg"), format!("{name}.pitch_deg")));
        }
    }
    let op = &file.operating;
    if op.ct.is_some() && op.thrust_n.is_some() {
        return Err(both("operating.ct".into(), "operating.thrust_n".into()));
    }
    if op.z_over_d.is_some() && op.separation_m.is_some() {
        return Err(both("operating.z_over_d".into(), "operating.separation_m".into()));
    }
    Ok(())
}

/// The radius R in metres a key in metres needs, or an error naming it.
fn radius_for(field: &str, dims: Option<&Dimensions>) -> Result<f64, InputError> {
    dims.map(|d| d.radius_m).ok_or_else(|| {
        InputError::new(
            field,
            "a length in metres needs the rotor's size: set operating.radius_m or diameter_m \
             (with rpm or tip_speed_m_s)",
        )
    })
}

fn by_radius(v: &[f64], radius_m: f64) -> Vec<f64> {
    v.iter().map(|&x| length_by_radius(x, radius_m)).collect()
}

/// One rotor's merged table in coefficient form: `chord_m` as `chord`
/// (c/R) and `pitch_deg` as a `twist_deg` table (r/R); with the pitch
/// table's 0.75 R value (degrees), when the blade's pitch is given.
pub(super) fn in_coefficients(
    t: &RotorTable,
    which: &str,
    dims: Option<&Dimensions>,
) -> Result<(RotorTable, Option<f64>), CaseError> {
    let mut out = t.clone();
    if let Some(c) = out.chord_m.take() {
        let field = format!("{which}.chord_m");
        let radius = radius_for(&field, dims)?;
        out.chord = Some(match c {
            ChordMetresInput::Constant(c) => ChordInput::Constant(length_by_radius(c, radius)),
            ChordMetresInput::Linear { root_m, tip_m } => ChordInput::Linear {
                root: length_by_radius(root_m, radius),
                tip: length_by_radius(tip_m, radius),
            },
            ChordMetresInput::Table { r_m, c_m } => ChordInput::Table {
                r: by_radius(&r_m, radius),
                c: by_radius(&c_m, radius),
            },
        });
    }
    let mut pitch_75 = None;
    if let Some(p) = out.pitch_deg.take() {
        let (r, deg) = match p {
            PitchTableInput::Metres { r_m, deg } => {
                let radius = radius_for(&format!("{which}.pitch_deg.r_m"), dims)?;
                (by_radius(&r_m, radius), deg)
            }
            PitchTableInput::ByRadius { r, deg } => (r, deg),
        };
        if r.len() != deg.len() || r.is_empty() {
            return Err(InputError::new(
                format!("{which}.pitch_deg"),
                format!(
                    "needs as many pitches as radii, at least one (got {} and {})",
                    r.len(),
                    deg.len()
                ),
            )
            .into());
        }
        pitch_75 = Some(pitch_at_three_quarters(&r, &deg));
        out.twist_deg = Some(TwistInput::Table { r, deg });
    }
    Ok((out, pitch_75))
}

/// The checked list of `[operating]` `ct`, or `thrust_n` as C_T; None
/// when neither is given.
pub(super) fn thrust_coefficients(
    file: &CaseFile,
    dims: Option<&Dimensions>,
) -> Result<Option<Vec<f64>>, CaseError> {
    let op = &file.operating;
    if let Some(ct) = &op.ct {
        return Ok(Some(ct.to_vec()));
    }
    let Some(t) = &op.thrust_n else { return Ok(None) };
    let dims = dims.ok_or_else(|| {
        InputError::new(
            "operating.thrust_n",
            "a thrust in newtons needs operating.radius_m (or diameter_m) and a speed (rpm or tip_speed_m_s)",
        )
    })?;
    Ok(Some(
        t.to_vec().iter().map(|&x| thrust_coefficient(x, dims)).collect(),
    ))
}

/// `[operating]` `z_over_d`, or `separation_m` as Z/d.
pub(super) fn separations(file: &CaseFile, dims: Option<&Dimensions>) -> Result<Vec<f64>, CaseError> {
    let op = &file.operating;
    if let Some(z) = &op.z_over_d {
        return Ok(z.to_vec());
    }
    let Some(z) = &op.separation_m else {
        return Err(InputError::new(
            "operating.z_over_d",
            "missing: give the separation as z_over_d (Z/d) or separation_m (m)",
        )
        .into());
    };
    let radius = radius_for("operating.separation_m", dims)?;
    Ok(z.to_vec()
        .iter()
        .map(|&x| separation_by_diameter(x, radius))
        .collect())
}

/// Which table (`rotor`, `upper`, `lower`) sets a rotor's pitch law.
fn pitch_source(file: &CaseFile, which: &str) -> String {
    let own = if which == "upper" {
        &file.upper
    } else {
        &file.lower
    };
    match own {
        Some(t) if t.pitch_deg.is_some() || t.twist_deg.is_some() => format!("{which}.pitch_deg"),
        _ => "rotor.pitch_deg".into(),
    }
}

/// The fixed-pitch trim mode the blades' pitch tables give, if any
/// (None: the `[trim]` table alone decides): at fixed pitch
/// (`mode = "collectives"`) a rotor with `pitch_deg` runs at its table
/// (its collective is the table's 0.75 R value) and `collectives_deg`
/// must not be given; in a trim mode the table gives the blade's shape and
/// the trim finds the collective (the pitch at 0.75 R), which adds one
/// uniform offset to the table.
pub(super) fn fixed_pitch_from_tables(
    file: &CaseFile,
    t: &TrimTable,
    pitch_75: [Option<f64>; 2],
) -> Result<Option<TrimMode>, CaseError> {
    let mode = t.mode.unwrap_or(TrimModeName::TorqueBalance);
    let fixed = matches!(
        mode,
        TrimModeName::Collectives | TrimModeName::Speeds | TrimModeName::Speed
    );
    if !fixed || pitch_75 == [None, None] {
        return Ok(None);
    }
    let sources = [pitch_source(file, "upper"), pitch_source(file, "lower")];
    if t.collectives_deg.is_some() {
        let by_table = if pitch_75[0].is_some() {
            &sources[0]
        } else {
            &sources[1]
        };
        return Err(both("trim.collectives_deg".into(), by_table.clone()));
    }
    match pitch_75 {
        [Some(u), Some(l)] => Ok(Some(TrimMode::fixed_pitch(
            mode,
            [u.to_radians(), l.to_radians()],
        ))),
        _ => {
            let (with, without) = if pitch_75[0].is_some() {
                (&sources[0], "lower")
            } else {
                (&sources[1], "upper")
            };
            Err(InputError::new(
                format!("{without}.pitch_deg"),
                format!(
                    "missing: with mode = \"collectives\" both rotors' pitch comes from pitch_deg tables \
                     (as {with}) or both from trim.collectives_deg"
                ),
            )
            .into())
        }
    }
}

impl CaseFile {
    /// The case once per entry of `operating.rpm`: each RPM is its own case
    /// (its own tip speed, so its own C_T for a thrust in newtons and its
    /// own Reynolds numbers), named `"<name> at <rpm> RPM"`. A case with one
    /// speed or none is returned as it is.
    pub fn each_rpm(&self) -> Vec<CaseFile> {
        match &self.operating.rpm {
            Some(OneOrMany::Many(list)) if list.len() > 1 => list
                .iter()
                .enumerate()
                .map(|(i, &rpm)| {
                    let mut one = self.clone();
                    one.operating.rpm = Some(OneOrMany::One(rpm));
                    // A lower-rotor list as long pairs entry by entry.
                    if let Some(OneOrMany::Many(lower)) = &self.operating.rpm_lower
                        && lower.len() == list.len()
                    {
                        one.operating.rpm_lower = Some(OneOrMany::One(lower[i]));
                    }
                    let name = self.name.as_deref().unwrap_or("case");
                    one.name = Some(format!("{name} at {rpm} RPM"));
                    one
                })
                .collect(),
            _ => vec![self.clone()],
        }
    }

    /// The case at one speed: `operating.rpm` set to `rpm` (replacing a
    /// list).
    pub fn at_rpm(&self, rpm: f64) -> CaseFile {
        let mut one = self.clone();
        // A lower-rotor speed paired with this entry of the list goes along.
        if let (Some(OneOrMany::Many(list)), Some(OneOrMany::Many(lower))) =
            (&self.operating.rpm, &self.operating.rpm_lower)
            && let Some(i) = list.iter().position(|&v| v == rpm)
            && lower.len() == list.len()
        {
            one.operating.rpm_lower = Some(OneOrMany::One(lower[i]));
        }
        one.operating.rpm = Some(OneOrMany::One(rpm));
        one
    }

    /// The case at the first of its speeds (the case itself when it has one
    /// or none).
    pub fn at_first_rpm(&self) -> CaseFile {
        match &self.operating.rpm {
            Some(OneOrMany::Many(list)) if list.len() > 1 => self.at_rpm(list[0]),
            _ => self.clone(),
        }
    }
}

/// The one speed of `operating.rpm`, or an error for a list: a list is run
/// as one case per speed ([`CaseFile::each_rpm`]).
pub(super) fn one_rpm(rpm: Option<&OneOrMany>) -> Result<Option<f64>, CaseError> {
    match rpm {
        None => Ok(None),
        Some(OneOrMany::One(x)) => Ok(Some(*x)),
        Some(OneOrMany::Many(v)) if v.len() == 1 => Ok(Some(v[0])),
        Some(OneOrMany::Many(v)) => Err(InputError::new(
            "operating.rpm",
            format!(
                "a list of {} speeds is one case per speed: build each of CaseFile::each_rpm() \
                 (the commands run them one after another)",
                v.len()
            ),
        )
        .into()),
    }
}

/// Builds every case of a file, one per RPM ([`CaseFile::each_rpm`]);
/// polar files relative to `dir`.
pub fn build_each_rpm(file: &CaseFile, dir: Option<&std::path::Path>) -> Result<Vec<Case>, CaseError> {
    file.each_rpm().iter().map(|f| f.build_in(dir)).collect()
}
