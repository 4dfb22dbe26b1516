//! The C ABI (feature `capi`): build a case from TOML, JSON or a built-in
//! name, trim a point, run the case's sweeps, solve the isolated rotor,
//! write the report folder; results as plain C structs (scalars) or JSON
//! strings (everything). The header is `include/coax_bemt.h`;
//! `tests/it/capi.rs` checks that it matches this file and runs C programs
//! against the library. The boundary machinery (registries, the panic
//! guard, pointer checks) is in `capi/boundary.rs`.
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

mod boundary;
mod results;
#[cfg(test)]
mod tests;

use crate::case::{CaseError, CaseFile};
use crate::report;
use boundary::{
    LAST_ERROR, build, cases, failure, guard, json_string, lookup, register, strings, text, write_out,
};
use results::{single_result, trim_result};
use std::ffi::{CStr, CString, c_char, c_int};
use std::path::Path;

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
    // SAFETY: forwarded caller contract.
    unsafe { case_from_text(toml, "toml", CaseFile::from_toml, base_dir, out_case) }
}

/// The body of [`coax_case_from_toml`] and [`coax_case_from_json`]: the
/// text at `source` (named `field` in errors) read by `parse`, built with
/// its files relative to `base_dir`, and registered in `*out_case`.
///
/// # Safety
/// As [`coax_case_from_toml`].
unsafe fn case_from_text(
    source: *const c_char,
    field: &str,
    parse: fn(&str) -> Result<CaseFile, CaseError>,
    base_dir: *const c_char,
    out_case: *mut u64,
) -> c_int {
    guard(|| {
        // SAFETY: forwarded caller contract on `source`.
        let t = unsafe { text(source, field) }?;
        let dir = if base_dir.is_null() {
            None
        } else {
            // SAFETY: forwarded caller contract on `base_dir`.
            Some(unsafe { text(base_dir, "base_dir") }?)
        };
        let case = build(parse(t)?, dir)?;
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
    // SAFETY: forwarded caller contract.
    unsafe { case_from_text(json, "json", CaseFile::from_json, base_dir, out_case) }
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

/// Trims the case at `ct` and `z_over_d` and writes the JSON of `trim
/// --json --sensitivities` to `*out_json`: the trim JSON with
/// `sensitivities.<output>.<parameter>` (every parameter that applies to
/// the case, per-rotor geometry included) and `non_differentiable`; free it
/// with [`coax_string_free`].
///
/// # Safety
/// `out_json` is valid for a write of a pointer.
#[cfg(feature = "derivatives")]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_trim_sensitivities_json(
    case: u64,
    ct: f64,
    z_over_d: f64,
    out_json: *mut *mut c_char,
) -> c_int {
    use crate::sensitivity::{Parameter, of_trim};
    guard(|| {
        let c = lookup(case)?;
        let mut j = report::trim_json(&c, Some(ct), Some(z_over_d))?;
        let s = of_trim(&c, &c.point(ct, z_over_d)?, &Parameter::applicable(&c))?;
        j.sensitivities = Some(s.by_name());
        j.non_differentiable = Some(s.non_differentiable);
        let s = json_string(&j)?;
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
/// separations. A call with `out` null and `capacity` 0 is a size query:
/// it sets `*out_count` and returns `COAX_OK` without solving. Otherwise,
/// when the count exceeds `capacity`, nothing is written and the call is
/// `COAX_ERROR_INPUT`. A separation that could not be trimmed has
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
        if capacity == 0 && out.is_null() {
            // A size query: `*out_count` is all the caller asked for.
            return Ok(());
        }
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

/// Runs the case's sweeps and writes the report folder `coax-bemt run`
/// writes to `out_dir` (created if missing): `sweep.csv`, `sweep.json` and
/// the SVG plots of the paper's figures, the same files byte for byte.
/// Points that cannot be trimmed are left out of the report; the call then
/// returns `COAX_ERROR_NO_CONVERGENCE` after writing it, with the failures
/// in `coax_last_error()`. A file that cannot be written is
/// `COAX_ERROR_OUTPUT` (the folder may then hold some of the files).
///
/// # Safety
/// `out_dir` is a NUL-terminated string.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn coax_write_report(case: u64, out_dir: *const c_char) -> c_int {
    guard(|| {
        let c = lookup(case)?;
        // SAFETY: forwarded caller contract on `out_dir`.
        let out = unsafe { text(out_dir, "out_dir") }?;
        let folder = report::write_report(&c, Path::new(out))?;
        if folder.failures.is_empty() {
            return Ok(());
        }
        let why: Vec<String> = folder
            .failures
            .iter()
            .map(|f| format!("C_T = {}, Z/d = {}: {}", f.ct_required, f.z_over_d, f.error))
            .collect();
        Err(failure(COAX_ERROR_NO_CONVERGENCE, why.join("; ")))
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
