//! One blade element (contract §3): its loading and profile power per unit
//! lift and drag coefficient, and the integrated thrust and power of a
//! rotor's elements. Every station pass and every linearisation forms them
//! here, so that both solution methods integrate the same sums.

use crate::traits::Real;

/// A blade element's factors at radius r with local solidity σ over an
/// annulus dr: the station loading T = dC_T/(r dr) = `lift` c_l, the
/// loading density q = dC_T/dr = `loading` c_l, and the profile power
/// dC_P,0 = `profile` c_d.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ElementScales<T> {
    /// ½ σ r.
    pub(crate) lift: T,
    /// ½ σ r².
    pub(crate) loading: T,
    /// ½ σ r³ dr.
    pub(crate) profile: T,
}

/// The factors of a blade element at radius `r`, solidity `solidity`,
/// annulus width `dr`.
pub(crate) fn element_scales<T: Real>(solidity: T, r: T, dr: T) -> ElementScales<T> {
    let lift = T::constant(0.5) * solidity * r;
    let loading = lift * r;
    ElementScales {
        lift,
        loading,
        profile: loading * r * dr,
    }
}

/// A rotor's integrated coefficients: C_T = Σ q dr, the induced power
/// C_P,i = Σ λ q dr (climb included) and the profile power C_P,0 = Σ ½ σ c_d r³ dr.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BladeSums<T> {
    pub(crate) ct: T,
    pub(crate) cp_induced: T,
    pub(crate) cp_profile: T,
}

impl<T: Real> BladeSums<T> {
    /// No elements yet.
    pub(crate) fn zero() -> Self {
        Self {
            ct: T::zero(),
            cp_induced: T::zero(),
            cp_profile: T::zero(),
        }
    }

    /// Adds an element of loading density `loading` and profile power
    /// `profile` at inflow `inflow` over an annulus `dr`.
    pub(crate) fn add(&mut self, inflow: T, loading: T, profile: T, dr: T) {
        self.ct += loading * dr;
        self.cp_induced += inflow * loading * dr;
        self.cp_profile += profile;
    }
}
