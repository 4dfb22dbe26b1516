//! # coax-bemt
//!
//! Blade element momentum theory for rotors in hover and axial climb, above
//! all coaxial rotors: the iterative coaxial BEMT of the paper in
//! `shared/paper/` (upper and lower inflow solved together, eqs. 17-19; a
//! Landgrebe wake contraction, eqs. 20-21; a Broyden trim to torque balance
//! and thrust, eq. 22), with the conventions docs/MODEL.md states.
//!
//! The physics is generic over [`Real`] (f32, f64, dual numbers) and built
//! from plug-in traits ([`traits`]): polar, tip loss, wake contraction,
//! coaxial coupling and trim solver.
//!
//! The crate is layered, each layer using only those before it:
//! [`traits`] (the contracts) ← [`models`] and [`wake`] (the plug-ins and
//! their assembly into rotors) ← [`inflow`] (the station equation, one
//! rotor's pass, the coupling models, the pair map) ← [`formulation`] (the
//! nested and monolithic systems) and [`trim`] (the solvers, free of
//! aerodynamics) ← [`solve`] (trim a point, sweep, fallback, starts,
//! reference rotors) ← the front ends ([`case`], [`report`], the C ABI).
//!
//! ```
//! use coax_bemt::{cases, SolverSettings};
//! let pair = cases::ramasamy::<f64>(50).unwrap();
//! let point = pair.trim(0.014, 0.25, 0.0, &SolverSettings::default()).unwrap();
//! let (u, l) = (&point.solution.upper, &point.solution.lower);
//! assert!((u.cp - l.cp).abs() < 1e-8);            // torque balance
//! assert!((u.ct + l.ct - 0.014).abs() < 1e-8);     // total thrust
//! ```
// Unsafe code is denied everywhere but the C ABI (`capi`), where each block
// carries a `// SAFETY:` line.
#![deny(unsafe_code)]
#![warn(missing_docs)]
// `!(x > 0)` is deliberate throughout: unlike `x <= 0` it is true for NaN,
// so every such guard also rejects non-finite values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "capi")]
#[allow(unsafe_code)]
pub mod capi;
pub mod case;
pub mod cases;
mod checks;
#[cfg(feature = "derivatives")]
mod dual;
pub mod error;
pub mod fit;
pub mod formulation;
pub mod inflow;
pub mod models;
pub mod report;
#[cfg(feature = "derivatives")]
pub mod sensitivity;
pub mod solve;
pub mod traits;
pub mod trim;
#[cfg(feature = "validation")]
pub mod validation;
pub mod wake;

pub use checks::MIN_THRUST;
pub use error::{InputError, SolveError};
pub use models::{CoaxialRotor, RotorModel};
pub use solve::{CoaxialMethod, CoaxialTrim, SolverSettings, Sweep};
pub use traits::Real;
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
