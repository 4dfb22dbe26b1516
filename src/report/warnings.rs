//! Validity warnings: where a solved point leaves the range in which the
//! model can be trusted. A warning never changes a result; the CLI prints
//! warnings on stderr, the JSON carries them as `warnings`, Python raises
//! them with `warnings.warn`, and the report's `index.html` lists them.

use crate::case::{AirfoilInput, Case, CaseFile};
use crate::solve::{CoaxialTrim, Sections};

pub mod limits;
pub use limits::{case_inputs, point_loading};

/// The stall angle stated for a linear polar, degrees: a linear lift curve
/// has no stall, so a station past this angle of attack (about where a
/// NACA 0012 stalls at rotor Reynolds numbers) has a lift it would not
/// reach.
pub const LINEAR_POLAR_STALL_DEG: f64 = 12.0;

/// The collective range the model is meant for, degrees: beyond it the
/// small-angle blade element (φ ≈ λ/r) and the momentum theory behind the
/// inflow no longer describe a rotor in hover or axial climb.
pub const COLLECTIVE_RANGE_DEG: (f64, f64) = (-5.0, 25.0);

/// FM by eq. 23 above this is worth a note (eq. 23 credits each rotor its
/// own disk; its bound for two ideal rotors is √2, not 1).
pub const FM_EQ23_NOTE: f64 = 1.0;

/// The airfoil `which` ("upper" or "lower") of the case file uses: its own
/// table's, else `[rotor]`'s.
fn airfoil_of<'a>(file: &'a CaseFile, which: &str) -> Option<&'a AirfoilInput> {
    let own = match which {
        "upper" => file.upper.as_ref(),
        _ => file.lower.as_ref(),
    };
    own.and_then(|t| t.airfoil.as_ref())
        .or(file.rotor.airfoil.as_ref())
}

/// Whether `which` ("upper" or "lower") of the case file has a linear
/// polar (no stall).
fn linear_polar(file: &CaseFile, which: &str) -> bool {
    matches!(airfoil_of(file, which), Some(AirfoilInput::Linear { .. }))
}

/// A station past [`LINEAR_POLAR_STALL_DEG`] on a linear polar.
fn stall(which: &str, sections: &Sections<f64>) -> Option<String> {
    let (i, a) = sections
        .alpha_deg
        .iter()
        .copied()
        .enumerate()
        .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))?;
    let n = sections
        .alpha_deg
        .iter()
        .filter(|a| a.abs() > LINEAR_POLAR_STALL_DEG)
        .count();
    (a.abs() > LINEAR_POLAR_STALL_DEG).then(|| {
        format!(
            "{which} rotor: {n} station(s) past {LINEAR_POLAR_STALL_DEG}° angle of attack on a linear polar \
             without stall (up to α = {a:.1}° at r/R = {:.3}); the lift there is overestimated",
            sections.r[i]
        )
    })
}

/// A collective outside [`COLLECTIVE_RANGE_DEG`].
fn collective(which: &str, deg: f64) -> Option<String> {
    let (lo, hi) = COLLECTIVE_RANGE_DEG;
    (!(lo..=hi).contains(&deg)).then(|| {
        format!(
            "{which} collective {deg:.1}° lies outside [{lo}°, {hi}°], the range the small-angle blade \
             element holds for"
        )
    })
}

/// The warnings of an isolated rotor (the upper rotor of `case`) at
/// thrust `ct`: the case's ([`case_inputs`]), its disk loading, stall and
/// collective.
pub fn isolated(case: &Case, collective_deg: f64, ct: f64, sections: &Sections<f64>) -> Vec<String> {
    let mut out = case_inputs(case);
    out.extend(limits::disk_loading(case, ct));
    if linear_polar(&case.file, "upper") {
        out.extend(stall("upper", sections));
    }
    out.extend(collective("upper", collective_deg));
    out
}

/// The warnings of a trimmed point of `case`: the case's
/// ([`case_inputs`]) and the point's own ([`point_results`]).
pub fn point(case: &Case, p: &CoaxialTrim<f64>) -> Vec<String> {
    let mut out = case_inputs(case);
    out.extend(point_results(case, p));
    out
}

/// The warnings of a trimmed point that are its own, not the case's: its
/// loading ([`point_loading`]), stations past stall on a linear polar,
/// collectives outside their range, FM by eq. 23 above 1.
pub fn point_results(case: &Case, p: &CoaxialTrim<f64>) -> Vec<String> {
    let s = &p.solution;
    let mut out = point_loading(case, p);
    for (which, sections) in [("upper", &s.upper_sections), ("lower", &s.lower_sections)] {
        if linear_polar(&case.file, which) {
            out.extend(stall(which, sections));
        }
    }
    out.extend(collective("upper", s.upper.collective_deg));
    out.extend(collective("lower", s.lower.collective_deg));
    if let Some(fm) = s.fm_coax_eq23.filter(|&fm| fm > FM_EQ23_NOTE) {
        out.push(format!(
            "FM by eq. 23 is {fm:.3} > 1: eq. 23 gives each rotor its own disk area, so its bound is √2 \
             (two ideal rotors far apart), not 1; compare FM by eq. 24"
        ));
    }
    out
}

/// A fitted linear polar whose drag c_d = cd0 + cd1 α + cd2 α² is negative
/// somewhere in `alpha_deg` (the range of angles of attack the fitted
/// points use); None for other polars or when it stays positive.
pub fn negative_drag(file: &CaseFile, alpha_deg: (f64, f64)) -> Option<String> {
    let mut out = Vec::new();
    for which in ["upper", "lower"] {
        let Some(AirfoilInput::Linear { cd, .. }) = airfoil_of(file, which) else {
            continue;
        };
        let (lo, hi) = (alpha_deg.0.to_radians(), alpha_deg.1.to_radians());
        let f = |a: f64| cd[0] + cd[1] * a + cd[2] * a * a;
        // The minimum over [lo, hi]: an end or the parabola's vertex.
        let mut candidates = vec![lo, hi];
        if cd[2] != 0.0 {
            let v = -cd[1] / (2.0 * cd[2]);
            if (lo..=hi).contains(&v) {
                candidates.push(v);
            }
        }
        let (a, c) = candidates
            .into_iter()
            .map(|a| (a, f(a)))
            .min_by(|x, y| x.1.total_cmp(&y.1))?;
        if c < 0.0 {
            out.push(format!(
                "{which} polar: the fitted drag c_d = {:.5} {:+.5} α {:+.5} α² is negative ({c:.5}) at \
                 α = {:.1}°, inside the range of angles of attack the fit used ({:.1}° to {:.1}°); \
                 the fit is not physical (fix cd2, or fit fewer polar coefficients)",
                cd[0],
                cd[1],
                cd[2],
                a.to_degrees(),
                alpha_deg.0,
                alpha_deg.1
            ));
        }
        if file.upper.as_ref().and_then(|t| t.airfoil.as_ref()).is_none()
            && file.lower.as_ref().and_then(|t| t.airfoil.as_ref()).is_none()
        {
            break; // one shared polar: said once
        }
    }
    (!out.is_empty()).then(|| out.join("\n"))
}
