//! The native half of the `coax_bemt` Python package: `NativeCase`, a case
//! (TOML text, JSON text or a built-in name) parsed and built once, whose
//! methods return what the CLI prints (or write the report folder `run`
//! writes), so Python and the CLI share one code path; and the built-in
//! cases' names and texts. Errors become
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

    /// A trimmed point as `trim --json` prints it (a case trimmed by
    /// speed at the speeds found).
    #[pyo3(signature = (ct=None, z_over_d=None, climb_ratio=None))]
    fn trim(
        &self,
        py: Python<'_>,
        ct: Option<f64>,
        z_over_d: Option<f64>,
        climb_ratio: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        let case = self.at_climb(climb_ratio)?;
        let dir = self.base_dir.as_deref().map(std::path::Path::new);
        let j = py
            .detach(|| coax_bemt::report::trim_json_in(&case, dir, ct, z_over_d))
            .map_err(solve_error)?;
        to_py(py, &j)
    }

    /// The case's sweeps as `sweep --json` prints them.
    #[pyo3(signature = (sections=false, climb_ratio=None))]
    fn sweep(&self, py: Python<'_>, sections: bool, climb_ratio: Option<f64>) -> PyResult<Py<PyAny>> {
        let case = self.at_climb(climb_ratio)?;
        let dir = self.base_dir.as_deref().map(std::path::Path::new);
        let j = py
            .detach(|| coax_bemt::report::sweep_json_in(&case, dir, sections))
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

    /// `trim --json --sensitivities` of one point, as JSON (see
    /// `batch::trim_sensitivities`).
    #[pyo3(signature = (ct=None, z_over_d=None, parameters=None))]
    fn trim_sensitivities(
        &self,
        py: Python<'_>,
        ct: Option<f64>,
        z_over_d: Option<f64>,
        parameters: Option<Vec<String>>,
    ) -> PyResult<String> {
        batch::trim_sensitivities(py, &self.case, ct, z_over_d, parameters)
    }

    /// The parameters that apply to this case with `design`'s set, and
    /// each one's value (see `batch::design_parameters`).
    fn design_parameters(&self, design: Vec<(String, f64)>) -> PyResult<Vec<(String, f64)>> {
        batch::design_parameters(&self.case, self.base_dir.as_deref(), &design)
    }

    /// Writes the report folder `coax-bemt run` writes to `out` (the same
    /// files, byte for byte); returns the JSON of `{"files": [...],
    /// "failures": [...]}`. A file that cannot be written is an `OSError`.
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
    m.add_function(wrap_pyfunction!(builtin_toml, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_names, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_class::<NativeCase>()?;
    Ok(())
}
