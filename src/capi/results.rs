//! The C structs of results, filled from their JSON forms.

use super::*;
use crate::report::{RotorJson, SingleJson, TrimJson};
use crate::solve::SolvedBy;

pub(super) fn trim_result(j: &TrimJson) -> CoaxTrimResult {
    let mut undefined = 0;
    let mut get = |v: Option<f64>, bit: u32| {
        v.unwrap_or_else(|| {
            undefined |= bit;
            0.0
        })
    };
    let rotor = |r: &RotorJson, theta: f64, fm: f64| CoaxRotorResult {
        collective_deg: theta,
        ct: r.ct,
        cp: r.cp,
        cp_induced: r.cp_induced,
        cp_profile: r.cp_profile,
        fm,
    };
    let thrust_ratio = get(j.thrust_ratio, COAX_UNDEFINED_THRUST_RATIO);
    let fm_coax_eq23 = get(j.fm_coax_eq23, COAX_UNDEFINED_FM_COAX_EQ23);
    let fm_coax_eq24 = get(j.fm_coax_eq24, COAX_UNDEFINED_FM_COAX_EQ24);
    let kappa_sep = get(j.kappa_sep, COAX_UNDEFINED_KAPPA_SEP);
    let kappa_int = get(j.kappa_int, COAX_UNDEFINED_KAPPA_INT);
    let kappa_upper = get(j.kappa_upper, COAX_UNDEFINED_KAPPA_UPPER);
    let kappa_lower = get(j.kappa_lower, COAX_UNDEFINED_KAPPA_LOWER);
    let fm_u = get(j.upper.fm, COAX_UNDEFINED_FM_UPPER);
    let fm_l = get(j.lower.fm, COAX_UNDEFINED_FM_LOWER);
    CoaxTrimResult {
        z_over_d: j.z_over_d,
        ct_required: j.ct_required,
        climb_ratio: j.climb_ratio,
        ku: j.ku,
        kl: j.kl,
        thrust_ratio,
        fm_coax_eq23,
        fm_coax_eq24,
        kappa_sep,
        kappa_int,
        kappa_upper,
        kappa_lower,
        trim_residual: j.trim_residual,
        upper: rotor(&j.upper, j.theta_upper_deg, fm_u),
        lower: rotor(&j.lower, j.theta_lower_deg, fm_l),
        trim_iterations: u32::try_from(j.trim_iterations).unwrap_or(u32::MAX),
        coupling_sweeps: u32::try_from(j.coupling_sweeps).unwrap_or(u32::MAX),
        solved_by: match j.solved_by {
            SolvedBy::Nested => 0,
            SolvedBy::Newton => 1,
            SolvedBy::NewtonFallback => 2,
            SolvedBy::NestedFallback => 4,
        },
        undefined,
    }
}

pub(super) fn single_result(j: &SingleJson) -> CoaxSingleResult {
    CoaxSingleResult {
        theta_deg: j.theta_deg,
        ct: j.ct,
        cp: j.cp,
        cp_induced: j.cp_induced,
        cp_profile: j.cp_profile,
        fm: j.fm.unwrap_or(0.0),
        climb_ratio: j.climb_ratio,
        undefined: if j.fm.is_some() {
            0
        } else {
            COAX_UNDEFINED_FM_UPPER
        },
    }
}
