//! The C ABI (feature `capi`): build a case from TOML, JSON or a built-in
//! name, trim a point, run the case's sweeps, solve the isolated rotor;
//! results as plain C structs (scalars) or JSON strings (everything). The
//! header is `include/coax_bemt.h`; `tests/capi.rs` checks that it matches
//! this file and runs a C program against the library.
//!
//! Build the shared library with
//! `cargo rustc --release --lib --features capi --crate-type cdylib`
//! (`target/release/libcoax_bemt.so`).
//!
//! Safety design: cases are opaque integer handles into a registry, so a
//! stale, freed or made-up handle is an error, never undefined behaviour;
//! every string the library returns is registered too, so freeing one twice
//! or freeing a foreign pointer is an error. Null pointers and non-UTF-8
//! strings are rejected. No panic crosses the boundary (each entry point
//! catches unwinding). What the library cannot check is a non-null pointer
//! that does not point where the caller says (an input string without its
//! terminating NUL, an output pointer to too little memory): that remains
//! the caller's contract, as in every C API.

use crate::SolveError;
use crate::case::{Case, CaseError, CaseFile};
use crate::models::SolvedBy;
use crate::report::{self, SingleJson, TrimJson};
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, CString, c_char, c_int};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Success.
pub const COAX_OK: c_int = 0;
/// A result could not be written (serialization failed).
pub const COAX_ERROR_OUTPUT: c_int = 1;
/// An invalid case or argument (the message names the field).
pub const COAX_ERROR_INPUT: c_int = 2;
/// A solver stopped without converging (the message says why).
pub const COAX_ERROR_NO_CONVERGENCE: c_int = 3;
/// A required pointer argument was null.
pub const COAX_ERROR_NULL: c_int = 4;
/// A string argument was not UTF-8.
pub const COAX_ERROR_UTF8: c_int = 5;
/// The case handle or string pointer is not one the library gave out (or
/// was already freed).
pub const COAX_ERROR_HANDLE: c_int = 6;
/// A bug: the library panicked (caught at the boundary).
pub const COAX_ERROR_PANIC: c_int = 7;

/// `undefined` bit: C_Tl/C_Tu (upper thrust zero).
pub const COAX_UNDEFINED_THRUST_RATIO: u32 = 1;
/// `undefined` bit: the coaxial FM of eq. 23.
pub const COAX_UNDEFINED_FM_COAX_EQ23: u32 = 1 << 1;
/// `undefined` bit: the coaxial FM of eq. 24.
pub const COAX_UNDEFINED_FM_COAX_EQ24: u32 = 1 << 2;
/// `undefined` bit: κ_sep.
pub const COAX_UNDEFINED_KAPPA_SEP: u32 = 1 << 3;
/// `undefined` bit: κ_int.
pub const COAX_UNDEFINED_KAPPA_INT: u32 = 1 << 4;
/// `undefined` bit: κ_u.
pub const COAX_UNDEFINED_KAPPA_UPPER: u32 = 1 << 5;
/// `undefined` bit: κ_l.
pub const COAX_UNDEFINED_KAPPA_LOWER: u32 = 1 << 6;
/// `undefined` bit: the upper rotor's FM.
pub const COAX_UNDEFINED_FM_UPPER: u32 = 1 << 7;
/// `undefined` bit: the lower rotor's FM.
pub const COAX_UNDEFINED_FM_LOWER: u32 = 1 << 8;

/// One rotor of a trimmed point.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CoaxRotorResult {
    /// Collective (pitch at 0.75 R), degrees.
    pub collective_deg: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Power (= torque) coefficient.
    pub cp: f64,
    /// Induced power.
    pub cp_induced: f64,
    /// Profile power.
    pub cp_profile: f64,
    /// Figure of merit (0 when undefined, see `undefined`).
    pub fm: f64,
}

/// The scalar outputs of a trimmed point (the JSON form has everything,
/// radial distributions included). A value whose bit is set in `undefined`
/// is 0 and has no meaning.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CoaxTrimResult {
    /// Separation Z/d.
    pub z_over_d: f64,
    /// Required total C_T.
    pub ct_required: f64,
    /// Climb ratio λ_c.
    pub climb_ratio: f64,
    /// Upper-to-lower contraction K_u.
    pub ku: f64,
    /// Lower-to-far-wake contraction K_l.
    pub kl: f64,
    /// C_Tl / C_Tu.
    pub thrust_ratio: f64,
    /// Coaxial FM, eq. 23.
    pub fm_coax_eq23: f64,
    /// Coaxial FM, eq. 24.
    pub fm_coax_eq24: f64,
    /// κ_sep.
    pub kappa_sep: f64,
    /// κ_int.
    pub kappa_int: f64,
    /// κ_u (eq. 26).
    pub kappa_upper: f64,
    /// κ_l (eq. 26).
    pub kappa_lower: f64,
    /// Final trim residual ‖F‖₂.
    pub trim_residual: f64,
    /// The upper rotor.
    pub upper: CoaxRotorResult,
    /// The lower rotor.
    pub lower: CoaxRotorResult,
    /// Trim (or Newton) iterations.
    pub trim_iterations: u32,
    /// Coupling sweeps (0 for a Newton solve).
    pub coupling_sweeps: u32,
    /// 0: nested solve, 1: Newton, 2: Newton after the nested solve
    /// failed; 3: not solved (a failed point of [`coax_sweep`]).
    pub solved_by: u32,
    /// `COAX_UNDEFINED_*` bits of the values that are undefined.
    pub undefined: u32,
}

/// The isolated (upper) rotor at a collective.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct CoaxSingleResult {
    /// Collective, degrees.
    pub theta_deg: f64,
    /// Thrust coefficient.
    pub ct: f64,
    /// Power coefficient.
    pub cp: f64,
    /// Induced power.
    pub cp_induced: f64,
    /// Profile power.
    pub cp_profile: f64,
    /// Figure of merit (0 when undefined: bit `COAX_UNDEFINED_FM_UPPER`).
    pub fm: f64,
    /// Climb ratio.
    pub climb_ratio: f64,
    /// `COAX_UNDEFINED_FM_UPPER` when the FM is undefined.
    pub undefined: u32,
}

/// A failure at the boundary: a code and a message.
struct Failure {
    code: c_int,
    message: String,
}

impl From<CaseError> for Failure {
    fn from(e: CaseError) -> Self {
        Self {
            code: COAX_ERROR_INPUT,
            message: e.to_string(),
        }
    }
}

impl From<SolveError> for Failure {
    fn from(e: SolveError) -> Self {
        let code = if matches!(e, SolveError::Input(_)) {
            COAX_ERROR_INPUT
        } else {
            COAX_ERROR_NO_CONVERGENCE
        };
        Self {
            code,
            message: e.to_string(),
        }
    }
}

fn failure(code: c_int, message: impl Into<String>) -> Failure {
    Failure {
        code,
        message: message.into(),
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

type Registry = Mutex<HashMap<u64, Arc<Case>>>;

fn cases() -> &'static Registry {
    static CASES: OnceLock<Registry> = OnceLock::new();
    CASES.get_or_init(|| Mutex::new(HashMap::new()))
}

fn strings() -> &'static Mutex<HashSet<usize>> {
    static STRINGS: OnceLock<Mutex<HashSet<usize>>> = OnceLock::new();
    STRINGS.get_or_init(|| Mutex::new(HashSet::new()))
}

static NEXT_HANDLE: AtomicU64 = AtomicU64::new(1);

fn register(case: Case) -> u64 {
    let id = NEXT_HANDLE.fetch_add(1, Ordering::Relaxed);
    cases()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(id, Arc::new(case));
    id
}

fn lookup(handle: u64) -> Result<Arc<Case>, Failure> {
    cases()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get(&handle)
        .cloned()
        .ok_or_else(|| {
            failure(
                COAX_ERROR_HANDLE,
                format!("case handle {handle} is not a live case"),
            )
        })
}

/// Runs an entry point's body: its error becomes the return code and the
/// thread's last error message; a panic becomes `COAX_ERROR_PANIC`.
fn guard(body: impl FnOnce() -> Result<(), Failure>) -> c_int {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)) {
        Ok(Ok(())) => {
            set_last_error("");
            COAX_OK
        }
        Ok(Err(f)) => {
            set_last_error(&f.message);
            f.code
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            set_last_error(&format!("internal error (a bug, please report it): {what}"));
            COAX_ERROR_PANIC
        }
    }
}

/// A borrowed C string as UTF-8; `field` names the argument in errors.
///
/// # Safety
/// `ptr` is null or points to a NUL-terminated string that stays alive and
/// unchanged for the call.
unsafe fn text<'a>(ptr: *const c_char, field: &str) -> Result<&'a str, Failure> {
    if ptr.is_null() {
        return Err(failure(COAX_ERROR_NULL, format!("{field}: null pointer")));
    }
    // SAFETY: non-null, and NUL-terminated and alive by the caller's contract.
    let c = unsafe { CStr::from_ptr(ptr) };
    c.to_str()
        .map_err(|e| failure(COAX_ERROR_UTF8, format!("{field}: not UTF-8 ({e})")))
}

/// Writes `value` through an output pointer.
///
/// # Safety
/// `ptr` is null or valid for a write of one `T`.
unsafe fn write_out<T>(ptr: *mut T, value: T, field: &str) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(failure(COAX_ERROR_NULL, format!("{field}: null pointer")));
    }
    // SAFETY: non-null and valid for writes by the caller's contract;
    // `write` does not read or drop the old contents.
    unsafe { ptr.write(value) };
    Ok(())
}

/// A JSON string handed to the caller, registered for `coax_string_free`.
fn json_string<T: serde::Serialize>(value: &T) -> Result<*mut c_char, Failure> {
    let s = serde_json::to_string_pretty(value).map_err(|e| failure(COAX_ERROR_OUTPUT, e.to_string()))?;
    let c = CString::new(s).map_err(|e| failure(COAX_ERROR_OUTPUT, e.to_string()))?;
    let ptr = c.into_raw();
    strings()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(ptr as usize);
    Ok(ptr)
}

fn build(file: CaseFile, base_dir: Option<&str>) -> Result<Case, Failure> {
    Ok(file.build_in(base_dir.map(Path::new))?)
}

/// The library version, a static NUL-terminated string (never freed).
#[unsafe(no_mangle)]
pub extern "C" fn coax_version() -> *const c_char {
    static VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => c"unknown",
        };
    VERSION.as_ptr()
}

/// The message of this thread's last failed call ("" after a success). The
/// pointer stays valid until this thread's next call into the library.
#[unsafe(no_mangle)]
pub extern "C" fn coax_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// Builds a case from TOML text (the case-file format). Polar files are
/// relative to `base_dir` (null: the working directory). Writes the new
/// handle to `*out_case`.
///
/// # Safety
/// `toml` and a non-null `base_dir` are NUL-terminated strings; `out_case`
/// is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_case_from_toml(
    toml: *const c_char,
    base_dir: *const c_char,
    out_case: *mut u64,
) -> c_int {
    guard(|| {
        // SAFETY: forwarded caller contract on `toml`.
        let t = unsafe { text(toml, "toml") }?;
        let dir = if base_dir.is_null() {
            None
        } else {
            // SAFETY: forwarded caller contract on `base_dir`.
            Some(unsafe { text(base_dir, "base_dir") }?)
        };
        let case = build(CaseFile::from_toml(t)?, dir)?;
        // SAFETY: forwarded caller contract on `out_case`.
        unsafe { write_out(out_case, register(case), "out_case") }
    })
}

/// Builds a case from JSON text with the case file's keys and tables.
///
/// # Safety
/// As [`coax_case_from_toml`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_case_from_json(
    json: *const c_char,
    base_dir: *const c_char,
    out_case: *mut u64,
) -> c_int {
    guard(|| {
        // SAFETY: forwarded caller contract on `json`.
        let t = unsafe { text(json, "json") }?;
        let dir = if base_dir.is_null() {
            None
        } else {
            // SAFETY: forwarded caller contract on `base_dir`.
            Some(unsafe { text(base_dir, "base_dir") }?)
        };
        let case = build(CaseFile::from_json(t)?, dir)?;
        // SAFETY: forwarded caller contract on `out_case`.
        unsafe { write_out(out_case, register(case), "out_case") }
    })
}

/// Builds a built-in case by name ("ramasamy", "harrington-1",
/// "harrington-2").
///
/// # Safety
/// `name` is a NUL-terminated string; `out_case` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_case_builtin(name: *const c_char, out_case: *mut u64) -> c_int {
    guard(|| {
        // SAFETY: forwarded caller contract on `name`.
        let n = unsafe { text(name, "name") }?;
        let case = crate::case::builtin(n)?.build()?;
        // SAFETY: forwarded caller contract on `out_case`.
        unsafe { write_out(out_case, register(case), "out_case") }
    })
}

/// Frees a case. A handle that is not live is `COAX_ERROR_HANDLE`.
#[unsafe(no_mangle)]
pub extern "C" fn coax_case_free(case: u64) -> c_int {
    guard(|| {
        cases()
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(&case)
            .map(|_| ())
            .ok_or_else(|| {
                failure(
                    COAX_ERROR_HANDLE,
                    format!("case handle {case} is not a live case"),
                )
            })
    })
}

fn trim_result(j: &TrimJson) -> CoaxTrimResult {
    let mut undefined = 0;
    let mut get = |v: Option<f64>, bit: u32| {
        v.unwrap_or_else(|| {
            undefined |= bit;
            0.0
        })
    };
    let rotor = |r: &crate::report::RotorJson, theta: f64, fm: f64| CoaxRotorResult {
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

/// Trims the case at `ct` and `z_over_d` (in the case's trim mode) and
/// writes the scalar outputs to `*out`.
///
/// # Safety
/// `out` is valid for a write of a `CoaxTrimResult`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_trim(case: u64, ct: f64, z_over_d: f64, out: *mut CoaxTrimResult) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let j = report::trim_json(&c, Some(ct), Some(z_over_d))?;
        // SAFETY: forwarded caller contract on `out`.
        unsafe { write_out(out, trim_result(&j), "out") }
    })
}

/// Trims the case at `ct` and `z_over_d` and writes the JSON of `trim
/// --json` (radial distributions included) to `*out_json`; free it with
/// [`coax_string_free`].
///
/// # Safety
/// `out_json` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_trim_json(
    case: u64,
    ct: f64,
    z_over_d: f64,
    out_json: *mut *mut c_char,
) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let s = json_string(&report::trim_json(&c, Some(ct), Some(z_over_d))?)?;
        // SAFETY: forwarded caller contract on `out_json`.
        unsafe { write_out(out_json, s, "out_json") }
    })
}

/// Runs the case's sweeps (its Z/d list at each of its C_T) and writes the
/// JSON of `sweep --json` (with distributions when `sections` ≠ 0).
///
/// # Safety
/// `out_json` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_sweep_json(case: u64, sections: c_int, out_json: *mut *mut c_char) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let s = json_string(&report::sweep_json(&c, sections != 0)?)?;
        // SAFETY: forwarded caller contract on `out_json`.
        unsafe { write_out(out_json, s, "out_json") }
    })
}

/// The case's Z/d list at thrust `ct`, one [`CoaxTrimResult`] per
/// separation in the case's order, warm-started point to point. `out` has
/// room for `capacity` results; `*out_count` receives the number of
/// separations (when it exceeds `capacity`, nothing is written and the
/// call is `COAX_ERROR_INPUT`, so a caller can size the buffer by calling
/// with capacity 0). A separation that could not be trimmed has
/// `solved_by` = 3 and every other field 0; the call then returns
/// `COAX_ERROR_NO_CONVERGENCE` after filling the rest, with the failures in
/// `coax_last_error()`.
///
/// # Safety
/// `out` is valid for writes of `capacity` results (or null when
/// `capacity` is 0); `out_count` is valid for a write.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_sweep(
    case: u64,
    ct: f64,
    out: *mut CoaxTrimResult,
    capacity: usize,
    out_count: *mut usize,
) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let n = c.z_over_d.len();
        // SAFETY: forwarded caller contract on `out_count`.
        unsafe { write_out(out_count, n, "out_count") }?;
        if n > capacity {
            return Err(failure(
                COAX_ERROR_INPUT,
                format!("capacity: {capacity} results, the case has {n} separations"),
            ));
        }
        if out.is_null() {
            return Err(failure(COAX_ERROR_NULL, "out: null pointer"));
        }
        let sweep = c.sweep(ct, |_, _| {})?;
        let json = crate::report::SweepJson::new(std::slice::from_ref(&sweep), c.dimensions.as_ref(), false);
        let mut failures = Vec::new();
        for (i, &z) in c.z_over_d.iter().enumerate() {
            let r = match json.points.iter().find(|p| p.z_over_d == z) {
                Some(p) => trim_result(p),
                None => {
                    failures.push(format!("Z/d = {z}"));
                    CoaxTrimResult {
                        z_over_d: z,
                        ct_required: ct,
                        solved_by: 3,
                        ..CoaxTrimResult::default()
                    }
                }
            };
            // SAFETY: `out` is non-null and valid for `capacity` ≥ n writes
            // by the caller's contract; i < n.
            unsafe { out.add(i).write(r) };
        }
        if failures.is_empty() {
            Ok(())
        } else {
            let why: Vec<String> = sweep
                .failures
                .iter()
                .map(|f| format!("Z/d = {}: {}", f.z_over_d, f.error))
                .collect();
            Err(failure(COAX_ERROR_NO_CONVERGENCE, why.join("; ")))
        }
    })
}

fn single_result(j: &SingleJson) -> CoaxSingleResult {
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

/// The case's upper rotor alone at collective `pitch_deg`.
///
/// # Safety
/// `out` is valid for a write of a `CoaxSingleResult`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_single(case: u64, pitch_deg: f64, out: *mut CoaxSingleResult) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let j = report::single_json(&c, Some(pitch_deg), None)?;
        // SAFETY: forwarded caller contract on `out`.
        unsafe { write_out(out, single_result(&j), "out") }
    })
}

/// The case's upper rotor alone, trimmed to thrust coefficient `ct`.
///
/// # Safety
/// `out` is valid for a write of a `CoaxSingleResult`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_single_at_thrust(case: u64, ct: f64, out: *mut CoaxSingleResult) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let j = report::single_json(&c, None, Some(ct))?;
        // SAFETY: forwarded caller contract on `out`.
        unsafe { write_out(out, single_result(&j), "out") }
    })
}

/// The case's upper rotor alone at collective `pitch_deg`, as the JSON of
/// `single --json`.
///
/// # Safety
/// `out_json` is valid for a write of a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_single_json(case: u64, pitch_deg: f64, out_json: *mut *mut c_char) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        let s = json_string(&report::single_json(&c, Some(pitch_deg), None)?)?;
        // SAFETY: forwarded caller contract on `out_json`.
        unsafe { write_out(out_json, s, "out_json") }
    })
}

/// Frees a string the library returned. Null is a no-op success; a pointer
/// the library did not give out (or already freed) is `COAX_ERROR_HANDLE`
/// and is left alone.
// Safe to call with any pointer: it is only reclaimed when the registry
// proves the library allocated it, so the lint's worry does not apply.
#[allow(clippy::not_unsafe_ptr_arg_deref)]
#[unsafe(no_mangle)]
pub extern "C" fn coax_string_free(s: *mut c_char) -> c_int {
    guard(|| {
        if s.is_null() {
            return Ok(());
        }
        let known = strings()
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(&(s as usize));
        if !known {
            return Err(failure(
                COAX_ERROR_HANDLE,
                "string was not returned by coax-bemt or was already freed",
            ));
        }
        // SAFETY: `s` came from `CString::into_raw` in `json_string` (it was
        // in the registry) and has just been removed from it, so it is
        // reclaimed exactly once.
        drop(unsafe { CString::from_raw(s) });
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handles_strings_and_errors_from_rust() {
        let mut h = 0u64;
        // SAFETY: a NUL-terminated literal and a valid output.
        assert_eq!(
            unsafe { coax_case_builtin(c"ramasamy".as_ptr(), &mut h) },
            COAX_OK
        );
        let mut r = CoaxTrimResult::default();
        // SAFETY: a valid output.
        assert_eq!(unsafe { coax_trim(h, 0.014, 0.25, &mut r) }, COAX_OK);
        assert!((r.upper.cp - r.lower.cp).abs() < 1e-8 && (r.upper.ct + r.lower.ct - 0.014).abs() < 1e-8);
        let mut s: *mut c_char = std::ptr::null_mut();
        // SAFETY: a valid output.
        assert_eq!(unsafe { coax_single_json(h, 8.0, &mut s) }, COAX_OK);
        assert_eq!(coax_string_free(s), COAX_OK);
        assert_eq!(coax_string_free(s), COAX_ERROR_HANDLE, "double free is refused");
        assert_eq!(coax_case_free(h), COAX_OK);
        assert_eq!(coax_case_free(h), COAX_ERROR_HANDLE);
        // SAFETY: a valid output.
        assert_eq!(unsafe { coax_trim(h, 0.014, 0.25, &mut r) }, COAX_ERROR_HANDLE);
        // SAFETY: null pointers are checked before any use.
        assert_eq!(
            unsafe { coax_case_builtin(std::ptr::null(), &mut h) },
            COAX_ERROR_NULL
        );
        // SAFETY: as above.
        assert_eq!(
            unsafe { coax_case_builtin(c"ramasamy".as_ptr(), std::ptr::null_mut()) },
            COAX_ERROR_NULL
        );
        let bad = [0xffu8, 0xfe, 0];
        // SAFETY: a NUL-terminated byte string (not UTF-8 on purpose).
        assert_eq!(
            unsafe { coax_case_builtin(bad.as_ptr().cast(), &mut h) },
            COAX_ERROR_UTF8
        );
        // SAFETY: coax_last_error returns a live NUL-terminated string.
        let msg = unsafe { CStr::from_ptr(coax_last_error()) }
            .to_str()
            .unwrap()
            .to_string();
        assert!(msg.contains("name") && msg.contains("UTF-8"), "{msg}");
    }
}
