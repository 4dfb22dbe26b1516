//! pyBEMT's case files (`.ini`: `[case]`, `[rotor]`, `[rotor2]`,
//! `[fluid]`) read as a case: a coaxial pair at fixed pitch, each blade
//! its chord and pitch tables at radii in metres, its airfoils' polars
//! `<name>.dat` beside the file (or in `airfoils/` beside it). A key the
//! tool has no counterpart for is an error naming it, never skipped.

use super::{
    AirfoilInput, CaseError, CaseFile, ChordMetresInput, OneOrMany, OperatingTable, PitchTableInput,
    RotorTable, SectionInput, TrimModeName, TrimTable,
};
use std::path::Path;

/// One `[section]` of an INI file: its keys (lower case, as pyBEMT's
/// configparser reads them) with their values and lines.
#[derive(Debug, Default)]
struct IniSection {
    name: String,
    keys: Vec<(String, String, usize)>,
}

fn ini_error(key: impl Into<String>, problem: impl Into<String>) -> CaseError {
    CaseError::PyBemt {
        key: key.into(),
        problem: problem.into(),
    }
}

/// Parses INI text as configparser does by default: `key = value` or
/// `key: value`, `#` and `;` comment lines, indented lines continuing the
/// value above; a repeated section or key is an error.
fn parse_ini(text: &str) -> Result<Vec<IniSection>, CaseError> {
    let mut sections: Vec<IniSection> = Vec::new();
    for (i, raw) in text.trim_start_matches('\u{feff}').lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim_end();
        let trimmed = line.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with(';') {
            continue;
        }
        let at = || format!("line {line_no}");
        if let Some(name) = trimmed.strip_prefix('[') {
            let name = name
                .strip_suffix(']')
                .ok_or_else(|| ini_error(at(), format!("section header `{trimmed}` has no closing ]")))?
                .trim()
                .to_string();
            if sections.iter().any(|s| s.name == name) {
                return Err(ini_error(at(), format!("section [{name}] given twice")));
            }
            sections.push(IniSection { name, keys: vec![] });
            continue;
        }
        let Some(section) = sections.last_mut() else {
            return Err(ini_error(at(), format!("`{trimmed}` before any [section]")));
        };
        if line.starts_with([' ', '\t'])
            && let Some(last) = section.keys.last_mut()
        {
            last.1.push(' ');
            last.1.push_str(trimmed);
            continue;
        }
        let split = trimmed
            .find(['=', ':'])
            .ok_or_else(|| ini_error(at(), format!("`{trimmed}` is not `key = value`")))?;
        let key = trimmed[..split].trim().to_lowercase();
        let value = trimmed[split + 1..].trim().to_string();
        if section.keys.iter().any(|(k, _, _)| *k == key) {
            return Err(ini_error(format!("[{}] {key}", section.name), "given twice"));
        }
        section.keys.push((key, value, line_no));
    }
    Ok(sections)
}

/// The keys of one section, taken one by one; what is left over is
/// refused by [`Keys::finish`].
struct Keys<'a> {
    section: &'a str,
    keys: Vec<(String, String, usize)>,
}

impl<'a> Keys<'a> {
    fn of(sections: &'a [IniSection], name: &'a str) -> Result<Self, CaseError> {
        let s = sections
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| ini_error(format!("[{name}]"), "missing section"))?;
        Ok(Self {
            section: name,
            keys: s.keys.clone(),
        })
    }

    fn field(&self, key: &str) -> String {
        format!("[{}] {key}", self.section)
    }

    fn take(&mut self, key: &str) -> Option<String> {
        let i = self.keys.iter().position(|(k, _, _)| k == key)?;
        Some(self.keys.remove(i).1)
    }

    fn text(&mut self, key: &str) -> Result<String, CaseError> {
        self.take(key)
            .ok_or_else(|| ini_error(self.field(key), "missing"))
    }

    fn number(&mut self, key: &str) -> Result<Option<f64>, CaseError> {
        let Some(v) = self.take(key) else { return Ok(None) };
        let x: f64 = v
            .parse()
            .map_err(|_| ini_error(self.field(key), format!("not a number: `{v}`")))?;
        if !x.is_finite() {
            return Err(ini_error(self.field(key), format!("must be finite, got {v}")));
        }
        Ok(Some(x))
    }

    fn required(&mut self, key: &str) -> Result<f64, CaseError> {
        self.number(key)?
            .ok_or_else(|| ini_error(self.field(key), "missing"))
    }

    fn list(&mut self, key: &str) -> Result<Vec<f64>, CaseError> {
        let field = self.field(key);
        self.text(key)?
            .split_whitespace()
            .map(|v| {
                v.parse::<f64>()
                    .map_err(|_| ini_error(field.clone(), format!("not a number: `{v}`")))
            })
            .collect()
    }

    fn boolean(&mut self, key: &str) -> Result<Option<bool>, CaseError> {
        let Some(v) = self.take(key) else { return Ok(None) };
        match v.to_lowercase().as_str() {
            "1" | "yes" | "true" | "on" => Ok(Some(true)),
            "0" | "no" | "false" | "off" => Ok(Some(false)),
            _ => Err(ini_error(self.field(key), format!("not a boolean: `{v}`"))),
        }
    }

    /// Refuses the keys not taken: `why` says what the tool does instead.
    fn finish(self, why: impl Fn(&str) -> String) -> Result<(), CaseError> {
        match self.keys.first() {
            None => Ok(()),
            Some((k, _, line)) => Err(ini_error(format!("[{}] {k} (line {line})", self.section), why(k))),
        }
    }
}

/// The lower rotor's speed `[case] rpm2`, which must be positive.
fn lower_speed(rpm2: f64) -> Result<f64, CaseError> {
    if !(rpm2 > 0.0) {
        return Err(ini_error("[case] rpm2", format!("must be > 0, got {rpm2}")));
    }
    Ok(rpm2)
}

/// A section's polar file: `<name>.dat` beside the case file, else in
/// `airfoils/` beside it.
fn polar_file(dir: Option<&Path>, name: &str) -> String {
    let file = format!("{name}.dat");
    let beside = dir.map_or_else(|| Path::new(&file).to_path_buf(), |d| d.join(&file));
    let in_airfoils = dir.map_or_else(
        || Path::new("airfoils").join(&file),
        |d| d.join("airfoils").join(&file),
    );
    if !beside.exists() && in_airfoils.exists() {
        format!("airfoils/{file}")
    } else {
        file
    }
}

/// The polar sections of a blade: each airfoil from the midpoint between
/// its first radius and the radius before (the first from the root), r/R.
fn airfoil_sections(names: &[&str], radius_m: &[f64], radius: f64, dir: Option<&Path>) -> AirfoilInput {
    let mut sections: Vec<SectionInput> = Vec::new();
    for (i, name) in names.iter().enumerate() {
        if i > 0 && names[i - 1] == *name {
            continue;
        }
        let r_from = if i == 0 {
            0.0
        } else {
            super::length_by_radius(0.5 * (radius_m[i - 1] + radius_m[i]), radius)
        };
        sections.push(SectionInput {
            r_from,
            file: polar_file(dir, name),
            cd_add: None,
        });
    }
    AirfoilInput::Sections { sections }
}

/// One `[rotor]` or `[rotor2]` as a rotor table (lengths by `radius`, the
/// first rotor's, in m), with its diameter; `twist` (degrees) is added to
/// every pitch, as pyBEMT's `[case] twist` does.
fn rotor_table(
    sections: &[IniSection],
    name: &str,
    radius: Option<f64>,
    twist: f64,
    dir: Option<&Path>,
) -> Result<(RotorTable, f64), CaseError> {
    let mut k = Keys::of(sections, name)?;
    let blades_text = k.text("nblades")?;
    let blades: usize = blades_text
        .parse()
        .map_err(|_| ini_error(k.field("nblades"), format!("not a whole number: `{blades_text}`")))?;
    let diameter = k.required("diameter")?;
    if !(diameter > 0.0) {
        return Err(ini_error(
            k.field("diameter"),
            format!("must be > 0, got {diameter}"),
        ));
    }
    let radius = radius.unwrap_or(0.5 * diameter);
    let hub = k.required("radius_hub")?;
    let section_text = k.text("section")?;
    let names: Vec<&str> = section_text.split_whitespace().collect();
    let (r_m, chord, pitch) = (k.list("radius")?, k.list("chord")?, k.list("pitch")?);
    for (key, len) in [
        ("radius", r_m.len()),
        ("chord", chord.len()),
        ("pitch", pitch.len()),
    ] {
        if len != names.len() {
            return Err(ini_error(
                k.field(key),
                format!("{len} values for {} sections", names.len()),
            ));
        }
    }
    if names.is_empty() {
        return Err(ini_error(k.field("section"), "needs at least one section"));
    }
    k.finish(|key| match key {
        "dr" => "section widths are not read: the tool integrates over its own equal stations, \
                 interpolating the chord and pitch tables between these radii; remove dr"
            .into(),
        _ => "not a pyBEMT rotor key the tool reads (nblades, diameter, radius_hub, section, radius, chord, pitch)"
            .into(),
    })?;
    let table = RotorTable {
        blades: Some(blades),
        root_cutout: Some(super::length_by_radius(hub, radius)),
        airfoil: Some(airfoil_sections(&names, &r_m, radius, dir)),
        chord_m: Some(ChordMetresInput::Table {
            r_m: r_m.clone(),
            c_m: chord,
        }),
        pitch_deg: Some(PitchTableInput::Metres {
            r_m,
            deg: pitch.iter().map(|p| p + twist).collect(),
        }),
        ..RotorTable::default()
    };
    Ok((table, diameter))
}

/// Refuses the sections the tool has no counterpart for, by name.
fn refuse_unread_sections(sections: &[IniSection]) -> Result<(), CaseError> {
    for s in sections {
        match s.name.as_str() {
            "case" | "rotor" | "rotor2" | "fluid" => {}
            "turbine" => {
                return Err(ini_error(
                    "[turbine]",
                    "turbine mode is not read: the tool solves rotors in hover and climb",
                ));
            }
            "solver" => {
                let key = s.keys.first().map_or(String::new(), |k| format!(" {}", k.0));
                return Err(ini_error(
                    format!("[solver]{key}"),
                    "pyBEMT's solver settings are not read: the tool solves each station's inflow by its own \
                     method and couples the rotors by its [coupling] model; remove [solver]",
                ));
            }
            other => {
                return Err(ini_error(
                    format!("[{other}]"),
                    "not a pyBEMT section (case, rotor, rotor2, fluid)",
                ));
            }
        }
    }
    Ok(())
}

/// A pyBEMT case file (`.ini` text) as a case: the coaxial pair of
/// `[rotor]` (upper) and `[rotor2]` (lower) at fixed pitch (`mode =
/// "collectives"`, each blade at its pitch table plus `[case] twist` /
/// `twist2`), `[case] rpm` and `rpm2` (each rotor's own speed), separation `dz` (m),
/// climb speed `v_inf` (m/s) as λ_c = v_inf / ΩR, `[fluid] rho` and `mu`.
/// Polar files are looked up relative to `dir`, the file's folder.
pub fn from_pybemt_ini(text: &str, dir: Option<&Path>) -> Result<CaseFile, CaseError> {
    let sections = parse_ini(text)?;
    refuse_unread_sections(&sections)?;
    let mut case = Keys::of(&sections, "case")?;
    let rpm = case.required("rpm")?;
    if !(rpm > 0.0) {
        return Err(ini_error("[case] rpm", format!("must be > 0, got {rpm}")));
    }
    let v_inf = case.number("v_inf")?.unwrap_or(0.0);
    if v_inf < 0.0 {
        return Err(ini_error(
            "[case] v_inf",
            format!("must be ≥ 0 (hover or climb), got {v_inf}"),
        ));
    }
    if case.boolean("coaxial")? != Some(true) {
        return Err(ini_error(
            "[case] coaxial",
            "the tool reads coaxial cases: set coaxial = True with a [rotor2] and dz, rpm2",
        ));
    }
    let rpm2 = lower_speed(case.required("rpm2")?)?;
    let dz = case.required("dz")?;
    let twist = [
        case.number("twist")?.unwrap_or(0.0),
        case.number("twist2")?.unwrap_or(0.0),
    ];
    case.finish(|_| {
        "not a pyBEMT [case] key the tool reads (v_inf, rpm, coaxial, rpm2, dz, twist, twist2)".into()
    })?;
    let (upper, diameter) = rotor_table(&sections, "rotor", None, twist[0], dir)?;
    let radius = 0.5 * diameter;
    let (mut lower, diameter2) = rotor_table(&sections, "rotor2", Some(radius), twist[1], dir)?;
    if diameter2 != diameter {
        lower.tip_radius = Some(diameter2 / diameter);
    }
    let mut fluid = Keys::of(&sections, "fluid")?;
    let (rho, mu) = (fluid.required("rho")?, fluid.required("mu")?);
    fluid.finish(|_| "not a pyBEMT [fluid] key the tool reads (rho, mu)".into())?;
    let tip_speed = super::tip_speed_from_rpm(rpm, radius);
    Ok(CaseFile {
        name: Some("pybemt".into()),
        description: Some(format!(
            "pyBEMT case: fixed pitch at {rpm} and {rpm2} RPM, dz = {dz} m"
        )),
        rotor: RotorTable::default(),
        upper: Some(upper),
        lower: Some(lower),
        coupling: Default::default(),
        operating: OperatingTable {
            ct: None,
            thrust_n: None,
            z_over_d: None,
            separation_m: Some(OneOrMany::One(dz)),
            climb_ratio: (v_inf != 0.0).then(|| super::climb_ratio_from_speed(v_inf, tip_speed)),
            radius_m: None,
            tip_speed_m_s: None,
            diameter_m: Some(diameter),
            rpm: Some(OneOrMany::One(rpm)),
            rpm_lower: (rpm2 != rpm).then_some(OneOrMany::One(rpm2)),
            speed_ratio: None,
            density_kg_m3: Some(rho),
            viscosity_pa_s: Some(mu),
        },
        trim: Some(TrimTable {
            mode: Some(TrimModeName::Collectives),
            ..TrimTable::default()
        }),
        solver: None,
    })
}
