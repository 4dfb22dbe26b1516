//! The isolated reference rotors of every coaxial point (contract §10) and the
//! loss and interference factors against them (eqs. 26-27).

use super::results::{CoaxialSolution, LossFactors, ReferenceRotors, positive_ratio};
use super::settings::SolverSettings;
use crate::checks::{check_climb, check_thrust};
use crate::error::{InputError, SolveError};
use crate::inflow::RotorLocals;
use crate::models::CoaxialRotor;
use crate::traits::{CoaxialCoupling, Polar, Real, TipLoss, TrimSolver, WakeContraction};
use std::cell::Cell;

/// The induced-power ratio of eq. 27, K_u/l = P_i,u/l / P_i,single (the
/// paper's second meaning of K_u).
pub fn induced_power_ratio<T: Real>(cp_induced: T, cp_induced_single: T) -> Option<T> {
    positive_ratio(cp_induced, cp_induced_single)
}

/// The rotor-on-rotor interference factor of eq. 26,
/// κ_u/l = K_u/l (C_T,req/2)^{3/2} / C_T,u/l^{3/2}; `None` without a ratio or
/// a positive thrust.
pub fn interference_factor<T: Real>(induced_power_ratio: Option<T>, ct_required: T, ct: T) -> Option<T> {
    let half_ct = (T::constant(0.5) * ct_required).pow_three_halves();
    if ct > T::zero() {
        induced_power_ratio.and_then(|r| positive_ratio(r * half_ct, ct.pow_three_halves()))
    } else {
        None
    }
}

/// The reference rotors of a trim ([`ReferenceRotors`]) with the required
/// thrust and climb ratio they were trimmed to, made by
/// [`CoaxialRotor::trim_references`] and held by the caller. A trim with
/// them ([`CoaxialRotor::trim_with_references`]) takes C_T,req and λ_c
/// from them, so they cannot be used at another thrust or climb; they
/// record the upper rotor's station and blade counts, and a pair of other
/// counts rejects them. Nothing else is checked: after changing the
/// pair's rotors (geometry, polar, tip loss) make them again.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimReferences<T> {
    ct_required: T,
    climb: T,
    stations: usize,
    blades: usize,
    rotors: ReferenceRotors<T>,
}

impl<T: Real> TrimReferences<T> {
    /// The required thrust C_T,req they were trimmed to.
    pub fn ct_required(&self) -> T {
        self.ct_required
    }
    /// The climb ratio λ_c.
    pub fn climb(&self) -> T {
        self.climb
    }
    /// The reference rotors.
    pub fn rotors(&self) -> &ReferenceRotors<T> {
        &self.rotors
    }
}

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// The isolated reference rotors of contract §10 at C_T,req and climb λ_c.
    pub fn reference_rotors<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<ReferenceRotors<T>, SolveError> {
        self.reference_rotors_in(ct_required, climb, settings, &Cell::default())
    }

    /// [`Self::reference_rotors`] with both isolated trims' station buffers
    /// taken from `locals` and left there (the two rotors have the upper
    /// rotor's stations).
    pub(super) fn reference_rotors_in<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        settings: &SolverSettings<T, S>,
        locals: &Cell<RotorLocals<T>>,
    ) -> Result<ReferenceRotors<T>, SolveError> {
        check_thrust(ct_required)?;
        check_climb(climb)?;
        let half = T::constant(0.5);
        let single = self
            .upper
            .trim_isolated_in(half * ct_required, climb, settings, locals)?;
        let doubled = self
            .upper
            .with_blades(2 * self.upper.geometry().blades())?
            .trim_isolated_in(ct_required, climb, settings, locals)?;
        Ok(ReferenceRotors {
            cp_induced_double_blades: doubled.performance.cp_induced,
            cp_induced_half_thrust: single.performance.cp_induced,
            fm_half_thrust: single.performance.fm,
            collective_half_thrust_deg: single.performance.collective_deg,
            inflow_half_thrust: single.sections.inflow,
            collective_double_blades_deg: doubled.performance.collective_deg,
            inflow_double_blades: doubled.sections.inflow,
        })
    }

    /// The reference rotors at C_T,req and climb λ_c
    /// ([`Self::reference_rotors`]) as a value the caller keeps, for
    /// [`Self::trim_with_references`]: a caller that trims this pair at
    /// many separations (or targets) at one thrust trims them once.
    pub fn trim_references<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<TrimReferences<T>, SolveError> {
        self.trim_references_in(ct_required, climb, settings, &Cell::default())
    }

    /// [`Self::trim_references`] in the station buffers `locals`
    /// ([`Self::reference_rotors_in`]).
    pub(super) fn trim_references_in<S: TrimSolver<T>>(
        &self,
        ct_required: T,
        climb: T,
        settings: &SolverSettings<T, S>,
        locals: &Cell<RotorLocals<T>>,
    ) -> Result<TrimReferences<T>, SolveError> {
        Ok(TrimReferences {
            ct_required,
            climb,
            stations: self.upper.grid().len(),
            blades: self.upper.geometry().blades(),
            rotors: self.reference_rotors_in(ct_required, climb, settings, locals)?,
        })
    }

    /// Rejects references made for a rotor of another station or blade
    /// count than this pair's upper rotor.
    pub(super) fn check_references(&self, references: &TrimReferences<T>) -> Result<(), InputError> {
        let (stations, blades) = (self.upper.grid().len(), self.upper.geometry().blades());
        if references.stations != stations || references.blades != blades {
            return Err(InputError::new(
                "references",
                format!(
                    "made for an upper rotor of {} stations and {} blades, this pair's has {stations} and {blades}",
                    references.stations, references.blades
                ),
            ));
        }
        Ok(())
    }

    /// Loss and interference factors (contract §10, eqs. 26-27); eq. 25's
    /// single-rotor factor κ cancels in eq. 26 and is not formed.
    pub fn loss_factors(
        ct_required: T,
        sol: &CoaxialSolution<T>,
        reference: &ReferenceRotors<T>,
    ) -> LossFactors<T> {
        let pi_coax = sol.upper.cp_induced + sol.lower.cp_induced;
        let pi_single = reference.cp_induced_half_thrust;
        let ratio_u = induced_power_ratio(sol.upper.cp_induced, pi_single);
        let ratio_l = induced_power_ratio(sol.lower.cp_induced, pi_single);
        LossFactors {
            kappa_sep: positive_ratio(pi_coax, reference.cp_induced_double_blades),
            kappa_int: positive_ratio(pi_coax, T::constant(2.0) * pi_single),
            induced_power_ratio_upper: ratio_u,
            induced_power_ratio_lower: ratio_l,
            kappa_upper: interference_factor(ratio_u, ct_required, sol.upper.ct),
            kappa_lower: interference_factor(ratio_l, ct_required, sol.lower.ct),
        }
    }
}
