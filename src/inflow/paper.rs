//! The paper's coaxial coupling, eqs. 17-19, in the reference form of contract §6.

use crate::checks::finite;
use crate::error::InputError;
use crate::traits::{
    CoaxialCoupling, LowerStationInput, LowerStationPartials, Real, StationCoefficients, UpperStationInput,
    UpperStationPartials,
};
use serde::{Deserialize, Serialize};

/// The prefactor of the upper rotor's square root (contract §6, ambiguity 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UpperPrefactor {
    /// P_u = K_t², as eqs. 12-14 derive it (the reference).
    #[default]
    Kt2,
    /// P_u = K_l², as eqs. 13-15 and 18 print it.
    Kl2,
}

/// The paper's iterative coupling (eqs. 17-19):
///
/// upper: λ_u = P_u √(λ_c² + T_u/F + T_l) + (1 − P_u) λ_c − K_u² λ_il + A λ_il
///
/// lower, inside the upper wake: λ_l = K_l² √(λ_c² + T_u' + T_l/F)
/// + (1 − K_l²) λ_c − B λ_iu; outside: λ_l = K_l² √(λ_c² + T_l/F) + (1 − K_l²) λ_c.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperCoupling<T> {
    /// The empirical lower-on-upper constant of eq. 18 (the paper's first A; 0.5).
    pub lower_on_upper: T,
    /// The empirical upper-on-lower constant of eq. 19 (the paper's B; 0.12).
    pub upper_on_lower: T,
    /// Which prefactor the upper rotor's square root carries.
    pub upper_prefactor: UpperPrefactor,
}

impl<T: Real> Default for PaperCoupling<T> {
    fn default() -> Self {
        Self {
            lower_on_upper: T::constant(0.5),
            upper_on_lower: T::constant(0.12),
            upper_prefactor: UpperPrefactor::Kt2,
        }
    }
}

impl<T: Real> PaperCoupling<T> {
    /// The same model in tangent numbers: its partials by forward-mode
    /// differentiation, the check on the closed-form ones.
    #[cfg(test)]
    fn lifted(&self) -> PaperCoupling<crate::traits::Tangent<T>> {
        use crate::traits::Tangent;
        PaperCoupling {
            lower_on_upper: Tangent::constant(self.lower_on_upper),
            upper_on_lower: Tangent::constant(self.upper_on_lower),
            upper_prefactor: self.upper_prefactor,
        }
    }

    /// Checks that the constants are finite.
    pub fn validate(&self) -> Result<(), InputError> {
        finite("coupling.a", self.lower_on_upper)?;
        finite("coupling.b", self.upper_on_lower)?;
        Ok(())
    }
}

/// K_l = K_t / K_u, the lower-to-far-wake contraction (so that K_t = K_u K_l).
pub fn lower_contraction<T: Real>(contraction: T, far_wake_contraction: T) -> T {
    far_wake_contraction / contraction
}

/// λ_il at the lower rotor inside the upper wake (eq. 17):
/// λ_il = λ_l − λ_c − λ_iu / K_u².
pub fn lower_induced_inside_wake<T: Real>(lower_inflow: T, climb: T, upper_induced: T, contraction: T) -> T {
    lower_inflow - climb - upper_induced / (contraction * contraction)
}

impl<T: Real> CoaxialCoupling<T> for PaperCoupling<T> {
    /// Eq. 18 (contract §6). Every upper station maps inside the upper wake, so
    /// λ_il takes the inside branch of eq. 17.
    fn upper_station(&self, s: &UpperStationInput<T>) -> StationCoefficients<T> {
        let ku2 = s.contraction * s.contraction;
        let prefactor = match self.upper_prefactor {
            UpperPrefactor::Kt2 => s.far_wake_contraction * s.far_wake_contraction,
            UpperPrefactor::Kl2 => {
                let kl = lower_contraction(s.contraction, s.far_wake_contraction);
                kl * kl
            }
        };
        let lower_induced =
            lower_induced_inside_wake(s.lower_inflow, s.climb, s.own_induced_previous, s.contraction);
        StationCoefficients {
            prefactor,
            offset: (T::one() - prefactor) * s.climb - (ku2 - self.lower_on_upper) * lower_induced,
            radicand: s.climb * s.climb + s.lower_loading,
        }
    }

    /// Eq. 19 (contract §6), both branches.
    fn lower_station(&self, s: &LowerStationInput<T>) -> StationCoefficients<T> {
        let kl = lower_contraction(s.contraction, s.far_wake_contraction);
        let kl2 = kl * kl;
        let still_air = (T::one() - kl2) * s.climb;
        if s.inside_upper_wake {
            StationCoefficients {
                prefactor: kl2,
                offset: still_air - self.upper_on_lower * s.upper_induced,
                radicand: s.climb * s.climb + s.upper_loading,
            }
        } else {
            StationCoefficients {
                prefactor: kl2,
                offset: still_air,
                radicand: s.climb * s.climb,
            }
        }
    }

    /// ∂(P, D, E) of eq. 18 in closed form (differentiated by hand; a unit
    /// test checks them against the same formulas in tangent numbers):
    /// with λ_il = λ_l − λ_c − λ_iu/K_u² and D = (1 − P) λ_c − (K_u² − A) λ_il,
    /// ∂D/∂λ_iu = (K_u² − A)/K_u², ∂D/∂λ_l = −(K_u² − A), ∂E/∂T_l = 1, and
    /// ∂/∂K_u: ∂P (zero for P = K_t², −2K_t²/K_u³ for P = K_l²),
    /// ∂D = −∂P λ_c − 2 K_u λ_il − (K_u² − A) 2 λ_iu/K_u³.
    fn upper_station_partials(&self, s: &UpperStationInput<T>) -> UpperStationPartials<T> {
        let zero = T::zero();
        let only = |prefactor, offset, radicand| StationCoefficients {
            prefactor,
            offset,
            radicand,
        };
        let ku = s.contraction;
        let ku2 = ku * ku;
        let weight = ku2 - self.lower_on_upper;
        let lower_induced = lower_induced_inside_wake(s.lower_inflow, s.climb, s.own_induced_previous, ku);
        let dprefactor_dk = match self.upper_prefactor {
            UpperPrefactor::Kt2 => zero,
            UpperPrefactor::Kl2 => lower_prefactor_contraction_slope(ku, s.far_wake_contraction),
        };
        let two = T::constant(2.0);
        UpperStationPartials {
            own_induced: only(zero, weight / ku2, zero),
            lower_loading: only(zero, zero, T::one()),
            lower_inflow: only(zero, -weight, zero),
            lower_tip_loss: only(zero, zero, zero),
            contraction: only(
                dprefactor_dk,
                -dprefactor_dk * s.climb
                    - two * ku * lower_induced
                    - weight * two * s.own_induced_previous / (ku2 * ku),
                zero,
            ),
        }
    }

    /// ∂(P, D, E) of eq. 19 in closed form (checked as the upper ones):
    /// P = K_l² = (K_t/K_u)², ∂P/∂K_u = −2K_t²/K_u³; D = (1 − P) λ_c − B λ_iu
    /// inside the wake (∂D/∂λ_iu = −B), (1 − P) λ_c outside; ∂D/∂K_u =
    /// −∂P/∂K_u λ_c; ∂E/∂T_u' = 1 inside.
    fn lower_station_partials(&self, s: &LowerStationInput<T>) -> LowerStationPartials<T> {
        let zero = T::zero();
        let only = |prefactor, offset, radicand| StationCoefficients {
            prefactor,
            offset,
            radicand,
        };
        let dprefactor_dk = lower_prefactor_contraction_slope(s.contraction, s.far_wake_contraction);
        let contraction = only(dprefactor_dk, -dprefactor_dk * s.climb, zero);
        if s.inside_upper_wake {
            LowerStationPartials {
                upper_loading: only(zero, zero, T::one()),
                upper_induced: only(zero, -self.upper_on_lower, zero),
                upper_tip_loss: only(zero, zero, zero),
                contraction,
            }
        } else {
            LowerStationPartials {
                upper_loading: only(zero, zero, zero),
                upper_induced: only(zero, zero, zero),
                upper_tip_loss: only(zero, zero, zero),
                contraction,
            }
        }
    }
}

/// ∂(K_l²)/∂K_u with K_l = K_t/K_u: −2 K_t²/K_u³.
fn lower_prefactor_contraction_slope<T: Real>(contraction: T, far_wake_contraction: T) -> T {
    let kl = lower_contraction(contraction, far_wake_contraction);
    -T::constant(2.0) * kl * kl / contraction
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traits::{lower_partials_by_tangents, upper_partials_by_tangents};

    #[test]
    fn upper_station_by_hand() {
        let c = PaperCoupling::<f64>::default();
        let s = UpperStationInput {
            climb: 0.01,
            contraction: 0.9,
            far_wake_contraction: 0.78,
            separation_over_radius: 0.5,
            radius: 0.7,
            other_tip_radius: 1.0,
            own_induced_previous: 0.05,
            lower_loading: 0.003,
            lower_inflow: 0.09,
            lower_tip_loss: 0.9,
        };
        let coeffs = c.upper_station(&s);
        let lil = 0.09 - 0.01 - 0.05 / 0.81;
        assert!((coeffs.prefactor - 0.6084).abs() < 1e-15);
        assert!((coeffs.offset - ((1.0 - 0.6084) * 0.01 - (0.81 - 0.5) * lil)).abs() < 1e-15);
        assert!((coeffs.radicand - (1e-4 + 0.003)).abs() < 1e-15);
        let literal = PaperCoupling {
            upper_prefactor: UpperPrefactor::Kl2,
            ..c
        };
        let kl = 0.78 / 0.9;
        assert!((literal.upper_station(&s).prefactor - kl * kl).abs() < 1e-15);
    }

    #[test]
    fn closed_form_partials_are_the_tangent_number_partials() {
        // Both prefactor variants, both lower branches, hover and climb,
        // against the same formulas run in tangent numbers.
        let close = |a: &StationCoefficients<f64>, b: &StationCoefficients<f64>| {
            let near = |x: f64, y: f64| (x - y).abs() <= 1e-14 * (1.0 + y.abs());
            near(a.prefactor, b.prefactor) && near(a.offset, b.offset) && near(a.radicand, b.radicand)
        };
        for upper_prefactor in [UpperPrefactor::Kt2, UpperPrefactor::Kl2] {
            let c = PaperCoupling {
                upper_prefactor,
                ..PaperCoupling::<f64>::default()
            };
            for climb in [0.0, 0.03] {
                let u = UpperStationInput {
                    climb,
                    contraction: 0.87,
                    far_wake_contraction: 0.78,
                    separation_over_radius: 0.5,
                    radius: 0.7,
                    other_tip_radius: 1.0,
                    own_induced_previous: 0.05,
                    lower_loading: 0.003,
                    lower_inflow: 0.09,
                    lower_tip_loss: 0.9,
                };
                let (a, b) = (
                    c.upper_station_partials(&u),
                    upper_partials_by_tangents(&c.lifted(), &u),
                );
                assert!(close(&a.own_induced, &b.own_induced), "{a:?} vs {b:?}");
                assert!(close(&a.lower_loading, &b.lower_loading), "{a:?} vs {b:?}");
                assert!(close(&a.lower_inflow, &b.lower_inflow), "{a:?} vs {b:?}");
                assert!(close(&a.lower_tip_loss, &b.lower_tip_loss), "{a:?} vs {b:?}");
                assert!(close(&a.contraction, &b.contraction), "{a:?} vs {b:?}");
                for inside_upper_wake in [true, false] {
                    let l = LowerStationInput {
                        climb,
                        contraction: 0.87,
                        far_wake_contraction: 0.78,
                        separation_over_radius: 0.5,
                        radius: 0.7,
                        other_tip_radius: 1.0,
                        inside_upper_wake,
                        upper_loading: 0.004,
                        upper_induced: 0.06,
                        upper_tip_loss: 0.9,
                    };
                    let (a, b) = (
                        c.lower_station_partials(&l),
                        lower_partials_by_tangents(&c.lifted(), &l),
                    );
                    assert!(close(&a.upper_loading, &b.upper_loading), "{a:?} vs {b:?}");
                    assert!(close(&a.upper_induced, &b.upper_induced), "{a:?} vs {b:?}");
                    assert!(close(&a.upper_tip_loss, &b.upper_tip_loss), "{a:?} vs {b:?}");
                    assert!(close(&a.contraction, &b.contraction), "{a:?} vs {b:?}");
                }
            }
        }
    }

    #[test]
    fn lower_station_by_hand_both_branches() {
        let c = PaperCoupling::<f64>::default();
        let mut s = LowerStationInput {
            climb: 0.02,
            contraction: 0.8,
            far_wake_contraction: 0.78,
            separation_over_radius: 0.5,
            radius: 0.7,
            other_tip_radius: 1.0,
            inside_upper_wake: true,
            upper_loading: 0.004,
            upper_induced: 0.06,
            upper_tip_loss: 0.9,
        };
        let kl2 = (0.78_f64 / 0.8).powi(2);
        let coeffs = c.lower_station(&s);
        assert!((coeffs.prefactor - kl2).abs() < 1e-15);
        assert!((coeffs.offset - ((1.0 - kl2) * 0.02 - 0.12 * 0.06)).abs() < 1e-15);
        assert!((coeffs.radicand - (4e-4 + 0.004)).abs() < 1e-15);
        s.inside_upper_wake = false;
        let coeffs = c.lower_station(&s);
        assert!((coeffs.offset - (1.0 - kl2) * 0.02).abs() < 1e-15);
        assert!((coeffs.radicand - 4e-4).abs() < 1e-15);
    }
}
