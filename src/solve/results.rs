//! Results (contract §10): every output the paper shows, serde-serializable.

use crate::formulation::nested::{CouplingReport, CouplingSample};
use crate::inflow::RotorInflow;
use crate::models::StationGrid;
use crate::traits::Real;
use crate::trim::all_finite;
use serde::{Deserialize, Serialize};

/// `Some(x)` when x is finite.
pub fn finite_value<T: Real>(x: T) -> Option<T> {
    if x.is_finite() { Some(x) } else { None }
}

/// num / den when den > 0 and the quotient is finite.
pub fn positive_ratio<T: Real>(num: T, den: T) -> Option<T> {
    if den > T::zero() {
        finite_value(num / den)
    } else {
        None
    }
}

/// Figure of merit FM = C_T^{3/2} / (√2 C_P); `None` where it is undefined
/// (C_T < 0 or C_P ≤ 0).
pub fn figure_of_merit<T: Real>(ct: T, cp: T) -> Option<T> {
    if ct >= T::zero() {
        positive_ratio(ct.pow_three_halves(), T::constant(2.0).sqrt() * cp)
    } else {
        None
    }
}

/// Coaxial figure of merit by eq. 23: (C_Tu + C_Tl)^{3/2} / (√2 (C_Pu + C_Pl)).
pub fn coaxial_figure_of_merit_eq23<T: Real>(ct_u: T, ct_l: T, cp_u: T, cp_l: T) -> Option<T> {
    figure_of_merit(ct_u + ct_l, cp_u + cp_l)
}

/// Coaxial figure of merit by eq. 24: (C_Tu^{3/2} + C_Tl^{3/2}) / (√2 (C_Pu + C_Pl)).
pub fn coaxial_figure_of_merit_eq24<T: Real>(ct_u: T, ct_l: T, cp_u: T, cp_l: T) -> Option<T> {
    if ct_u >= T::zero() && ct_l >= T::zero() {
        positive_ratio(
            ct_u.pow_three_halves() + ct_l.pow_three_halves(),
            T::constant(2.0).sqrt() * (cp_u + cp_l),
        )
    } else {
        None
    }
}

/// One rotor's integrated performance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotorPerformance<T> {
    /// Thrust coefficient.
    pub ct: T,
    /// Power (= torque) coefficient.
    pub cp: T,
    /// Induced part of C_P (Σ λ dC_T, climb included).
    pub cp_induced: T,
    /// Profile part of C_P.
    pub cp_profile: T,
    /// Collective θ_0 (pitch at 0.75 R), degrees.
    pub collective_deg: T,
    /// FM = C_T^{3/2}/(√2 C_P); `None` where undefined.
    pub fm: Option<T>,
    /// Stations whose momentum equation had no admissible root (λ = D).
    pub stations_without_root: usize,
    /// Stations whose λ-F fixed point hit its cap.
    pub stations_unconverged: usize,
}

impl<T: Real> RotorPerformance<T> {
    /// From a solved rotor state at collective `collective` (radians).
    pub fn from_inflow(state: &RotorInflow<T>, collective: T) -> Self {
        Self {
            ct: state.ct,
            cp: state.cp(),
            cp_induced: state.cp_induced,
            cp_profile: state.cp_profile,
            collective_deg: collective.to_degrees(),
            fm: figure_of_merit(state.ct, state.cp()),
            stations_without_root: state.stations_without_root,
            stations_unconverged: state.stations_unconverged,
        }
    }
}

impl<T: Real> RotorPerformance<T> {
    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        all_finite(&[
            self.ct,
            self.cp,
            self.cp_induced,
            self.cp_profile,
            self.collective_deg,
        ])
    }
}

/// Sectional distributions along r.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sections<T> {
    /// Station radii.
    pub r: Vec<T>,
    /// dC_T/dr.
    pub dct_dr: Vec<T>,
    /// Total inflow ratio λ.
    pub inflow: Vec<T>,
    /// Angle of attack, degrees.
    pub alpha_deg: Vec<T>,
    /// Tip-loss factor F.
    pub tip_loss: Vec<T>,
}

impl<T: Real> Sections<T> {
    /// From a solved rotor state.
    pub fn from_inflow(grid: &StationGrid<T>, state: &RotorInflow<T>) -> Self {
        Self {
            r: grid.r.clone(),
            dct_dr: state.loading.clone(),
            inflow: state.inflow.clone(),
            alpha_deg: state.alpha.iter().map(|a| a.to_degrees()).collect(),
            tip_loss: state.tip_loss.clone(),
        }
    }
}

impl<T: Real> Sections<T> {
    /// No stations (no allocation), to be filled.
    pub(crate) fn empty() -> Self {
        Self {
            r: Vec::new(),
            dct_dr: Vec::new(),
            inflow: Vec::new(),
            alpha_deg: Vec::new(),
            tip_loss: Vec::new(),
        }
    }

    /// [`Self::from_inflow`] in the state's own buffers (moved, not
    /// copied; α turned into degrees in place).
    pub(crate) fn from_owned_inflow(grid: &StationGrid<T>, state: RotorInflow<T>) -> Self {
        let RotorInflow {
            inflow,
            tip_loss,
            loading,
            mut alpha,
            ..
        } = state;
        alpha.iter_mut().for_each(|a| *a = a.to_degrees());
        Self {
            r: grid.r.clone(),
            dct_dr: loading,
            inflow,
            alpha_deg: alpha,
            tip_loss,
        }
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        [
            &self.r,
            &self.dct_dr,
            &self.inflow,
            &self.alpha_deg,
            &self.tip_loss,
        ]
        .iter()
        .all(|v| all_finite(v))
    }
}

/// An isolated rotor's solution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IsolatedSolution<T> {
    /// Climb inflow ratio λ_c.
    pub climb_ratio: T,
    /// Integrated performance.
    pub performance: RotorPerformance<T>,
    /// Distributions.
    pub sections: Sections<T>,
    /// Trim iterations (0 at a prescribed collective).
    pub trim_iterations: usize,
    /// Final trim residual |C_T − C_T,req| (0 at a prescribed collective).
    pub trim_residual: T,
}

/// A coaxial pair solved at given collectives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoaxialSolution<T> {
    /// Separation Z/d.
    pub z_over_d: T,
    /// Climb inflow ratio λ_c.
    pub climb_ratio: T,
    /// Upper rotor.
    pub upper: RotorPerformance<T>,
    /// Lower rotor.
    pub lower: RotorPerformance<T>,
    /// Upper-to-lower wake contraction K_u (the wake model's output).
    pub ku: T,
    /// Lower-to-far-wake contraction K_l = K_t / K_u.
    pub kl: T,
    /// C_Tl / C_Tu (`None` when C_Tu = 0).
    pub thrust_ratio: Option<T>,
    /// Coaxial FM by eq. 23.
    pub fm_coax_eq23: Option<T>,
    /// Coaxial FM by eq. 24 (Ramasamy's modified FM).
    pub fm_coax_eq24: Option<T>,
    /// Upper rotor distributions.
    pub upper_sections: Sections<T>,
    /// Lower rotor distributions.
    pub lower_sections: Sections<T>,
    /// The coupling iteration of the final solve.
    pub coupling: CouplingReport<T>,
}

impl<T: Real> CoaxialSolution<T> {
    /// Whether every number is finite (undefined ratios are `None`).
    pub fn is_finite(&self) -> bool {
        self.upper.is_finite()
            && self.lower.is_finite()
            && all_finite(&[self.z_over_d, self.climb_ratio, self.ku, self.kl])
            && self.upper_sections.is_finite()
            && self.lower_sections.is_finite()
    }
}

/// The isolated reference rotors of contract §10 (upper geometry, same climb).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceRotors<T> {
    /// Induced C_P of the 2N_b-blade rotor trimmed to C_T,req (κ_sep).
    pub cp_induced_double_blades: T,
    /// Induced C_P of the N_b-blade rotor trimmed to C_T,req/2 (κ_int, κ_u/l).
    pub cp_induced_half_thrust: T,
    /// FM of the N_b-blade rotor at C_T,req/2.
    pub fm_half_thrust: Option<T>,
    /// Collective of the N_b-blade rotor at C_T,req/2, degrees.
    pub collective_half_thrust_deg: T,
    /// Inflow λ at each station of the N_b-blade rotor at C_T,req/2: the
    /// cold start of the monolithic solve. Not serialized.
    #[serde(skip, default = "Vec::new")]
    pub inflow_half_thrust: Vec<T>,
    /// Collective of the 2N_b-blade rotor at C_T,req, degrees.
    pub collective_double_blades_deg: T,
    /// Inflow λ at each station of the 2N_b-blade rotor at C_T,req: the
    /// monolithic solve's cold start (closer to the coaxial solution than
    /// the N_b-blade rotor at C_T,req/2). Not serialized.
    #[serde(skip, default = "Vec::new")]
    pub inflow_double_blades: Vec<T>,
}

/// Coaxial loss and interference factors (contract §10, eqs. 26-27).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LossFactors<T> {
    /// κ_sep = P_i,coax / P_i(2N_b blades, C_T,req); `None` when the
    /// reference induced power is not positive.
    pub kappa_sep: Option<T>,
    /// κ_int = P_i,coax / (2 P_i(N_b blades, C_T,req/2)); `None` likewise.
    pub kappa_int: Option<T>,
    /// Induced-power ratio of the upper rotor, P_i,u / P_i,single (eq. 27;
    /// the paper's second meaning of K_u); `None` likewise.
    pub induced_power_ratio_upper: Option<T>,
    /// Induced-power ratio of the lower rotor (eq. 27); `None` likewise.
    pub induced_power_ratio_lower: Option<T>,
    /// κ_u (eq. 26); `None` when C_Tu ≤ 0 or the reference is degenerate.
    pub kappa_upper: Option<T>,
    /// κ_l (eq. 26); `None` likewise.
    pub kappa_lower: Option<T>,
}

/// How a coaxial trim went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrimReport<T> {
    /// Which solve produced the point.
    pub solved_by: SolvedBy,
    /// Accepted trim iterations (Newton iterations for the monolithic solve).
    pub iterations: usize,
    /// Residual evaluations (each a full coupling solve).
    pub evaluations: usize,
    /// Final ‖F‖₂ = ‖[C_Qu − C_Ql, C_Tu + C_Tl − C_T,req]‖₂ (for the
    /// monolithic solve, of all 2N + 2 equations: stations and trim).
    pub residual_norm: T,
    /// ‖F‖₂ at the start and after each trim iteration.
    pub residual_history: Vec<T>,
    /// Coupling sweeps over all evaluations.
    pub coupling_sweeps: usize,
    /// C_T of both rotors at every coupling sweep of every evaluation, in
    /// order (the paper's Fig. 8).
    pub coupling_history: Vec<CouplingSample<T>>,
}

/// Which solve produced a coaxial point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolvedBy {
    /// The coupling iteration inside the trim solver (the reference).
    Nested,
    /// The monolithic Newton solve, as asked.
    Newton,
    /// The monolithic Newton solve, after the nested solve failed.
    NewtonFallback,
    /// The nested solve, after the monolithic Newton solve failed.
    NestedFallback,
}

/// A coaxial pair trimmed to torque balance and total thrust.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CoaxialTrim<T> {
    /// Required total thrust C_T,req.
    pub ct_required: T,
    /// The solution at the trimmed collectives.
    pub solution: CoaxialSolution<T>,
    /// Loss and interference factors.
    pub losses: LossFactors<T>,
    /// The isolated reference rotors behind the loss factors.
    pub reference: ReferenceRotors<T>,
    /// How the trim went.
    pub trim: TrimReport<T>,
}

/// A point of a sweep that could not be trimmed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepFailure<T> {
    /// Separation Z/d.
    pub z_over_d: T,
    /// The error, as text.
    pub error: String,
}

/// A sweep over separations at one C_T,req.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep<T> {
    /// Required total thrust.
    pub ct_required: T,
    /// Climb inflow ratio.
    pub climb_ratio: T,
    /// Trimmed points, in the order asked.
    pub points: Vec<CoaxialTrim<T>>,
    /// Points that could not be trimmed.
    pub failures: Vec<SweepFailure<T>>,
}
