//! A built case: its models, operating points and settings, and the
//! solves it runs (a point, a sweep, the isolated rotor).

use super::{CaseCoaxial, CaseFile};
use crate::checks::finite;
use crate::error::InputError;
use crate::formulation::TrimTarget;
use crate::solve::SolverSettings;
use serde::{Deserialize, Serialize};

/// How a case's points are solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TrimMode {
    /// Trimmed to a target at each C_T.
    Trim(TrimTarget<f64>),
    /// Prescribed collectives, radians.
    Collectives([f64; 2]),
    /// Fixed pitch (collectives in radians) trimmed by the rotors' speeds
    /// ([`Case::trim_speeds`]): both speeds to torque balance and thrust,
    /// or (`hold_ratio`) one scale on both to the thrust.
    Speeds {
        /// [upper, lower] collectives, radians.
        collectives: [f64; 2],
        /// Whether the speed ratio is held (`mode = "speed"`).
        hold_ratio: bool,
    },
}

impl TrimMode {
    /// The fixed-pitch trim mode `mode` at `collectives` (radians): none, or
    /// by the speeds.
    pub(super) fn fixed_pitch(mode: super::TrimModeName, collectives: [f64; 2]) -> Self {
        use super::TrimModeName::{Speed, Speeds};
        match mode {
            Speeds | Speed => Self::Speeds {
                collectives,
                hold_ratio: mode == Speed,
            },
            _ => Self::Collectives(collectives),
        }
    }
}

/// The error of a solve that a speed trim cannot serve: its speeds are
/// outputs, so its points come with their own case ([`Case::trim_speeds`]).
fn speed_trim_elsewhere() -> crate::SolveError {
    InputError::new(
        "trim.mode",
        "a trim by speed finds each point's own speeds: solve it by Case::trim_speeds (one point) or Case::sweep_speeds (the separations at one thrust)",
    )
    .into()
}

/// Dimensional reference quantities, when the case gives them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Dimensions {
    /// Radius, m.
    pub radius_m: f64,
    /// Tip speed, m/s.
    pub tip_speed_m_s: f64,
    /// Density, kg/m³.
    pub density_kg_m3: f64,
    /// Dynamic viscosity, Pa s (for station Reynolds numbers).
    pub viscosity_pa_s: f64,
}

impl Dimensions {
    /// The Reynolds number of a section at r (by R) with chord c (by R):
    /// ρ (ΩR r) (c R) / μ; the inflow's share of the local speed is left out.
    pub fn reynolds(&self, r: f64, chord: f64) -> f64 {
        self.density_kg_m3 * self.tip_speed_m_s * r * chord * self.radius_m / self.viscosity_pa_s
    }

    /// Thrust in newtons for a C_T.
    pub fn thrust_n(&self, ct: f64) -> f64 {
        ct * self.density_kg_m3 * std::f64::consts::PI * self.radius_m.powi(2) * self.tip_speed_m_s.powi(2)
    }
    /// Power in watts for a C_P.
    pub fn power_w(&self, cp: f64) -> f64 {
        cp * self.density_kg_m3 * std::f64::consts::PI * self.radius_m.powi(2) * self.tip_speed_m_s.powi(3)
    }
    /// Torque in N·m for a C_Q (= C_P): Q = C_Q ρ π R² (ΩR)² R.
    pub fn torque_n_m(&self, cq: f64) -> f64 {
        self.power_w(cq) / self.omega_rad_s()
    }
    /// Torque in N·m of a rotor at `speed_ratio` times the reference speed
    /// with power coefficient `cp` (by the reference Ω R): Q = P/(s Ω).
    pub fn torque_at_speed_n_m(&self, cp: f64, speed_ratio: f64) -> f64 {
        self.power_w(cp) / (self.omega_rad_s() * speed_ratio)
    }
    /// Rotational speed Ω = ΩR / R, rad/s.
    pub fn omega_rad_s(&self) -> f64 {
        self.tip_speed_m_s / self.radius_m
    }
    /// Rotational speed in revolutions per minute.
    pub fn rpm(&self) -> f64 {
        self.omega_rad_s() * 60.0 / std::f64::consts::TAU
    }
    /// One rotor's disk area π R², m².
    pub fn disk_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.radius_m.powi(2)
    }
    /// Disk loading T / (π R²) in N/m² for a C_T (one rotor's thrust over
    /// one disk; for the pair, the total thrust over one disk, the
    /// footprint of a coaxial rotor).
    pub fn disk_loading_n_m2(&self, ct: f64) -> f64 {
        self.thrust_n(ct) / self.disk_area_m2()
    }
    /// Thrust in grams-force (T / g₀, g₀ = 9.80665 m/s²), for the scale a
    /// drone designer weighs with.
    pub fn thrust_gf(&self, ct: f64) -> f64 {
        self.thrust_n(ct) / 9.80665e-3
    }
}

/// Power loading T / P in N/W (None where the power is not positive).
pub fn power_loading_n_w(thrust_n: f64, power_w: f64) -> Option<f64> {
    (power_w > 0.0).then(|| thrust_n / power_w)
}

/// A case ready to run.
#[derive(Debug, Clone)]
pub struct Case {
    /// Name for reports.
    pub name: String,
    /// The pair.
    pub coaxial: CaseCoaxial,
    /// Required thrusts.
    pub ct: Vec<f64>,
    /// Separations.
    pub z_over_d: Vec<f64>,
    /// Climb ratio.
    pub climb_ratio: f64,
    /// Dimensional quantities, if given.
    pub dimensions: Option<Dimensions>,
    /// Trim mode.
    pub trim: TrimMode,
    /// Solver settings.
    pub settings: SolverSettings<f64>,
    /// The file it came from (normalised).
    pub file: CaseFile,
}

impl Case {
    /// The coupling model this case runs, as a case file names it (its
    /// `[coupling] model`, or [`super::DEFAULT_COUPLING`]'s without one).
    pub fn coupling_name(&self) -> &'static str {
        self.file.coupling.model.unwrap_or(super::DEFAULT_COUPLING).key()
    }

    /// The upper rotor alone at a collective (degrees) or trimmed to a
    /// thrust. Exactly one of the two must be given.
    pub fn single(
        &self,
        pitch_deg: Option<f64>,
        ct: Option<f64>,
    ) -> Result<crate::solve::IsolatedSolution<f64>, crate::SolveError> {
        let rotor = &self.coaxial.upper;
        Ok(match (pitch_deg, ct) {
            (Some(p), None) => {
                finite("pitch_deg", p)?;
                rotor.solve_isolated(p.to_radians(), self.climb_ratio, &self.settings)?
            }
            (None, Some(t)) => rotor.trim_isolated(t, self.climb_ratio, &self.settings)?,
            _ => {
                return Err(InputError::new("pitch_deg", "give exactly one of pitch_deg and ct").into());
            }
        })
    }

    /// Every sweep of the case: its Z/d list at each of its C_T
    /// ([`Case::thrusts`]).
    pub fn sweeps(&self) -> Result<Vec<crate::solve::Sweep<f64>>, crate::SolveError> {
        self.thrusts()
            .into_iter()
            .map(|ct| self.sweep(ct, |_, _| {}))
            .collect()
    }

    /// One point: trimmed to `ct` (or at the prescribed collectives, where
    /// `ct` is ignored) at separation `z_over_d`.
    pub fn point(&self, ct: f64, z_over_d: f64) -> Result<crate::solve::CoaxialTrim<f64>, crate::SolveError> {
        match self.trim {
            TrimMode::Trim(target) => {
                self.coaxial
                    .trim_to(target, ct, z_over_d, self.climb_ratio, &self.settings)
            }
            TrimMode::Collectives(c) => {
                self.coaxial
                    .at_collectives(c, z_over_d, self.climb_ratio, &self.settings)
            }
            TrimMode::Speeds { .. } => Err(speed_trim_elsewhere()),
        }
    }

    /// The case's Z/d list at one C_T, calling `observe` after each point.
    pub fn sweep(
        &self,
        ct: f64,
        observe: impl FnMut(usize, bool),
    ) -> Result<crate::solve::Sweep<f64>, crate::SolveError> {
        match self.trim {
            TrimMode::Trim(target) => self.coaxial.sweep_observed(
                target,
                ct,
                self.climb_ratio,
                &self.z_over_d,
                &self.settings,
                observe,
            ),
            TrimMode::Speeds { .. } => Err(speed_trim_elsewhere()),
            TrimMode::Collectives(c) => {
                let mut observe = observe;
                let mut sweep = crate::solve::Sweep {
                    ct_required: ct,
                    climb_ratio: self.climb_ratio,
                    points: vec![],
                    failures: vec![],
                };
                for (i, &z) in self.z_over_d.iter().enumerate() {
                    match self
                        .coaxial
                        .at_collectives(c, z, self.climb_ratio, &self.settings)
                    {
                        Ok(p) => {
                            observe(i, true);
                            sweep.points.push(p);
                        }
                        Err(e) => {
                            observe(i, false);
                            sweep.failures.push(crate::solve::SweepFailure {
                                z_over_d: z,
                                error: e.to_string(),
                            });
                        }
                    }
                }
                Ok(sweep)
            }
        }
    }

    /// The C_T values to run: the case's list, or one entry (ignored) with
    /// prescribed collectives.
    pub fn thrusts(&self) -> Vec<f64> {
        match self.trim {
            TrimMode::Trim(_) | TrimMode::Speeds { .. } => self.ct.clone(),
            TrimMode::Collectives(_) => vec![self.ct[0]],
        }
    }
}
