//! Coupling models other than the paper's: the isolated rotor's station
//! coefficients (contract §5), independent rotors, Leishman's one-way model and
//! the coplanar limit.

use crate::traits::{Real, StationCoefficients};
use num_traits::Signed;

/// The coupling trait's partial-derivative methods for a model that is
/// generic over every `Real` (a unit struct): exact, by running the model's
/// own formulas in `Tangent` numbers.
macro_rules! exact_partials_by_tangents {
    () => {
        fn upper_station_partials(
            &self,
            s: &crate::traits::UpperStationInput<T>,
        ) -> crate::traits::UpperStationPartials<T> {
            crate::traits::upper_partials_by_tangents(self, s)
        }
        fn lower_station_partials(
            &self,
            s: &crate::traits::LowerStationInput<T>,
        ) -> crate::traits::LowerStationPartials<T> {
            crate::traits::lower_partials_by_tangents(self, s)
        }
    };
}

/// Isolated rotor, standard momentum theory with far-wake area ratio ½
/// (contract §5): λ = ½ λ_c + ½ √(λ_c² + T/F), i.e. dC_T = 4 F λ (λ − λ_c) r dr.
pub fn isolated_coefficients<T: Real>(climb: T) -> StationCoefficients<T> {
    let half = T::constant(0.5);
    StationCoefficients {
        prefactor: half,
        offset: half * climb,
        radicand: climb * climb,
    }
}

/// Independent rotors: each station sees only its own rotor, as if the other
/// were absent (the no-interaction baseline). Both rotors follow contract §5.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct IndependentCoupling;

impl<T: Real> crate::traits::CoaxialCoupling<T> for IndependentCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }

    exact_partials_by_tangents!();
}

/// Leishman's one-way coaxial BEMT (Leishman & Ananthan 2006; Leishman,
/// *Principles of Helicopter Aerodynamics*, 2nd ed., §3.8): the upper rotor
/// is an isolated rotor (contract §5); the lower rotor's stations inside the
/// upper rotor's contracted slipstream (r_l ≤ K_u r_u,tip) see the
/// slipstream's velocity as an added climb inflow,
/// λ_c,eff = λ_c + λ_iu(r_l/K_u) / K_u² (continuity through the contracted
/// streamtube), and solve the isolated equation with it; outside, the lower
/// rotor is isolated too. The lower rotor does not act on the upper.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct LeishmanCoupling;

/// The climb inflow a lower station inside the upper slipstream sees:
/// λ_c + λ_iu / K_u².
pub fn slipstream_climb_inflow<T: Real>(climb: T, upper_induced: T, contraction: T) -> T {
    climb + upper_induced / (contraction * contraction)
}

impl<T: Real> crate::traits::CoaxialCoupling<T> for LeishmanCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        isolated_coefficients(s.climb)
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        if s.inside_upper_wake {
            isolated_coefficients(slipstream_climb_inflow(s.climb, s.upper_induced, s.contraction))
        } else {
            isolated_coefficients(s.climb)
        }
    }

    exact_partials_by_tangents!();
}

/// Both rotors in one plane, as one rotor of twice the blades sharing the
/// thrust (Payne's coplanar limit): at each radius the momentum balance
/// carries both rotors' loading, 4 F λ (λ − λ_c) = T_u + T_l, so each
/// station solves λ = λ_c/2 + ½ √(λ_c² + T_other/F_other + T_own/F). The
/// contraction is 1 (same plane) whatever the wake model says. F is each
/// rotor's own N_b-blade Prandtl factor (equal for both at convergence, as
/// both see the same inflow); the 2N_b-blade factor of the combined rotor is
/// slightly closer to 1 near the tip, a difference left out.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CoplanarCoupling;

impl<T: Real> crate::traits::CoaxialCoupling<T> for CoplanarCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        let mut c = isolated_coefficients(s.climb);
        c.radicand += s.lower_loading / s.lower_tip_loss;
        c
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        let mut c = isolated_coefficients(s.climb);
        c.radicand += s.upper_loading / s.upper_tip_loss;
        c
    }
    fn fixed_contraction(&self) -> Option<T> {
        Some(T::one())
    }

    exact_partials_by_tangents!();
}

/// A two-way coupling from vortex theory, with no empirical constant. Each
/// rotor solves its own annulus momentum balance with the other rotor's
/// induced velocity as an external inflow λ_ext,
///
/// ```text
/// dC_T = 4 F λ_i (λ_c + λ_ext + λ_i) r dr,   λ = λ_c + λ_ext + λ_i,
/// ```
///
/// i.e. the isolated equation (contract §5) with the climb inflow λ_c + λ_ext:
///
/// - upper rotor: λ_ext = w(ζ) F_l λ_i,l, the lower rotor's annulus-mean
///   induced inflow scaled by [`cylinder_upstream_weight`], the axial
///   velocity a semi-infinite vortex cylinder (the lower rotor's
///   actuator-disk wake) induces on its axis a distance Z = ζ R upstream of
///   its disk, relative to its value at the disk. It is taken where the
///   pair map samples the lower rotor, r_l = K_u r_u (the same streamtube);
/// - lower rotor inside the upper rotor's contracted wake (r_l ≤ K_u r_tip):
///   λ_ext = F_u λ_i,u(r_l/K_u)/K_u² (continuity of the annulus's mean flow
///   through the contracted tube); outside it, λ_ext = 0.
///
/// What each rotor meets of the other is that rotor's annulus-mean induced
/// inflow F λ_i = T/(4 λ) ([`mean_induced_inflow`]), read off its momentum
/// balance dC_T = 4 F λ_i λ r dr: the two rotors turn relative to each
/// other, so each sees the other's wake averaged over the azimuth, and
/// Prandtl's F is the ratio of that average to the blade's own λ_i. (The
/// other rotor's total induced inflow λ − λ_c would count the first rotor's
/// own influence twice.) The blade's own λ_i = T/(4 F λ) would import the
/// blade tip's 0/0 (F and T → 0, λ_i rising to the zero-lift inflow) into
/// the other rotor at the wake's edge, where the discretised model's slopes
/// in the geometry then swing by about 10 % over every station width, at any
/// station count; with the mean they converge (docs/MODEL.md).
///
/// Its limits: at ζ = 0 with K_u = 1 the two balances add up to the
/// coplanar rotor's, 4 F λ (λ − λ_c) = T_u + T_l ([`CoplanarCoupling`]),
/// where F = 1 (inboard of the tip-loss region); as ζ → ∞, w → 0 and the
/// upper rotor is isolated, and the lower rotor sees the upper rotor's
/// mean slipstream ([`LeishmanCoupling`]'s, with F λ_i,u in place of
/// λ_i,u = λ_u − λ_c).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct VortexCoupling;

/// The on-axis weight of a semi-infinite vortex cylinder of radius R at a
/// distance Z = ζ R upstream of its start, relative to its value at the
/// start: w(ζ) = 1 − ζ/√(1 + ζ²), written as 1 / (s (s + ζ)) with
/// s = √(1 + ζ²), which has no cancellation far from the disk. w(0) = 1,
/// w → 1/(2ζ²) as ζ → ∞.
pub fn cylinder_upstream_weight<T: Real>(separation_over_radius: T) -> T {
    let z = separation_over_radius;
    let s = (T::one() + z * z).sqrt();
    T::one() / (s * (s + z))
}

/// A rotor station's own induced inflow from its momentum balance
/// dC_T = 4 F λ_i λ r dr: λ_i = T / (4 F λ), with T = dC_T/(r dr) its
/// loading, F its tip-loss factor and λ its total inflow.
///
/// With s = √(|T|/(4F)), the balance's root λ = v/2 + √(v²/4 + s²) (v =
/// λ_c + λ_ext) is at least 0.8 s unless v < −0.45 s, an external inflow
/// upward through the disk of nearly half the station's own induced scale.
/// The denominator is held at 0.8 s: that keeps a solver's iterate away from
/// the pole at λ = 0 (λ_i ≤ 1.25 s; without it the monolithic Newton solve
/// of the Harrington rotors at C_T ≤ 0.002 wanders off from its cold start)
/// and leaves every other solution exact. Measured: the bound is active only
/// at a few inboard upper stations behind the lower rotor's negative inboard
/// loading at C_T = 0.001 on Harrington rotor 1 (upper C_T changed by 4e-4
/// relative); at 0.5 s Newton's cold start fails there, at 1.0 s the
/// change is 5e-3.
/// Zero for an unloaded station at λ ≤ 0 (an unloaded start in hover).
pub fn own_induced_inflow<T: Real>(loading: T, tip_loss: T, inflow: T) -> T {
    mean_induced_inflow(loading, tip_loss, inflow) / tip_loss
}

/// A rotor station's annulus-mean induced inflow from its momentum balance
/// dC_T = 4 (F λ_i) λ r dr: F λ_i = T / (4 λ), the azimuthal mean of the
/// induced inflow over the annulus, of which Prandtl's F is the ratio to
/// the blade's own λ_i ([`own_induced_inflow`]). It is what the annulus's
/// mass flow carries, and so what a rotor that turns relative to this
/// one meets of its wake. Unlike λ_i it has no 0/0 at the blade tip,
/// where F → 0 and T → 0 together and λ_i rises to the zero-lift inflow:
/// F λ_i falls smoothly to zero there. λ is held at 0.8 √(|T|/(4F)), the
/// floor that [`own_induced_inflow`] (this over F) documents.
pub fn mean_induced_inflow<T: Real>(loading: T, tip_loss: T, inflow: T) -> T {
    let quarter = T::constant(0.25);
    let floor = T::constant(0.8) * (Signed::abs(&loading) * quarter / tip_loss).sqrt();
    let inflow = inflow.max(floor);
    if inflow > T::zero() {
        quarter * loading / inflow
    } else {
        T::zero()
    }
}

/// The climb inflow an upper station sees under [`VortexCoupling`]:
/// λ_c + w(ζ) λ_i,l.
pub fn upstream_climb_inflow<T: Real>(climb: T, weight: T, lower_induced: T) -> T {
    climb + weight * lower_induced
}

impl<T: Real> crate::traits::CoaxialCoupling<T> for VortexCoupling {
    fn upper_station(&self, s: &crate::traits::UpperStationInput<T>) -> StationCoefficients<T> {
        let lower_induced = mean_induced_inflow(s.lower_loading, s.lower_tip_loss, s.lower_inflow);
        let weight = cylinder_upstream_weight(s.separation_over_radius);
        isolated_coefficients(upstream_climb_inflow(s.climb, weight, lower_induced))
    }
    fn lower_station(&self, s: &crate::traits::LowerStationInput<T>) -> StationCoefficients<T> {
        if s.inside_upper_wake {
            let upper_inflow = s.climb + s.upper_induced;
            let upper_mean = mean_induced_inflow(s.upper_loading, s.upper_tip_loss, upper_inflow);
            isolated_coefficients(slipstream_climb_inflow(s.climb, upper_mean, s.contraction))
        } else {
            isolated_coefficients(s.climb)
        }
    }

    exact_partials_by_tangents!();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::traits::{
        CoaxialCoupling, LowerStationInput, LowerStationPartials, UpperStationInput, UpperStationPartials,
        central_difference,
    };

    fn close(a: &StationCoefficients<f64>, b: &StationCoefficients<f64>) -> bool {
        let near = |x: f64, y: f64| (x - y).abs() <= 1e-6 * (x.abs() + 1e-3);
        near(a.prefactor, b.prefactor) && near(a.offset, b.offset) && near(a.radicand, b.radicand)
    }

    fn difference(f: impl Fn(f64) -> StationCoefficients<f64>, x: f64) -> StationCoefficients<f64> {
        StationCoefficients {
            prefactor: central_difference(|v| f(v).prefactor, x),
            offset: central_difference(|v| f(v).offset, x),
            radicand: central_difference(|v| f(v).radicand, x),
        }
    }

    #[test]
    fn vortex_partials_are_exact_against_central_differences() {
        let c = VortexCoupling;
        for (climb, zeta, lower_loading) in [(0.0, 0.3, 0.003), (0.03, 1.2, 0.004), (0.0, 0.5, -0.0005)] {
            let u = UpperStationInput {
                climb,
                contraction: 0.87,
                far_wake_contraction: 0.78,
                separation_over_radius: zeta,
                radius: 0.7,
                other_tip_radius: 1.0,
                own_induced_previous: 0.05,
                lower_loading,
                lower_inflow: 0.09,
                lower_tip_loss: 0.9,
            };
            let UpperStationPartials {
                own_induced,
                lower_loading: dl,
                lower_inflow,
                lower_tip_loss,
                contraction,
            } = c.upper_station_partials(&u);
            let up = |g: &dyn Fn(f64) -> UpperStationInput<f64>, x| difference(|v| c.upper_station(&g(v)), x);
            let fd = [
                up(
                    &|v| UpperStationInput {
                        own_induced_previous: v,
                        ..u
                    },
                    u.own_induced_previous,
                ),
                up(
                    &|v| UpperStationInput {
                        lower_loading: v,
                        ..u
                    },
                    u.lower_loading,
                ),
                up(&|v| UpperStationInput { lower_inflow: v, ..u }, u.lower_inflow),
                up(
                    &|v| UpperStationInput {
                        lower_tip_loss: v,
                        ..u
                    },
                    u.lower_tip_loss,
                ),
                up(&|v| UpperStationInput { contraction: v, ..u }, u.contraction),
            ];
            for (exact, fd) in [own_induced, dl, lower_inflow, lower_tip_loss, contraction]
                .iter()
                .zip(&fd)
            {
                assert!(close(exact, fd), "{exact:?} vs {fd:?}");
            }
            // The lower rotor's data do act on the upper rotor.
            assert!(lower_inflow.offset != 0.0 && dl.offset != 0.0);
            for inside_upper_wake in [true, false] {
                let l = LowerStationInput {
                    climb,
                    contraction: 0.87,
                    far_wake_contraction: 0.78,
                    separation_over_radius: zeta,
                    radius: 0.7,
                    other_tip_radius: 1.0,
                    inside_upper_wake,
                    upper_loading: 0.004,
                    upper_induced: 0.06,
                    upper_tip_loss: 0.9,
                };
                let LowerStationPartials {
                    upper_loading,
                    upper_induced,
                    upper_tip_loss,
                    contraction,
                } = c.lower_station_partials(&l);
                let lo =
                    |g: &dyn Fn(f64) -> LowerStationInput<f64>, x| difference(|v| c.lower_station(&g(v)), x);
                let fd = [
                    lo(
                        &|v| LowerStationInput {
                            upper_loading: v,
                            ..l
                        },
                        l.upper_loading,
                    ),
                    lo(
                        &|v| LowerStationInput {
                            upper_induced: v,
                            ..l
                        },
                        l.upper_induced,
                    ),
                    lo(
                        &|v| LowerStationInput {
                            upper_tip_loss: v,
                            ..l
                        },
                        l.upper_tip_loss,
                    ),
                    lo(&|v| LowerStationInput { contraction: v, ..l }, l.contraction),
                ];
                for (exact, fd) in [upper_loading, upper_induced, upper_tip_loss, contraction]
                    .iter()
                    .zip(&fd)
                {
                    assert!(close(exact, fd), "{exact:?} vs {fd:?}");
                }
                assert_eq!(inside_upper_wake, upper_loading.offset != 0.0);
            }
        }
    }

    #[test]
    fn vortex_stations_by_hand() {
        // Upper: F_l λ_il = T_l/(4 λ_l), climb λ_c + w F_l λ_il; lower
        // inside: climb λ_c + F_u λ_iu/K_u² with F_u λ_iu = T_u'/(4 λ_u).
        let u = UpperStationInput {
            climb: 0.01,
            contraction: 0.9,
            far_wake_contraction: 0.78,
            separation_over_radius: 0.75,
            radius: 0.7,
            other_tip_radius: 1.0,
            own_induced_previous: 0.05,
            lower_loading: 0.003,
            lower_inflow: 0.09,
            lower_tip_loss: 0.9,
        };
        let w = 1.0 - 0.75 / 1.25;
        let v = 0.01 + w * 0.003 / (4.0 * 0.09);
        let got = VortexCoupling.upper_station(&u);
        assert!((got.offset - 0.5 * v).abs() < 1e-15 && (got.radicand - v * v).abs() < 1e-15);
        assert_eq!(got.prefactor, 0.5);
        let l = LowerStationInput {
            climb: 0.01,
            contraction: 0.9,
            far_wake_contraction: 0.78,
            separation_over_radius: 0.75,
            radius: 0.7,
            other_tip_radius: 1.0,
            inside_upper_wake: true,
            upper_loading: 0.004,
            upper_induced: 0.06,
            upper_tip_loss: 0.95,
        };
        let v = 0.01 + 0.004 / (4.0 * 0.07) / 0.81;
        let got = VortexCoupling.lower_station(&l);
        assert!((got.offset - 0.5 * v).abs() < 1e-15 && (got.radicand - v * v).abs() < 1e-15);
        // The pole is bounded: λ held at 0.8 √(|T|/(4F)).
        let s = (0.004f64 / (4.0 * 0.95)).sqrt();
        assert!((own_induced_inflow(0.004, 0.95, 1e-9) - 0.004 / (4.0 * 0.95 * 0.8 * s)).abs() < 1e-15);
        assert_eq!(own_induced_inflow(0.0, 1.0, 0.0), 0.0);
    }
}
