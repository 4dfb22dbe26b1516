//! Validity warnings on a case's inputs and a point's loading: a chord,
//! solidity, radius, tip Mach number, disk loading or station Reynolds
//! number outside what rotors have, and a rotor pushing down at a
//! torque-balanced trim. Most catch a unit slip (a chord in metres or
//! inches where c/R is expected, a radius in inches typed as metres).

use crate::case::{AirfoilInput, Case, Dimensions, TrimMode};
use crate::formulation::TrimTarget;
use crate::models::RotorGeometry;
use crate::solve::CoaxialTrim;

/// c/R of rotor blades: from about 0.01 (slender high-aspect-ratio
/// blades, R/c ≈ 100) to 0.5 (the broadest propeller blades); outside,
/// the blade element's strip theory has no rotor to describe.
pub const CHORD_OVER_RADIUS: (f64, f64) = (0.01, 0.5);

/// Thrust-weighted solidity σ = 3 ∫ N_b c/(πR) r² dr: helicopters fly
/// 0.04-0.12, propellers and coaxial drones up to about 0.25; below 0.01
/// or above 0.3 no rotor has been built.
pub const SOLIDITY: (f64, f64) = (0.01, 0.3);

/// Radius R, m: from 0.01 (the smallest micro-air-vehicle propellers, 2 cm
/// across) to 16 (the Mi-26's, the largest rotor flown).
pub const RADIUS_M: (f64, f64) = (0.01, 16.0);

/// The tip Mach number above which the incompressible polars and the
/// momentum theory lose their footing (drag divergence near the tip sets in
/// around 0.7-0.8 for the airfoils rotors fly).
pub const TIP_MACH: f64 = 0.7;

/// The speed of sound used for the tip Mach number, m/s: sea level in the
/// standard atmosphere (15 °C), since a case gives its density but no
/// temperature.
pub const SPEED_OF_SOUND_M_S: f64 = 340.3;

/// Disk loading, N/m² (total thrust over one disk): the highest of rotors
/// flown is the V-22's, about 1000 N/m²; above 1500 none hovers.
pub const DISK_LOADING_N_M2: f64 = 1500.0;

fn outside(v: f64, (lo, hi): (f64, f64)) -> bool {
    !(lo..=hi).contains(&v)
}

/// The rotors of a case with their names and the case-file key of their
/// geometry (`rotor.` for both, `upper.` or `lower.` where it overrides).
fn rotors(case: &Case) -> [(&'static str, &RotorGeometry<f64>, &'static str); 2] {
    let key = |own: bool, side: &'static str| if own { side } else { "rotor" };
    let own_chord = |t: Option<&crate::case::RotorTable>| t.is_some_and(|t| t.chord.is_some());
    [
        (
            "upper",
            case.coaxial.upper.geometry(),
            key(own_chord(case.file.upper.as_ref()), "upper"),
        ),
        (
            "lower",
            case.coaxial.lower.geometry(),
            key(own_chord(case.file.lower.as_ref()), "lower"),
        ),
    ]
}

/// A chord or solidity outside [`CHORD_OVER_RADIUS`] or [`SOLIDITY`].
fn blade(which: &str, g: &RotorGeometry<f64>, key: &str, out: &mut Vec<String>) {
    let grid = g.grid();
    let chords = grid.r.iter().map(|&r| (r, g.chord_at(r)));
    let (lo, hi) = CHORD_OVER_RADIUS;
    let worst = chords
        .filter(|&(_, c)| outside(c, CHORD_OVER_RADIUS))
        .max_by(|a, b| (a.1 / hi).max(lo / a.1).total_cmp(&(b.1 / hi).max(lo / b.1)));
    if let Some((r, c)) = worst {
        out.push(format!(
            "{which} rotor: chord c/R = {c:.4} at r/R = {r:.3} ({key}.chord) lies outside [{lo}, {hi}], \
             the chords rotor blades have; `chord` is by the radius (c/R), not in metres or inches"
        ));
    }
    let sigma = g.thrust_weighted_solidity();
    if outside(sigma, SOLIDITY) {
        let (lo, hi) = SOLIDITY;
        out.push(format!(
            "{which} rotor: solidity σ = {sigma:.4} ({} blades, {key}.chord) lies outside [{lo}, {hi}], \
             the solidities rotors have",
            g.blades()
        ));
    }
}

/// Station Reynolds numbers outside a `kind = "reynolds"` polar's tables.
fn reynolds(case: &Case, which: &str, g: &RotorGeometry<f64>, d: &Dimensions, out: &mut Vec<String>) {
    let Some(AirfoilInput::Reynolds { reynolds: table, .. }) = super::airfoil_of(&case.file, which) else {
        return;
    };
    let (Some(&lo), Some(&hi)) = (table.first(), table.last()) else {
        return;
    };
    if table.len() < 2 {
        return;
    }
    let re: Vec<f64> = g.grid().r.iter().map(|&r| d.reynolds(r, g.chord_at(r))).collect();
    let (min, max) = re.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
        (a.min(x), b.max(x))
    });
    if min < lo || max > hi {
        let n = re.iter().filter(|&&x| x < lo || x > hi).count();
        out.push(format!(
            "{which} rotor: {n} station(s) at Reynolds numbers outside the polar tables' {lo:.3e} to {hi:.3e} \
             (airfoil.reynolds; the stations span {min:.3e} to {max:.3e}): the nearest table is used there"
        ));
    }
}

/// The warnings on a case's inputs: each rotor's chord and solidity, and
/// with dimensions the radius, tip Mach number and station Reynolds
/// numbers. The same for every point of the case.
pub fn case_inputs(case: &Case) -> Vec<String> {
    let mut out = Vec::new();
    for (which, g, key) in rotors(case) {
        blade(which, g, key, &mut out);
    }
    let Some(d) = &case.dimensions else {
        return out;
    };
    let op = &case.file.operating;
    if outside(d.radius_m, RADIUS_M) {
        let (lo, hi) = RADIUS_M;
        let key = if op.diameter_m.is_some() {
            "diameter_m"
        } else {
            "radius_m"
        };
        out.push(format!(
            "radius R = {} m (operating.{key}) lies outside [{lo}, {hi}] m, the radii of rotors flown",
            d.radius_m
        ));
    }
    let tip = case
        .coaxial
        .upper
        .geometry()
        .tip_radius()
        .max(case.coaxial.lower.geometry().tip_radius());
    let mach = d.tip_speed_m_s * tip / SPEED_OF_SOUND_M_S;
    if mach > TIP_MACH {
        let rpm = match &op.rpm {
            Some(crate::case::OneOrMany::One(rpm)) => Some(*rpm),
            Some(crate::case::OneOrMany::Many(list)) => list.first().copied(),
            None => None,
        };
        let from = match (rpm, op.tip_speed_m_s) {
            (Some(rpm), _) => format!("operating.rpm = {rpm} on R = {} m", d.radius_m),
            _ => format!("operating.tip_speed_m_s = {}", d.tip_speed_m_s),
        };
        out.push(format!(
            "tip Mach number {mach:.3} above {TIP_MACH} (tip speed {:.1} m/s from {from}; speed of sound \
             {SPEED_OF_SOUND_M_S} m/s, sea level, as the case gives no temperature): the polars are \
             incompressible",
            d.tip_speed_m_s * tip
        ));
    }
    for (which, g, _) in rotors(case) {
        reynolds(case, which, g, d, &mut out);
    }
    out
}

/// Disk loading above [`DISK_LOADING_N_M2`] at a total C_T `ct`.
pub fn disk_loading(case: &Case, ct: f64) -> Option<String> {
    let d = case.dimensions.as_ref()?;
    let dl = d.disk_loading_n_m2(ct);
    (dl > DISK_LOADING_N_M2).then(|| {
        format!(
            "disk loading {} N/m² (thrust {} N at C_T = {ct:.5} over one disk of R = {} m) above \
             {DISK_LOADING_N_M2} N/m², more than any rotor flown: check radius_m, rpm or tip_speed_m_s, and ct",
            crate::report::sig(dl),
            crate::report::sig(d.thrust_n(ct)),
            crate::report::sig(d.radius_m)
        )
    })
}

/// The warnings on a trimmed point's loading: its disk loading and, at a
/// torque-balanced trim, a rotor with negative thrust.
pub fn point_loading(case: &Case, p: &CoaxialTrim<f64>) -> Vec<String> {
    let s = &p.solution;
    let mut out: Vec<String> = disk_loading(case, s.upper.ct + s.lower.ct).into_iter().collect();
    if matches!(case.trim, TrimMode::Trim(TrimTarget::TorqueBalance)) {
        for (which, ct) in [("upper", s.upper.ct), ("lower", s.lower.ct)] {
            if ct < 0.0 {
                out.push(format!(
                    "{which} rotor thrust C_T = {ct:.5} is negative at the torque-balanced trim: it pushes \
                     down to balance the other rotor's torque (check the rotors' chord, blades and twist)"
                ));
            }
        }
    }
    out
}
