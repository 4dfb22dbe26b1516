//! The fallback policy, once for every solve: which formulation runs first
//! and which runs when it fails ([`CoaxialMethod`]).

use crate::error::SolveError;
use crate::solve::results::SolvedBy;
use crate::solve::settings::CoaxialMethod;

/// Runs `nested` (the paper's coupling iteration inside the trim solver)
/// and `newton` (the monolithic Newton solve) as `method` says, and says
/// which produced the result. An input error ends at once; when both fail,
/// the error carries both reasons.
pub(crate) fn by_method<R>(
    method: CoaxialMethod,
    nested: impl FnOnce() -> Result<R, SolveError>,
    newton: impl FnOnce() -> Result<R, SolveError>,
) -> Result<(R, SolvedBy), SolveError> {
    let both_failed = |nested: SolveError, newton: SolveError| SolveError::FallbackFailed {
        nested: Box::new(nested),
        newton: Box::new(newton),
    };
    match method {
        CoaxialMethod::Nested => nested().map(|r| (r, SolvedBy::Nested)),
        CoaxialMethod::Newton => newton().map(|r| (r, SolvedBy::Newton)),
        CoaxialMethod::NestedThenNewton => match nested() {
            Ok(r) => Ok((r, SolvedBy::Nested)),
            Err(e @ SolveError::Input(_)) => Err(e),
            Err(first) => newton()
                .map(|r| (r, SolvedBy::NewtonFallback))
                .map_err(|second| both_failed(first, second)),
        },
        CoaxialMethod::NewtonThenNested => match newton() {
            Ok(r) => Ok((r, SolvedBy::Newton)),
            Err(e @ SolveError::Input(_)) => Err(e),
            Err(first) => nested()
                .map(|r| (r, SolvedBy::NestedFallback))
                .map_err(|second| both_failed(second, first)),
        },
    }
}
