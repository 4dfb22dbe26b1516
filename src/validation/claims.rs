//! The paper's claims about the Ramasamy rotor (the text of its Figs.
//! 9-19), each checked against the built-in case.

use crate::error::SolveError;
use crate::solve::{CoaxialTrim, SolverSettings, Sweep};
use serde::{Deserialize, Serialize};

/// One of the paper's claims about the Ramasamy rotor, and what the model
/// gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Claim {
    /// The paper's figure.
    pub figure: &'static str,
    /// What the paper says.
    pub paper: &'static str,
    /// What the model gives (numbers).
    pub model: String,
    /// Whether the model reproduces it.
    pub holds: bool,
}

/// Separations of the claims sweep.
const CLAIM_Z: [f64; 12] = [0.02, 0.04, 0.08, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1.0, 1.25, 1.5];

/// Where dC_T/dr of the lower rotor first exceeds the upper's, outboard of
/// r = 0.5 (`None` if it never does).
fn crossing(t: &CoaxialTrim<f64>) -> Option<f64> {
    let (u, l) = (&t.solution.upper_sections, &t.solution.lower_sections);
    u.r.iter()
        .zip(u.dct_dr.iter().zip(&l.dct_dr))
        .find(|(r, (a, b))| **r > 0.5 && b > a)
        .map(|(r, _)| *r)
}

/// The points the claims read: the sweeps at C_T = 0.014 (`hi`) and 0.007
/// (`lo`) over [`CLAIM_Z`], and `hi`'s points at Z/d = 0.02, 1.5, 1.0 and 0.5.
struct ClaimPoints {
    hi: Sweep<f64>,
    lo: Sweep<f64>,
    near: CoaxialTrim<f64>,
    far: CoaxialTrim<f64>,
    mid: CoaxialTrim<f64>,
    half: CoaxialTrim<f64>,
}

/// The sweep's point at separation `z`.
fn need(sw: &Sweep<f64>, z: f64) -> Result<CoaxialTrim<f64>, SolveError> {
    sw.points
        .iter()
        .find(|p| p.solution.z_over_d == z)
        .cloned()
        .ok_or_else(|| SolveError::NonFinite {
            what: format!("claims sweep point Z/d = {z}"),
            sweeps: 0,
        })
}

/// An undefined value as NaN (so that every comparison with it fails).
fn f(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// The smallest and largest of `pick` over the sweep's points.
fn range(sw: &Sweep<f64>, pick: &dyn Fn(&CoaxialTrim<f64>) -> f64) -> (f64, f64) {
    sw.points
        .iter()
        .map(pick)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// Figs. 9-11: wake contraction, figures of merit and thrust ratio.
fn merit_and_thrust_claims(p: &ClaimPoints) -> Vec<Claim> {
    let (near, far, mid, half) = (&p.near, &p.far, &p.mid, &p.half);
    let mut c = Vec::new();
    let (su, sl) = (&near.solution, &far.solution);
    c.push(Claim {
        figure: "9",
        paper: "K_u converges to 0.78 at large separation",
        model: format!("K_u = {:.4} at Z/d = 1.5, {:.4} at 0.02", sl.ku, su.ku),
        holds: (sl.ku - 0.78).abs() < 1e-3,
    });
    c.push(Claim {
        figure: "10",
        paper: "upper FM decreases as the separation goes to zero",
        model: format!(
            "FM_u = {:.3} at Z/d = 1.5, {:.3} at 0.02",
            f(sl.upper.fm),
            f(su.upper.fm)
        ),
        holds: f(su.upper.fm) < f(sl.upper.fm),
    });
    c.push(Claim {
        figure: "10",
        paper: "lower FM much lower than upper, constant except a slight increase near zero separation",
        model: format!(
            "FM_l = {:.3} (1.5), {:.3} (0.5), {:.3} (0.02); FM_u = {:.3} at 1.5",
            f(sl.lower.fm),
            f(half.solution.lower.fm),
            f(su.lower.fm),
            f(sl.upper.fm)
        ),
        holds: f(sl.lower.fm) < 0.8 * f(sl.upper.fm) && f(su.lower.fm) >= f(sl.lower.fm),
    });
    c.push(Claim {
        figure: "10",
        paper: "upper FM converges to the isolated rotor's for Z/d > 0.5",
        model: format!(
            "FM_u = {:.3} at Z/d = 1.0; isolated rotor at C_T/2: {:.3}",
            f(mid.solution.upper.fm),
            f(mid.reference.fm_half_thrust)
        ),
        holds: (f(mid.solution.upper.fm) - f(mid.reference.fm_half_thrust)).abs() < 0.03,
    });
    c.push(Claim {
        figure: "11",
        paper: "lower carries about 70 % of the upper thrust beyond Z/d = 0.5 (the paper's prediction about 77 %)",
        model: format!("C_Tl/C_Tu = {:.3} at Z/d = 1.0", f(mid.solution.thrust_ratio)),
        holds: (f(mid.solution.thrust_ratio) - 0.7).abs() < 0.1,
    });
    c.push(Claim {
        figure: "11",
        paper: "the thrust ratio rises towards 1 as the separation goes to zero",
        model: format!("C_Tl/C_Tu = {:.3} at Z/d = 0.02", f(su.thrust_ratio)),
        holds: f(su.thrust_ratio) > 0.9,
    });
    c
}

/// Figs. 12-13: powers and collectives.
fn power_and_collective_claims(p: &ClaimPoints) -> Vec<Claim> {
    let (near, far, mid) = (&p.near, &p.far, &p.mid);
    let su = &near.solution;
    let sl = &far.solution;
    let mut c = Vec::new();
    let (pu0, pu1) = range(&p.hi, &|p| p.solution.upper.cp_profile);
    let (pl0, pl1) = range(&p.hi, &|p| p.solution.lower.cp_profile);
    c.push(Claim {
        figure: "12",
        paper: "profile powers stay constant over the separation range",
        model: format!(
            "C_P0 upper {:.3e}…{:.3e}, lower {:.3e}…{:.3e}",
            pu0, pu1, pl0, pl1
        ),
        holds: (pu1 - pu0) / pu1 < 0.05 && (pl1 - pl0) / pl1 < 0.05,
    });
    let pi = |t: &CoaxialTrim<f64>| t.solution.upper.cp_induced + t.solution.lower.cp_induced;
    c.push(Claim {
        figure: "12",
        paper: "induced powers increase as the separation decreases",
        model: format!(
            "C_Pi total {:.4e} at Z/d = 1.5, {:.4e} at 0.02",
            pi(far),
            pi(near)
        ),
        holds: pi(near) > pi(far),
    });
    let dtheta = mid.solution.lower.collective_deg - mid.solution.upper.collective_deg;
    c.push(Claim {
        figure: "13",
        paper: "the lower collective is about 1° above the upper beyond Z/d = 0.5",
        model: format!("θ_l − θ_u = {dtheta:.2}° at Z/d = 1.0"),
        holds: (dtheta - 1.0).abs() < 0.5,
    });
    let dnear = su.lower.collective_deg - su.upper.collective_deg;
    c.push(Claim {
        figure: "13",
        paper: "as the separation decreases both collectives increase and reach the same value",
        model: format!(
            "θ_u {:.2}° → {:.2}°, θ_l {:.2}° → {:.2}° (Z/d 1.5 → 0.02); difference {dnear:.2}° at 0.02",
            sl.upper.collective_deg,
            su.upper.collective_deg,
            sl.lower.collective_deg,
            su.lower.collective_deg
        ),
        holds: su.upper.collective_deg > sl.upper.collective_deg
            && su.lower.collective_deg > sl.lower.collective_deg
            && dnear.abs() < 0.3,
    });
    c
}

/// Figs. 14-15: the loss and interference factors.
fn loss_claims(p: &ClaimPoints) -> Vec<Claim> {
    let (near, far) = (&p.near, &p.far);
    let mut c = Vec::new();
    let ks = |t: &CoaxialTrim<f64>| f(t.losses.kappa_sep);
    c.push(Claim {
        figure: "14a",
        paper: "κ_sep < 1 at large separation (coaxial better than a 2N_b-blade rotor)",
        model: format!("κ_sep = {:.3} at Z/d = 1.5", ks(far)),
        holds: ks(far) < 1.0,
    });
    c.push(Claim {
        figure: "14a",
        paper: "κ_sep approaches 1 (slightly above) at zero separation",
        model: format!("κ_sep = {:.3} at Z/d = 0.02", ks(near)),
        holds: (ks(near) - 1.0).abs() < 0.1,
    });
    let (ki0, ki1) = range(&p.hi, &|p| f(p.losses.kappa_int));
    c.push(Claim {
        figure: "14b",
        paper: "κ_int: 20-30 % more induced power than two rotors in one plane",
        model: format!("κ_int {ki0:.3} … {ki1:.3}"),
        holds: ki0 > 1.15 && ki1 < 1.35,
    });
    c.push(Claim {
        figure: "14b",
        paper: "κ_int increases as the separation decreases",
        model: format!(
            "κ_int = {:.3} at Z/d = 1.5, {:.3} at 0.02",
            f(far.losses.kappa_int),
            f(near.losses.kappa_int)
        ),
        holds: f(near.losses.kappa_int) > f(far.losses.kappa_int),
    });
    let (kuf, klf) = (f(far.losses.kappa_upper), f(far.losses.kappa_lower));
    c.push(Claim {
        figure: "15",
        paper: "κ_l is about 60 % higher than κ_u at large separation",
        model: format!(
            "κ_u = {kuf:.3}, κ_l = {klf:.3} at Z/d = 1.5 (ratio {:.2})",
            klf / kuf
        ),
        holds: (klf / kuf - 1.6).abs() < 0.2,
    });
    c.push(Claim {
        figure: "15",
        paper: "κ_u rises rapidly as the separation decreases",
        model: format!("κ_u = {kuf:.3} at 1.5, {:.3} at 0.02", f(near.losses.kappa_upper)),
        holds: f(near.losses.kappa_upper) > 1.1 * kuf,
    });
    c.push(Claim {
        figure: "15",
        paper: "κ_l decreases slightly as the separation decreases",
        model: format!("κ_l = {klf:.3} at 1.5, {:.3} at 0.02", f(near.losses.kappa_lower)),
        holds: f(near.losses.kappa_lower) < klf && f(near.losses.kappa_lower) > 0.8 * klf,
    });
    c
}

/// Figs. 16-17: where the lower rotor loads more, and the thrust ratio at
/// C_T = 0.007.
fn radial_and_low_thrust_claims(p: &ClaimPoints) -> Result<Vec<Claim>, SolveError> {
    let half = &p.half;
    let mut c = Vec::new();
    for z in [0.08, 0.15] {
        let t = need(&p.hi, z)?;
        let x = crossing(&t);
        c.push(Claim {
            figure: "16",
            paper: "at Z/d = 0.08 and 0.15 the upper rotor loads more up to r ≈ 0.8, the lower beyond",
            model: format!(
                "Z/d = {z}: lower dC_T/dr first exceeds upper at r = {}",
                x.map(|r| format!("{r:.3}")).unwrap_or("never".into())
            ),
            holds: x.is_some_and(|r| (r - 0.8).abs() < 0.08),
        });
    }
    let x = crossing(half);
    c.push(Claim {
        figure: "16",
        paper: "at Z/d = 0.5 the upper rotor loads more over the whole blade",
        model: format!(
            "Z/d = 0.5: lower exceeds upper at r = {}",
            x.map(|r| format!("{r:.3}")).unwrap_or("never".into())
        ),
        holds: x.is_none(),
    });
    let m7 = need(&p.lo, 1.0)?;
    c.push(Claim {
        figure: "17",
        paper: "at C_T = 0.007 the lower rotor carries about 70 % beyond Z/d = 0.5 and approaches the upper below",
        model: format!("C_Tl/C_Tu = {:.3} at Z/d = 1.0, {:.3} at 0.02", f(m7.solution.thrust_ratio), f(need(&p.lo, 0.02)?.solution.thrust_ratio)),
        holds: (f(m7.solution.thrust_ratio) - 0.7).abs() < 0.1,
    });
    Ok(c)
}

/// The paper's claims for the Ramasamy rotor (its Figs. 9-19 text) against
/// the built-in case.
pub fn ramasamy_claims() -> Result<Vec<Claim>, SolveError> {
    let pair = crate::cases::ramasamy::<f64>(50)?;
    let s = SolverSettings::default();
    let hi = pair.sweep(0.014, 0.0, &CLAIM_Z, &s)?;
    let lo = pair.sweep(0.007, 0.0, &CLAIM_Z, &s)?;
    let (near, far, mid) = (need(&hi, 0.02)?, need(&hi, 1.5)?, need(&hi, 1.0)?);
    let half = need(&hi, 0.5)?;
    let p = ClaimPoints {
        hi,
        lo,
        near,
        far,
        mid,
        half,
    };
    let mut c = merit_and_thrust_claims(&p);
    c.extend(power_and_collective_claims(&p));
    c.extend(loss_claims(&p));
    c.extend(radial_and_low_thrust_claims(&p)?);
    Ok(c)
}
