//! One rotor's stations solved for given coefficients, and the integrated
//! thrust and power (contract §3).

use super::element::{BladeSums, element_scales};
use super::station::{LinearRoot, StationRoot, StationTolerance, angle_of_attack, secant_step};
use crate::models::{SectionPolars, StationGrid};
use crate::traits::kernels::LANES;
use crate::traits::{Polar, Real, StationCoefficients, TipLoss, TipLossInput};
use std::ops::Range;

/// A rotor's integrated thrust and power coefficients, as the trim
/// equations see them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CtCp<T> {
    /// C_T.
    pub ct: T,
    /// C_P (= C_Q at the reference speed; C_Q = C_P/s at speed ratio s).
    pub cp: T,
}

impl<T: Real> CtCp<T> {
    /// (C_T, C_Q) of a rotor at speed ratio `speed` (s = Ω/Ω_ref): its
    /// torque coefficient by the reference speed is C_Q = C_P/s, since
    /// P = Ω Q. What the torque balance compares (and, the map being
    /// linear, its derivatives too).
    pub fn thrust_torque(self, speed: T) -> Self {
        Self {
            ct: self.ct,
            cp: self.cp / speed,
        }
    }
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
            inflow: filled(n, climb),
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

    /// A state of `n` stations at inflow λ = λ_c for one full station pass
    /// ([`solve_rotor_stations`] writes every other entry before anything
    /// reads it): [`Self::unloaded`]'s inflow, the other buffers only sized
    /// (copies of the inflow, cheaper to allocate than zeroed ones; their
    /// contents are never read).
    pub(crate) fn for_full_pass(n: usize, climb: T) -> Self {
        let inflow = filled(n, climb);
        Self {
            tip_loss: inflow.clone(),
            loading: inflow.clone(),
            alpha: inflow.clone(),
            has_root: vec![true; n],
            inflow,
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

/// `n` copies of `value` in a new buffer, written one by one: the same
/// contents as `vec![value; n]`, which for a value zero at run time (λ_c =
/// 0) asks for zeroed memory instead (glibc's `calloc`, past its
/// per-thread cache: dearer at a rotor's sizes).
fn filled<V: Copy>(n: usize, value: V) -> Vec<V> {
    std::iter::repeat_n(value, n).collect()
}

/// Solves every station of one rotor at collective θ_0, with the momentum
/// coefficients that `coefficients(i, λ_i,previous)` gives, and integrates
/// dC_T = ½ σ c_l r² dr and dC_P = λ dC_T + ½ σ c_d r³ dr (contract §3) by the
/// blade-element sums every formulation shares.
/// Stations are warm-started from
/// the inflow already in `state`.
#[allow(clippy::needless_range_loop)] // one lane index over the group's arrays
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
    let mut lanes = LockstepGroup::idle();
    for first in (0..n).step_by(LANES) {
        let group = first..first + LANES.min(n - first);
        lanes.start(
            grid,
            polars,
            tip,
            collective,
            tol,
            state,
            group.clone(),
            &mut coefficients,
        );
        lanes.iterate(tip, tol);
        // The group's outputs, each state slice cut to the group once.
        let (inflow, tip_loss) = (
            &mut state.inflow[group.clone()],
            &mut state.tip_loss[group.clone()],
        );
        let (loading, alphas) = (&mut state.loading[group.clone()], &mut state.alpha[group.clone()]);
        let roots = &mut state.has_root[group.clone()];
        for lane in 0..group.len() {
            // Every lane of the group was started, so its polar is kept;
            // the lookup is only the fallback that keeps this panic-free.
            let polar = lanes.polars[lane].unwrap_or_else(|| polars.at(group.start + lane));
            // The element at s r (`StationGrid::speed`).
            let rho = grid.speed * lanes.inputs[lane].r;
            let alpha = angle_of_attack(lanes.pitch[lane], lanes.inflow[lane], rho);
            let scales = element_scales(lanes.solidity[lane], rho, grid.dr);
            let q = scales.loading * polar.cl(alpha);
            sums.add(lanes.inflow[lane], q, scales.profile * polar.cd(alpha), grid.dr);
            inflow[lane] = lanes.inflow[lane];
            tip_loss[lane] = lanes.tip_loss[lane];
            loading[lane] = q;
            alphas[lane] = alpha;
            roots[lane] = lanes.has_root[lane];
            no_root += usize::from(!lanes.has_root[lane]);
            unconverged += usize::from(!lanes.converged[lane]);
        }
    }
    state.ct = sums.ct;
    state.cp_induced = sums.cp_induced;
    state.cp_profile = sums.cp_profile;
    state.stations_without_root = no_root;
    state.stations_unconverged = unconverged;
}

/// Up to [`LANES`] stations' λ-F fixed-point iterations (contract §4) in
/// lockstep, as arrays over the lanes: the secant iteration on
/// g(λ) = G(λ) − λ, G(λ) the momentum root at F(λ) ([`secant_step`]), one
/// round evaluating the tip loss of every running lane as one batch
/// ([`TipLoss::factor_lanes`]) and then their roots. Each lane takes the
/// steps its station would take alone ([`super::solve_station`]), with the
/// same arithmetic.
struct LockstepGroup<'a, T, P> {
    /// Each lane's momentum root as a function of F.
    roots: [StationRoot<'a, T, P>; LANES],
    /// Each lane's tip-loss input (its inflow the pending one; its r the
    /// station's, for the outputs too).
    inputs: [TipLossInput<T>; LANES],
    /// Each lane's polar, blade pitch θ(r) and local solidity σ(r), kept
    /// from the start for the group's outputs (no polar: never started).
    polars: [Option<&'a P>; LANES],
    pitch: [T; LANES],
    solidity: [T; LANES],
    x_prev: [T; LANES],
    g_prev: [T; LANES],
    /// The iterate at which the next step takes F.
    x: [T; LANES],
    /// G at the last iterate: the lane's inflow so far.
    inflow: [T; LANES],
    tip_loss: [T; LANES],
    has_root: [bool; LANES],
    /// Not yet converged or capped.
    running: [bool; LANES],
    converged: [bool; LANES],
    /// Steps taken by every running lane (lanes start together).
    steps: usize,
    /// The rotor's speed ratio s: the tip loss takes λ/s.
    speed: T,
}

impl<'a, T: Real, P: Polar<T>> LockstepGroup<'a, T, P> {
    /// A group with no stations yet (every lane idle, its data zero).
    fn idle() -> Self {
        let zero = T::zero();
        let input = TipLossInput {
            r: zero,
            inflow: zero,
            blades: zero,
            root_radius: zero,
            tip_radius: zero,
        };
        Self {
            roots: [StationRoot::Linear(LinearRoot::idle()); LANES],
            inputs: [input; LANES],
            polars: [None; LANES],
            pitch: [zero; LANES],
            solidity: [zero; LANES],
            x_prev: [zero; LANES],
            g_prev: [zero; LANES],
            x: [zero; LANES],
            inflow: [zero; LANES],
            tip_loss: [T::one(); LANES],
            has_root: [true; LANES],
            running: [false; LANES],
            converged: [true; LANES],
            steps: 0,
            speed: T::one(),
        }
    }

    /// The first pass of stations `group` (at most [`LANES`]) in this
    /// group's lanes: F at each station's warm start (the inflow in
    /// `state`) and the root there; finished at once for a constant F or
    /// with no iterations asked. Lanes beyond the group keep what they
    /// held and never run.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    fn start<L: TipLoss<T>, C: FnMut(usize, T) -> StationCoefficients<T>>(
        &mut self,
        grid: &StationGrid<T>,
        polars: SectionPolars<'a, P>,
        tip: &L,
        collective: T,
        tol: &StationTolerance<T>,
        state: &RotorInflow<T>,
        group: Range<usize>,
        coefficients: &mut C,
    ) {
        let count = group.len();
        self.speed = grid.speed;
        for (lane, i) in group.enumerate() {
            let s = grid.station_setup(i, collective);
            let c = coefficients(i, state.inflow[i]);
            let polar = polars.at(i);
            self.roots[lane] = StationRoot::new(polar, &s, &c);
            self.polars[lane] = Some(polar);
            self.inputs[lane] = s.tip_loss_input(state.inflow[i]);
            self.x_prev[lane] = state.inflow[i];
            (self.pitch[lane], self.solidity[lane]) = (s.pitch, s.solidity);
        }
        let active: [bool; LANES] = std::array::from_fn(|k| k < count);
        tip.factor_lanes(&self.inputs, &active, &mut self.tip_loss);
        let finished = tip.is_constant() || tol.max_iterations == 0;
        for k in 0..count {
            let start = self.x_prev[k];
            let (inflow, has_root) = self.roots[k].at(self.tip_loss[k]);
            self.g_prev[k] = inflow - start;
            (self.x[k], self.inflow[k], self.has_root[k]) = (inflow, inflow, has_root);
            (self.running[k], self.converged[k]) = (!finished, finished);
        }
        for k in count..LANES {
            (self.running[k], self.converged[k]) = (false, true);
        }
        self.steps = 0;
    }

    /// Rounds until every lane has converged or reached the cap (a capped
    /// lane takes F at the inflow it returns, unconverged).
    #[allow(clippy::needless_range_loop)] // one lane index over several arrays
    fn iterate<L: TipLoss<T>>(&mut self, tip: &L, tol: &StationTolerance<T>) {
        let mut factors = [T::zero(); LANES];
        while self.running.contains(&true) {
            let capped = self.steps == tol.max_iterations;
            for k in 0..LANES {
                self.inputs[k].inflow = (if capped { self.inflow[k] } else { self.x[k] }) / self.speed;
            }
            tip.factor_lanes(&self.inputs, &self.running, &mut factors);
            if capped {
                for k in 0..LANES {
                    if self.running[k] {
                        self.tip_loss[k] = factors[k];
                    }
                }
                self.running = [false; LANES];
                return;
            }
            self.steps += 1;
            for k in 0..LANES {
                if !self.running[k] {
                    continue;
                }
                let x = self.x[k];
                let (gx, root) = self.roots[k].at(factors[k]);
                self.tip_loss[k] = factors[k];
                self.has_root[k] = root;
                self.inflow[k] = gx;
                match secant_step(x, self.x_prev[k], self.g_prev[k], gx, tol.inflow) {
                    None => (self.running[k], self.converged[k]) = (false, true),
                    Some((next, g)) => {
                        self.x_prev[k] = x;
                        self.g_prev[k] = g;
                        self.x[k] = next;
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inflow::{isolated_coefficients, solve_station};
    use crate::models::{
        Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, TabulatedPolar, Twist,
    };

    #[test]
    fn lockstep_stations_equal_stations_solved_alone() {
        // A linear polar (closed-form roots) and a tabulated one (bracketed
        // roots, `linear_lift` is None).
        lockstep_equals_alone(LinearPolar {
            lift_slope: 5.73,
            drag: [0.01, 0.0, 0.0],
        });
        let alpha: Vec<f64> = (-10..=20).map(f64::from).collect();
        let cl: Vec<f64> = alpha.iter().map(|a| 0.1 * a - 0.001 * a * a).collect();
        let cd: Vec<f64> = alpha.iter().map(|a| 0.01 + 1e-4 * a * a).collect();
        lockstep_equals_alone(TabulatedPolar::new(&alpha, &cl, &cd).unwrap());
    }

    fn lockstep_equals_alone<P: Polar<f64>>(polar: P) {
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
            polar,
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
