//! Many trimmed points of one case in one call, with their sensitivities:
//! the core of Python's `trim_batch` and the OpenMDAO component
//! (`benches/bemt.rs` measures it as `trim_batch_ramasamy_50` beside the
//! sweep).
//!
//! The case is fixed within the call, so the points at one C_T,req and
//! λ_c share one pair of reference rotors (eqs. 26-27): they are run as one
//! warm-started sweep ([`crate::case::Case::sweep`]) in the order they have
//! in the batch. With `threads` > 1 the batch is cut into contiguous
//! chunks, one a thread (each chunk grouped the same way).

use super::{Parameter, Sensitivities, of_trim};
use crate::case::{Case, TrimMode};
use crate::error::SolveError;
use crate::solve::{CoaxialTrim, Sweep};

/// One operating point of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Required total thrust C_T,req.
    pub ct_required: f64,
    /// Separation Z/d.
    pub z_over_d: f64,
    /// Climb inflow ratio λ_c.
    pub climb_ratio: f64,
}

/// One point's outcome: its trim and, when parameters were asked for, its
/// sensitivities; or why it failed.
pub type BatchPoint = Result<(CoaxialTrim<f64>, Option<Sensitivities>), String>;

/// Trims `case` at every point of `points` (and differentiates each with
/// respect to `parameters`, none when empty), on up to `threads` threads;
/// results in the order of `points`. A point that cannot be trimmed (or
/// differentiated) is its error; the others go on.
pub fn trim_batch(
    case: &Case,
    points: &[OperatingPoint],
    parameters: &[Parameter],
    threads: usize,
) -> Vec<BatchPoint> {
    let threads = threads.clamp(1, points.len().max(1));
    if threads == 1 {
        return run_chunk(case, points, parameters);
    }
    let size = points.len().div_ceil(threads);
    std::thread::scope(|s| {
        let handles: Vec<_> = points
            .chunks(size)
            .map(|chunk| s.spawn(move || run_chunk(case, chunk, parameters)))
            .collect();
        handles
            .into_iter()
            .zip(points.chunks(size))
            .flat_map(|(h, chunk)| {
                h.join().unwrap_or_else(|_| {
                    chunk
                        .iter()
                        .map(|_| Err("a worker thread stopped".into()))
                        .collect()
                })
            })
            .collect()
    })
}

/// The points of `chunk`, those at one (C_T,req, λ_c) as one sweep in
/// their order in the chunk.
fn run_chunk(case: &Case, chunk: &[OperatingPoint], parameters: &[Parameter]) -> Vec<BatchPoint> {
    let mut out: Vec<Option<BatchPoint>> = (0..chunk.len()).map(|_| None).collect();
    for i in 0..chunk.len() {
        if out[i].is_some() {
            continue;
        }
        let (ct, climb) = (chunk[i].ct_required, chunk[i].climb_ratio);
        let same = |p: &OperatingPoint| {
            p.ct_required.to_bits() == ct.to_bits() && p.climb_ratio.to_bits() == climb.to_bits()
        };
        let members: Vec<usize> = (i..chunk.len()).filter(|&j| same(&chunk[j])).collect();
        let z: Vec<f64> = members.iter().map(|&j| chunk[j].z_over_d).collect();
        for (j, r) in members
            .into_iter()
            .zip(run_group(case, ct, climb, &z, parameters))
        {
            out[j] = Some(r);
        }
    }
    out.into_iter()
        .map(|r| r.unwrap_or_else(|| Err("a point was not run".into())))
        .collect()
}

/// One sweep of the case at (`ct`, `climb`) over `z`, each trimmed point
/// differentiated.
fn run_group(case: &Case, ct: f64, climb: f64, z: &[f64], parameters: &[Parameter]) -> Vec<BatchPoint> {
    let trims = match case.trim {
        // The pair's sweep at this climb ratio (what `Case::sweep` runs),
        // without a copy of the case.
        TrimMode::Trim(target) => swept(
            z,
            |observe| {
                case.coaxial
                    .sweep_observed(target, ct, climb, z, &case.settings, observe)
            },
            |zi| case.coaxial.trim_to(target, ct, zi, climb, &case.settings),
        ),
        TrimMode::Collectives(_) | TrimMode::Speeds { .. } => {
            let mut c = case.clone();
            c.climb_ratio = climb;
            c.z_over_d = z.to_vec();
            swept(z, |observe| c.sweep(ct, observe), |zi| c.point(ct, zi))
        }
    };
    trims
        .into_iter()
        .map(|t| {
            let t = t?;
            if parameters.is_empty() {
                return Ok((t, None));
            }
            let s = of_trim(case, &t, parameters).map_err(|e| e.to_string())?;
            Ok((t, Some(s)))
        })
        .collect()
}

/// The points of a sweep (`sweep`, calling its observer after each point)
/// in order, a failed point as its error; each point alone (`point`) when
/// the sweep is refused up front (an input of one point), each with its
/// own error.
fn swept(
    z: &[f64],
    sweep: impl FnOnce(&mut dyn FnMut(usize, bool)) -> Result<Sweep<f64>, SolveError>,
    point: impl Fn(f64) -> Result<CoaxialTrim<f64>, SolveError>,
) -> Vec<Result<CoaxialTrim<f64>, String>> {
    let mut solved = Vec::with_capacity(z.len());
    match sweep(&mut |_, ok| solved.push(ok)) {
        Ok(sweep) => {
            let mut points = sweep.points.into_iter();
            let mut failures = sweep.failures.into_iter();
            solved
                .into_iter()
                .map(|ok| {
                    if ok {
                        points
                            .next()
                            .ok_or_else(|| "a trimmed point is missing".to_string())
                    } else {
                        Err(failures
                            .next()
                            .map(|f| f.error)
                            .unwrap_or_else(|| "not trimmed".into()))
                    }
                })
                .collect()
        }
        Err(_) => z.iter().map(|&zi| point(zi).map_err(|e| e.to_string())).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensitivity::output_values;

    fn at(ct_required: f64, z_over_d: f64) -> OperatingPoint {
        OperatingPoint {
            ct_required,
            z_over_d,
            climb_ratio: 0.0,
        }
    }

    /// The batch's points are the case's own points (to the trim's
    /// convergence), in the batch's order, whatever the grouping and the
    /// thread count; a bad point fails alone.
    #[test]
    fn batch_points_are_the_case_points_in_order() {
        let case = crate::case::builtin("ramasamy").unwrap().build().unwrap();
        let points = [
            at(0.014, 0.25),
            at(0.007, 0.5),
            at(0.014, 0.5),
            at(0.014, -1.0),
            at(0.007, 0.25),
        ];
        for threads in [1, 2] {
            let out = trim_batch(&case, &points, &[Parameter::CtRequired], threads);
            assert_eq!(out.len(), points.len());
            for (p, r) in points.iter().zip(&out) {
                if p.z_over_d < 0.0 {
                    assert!(r.as_ref().is_err_and(|e| e.contains("z_over_d")), "{r:?}");
                    continue;
                }
                let (t, s) = r.as_ref().unwrap();
                let want = output_values(&case.point(p.ct_required, p.z_over_d).unwrap());
                for (a, b) in output_values(t).iter().zip(&want) {
                    assert!((a - b).abs() <= 1e-8 * b.abs().max(1e-3), "{a} vs {b}");
                }
                let d = s.as_ref().unwrap().get("ct", Parameter::CtRequired).unwrap();
                assert!((d - 1.0).abs() < 1e-9, "d ct / d ct_required = {d}");
            }
        }
    }
}
