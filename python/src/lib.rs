//! The native half of the `coax_bemt` Python package: each function takes
//! a case (TOML text, JSON text or a built-in name) and returns the JSON the
//! CLI prints (or writes the report folder `run` writes), so Python and the
//! CLI share one code path. Errors become
//! `ValueError` (invalid input, the message names the field) or
//! `RuntimeError` (a solver did not converge); the Python layer turns them
//! into `coax_bemt.InputError` and `coax_bemt.ConvergenceError`.
#![deny(unsafe_code)]

use coax_bemt::SolveError;
use coax_bemt::case::{Case, CaseError, CaseFile};
use coax_bemt::report::ReportError;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

mod batch;

fn input_error(e: CaseError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn solve_error(e: SolveError) -> PyErr {
    match e {
        SolveError::Input(_) => PyValueError::new_err(e.to_string()),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// A serde value as Python objects (dicts, lists, floats, ints, str,
/// None): what `json.loads` of its JSON would give, without the text in
/// between (the per-call cost of a trim's ten radial arrays).
fn to_py<T: serde::Serialize>(py: Python<'_>, v: &T) -> PyResult<Py<PyAny>> {
    let value = serde_json::to_value(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    value_to_py(py, &value)
}

fn value_to_py(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use pyo3::types::{PyDict, PyList};
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if !n.is_f64() => i.into_pyobject(py)?.into_any().unbind(),
            (_, Some(f)) => f.into_pyobject(py)?.into_any().unbind(),
            _ => py.None(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| value_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any().unbind()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, value_to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

fn to_json<T: serde::Serialize>(v: &T) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// The case file of `text` in `format` ("toml", "json" or "builtin").
fn case_file(text: &str, format: &str) -> PyResult<CaseFile> {
    match format {
        "toml" => CaseFile::from_toml(text).map_err(input_error),
        "json" => CaseFile::from_json(text).map_err(input_error),
        "builtin" => coax_bemt::case::builtin(text).map_err(input_error),
        other => Err(PyValueError::new_err(format!(
            "format: must be \"toml\", \"json\" or \"builtin\", got {other:?}"
        ))),
    }
}

fn build(text: &str, format: &str, base_dir: Option<&str>) -> PyResult<Case> {
    case_file(text, format)?
        .build_in(base_dir.map(std::path::Path::new))
        .map_err(input_error)
}

/// Validates a case; returns its case file as JSON (defaults not filled in).
#[pyfunction]
#[pyo3(signature = (text, format, base_dir=None))]
fn check_case(text: &str, format: &str, base_dir: Option<&str>) -> PyResult<String> {
    build(text, format, base_dir)?;
    to_json(&case_file(text, format)?)
}

/// The built-in case `name` as TOML text.
#[pyfunction]
fn builtin_toml(name: &str) -> PyResult<String> {
    Ok(coax_bemt::case::builtin(name).map_err(input_error)?.to_toml())
}

/// The names of the built-in cases.
#[pyfunction]
fn builtin_names() -> Vec<String> {
    coax_bemt::case::BUILTIN
        .iter()
        .map(|(n, _, _)| n.to_string())
        .collect()
}

/// A trimmed point as `trim --json` prints it.
#[pyfunction]
#[pyo3(signature = (text, format, base_dir=None, ct=None, z_over_d=None))]
fn trim(
    py: Python<'_>,
    text: &str,
    format: &str,
    base_dir: Option<&str>,
    ct: Option<f64>,
    z_over_d: Option<f64>,
) -> PyResult<String> {
    let case = build(text, format, base_dir)?;
    let j = py
        .detach(|| coax_bemt::report::trim_json(&case, ct, z_over_d))
        .map_err(solve_error)?;
    to_json(&j)
}

/// The case's sweeps as `sweep --json` prints them.
#[pyfunction]
#[pyo3(signature = (text, format, base_dir=None, sections=false))]
fn sweep(
    py: Python<'_>,
    text: &str,
    format: &str,
    base_dir: Option<&str>,
    sections: bool,
) -> PyResult<String> {
    let case = build(text, format, base_dir)?;
    let j = py
        .detach(|| coax_bemt::report::sweep_json(&case, sections))
        .map_err(solve_error)?;
    to_json(&j)
}

/// The upper rotor alone, as `single --json` prints it.
#[pyfunction]
#[pyo3(signature = (text, format, base_dir=None, pitch_deg=None, ct=None))]
fn single(
    py: Python<'_>,
    text: &str,
    format: &str,
    base_dir: Option<&str>,
    pitch_deg: Option<f64>,
    ct: Option<f64>,
) -> PyResult<String> {
    let case = build(text, format, base_dir)?;
    let j = py
        .detach(|| coax_bemt::report::single_json(&case, pitch_deg, ct))
        .map_err(solve_error)?;
    to_json(&j)
}

/// Runs the case's sweeps and writes the report folder `coax-bemt run`
/// writes to `out` (the same files, byte for byte); returns the JSON of
/// `{"files": [...], "failures": [...]}`. A file that cannot be written is
/// an `OSError`.
#[pyfunction]
#[pyo3(signature = (text, format, out, base_dir=None))]
fn write_report(
    py: Python<'_>,
    text: &str,
    format: &str,
    out: &str,
    base_dir: Option<&str>,
) -> PyResult<String> {
    let case = build(text, format, base_dir)?;
    let folder = py
        .detach(|| coax_bemt::report::write_report(&case, std::path::Path::new(out)))
        .map_err(|e| match e {
            ReportError::Solve(e) => solve_error(e),
            ReportError::Write { .. } => PyOSError::new_err(e.to_string()),
        })?;
    to_json(&folder)
}

/// A case parsed and built once, so that each call runs only the solve
/// (not the parse, the checks and the polar files again).
#[pyclass(frozen, name = "NativeCase")]
struct NativeCase {
    case: Case,
    file_json: String,
    base_dir: Option<String>,
}

impl NativeCase {
    /// The case, with its climb ratio replaced when one is given (checked:
    /// finite and ≥ 0).
    fn at_climb(&self, climb_ratio: Option<f64>) -> PyResult<std::borrow::Cow<'_, Case>> {
        match climb_ratio {
            None => Ok(std::borrow::Cow::Borrowed(&self.case)),
            Some(c) if c.is_finite() && c >= 0.0 => {
                let mut case = self.case.clone();
                case.climb_ratio = c;
                Ok(std::borrow::Cow::Owned(case))
            }
            Some(c) => Err(PyValueError::new_err(format!(
                "climb_ratio: must be finite and ≥ 0 (hover or climb), got {c}"
            ))),
        }
    }
}

#[pymethods]
impl NativeCase {
    #[new]
    #[pyo3(signature = (text, format, base_dir=None))]
    fn new(text: &str, format: &str, base_dir: Option<&str>) -> PyResult<Self> {
        let file = case_file(text, format)?;
        let case = file
            .build_in(base_dir.map(std::path::Path::new))
            .map_err(input_error)?;
        Ok(Self {
            case,
            file_json: to_json(&file)?,
            base_dir: base_dir.map(str::to_string),
        })
    }

    /// The case file as JSON (keys as given, defaults not filled in).
    fn file_json(&self) -> String {
        self.file_json.clone()
    }

    /// A trimmed point as `trim --json` prints it.
    #[pyo3(signature = (ct=None, z_over_d=None, climb_ratio=None))]
    fn trim(
        &self,
        py: Python<'_>,
        ct: Option<f64>,
        z_over_d: Option<f64>,
        climb_ratio: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        let case = self.at_climb(climb_ratio)?;
        let j = py
            .detach(|| coax_bemt::report::trim_json(&case, ct, z_over_d))
            .map_err(solve_error)?;
        to_py(py, &j)
    }

    /// The case's sweeps as `sweep --json` prints them.
    #[pyo3(signature = (sections=false, climb_ratio=None))]
    fn sweep(&self, py: Python<'_>, sections: bool, climb_ratio: Option<f64>) -> PyResult<Py<PyAny>> {
        let case = self.at_climb(climb_ratio)?;
        let j = py
            .detach(|| coax_bemt::report::sweep_json(&case, sections))
            .map_err(solve_error)?;
        to_py(py, &j)
    }

    /// The upper rotor alone, as `single --json` prints it.
    #[pyo3(signature = (pitch_deg=None, ct=None, climb_ratio=None))]
    fn single(
        &self,
        py: Python<'_>,
        pitch_deg: Option<f64>,
        ct: Option<f64>,
        climb_ratio: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        let case = self.at_climb(climb_ratio)?;
        let j = py
            .detach(|| coax_bemt::report::single_json(&case, pitch_deg, ct))
            .map_err(solve_error)?;
        to_py(py, &j)
    }

    /// `coax_bemt.trim_batch` on this parsed case (see `batch::run_batch`).
    #[allow(clippy::too_many_arguments)]
    #[pyo3(signature = (ct, z_over_d, climb_ratio, design, parameters, threads=1, newton_tolerance=None))]
    fn trim_batch(
        &self,
        py: Python<'_>,
        ct: Vec<f64>,
        z_over_d: Vec<f64>,
        climb_ratio: Vec<f64>,
        design: Vec<(String, f64)>,
        parameters: Vec<String>,
        threads: usize,
        newton_tolerance: Option<f64>,
    ) -> PyResult<batch::BatchResult> {
        batch::run_batch(
            py,
            &self.case,
            self.base_dir.as_deref(),
            ct,
            z_over_d,
            climb_ratio,
            design,
            parameters,
            threads,
            newton_tolerance,
        )
    }

    /// Writes the report folder (see [`write_report`]).
    fn write_report(&self, py: Python<'_>, out: &str) -> PyResult<String> {
        let folder = py
            .detach(|| coax_bemt::report::write_report(&self.case, std::path::Path::new(out)))
            .map_err(|e| match e {
                ReportError::Solve(e) => solve_error(e),
                ReportError::Write { .. } => PyOSError::new_err(e.to_string()),
            })?;
        to_json(&folder)
    }
}

/// The library version.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_case, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_toml, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(trim, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(single, m)?)?;
    m.add_function(wrap_pyfunction!(write_report, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_class::<NativeCase>()?;
    m.add_function(wrap_pyfunction!(batch::trim_batch, m)?)?;
    m.add_function(wrap_pyfunction!(batch::trim_sensitivities, m)?)?;
    m.add_function(wrap_pyfunction!(batch::design_parameters, m)?)?;
    Ok(())
}
