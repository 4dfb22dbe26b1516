//! The formulations: the discrete equations of a rotor or a pair, arranged
//! for a solver. The paper's nested coupling iteration (contract §8) inside a
//! trim solver ([`nested`]), the monolithic system of every station inflow
//! and the collectives for Newton's method ([`monolithic`]), and the
//! isolated rotor's two counterparts ([`isolated`]). All are built from the
//! same station equation, blade-element sums and pair map ([`crate::inflow`]),
//! and both coaxial formulations share the trim residual whose Jacobian is
//! eq. 22 ([`TrimTarget::residual`]; the paper's trim step 1).

pub mod isolated;
pub mod monolithic;
pub mod nested;

use crate::checks::positive;
use crate::error::InputError;
use crate::inflow::CtCp;
use crate::traits::Real;

/// What the first trim equation asks for (the second is always the total
/// thrust C_Tu + C_Tl = C_T,req).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrimTarget<T> {
    /// C_Qu = C_Ql: the paper's torque balance (trim step 1).
    TorqueBalance,
    /// C_Tu = ratio · C_Tl: a prescribed upper-to-lower thrust ratio.
    ThrustRatio(T),
}

impl<T: Real> TrimTarget<T> {
    /// The trim residual (the paper's trim step 1, whose Jacobian is eq. 22):
    /// F_1 = C_Qu − C_Ql (or C_Tu − ratio C_Tl), F_2 = C_Tu + C_Tl − C_T,req,
    /// each rotor given as (C_T, C_Q) ([`CtCp::thrust_torque`]; C_Q = C_P
    /// for rotors at one speed).
    /// Both are linear in the rotors' C_T and C_P, so the same function gives
    /// the Jacobian's trim rows from their derivatives, with `ct_required` = 0.
    pub fn residual(&self, ct_required: T, upper: CtCp<T>, lower: CtCp<T>) -> [T; 2] {
        let first = match self {
            Self::TorqueBalance => upper.cp - lower.cp,
            Self::ThrustRatio(ratio) => upper.ct - *ratio * lower.ct,
        };
        [first, upper.ct + lower.ct - ct_required]
    }

    /// Rejects a thrust ratio that is not finite and positive.
    pub fn check(&self) -> Result<(), InputError> {
        if let Self::ThrustRatio(r) = self {
            positive("trim.thrust_ratio", *r)?;
        }
        Ok(())
    }
}
