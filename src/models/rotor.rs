//! One rotor: geometry, polar and tip loss; the isolated rotor (SPEC §5) at
//! a collective and trimmed to a thrust.

use crate::error::{InputError, SolveError};
use crate::inflow::{RotorInflow, isolated_coefficients, solve_rotor_stations};
use crate::models::geometry::{RotorGeometry, StationGrid, finite};
use crate::models::monolithic::IsolatedSystem;
use crate::models::results::{IsolatedSolution, RotorPerformance, Sections};
use crate::models::settings::{CoaxialMethod, SolverSettings};
use crate::traits::{Polar, Real, Residual, ResidualFailure, StopReason, TipLoss, TrimSolver};

/// A rotor ready to solve: validated geometry, its station grid, a polar and
/// a tip-loss model.
#[derive(Debug, Clone)]
pub struct RotorModel<T: Real, P, L> {
    geometry: RotorGeometry<T>,
    grid: StationGrid<T>,
    solidity: T,
    /// Section polars; station i uses `polars[station_polar[i]]`.
    polars: Vec<P>,
    station_polar: Vec<usize>,
    /// Tip-loss model.
    pub tip_loss: L,
}

/// Rejects a non-finite climb ratio or a descent.
pub(crate) fn check_climb<T: Real>(climb: T) -> Result<(), InputError> {
    finite("climb_ratio", climb)?;
    if climb < T::zero() {
        return Err(InputError::new(
            "climb_ratio",
            format!(
                "must be ≥ 0 (hover or climb; descent is outside momentum theory), got {}",
                climb.to_f64()
            ),
        ));
    }
    Ok(())
}

/// The smallest required thrust accepted: far below any rotor in use, and
/// far above the subnormal numbers where ratios of powers stop being finite.
pub const MIN_THRUST: f64 = 1e-6;

/// Rejects a required thrust that is not finite and in [1e-6, 0.2].
pub(crate) fn check_thrust<T: Real>(ct: T) -> Result<(), InputError> {
    finite("ct", ct)?;
    if !(ct >= T::constant(MIN_THRUST)) {
        return Err(InputError::new(
            "ct",
            format!("must be ≥ {MIN_THRUST} (and > 0), got {}", ct.to_f64()),
        ));
    }
    if ct > T::constant(0.2) {
        return Err(InputError::new(
            "ct",
            format!(
                "must be ≤ 0.2 (far beyond any hovering rotor), got {}",
                ct.to_f64()
            ),
        ));
    }
    Ok(())
}

/// Rejects a non-finite collective or one beyond ±90°.
pub(crate) fn check_collective<T: Real>(field: &str, theta: T) -> Result<(), InputError> {
    finite(field, theta)?;
    if theta.abs() > T::PI() / T::constant(2.0) {
        return Err(InputError::new(
            field,
            format!("must lie within ±90°, got {}°", theta.to_degrees().to_f64()),
        ));
    }
    Ok(())
}

/// A first guess of the collective for thrust C_T: uniform inflow
/// λ = λ_c/2 + √(λ_c²/4 + C_T/2) and C_T = (σa/2)(θ/3 − λ/2) (blade-element
/// theory over the full span), with a = 2π when the polar is not linear.
pub fn collective_guess<T: Real, P: Polar<T>>(polar: &P, solidity: T, ct: T, climb: T) -> T {
    let a = polar
        .linear_lift()
        .map(|l| l.slope)
        .unwrap_or(T::constant(2.0) * T::PI());
    let half = T::constant(0.5);
    let lambda = half * climb + (climb * climb / T::constant(4.0) + half * ct.max(T::zero())).sqrt();
    let theta = T::constant(6.0) * ct / (solidity * a) + T::constant(1.5) * lambda;
    theta.min(T::constant(0.6)).max(-T::constant(0.6))
}

impl<T: Real, P: Polar<T>, L: TipLoss<T>> RotorModel<T, P, L> {
    /// A rotor from a validated geometry, one polar along the whole blade.
    pub fn new(geometry: RotorGeometry<T>, polar: P, tip_loss: L) -> Self {
        let grid = geometry.grid();
        let solidity = geometry.thrust_weighted_solidity();
        let station_polar = vec![0; grid.len()];
        Self {
            geometry,
            grid,
            solidity,
            polars: vec![polar],
            station_polar,
            tip_loss,
        }
    }

    /// A rotor whose polar changes along the blade: `sections` lists
    /// (r_from, polar) with r_from strictly increasing; each station uses the
    /// last section whose r_from is at or inboard of it (the first section
    /// also covers any station inboard of its r_from).
    pub fn with_sections(
        geometry: RotorGeometry<T>,
        sections: Vec<(T, P)>,
        tip_loss: L,
    ) -> Result<Self, InputError> {
        if sections.is_empty() {
            return Err(InputError::new("airfoil.sections", "needs at least one section"));
        }
        for (i, (r, _)) in sections.iter().enumerate() {
            finite(&format!("airfoil.sections[{i}].r_from"), *r)?;
            if i > 0 && !(*r > sections[i - 1].0) {
                return Err(InputError::new(
                    "airfoil.sections",
                    "r_from must increase strictly",
                ));
            }
        }
        let grid = geometry.grid();
        let station_polar = grid
            .r
            .iter()
            .map(|&r| sections.iter().rposition(|(from, _)| *from <= r).unwrap_or(0))
            .collect();
        let solidity = geometry.thrust_weighted_solidity();
        let polars = sections.into_iter().map(|(_, p)| p).collect();
        Ok(Self {
            geometry,
            grid,
            solidity,
            polars,
            station_polar,
            tip_loss,
        })
    }

    /// The polar at station `i`.
    pub fn polar_at(&self, i: usize) -> &P {
        &self.polars[self.station_polar[i]]
    }

    /// The distinct polars, in section order.
    pub fn polars(&self) -> &[P] {
        &self.polars
    }

    /// Which polar each station uses.
    pub fn station_polars(&self) -> &[usize] {
        &self.station_polar
    }

    /// The polars by station, as the station solver takes them.
    pub fn section_polars(&self) -> crate::inflow::SectionPolars<'_, P> {
        crate::inflow::SectionPolars {
            polars: &self.polars,
            by_station: &self.station_polar,
        }
    }

    /// The same rotor with every polar replaced by `f(polar)`.
    pub fn map_polars<Q: Polar<T>>(&self, f: impl Fn(&P) -> Q) -> RotorModel<T, Q, L>
    where
        L: Clone,
    {
        RotorModel {
            geometry: self.geometry.clone(),
            grid: self.grid.clone(),
            solidity: self.solidity,
            polars: self.polars.iter().map(f).collect(),
            station_polar: self.station_polar.clone(),
            tip_loss: self.tip_loss.clone(),
        }
    }

    /// The geometry.
    pub fn geometry(&self) -> &RotorGeometry<T> {
        &self.geometry
    }
    /// The station grid.
    pub fn grid(&self) -> &StationGrid<T> {
        &self.grid
    }
    /// Thrust-weighted solidity (SPEC §2).
    pub fn solidity(&self) -> T {
        self.solidity
    }

    /// The same rotor with another blade count.
    pub fn with_blades(&self, blades: usize) -> Result<Self, InputError>
    where
        P: Clone,
        L: Clone,
    {
        // A new blade count changes the grid's solidity and blade count:
        // rebuild both from the geometry (station radii, and so the polar of
        // each station, stay the same).
        let geometry = self.geometry.with_blades(blades)?;
        let grid = geometry.grid();
        // σ is proportional to N_b: scale the thrust-weighted solidity
        // rather than integrate it again (1000 Simpson points).
        let solidity = self.solidity * T::from_count(blades) / T::from_count(self.geometry.blades());
        Ok(Self {
            geometry,
            grid,
            solidity,
            polars: self.polars.clone(),
            station_polar: self.station_polar.clone(),
            tip_loss: self.tip_loss.clone(),
        })
    }

    /// Solves the isolated stations into `state` (SPEC §5).
    pub(crate) fn solve_isolated_into(
        &self,
        collective: T,
        climb: T,
        settings_station: &crate::inflow::StationTolerance<T>,
        state: &mut RotorInflow<T>,
    ) {
        let coeffs = isolated_coefficients(climb);
        solve_rotor_stations(
            &self.grid,
            self.section_polars(),
            &self.tip_loss,
            collective,
            settings_station,
            state,
            |_, _| coeffs,
        );
    }

    fn isolated_result(
        &self,
        collective: T,
        climb: T,
        state: &RotorInflow<T>,
        iterations: usize,
        residual: T,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        let solution = IsolatedSolution {
            climb_ratio: climb,
            performance: RotorPerformance::from_inflow(state, collective),
            sections: Sections::from_inflow(&self.grid, state),
            trim_iterations: iterations,
            trim_residual: residual,
        };
        if solution.performance.is_finite() && solution.sections.is_finite() && residual.is_finite() {
            Ok(solution)
        } else {
            Err(SolveError::NonFinite {
                what: "an isolated-rotor output".into(),
                sweeps: 0,
            })
        }
    }

    /// The isolated rotor at collective `collective` (radians, pitch at
    /// 0.75 R) and climb ratio λ_c (SPEC §5).
    pub fn solve_isolated<S>(
        &self,
        collective: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        check_collective("collective", collective)?;
        check_climb(climb)?;
        let mut state = RotorInflow::unloaded(self.grid.len(), climb);
        self.solve_isolated_into(collective, climb, &settings.station, &mut state);
        self.isolated_result(collective, climb, &state, 0, T::zero())
    }

    /// The isolated rotor trimmed to thrust `ct` at climb ratio λ_c.
    pub fn trim_isolated<S: TrimSolver<T>>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        check_thrust(ct)?;
        check_climb(climb)?;
        if settings.method != CoaxialMethod::Nested
            && let Some(solution) = self.trim_isolated_newton(ct, climb, settings)
        {
            return Ok(solution);
        }
        self.trim_isolated_broyden(ct, climb, settings)
    }

    /// [`RotorModel::trim_isolated`] by Newton on the bordered diagonal
    /// system ([`IsolatedSystem`]): every station's inflow and the
    /// collective at once, from the stations solved at the first-guess
    /// collective (then only θ is off, and Newton takes about 3 steps at
    /// any station count; from F taken at λ_c instead, 400 stations needed
    /// dozens of step halvings). `None` unless it converged.
    fn trim_isolated_newton<S>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Option<IsolatedSolution<T>> {
        let theta0 = collective_guess(self.polar_at(self.grid.len() * 3 / 4), self.solidity, ct, climb);
        let mut state = RotorInflow::unloaded(self.grid.len(), climb);
        self.solve_isolated_into(theta0, climb, &settings.station, &mut state);
        let mut x0 = state.inflow;
        x0.push(theta0);
        let mut problem = IsolatedSystem::new(self, ct, climb);
        let out = settings.newton.solve(&mut problem, &x0);
        if out.stop != StopReason::Converged {
            return None;
        }
        let theta = out.x[self.grid.len()];
        let state = problem.state(&out.x).ok()?;
        self.isolated_result(theta, climb, &state, out.iterations, (state.ct - ct).abs())
            .ok()
    }

    /// [`RotorModel::trim_isolated`] by the trim solver of the settings
    /// (Broyden by default) over full station solves.
    fn trim_isolated_broyden<S: TrimSolver<T>>(
        &self,
        ct: T,
        climb: T,
        settings: &SolverSettings<T, S>,
    ) -> Result<IsolatedSolution<T>, SolveError> {
        let mut problem = IsolatedTrim {
            rotor: self,
            ct,
            climb,
            station: settings.station,
            state: RotorInflow::unloaded(self.grid.len(), climb),
        };
        let x0 = [collective_guess(
            self.polar_at(self.grid.len() * 3 / 4),
            self.solidity,
            ct,
            climb,
        )];
        let out = settings.trim.solve(&mut problem, &x0);
        if out.stop != StopReason::Converged {
            return Err(SolveError::TrimNotConverged {
                problem: "isolated rotor",
                reason: out.stop,
                iterations: out.iterations,
                evaluations: out.evaluations,
                residual_norm: out.residual_norm.to_f64(),
                tolerance: settings.trim.tolerance().max(problem.noise_floor()).to_f64(),
            });
        }
        let theta = out.x[0];
        let mut state = problem.state;
        self.solve_isolated_into(theta, climb, &settings.station, &mut state);
        self.isolated_result(theta, climb, &state, out.iterations, (state.ct - ct).abs())
    }
}

/// The isolated trim residual F(θ) = C_T(θ) − C_T,req.
struct IsolatedTrim<'a, T: Real, P, L> {
    rotor: &'a RotorModel<T, P, L>,
    ct: T,
    climb: T,
    station: crate::inflow::StationTolerance<T>,
    state: RotorInflow<T>,
}

impl<T: Real, P: Polar<T>, L: TipLoss<T>> Residual<T> for IsolatedTrim<'_, T, P, L> {
    fn dim(&self) -> usize {
        1
    }

    /// Rounding of a sum of station thrusts: 64 ε C_T (only above 1e-8 in f32).
    fn noise_floor(&self) -> T {
        T::constant(64.0) * T::epsilon() * self.ct
    }
    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        if check_collective("collective", x[0]).is_err() {
            return Err(ResidualFailure {
                reason: "collective beyond ±90°".into(),
            });
        }
        self.rotor
            .solve_isolated_into(x[0], self.climb, &self.station, &mut self.state);
        f[0] = self.state.ct - self.ct;
        if f[0].is_finite() {
            Ok(())
        } else {
            Err(ResidualFailure {
                reason: "non-finite thrust".into(),
            })
        }
    }
}
