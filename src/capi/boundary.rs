//! The boundary machinery of the C ABI: failures as codes and messages,
//! the thread's last error, the registries of live cases and returned
//! strings, the panic guard and the checked reading and writing of the
//! caller's pointers.

use super::{
    COAX_ERROR_HANDLE, COAX_ERROR_INPUT, COAX_ERROR_NO_CONVERGENCE, COAX_ERROR_NULL, COAX_ERROR_OUTPUT,
    COAX_ERROR_PANIC, COAX_ERROR_UTF8, COAX_OK,
};
use crate::SolveError;
use crate::case::{Case, CaseError, CaseFile};
use crate::report::ReportError;
use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, CString, c_char, c_int};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// A failure at the boundary: a code and a message.
pub(super) struct Failure {
    pub(super) code: c_int,
    pub(super) message: String,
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

impl From<ReportError> for Failure {
    fn from(e: ReportError) -> Self {
        match e {
            ReportError::Solve(e) => e.into(),
            ReportError::Write { .. } => failure(COAX_ERROR_OUTPUT, e.to_string()),
        }
    }
}

pub(super) fn failure(code: c_int, message: impl Into<String>) -> Failure {
    Failure {
        code,
        message: message.into(),
    }
}

thread_local! {
    pub(super) static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

pub(super) fn set_last_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

type Registry = Mutex<HashMap<u64, Arc<Case>>>;

pub(super) fn cases() -> &'static Registry {
    static CASES: OnceLock<Registry> = OnceLock::new();
    CASES.get_or_init(|| Mutex::new(HashMap::new()))
}

pub(super) fn strings() -> &'static Mutex<HashSet<usize>> {
    static STRINGS: OnceLock<Mutex<HashSet<usize>>> = OnceLock::new();
    STRINGS.get_or_init(|| Mutex::new(HashSet::new()))
}

static NEXT_HANDLE: AtomicU64 = AtomicU64::new(1);

pub(super) fn register(case: Case) -> u64 {
    let id = NEXT_HANDLE.fetch_add(1, Ordering::Relaxed);
    cases()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(id, Arc::new(case));
    id
}

pub(super) fn lookup(handle: u64) -> Result<Arc<Case>, Failure> {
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
pub(super) fn guard(body: impl FnOnce() -> Result<(), Failure>) -> c_int {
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
pub(super) unsafe fn text<'a>(ptr: *const c_char, field: &str) -> Result<&'a str, Failure> {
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
pub(super) unsafe fn write_out<T>(ptr: *mut T, value: T, field: &str) -> Result<(), Failure> {
    if ptr.is_null() {
        return Err(failure(COAX_ERROR_NULL, format!("{field}: null pointer")));
    }
    // SAFETY: non-null and valid for writes by the caller's contract;
    // `write` does not read or drop the old contents.
    unsafe { ptr.write(value) };
    Ok(())
}

/// A JSON string handed to the caller, registered for `coax_string_free`.
pub(super) fn json_string<T: serde::Serialize>(value: &T) -> Result<*mut c_char, Failure> {
    let s = serde_json::to_string_pretty(value).map_err(|e| failure(COAX_ERROR_OUTPUT, e.to_string()))?;
    let c = CString::new(s).map_err(|e| failure(COAX_ERROR_OUTPUT, e.to_string()))?;
    let ptr = c.into_raw();
    strings()
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .insert(ptr as usize);
    Ok(ptr)
}

pub(super) fn build(file: CaseFile, base_dir: Option<&str>) -> Result<Case, Failure> {
    Ok(file.build_in(base_dir.map(Path::new))?)
}
