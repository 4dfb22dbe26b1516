//! The coaxial pair as the plug-ins make it: two rotors, a wake-contraction
//! model, a coupling model and the far-wake contraction K_t, with what the
//! wake model sees and gives (K_u, contract §7). How the pair is solved is the
//! formulations' and drivers' business ([`crate::solve`]).

use crate::checks::positive;
use crate::error::InputError;
use crate::models::rotor::RotorModel;
use crate::traits::{CoaxialCoupling, Polar, Real, TipLoss, WakeContraction, WakeInput};

/// A coaxial pair: two rotors, a wake-contraction model, a coupling model and
/// the far-wake contraction K_t.
#[derive(Debug, Clone)]
pub struct CoaxialRotor<T: Real, P, L, W, C> {
    /// The upper rotor.
    pub upper: RotorModel<T, P, L>,
    /// The lower rotor.
    pub lower: RotorModel<T, P, L>,
    /// Upper-to-lower wake contraction model (K_u).
    pub wake: W,
    /// Rotor-to-rotor coupling model.
    pub coupling: C,
    far_wake_contraction: T,
    wake_edge: WakeEdge,
}

/// How a rotor station's annulus sees the edges of the other rotor: the
/// upper wake's edge r = K_u r_tip,u for a lower station, the other blade's
/// span for both (the pair map, `inflow::pair`).
///
/// The sharp model (a radius is inside the upper wake or not, on the other
/// blade or not) is discretised either by each annulus's area or by its
/// midpoint alone. Both converge to the same limit as the stations are
/// refined; only the area-weighted edge is continuous in K_u, the
/// separation and the rotors' radii.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WakeEdge {
    /// Each station's annulus takes the upper wake (and the other blade's
    /// loading) over the part of its area inside it: a lower station that
    /// the edge crosses has the inside and outside coefficients weighted
    /// by area (the default).
    #[default]
    Area,
    /// A station is inside or outside as its midpoint is: the outputs step
    /// each time the edge crosses a station midpoint.
    Midpoint,
}

/// ∂K_u/∂C_T,u and ∂K_u/∂θ_u (per radian of the upper collective).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContractionSlopes<T> {
    /// ∂K_u/∂C_T,u.
    pub thrust: T,
    /// ∂K_u/∂θ_u, through the equivalent linear twist.
    pub collective: T,
}

impl<T, P, L, W, C> CoaxialRotor<T, P, L, W, C>
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// A coaxial pair. `far_wake_contraction` is K_t (0.78 in the paper).
    pub fn new(
        upper: RotorModel<T, P, L>,
        lower: RotorModel<T, P, L>,
        wake: W,
        coupling: C,
        far_wake_contraction: T,
    ) -> Result<Self, InputError> {
        positive("coupling.kt", far_wake_contraction)?;
        Ok(Self {
            upper,
            lower,
            wake,
            coupling,
            far_wake_contraction,
            wake_edge: WakeEdge::default(),
        })
    }
}

impl<T: Real, P, L, W, C> CoaxialRotor<T, P, L, W, C> {
    /// K_t.
    pub fn far_wake_contraction(&self) -> T {
        self.far_wake_contraction
    }

    /// How the stations see the wake's and the blades' edges.
    pub fn wake_edge(&self) -> WakeEdge {
        self.wake_edge
    }

    /// The same pair with the edges discretised by `edge`.
    pub fn with_wake_edge(mut self, edge: WakeEdge) -> Self {
        self.wake_edge = edge;
        self
    }

    /// Whether both rotors have the same geometry and speed (then a start
    /// solved for one serves both).
    pub fn rotors_alike(&self) -> bool {
        self.lower.geometry() == self.upper.geometry() && self.lower.speed_ratio() == self.upper.speed_ratio()
    }

    /// The lower rotor's rotational speed over the upper's, Ω_l/Ω_u (1
    /// unless set): the pair's coefficients are by the upper rotor's Ω R.
    pub fn speed_ratio(&self) -> T {
        self.lower.speed_ratio() / self.upper.speed_ratio()
    }

    /// The same pair with the lower rotor at `ratio` times the upper
    /// rotor's speed (Ω_l/Ω_u), the upper rotor the reference: every
    /// coefficient, inflow and output stays by the upper rotor's Ω R, the
    /// torque balance compares torques (C_Q,l = C_P,l/ratio), and the wake
    /// model sees the upper rotor's own loading. An error unless `ratio` is
    /// finite and positive.
    pub fn with_speed_ratio(mut self, ratio: T) -> Result<Self, InputError> {
        self.upper = self.upper.with_speed_ratio(T::one())?;
        self.lower = self.lower.with_speed_ratio(ratio)?;
        Ok(self)
    }

    /// What the wake model sees at separation Z/d with the upper rotor at
    /// thrust `ct_upper` and collective `collective_upper` (contract §7).
    pub fn wake_input(&self, z_over_d: T, ct_upper: T, collective_upper: T) -> WakeInput<T> {
        let g = self.upper.grid();
        WakeInput {
            separation_over_radius: T::constant(2.0) * z_over_d,
            upper_thrust: ct_upper,
            upper_solidity: self.upper.solidity(),
            upper_twist_deg: g.equivalent_linear_twist_deg(collective_upper),
            upper_blades: g.blades,
        }
    }

    /// How many lower stations lie inside the upper wake of contraction
    /// `contraction`: with the midpoint edge, the midpoints r ≤ K_u r_tip;
    /// with the area edge, the annulus boundaries r_root + k dr ≤ K_u r_tip
    /// (where the outputs have a kink in K_u).
    pub fn stations_in_upper_wake(&self, contraction: T) -> usize {
        let edge = contraction * self.upper.grid().tip_radius;
        let g = self.lower.grid();
        match self.wake_edge {
            WakeEdge::Midpoint => g.r.iter().filter(|r| **r <= edge).count(),
            WakeEdge::Area => (0..=g.len())
                .filter(|k| g.root_radius + T::constant(*k as f64) * g.dr <= edge)
                .count(),
        }
    }
}

impl<T: Real, P, L, W: WakeContraction<T>, C: CoaxialCoupling<T>> CoaxialRotor<T, P, L, W, C> {
    /// K_u at separation Z/d with the upper rotor at thrust `ct_upper` and
    /// collective `collective_upper`: the wake model's (eqs. 20-21 for
    /// Landgrebe's, contract §7) unless the coupling model fixes it. `Err`
    /// names the value when it is not finite and positive.
    pub fn contraction(&self, z_over_d: T, ct_upper: T, collective_upper: T) -> Result<T, String> {
        if let Some(k) = self.coupling.fixed_contraction() {
            return Ok(k);
        }
        let k = self
            .wake
            .upper_to_lower_contraction(&self.wake_input(z_over_d, ct_upper, collective_upper));
        if k.is_finite() && k > T::zero() {
            Ok(k)
        } else {
            Err(format!("wake contraction K_u = {}", k.to_f64()))
        }
    }

    /// The slopes of [`Self::contraction`] (zero where the coupling fixes K_u).
    pub fn contraction_slopes(&self, z_over_d: T, ct_upper: T, collective_upper: T) -> ContractionSlopes<T> {
        if self.coupling.fixed_contraction().is_some() {
            return ContractionSlopes {
                thrust: T::zero(),
                collective: T::zero(),
            };
        }
        let input = self.wake_input(z_over_d, ct_upper, collective_upper);
        let slopes = self.wake.contraction_slopes(&input);
        // θ_tw is linear in θ_u (degrees): d θ_tw / d θ_u [rad].
        let dtwist = T::one().to_degrees() * self.upper.grid().twist_slope_scale_deg;
        ContractionSlopes {
            thrust: slopes.thrust,
            collective: slopes.twist_deg * dtwist,
        }
    }
}
