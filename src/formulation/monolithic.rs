//! The monolithic coaxial system: every station inflow of both rotors and
//! (when trimmed) the two collectives as one unknown vector, with its exact
//! Jacobian, for Newton's method ([`crate::trim::Newton`]).
//!
//! Unknowns x = [λ_u,1 … λ_u,N_u, λ_l,1 … λ_l,N_l, θ_u, θ_l]. Equations:
//! at every station the momentum balance of the coupling model with the
//! other rotor's *current* data (no lag),
//!
//! ```text
//! R_i = λ_i − D_i − P_i √(max(0, E_i + T_i/F_i))
//! ```
//!
//! which is zero exactly at the coupling iteration's fixed point (a station
//! without an admissible root has λ = D and E + T/F < 0 there, contract §6),
//! then the trim equations: the target (torque balance or thrust ratio) and
//! C_Tu + C_Tl − C_T,req. K_u is the wake model's at the current C_Tu.
//!
//! Every station's residual is the station equation's
//! (`inflow::station_residual`) with the coefficients the coupling
//! model gives from the pair map's sample of the other rotor, the same map
//! the nested formulation uses; the trim rows are [`TrimTarget::residual`].
//!
//! The Jacobian is assembled by the chain rule from the models' exact
//! partial derivatives ([`crate::traits::Polar::cl_slope`],
//! [`crate::traits::TipLoss::inflow_slope`],
//! [`crate::traits::WakeContraction::contraction_slopes`],
//! [`crate::traits::CoaxialCoupling::upper_station_partials`]) and the
//! derivatives of the linear interpolation between stations and of the
//! edge weights (`inflow::pair`, the wake's and the span's edges by area).
//! The places that are not differentiable are taken one-sided: the kink
//! where an edge meets an annulus boundary (the jump of a station across
//! the wake's edge with the midpoint edge, its `inside` flag held), and
//! the root-to-no-root kink of a station (the branch at the current point
//! is differentiated).

use super::TrimTarget;
use crate::checks::collectives_in_range;
use crate::inflow::{
    CoaxialState, PairMap, RotorLocals, RotorView, Sample, StationResidual, lower_coefficients, rotor_locals,
    rotor_values, station_residual,
};
use crate::models::{CoaxialRotor, StationGrid, WakeEdge};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, Residual, ResidualFailure, StationCoefficients, TipLoss,
    UpperStationInput, WakeContraction,
};
use crate::trim::norm2;
use crate::trim::structured::{StructuredJacobian, chord_step_converges, station_sums_noise_floor};

/// The monolithic residual of a coaxial pair at one separation, for
/// [`crate::trim::Newton`] (or any [`crate::traits::TrimSolver`]).
pub struct MonolithicResidual<'a, T: Real, P, L, W, C> {
    rotor: &'a CoaxialRotor<T, P, L, W, C>,
    z_over_d: T,
    climb: T,
    /// `Some((target, C_T,req))`: trimmed, the last two unknowns are the
    /// collectives; `None`: collectives fixed at `collectives`.
    trim: Option<(TrimTarget<T>, T)>,
    collectives: [T; 2],
    upper: RotorLocals<T>,
    lower: RotorLocals<T>,
    lin: StructuredJacobian<T>,
    /// The point the locals were last assembled at (empty: none).
    assembled_at: Vec<T>,
    /// What [`MonolithicResidual::residual`] kept for the linearization:
    /// each station's data, and K_u with its slopes.
    upper_at: Vec<UpperAt<T>>,
    lower_at: Vec<LowerAt<T>>,
    contraction_at: Option<Contraction<T>>,
    /// ‖R‖ where the factors in `lin` were formed (`None`: no factors, or
    /// `lin` linearized since without them).
    factored_at_norm: Option<T>,
    /// Evaluations without the blade-element slopes ([`Self::values_only`]).
    values_only: bool,
    /// The lower station split at the upper wake's edge at the last
    /// evaluation and its parts' roots (`inflow::edge`), the next one's
    /// start.
    split_roots: Option<(usize, [T; 2])>,
    /// The split's correction of the lower rotor's [C_T, C_P,i, C_P,0] at
    /// the last evaluation (zero without a split station).
    split_correction: [T; 3],
    /// The upper stations split at a lower span's edge at the last
    /// evaluation and their parts' roots, the next one's starts.
    upper_split_roots: Vec<(usize, [T; 2])>,
    /// `Some`: trimmed by the lower rotor's speed at fixed collectives
    /// ([`Self::speed_trimmed`]).
    speed: Option<SpeedBorder<T, P, L>>,
}

/// A trim by speed at fixed collectives in hover: the last two unknowns
/// are μ = x_u², the square of the upper speed's multiple (the thrust's
/// scale), and the speed ratio s = Ω_l/Ω_u; the rows are the torque
/// balance C_Qu − C_Pl/s and μ (C_Tu + C_Tl) − C_T,req, each scaled. The trial's
/// coefficients depend on the speeds only through s (hover, polars fixed
/// per station), so μ enters the thrust row alone.
struct SpeedBorder<T: Real, P, L> {
    /// The lower rotor at the current trial's s.
    lower: crate::models::RotorModel<T, P, L>,
    ct_required: T,
    /// The two rows' scales, 1/C_T,req^1.5 (a torque's size) and
    /// 1/C_T,req: each row of order one away from the root, as the
    /// momentum rows' inflows are, so that Newton's backtracking on ‖R‖₂
    /// weighs them alike.
    scales: [T; 2],
}

/// The work space of a [`MonolithicResidual`] (station locals, the
/// structured Jacobian and its step's scratch, the kept station data),
/// handed from one residual to the next so that a sweep allocates it once
/// ([`MonolithicResidual::with_workspace`], [`MonolithicResidual::into_workspace`]).
pub struct MonolithicWorkspace<T: Real> {
    upper: RotorLocals<T>,
    lower: RotorLocals<T>,
    lin: StructuredJacobian<T>,
    assembled_at: Vec<T>,
    upper_at: Vec<UpperAt<T>>,
    lower_at: Vec<LowerAt<T>>,
}

impl<T: Real> Default for MonolithicWorkspace<T> {
    fn default() -> Self {
        Self {
            upper: RotorLocals::empty(),
            lower: RotorLocals::empty(),
            lin: StructuredJacobian::default(),
            assembled_at: Vec::new(),
            upper_at: Vec::new(),
            lower_at: Vec::new(),
        }
    }
}

impl<T: Real> MonolithicWorkspace<T> {
    /// A work space whose upper rotor's station buffers are `upper` (kept
    /// from an earlier solve, such as the reference rotors' isolated
    /// trims; nothing of their content is used), the rest empty.
    pub(crate) fn with_upper_locals(upper: RotorLocals<T>) -> Self {
        Self {
            upper,
            ..Self::default()
        }
    }
}

/// A station as the residual pass saw it: the pair map's sample of the
/// other rotor and the station's momentum residual.
#[derive(Clone, Copy)]
struct StationAt<I, T> {
    sample: Sample<I, T>,
    residual: StationResidual<T>,
}

/// An upper station (sampling the lower rotor at r_l = K_u r).
type UpperAt<T> = StationAt<UpperStationInput<T>, T>;
/// A lower station (sampling the upper rotor at r_u = r / K_u).
type LowerAt<T> = StationAt<LowerStationInput<T>, T>;

/// K_u and its derivatives with respect to C_Tu and θ_u.
#[derive(Clone, Copy)]
struct Contraction<T> {
    value: T,
    dthrust: T,
    dtheta: T,
}

impl<'a, T, P, L, W, C> MonolithicResidual<'a, T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    /// The trimmed system (2N + 2 unknowns) to `target` and total thrust
    /// `ct_required`.
    pub fn trimmed(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        target: TrimTarget<T>,
        ct_required: T,
        z_over_d: T,
        climb: T,
    ) -> Self {
        Self::new(
            rotor,
            Some((target, ct_required)),
            [T::zero(); 2],
            z_over_d,
            climb,
        )
    }

    /// The system trimmed by the speeds at fixed `collectives` in hover
    /// (2N + 2 unknowns: the inflows, then μ = x_u² and the speed ratio s;
    /// see [`SpeedBorder`]) to the total thrust `ct_required` by the upper
    /// rotor's reference speed, with torque balance. The pair's upper
    /// rotor is the speed reference (its speed ratio 1).
    pub fn speed_trimmed(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        collectives: [T; 2],
        ct_required: T,
        z_over_d: T,
    ) -> Self {
        let mut r = Self::new(rotor, None, collectives, z_over_d, T::zero());
        r.speed = Some(SpeedBorder {
            lower: rotor.lower.clone(),
            ct_required,
            scales: [
                T::one() / (ct_required * ct_required.sqrt()),
                T::one() / ct_required,
            ],
        });
        r
    }

    /// The lower rotor as the residual sees it: at the trial's speed ratio
    /// when trimmed by speed.
    fn lower_model(&self) -> &crate::models::RotorModel<T, P, L> {
        self.speed.as_ref().map_or(&self.rotor.lower, |b| &b.lower)
    }

    /// Whether the last two unknowns are a trim's (collectives, or μ and s).
    fn bordered(&self) -> bool {
        self.trim.is_some() || self.speed.is_some()
    }

    /// The system at fixed collectives (2N unknowns).
    pub fn at_collectives(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
    ) -> Self {
        Self::new(rotor, None, collectives, z_over_d, climb)
    }

    fn new(
        rotor: &'a CoaxialRotor<T, P, L, W, C>,
        trim: Option<(TrimTarget<T>, T)>,
        collectives: [T; 2],
        z_over_d: T,
        climb: T,
    ) -> Self {
        Self {
            rotor,
            z_over_d,
            climb,
            trim,
            collectives,
            upper: RotorLocals::empty(),
            lower: RotorLocals::empty(),
            lin: StructuredJacobian::default(),
            assembled_at: Vec::new(),
            // Sized at once: pushed station by station, they would grow
            // by reallocation in every residual built afresh (a cold trim).
            upper_at: Vec::with_capacity(rotor.upper.grid().len()),
            lower_at: Vec::with_capacity(rotor.lower.grid().len()),
            contraction_at: None,
            factored_at_norm: None,
            values_only: false,
            split_roots: None,
            split_correction: [T::zero(); 3],
            upper_split_roots: Vec::new(),
            speed: None,
        }
    }

    /// The same residual for evaluations only, never linearized (the
    /// sensitivities' dual-number passes): the blade-element slopes that
    /// only the Jacobian needs are not computed.
    pub fn values_only(mut self) -> Self {
        self.values_only = true;
        self
    }

    /// The same residual working in `workspace`'s buffers (kept from an
    /// earlier residual; nothing of its content is used).
    pub fn with_workspace(mut self, workspace: MonolithicWorkspace<T>) -> Self {
        let MonolithicWorkspace {
            upper,
            lower,
            lin,
            mut assembled_at,
            mut upper_at,
            mut lower_at,
        } = workspace;
        assembled_at.clear();
        let (nu, nl) = self.sizes();
        upper_at.reserve(nu);
        lower_at.reserve(nl);
        (self.upper, self.lower, self.lin) = (upper, lower, lin);
        (self.assembled_at, self.upper_at, self.lower_at) = (assembled_at, upper_at, lower_at);
        self.contraction_at = None;
        self.factored_at_norm = None;
        self.split_roots = None;
        self.upper_split_roots.clear();
        self
    }

    /// The buffers, for the next residual ([`Self::with_workspace`]).
    pub fn into_workspace(self) -> MonolithicWorkspace<T> {
        MonolithicWorkspace {
            upper: self.upper,
            lower: self.lower,
            lin: self.lin,
            assembled_at: self.assembled_at,
            upper_at: self.upper_at,
            lower_at: self.lower_at,
        }
    }

    fn sizes(&self) -> (usize, usize) {
        (self.rotor.upper.grid().len(), self.rotor.lower.grid().len())
    }

    /// The unknown vector of a coupling state (and collectives).
    pub fn unknowns(&self, state: &CoaxialState<T>, collectives: [T; 2]) -> Vec<T> {
        let mut x = state.upper.inflow.clone();
        x.extend_from_slice(&state.lower.inflow);
        if self.bordered() {
            x.extend_from_slice(&collectives);
        }
        x
    }

    /// The collectives at `x`.
    pub fn collectives(&self, x: &[T]) -> [T; 2] {
        let n = x.len();
        if self.trim.is_some() {
            [x[n - 2], x[n - 1]]
        } else {
            self.collectives
        }
    }

    /// K_u and its slopes at the upper rotor's thrust and collective.
    fn contraction(&self, ct_upper: T, theta_upper: T) -> Result<Contraction<T>, ResidualFailure> {
        let value = self
            .rotor
            .contraction(self.z_over_d, ct_upper, theta_upper)
            .map_err(|reason| ResidualFailure { reason })?;
        let slopes = self
            .rotor
            .contraction_slopes(self.z_over_d, ct_upper, theta_upper);
        Ok(Contraction {
            value,
            dthrust: slopes.thrust,
            dtheta: slopes.collective,
        })
    }

    /// Evaluates R at `x`; with `linearize`, also ∂R/∂x into `self.lin`
    /// in its structured form ([`Linearization`]).
    fn assemble(&mut self, x: &[T], f: &mut [T], linearize: bool) -> Result<(), ResidualFailure> {
        self.residual(x, f)?;
        if linearize {
            self.linearize(x);
            self.factored_at_norm = None;
        }
        Ok(())
    }

    /// Evaluates R at `x`, keeping each station's pair-map sample and
    /// momentum residual for [`Self::linearize`].
    fn residual(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        let rotor = self.rotor;
        let (nu, nl) = self.sizes();
        let n = x.len();
        let [theta_u, theta_l] = self.collectives(x);
        collectives_in_range(&[theta_u, theta_l])?;
        self.assembled_at.clear();
        let (lam_u, lam_l) = (&x[..nu], &x[nu..nu + nl]);
        if let Some(b) = &mut self.speed {
            let s = x[n - 1];
            if !(s > T::zero() && b.ct_required > T::zero()) {
                let (s, ct) = (s.to_f64(), b.ct_required.to_f64());
                return Err(ResidualFailure {
                    reason: format!("speed ratio {s} and C_T,req {ct} must be positive"),
                });
            }
            b.lower.set_speed_ratio(s);
        }
        let lower_model = self.speed.as_ref().map_or(&rotor.lower, |b| &b.lower);
        if self.values_only {
            rotor_values(&rotor.upper, lam_u, theta_u, &mut self.upper);
            rotor_values(lower_model, lam_l, theta_l, &mut self.lower);
        } else {
            rotor_locals(&rotor.upper, lam_u, theta_u, &mut self.upper);
            rotor_locals(lower_model, lam_l, theta_l, &mut self.lower);
        }
        let k = self.contraction(self.upper.ct, theta_u)?;
        let map = PairMap {
            climb: self.climb,
            contraction: k.value,
            far_wake_contraction: rotor.far_wake_contraction(),
            separation_over_radius: T::constant(2.0) * self.z_over_d,
            edge: rotor.wake_edge(),
            beyond_wake: rotor.coupling.samples_beyond_upper_wake(),
        };
        self.upper_residuals(&map, lam_u, lam_l, &mut f[..nu]);
        self.lower_residuals(&map, lam_u, lam_l, &mut f[nu..nu + nl]);
        self.split_lower_sums(lam_l, theta_l);
        self.split_upper_sums(lam_u, theta_u);
        self.contraction_at = Some(k);
        self.trim_rows(x, f);
        self.assembled_at.extend_from_slice(x);
        Ok(())
    }

    /// The trim residual (trim step 1) into the last two rows: the
    /// target's, or with a trim by speed the torque balance and
    /// μ (C_Tu + C_Tl) − C_T,req.
    fn trim_rows(&self, x: &[T], f: &mut [T]) {
        let n = x.len();
        let (up, lo) = (&self.upper, &self.lower);
        let su = self.rotor.upper.grid().speed;
        let sl = self.lower_model().grid().speed;
        let (upper, lower) = (
            up.thrust_power().thrust_torque(su),
            lo.thrust_power().thrust_torque(sl),
        );
        if let Some((target, ct_required)) = self.trim {
            let [first, thrust] = target.residual(ct_required, upper, lower);
            (f[n - 2], f[n - 1]) = (first, thrust);
        } else if let Some(b) = &self.speed {
            let [first, thrust] = TrimTarget::TorqueBalance.residual(T::zero(), upper, lower);
            let [kq, kt] = b.scales;
            (f[n - 2], f[n - 1]) = (kq * first, kt * (x[n - 2] * thrust - b.ct_required));
        }
    }

    /// The upper stations' residuals (eq. 18 or the chosen model), each
    /// with the lower rotor's current data at r_l = K_u r.
    fn upper_residuals(&mut self, map: &PairMap<T>, lam_u: &[T], lam_l: &[T], f: &mut [T]) {
        let rotor = self.rotor;
        let mut roots = std::mem::take(&mut self.upper.has_root);
        let mut kept = std::mem::take(&mut self.upper_at);
        let lower = RotorView {
            grid: rotor.lower.grid(),
            loading: &self.lower.q,
            inflow: lam_l,
            tip_loss: &self.lower.tip,
        };
        station_residuals(
            (rotor.upper.grid(), &self.upper, lam_u),
            |r, lam, hint| map.upper_sample(r, lam, &lower, hint),
            |sample| rotor.coupling.upper_station(&sample.input),
            (f, &mut roots, &mut kept),
        );
        self.upper.has_root = roots;
        self.upper_at = kept;
    }

    /// The lower stations' residuals (eq. 19 or the chosen model), each
    /// with the upper rotor's current data at r_u = r / K_u inside its wake.
    fn lower_residuals(&mut self, map: &PairMap<T>, lam_u: &[T], lam_l: &[T], f: &mut [T]) {
        let rotor = self.rotor;
        let mut roots = std::mem::take(&mut self.lower.has_root);
        let mut kept = std::mem::take(&mut self.lower_at);
        let upper = RotorView {
            grid: rotor.upper.grid(),
            loading: &self.upper.q,
            inflow: lam_u,
            tip_loss: &self.upper.tip,
        };
        station_residuals(
            (rotor.lower.grid(), &self.lower, lam_l),
            |r, _, hint| map.lower_sample(r, &upper, hint),
            |sample| lower_coefficients(&rotor.coupling, sample),
            (f, &mut roots, &mut kept),
        );
        self.lower.has_root = roots;
        self.lower_at = kept;
    }

    /// Each rotor's C_T, C_P,i and C_P,0 (upper, lower) at the point last
    /// evaluated.
    #[cfg(feature = "derivatives")]
    pub(crate) fn rotor_sums(&self) -> [[T; 3]; 2] {
        let sums = |l: &RotorLocals<T>| [l.ct, l.cp_induced, l.cp_profile];
        [sums(&self.upper), sums(&self.lower)]
    }

    /// Where the residual at the point last evaluated is not differentiable
    /// or nearly so, in words: a station whose momentum radicand S = E + T/F
    /// is within `tolerance` λ² of zero (its root appears or vanishes
    /// there; ∂R/∂S is unbounded at S = 0⁺), and, with the midpoint edge,
    /// a lower station within `tolerance` (in r) of the upper wake's edge
    /// r = K_u r_tip (where its coefficients jump; the area edge's kinks
    /// are [`Self::samples_near_stations`]'). Empty when there is none.
    pub fn kinks(&self, tolerance: T) -> Vec<String> {
        let mut found = Vec::new();
        let (nu, _) = self.sizes();
        let lambda = &self.assembled_at;
        let near_root = |at_radicand: T, inflow: T| at_radicand.abs() <= tolerance * inflow * inflow;
        for (i, at) in self.upper_at.iter().enumerate() {
            if lambda.len() > i && near_root(at.residual.radicand, lambda[i]) {
                found.push(format!(
                    "upper station {i}: momentum root at its limit (radicand {:e})",
                    at.residual.radicand.to_f64()
                ));
            }
        }
        let edge = self
            .contraction_at
            .map(|k| k.value * self.rotor.upper.geometry().tip_radius());
        let gl = self.rotor.lower.grid();
        for (j, at) in self.lower_at.iter().enumerate() {
            if lambda.len() > nu + j && near_root(at.residual.radicand, lambda[nu + j]) {
                found.push(format!(
                    "lower station {j}: momentum root at its limit (radicand {:e})",
                    at.residual.radicand.to_f64()
                ));
            }
            if let Some(e) = edge
                && self.rotor.wake_edge() == WakeEdge::Midpoint
                && (gl.r[j] - e).abs() <= tolerance
            {
                found.push(format!(
                    "lower station {j} (r = {}) on the upper wake's edge K_u r_tip = {}",
                    gl.r[j].to_f64(),
                    e.to_f64()
                ));
            }
        }
        found
    }

    /// The samples of the other rotor, at the point last evaluated, that
    /// lie within `tolerance` (in interpolation weight) of a station of
    /// that rotor, where the linear interpolation between its stations has
    /// a kink: the sampling station in words and the weight t (near 0 or
    /// 1). In dual numbers, t's dual part says whether a parameter moves
    /// the sample across the station. A sample held at an end of the other
    /// rotor's span (beyond its stations: its weight the constant 0) is
    /// left out.
    pub fn samples_near_stations(&self, tolerance: T) -> Vec<(String, T)> {
        let (nu, nl) = (self.upper.q.len(), self.lower.q.len());
        let upper = self.upper_at.iter().enumerate().filter_map(|(i, at)| {
            let w = &at.sample.weights;
            w.station_near(tolerance, nl).map(|m| {
                (
                    format!("upper station {i} samples the lower rotor at its station {m}"),
                    w.t,
                )
            })
        });
        let lower = self.lower_at.iter().enumerate().filter_map(|(j, at)| {
            let w = &at.sample.weights;
            let m = w
                .station_near(tolerance, nu)
                .filter(|_| at.sample.input.inside_upper_wake);
            m.map(|m| {
                (
                    format!("lower station {j} samples the upper rotor at its station {m}"),
                    w.t,
                )
            })
        });
        let mut found: Vec<(String, T)> = upper.chain(lower).collect();
        if self.rotor.wake_edge() == WakeEdge::Area {
            found.extend(self.edges_on_annulus_bounds(tolerance));
        }
        found
    }

    /// The coupling state at `x` (inflow, tip loss, loading, α, roots and
    /// the integrated coefficients of both rotors, and K_u), as the
    /// coupling iteration would leave it at its fixed point.
    pub fn state(&mut self, x: &[T]) -> Result<CoaxialState<T>, ResidualFailure> {
        // The solver's last evaluation is usually at `x` already.
        if self.assembled_at != x {
            let mut f = vec![T::zero(); x.len()];
            self.assemble(x, &mut f, false)?;
        }
        let (nu, nl) = self.sizes();
        // K_u as the evaluation at `x` formed it (the same C_Tu and θ_u).
        let contraction = match self.contraction_at {
            Some(k) => k.value,
            None => {
                let [theta_u, _] = self.collectives(x);
                self.contraction(self.upper.ct, theta_u)?.value
            }
        };
        Ok(CoaxialState {
            upper: self.upper.to_inflow(&x[..nu]),
            lower: self.lower.to_inflow(&x[nu..nu + nl]),
            contraction,
        })
    }
}

/// One rotor's station residuals, each station with its sample of the other
/// rotor (`sample`, from its radius and half-width, its inflow and a search hint) and the
/// coupling model's coefficients for it (`coefficients`): the residual into
/// `f`, whether it has a root, and what the linearisation needs.
fn station_residuals<T: Real, I>(
    (grid, own, inflow): (&StationGrid<T>, &RotorLocals<T>, &[T]),
    mut sample: impl FnMut((T, T), T, &mut usize) -> Sample<I, T>,
    coefficients: impl Fn(&Sample<I, T>) -> StationCoefficients<T>,
    (f, roots, kept): (&mut [T], &mut [bool], &mut Vec<StationAt<I, T>>),
) {
    kept.clear();
    let mut hint = 0;
    let h = T::constant(0.5) * grid.dr;
    // Every per-station slice cut to n, so that the loop's index checks
    // fold into these; the kept data extended by an exact-size iterator
    // (sized once, no capacity check a station).
    let n = f.len();
    let (radii, inflow, q, tip) = (&grid.r[..n], &inflow[..n], &own.q[..n], &own.tip[..n]);
    let roots = &mut roots[..n];
    kept.extend(f.iter_mut().enumerate().map(|(i, fi)| {
        let r = radii[i];
        let sample = sample((r, h), inflow[i], &mut hint);
        let residual = station_residual(inflow[i], &coefficients(&sample), q[i], r, tip[i]);
        *fi = residual.value;
        roots[i] = !(residual.radicand < T::zero());
        StationAt { sample, residual }
    }));
}

impl<T, P, L, W, C> Residual<T> for MonolithicResidual<'_, T, P, L, W, C>
where
    T: Real,
    P: Polar<T> + Clone,
    L: TipLoss<T> + Clone,
    W: WakeContraction<T>,
    C: CoaxialCoupling<T>,
{
    fn dim(&self) -> usize {
        let (nu, nl) = self.sizes();
        nu + nl + if self.bordered() { 2 } else { 0 }
    }

    fn evaluate(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        self.assemble(x, f, false)
    }

    fn noise_floor(&self) -> T {
        station_sums_noise_floor(self.dim())
    }

    fn evaluate_with_jacobian(
        &mut self,
        x: &[T],
        f: &mut [T],
        jacobian: &mut [T],
    ) -> Result<bool, ResidualFailure> {
        self.assemble(x, f, true)?;
        self.lin.expand(jacobian);
        Ok(true)
    }

    /// The Newton step by the Jacobian's structure (`StructuredJacobian::step`),
    /// accepted only when J·step + F is at rounding level; otherwise
    /// `Ok(false)`, and the solver factors the dense Jacobian.
    fn evaluate_with_step(
        &mut self,
        x: &[T],
        f: &mut [T],
        step: &mut [T],
        needed_above: T,
    ) -> Result<bool, ResidualFailure> {
        // A converged point needs neither the Jacobian nor the step.
        self.residual(x, f)?;
        let norm = norm2(f);
        if norm < needed_above {
            return Ok(true);
        }
        // Deep in Newton's quadratic convergence, the step may reuse the
        // Jacobian's factors (a chord step), when that step is predicted
        // to converge: see [`chord_step_converges`]. The factors passed
        // the rounding check when they were formed; a chord step is the
        // same substitutions with another right-hand side (and the solver
        // still tests the step's descent on ‖R‖).
        if let Some(at) = self.factored_at_norm
            && chord_step_converges(at, norm, needed_above)
            && self.lin.chord_step(f, step)
        {
            return Ok(true);
        }
        self.linearize(x);
        self.factored_at_norm = None;
        // The step is used only when it solves the linear system to
        // rounding (else `Ok(false)`: the solver factors J densely).
        let ok = self.lin.step(f, step) && self.lin.solves(step, f);
        if ok {
            self.factored_at_norm = Some(norm);
        }
        Ok(ok)
    }
}

#[path = "monolithic_edge.rs"]
mod edge;
#[path = "monolithic_jacobian.rs"]
mod jacobian;
#[path = "monolithic_upper_split.rs"]
mod upper_split;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::SolverSettings;
    use crate::traits::{StopReason, TrimSolver};
    use crate::trim::Newton;

    #[test]
    fn newton_reaches_the_nested_solution() {
        let pair = crate::cases::ramasamy::<f64>(20).unwrap();
        let s = SolverSettings::<f64>::default();
        let trim = pair.trim(0.014, 0.25, 0.0, &s).unwrap();
        let sol = &trim.solution;
        let mut r = MonolithicResidual::trimmed(&pair, TrimTarget::TorqueBalance, 0.014, 0.25, 0.0);
        let mut x: Vec<f64> = sol.upper_sections.inflow.iter().map(|v| v * 1.05).collect();
        x.extend(sol.lower_sections.inflow.iter().map(|v| v * 0.95));
        x.push(sol.upper.collective_deg.to_radians() + 0.01);
        x.push(sol.lower.collective_deg.to_radians() - 0.01);
        let out = Newton::default().solve(&mut r, &x);
        assert_eq!(out.stop, StopReason::Converged, "{:?}", out.history);
        let th = r.collectives(&out.x);
        assert!(
            (th[0].to_degrees() - sol.upper.collective_deg).abs() < 1e-5,
            "{th:?}"
        );
        assert!((th[1].to_degrees() - sol.lower.collective_deg).abs() < 1e-5);
        eprintln!("{:?}", out.history);
    }

    #[test]
    fn chord_step_is_the_step_with_the_kept_factors() {
        // Factor at one point; a chord step for another right-hand side is
        // exactly the full step's substitution with those factors, and it
        // solves J·step = −f for the J linearized at the first point.
        let pair = crate::cases::ramasamy::<f64>(20).unwrap();
        let mut r = MonolithicResidual::trimmed(&pair, TrimTarget::TorqueBalance, 0.014, 0.25, 0.0);
        let refs = pair
            .reference_rotors(0.014, 0.0, &SolverSettings::default())
            .unwrap();
        let mut x: Vec<f64> = refs.inflow_half_thrust.clone();
        x.extend_from_slice(&refs.inflow_half_thrust);
        let theta = refs.collective_half_thrust_deg.to_radians();
        x.extend([theta, theta]);
        let n = x.len();
        let (mut f, mut step) = (vec![0.0; n], vec![0.0; n]);
        assert!(r.evaluate_with_step(&x, &mut f, &mut step, 0.0).unwrap());
        let g: Vec<f64> = f
            .iter()
            .enumerate()
            .map(|(i, v)| v * (1.0 + 0.1 * (i % 7) as f64))
            .collect();
        let (mut chord, mut full) = (vec![0.0; n], vec![0.0; n]);
        assert!(r.lin.chord_step(&g, &mut chord));
        assert!(r.lin.step(&g, &mut full));
        assert_eq!(chord, full);
        assert!(r.lin.solves(&chord, &g));
    }

    #[test]
    fn many_right_hand_sides_are_each_one_bit_for_bit() {
        // The tangent solves' batched chord steps (four right-hand sides
        // a group, the last group partial) against one right-hand side at
        // a time with the same factors.
        let pair = crate::cases::ramasamy::<f64>(20).unwrap();
        let mut r = MonolithicResidual::trimmed(&pair, TrimTarget::TorqueBalance, 0.014, 0.25, 0.0);
        let refs = pair
            .reference_rotors(0.014, 0.0, &SolverSettings::default())
            .unwrap();
        let mut x: Vec<f64> = refs.inflow_half_thrust.clone();
        x.extend(refs.inflow_half_thrust.iter().map(|v| v * 1.1));
        let theta = refs.collective_half_thrust_deg.to_radians();
        x.extend([theta, 0.9 * theta]);
        let n = x.len();
        let (mut f, mut step) = (vec![0.0; n], vec![0.0; n]);
        assert!(r.evaluate_with_step(&x, &mut f, &mut step, 0.0).unwrap());
        let rhs: Vec<Vec<f64>> = (0..6)
            .map(|k| {
                f.iter()
                    .enumerate()
                    .map(|(i, v)| v * (1.0 + 0.1 * ((i + 3 * k) % 7) as f64) + 1e-3 * k as f64)
                    .collect()
            })
            .collect();
        let mut many = vec![vec![0.0; n]; rhs.len()];
        assert!(r.lin.chord_steps(&rhs, &mut many).iter().all(|ok| *ok));
        for (g, y) in rhs.iter().zip(&many) {
            let mut one = vec![0.0; n];
            assert!(r.lin.chord_step(g, &mut one));
            assert_eq!(&one, y);
            assert!(r.lin.solves(y, g));
        }
    }
}
