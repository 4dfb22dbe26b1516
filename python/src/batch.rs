//! Many trimmed points of one design in one call, with their exact
//! sensitivities (the library's `sensitivity` module): the native half of
//! `coax_bemt.trim(..., sensitivities=[...])`, `coax_bemt.trim_batch` and
//! the OpenMDAO component.
//!
//! The design is the case with some parameters set (`design`: name →
//! value, see `coax_bemt::sensitivity::DesignPoint::with`); the batch is
//! arrays of operating points (C_T,req, Z/d, λ_c). Consecutive points at
//! the same C_T,req and λ_c are one warm-started sweep over their Z/d (as
//! the CLI's sweeps); the batch is cut into contiguous chunks run on
//! `threads` threads with the GIL released. Results come back flat (row
//! major) for NumPy.

use coax_bemt::case::Case;
use coax_bemt::sensitivity::{DesignPoint, OUTPUTS, Parameter, of_trim, output_values};
use coax_bemt::solve::CoaxialTrim;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// One point's outcome: the output values and their sensitivities (row
/// major, outputs × parameters), or the reason it failed.
type PointResult = Result<(Vec<f64>, Vec<f64>, Vec<String>), String>;

/// The flat results of a batch: (outputs, parameters, values [n × outputs],
/// sensitivities [n × outputs × parameters], errors [n, "" when trimmed],
/// non-differentiable reasons [n, joined by "; "]).
type BatchResult = (
    Vec<String>,
    Vec<String>,
    Vec<f64>,
    Vec<f64>,
    Vec<String>,
    Vec<String>,
);

fn design_point(case: &Case, base_dir: Option<&str>, design: &[(String, f64)]) -> PyResult<DesignPoint> {
    let mut d = DesignPoint::first(case, base_dir.map(std::path::Path::new));
    for (name, value) in design {
        let p = Parameter::from_name(name).map_err(|e| PyValueError::new_err(e.to_string()))?;
        d = d
            .with(p, *value)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
    }
    Ok(d)
}

/// The points of `chunk` (C_T,req, Z/d, λ_c), consecutive points at one
/// C_T,req and λ_c as one warm-started sweep.
fn run_chunk(
    d: &DesignPoint,
    chunk: &[(f64, f64, f64)],
    parameters: &[Parameter],
    tolerance: Option<f64>,
) -> Vec<PointResult> {
    let mut out = Vec::with_capacity(chunk.len());
    let mut start = 0;
    while start < chunk.len() {
        let (ct, _, climb) = chunk[start];
        let end = start
            + chunk[start..]
                .iter()
                .take_while(|(c, _, l)| *c == ct && *l == climb)
                .count();
        let group = &chunk[start..end];
        out.extend(run_group(d, (ct, climb), group, parameters, tolerance));
        start = end;
    }
    out
}

fn run_group(
    d: &DesignPoint,
    (ct, climb): (f64, f64),
    group: &[(f64, f64, f64)],
    parameters: &[Parameter],
    tolerance: Option<f64>,
) -> Vec<PointResult> {
    let fail_all = |e: String| group.iter().map(|_| Err(e.clone())).collect();
    let mut case = match d.with(Parameter::ClimbRatio, climb).and_then(|d| d.case()) {
        Ok(c) => c,
        Err(e) => return fail_all(e.to_string()),
    };
    if let Some(t) = tolerance {
        case.settings.newton.tolerance = t;
    }
    let z: Vec<f64> = group.iter().map(|p| p.1).collect();
    let trims: Vec<Result<CoaxialTrim<f64>, String>> = match sweep_group(&case, ct, &z) {
        Ok(t) => t,
        Err(e) => return fail_all(e),
    };
    trims
        .into_iter()
        .map(|t| {
            let t = t?;
            let values = output_values(&t);
            if parameters.is_empty() {
                return Ok((values, Vec::new(), Vec::new()));
            }
            let s = of_trim(&case, &t, parameters).map_err(|e| e.to_string())?;
            let flat = s.rows.iter().flatten().copied().collect();
            Ok((values, flat, s.non_differentiable))
        })
        .collect()
}

/// The case's sweep over `z` at `ct`, point by point (a failed point as its
/// error).
fn sweep_group(case: &Case, ct: f64, z: &[f64]) -> Result<Vec<Result<CoaxialTrim<f64>, String>>, String> {
    let mut case = case.clone();
    case.z_over_d = z.to_vec();
    let mut solved = Vec::with_capacity(z.len());
    let sweep = match case.sweep(ct, |_, ok| solved.push(ok)) {
        Ok(s) => s,
        // A point the sweep refuses up front (its input) fails the whole
        // sweep: then each point alone, each with its own error.
        Err(_) => {
            return Ok(z
                .iter()
                .map(|&zi| case.point(ct, zi).map_err(|e| e.to_string()))
                .collect());
        }
    };
    let mut points = sweep.points.into_iter();
    let mut failures = sweep.failures.into_iter();
    Ok(solved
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
        .collect())
}

/// Trims the design (the case with `design`'s parameters set) at each
/// operating point and differentiates every point with respect to
/// `parameters` (names; empty: none). `newton_tolerance` replaces the
/// monolithic Newton solve's tolerance on ‖R‖ (1e-11; a finite-difference
/// check of the derivatives wants the outputs converged to rounding).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (text, format, base_dir, ct, z_over_d, climb_ratio, design, parameters, threads=1, newton_tolerance=None))]
pub fn trim_batch(
    py: Python<'_>,
    text: &str,
    format: &str,
    base_dir: Option<&str>,
    ct: Vec<f64>,
    z_over_d: Vec<f64>,
    climb_ratio: Vec<f64>,
    design: Vec<(String, f64)>,
    parameters: Vec<String>,
    threads: usize,
    newton_tolerance: Option<f64>,
) -> PyResult<BatchResult> {
    let n = ct.len();
    if z_over_d.len() != n || climb_ratio.len() != n {
        return Err(PyValueError::new_err(format!(
            "ct, z_over_d and climb_ratio must have one length; got {n}, {} and {}",
            z_over_d.len(),
            climb_ratio.len()
        )));
    }
    let case = crate::build(text, format, base_dir)?;
    let d = design_point(&case, base_dir, &design)?;
    let params: Vec<Parameter> = parameters
        .iter()
        .map(|p| Parameter::from_name(p).map_err(|e| PyValueError::new_err(e.to_string())))
        .collect::<PyResult<_>>()?;
    let points: Vec<(f64, f64, f64)> = (0..n).map(|i| (ct[i], z_over_d[i], climb_ratio[i])).collect();
    let threads = threads.clamp(1, n.max(1));
    let results: Vec<PointResult> = py.detach(|| {
        let size = n.div_ceil(threads).max(1);
        std::thread::scope(|s| {
            let handles: Vec<_> = points
                .chunks(size)
                .map(|chunk| {
                    let (d, params) = (&d, &params);
                    s.spawn(move || run_chunk(d, chunk, params, newton_tolerance))
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().unwrap_or_else(|_| vec![Err("a worker panicked".into())]))
                .collect()
        })
    });
    let (no, np) = (OUTPUTS.len(), params.len());
    let mut values = vec![f64::NAN; n * no];
    let mut sens = vec![f64::NAN; n * no * np];
    let (mut errors, mut kinks) = (vec![String::new(); n], vec![String::new(); n]);
    for (i, r) in results.into_iter().enumerate().take(n) {
        match r {
            Ok((v, s, k)) => {
                values[i * no..(i + 1) * no].copy_from_slice(&v);
                if np > 0 {
                    sens[i * no * np..(i + 1) * no * np].copy_from_slice(&s);
                }
                kinks[i] = k.join("; ");
            }
            Err(e) => errors[i] = e,
        }
    }
    Ok((
        OUTPUTS.iter().map(|s| s.to_string()).collect(),
        params.iter().map(|p| p.name()).collect(),
        values,
        sens,
        errors,
        kinks,
    ))
}

/// The parameters that apply to the case (their names), and each one's
/// value in the design.
#[pyfunction]
#[pyo3(signature = (text, format, base_dir, design))]
pub fn design_parameters(
    text: &str,
    format: &str,
    base_dir: Option<&str>,
    design: Vec<(String, f64)>,
) -> PyResult<Vec<(String, f64)>> {
    let case = crate::build(text, format, base_dir)?;
    let d = design_point(&case, base_dir, &design)?;
    let built = d.case().map_err(|e| PyValueError::new_err(e.to_string()))?;
    Parameter::applicable(&built)
        .into_iter()
        .map(|p| {
            let v = d.value(p).map_err(|e| PyValueError::new_err(e.to_string()))?;
            Ok((p.name(), v))
        })
        .collect()
}

/// `trim --json --sensitivities` of one point, as JSON.
#[pyfunction]
#[pyo3(signature = (text, format, base_dir, ct, z_over_d, parameters))]
pub fn trim_sensitivities(
    py: Python<'_>,
    text: &str,
    format: &str,
    base_dir: Option<&str>,
    ct: Option<f64>,
    z_over_d: Option<f64>,
    parameters: Option<Vec<String>>,
) -> PyResult<String> {
    let case = crate::build(text, format, base_dir)?;
    let params: Vec<Parameter> = match parameters {
        Some(names) => names
            .iter()
            .map(|p| Parameter::from_name(p).map_err(|e| PyValueError::new_err(e.to_string())))
            .collect::<PyResult<_>>()?,
        None => Parameter::applicable(&case),
    };
    let (ct, z) = (ct.unwrap_or(case.ct[0]), z_over_d.unwrap_or(case.z_over_d[0]));
    let j = py
        .detach(|| -> Result<_, coax_bemt::SolveError> {
            let mut j = coax_bemt::report::trim_json(&case, Some(ct), Some(z))?;
            let s = of_trim(&case, &case.point(ct, z)?, &params)?;
            j.sensitivities = Some(s.by_name());
            j.non_differentiable = Some(s.non_differentiable);
            Ok(j)
        })
        .map_err(crate::solve_error)?;
    crate::to_json(&j)
}
