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

/// The T-Motor pair's measured rows: (lower, upper) thrust and power at
/// each rotor's own RPM (the file's rotor A is the lower one, B the upper).
pub fn tmotor_pair_measurements() -> (Vec<RotorMeasurement>, Vec<RotorMeasurement>) {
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
    (lower, upper)
}

/// The T-Motor pair (`CoaxialRotor`) with coupling `coupling` and its
/// collective (the blades' pitch at 0.75 R), radians.
pub fn tmotor_pair(coupling: CouplingOption, a: f64, b: f64, kt: f64) -> (TmotorPair, f64) {
    let (rotor, theta) = tmotor_rotor(true);
    let pair = CoaxialRotor::new(
        rotor.clone(),
        rotor,
        Landgrebe::default(),
        coupling.model(a, b),
        kt,
    )
    .expect("valid pair");
    (pair, theta)
}

/// The T-Motor pair's type.
pub type TmotorPair = CoaxialRotor<
    f64,
    TabulatedPolar<f64>,
    PrandtlTipLoss,
    Landgrebe<f64>,
    Box<dyn crate::traits::CoaxialCoupling<f64>>,
>;

/// One solved T-Motor pair row: upper C_T, upper C_P, lower C_T, lower C_P.
type PairRow = (f64, f64, f64, f64);

/// The T-Motor pair at fixed pitch (prescribed collectives, no trim) and
/// Z/d = 0.115/0.7112, each measured row at its own two speeds: the lower
/// rotor at Ω_l/Ω_u = RPM_l/RPM_u (0.987 to 1.007 over the rows), the
/// coefficients by the upper rotor's Ω R and made dimensional with the
/// upper rotor's measured RPM. The polars do not depend on the Reynolds
/// number, so only the ratio changes the coefficients.
pub fn tmotor_coaxial(coupling: CouplingOption, a: f64, b: f64, kt: f64) -> [TmotorComparison; 2] {
    let (lower, upper) = tmotor_pair_measurements();
    let z = 0.115 / 0.7112;
    let settings = SolverSettings::default();
    let rows: Vec<Option<PairRow>> = upper
        .iter()
        .zip(&lower)
        .map(|(u, l)| {
            let (pair, theta) = tmotor_pair(coupling, a, b, kt);
            let pair = pair.with_speed_ratio(l.rpm / u.rpm).ok()?;
            let s = pair
                .solve_at_collectives([theta, theta], z, 0.0, &settings)
                .ok()?;
            Some((s.upper.ct, s.upper.cp, s.lower.ct, s.lower.cp))
        })
        .collect();
    let side = |meas: &[RotorMeasurement], pick: fn(&PairRow) -> (f64, f64)| {
        let rows = |which: usize| -> Vec<PointError> {
            meas.iter()
                .zip(&upper)
                .zip(&rows)
                .map(|((m, u), p)| PointError {
                    x: m.rpm,
                    measured: if which == 0 { m.thrust_n } else { m.power_w },
                    predicted: p.as_ref().map(|p| {
                        let (t, w) = dimensional(u, pick(p).0, pick(p).1);
                        if which == 0 { t } else { w }
                    }),
                })
                .collect()
        };
        (rows(0), rows(1))
    };
    let (ut, up) = side(&upper, |p| (p.0, p.1));
    let (lt, lp) = side(&lower, |p| (p.2, p.3));
    [
        TmotorComparison {
            rotor: format!("upper ({})", coupling.name()),
            thrust: ut,
            power: up,
        },
        TmotorComparison {
            rotor: format!("lower ({})", coupling.name()),
            thrust: lt,
            power: lp,
        },
    ]
}

/// One measured row of the T-Motor pair trimmed by speed to its measured
/// total thrust with torque balance: the speeds found against the
/// measured ones.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpeedTrimRow {
    /// Measured upper and lower RPM.
    pub measured_rpm: [f64; 2],
    /// Measured total thrust, N.
    pub thrust_n: f64,
    /// Measured upper and lower torque, N·m (the pair was not flown
    /// torque-balanced: they differ).
    pub measured_torque_n_m: [f64; 2],
    /// The RPMs the speed trim finds (None where it failed).
    pub trimmed_rpm: Option<[f64; 2]>,
    /// The torque of each rotor at the trim, N·m.
    pub trimmed_torque_n_m: Option<f64>,
}

/// The T-Motor pair with coupling `coupling` trimmed by speed
/// ([`crate::solve::trim_by_speeds`]) at fixed pitch to the measured total
/// thrust of each row, from the measured speeds.
pub fn tmotor_speed_trims(coupling: CouplingOption) -> Vec<SpeedTrimRow> {
    let (lower, upper) = tmotor_pair_measurements();
    let torques: Vec<[f64; 2]> = data::TMOTOR_COAX
        .lines()
        .skip(1)
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() == 8).then(|| [v[5], v[2]])
        })
        .collect();
    let settings = SolverSettings::default();
    let z = 0.115 / 0.7112;
    let area = std::f64::consts::PI * TMOTOR_RADIUS * TMOTOR_RADIUS;
    upper
        .iter()
        .zip(&lower)
        .zip(&torques)
        .map(|((u, l), &q)| {
            let thrust = u.thrust_n + l.thrust_n;
            let ct = thrust / (TMOTOR_DENSITY * area * omega_r(u.rpm).powi(2));
            // Hover, polars without a Reynolds number: scale-free.
            let target = crate::solve::SpeedTarget {
                ratio: l.rpm / u.rpm,
                ct_required: ct,
                hold_ratio: false,
                scale_free: true,
            };
            let found = crate::solve::trim_by_speeds(target, |_, s| {
                let (pair, theta) = tmotor_pair(coupling, 0.5, 0.12, 0.78);
                let pair = pair.with_speed_ratio(s).map_err(|e| e.to_string())?;
                pair.solve_at_collectives([theta, theta], z, 0.0, &settings)
                    .map_err(|e| e.to_string())
            })
            .ok();
            SpeedTrimRow {
                measured_rpm: [u.rpm, l.rpm],
                thrust_n: thrust,
                measured_torque_n_m: q,
                trimmed_rpm: found
                    .as_ref()
                    .map(|(r, _)| [u.rpm * r.speeds[0], l.rpm * r.speeds[1]]),
                trimmed_torque_n_m: found.as_ref().map(|(r, s)| {
                    let v = omega_r(u.rpm * r.speeds[0]);
                    s.upper.cp * TMOTOR_DENSITY * area * v.powi(3) / (v / TMOTOR_RADIUS)
                }),
            }
        })
        .collect()
}
