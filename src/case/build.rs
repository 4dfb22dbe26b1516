//! Building a case: the case file's tables merged, defaulted and checked
//! (every error names its field), and turned into models.

use super::{
    AirfoilInput, Case, CaseError, CaseFile, ChordInput, CouplingChoice, CouplingName, CouplingTable,
    DEFAULT_COUPLING, Dimensions, IdealTwist, PolarChoice, RotorTable, SolverTable, TipLossChoice,
    TipLossName, TrimMode, TrimModeName, TrimSolverName, TrimTable, TwistInput, WakeChoice, WakeChoiceInput,
    WakeName,
};
use crate::checks::{finite, positive};
use crate::error::InputError;
use crate::formulation::TrimTarget;
use crate::formulation::nested::CouplingTolerance;
use crate::inflow::PaperCoupling;
use crate::models::{Chord, CoaxialRotor, LinearPolar, RotorGeometry, RotorModel, RotorSpec, Twist};
use crate::models::{ReynoldsTables, TabulatedPolar, reynolds_drag_factor};
use crate::solve::CoaxialMethod;
use crate::solve::SolverSettings;
use crate::trim::{Broyden, Newton};
use crate::wake::{ConstantContraction, Landgrebe};
use std::path::{Path, PathBuf};

fn required<T>(v: Option<T>, which: &str, key: &str) -> Result<T, InputError> {
    v.ok_or_else(|| {
        InputError::new(
            format!("{which}.{key}"),
            format!("missing: set `{key}` in [rotor] or in [{which}]"),
        )
    })
}

/// The blade of one rotor's merged table (not yet checked).
fn rotor_spec(t: &RotorTable, which: &str) -> Result<RotorSpec<f64>, InputError> {
    let chord = match required(t.chord.clone(), which, "chord")? {
        ChordInput::Constant(c) => Chord::Constant(c),
        ChordInput::Linear { root, tip } => Chord::Linear { root, tip },
        ChordInput::Table { r, c } => Chord::Table { r, chord: c },
    };
    let twist = match t.twist_deg.clone().unwrap_or(TwistInput::Linear(0.0)) {
        TwistInput::Linear(d) => Twist::Linear(d),
        TwistInput::Named(IdealTwist::Ideal) => Twist::Ideal,
        TwistInput::Table { r, deg } => Twist::Table { r, deg },
    };
    Ok(RotorSpec {
        blades: required(t.blades, which, "blades")?,
        root_cutout: required(t.root_cutout, which, "root_cutout")?,
        tip_radius: t.tip_radius.unwrap_or(1.0),
        chord,
        twist,
        stations: t.stations.unwrap_or(50),
    })
}

/// A polar file (relative to `dir`) with `cd_add` added to its c_d;
/// `field` names the airfoil table in errors.
fn table_polar(
    dir: Option<&Path>,
    field: &str,
    file: &str,
    cd_add: Option<f64>,
) -> Result<TabulatedPolar<f64>, CaseError> {
    let path = match dir {
        Some(d) => d.join(file),
        None => PathBuf::from(file),
    };
    let text = super::read_text(&path, "polar file")?;
    let polar = TabulatedPolar::parse(&text).map_err(|error| CaseError::Polar {
        path: path.display().to_string(),
        error,
    })?;
    let add = finite(&format!("{field}.cd_add"), cd_add.unwrap_or(0.0))?;
    Ok(polar.with_added_drag(add))
}

/// One table per station, interpolated at the station's Reynolds number.
fn reynolds_sections(
    (files, reynolds, cd_add): (&[String], Vec<f64>, Option<f64>),
    field: &str,
    dir: Option<&Path>,
    dims: Option<&Dimensions>,
    geometry: &RotorGeometry<f64>,
) -> Result<Vec<(f64, PolarChoice)>, CaseError> {
    let dims = dims.ok_or_else(|| {
        InputError::new(
            format!("{field}.reynolds"),
            "needs operating.radius_m and operating.tip_speed_m_s (for station Reynolds numbers)",
        )
    })?;
    let tables: Vec<TabulatedPolar<f64>> = files
        .iter()
        .map(|file| table_polar(dir, field, file, cd_add))
        .collect::<Result<_, CaseError>>()?;
    let by_re = ReynoldsTables::new(reynolds, tables).map_err(|error| CaseError::Polar {
        path: format!("{field}.files"),
        error,
    })?;
    let grid = geometry.grid();
    Ok(grid
        .r
        .iter()
        .map(|&r| {
            (
                r - 0.5 * grid.dr,
                PolarChoice::Table(by_re.at(dims.reynolds(r, geometry.chord_at(r)))),
            )
        })
        .collect())
}

/// The linear polar with its drag scaled at each station's Reynolds number,
/// c_d (Re/Re_ref)^(−n) ([`reynolds_drag_factor`]): one polar per station.
fn reynolds_scaled_sections(
    polar: LinearPolar<f64>,
    (n, re_ref): (f64, f64),
    field: &str,
    dims: Option<&Dimensions>,
    geometry: &RotorGeometry<f64>,
) -> Result<Vec<(f64, PolarChoice)>, CaseError> {
    finite(&format!("{field}.n"), n)?;
    positive(&format!("{field}.Re_ref"), re_ref)?;
    let dims = dims.ok_or_else(|| {
        InputError::new(
            format!("{field}.n"),
            "needs operating.radius_m and operating.tip_speed_m_s (for station Reynolds numbers)",
        )
    })?;
    let grid = geometry.grid();
    Ok(grid
        .r
        .iter()
        .map(|&r| {
            let factor = reynolds_drag_factor(dims.reynolds(r, geometry.chord_at(r)), re_ref, n);
            (
                r - 0.5 * grid.dr,
                PolarChoice::Linear(polar.with_drag_scaled(factor)),
            )
        })
        .collect())
}

/// The polar sections (start r/R, polar) an airfoil table selects.
fn polar_sections(
    airfoil: AirfoilInput,
    field: &str,
    dir: Option<&Path>,
    dims: Option<&Dimensions>,
    geometry: &RotorGeometry<f64>,
) -> Result<Vec<(f64, PolarChoice)>, CaseError> {
    Ok(match airfoil {
        AirfoilInput::Linear {
            lift_slope,
            cd,
            n,
            re_ref,
        } => {
            let polar = LinearPolar::new(lift_slope, cd).map_err(|e| e.within(field))?;
            match (n, re_ref) {
                (None, None) => vec![(0.0, PolarChoice::Linear(polar))],
                (Some(n), Some(re_ref)) => {
                    reynolds_scaled_sections(polar, (n, re_ref), field, dims, geometry)?
                }
                (Some(_), None) => {
                    return Err(InputError::new(format!("{field}.Re_ref"), "needed with n").into());
                }
                (None, Some(_)) => {
                    return Err(InputError::new(format!("{field}.n"), "needed with Re_ref").into());
                }
            }
        }
        AirfoilInput::Table { file, cd_add } => {
            vec![(0.0, PolarChoice::Table(table_polar(dir, field, &file, cd_add)?))]
        }
        AirfoilInput::Reynolds {
            files,
            reynolds,
            cd_add,
        } => reynolds_sections((&files, reynolds, cd_add), field, dir, dims, geometry)?,
        AirfoilInput::Sections { sections } => sections
            .iter()
            .map(|sec| {
                Ok((
                    sec.r_from,
                    PolarChoice::Table(table_polar(dir, field, &sec.file, sec.cd_add)?),
                ))
            })
            .collect::<Result<_, CaseError>>()?,
    })
}

fn build_rotor(
    t: &RotorTable,
    which: &str,
    dir: Option<&Path>,
    dims: Option<&Dimensions>,
) -> Result<RotorModel<f64, PolarChoice, TipLossChoice>, CaseError> {
    let spec = rotor_spec(t, which)?;
    let geometry = RotorGeometry::new(spec).map_err(|e| e.within(which))?;
    let field = format!("{which}.airfoil");
    let airfoil = required(t.airfoil.clone(), which, "airfoil")?;
    let sections = polar_sections(airfoil, &field, dir, dims, &geometry)?;
    let tip = match t.tip_loss.unwrap_or(TipLossName::Prandtl) {
        TipLossName::Prandtl => TipLossChoice::Prandtl,
        TipLossName::PrandtlTipRoot => TipLossChoice::PrandtlTipRoot,
        TipLossName::None => TipLossChoice::None,
    };
    Ok(RotorModel::with_sections(geometry, sections, tip).map_err(|e| e.within(which))?)
}

fn check_list(field: &str, v: &[f64], min_exclusive: Option<f64>) -> Result<(), InputError> {
    if v.is_empty() {
        return Err(InputError::new(field, "must hold at least one value"));
    }
    for (i, &x) in v.iter().enumerate() {
        let f = if v.len() == 1 {
            field.to_string()
        } else {
            format!("{field}[{i}]")
        };
        finite(&f, x)?;
        match min_exclusive {
            Some(m) if !(x > m) => return Err(InputError::new(f, format!("must be > {m}, got {x}"))),
            None if x < 0.0 => return Err(InputError::new(f, format!("must be ≥ 0, got {x}"))),
            _ => {}
        }
    }
    Ok(())
}

/// The coupling and wake models of `[coupling]` (the paper's constants
/// checked even when another model is chosen).
fn coupling_and_wake(c: &CouplingTable) -> Result<(CouplingChoice, WakeChoice), CaseError> {
    let coupling = PaperCoupling {
        lower_on_upper: c.a.unwrap_or(0.5),
        upper_on_lower: c.b.unwrap_or(0.12),
        upper_prefactor: c.upper_prefactor.unwrap_or_default(),
    };
    coupling.validate()?;
    let coupling = match c.model.unwrap_or(DEFAULT_COUPLING) {
        CouplingName::Paper => CouplingChoice::Paper(coupling),
        CouplingName::Leishman => CouplingChoice::Leishman,
        CouplingName::Independent => CouplingChoice::Independent,
        CouplingName::Coplanar => CouplingChoice::Coplanar,
        CouplingName::Vortex => CouplingChoice::Vortex,
        CouplingName::BiotSavart => CouplingChoice::BiotSavart,
    };
    let wake = match c
        .wake
        .clone()
        .unwrap_or(WakeChoiceInput::Named(WakeName::Landgrebe))
    {
        WakeChoiceInput::Named(WakeName::Landgrebe) => WakeChoice::Landgrebe(Landgrebe::default()),
        WakeChoiceInput::Named(WakeName::Ideal) => WakeChoice::Ideal,
        WakeChoiceInput::Constant { constant } => WakeChoice::Constant(ConstantContraction::new(constant)?),
    };
    Ok((coupling, wake))
}

/// The checked thrust list of `[operating]` (`key`: `ct`, or `thrust_n`
/// whose C_T these are).
fn thrust_list(ct: Vec<f64>, key: &str) -> Result<Vec<f64>, CaseError> {
    let key = format!("operating.{key}");
    check_list(&key, &ct, Some(0.0))?;
    for (i, &x) in ct.iter().enumerate() {
        let field = if ct.len() == 1 {
            key.clone()
        } else {
            format!("{key}[{i}]")
        };
        crate::checks::check_thrust(x).map_err(|e| InputError::new(field, e.problem))?;
    }
    Ok(ct)
}

/// The solver settings of `[solver]` and `[trim] solver`.
fn solver_settings(solver: Option<&SolverTable>, trim: &TrimTable) -> Result<SolverSettings<f64>, CaseError> {
    let mut settings = SolverSettings::<f64>::default();
    if let Some(s) = solver {
        let d = CouplingTolerance::<f64>::default();
        settings.coupling = CouplingTolerance {
            ct: positive(
                "solver.coupling_ct_tolerance",
                s.coupling_ct_tolerance.unwrap_or(d.ct),
            )?,
            cp: positive(
                "solver.coupling_cp_tolerance",
                s.coupling_cp_tolerance.unwrap_or(d.cp),
            )?,
            max_sweeps: s.max_sweeps.unwrap_or(d.max_sweeps).clamp(1, 100_000),
            station_iterations: d.station_iterations,
        };
        let b = Broyden::<f64>::default();
        settings.trim = Broyden {
            tolerance: positive("solver.trim_tolerance", s.trim_tolerance.unwrap_or(b.tolerance))?,
            max_iterations: s.trim_max_iterations.unwrap_or(b.max_iterations).clamp(1, 10_000),
            ..b
        };
        let n = Newton::<f64>::default();
        settings.newton = Newton {
            tolerance: newton_tolerance(s.newton_tolerance.unwrap_or(n.tolerance))?,
            max_iterations: s
                .newton_max_iterations
                .unwrap_or(n.max_iterations)
                .clamp(1, 10_000),
            ..n
        };
    }
    settings.method = match trim.solver {
        None => CoaxialMethod::NewtonThenNested,
        Some(TrimSolverName::Broyden) => CoaxialMethod::NestedThenNewton,
        Some(TrimSolverName::Newton) => CoaxialMethod::Newton,
    };
    Ok(settings)
}

/// The checked `solver.newton_tolerance`: positive, and at most 1e-6 (a
/// looser one stops Newton before its quadratic convergence, where the
/// outputs are not yet a solution of the equations to any useful digit).
fn newton_tolerance(v: f64) -> Result<f64, CaseError> {
    let v = positive("solver.newton_tolerance", v)?;
    if v > 1e-6 {
        return Err(InputError::new(
            "solver.newton_tolerance",
            format!("must be at most 1e-6, got {v}"),
        )
        .into());
    }
    Ok(v)
}

/// The trim mode of `[trim]`.
fn trim_mode(t: &TrimTable) -> Result<TrimMode, CaseError> {
    Ok(match t.mode.unwrap_or(TrimModeName::TorqueBalance) {
        TrimModeName::TorqueBalance => TrimMode::Trim(TrimTarget::TorqueBalance),
        TrimModeName::ThrustRatio => {
            let r = t.thrust_ratio.ok_or_else(|| {
                InputError::new(
                    "trim.thrust_ratio",
                    "missing: needed with mode = \"thrust-ratio\"",
                )
            })?;
            TrimMode::Trim(TrimTarget::ThrustRatio(positive("trim.thrust_ratio", r)?))
        }
        mode @ (TrimModeName::Collectives | TrimModeName::Speeds | TrimModeName::Speed) => {
            let [u, l] = t.collectives_deg.ok_or_else(|| {
                InputError::new(
                    "trim.collectives_deg",
                    "missing: needed at fixed pitch (mode = \"collectives\", \"speeds\" or \"speed\") without pitch_deg tables",
                )
            })?;
            for (f, v) in [("trim.collectives_deg[0]", u), ("trim.collectives_deg[1]", l)] {
                finite(f, v)?;
                if v.abs() > 90.0 {
                    return Err(InputError::new(f, format!("must lie within ±90°, got {v}")).into());
                }
            }
            TrimMode::fixed_pitch(mode, [u.to_radians(), l.to_radians()])
        }
    })
}

/// The tip radii: the upper rotor's radius is the unit of length (so
/// `tip_radius` may be set only for the lower rotor, by the upper's
/// radius), and a lower radius far from the upper's is a misreading (a
/// radius in metres, say), not a coaxial rotor.
fn check_tip_radii(file: &CaseFile) -> Result<(), InputError> {
    const LOWER: (f64, f64) = (0.5, 2.0);
    for (field, t) in [
        ("rotor.tip_radius", Some(&file.rotor)),
        ("upper.tip_radius", file.upper.as_ref()),
    ] {
        if let Some(r) = t.and_then(|t| t.tip_radius)
            && r != 1.0
        {
            return Err(InputError::new(
                field,
                format!(
                    "the upper rotor's radius is the unit of length (tip_radius = 1 by definition), got {r}; \
                     set the radius in metres as operating.radius_m, and a lower rotor of another size as \
                     [lower] tip_radius (its radius by the upper's)"
                ),
            ));
        }
    }
    if let Some(r) = file.lower.as_ref().and_then(|t| t.tip_radius) {
        finite("lower.tip_radius", r)?;
        if !(LOWER.0..=LOWER.1).contains(&r) {
            return Err(InputError::new(
                "lower.tip_radius",
                format!(
                    "must lie within [{}, {}] (the lower rotor's radius by the upper's), got {r}; \
                     a radius in metres goes in operating.radius_m",
                    LOWER.0, LOWER.1
                ),
            ));
        }
    }
    Ok(())
}

impl CaseFile {
    /// Dimensional quantities, when a size (`radius_m` or `diameter_m`)
    /// and a speed (`tip_speed_m_s` or `rpm`) are given.
    fn dimensions(&self) -> Result<Option<Dimensions>, CaseError> {
        let op = &self.operating;
        let one_of =
            |a: (&str, Option<f64>), b: (&str, Option<f64>)| -> Result<Option<(usize, f64)>, InputError> {
                match (a.1, b.1) {
                    (Some(_), Some(_)) => Err(InputError::new(
                        format!("operating.{}", b.0),
                        format!("give either {} or {}, not both", a.0, b.0),
                    )),
                    (Some(x), None) => Ok(Some((0, positive(&format!("operating.{}", a.0), x)?))),
                    (None, Some(x)) => Ok(Some((1, positive(&format!("operating.{}", b.0), x)?))),
                    (None, None) => Ok(None),
                }
            };
        let size = one_of(("radius_m", op.radius_m), ("diameter_m", op.diameter_m))?;
        let rpm = super::physical::one_rpm(op.rpm.as_ref())?;
        let speed = one_of(("tip_speed_m_s", op.tip_speed_m_s), ("rpm", rpm))?;
        let dimensions = match (size, speed) {
            (Some((si, s)), Some((vi, v))) => {
                let radius_m = if si == 0 { s } else { 0.5 * s };
                let tip_speed_m_s = if vi == 0 {
                    v
                } else {
                    super::physical::tip_speed_from_rpm(v, radius_m)
                };
                Some(Dimensions {
                    radius_m,
                    tip_speed_m_s,
                    density_kg_m3: positive("operating.density_kg_m3", op.density_kg_m3.unwrap_or(1.225))?,
                    viscosity_pa_s: positive(
                        "operating.viscosity_pa_s",
                        op.viscosity_pa_s.unwrap_or(1.81e-5),
                    )?,
                })
            }
            (None, None) => None,
            (Some(_), None) => {
                return Err(InputError::new(
                    "operating.tip_speed_m_s",
                    "missing: a rotor size needs a speed (tip_speed_m_s or rpm)",
                )
                .into());
            }
            (None, Some(_)) => {
                return Err(InputError::new(
                    "operating.radius_m",
                    "missing: a rotor speed needs a size (radius_m or diameter_m)",
                )
                .into());
            }
        };
        Ok(dimensions)
    }

    /// Builds and validates the case; polar files are relative to `dir`.
    pub fn build_in(&self, dir: Option<&Path>) -> Result<Case, CaseError> {
        use super::physical;
        let dimensions = self.dimensions()?;
        check_tip_radii(self)?;
        physical::check_one_form(self)?;
        let (upper, upper_pitch) = physical::in_coefficients(
            &self.rotor.merged_with(self.upper.as_ref()),
            "upper",
            dimensions.as_ref(),
        )?;
        let (lower, lower_pitch) = physical::in_coefficients(
            &self.rotor.merged_with(self.lower.as_ref()),
            "lower",
            dimensions.as_ref(),
        )?;
        let speed_ratio = super::speeds::speed_ratio(self)?;
        // The lower rotor's Reynolds numbers at its own speed.
        let lower_dims = dimensions.map(|d| Dimensions {
            tip_speed_m_s: d.tip_speed_m_s * speed_ratio,
            ..d
        });
        let upper = build_rotor(&upper, "upper", dir, dimensions.as_ref())?;
        let lower = build_rotor(&lower, "lower", dir, lower_dims.as_ref())?;
        let (coupling, wake) = coupling_and_wake(&self.coupling)?;
        let coaxial = CoaxialRotor::new(upper, lower, wake, coupling, self.coupling.kt.unwrap_or(0.78))?
            .with_wake_edge(self.coupling.wake_edge.unwrap_or_default())
            .with_speed_ratio(speed_ratio)?;
        let op = &self.operating;
        let t = self.trim.clone().unwrap_or_default();
        if let Some(n) = &op.thrust_n {
            check_list("operating.thrust_n", &n.to_vec(), Some(0.0))?;
        }
        if let Some(z) = &op.separation_m {
            check_list("operating.separation_m", &z.to_vec(), None)?;
        }
        let ct = match physical::thrust_coefficients(self, dimensions.as_ref())? {
            Some(ct) if op.ct.is_some() => thrust_list(ct, "ct")?,
            Some(ct) => thrust_list(ct, "thrust_n")?,
            // At prescribed collectives the thrust is an output.
            None if t.mode == Some(TrimModeName::Collectives) => vec![0.0],
            None => {
                return Err(InputError::new(
                    "operating.ct",
                    "missing: give the total thrust as ct (C_T) or thrust_n (N)",
                )
                .into());
            }
        };
        let z_over_d = physical::separations(self, dimensions.as_ref())?;
        check_list("operating.z_over_d", &z_over_d, None)?;
        let climb_ratio = op.climb_ratio.unwrap_or(0.0);
        finite("operating.climb_ratio", climb_ratio)?;
        if climb_ratio < 0.0 {
            return Err(InputError::new("operating.climb_ratio", "must be ≥ 0 (hover or climb)").into());
        }
        let settings = solver_settings(self.solver.as_ref(), &t)?;
        let trim = match physical::fixed_pitch_from_tables(self, &t, [upper_pitch, lower_pitch])? {
            Some(fixed) => fixed,
            None => trim_mode(&t)?,
        };
        Ok(Case {
            name: self.name.clone().unwrap_or_else(|| "case".into()),
            trim,
            coaxial,
            ct,
            z_over_d,
            climb_ratio,
            dimensions,
            settings,
            file: self.clone(),
        })
    }
}
