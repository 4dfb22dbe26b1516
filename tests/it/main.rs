//! The integration tests, one test crate with a module per file, so that the
//! library's generic solver is compiled and linked once for all of them.
//! One file's tests run with its module's name as the filter, e.g.
//! `cargo test --release --test it cli::`.

mod common;

mod architecture;
mod biot_savart;
mod capi;
mod cli;
mod coaxial_trim;
#[cfg(feature = "derivatives")]
mod continuity;
mod fuzz_regressions;
mod invalid_input;
mod isolated_limits;
mod models;
mod newton;
mod physical_units;
mod plugins;
mod polar_cases;
mod properties;
mod report_html;
mod speeds;
mod tip_loss_kernel;
#[cfg(feature = "validation")]
mod validation;
mod vortex_coupling;
