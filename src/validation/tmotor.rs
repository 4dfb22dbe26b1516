//! The T-Motor 28-inch pair: fixed pitch, GOE polars, each rotor's
//! thrust and power against RPM.

use super::{CouplingOption, PointError, data};
use crate::models::{
    Chord, CoaxialRotor, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, TabulatedPolar, Twist,
};
use crate::solve::SolverSettings;
use crate::wake::Landgrebe;
use serde::{Deserialize, Serialize};

/// T-Motor 28-inch rotor radius, m.
pub const TMOTOR_RADIUS: f64 = 0.7112 / 2.0;
/// Air density of the T-Motor tests, kg/m³.
pub const TMOTOR_DENSITY: f64 = 1.225;

type TmotorRotor = RotorModel<f64, TabulatedPolar<f64>, PrandtlTipLoss>;

/// The T-Motor blade of `tmotor28_coaxial.ini` (`coaxial`) or `tmotor28.ini`:
/// chord and pitch tables at r = 0.1 … 0.9 R, GOE 450 inboard of 0.75 R
/// and GOE 408 outboard (and NACA 4412 inboard of 0.25 R on the single
/// rotor); hub 0.07 m (coaxial) or 0.03 m. Returns the rotor and its
/// collective (the table's pitch at 0.75 R), radians.
pub fn tmotor_rotor(coaxial: bool) -> (TmotorRotor, f64) {
    let r: Vec<f64> = (1..=9).map(|i| i as f64 / 10.0).collect();
    let chord = [0.031, 0.056, 0.07, 0.07, 0.065, 0.058, 0.05, 0.043, 0.034].map(|c| c / TMOTOR_RADIUS);
    let pitch = [0.0, 19.6, 17.9, 14.4, 11.6, 9.7, 8.4, 7.2, 6.7];
    let (r, chord, pitch) = if coaxial {
        (r, chord.to_vec(), pitch.to_vec())
    } else {
        (r[1..].to_vec(), chord[1..].to_vec(), pitch[1..].to_vec())
    };
    let hub = if coaxial { 0.07 } else { 0.03 };
    let geometry = RotorGeometry::new(RotorSpec {
        blades: 2,
        root_cutout: hub / TMOTOR_RADIUS,
        tip_radius: 1.0,
        chord: Chord::Table { r: r.clone(), chord },
        twist: Twist::Table {
            r: r.clone(),
            deg: pitch.clone(),
        },
        stations: 50,
    })
    .expect("valid geometry");
    let polar = |t: &str| TabulatedPolar::parse(t).expect("the shipped polars parse");
    let mut sections = vec![(0.0, polar(data::GOE450)), (0.75, polar(data::GOE408))];
    if !coaxial {
        sections.insert(0, (0.0, polar(data::NACA4412)));
        sections[1].0 = 0.25;
    }
    let rotor = RotorModel::with_sections(geometry, sections, PrandtlTipLoss).expect("valid sections");
    let collective = crate::models::grid::interp_held(&r, &pitch, 0.75).to_radians();
    (rotor, collective)
}

/// A T-Motor measurement: one rotor's RPM, thrust and power.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RotorMeasurement {
    /// RPM.
    pub rpm: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Power, W.
    pub power_w: f64,
}

/// T-Motor comparison rows for one rotor: thrust and power against RPM.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TmotorComparison {
    /// Which rotor.
    pub rotor: String,
    /// Thrust, N.
    pub thrust: Vec<PointError>,
    /// Power, W.
    pub power: Vec<PointError>,
}

fn omega_r(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0 * TMOTOR_RADIUS
}

fn dimensional(m: &RotorMeasurement, ct: f64, cp: f64) -> (f64, f64) {
    let area = std::f64::consts::PI * TMOTOR_RADIUS * TMOTOR_RADIUS;
    let v = omega_r(m.rpm);
    (
        ct * TMOTOR_DENSITY * area * v * v,
        cp * TMOTOR_DENSITY * area * v * v * v,
    )
}

fn compare(name: &str, meas: &[RotorMeasurement], ct: Option<f64>, cp: Option<f64>) -> TmotorComparison {
    let rows = |pick: fn(&RotorMeasurement) -> f64, which: usize| {
        meas.iter()
            .map(|m| PointError {
                x: m.rpm,
                measured: pick(m),
                predicted: ct.zip(cp).map(|(t, p)| {
                    let d = dimensional(m, t, p);
                    if which == 0 { d.0 } else { d.1 }
                }),
            })
            .collect()
    };
    TmotorComparison {
        rotor: name.into(),
        thrust: rows(|m| m.thrust_n, 0),
        power: rows(|m| m.power_w, 1),
    }
}

/// The single T-Motor rotor (fixed pitch): C_T and C_P do not depend on RPM
/// in this model (no Reynolds dependence), so thrust ∝ RPM², power ∝ RPM³.
pub fn tmotor_single() -> TmotorComparison {
    let meas: Vec<RotorMeasurement> = data::TMOTOR_SINGLE
        .lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(';').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() >= 6).then(|| RotorMeasurement {
                rpm: v[0],
                thrust_n: v[3],
                power_w: v[5],
            })
        })
        .collect();
    let (rotor, theta) = tmotor_rotor(false);
    let sol = rotor.solve_isolated(theta, 0.0, &SolverSettings::default()).ok();
    compare(
        "isolated rotor",
        &meas,
        sol.as_ref().map(|s| s.performance.ct),
        sol.as_ref().map(|s| s.performance.cp),
    )
}

/// The T-Motor pair at fixed pitch (prescribed collectives, no trim) and
/// Z/d = 0.115/0.7112. The model is solved once in nondimensional form,
/// which assumes both rotors at the same tip speed; each rotor's thrust and
/// power are then made dimensional with its own measured RPM. The two RPMs
/// differ by about 1 % (the upper runs faster), a tip-speed mismatch the
/// nondimensional coupling leaves out.
pub fn tmotor_coaxial(coupling: CouplingOption, a: f64, b: f64, kt: f64) -> [TmotorComparison; 2] {
    let mut lower = vec![];
    let mut upper = vec![];
    for l in data::TMOTOR_COAX.lines().skip(1) {
        let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
        if v.len() == 8 {
            lower.push(RotorMeasurement {
                rpm: v[0],
                thrust_n: v[1],
                power_w: v[3],
            });
            upper.push(RotorMeasurement {
                rpm: v[7],
                thrust_n: v[4],
                power_w: v[6],
            });
        }
    }
    let (rotor, theta) = tmotor_rotor(true);
    let pair = CoaxialRotor::new(
        rotor.clone(),
        rotor,
        Landgrebe::default(),
        coupling.model(a, b),
        kt,
    )
    .expect("valid pair");
    let sol = pair
        .solve_at_collectives([theta, theta], 0.115 / 0.7112, 0.0, &SolverSettings::default())
        .ok();
    let pick = |up: bool| {
        sol.as_ref().map(|s| {
            if up {
                (s.upper.ct, s.upper.cp)
            } else {
                (s.lower.ct, s.lower.cp)
            }
        })
    };
    [
        compare(
            &format!("upper ({})", coupling.name()),
            &upper,
            pick(true).map(|p| p.0),
            pick(true).map(|p| p.1),
        ),
        compare(
            &format!("lower ({})", coupling.name()),
            &lower,
            pick(false).map(|p| p.0),
            pick(false).map(|p| p.1),
        ),
    ]
}
