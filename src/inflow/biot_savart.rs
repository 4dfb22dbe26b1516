//! The Biot-Savart coupling: the vortex-theory coupling with the other
//! rotor's wake seen off the axis, through the velocity field of a
//! semi-infinite vortex cylinder with a finite core
//! ([`crate::wake::tube_axial_velocity`]).

use super::coupling::{isolated_coefficients, mean_induced_inflow};
use crate::traits::{
    LowerStationInput, LowerStationPartials, Real, StationCoefficients, Tangent, UpperStationInput,
    UpperStationPartials, lower_partials_by_tangents, upper_partials_by_tangents,
};
use crate::wake::tube_axial_velocity;

/// The vortex core radius of a wake's tube over the tube's radius, ε/R_w
/// (a Rosenhead-Moore core, Vatistas n = 1; [`crate::wake`]'s kernels). A
/// model rotor's tip vortex a revolution old has a viscous core of about
/// 0.1-0.2 chords (Ramasamy & Leishman 2007, JAHS 52(3)), 0.005-0.02 R at
/// the c/R of 0.05-0.1 of the built-in rotors, and wanders by a few per
/// cent of R (Bhagwat & Leishman 2000); 0.05 covers both and spans about
/// one station of a 30-station grid (Δr = 0.027 R), so that the grid
/// resolves the profile across the wall. Chosen before any comparison
/// with coaxial data, not fitted to it.
pub const CORE_OVER_RADIUS: f64 = 0.05;

/// The upper station's weight on the lower rotor's own induced inflow:
/// 2 u(r_u, −Z)/γ of the lower rotor's wake, a semi-infinite cylinder of
/// radius R_l (the lower tip radius) from the lower disk, core
/// [`CORE_OVER_RADIUS`] R_l, a distance Z = ζ R upstream of it, relative
/// to the zero-core disk value γ/2 ([`tube_axial_velocity`]). On the axis
/// with no core it is [`super::cylinder_upstream_weight`].
pub fn upstream_tube_weight<T: Real>(radius: T, tube_radius: T, separation: T) -> T {
    let core = T::constant(CORE_OVER_RADIUS) * tube_radius;
    T::constant(2.0) * tube_axial_velocity(radius, -separation, tube_radius, core)
}

/// The lower station's radial profile of the upper rotor's slipstream:
/// u(r_l, Z)/u(0, Z) of a semi-infinite cylinder of the contracted radius
/// R_w = K_u r_tip,u from the upper disk, core [`CORE_OVER_RADIUS`] R_w,
/// at the lower plane a distance Z = ζ R downstream ([`tube_axial_velocity`]):
/// 1 on the axis, about ½ on the wall, smooth across it, → 0 outside.
pub fn slipstream_profile<T: Real>(radius: T, tube_radius: T, separation: T) -> T {
    let core = T::constant(CORE_OVER_RADIUS) * tube_radius;
    let on_axis = tube_axial_velocity(T::zero(), separation, tube_radius, core);
    tube_axial_velocity(radius, separation, tube_radius, core) / on_axis
}

/// A two-way coupling from vortex theory seen off the axis, with no
/// constant fitted to coaxial data. As [`super::VortexCoupling`], each rotor
/// solves its own annulus momentum balance with the other rotor's induced
/// velocity as an external climb inflow λ_ext,
/// dC_T = 4 F λ_i (λ_c + λ_ext + λ_i) r dr, and meets the other rotor's
/// annulus-mean induced inflow F λ_i = T/(4λ), read off that rotor's balance
/// ([`mean_induced_inflow`], at the radius the pair map samples):
///
/// - upper station at r_u: λ_ext = F_l λ_i,l(K_u r_u) · [`upstream_tube_weight`]
///   (r_u, r_tip,l, ζ), the lower rotor's wake seen at the station's own
///   radius a distance Z upstream of the lower disk;
/// - lower station at r_l inside the upper wake: λ_ext = F_u λ_i,u(r_u)/K_u²
///   · [`slipstream_profile`](r_l, K_u r_tip,u, ζ), r_u = r_l/K_u: the mean
///   flow's continuity in the contracted tube with Biot-Savart's profile
///   across its wall. Outside the wake λ_ext = 0, which is where the mean
///   slipstream goes as r_u → r_tip,u (F → 0), so that no station sees a
///   step; the lower station the wake's edge crosses is split there as for
///   every coupling (`inflow::edge`).
///
/// Limits: ζ → ∞, the weight → 0 and the upper rotor is isolated; on the
/// axis with a zero core, both rotors' external inflows are
/// [`super::VortexCoupling`]'s (with the core, within (ε/R)² = 0.25 %).
/// Left out: the full superposition of nested tubes, one per annulus of
/// the other rotor, seen by every station (a dense coupling Jacobian), the
/// wake's contraction between the disks (the tube is a right cylinder of
/// the contracted radius) and its swirl.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct BiotSavartCoupling;

/// An upper station's coefficients with its tube weight given:
/// λ_ext = weight · F_l λ_i,l.
fn upper_weighted<T: Real>(s: &UpperStationInput<T>, weight: T) -> StationCoefficients<T> {
    let lower_mean = mean_induced_inflow(s.lower_loading, s.lower_tip_loss, s.lower_inflow);
    isolated_coefficients(s.climb + weight * lower_mean)
}

/// A lower station's coefficients with its slipstream profile given:
/// λ_ext = profile · F_u λ_i,u / K_u².
fn lower_profiled<T: Real>(s: &LowerStationInput<T>, profile: T) -> StationCoefficients<T> {
    let upper_mean = mean_induced_inflow(s.upper_loading, s.upper_tip_loss, s.climb + s.upper_induced);
    let k = s.contraction;
    isolated_coefficients(s.climb + profile * upper_mean / (k * k))
}

impl<T: Real> crate::traits::CoaxialCoupling<T> for BiotSavartCoupling {
    fn upper_station(&self, s: &UpperStationInput<T>) -> StationCoefficients<T> {
        let weight = upstream_tube_weight(s.radius, s.other_tip_radius, s.separation_over_radius);
        upper_weighted(s, weight)
    }
    fn lower_station(&self, s: &LowerStationInput<T>) -> StationCoefficients<T> {
        let tube_radius = s.contraction * s.other_tip_radius;
        lower_profiled(
            s,
            slipstream_profile(s.radius, tube_radius, s.separation_over_radius),
        )
    }
    /// By [`Tangent`] numbers through the cheap part only: the weight
    /// depends on no seeded input, so it is evaluated once, as a constant.
    fn upper_station_partials(&self, s: &UpperStationInput<T>) -> UpperStationPartials<T> {
        let weight = upstream_tube_weight(s.radius, s.other_tip_radius, s.separation_over_radius);
        upper_partials_by_tangents(&Prepared(Tangent::constant(weight)), s)
    }
    /// By [`Tangent`] numbers, the profile evaluated once with K_u seeded
    /// (the only seeded input it depends on) and passed on by the chain rule.
    fn lower_station_partials(&self, s: &LowerStationInput<T>) -> LowerStationPartials<T> {
        let k = Tangent::variable(s.contraction);
        let profile = slipstream_profile(
            Tangent::constant(s.radius),
            k * Tangent::constant(s.other_tip_radius),
            Tangent::constant(s.separation_over_radius),
        );
        lower_partials_by_tangents(&Prepared(profile), s)
    }
}

/// [`BiotSavartCoupling`] lifted to [`Tangent`] numbers with its station's
/// Biot-Savart factor already evaluated, with its slope in K_u (zero for
/// the upper station's weight, which K_u does not move): the lifted station
/// scales that slope by K_u's seeded slope (the chain rule), so that each
/// partial evaluates no tube.
struct Prepared<T>(Tangent<T>);

impl<T: Real> Prepared<T> {
    /// The factor as a number of the lifted station whose K_u is `k`.
    fn at(&self, k: Tangent<T>) -> Tangent<T> {
        Tangent {
            value: self.0.value,
            slope: self.0.slope * k.slope,
        }
    }
}

impl<T: Real> crate::traits::CoaxialCoupling<Tangent<T>> for Prepared<T> {
    fn upper_station(&self, s: &UpperStationInput<Tangent<T>>) -> StationCoefficients<Tangent<T>> {
        upper_weighted(s, self.at(s.contraction))
    }
    fn lower_station(&self, s: &LowerStationInput<Tangent<T>>) -> StationCoefficients<Tangent<T>> {
        lower_profiled(s, self.at(s.contraction))
    }
}

#[cfg(test)]
#[path = "biot_savart_tests.rs"]
mod tests;
