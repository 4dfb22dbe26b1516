//! The command's standard output: every write through [`emit`], so that a
//! closed stdout (a reader such as `head` gone) ends the output quietly.

use crate::Failure;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// The exit code when stdout is closed early (a reader such as `head` went
/// away): the command finishes (its files are written), the rest of its
/// stdout is dropped, and it exits as if done.
pub(crate) const CLOSED_STDOUT_EXIT: u8 = 0;

/// Set once a write to stdout found it closed (a broken pipe).
pub(crate) static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Writes to stdout: a broken pipe marks stdout closed and drops this and
/// every later write; any other write error is a failure (exit code 1).
pub(crate) fn emit(args: std::fmt::Arguments) -> Result<(), Failure> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_fmt(args).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(Failure {
            code: 1,
            message: format!("cannot write to stdout: {e}"),
        }),
        Ok(()) => Ok(()),
    }
}

/// `print!` through [`emit`] (returns its failure from the function).
macro_rules! out {
    ($($t:tt)*) => { $crate::stdout::emit(format_args!($($t)*))? };
}

/// `println!` through [`emit`].
macro_rules! outln {
    () => { $crate::stdout::emit(format_args!("\n"))? };
    ($($t:tt)*) => { $crate::stdout::emit(format_args!("{}\n", format_args!($($t)*)))? };
}
