//! The parameters a trimmed point is differentiated with respect to: their
//! names, which apply to a case, their values, and a case file set to
//! another value of one (the design variables of an optimization, and the
//! central differences the tests check against).

use crate::case::{
    AirfoilInput, Case, CaseFile, ChordInput, CouplingChoice, PolarChoice, RotorTable, TwistInput,
    WakeChoice, WakeChoiceInput,
};
use crate::error::InputError;
use crate::models::{Chord, Twist};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Which rotor a geometry parameter belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Which {
    /// The upper rotor.
    Upper,
    /// The lower rotor.
    Lower,
}

impl Which {
    /// `upper` or `lower`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Upper => "upper",
            Self::Lower => "lower",
        }
    }
}

/// One rotor's geometry parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Geometry {
    /// A factor on every chord of the rotor (1 for the case as given).
    ChordScale,
    /// Taper ratio c_tip/c_root of a constant or linear chord, at the same
    /// mean chord (c_root + c_tip)/2 (so at the same solidity to first
    /// order in a constant-chord blade; 1 for a constant chord).
    Taper,
    /// Linear twist θ_tw, degrees per unit r.
    TwistDeg,
    /// Root cutout r_root (by R).
    RootCutout,
    /// Tip radius (by the upper rotor's R): the lower rotor's only.
    TipRadius,
}

impl Geometry {
    fn name(self) -> &'static str {
        match self {
            Self::ChordScale => "chord_scale",
            Self::Taper => "taper",
            Self::TwistDeg => "twist_deg",
            Self::RootCutout => "root_cutout",
            Self::TipRadius => "tip_radius",
        }
    }
    const ALL: [Geometry; 5] = [
        Self::ChordScale,
        Self::Taper,
        Self::TwistDeg,
        Self::RootCutout,
        Self::TipRadius,
    ];
}

/// A parameter to differentiate with respect to. In JSON and Python, by
/// its [`Parameter::name`]: `ct_required`, `z_over_d`, `climb_ratio`, `speed_ratio`,
/// `upper.chord_scale` … `lower.tip_radius`, `a`, `b`, `kt`,
/// `wake_constant`, `lift_slope`, `cd0`, `cd1`, `cd2`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Parameter {
    /// Required total thrust C_T,req.
    CtRequired,
    /// Separation Z/d.
    ZOverD,
    /// Climb inflow ratio λ_c.
    ClimbRatio,
    /// The lower rotor's speed over the upper's, Ω_l/Ω_u (`speed_ratio`).
    SpeedRatio,
    /// One rotor's geometry.
    Rotor(Which, Geometry),
    /// The paper coupling's lower-on-upper constant (`a`, eq. 18).
    A,
    /// The paper coupling's upper-on-lower constant (`b`, eq. 19).
    B,
    /// Far-wake contraction K_t.
    Kt,
    /// The constant contraction K_u of `wake = { constant = .. }`.
    WakeConstant,
    /// Lift slope of every linear polar (both rotors).
    LiftSlope,
    /// c_d's d_0 of every linear polar.
    Cd0,
    /// c_d's d_1.
    Cd1,
    /// c_d's d_2.
    Cd2,
}

impl Parameter {
    /// Every parameter, in the order of [`Parameter::applicable`].
    pub fn all() -> Vec<Parameter> {
        let mut v = vec![Self::CtRequired, Self::ZOverD, Self::ClimbRatio, Self::SpeedRatio];
        for w in [Which::Upper, Which::Lower] {
            for g in Geometry::ALL {
                if !(w == Which::Upper && g == Geometry::TipRadius) {
                    v.push(Self::Rotor(w, g));
                }
            }
        }
        v.extend([
            Self::A,
            Self::B,
            Self::Kt,
            Self::WakeConstant,
            Self::LiftSlope,
            Self::Cd0,
            Self::Cd1,
            Self::Cd2,
        ]);
        v
    }

    /// Its name in JSON and Python.
    pub fn name(self) -> String {
        match self {
            Self::CtRequired => "ct_required".into(),
            Self::ZOverD => "z_over_d".into(),
            Self::ClimbRatio => "climb_ratio".into(),
            Self::SpeedRatio => "speed_ratio".into(),
            Self::Rotor(w, g) => format!("{}.{}", w.name(), g.name()),
            Self::A => "a".into(),
            Self::B => "b".into(),
            Self::Kt => "kt".into(),
            Self::WakeConstant => "wake_constant".into(),
            Self::LiftSlope => "lift_slope".into(),
            Self::Cd0 => "cd0".into(),
            Self::Cd1 => "cd1".into(),
            Self::Cd2 => "cd2".into(),
        }
    }

    /// The parameter of a name; an error naming the known ones.
    pub fn from_name(name: &str) -> Result<Parameter, InputError> {
        Self::all().into_iter().find(|p| p.name() == name).ok_or_else(|| {
            let known: Vec<String> = Self::all().iter().map(|p| p.name()).collect();
            InputError::new(
                "sensitivities",
                format!("unknown parameter `{name}`; known: {}", known.join(", ")),
            )
        })
    }

    /// Whether this parameter moves the isolated reference rotors (the
    /// upper rotor's own geometry and polar, C_T,req and λ_c): the others
    /// leave the loss factors' references where they are.
    pub(super) fn moves_reference(self) -> bool {
        matches!(
            self,
            Self::CtRequired
                | Self::ClimbRatio
                | Self::Rotor(Which::Upper, _)
                | Self::LiftSlope
                | Self::Cd0
                | Self::Cd1
                | Self::Cd2
        )
    }

    /// Why this parameter does not apply to `case`, or `None` when it does.
    pub fn not_applicable(self, case: &Case) -> Option<String> {
        let pair = &case.coaxial;
        let reynolds = |w: Which| crate::case::follows_reynolds(&case.file, w == Which::Lower);
        let linear_polars = pair
            .upper
            .polars()
            .iter()
            .chain(pair.lower.polars())
            .all(|p| matches!(p, PolarChoice::Linear(_)));
        match self {
            Self::Rotor(w, g) => {
                let rotor = match w {
                    Which::Upper => &pair.upper,
                    Which::Lower => &pair.lower,
                };
                let spec = rotor.geometry().spec();
                if reynolds(w) {
                    return Some(
                        "the rotor's polars depend on the station Reynolds number (interpolated tables or \
                         the drag scaling n, Re_ref), which moves with its geometry; geometry sensitivities \
                         would hold them fixed and are not offered"
                            .into(),
                    );
                }
                match g {
                    Geometry::Taper if taper_of(&spec.chord).is_none() => {
                        Some("a taper ratio needs a constant or linear chord".into())
                    }
                    Geometry::TwistDeg if !matches!(spec.twist, Twist::Linear(_)) => {
                        Some("needs a linear twist".into())
                    }
                    Geometry::TipRadius if w == Which::Upper => {
                        Some("the upper rotor's tip radius is the reference radius R".into())
                    }
                    _ => None,
                }
            }
            Self::SpeedRatio if reynolds(Which::Lower) => Some(
                "the lower rotor's polars depend on its station Reynolds numbers, which move with its speed; \
                 a speed sensitivity would hold them fixed and is not offered"
                    .into(),
            ),
            Self::A | Self::B if !matches!(pair.coupling, CouplingChoice::Paper(_)) => {
                Some("only the paper's coupling has the constants a and b".into())
            }
            Self::WakeConstant if !matches!(pair.wake, WakeChoice::Constant(_)) => {
                Some("only the constant wake model has a wake constant".into())
            }
            Self::LiftSlope | Self::Cd0 | Self::Cd1 | Self::Cd2 if !linear_polars => {
                Some("polar coefficients need linear polars on both rotors".into())
            }
            Self::LiftSlope | Self::Cd0 | Self::Cd1 | Self::Cd2
                if reynolds(Which::Upper) || reynolds(Which::Lower) =>
            {
                Some(
                    "polar coefficients are not offered with the Reynolds drag scaling (each station's \
                      drag is the case's scaled by its own factor)"
                        .into(),
                )
            }
            _ => None,
        }
    }

    /// Every parameter that applies to `case`.
    pub fn applicable(case: &Case) -> Vec<Parameter> {
        Self::all()
            .into_iter()
            .filter(|p| p.not_applicable(case).is_none())
            .collect()
    }
}

impl Serialize for Parameter {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.name())
    }
}

impl<'de> Deserialize<'de> for Parameter {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        Parameter::from_name(&name).map_err(serde::de::Error::custom)
    }
}

/// A case's operating point and model as the parameters see it: the case
/// file with C_T,req and Z/d (not in the file's lists).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignPoint {
    /// The case file.
    pub file: CaseFile,
    /// Required total thrust C_T,req.
    pub ct_required: f64,
    /// Separation Z/d.
    pub z_over_d: f64,
    /// The folder the case file's polar files are relative to.
    pub dir: Option<std::path::PathBuf>,
}

fn rotor_table(file: &CaseFile, w: Which) -> RotorTable {
    let own = match w {
        Which::Upper => file.upper.as_ref(),
        Which::Lower => file.lower.as_ref(),
    };
    file.rotor.merged_with(own)
}

fn own_table(file: &mut CaseFile, w: Which) -> &mut RotorTable {
    let slot = match w {
        Which::Upper => &mut file.upper,
        Which::Lower => &mut file.lower,
    };
    slot.get_or_insert_with(RotorTable::default)
}

fn chord_of(file: &CaseFile, w: Which) -> Result<ChordInput, InputError> {
    rotor_table(file, w)
        .chord
        .ok_or_else(|| InputError::new(format!("{}.chord", w.name()), "missing"))
}

impl DesignPoint {
    /// The case's first operating point (polar files relative to `dir`).
    pub fn first(case: &Case, dir: Option<&std::path::Path>) -> Self {
        Self {
            ct_required: case.ct[0],
            z_over_d: case.z_over_d[0],
            file: case.file.clone(),
            dir: dir.map(std::path::Path::to_path_buf),
        }
    }

    /// The case this point's file builds.
    pub fn case(&self) -> Result<Case, InputError> {
        self.file
            .build_in(self.dir.as_deref())
            .map_err(|e| InputError::new("case", e.to_string()))
    }

    /// The value of `p` at this point (the chord scale is 1: it scales the
    /// chords as the file gives them).
    pub fn value(&self, p: Parameter) -> Result<f64, InputError> {
        let case = self.case()?;
        if let Some(why) = p.not_applicable(&case) {
            return Err(InputError::new(p.name(), why));
        }
        let pair = &case.coaxial;
        let rotor = |w: Which| match w {
            Which::Upper => &pair.upper,
            Which::Lower => &pair.lower,
        };
        let linear = || match pair.upper.polars().first() {
            Some(PolarChoice::Linear(l)) => Ok(*l),
            _ => Err(InputError::new(p.name(), "needs a linear polar")),
        };
        Ok(match p {
            Parameter::CtRequired => self.ct_required,
            Parameter::ZOverD => self.z_over_d,
            Parameter::ClimbRatio => case.climb_ratio,
            Parameter::SpeedRatio => pair.speed_ratio(),
            Parameter::Rotor(w, g) => {
                let spec = rotor(w).geometry().spec();
                match g {
                    Geometry::ChordScale => 1.0,
                    Geometry::Taper => taper_of(&spec.chord).unwrap_or(1.0),
                    Geometry::TwistDeg => match spec.twist {
                        Twist::Linear(t) => t,
                        _ => 0.0,
                    },
                    Geometry::RootCutout => spec.root_cutout,
                    Geometry::TipRadius => spec.tip_radius,
                }
            }
            Parameter::A | Parameter::B => match pair.coupling {
                CouplingChoice::Paper(c) if p == Parameter::A => c.lower_on_upper,
                CouplingChoice::Paper(c) => c.upper_on_lower,
                _ => 0.0,
            },
            Parameter::Kt => pair.far_wake_contraction(),
            Parameter::WakeConstant => match pair.wake {
                WakeChoice::Constant(w) => w.0,
                _ => 0.0,
            },
            Parameter::LiftSlope => linear()?.lift_slope,
            Parameter::Cd0 => linear()?.drag[0],
            Parameter::Cd1 => linear()?.drag[1],
            Parameter::Cd2 => linear()?.drag[2],
        })
    }

    /// This point with `p` set to `value` (for the chord scale: every chord
    /// of that rotor multiplied by `value`; for a polar coefficient: every
    /// linear polar's moved by `value` less the upper rotor's).
    pub fn with(&self, p: Parameter, value: f64) -> Result<DesignPoint, InputError> {
        let mut d = self.clone();
        let f = &mut d.file;
        match p {
            Parameter::CtRequired => d.ct_required = value,
            Parameter::ZOverD => d.z_over_d = value,
            Parameter::ClimbRatio => f.operating.climb_ratio = Some(value),
            Parameter::SpeedRatio => {
                f.operating.rpm_lower = None;
                f.operating.speed_ratio = Some(value);
            }
            Parameter::Rotor(w, g) => {
                let chord = chord_of(f, w);
                let t = own_table(f, w);
                match g {
                    Geometry::ChordScale => {
                        t.chord = Some(match chord? {
                            ChordInput::Constant(c) => ChordInput::Constant(c * value),
                            ChordInput::Linear { root, tip } => ChordInput::Linear {
                                root: root * value,
                                tip: tip * value,
                            },
                            ChordInput::Table { r, c } => ChordInput::Table {
                                r,
                                c: c.iter().map(|x| x * value).collect(),
                            },
                        })
                    }
                    Geometry::Taper => {
                        let mean = match chord? {
                            ChordInput::Constant(c) => c,
                            ChordInput::Linear { root, tip } => 0.5 * (root + tip),
                            ChordInput::Table { .. } => {
                                return Err(InputError::new(
                                    p.name(),
                                    "a taper ratio needs a constant or linear chord",
                                ));
                            }
                        };
                        let root = 2.0 * mean / (1.0 + value);
                        t.chord = Some(ChordInput::Linear {
                            root,
                            tip: root * value,
                        });
                    }
                    Geometry::TwistDeg => t.twist_deg = Some(TwistInput::Linear(value)),
                    Geometry::RootCutout => t.root_cutout = Some(value),
                    Geometry::TipRadius => t.tip_radius = Some(value),
                }
            }
            Parameter::A => f.coupling.a = Some(value),
            Parameter::B => f.coupling.b = Some(value),
            Parameter::Kt => f.coupling.kt = Some(value),
            Parameter::WakeConstant => f.coupling.wake = Some(WakeChoiceInput::Constant { constant: value }),
            Parameter::LiftSlope | Parameter::Cd0 | Parameter::Cd1 | Parameter::Cd2 => {
                let delta = value - self.value(p)?;
                let tables = [Some(&mut f.rotor), f.upper.as_mut(), f.lower.as_mut()];
                for table in tables.into_iter().flatten() {
                    if let Some(AirfoilInput::Linear { lift_slope, cd, .. }) = table.airfoil.as_mut() {
                        match p {
                            Parameter::LiftSlope => *lift_slope += delta,
                            Parameter::Cd0 => cd[0] += delta,
                            Parameter::Cd1 => cd[1] += delta,
                            _ => cd[2] += delta,
                        }
                    }
                }
            }
        }
        Ok(d)
    }
}

/// The taper ratio tip/root of a chord distribution (1 for a constant one).
pub(super) fn taper_of(c: &Chord<f64>) -> Option<f64> {
    match c {
        Chord::Constant(_) => Some(1.0),
        Chord::Linear { root, tip } => Some(tip / root),
        Chord::Table { .. } => None,
    }
}
