//! Many trimmed points of one design in one call, with their exact
//! sensitivities (the library's `sensitivity` module): the native half of
//! `coax_bemt.trim(..., sensitivities=[...])`, `coax_bemt.trim_batch` and
//! the OpenMDAO component.
//!
//! The design is the case with some parameters set (`design`: name →
//! value, see `coax_bemt::sensitivity::DesignPoint::with`); the batch is
//! arrays of operating points (C_T,req, Z/d, λ_c). The batch runs in the
//! library's `coax_bemt::sensitivity::batch::trim_batch` with the GIL
//! released: the points at one C_T,req and λ_c share their reference
//! rotors and are one warm-started sweep over their Z/d, the batch cut
//! into contiguous chunks on `threads` threads. Results come back flat
//! (row major) for NumPy.

use coax_bemt::case::Case;
use coax_bemt::sensitivity::batch::{self, OperatingPoint};
use coax_bemt::sensitivity::{DesignPoint, Geometry, OUTPUTS, Parameter, of_trim, output_values};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The flat results of a batch: (outputs, parameters, values [n × outputs],
/// sensitivities [n × outputs × parameters], errors [n, "" when trimmed],
/// non-differentiable reasons [n, joined by "; "]).
pub type BatchResult = (
    Vec<String>,
    Vec<String>,
    Vec<f64>,
    Vec<f64>,
    Vec<String>,
    Vec<String>,
);

/// The chord scale `design` gives parameter `p` (the product of its
/// values: each multiplies the rotor's chords), or `None` when `p` is not a
/// chord scale. The library differentiates with respect to a factor on the
/// chords as the built case has them (1 there), so a derivative with
/// respect to the design's chord scale s is that one divided by s.
fn chord_scale_of(p: Parameter, design: &[(String, f64)]) -> Option<f64> {
    matches!(p, Parameter::Rotor(_, Geometry::ChordScale)).then(|| {
        let name = p.name();
        design
            .iter()
            .filter(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .product()
    })
}

pub fn design_point(case: &Case, base_dir: Option<&str>, design: &[(String, f64)]) -> PyResult<DesignPoint> {
    let mut d = DesignPoint::first(case, base_dir.map(std::path::Path::new));
    for (name, value) in design {
        let p = Parameter::from_name(name).map_err(|e| PyValueError::new_err(e.to_string()))?;
        d = d
            .with(p, *value)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
    }
    Ok(d)
}

/// Runs the batch on the parsed `case` (with `design`'s parameters set; the
/// case is built again only when `design` or `newton_tolerance` changes it)
/// through the library's batch core
/// (`coax_bemt::sensitivity::batch::trim_batch`: the points at one C_T,req
/// and λ_c share their reference rotors and are one warm-started sweep),
/// with the GIL released.
#[allow(clippy::too_many_arguments)]
pub fn run_batch(
    py: Python<'_>,
    case: &Case,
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
    let mut built: Option<Case> = if design.is_empty() {
        None
    } else {
        let d = design_point(case, base_dir, &design)?;
        Some(d.case().map_err(|e| PyValueError::new_err(e.to_string()))?)
    };
    if let Some(t) = newton_tolerance {
        built
            .get_or_insert_with(|| case.clone())
            .settings
            .newton
            .tolerance = t;
    }
    let case = built.as_ref().unwrap_or(case);
    let params: Vec<Parameter> = parameters
        .iter()
        .map(|p| Parameter::from_name(p).map_err(|e| PyValueError::new_err(e.to_string())))
        .collect::<PyResult<_>>()?;
    let points: Vec<OperatingPoint> = (0..n)
        .map(|i| OperatingPoint {
            ct_required: ct[i],
            z_over_d: z_over_d[i],
            climb_ratio: climb_ratio[i],
        })
        .collect();
    // Derivatives with respect to the design's chord scales, not a factor
    // on the chords they give (see `chord_scale_of`).
    let per_unit: Vec<f64> = params
        .iter()
        .map(|&p| chord_scale_of(p, &design).map_or(1.0, |s| 1.0 / s))
        .collect();
    let results = py.detach(|| batch::trim_batch(case, &points, &params, threads));
    let (no, np) = (OUTPUTS.len(), params.len());
    let mut values = vec![f64::NAN; n * no];
    let mut sens = vec![f64::NAN; n * no * np];
    let (mut errors, mut kinks) = (vec![String::new(); n], vec![String::new(); n]);
    for (i, r) in results.into_iter().enumerate().take(n) {
        match r {
            Ok((t, s)) => {
                values[i * no..(i + 1) * no].copy_from_slice(&output_values(&t));
                if let Some(s) = s {
                    for (o, row) in s.rows.iter().enumerate() {
                        let out = &mut sens[(i * no + o) * np..(i * no + o + 1) * np];
                        for ((x, d), k) in out.iter_mut().zip(row).zip(&per_unit) {
                            *x = d * k;
                        }
                    }
                    kinks[i] = s.non_differentiable.join("; ");
                }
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
pub fn design_parameters(
    case: &Case,
    base_dir: Option<&str>,
    design: &[(String, f64)],
) -> PyResult<Vec<(String, f64)>> {
    let d = design_point(case, base_dir, design)?;
    let built = d.case().map_err(|e| PyValueError::new_err(e.to_string()))?;
    Parameter::applicable(&built)
        .into_iter()
        .map(|p| {
            let v = match chord_scale_of(p, design) {
                Some(s) => s,
                None => d.value(p).map_err(|e| PyValueError::new_err(e.to_string()))?,
            };
            Ok((p.name(), v))
        })
        .collect()
}

/// `trim --json --sensitivities` of one point, as JSON.
pub fn trim_sensitivities(
    py: Python<'_>,
    case: &Case,
    ct: Option<f64>,
    z_over_d: Option<f64>,
    parameters: Option<Vec<String>>,
) -> PyResult<String> {
    let params: Vec<Parameter> = match parameters {
        Some(names) => names
            .iter()
            .map(|p| Parameter::from_name(p).map_err(|e| PyValueError::new_err(e.to_string())))
            .collect::<PyResult<_>>()?,
        None => Parameter::applicable(case),
    };
    let (ct, z) = (ct.unwrap_or(case.ct[0]), z_over_d.unwrap_or(case.z_over_d[0]));
    let j = py
        .detach(|| -> Result<_, coax_bemt::SolveError> {
            let mut j = coax_bemt::report::trim_json(case, Some(ct), Some(z))?;
            let s = of_trim(case, &case.point(ct, z)?, &params)?;
            j.sensitivities = Some(s.by_name());
            j.non_differentiable = Some(s.non_differentiable);
            Ok(j)
        })
        .map_err(crate::solve_error)?;
    crate::to_json(&j)
}
