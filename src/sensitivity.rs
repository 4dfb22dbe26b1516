//! Exact sensitivities of a trimmed point (feature `derivatives`).
//!
//! The trim is differentiated as a converged solution, by the implicit
//! function theorem: with F(θ, p) = 0 the trim equations (torque balance and
//! total thrust) and Y(θ, p) the outputs, dθ/dp = −(∂F/∂θ)⁻¹ ∂F/∂p and
//! dY/dp = ∂Y/∂p + ∂Y/∂θ dθ/dp. The partial derivatives come from the
//! coupled solve at the trimmed collectives run in dual numbers (one solve
//! per seeded direction), converged to rounding: the tangent of that
//! fixed-point iteration converges to the implicit derivative of the
//! coupling's fixed point.

use crate::case::CaseFile;
#[cfg(test)]
use crate::case::{AirfoilInput, ChordInput, TwistInput};
use crate::error::{InputError, SolveError};
use crate::inflow::PaperCoupling;
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist,
};
use crate::solve::SolverSettings;
use crate::wake::Landgrebe;
use num_dual::Dual64;
use serde::{Deserialize, Serialize};

/// A parameter to differentiate with respect to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Parameter {
    /// Separation Z/d.
    ZOverD,
    /// Required total thrust C_T,req.
    CtRequired,
    /// Lower-on-upper constant A of eq. 18.
    A,
    /// Upper-on-lower constant B of eq. 19.
    B,
    /// Far-wake contraction K_t.
    Kt,
    /// A factor on every chord of both rotors (at 1).
    ChordScale,
    /// Linear twist of both rotors, degrees per unit r.
    TwistDeg,
    /// Root cutout of both rotors.
    RootCutout,
    /// Lift slope of both rotors' linear polar.
    LiftSlope,
    /// c_d's d_0.
    Cd0,
    /// c_d's d_1.
    Cd1,
    /// c_d's d_2.
    Cd2,
}

impl Parameter {
    /// Every parameter.
    pub const ALL: [Parameter; 12] = [
        Self::ZOverD,
        Self::CtRequired,
        Self::A,
        Self::B,
        Self::Kt,
        Self::ChordScale,
        Self::TwistDeg,
        Self::RootCutout,
        Self::LiftSlope,
        Self::Cd0,
        Self::Cd1,
        Self::Cd2,
    ];
    /// Its name in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::ZOverD => "z_over_d",
            Self::CtRequired => "ct_required",
            Self::A => "a",
            Self::B => "b",
            Self::Kt => "kt",
            Self::ChordScale => "chord_scale",
            Self::TwistDeg => "twist_deg",
            Self::RootCutout => "root_cutout",
            Self::LiftSlope => "lift_slope",
            Self::Cd0 => "cd0",
            Self::Cd1 => "cd1",
            Self::Cd2 => "cd2",
        }
    }
}

/// The outputs differentiated: total C_P, each rotor's C_T and collective
/// (degrees), and the coaxial FM of eq. 23.
pub const OUTPUTS: [&str; 6] = [
    "cp",
    "ct_upper",
    "ct_lower",
    "theta_upper_deg",
    "theta_lower_deg",
    "fm_coax_eq23",
];

/// d(output)/d(parameter) for each output (rows, in `OUTPUTS` order) and
/// parameter (columns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sensitivities {
    /// Parameters, in column order.
    pub parameters: Vec<Parameter>,
    /// `rows[o][k]` = d output o / d parameter k; outputs: C_P (total),
    /// C_Tu, C_Tl, θ_u (deg), θ_l (deg), FM by eq. 23.
    pub rows: Vec<Vec<f64>>,
}

impl Sensitivities {
    /// As nested maps, output → parameter → derivative (the JSON form).
    pub fn by_name(&self) -> std::collections::BTreeMap<String, std::collections::BTreeMap<String, f64>> {
        OUTPUTS
            .iter()
            .zip(&self.rows)
            .map(|(o, row)| {
                (
                    o.to_string(),
                    self.parameters
                        .iter()
                        .zip(row)
                        .map(|(p, v)| (p.name().to_string(), *v))
                        .collect(),
                )
            })
            .collect()
    }

    /// d `output` / d `parameter`.
    pub fn get(&self, output: &str, parameter: Parameter) -> Option<f64> {
        let o = OUTPUTS.iter().position(|n| *n == output)?;
        let k = self.parameters.iter().position(|p| *p == parameter)?;
        self.rows.get(o)?.get(k).copied()
    }
}

/// The values of a case that the parametric model is built from.
struct Values {
    spec: [RotorSpec<f64>; 2],
    polar: [LinearPolar<f64>; 2],
    coupling: PaperCoupling<f64>,
    kt: f64,
}

fn values(file: &CaseFile) -> Result<Values, InputError> {
    use crate::case::{CouplingChoice, PolarChoice, TipLossChoice, WakeChoice};
    let case = file.build().map_err(|e| InputError::new("case", e.to_string()))?;
    let coupling = match (case.coaxial.coupling, case.coaxial.wake) {
        (CouplingChoice::Paper(c), WakeChoice::Landgrebe(_)) => c,
        _ => {
            return Err(InputError::new(
                "coupling",
                "sensitivities need the paper's coupling and the Landgrebe wake",
            ));
        }
    };
    let linear = |m: &RotorModel<f64, PolarChoice, TipLossChoice>, which: &str| match (m.polars(), m.tip_loss)
    {
        ([PolarChoice::Linear(p)], TipLossChoice::Prandtl) => Ok(*p),
        _ => Err(InputError::new(
            format!("{which}.airfoil"),
            "sensitivities need one linear polar and Prandtl tip loss",
        )),
    };
    Ok(Values {
        spec: [
            case.coaxial.upper.geometry().spec().clone(),
            case.coaxial.lower.geometry().spec().clone(),
        ],
        polar: [
            linear(&case.coaxial.upper, "upper")?,
            linear(&case.coaxial.lower, "lower")?,
        ],
        coupling,
        kt: case.coaxial.far_wake_contraction(),
    })
}

fn seed(v: f64, on: bool) -> Dual64 {
    if on {
        Dual64::from_re(v).derivative()
    } else {
        Dual64::from_re(v)
    }
}

type DualPair =
    CoaxialRotor<Dual64, LinearPolar<Dual64>, PrandtlTipLoss, Landgrebe<Dual64>, PaperCoupling<Dual64>>;

/// The pair in dual numbers with parameter `p` seeded (or none).
fn dual_pair(v: &Values, p: Option<Parameter>) -> Result<DualPair, InputError> {
    let on = |q: Parameter| p == Some(q);
    let rotor = |i: usize| -> Result<RotorModel<Dual64, LinearPolar<Dual64>, PrandtlTipLoss>, InputError> {
        let s = &v.spec[i];
        let scale = seed(1.0, on(Parameter::ChordScale));
        let chord = match &s.chord {
            Chord::Constant(c) => Chord::Constant(Dual64::from_re(*c) * scale),
            Chord::Linear { root, tip } => Chord::Linear {
                root: Dual64::from_re(*root) * scale,
                tip: Dual64::from_re(*tip) * scale,
            },
            Chord::Table { r, chord } => Chord::Table {
                r: r.iter().map(|x| Dual64::from_re(*x)).collect(),
                chord: chord.iter().map(|c| Dual64::from_re(*c) * scale).collect(),
            },
        };
        let twist = match &s.twist {
            Twist::Linear(t) => Twist::Linear(seed(*t, on(Parameter::TwistDeg))),
            _ => return Err(InputError::new("twist_deg", "sensitivities need a linear twist")),
        };
        let spec = RotorSpec {
            blades: s.blades,
            root_cutout: seed(s.root_cutout, on(Parameter::RootCutout)),
            tip_radius: Dual64::from_re(s.tip_radius),
            chord,
            twist,
            stations: s.stations,
        };
        let pl = &v.polar[i];
        let polar = LinearPolar {
            lift_slope: seed(pl.lift_slope, on(Parameter::LiftSlope)),
            drag: [
                seed(pl.drag[0], on(Parameter::Cd0)),
                seed(pl.drag[1], on(Parameter::Cd1)),
                seed(pl.drag[2], on(Parameter::Cd2)),
            ],
        };
        Ok(RotorModel::new(RotorGeometry::new(spec)?, polar, PrandtlTipLoss))
    };
    let coupling = PaperCoupling {
        lower_on_upper: seed(v.coupling.lower_on_upper, on(Parameter::A)),
        upper_on_lower: seed(v.coupling.upper_on_lower, on(Parameter::B)),
        upper_prefactor: v.coupling.upper_prefactor,
    };
    CoaxialRotor::new(
        rotor(0)?,
        rotor(1)?,
        Landgrebe::default(),
        coupling,
        seed(v.kt, on(Parameter::Kt)),
    )
}

/// (F₁, F₂, C_P, C_Tu, C_Tl, FM) tangents at the collectives, for one seed.
fn tangents(
    pair: &DualPair,
    theta: [Dual64; 2],
    z: Dual64,
    climb: f64,
    ct_req: Dual64,
) -> Result<[f64; 6], SolveError> {
    let mut s = SolverSettings::<Dual64>::default();
    s.coupling.ct = Dual64::from_re(0.0);
    s.coupling.cp = Dual64::from_re(0.0);
    s.coupling.max_sweeps = 5000;
    // The tangent of the coupling iteration itself: no Newton fallback,
    // whose dense LU runs in f64 and would drop the dual parts.
    s.method = crate::solve::CoaxialMethod::Nested;
    let sol = pair.solve_at_collectives(theta, z, Dual64::from_re(climb), &s)?;
    let (u, l) = (&sol.upper, &sol.lower);
    let fm = sol.fm_coax_eq23.map(|fm| fm.eps).unwrap_or(0.0);
    Ok([
        (u.cp - l.cp).eps,
        (u.ct + l.ct - ct_req).eps,
        (u.cp + l.cp).eps,
        u.ct.eps,
        l.ct.eps,
        fm,
    ])
}

/// Sensitivities of the case's point (torque-balance trim at `ct`, `z_over_d`)
/// with respect to `parameters`, for a case with the paper's coupling, the
/// Landgrebe wake, Prandtl tip loss, linear polars and linear twist.
pub fn trimmed_point(
    file: &CaseFile,
    ct: f64,
    z_over_d: f64,
    parameters: &[Parameter],
) -> Result<Sensitivities, SolveError> {
    let v = values(file)?;
    let case = file.build().map_err(|e| InputError::new("case", e.to_string()))?;
    let mut settings = case.settings;
    settings.coupling.ct = 0.0;
    settings.coupling.cp = 0.0;
    settings.coupling.max_sweeps = 5000;
    settings.trim.tolerance = 1e-13;
    let t = case.coaxial.trim(ct, z_over_d, case.climb_ratio, &settings)?;
    let theta = [
        t.solution.upper.collective_deg.to_radians(),
        t.solution.lower.collective_deg.to_radians(),
    ];
    let climb = case.climb_ratio;
    let plain = dual_pair(&v, None)?;
    let d = |x: f64| Dual64::from_re(x);
    // ∂/∂θ_u and ∂/∂θ_l at fixed parameters.
    let gu = tangents(
        &plain,
        [seed(theta[0], true), d(theta[1])],
        d(z_over_d),
        climb,
        d(ct),
    )?;
    let gl = tangents(
        &plain,
        [d(theta[0]), seed(theta[1], true)],
        d(z_over_d),
        climb,
        d(ct),
    )?;
    let j = [[gu[0], gl[0]], [gu[1], gl[1]]];
    let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
    if !(det.abs() > 0.0) || !det.is_finite() {
        return Err(SolveError::NonFinite {
            what: "trim Jacobian (singular)".into(),
            sweeps: 0,
        });
    }
    let mut rows = vec![vec![0.0; parameters.len()]; 6];
    for (k, &p) in parameters.iter().enumerate() {
        let gp = match p {
            Parameter::CtRequired => [0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
            Parameter::ZOverD => tangents(
                &plain,
                [d(theta[0]), d(theta[1])],
                seed(z_over_d, true),
                climb,
                d(ct),
            )?,
            _ => tangents(
                &dual_pair(&v, Some(p))?,
                [d(theta[0]), d(theta[1])],
                d(z_over_d),
                climb,
                d(ct),
            )?,
        };
        // dθ/dp = −J⁻¹ ∂F/∂p.
        let dtu = -(j[1][1] * gp[0] - j[0][1] * gp[1]) / det;
        let dtl = -(-j[1][0] * gp[0] + j[0][0] * gp[1]) / det;
        for (o, row) in [2usize, 3, 4, 5].into_iter().zip([0usize, 1, 2, 5]) {
            rows[row][k] = gp[o] + gu[o] * dtu + gl[o] * dtl;
        }
        rows[3][k] = dtu.to_degrees();
        rows[4][k] = dtl.to_degrees();
    }
    Ok(Sensitivities {
        parameters: parameters.to_vec(),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_sensitivity_agrees_with_central_differences() {
        let file = crate::case::builtin("ramasamy").unwrap();
        let (ct, z) = (0.014, 0.25);
        let sens = trimmed_point(&file, ct, z, &Parameter::ALL).unwrap();
        // Central differences of the f64 trim, converged to rounding.
        let outputs = |f: &CaseFile, ct: f64, z: f64| -> [f64; 6] {
            let case = f.build().unwrap();
            let mut s = case.settings;
            s.coupling.ct = 0.0;
            s.coupling.cp = 0.0;
            s.coupling.max_sweeps = 5000;
            s.trim.tolerance = 1e-13;
            let t = case.coaxial.trim(ct, z, case.climb_ratio, &s).unwrap();
            let (u, l) = (&t.solution.upper, &t.solution.lower);
            [
                u.cp + l.cp,
                u.ct,
                l.ct,
                u.collective_deg,
                l.collective_deg,
                t.solution.fm_coax_eq23.unwrap(),
            ]
        };
        let edit = |p: Parameter, h: f64| -> (CaseFile, f64, f64) {
            let mut f = file.clone();
            let (mut c, mut zz) = (ct, z);
            let air = f.rotor.airfoil.as_mut().unwrap();
            let AirfoilInput::Linear { lift_slope, cd, .. } = air else {
                panic!()
            };
            match p {
                Parameter::ZOverD => zz += h,
                Parameter::CtRequired => c += h,
                Parameter::A => f.coupling.a = Some(f.coupling.a.unwrap() + h),
                Parameter::B => f.coupling.b = Some(f.coupling.b.unwrap() + h),
                Parameter::Kt => f.coupling.kt = Some(f.coupling.kt.unwrap() + h),
                Parameter::ChordScale => {
                    let Some(ChordInput::Constant(ch)) = f.rotor.chord.as_mut() else {
                        panic!()
                    };
                    *ch *= 1.0 + h;
                }
                Parameter::TwistDeg => f.rotor.twist_deg = Some(TwistInput::Linear(h)),
                Parameter::RootCutout => f.rotor.root_cutout = Some(f.rotor.root_cutout.unwrap() + h),
                Parameter::LiftSlope => *lift_slope += h,
                Parameter::Cd0 => cd[0] += h,
                Parameter::Cd1 => cd[1] += h,
                Parameter::Cd2 => cd[2] += h,
            }
            (f, c, zz)
        };
        let steps = [
            1e-4, 1e-6, 1e-4, 1e-4, 1e-5, 1e-5, 1e-3, 1e-5, 1e-4, 1e-5, 1e-5, 1e-5,
        ];
        let mut worst: f64 = 0.0;
        for (k, &p) in Parameter::ALL.iter().enumerate() {
            let h = steps[k];
            let (fp, cp, zp) = edit(p, h);
            let (fm, cm, zm) = edit(p, -h);
            let (a, b) = (outputs(&fp, cp, zp), outputs(&fm, cm, zm));
            for o in 0..6 {
                let fd = (a[o] - b[o]) / (2.0 * h);
                let ad = sens.rows[o][k];
                // Relative 1e-6, with a floor at the central difference's own
                // noise (outputs converged to about 1e-12 relative, over 2h)
                // for derivatives that vanish (e.g. d C_Tu / d c_d0: equal
                // drag on equal rotors leaves the torque balance in place).
                let err = (ad - fd).abs();
                let noise = 1e-12 * a[o].abs().max(b[o].abs()) / h;
                assert!(
                    err <= 1e-6 * fd.abs().max(ad.abs()) + noise,
                    "d {} / d {}: exact {ad:e}, central difference {fd:e}",
                    OUTPUTS[o],
                    p.name()
                );
                if fd.abs() > 1e-6 {
                    worst = worst.max(err / fd.abs());
                }
            }
        }
        println!("worst relative difference {worst:e}");
    }
}
