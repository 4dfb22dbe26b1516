//! One rotor's stations solved for given coefficients, and the integrated
//! thrust and power (contract §3).

use super::element::{BladeSums, element_scales};
use super::station::{StationIteration, StationTolerance, angle_of_attack};
use crate::models::{SectionPolars, StationGrid};
use crate::traits::kernels::LANES;
use crate::traits::{Polar, Real, StationCoefficients, TipLoss};

/// A rotor's integrated thrust and power coefficients, as the trim
/// equations see them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CtCp<T> {
    /// C_T.
    pub ct: T,
    /// C_P (= C_Q).
    pub cp: T,
}

/// The state of one rotor's stations: inflow, tip loss, loading, and the
/// integrated coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorInflow<T> {
    /// Total inflow λ at each station.
    pub inflow: Vec<T>,
    /// Tip-loss factor F at each station.
    pub tip_loss: Vec<T>,
    /// Loading density q = dC_T/dr at each station.
    pub loading: Vec<T>,
    /// Angle of attack α at each station, radians.
    pub alpha: Vec<T>,
    /// Whether each station's momentum equation had an admissible root.
    pub has_root: Vec<bool>,
    /// Thrust coefficient C_T = Σ dC_T.
    pub ct: T,
    /// Induced power λ dC_T summed (climb included).
    pub cp_induced: T,
    /// Profile power ½ σ c_d r³ dr summed.
    pub cp_profile: T,
    /// Stations without an admissible root (λ = D taken).
    pub stations_without_root: usize,
    /// Stations whose λ-F fixed point hit its cap.
    pub stations_unconverged: usize,
}

impl<T: Real> RotorInflow<T> {
    /// Zero loading and zero induced inflow (λ = λ_c) at `n` stations: the
    /// start of the coupling iteration for a rotor not yet solved (contract §8).
    pub fn unloaded(n: usize, climb: T) -> Self {
        Self {
            inflow: vec![climb; n],
            tip_loss: vec![T::one(); n],
            loading: vec![T::zero(); n],
            alpha: vec![T::zero(); n],
            has_root: vec![true; n],
            ct: T::zero(),
            cp_induced: T::zero(),
            cp_profile: T::zero(),
            stations_without_root: 0,
            stations_unconverged: 0,
        }
    }

    /// Total power C_P = induced + profile.
    pub fn cp(&self) -> T {
        self.cp_induced + self.cp_profile
    }

    /// C_T and C_P, as the trim equations take them.
    pub fn thrust_power(&self) -> CtCp<T> {
        CtCp {
            ct: self.ct,
            cp: self.cp(),
        }
    }

    /// Copies another state of the same size into this one (no allocation).
    pub fn copy_from(&mut self, other: &Self) {
        self.inflow.copy_from_slice(&other.inflow);
        self.tip_loss.copy_from_slice(&other.tip_loss);
        self.loading.copy_from_slice(&other.loading);
        self.alpha.copy_from_slice(&other.alpha);
        self.has_root.copy_from_slice(&other.has_root);
        self.ct = other.ct;
        self.cp_induced = other.cp_induced;
        self.cp_profile = other.cp_profile;
        self.stations_without_root = other.stations_without_root;
        self.stations_unconverged = other.stations_unconverged;
    }
}

/// Solves every station of one rotor at collective θ_0, with the momentum
/// coefficients that `coefficients(i, λ_i,previous)` gives, and integrates
/// dC_T = ½ σ c_l r² dr and dC_P = λ dC_T + ½ σ c_d r³ dr (contract §3) by the
/// blade-element sums every formulation shares.
/// Stations are warm-started from
/// the inflow already in `state`.
pub fn solve_rotor_stations<T, P, L, C>(
    grid: &StationGrid<T>,
    polars: SectionPolars<'_, P>,
    tip: &L,
    collective: T,
    tol: &StationTolerance<T>,
    state: &mut RotorInflow<T>,
    mut coefficients: C,
) where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: FnMut(usize, T) -> StationCoefficients<T>,
{
    let mut sums = BladeSums::zero();
    let (mut no_root, mut unconverged) = (0, 0);
    // Stations in groups of LANES, their fixed-point iterations in
    // lockstep: each station's iteration is one long dependent chain (tip
    // loss, root, secant), so interleaving independent stations lets the
    // processor overlap them. Every station takes exactly the steps it
    // would alone.
    let n = grid.len();
    for first in (0..n).step_by(LANES) {
        let lanes = LANES.min(n - first);
        // Each lane's station data, polar and iteration, started in
        // station order; a group's lanes beyond `lanes` hold copies of
        // lane 0 and are never visited.
        let start = |i: usize, coefficients: &mut C| {
            let s = grid.station_setup(i, collective);
            let coeffs = coefficients(i, state.inflow[i]);
            let it = StationIteration::start(polars.at(i), tip, &s, &coeffs, state.inflow[i], tol);
            (s, coeffs, it)
        };
        let (s0, c0, it0) = start(first, &mut coefficients);
        let (mut setups, mut coeffs, mut its) = ([s0; LANES], [c0; LANES], [it0; LANES]);
        let mut lane_polars = [polars.at(first); LANES];
        for lane in 1..lanes {
            (setups[lane], coeffs[lane], its[lane]) = start(first + lane, &mut coefficients);
            lane_polars[lane] = polars.at(first + lane);
        }
        // Each round evaluates the tip loss of every unfinished lane first,
        // then their roots: the evaluations are independent of one another.
        // The round's tip losses go to the model as one batch
        // (`TipLoss::factor_lanes`), lanes without a pending step inactive.
        // A lane's input is its station's, only the inflow changing from
        // round to round (an inactive lane keeps its last; the model
        // ignores it).
        let mut inputs = setups.map(|s| s.tip_loss_input(T::zero()));
        let mut factors = [T::zero(); LANES];
        loop {
            let mut active = [false; LANES];
            for lane in 0..lanes {
                if let Some(x) = its[lane].pending(tol) {
                    inputs[lane].inflow = x;
                    active[lane] = true;
                }
            }
            if !active.contains(&true) {
                break;
            }
            tip.factor_lanes(&inputs, &active, &mut factors);
            for lane in 0..lanes {
                if active[lane] {
                    its[lane].advance(
                        lane_polars[lane],
                        &setups[lane],
                        &coeffs[lane],
                        tol,
                        factors[lane],
                    );
                }
            }
        }
        // The group's outputs, each state slice cut to the group once.
        let group = first..first + lanes;
        let (inflow, tip_loss) = (
            &mut state.inflow[group.clone()],
            &mut state.tip_loss[group.clone()],
        );
        let (loading, alphas) = (&mut state.loading[group.clone()], &mut state.alpha[group.clone()]);
        let roots = &mut state.has_root[group];
        for lane in 0..lanes {
            let s = &setups[lane];
            let (polar, sol) = (lane_polars[lane], its[lane].solution());
            let alpha = angle_of_attack(s.pitch, sol.inflow, s.r);
            let scales = element_scales(s.solidity, s.r, grid.dr);
            let q = scales.loading * polar.cl(alpha);
            sums.add(sol.inflow, q, scales.profile * polar.cd(alpha), grid.dr);
            inflow[lane] = sol.inflow;
            tip_loss[lane] = sol.tip_loss;
            loading[lane] = q;
            alphas[lane] = alpha;
            roots[lane] = sol.has_root;
            no_root += usize::from(!sol.has_root);
            unconverged += usize::from(!sol.converged);
        }
    }
    state.ct = sums.ct;
    state.cp_induced = sums.cp_induced;
    state.cp_profile = sums.cp_profile;
    state.stations_without_root = no_root;
    state.stations_unconverged = unconverged;
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inflow::{isolated_coefficients, solve_station};
    use crate::models::{Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};

    #[test]
    fn lockstep_stations_equal_stations_solved_alone() {
        // LANES + 5 stations: one full group and a partial one; warm
        // starts that differ station by station.
        let rotor = RotorModel::new(
            RotorGeometry::new(RotorSpec {
                blades: 3,
                root_cutout: 0.15,
                tip_radius: 1.0,
                chord: Chord::Constant(0.07),
                twist: Twist::Linear(-10.0),
                stations: LANES + 5,
            })
            .unwrap(),
            LinearPolar {
                lift_slope: 5.73,
                drag: [0.01, 0.0, 0.0],
            },
            PrandtlTipLoss,
        );
        let (grid, polars) = (rotor.grid(), rotor.section_polars());
        let (theta, climb) = (0.2, 0.01);
        let c = isolated_coefficients(climb);
        // Converged, and capped at two steps (the outboard stations stop
        // unconverged, with F taken at the inflow they return).
        let converged = StationTolerance::default();
        let capped = StationTolerance {
            max_iterations: 2,
            ..converged
        };
        for tol in [converged, capped] {
            let mut state = RotorInflow::unloaded(grid.len(), climb);
            for (i, v) in state.inflow.iter_mut().enumerate() {
                *v = 0.01 * i as f64;
            }
            let starts = state.inflow.clone();
            solve_rotor_stations(grid, polars, &PrandtlTipLoss, theta, &tol, &mut state, |_, _| c);
            let mut unconverged = 0;
            for (i, &start) in starts.iter().enumerate() {
                let s = grid.station_setup(i, theta);
                let alone = solve_station(polars.at(i), &PrandtlTipLoss, &s, &c, start, &tol);
                assert_eq!(state.inflow[i], alone.inflow, "station {i}");
                assert_eq!(state.tip_loss[i], alone.tip_loss, "station {i}");
                assert_eq!(state.has_root[i], alone.has_root, "station {i}");
                if !alone.converged {
                    unconverged += 1;
                    let f = PrandtlTipLoss.factor(&s.tip_loss_input(state.inflow[i]));
                    assert_eq!(state.tip_loss[i], f, "station {i}: F at the returned inflow");
                }
            }
            assert_eq!(state.stations_unconverged, unconverged);
            if tol == converged {
                assert_eq!(unconverged, 0);
            } else {
                assert!(unconverged > 0, "the cap must bind at some station");
            }
        }
    }
}
