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
//! without an admissible root has λ = D and E + T/F < 0 there, SPEC §6),
//! then the trim equations: the target (torque balance or thrust ratio) and
//! C_Tu + C_Tl − C_T,req. K_u is the wake model's at the current C_Tu.
//!
//! The Jacobian is assembled by the chain rule from the models' exact
//! partial derivatives ([`crate::traits::Polar::cl_slope`],
//! [`crate::traits::TipLoss::inflow_slope`],
//! [`crate::traits::WakeContraction::contraction_slopes`],
//! [`crate::traits::CoaxialCoupling::upper_station_partials`]) and the
//! derivatives of the linear interpolation between stations. Two places
//! are not differentiable and are taken one-sided: the jump of a lower
//! station across the wake edge r = K_u r_tip (its `inside` flag is held),
//! and the root-to-no-root kink of a station (the branch at the current
//! point is differentiated).

use crate::inflow::{RotorInflow, angle_of_attack};
use crate::models::coaxial::{CoaxialRotor, CoaxialState, TrimTarget};
use crate::models::geometry::{StationGrid, weights_from};
use crate::models::rotor::RotorModel;
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, Residual, ResidualFailure, StationCoefficients, TipLoss,
    TipLossInput, UpperStationInput, WakeContraction,
};

/// One rotor's station quantities at given inflows and collective, with
/// their derivatives (each station's depend only on its own λ and θ).
#[derive(Debug, Clone)]
struct RotorLocals<T> {
    /// Loading density q = dC_T/dr = ½ σ c_l r².
    q: Vec<T>,
    dq_dinflow: Vec<T>,
    dq_dtheta: Vec<T>,
    /// Tip-loss factor F and ∂F/∂λ.
    tip: Vec<T>,
    dtip_dinflow: Vec<T>,
    alpha: Vec<T>,
    /// ∂C_P/∂λ per station.
    dcp_dinflow: Vec<T>,
    /// Whether the station's momentum equation has an admissible root at
    /// the current point: at a solution λ = D + P√S with S ≥ 0 where it
    /// has one, and λ = D with S < 0 where it has not (SPEC §6).
    has_root: Vec<bool>,
    ct: T,
    dct_dtheta: T,
    cp_induced: T,
    cp_profile: T,
    dcp_dtheta: T,
}

fn rotor_locals<T, P, L>(rotor: &RotorModel<T, P, L>, inflow: &[T], theta: T, out: &mut RotorLocals<T>)
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
{
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let n = g.len();
    // Every entry is written below: size the buffers, do not clear them.
    out.has_root.resize(n, true);
    for v in [
        &mut out.q,
        &mut out.dq_dinflow,
        &mut out.dq_dtheta,
        &mut out.tip,
        &mut out.dtip_dinflow,
        &mut out.alpha,
        &mut out.dcp_dinflow,
    ] {
        v.resize(n, T::zero());
    }
    let half = T::constant(0.5);
    let (mut ct, mut dct, mut cpi, mut cp0, mut dcp) =
        (T::zero(), T::zero(), T::zero(), T::zero(), T::zero());
    // Every per-station slice cut to n, so that the loop's index checks
    // fold into these.
    let (radii, solidity, scale) = (&g.r[..n], &g.solidity[..n], &g.pitch_scale[..n]);
    let (inflow, by_station) = (&inflow[..n], &polars.by_station[..n]);
    let (q_out, dq_dl_out, dq_dt_out) = (&mut out.q[..n], &mut out.dq_dinflow[..n], &mut out.dq_dtheta[..n]);
    let (tip_out, dtip_out, alpha_out) = (&mut out.tip[..n], &mut out.dtip_dinflow[..n], &mut out.alpha[..n]);
    let (dcp_out, roots_out) = (&mut out.dcp_dinflow[..n], &mut out.has_root[..n]);
    for k in 0..n {
        let (r, sigma, lam, pitch_scale) = (radii[k], solidity[k], inflow[k], scale[k]);
        let polar = &polars.polars[by_station[k]];
        let alpha = angle_of_attack(g.pitch(k, theta), lam, r);
        let (cl, cl1) = (polar.cl(alpha), polar.cl_slope(alpha));
        let (cd, cd1) = (polar.cd(alpha), polar.cd_slope(alpha));
        // q = ½σ c_l r², ∂α/∂λ = −1/r, ∂α/∂θ = pitch_scale; the profile
        // power ½σ c_d r³ dr.
        let lift_scale = half * sigma * r; // ∂q/∂c_l = lift_scale r
        let q_scale = lift_scale * r;
        let profile_scale = q_scale * r * g.dr;
        let q = q_scale * cl;
        let dq_dl = -lift_scale * cl1;
        let dq_dt = q_scale * cl1 * pitch_scale;
        let profile = profile_scale * cd;
        let dprofile_dl = -q_scale * g.dr * cd1;
        let dprofile_dt = profile_scale * cd1 * pitch_scale;
        let input = TipLossInput {
            r,
            inflow: lam,
            blades: g.blades,
            root_radius: g.root_radius,
            tip_radius: g.tip_radius,
        };
        q_out[k] = q;
        dq_dl_out[k] = dq_dl;
        dq_dt_out[k] = dq_dt;
        (tip_out[k], dtip_out[k]) = rotor.tip_loss.factor_and_slope(&input);
        alpha_out[k] = alpha;
        roots_out[k] = true;
        dcp_out[k] = (q + lam * dq_dl) * g.dr + dprofile_dl;
        ct += q * g.dr;
        dct += dq_dt * g.dr;
        cpi += lam * q * g.dr;
        cp0 += profile;
        dcp += lam * dq_dt * g.dr + dprofile_dt;
    }
    out.ct = ct;
    out.dct_dtheta = dct;
    out.cp_induced = cpi;
    out.cp_profile = cp0;
    out.dcp_dtheta = dcp;
}

/// A station's momentum residual R = λ − D − P √(max(0, S)), S = E + T/F,
/// and the pieces of its derivative.
#[derive(Clone, Copy)]
struct StationResidual<T> {
    value: T,
    /// √S where S > 0, else 0.
    root: T,
    /// ∂R/∂S = −P/(2√S) where S > 0, else 0.
    dr_ds: T,
    radicand: T,
}

/// The station's residual with its own loading over tip loss,
/// T/F = q/(r F), formed with one division.
fn station_residual<T: Real>(
    inflow: T,
    c: &StationCoefficients<T>,
    q: T,
    r: T,
    tip: T,
) -> StationResidual<T> {
    let s = c.radicand + q / (r * tip);
    if s > T::zero() {
        let root = s.sqrt();
        StationResidual {
            value: inflow - c.offset - c.prefactor * root,
            root,
            dr_ds: -c.prefactor / (T::constant(2.0) * root),
            radicand: s,
        }
    } else {
        StationResidual {
            value: inflow - c.offset,
            root: T::zero(),
            dr_ds: T::zero(),
            radicand: s,
        }
    }
}

impl<T: Real> StationResidual<T> {
    /// ∂R along a change `d` of the coefficients (P, D, E).
    fn along(&self, d: &StationCoefficients<T>) -> T {
        -d.offset - self.root * d.prefactor + self.dr_ds * d.radicand
    }
}

/// The Jacobian of the monolithic system in the structure the physics
/// gives it: over the station inflows it is diagonal within each rotor
/// plus two interpolation neighbours in the other rotor (S), plus the
/// rank-one term that K_u(C_Tu) puts in every row (∂R/∂K_u times
/// ∂K_u/∂x); then two collective columns and two dense trim rows.
#[derive(Debug, Clone)]
struct Linearization<T> {
    nu: usize,
    nl: usize,
    trimmed: bool,
    /// ∂R_k/∂λ_k.
    diag: Vec<T>,
    /// Up to two (column, ∂R_k/∂λ_column) entries in the other rotor.
    neighbours: Vec<[(usize, T); 2]>,
    /// ∂R_k/∂θ_u, ∂R_k/∂θ_l, not counting the K_u term.
    theta: Vec<[T; 2]>,
    /// ∂R_k/∂K_u.
    dr_dk: Vec<T>,
    /// ∂K_u/∂λ (zero for the lower rotor's inflows).
    dk_dinflow: Vec<T>,
    /// ∂K_u/∂θ_u.
    dk_dtheta: T,
    /// The trim rows over the inflows and over the collectives.
    trim_inflow: [Vec<T>; 2],
    trim_theta: [[T; 2]; 2],
    /// Work space of [`Linearization::step`], kept between steps.
    scratch: StepScratch<T>,
}

/// The structured step's work space: inverse diagonals and pivots, the
/// Schur band, the right-hand sides and the residual check.
#[derive(Debug, Clone)]
struct StepScratch<T> {
    /// Half-width of the factored band.
    half: usize,
    inv_d: Vec<T>,
    band: Vec<T>,
    inv_pivot: Vec<T>,
    y: Vec<[T; 4]>,
    check: Vec<T>,
}

impl<T> Default for StepScratch<T> {
    fn default() -> Self {
        Self {
            half: 0,
            inv_d: Vec::new(),
            band: Vec::new(),
            inv_pivot: Vec::new(),
            y: Vec::new(),
            check: Vec::new(),
        }
    }
}

impl<T: Real> Default for Linearization<T> {
    fn default() -> Self {
        let z = T::zero();
        Self {
            nu: 0,
            nl: 0,
            trimmed: false,
            diag: Vec::new(),
            neighbours: Vec::new(),
            theta: Vec::new(),
            dr_dk: Vec::new(),
            dk_dinflow: Vec::new(),
            dk_dtheta: z,
            trim_inflow: [Vec::new(), Vec::new()],
            trim_theta: [[z, z], [z, z]],
            scratch: StepScratch::default(),
        }
    }
}

impl<T: Real> Linearization<T> {
    /// Zeroes every entry for a system of `nu` + `nl` stations.
    fn reset(&mut self, nu: usize, nl: usize, trimmed: bool) {
        let (n, z) = (nu + nl, T::zero());
        self.nu = nu;
        self.nl = nl;
        self.trimmed = trimmed;
        for v in [&mut self.diag, &mut self.dr_dk, &mut self.dk_dinflow] {
            v.clear();
            v.resize(n, z);
        }
        self.neighbours.clear();
        self.neighbours.resize(n, [(0, z), (0, z)]);
        self.theta.clear();
        self.theta.resize(n, [z, z]);
        for v in &mut self.trim_inflow {
            v.clear();
            v.resize(n, z);
        }
        self.dk_dtheta = z;
        self.trim_theta = [[z, z], [z, z]];
    }

    fn dim(&self) -> usize {
        self.nu + self.nl + if self.trimmed { 2 } else { 0 }
    }

    /// The dense Jacobian, row-major.
    fn expand(&self, jac: &mut [T]) {
        let (m, n) = (self.nu + self.nl, self.dim());
        jac.iter_mut().for_each(|v| *v = T::zero());
        for k in 0..m {
            let row = &mut jac[k * n..(k + 1) * n];
            row[k] += self.diag[k];
            for (c, v) in self.neighbours[k] {
                row[c] += v;
            }
            for (c, d) in self.dk_dinflow.iter().enumerate() {
                row[c] += self.dr_dk[k] * *d;
            }
            if self.trimmed {
                row[m] += self.theta[k][0] + self.dr_dk[k] * self.dk_dtheta;
                row[m + 1] += self.theta[k][1];
            }
        }
        if self.trimmed {
            for t in 0..2 {
                let row = &mut jac[(m + t) * n..(m + t + 1) * n];
                row[..m].copy_from_slice(&self.trim_inflow[t]);
                row[m] = self.trim_theta[t][0];
                row[m + 1] = self.trim_theta[t][1];
            }
        }
    }

    /// J·v, from the structure.
    fn apply(&self, v: &[T], out: &mut [T]) {
        let m = self.nu + self.nl;
        let dk = (0..m).fold(T::zero(), |a, c| a + self.dk_dinflow[c] * v[c])
            + if self.trimmed {
                self.dk_dtheta * v[m]
            } else {
                T::zero()
            };
        for k in 0..m {
            let mut acc = self.diag[k] * v[k] + self.dr_dk[k] * dk;
            for (c, w) in self.neighbours[k] {
                acc += w * v[c];
            }
            if self.trimmed {
                acc += self.theta[k][0] * v[m] + self.theta[k][1] * v[m + 1];
            }
            out[k] = acc;
        }
        if self.trimmed {
            for t in 0..2 {
                out[m + t] = (0..m).fold(T::zero(), |a, c| a + self.trim_inflow[t][c] * v[c])
                    + self.trim_theta[t][0] * v[m]
                    + self.trim_theta[t][1] * v[m + 1];
            }
        }
    }

    /// The Newton step −J⁻¹f by the structure: S = [[D_u, E_ul], [E_lu,
    /// D_l]] (D diagonal, E two entries a row) is solved through its Schur
    /// complement on the lower rotor, M = D_l − E_lu D_u⁻¹ E_ul, a band
    /// matrix factored without pivoting; the K_u rank-one term and the
    /// collectives are eliminated through a 3 × 3 system (Woodbury). O(N b²)
    /// for a band half-width b (about 2 for equal grids). `None` when a
    /// pivot vanishes or the band is wide; the caller then factors J densely.
    /// The step into `out`, in the kept work space; false when refused.
    fn step(&mut self, f: &[T], out: &mut [T]) -> bool {
        let mut scratch = std::mem::take(&mut self.scratch);
        let ok = self.factor_in(&mut scratch).is_some() && self.substitute_in(f, out, &mut scratch).is_some();
        self.scratch = scratch;
        ok
    }

    /// The step −J⁻¹f with the factors that the last [`Linearization::step`]
    /// left (J as linearized then): the chord (simplified Newton) step.
    fn chord_step(&mut self, f: &[T], out: &mut [T]) -> bool {
        let mut scratch = std::mem::take(&mut self.scratch);
        let ok = self.substitute_in(f, out, &mut scratch).is_some();
        self.scratch = scratch;
        ok
    }

    /// The factors of [`Linearization::step`]: D_u⁻¹ and the LU of the
    /// Schur band M, into the work space.
    fn factor_in(&self, sc: &mut StepScratch<T>) -> Option<()> {
        let (nu, nl) = (self.nu, self.nl);
        // M's band: lower row j couples to lower k through upper neighbours.
        let mut half = 0usize;
        for j in 0..nl {
            for (c, w) in self.neighbours[nu + j] {
                if w == T::zero() {
                    continue;
                }
                for (k, v) in self.neighbours[c] {
                    if v != T::zero() {
                        half = half.max((k - nu).abs_diff(j));
                    }
                }
            }
        }
        if half > 16 {
            return None;
        }
        let inv_d = &mut sc.inv_d;
        inv_d.clear();
        for d in &self.diag[..nu] {
            if !(d.abs() > T::zero()) {
                return None;
            }
            inv_d.push(T::one() / *d);
        }
        let width = 2 * half + 1;
        let band = &mut sc.band; // band[j][half + k − j]
        band.clear();
        band.resize(nl * width, T::zero());
        for j in 0..nl {
            band[j * width + half] += self.diag[nu + j];
            for (c, w) in self.neighbours[nu + j] {
                if w == T::zero() {
                    continue;
                }
                for (k, v) in self.neighbours[c] {
                    let col = k - nu;
                    band[j * width + (half + col) - j] -= w * v * inv_d[c];
                }
            }
        }
        // LU of the band in place (no pivoting); the pivots' inverses kept.
        let scale = band.iter().fold(T::zero(), |a, v| a.max(v.abs()));
        let inv_pivot = &mut sc.inv_pivot;
        inv_pivot.clear();
        for p in 0..nl {
            let pivot = band[p * width + half];
            if !(pivot.abs() > T::constant(1e-10) * scale) {
                return None;
            }
            let ip = T::one() / pivot;
            inv_pivot.push(ip);
            for i in p + 1..(p + half + 1).min(nl) {
                let l = band[i * width + half + p - i] * ip;
                band[i * width + half + p - i] = l;
                for c in p + 1..(p + half + 1).min(nl) {
                    let u = band[p * width + half + c - p];
                    band[i * width + half + c - i] -= l * u;
                }
            }
        }
        sc.half = half;
        Some(())
    }

    /// The substitutions of [`Linearization::step`] with the factors in
    /// the work space, for the right-hand side `f`.
    #[allow(clippy::needless_range_loop)] // lanes index rows of y pairwise
    fn substitute_in(&self, f: &[T], out: &mut [T], sc: &mut StepScratch<T>) -> Option<()> {
        let (nu, nl) = (self.nu, self.nl);
        let m = nu + nl;
        let StepScratch {
            half,
            inv_d,
            band,
            inv_pivot,
            y,
            ..
        } = sc;
        let half = *half;
        let width = 2 * half + 1;
        // S⁻¹ for all right-hand sides at once: F, ∂R/∂K_u and (trimmed)
        // the two collective columns, as the four lanes of y (zero
        // collective lanes when not trimmed; fixed width so the loops
        // vectorize).
        y.clear();
        y.extend((0..m).map(|i| [f[i], self.dr_dk[i], self.theta[i][0], self.theta[i][1]]));
        // Row updates y_j −= a y_c on all four lanes.
        fn axpy<T: Real>(y: &mut [[T; 4]], j: usize, a: T, c: usize) {
            let yc = y[c];
            for (v, u) in y[j].iter_mut().zip(yc) {
                *v -= a * u;
            }
        }
        fn scale_row<T: Real>(row: &mut [T; 4], a: T) {
            for v in row.iter_mut() {
                *v *= a;
            }
        }
        // Lower right-hand side of the Schur system: b_l − E_lu D_u⁻¹ b_u.
        for j in nu..m {
            for (c, w) in self.neighbours[j] {
                axpy(y, j, w * inv_d[c], c);
            }
        }
        for i in 0..nl {
            for p in i.saturating_sub(half)..i {
                axpy(y, nu + i, band[i * width + half + p - i], nu + p);
            }
        }
        for i in (0..nl).rev() {
            for c in i + 1..(i + half + 1).min(nl) {
                axpy(y, nu + i, band[i * width + half + c - i], nu + c);
            }
            scale_row(&mut y[nu + i], inv_pivot[i]);
        }
        for i in 0..nu {
            for (c, w) in self.neighbours[i] {
                axpy(y, i, w, c);
            }
            scale_row(&mut y[i], inv_d[i]);
        }
        // Lane sums Σ_i u_i y_i[lane] for u = ∂K_u/∂λ and the two trim
        // rows, in one pass.
        let mut sums = [[T::zero(); 4]; 3];
        for (i, yi) in y.iter().enumerate() {
            let us = [self.dk_dinflow[i], self.trim_inflow[0][i], self.trim_inflow[1][i]];
            for (acc, u) in sums.iter_mut().zip(us) {
                for (a, v) in acc.iter_mut().zip(yi) {
                    *a += u * *v;
                }
            }
        }
        let dot = |row: usize, lane: usize| sums[row][lane];
        // Unknowns of the small system: s = ∂K_u/∂x · Δx, then Δθ_u, Δθ_l.
        // With a = S⁻¹F (lane 0), b = S⁻¹ ∂R/∂K_u (lane 1) and C_t the
        // collective columns (lanes 2, 3): Δλ = −a − b s − Σ C_t Δθ_t, and
        //   (1 + v·b) s + Σ (v·C_t − v_θ,t) Δθ_t = −v·a
        //   (T_r·b) s + Σ (T_r·C_t − T_θ,rt) Δθ_t = f_r − T_r·a.
        let k = if self.trimmed { 3 } else { 1 };
        let mut sys = vec![T::zero(); k * (k + 1)];
        sys[0] = T::one() + dot(0, 1);
        sys[k] = -dot(0, 0);
        if self.trimmed {
            let vth = [self.dk_dtheta, T::zero()];
            for t in 0..2 {
                sys[1 + t] = dot(0, 2 + t) - vth[t];
            }
            for r in 0..2 {
                let row = (1 + r) * (k + 1);
                sys[row] = dot(1 + r, 1);
                for t in 0..2 {
                    sys[row + 1 + t] = dot(1 + r, 2 + t) - self.trim_theta[r][t];
                }
                sys[row + k] = f[m + r] - dot(1 + r, 0);
            }
        }
        let small = solve_small(k, &mut sys)?;
        let step = out;
        for (d, yi) in step.iter_mut().zip(y.iter()) {
            *d = -yi[0] - yi[1] * small[0];
            if self.trimmed {
                *d -= yi[2] * small[1] + yi[3] * small[2];
            }
        }
        if self.trimmed {
            step[m] = small[1];
            step[m + 1] = small[2];
        }
        step.iter().all(|x| x.is_finite()).then_some(())
    }

    /// Whether `step` solves J·step = −f to rounding: ‖J·step + f‖ ≤
    /// 1e-9 ‖f‖ (+ a floor at ε/1000).
    fn solves(&mut self, step: &[T], f: &[T]) -> bool {
        let mut r = std::mem::take(&mut self.scratch.check);
        r.clear();
        r.resize(f.len(), T::zero());
        self.apply(step, &mut r);
        r.iter_mut().zip(f.iter()).for_each(|(a, b)| *a += *b);
        let norm = |v: &[T]| v.iter().fold(T::zero(), |a, x| a + *x * *x).sqrt();
        let ok = norm(&r) <= T::constant(1e-9) * norm(f) + T::epsilon() * T::constant(1e-3);
        self.scratch.check = r;
        ok
    }
}

/// Gaussian elimination with partial pivoting on a k × (k + 1) augmented
/// system (k ≤ 3); `None` when singular.
fn solve_small<T: Real>(k: usize, a: &mut [T]) -> Option<Vec<T>> {
    let w = k + 1;
    for p in 0..k {
        let best = (p..k).max_by(|&i, &j| {
            a[i * w + p]
                .abs()
                .partial_cmp(&a[j * w + p].abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })?;
        if !(a[best * w + p].abs() > T::zero()) {
            return None;
        }
        for c in 0..w {
            a.swap(p * w + c, best * w + c);
        }
        for i in p + 1..k {
            let l = a[i * w + p] / a[p * w + p];
            for c in p..w {
                let u = a[p * w + c];
                a[i * w + c] -= l * u;
            }
        }
    }
    let mut x = vec![T::zero(); k];
    for i in (0..k).rev() {
        let mut v = a[i * w + k];
        for c in i + 1..k {
            v -= a[i * w + c] * x[c];
        }
        x[i] = v / a[i * w + i];
    }
    Some(x)
}

/// Rounding of the station sums of a system of `n` unknowns: 256 ε √n
/// times a typical inflow (0.1). The noise floor of both Newton systems.
fn station_sums_noise_floor<T: Real>(n: usize) -> T {
    T::constant(25.6) * T::epsilon() * T::from_count(n).sqrt()
}

/// Whether a chord step (the Jacobian's factors reused from the point
/// where the residual norm was `at`; now it is `norm`) is predicted to
/// bring the norm below `tolerance`. From `at` one Newton step led here,
/// so ‖R‖ ≈ c at² measures the curvature c; a chord step from J at a
/// distance of about ‖Δx‖ ≈ at gives ‖R′‖ ≈ 2 c at ‖R‖ = 2 ‖R‖² / at.
/// The test asks that with a further factor 2 of margin, and that the
/// residual fell by 1000 since `at` (quadratic convergence, not a lucky
/// step). On the sweeps and trims measured, the prediction came within
/// a factor 2 of the outcome; a step that misses is still one the solver
/// checks for descent, and the next is a chord step only if predicted to
/// converge in its turn.
fn chord_step_converges<T: Real>(at: T, norm: T, tolerance: T) -> bool {
    norm <= T::constant(1e-3) * at && T::constant(4.0) * norm * norm < tolerance * at
}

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
    lin: Linearization<T>,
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
}

/// The work space of a [`MonolithicResidual`] (station locals, the
/// structured Jacobian and its step's scratch, the kept station data),
/// handed from one residual to the next so that a sweep allocates it once
/// ([`MonolithicResidual::with_workspace`], [`MonolithicResidual::into_workspace`]).
pub struct MonolithicWorkspace<T: Real> {
    upper: RotorLocals<T>,
    lower: RotorLocals<T>,
    lin: Linearization<T>,
    assembled_at: Vec<T>,
    upper_at: Vec<UpperAt<T>>,
    lower_at: Vec<LowerAt<T>>,
}

impl<T: Real> Default for MonolithicWorkspace<T> {
    fn default() -> Self {
        Self {
            upper: RotorLocals::empty(),
            lower: RotorLocals::empty(),
            lin: Linearization::default(),
            assembled_at: Vec::new(),
            upper_at: Vec::new(),
            lower_at: Vec::new(),
        }
    }
}

/// An upper station as the residual pass saw it.
#[derive(Clone, Copy)]
struct UpperAt<T> {
    input: UpperStationInput<T>,
    residual: StationResidual<T>,
    /// Interpolation into the lower rotor at r_l = K_u r.
    weights: crate::models::geometry::Weights<T>,
    in_span: bool,
    /// The lower rotor's loading density there.
    q_at: T,
}

/// A lower station as the residual pass saw it.
#[derive(Clone, Copy)]
struct LowerAt<T> {
    input: LowerStationInput<T>,
    residual: StationResidual<T>,
    /// Interpolation into the upper rotor at r_u = r / K_u.
    weights: crate::models::geometry::Weights<T>,
    in_span: bool,
    /// The upper rotor's loading density there.
    q_at: T,
}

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
            lin: Linearization::default(),
            assembled_at: Vec::new(),
            upper_at: Vec::new(),
            lower_at: Vec::new(),
            contraction_at: None,
            factored_at_norm: None,
        }
    }

    /// The same residual working in `workspace`'s buffers (kept from an
    /// earlier residual; nothing of its content is used).
    pub fn with_workspace(mut self, workspace: MonolithicWorkspace<T>) -> Self {
        let MonolithicWorkspace {
            upper,
            lower,
            lin,
            mut assembled_at,
            upper_at,
            lower_at,
        } = workspace;
        assembled_at.clear();
        (self.upper, self.lower, self.lin) = (upper, lower, lin);
        (self.assembled_at, self.upper_at, self.lower_at) = (assembled_at, upper_at, lower_at);
        self.contraction_at = None;
        self.factored_at_norm = None;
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
        if self.trim.is_some() {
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

    fn contraction(&self, ct_upper: T, theta_upper: T) -> Result<Contraction<T>, ResidualFailure> {
        let rotor = self.rotor;
        if let Some(k) = rotor.coupling.fixed_contraction() {
            return Ok(Contraction {
                value: k,
                dthrust: T::zero(),
                dtheta: T::zero(),
            });
        }
        let g = rotor.upper.grid();
        let input = rotor.wake_input(self.z_over_d, ct_upper, theta_upper);
        let value = rotor.wake.upper_to_lower_contraction(&input);
        if !(value.is_finite() && value > T::zero()) {
            return Err(ResidualFailure {
                reason: format!("wake contraction K_u = {}", value.to_f64()),
            });
        }
        let slopes = rotor.wake.contraction_slopes(&input);
        // θ_tw is linear in θ_u (degrees): d θ_tw / d θ_u [rad].
        let dtwist = T::one().to_degrees() * g.twist_slope_scale_deg;
        Ok(Contraction {
            value,
            dthrust: slopes.thrust,
            dtheta: slopes.twist_deg * dtwist,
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

    /// Evaluates R at `x`, keeping each station's coupling input, momentum
    /// residual and interpolation weights for [`Self::linearize`].
    fn residual(&mut self, x: &[T], f: &mut [T]) -> Result<(), ResidualFailure> {
        let rotor = self.rotor;
        let (nu, nl) = self.sizes();
        let n = x.len();
        let [theta_u, theta_l] = self.collectives(x);
        let right_angle = T::PI() * T::constant(0.5);
        if !(theta_u.abs() <= right_angle && theta_l.abs() <= right_angle) {
            return Err(ResidualFailure {
                reason: "collective beyond ±90°".into(),
            });
        }
        self.assembled_at.clear();
        let (lam_u, lam_l) = (&x[..nu], &x[nu..nu + nl]);
        rotor_locals(&rotor.upper, lam_u, theta_u, &mut self.upper);
        rotor_locals(&rotor.lower, lam_l, theta_l, &mut self.lower);
        let k = self.contraction(self.upper.ct, theta_u)?;
        let mut roots_u = std::mem::take(&mut self.upper.has_root);
        let mut roots_l = std::mem::take(&mut self.lower.has_root);
        let (mut upper_at, mut lower_at) = (
            std::mem::take(&mut self.upper_at),
            std::mem::take(&mut self.lower_at),
        );
        upper_at.clear();
        lower_at.clear();
        let (up, lo) = (&self.upper, &self.lower);
        let (gu, gl) = (rotor.upper.grid(), rotor.lower.grid());
        let (climb, kt) = (self.climb, rotor.far_wake_contraction());
        let mut hint = 0;
        // Upper stations (eq. 18 or the chosen model).
        for i in 0..nu {
            let r = gu.r[i];
            let r_l = k.value * r;
            let w = weights_from(&gl.r, r_l, &mut hint);
            let in_span = !(r_l < gl.root_radius || r_l > gl.tip_radius);
            let q_at = if in_span { w.value(&lo.q) } else { T::zero() };
            let input = UpperStationInput {
                climb,
                contraction: k.value,
                far_wake_contraction: kt,
                own_induced_previous: lam_u[i] - climb,
                lower_loading: q_at / r_l,
                lower_inflow: w.value(lam_l),
                lower_tip_loss: w.value(&lo.tip),
            };
            let c = rotor.coupling.upper_station(&input);
            let s = station_residual(lam_u[i], &c, up.q[i], r, up.tip[i]);
            f[i] = s.value;
            roots_u[i] = !(s.radicand < T::zero());
            upper_at.push(UpperAt {
                input,
                residual: s,
                weights: w,
                in_span,
                q_at,
            });
        }
        let mut hint = 0;
        // Lower stations (eq. 19 or the chosen model).
        let wake_edge = k.value * gu.tip_radius;
        for j in 0..nl {
            let r = gl.r[j];
            let inside = r <= wake_edge;
            let r_u = r / k.value;
            let w = weights_from(&gu.r, r_u, &mut hint);
            let in_span = inside && !(r_u < gu.root_radius || r_u > gu.tip_radius);
            let q_at = if in_span { w.value(&up.q) } else { T::zero() };
            let input = if inside {
                LowerStationInput {
                    climb,
                    contraction: k.value,
                    far_wake_contraction: kt,
                    inside_upper_wake: true,
                    upper_loading: q_at / r_u,
                    upper_induced: w.value(lam_u) - climb,
                    upper_tip_loss: w.value(&up.tip),
                }
            } else {
                LowerStationInput {
                    climb,
                    contraction: k.value,
                    far_wake_contraction: kt,
                    inside_upper_wake: false,
                    upper_loading: T::zero(),
                    upper_induced: T::zero(),
                    upper_tip_loss: T::one(),
                }
            };
            let c = rotor.coupling.lower_station(&input);
            let s = station_residual(lam_l[j], &c, lo.q[j], r, lo.tip[j]);
            f[nu + j] = s.value;
            roots_l[j] = !(s.radicand < T::zero());
            lower_at.push(LowerAt {
                input,
                residual: s,
                weights: w,
                in_span,
                q_at,
            });
        }
        self.upper.has_root = roots_u;
        self.lower.has_root = roots_l;
        self.upper_at = upper_at;
        self.lower_at = lower_at;
        self.contraction_at = Some(k);
        let (up, lo) = (&self.upper, &self.lower);
        // The trim equations.
        if let Some((target, ct_required)) = self.trim {
            let (cpu, cpl) = (up.cp_induced + up.cp_profile, lo.cp_induced + lo.cp_profile);
            f[n - 2] = match target {
                TrimTarget::TorqueBalance => cpu - cpl,
                TrimTarget::ThrustRatio(ratio) => up.ct - ratio * lo.ct,
            };
            f[n - 1] = up.ct + lo.ct - ct_required;
        }
        self.assembled_at.extend_from_slice(x);
        Ok(())
    }

    /// ∂R/∂x at the point [`Self::residual`] last evaluated (`x`), into
    /// `self.lin`, from the data it kept.
    fn linearize(&mut self, x: &[T]) {
        let rotor = self.rotor;
        let (nu, nl) = self.sizes();
        let trimmed = self.trim.is_some();
        let Some(k) = self.contraction_at else {
            return;
        };
        let (lam_u, lam_l) = (&x[..nu], &x[nu..nu + nl]);
        let mut lin = std::mem::take(&mut self.lin);
        let (up, lo) = (&self.upper, &self.lower);
        let (gu, gl) = (rotor.upper.grid(), rotor.lower.grid());
        lin.reset(nu, nl, trimmed);
        // ∂K_u/∂x: through C_Tu (every upper λ and θ_u) and the twist.
        for i in 0..nu {
            lin.dk_dinflow[i] = k.dthrust * up.dct_dinflow(i, gu);
        }
        lin.dk_dtheta = k.dthrust * up.dct_dtheta + k.dtheta;
        for (i, at) in self.upper_at.iter().enumerate() {
            let (r, s, w) = (gu.r[i], &at.residual, &at.weights);
            let r_l = k.value * r;
            let d = rotor.coupling.upper_station_partials(&at.input);
            // Own inflow: directly, through T/F, and as the own induced input.
            let (dl, dt) = up.own_slopes(i, r, s);
            lin.diag[i] = T::one() + s.along(&d.own_induced) + dl;
            lin.theta[i][0] = dt;
            // The lower rotor's data at r_l.
            let (a_load, a_inflow, a_tip) = (
                s.along(&d.lower_loading),
                s.along(&d.lower_inflow),
                s.along(&d.lower_tip_loss),
            );
            let inv_rl = T::one() / r_l;
            let a_load_rl = a_load * inv_rl; // the loading enters as q/r_l
            for (slot, (j, wj)) in w.pairs().into_iter().enumerate() {
                let mut v = a_inflow * wj + a_tip * wj * lo.dtip_dinflow[j];
                if at.in_span {
                    v += a_load_rl * wj * lo.dq_dinflow[j];
                    lin.theta[i][1] += a_load_rl * wj * lo.dq_dtheta[j];
                }
                lin.neighbours[i][slot] = (nu + j, v);
            }
            // K_u: directly and through r_l = K_u r.
            let dq_at = if at.in_span { w.slope(&lo.q) } else { T::zero() };
            let dload_dr = (dq_at - at.q_at * inv_rl) * inv_rl;
            lin.dr_dk[i] = s.along(&d.contraction)
                + r * (a_load * dload_dr + a_inflow * w.slope(lam_l) + a_tip * w.slope(&lo.tip));
        }
        let inv_k = T::one() / k.value;
        for (j, at) in self.lower_at.iter().enumerate() {
            let (r, s, w) = (gl.r[j], &at.residual, &at.weights);
            let r_u = r * inv_k;
            let row = nu + j;
            let d = rotor.coupling.lower_station_partials(&at.input);
            let (dl, dt) = lo.own_slopes(j, r, s);
            lin.diag[row] = T::one() + dl;
            lin.theta[row][1] = dt;
            let mut g_k = s.along(&d.contraction);
            if at.input.inside_upper_wake {
                let (a_load, a_ind, a_tip) = (
                    s.along(&d.upper_loading),
                    s.along(&d.upper_induced),
                    s.along(&d.upper_tip_loss),
                );
                let inv_ru = k.value / r; // 1/r_u
                let a_load_ru = a_load * inv_ru; // the loading enters as q/r_u
                for (slot, (m, wm)) in w.pairs().into_iter().enumerate() {
                    let mut v = a_ind * wm + a_tip * wm * up.dtip_dinflow[m];
                    if at.in_span {
                        v += a_load_ru * wm * up.dq_dinflow[m];
                        lin.theta[row][0] += a_load_ru * wm * up.dq_dtheta[m];
                    }
                    lin.neighbours[row][slot] = (m, v);
                }
                let dq_at = if at.in_span { w.slope(&up.q) } else { T::zero() };
                let dload_dr = (dq_at - at.q_at * inv_ru) * inv_ru;
                let dru_dk = -r_u * inv_k; // ∂(r/K_u)/∂K_u
                g_k += dru_dk * (a_load * dload_dr + a_ind * w.slope(lam_u) + a_tip * w.slope(&up.tip));
            }
            lin.dr_dk[row] = g_k;
        }
        // The trim rows.
        if let Some((target, _)) = self.trim {
            for i in 0..nu {
                let dct = up.dq_dinflow[i] * gu.dr;
                lin.trim_inflow[0][i] = match target {
                    TrimTarget::TorqueBalance => up.dcp_dinflow[i],
                    TrimTarget::ThrustRatio(_) => dct,
                };
                lin.trim_inflow[1][i] = dct;
            }
            for j in 0..nl {
                let dct = lo.dq_dinflow[j] * gl.dr;
                lin.trim_inflow[0][nu + j] = match target {
                    TrimTarget::TorqueBalance => -lo.dcp_dinflow[j],
                    TrimTarget::ThrustRatio(ratio) => -ratio * dct,
                };
                lin.trim_inflow[1][nu + j] = dct;
            }
            lin.trim_theta[0] = match target {
                TrimTarget::TorqueBalance => [up.dcp_dtheta, -lo.dcp_dtheta],
                TrimTarget::ThrustRatio(ratio) => [up.dct_dtheta, -ratio * lo.dct_dtheta],
            };
            lin.trim_theta[1] = [up.dct_dtheta, lo.dct_dtheta];
        }
        self.lin = lin;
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
        let [theta_u, _] = self.collectives(x);
        let contraction = self.contraction(self.upper.ct, theta_u)?.value;
        Ok(CoaxialState {
            upper: self.upper.to_inflow(&x[..nu]),
            lower: self.lower.to_inflow(&x[nu..nu + nl]),
            contraction,
        })
    }
}

impl<T: Real> RotorLocals<T> {
    fn empty() -> Self {
        Self {
            q: Vec::new(),
            dq_dinflow: Vec::new(),
            dq_dtheta: Vec::new(),
            tip: Vec::new(),
            dtip_dinflow: Vec::new(),
            alpha: Vec::new(),
            dcp_dinflow: Vec::new(),
            has_root: Vec::new(),
            ct: T::zero(),
            dct_dtheta: T::zero(),
            cp_induced: T::zero(),
            cp_profile: T::zero(),
            dcp_dtheta: T::zero(),
        }
    }

    /// ∂R_k/∂λ_k and ∂R_k/∂θ through the station's own loading T = q/r
    /// and tip loss F, with the momentum coefficients held: R depends on
    /// them through S = E + T/F.
    fn own_slopes(&self, k: usize, r: T, s: &StationResidual<T>) -> (T, T) {
        // ∂(q/(r F))/∂λ = (F ∂q/∂λ − q ∂F/∂λ)/(r F²), with one division.
        let f = self.tip[k];
        let inv = T::one() / (r * f * f);
        let ds_dl = (f * self.dq_dinflow[k] - self.q[k] * self.dtip_dinflow[k]) * inv;
        (s.dr_ds * ds_dl, s.dr_ds * self.dq_dtheta[k] * f * inv)
    }

    /// The stations at `inflow` as a converged solve leaves them.
    fn to_inflow(&self, inflow: &[T]) -> RotorInflow<T> {
        RotorInflow {
            inflow: inflow.to_vec(),
            tip_loss: self.tip.clone(),
            loading: self.q.clone(),
            alpha: self.alpha.clone(),
            has_root: self.has_root.clone(),
            ct: self.ct,
            cp_induced: self.cp_induced,
            cp_profile: self.cp_profile,
            stations_without_root: self.has_root.iter().filter(|h| !**h).count(),
            stations_unconverged: 0,
        }
    }

    /// ∂C_T/∂λ_k = ∂q_k/∂λ dr.
    fn dct_dinflow(&self, k: usize, grid: &StationGrid<T>) -> T {
        self.dq_dinflow[k] * grid.dr
    }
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
        nu + nl + if self.trim.is_some() { 2 } else { 0 }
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

    /// The Newton step by the Jacobian's structure ([`Linearization::step`]),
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
        let norm = crate::trim::norm2(f);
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

/// The isolated rotor trimmed to a thrust as one Newton system (SPEC §5):
/// unknowns x = [λ_1 … λ_N, θ_0], equations R_i = λ_i − D − P √(max(0,
/// E + T_i/F_i)) with the isolated coefficients, and C_T − C_T,req. Its
/// Jacobian is diagonal in the inflows, bordered by the collective's
/// column and the thrust row, so the Newton step costs O(N)
/// ([`IsolatedSystem::bordered_step`]).
pub struct IsolatedSystem<'a, T: Real, P, L> {
    rotor: &'a RotorModel<T, P, L>,
    ct_required: T,
    climb: T,
    locals: RotorLocals<T>,
    /// ∂R_i/∂λ_i and ∂R_i/∂θ_0.
    diag: Vec<T>,
    column: Vec<T>,
    /// The point the locals were last assembled at (empty: none).
    assembled_at: Vec<T>,
}

impl<'a, T: Real, P: Polar<T>, L: TipLoss<T>> IsolatedSystem<'a, T, P, L> {
    /// The system of `rotor` trimmed to `ct_required` at climb ratio `climb`.
    pub fn new(rotor: &'a RotorModel<T, P, L>, ct_required: T, climb: T) -> Self {
        Self {
            rotor,
            ct_required,
            climb,
            locals: RotorLocals::empty(),
            diag: Vec::new(),
            column: Vec::new(),
            assembled_at: Vec::new(),
        }
    }

    /// Evaluates R at `x`; with `linearize`, also the diagonal and the
    /// collective column (the thrust row is in `self.locals`).
    fn assemble(&mut self, x: &[T], f: &mut [T], linearize: bool) -> Result<(), ResidualFailure> {
        let n = self.rotor.grid().len();
        let theta = x[n];
        if !(theta.abs() <= T::PI() * T::constant(0.5)) {
            return Err(ResidualFailure {
                reason: "collective beyond ±90°".into(),
            });
        }
        self.assembled_at.clear();
        rotor_locals(self.rotor, &x[..n], theta, &mut self.locals);
        let (g, loc) = (self.rotor.grid(), &mut self.locals);
        let c = crate::inflow::isolated_coefficients(self.climb);
        if linearize {
            self.diag.clear();
            self.diag.resize(n, T::zero());
            self.column.clear();
            self.column.resize(n, T::zero());
        }
        for i in 0..n {
            let (r, fi) = (g.r[i], loc.tip[i]);
            let s = station_residual(x[i], &c, loc.q[i], r, fi);
            f[i] = s.value;
            loc.has_root[i] = !(s.radicand < T::zero());
            if linearize {
                let (dl, dt) = loc.own_slopes(i, r, &s);
                self.diag[i] = T::one() + dl;
                self.column[i] = dt;
            }
        }
        f[n] = loc.ct - self.ct_required;
        self.assembled_at.extend_from_slice(x);
        Ok(())
    }

    /// The Newton step of the bordered diagonal system
    /// [[diag(d), c], [tᵀ, t_θ]] Δx = −f: Δθ = (Σ t_i f_i/d_i − f_N) /
    /// (t_θ − Σ t_i c_i/d_i), Δλ_i = −(f_i + c_i Δθ)/d_i. `None` when a
    /// pivot vanishes.
    fn bordered_step(&self, f: &[T], step: &mut [T]) -> Option<()> {
        let n = self.diag.len();
        let dr = self.rotor.grid().dr;
        let (mut num, mut den) = (-f[n], self.locals.dct_dtheta);
        #[allow(clippy::needless_range_loop)] // i indexes four per-station arrays
        for i in 0..n {
            let d = self.diag[i];
            if !(d.abs() > T::zero()) {
                return None;
            }
            let t = self.locals.dq_dinflow[i] * dr;
            num += t * f[i] / d;
            den -= t * self.column[i] / d;
        }
        if !(den.abs() > T::zero()) {
            return None;
        }
        let dtheta = num / den;
        for (i, s) in step[..n].iter_mut().enumerate() {
            *s = -(f[i] + self.column[i] * dtheta) / self.diag[i];
        }
        step[n] = dtheta;
        step.iter().all(|v| v.is_finite()).then_some(())
    }

    /// The rotor's stations at `x` as the isolated solve leaves them.
    pub fn state(&mut self, x: &[T]) -> Result<RotorInflow<T>, ResidualFailure> {
        // The solver's last evaluation is usually at `x` already.
        if self.assembled_at != x {
            let mut f = vec![T::zero(); x.len()];
            self.assemble(x, &mut f, false)?;
        }
        Ok(self.locals.to_inflow(&x[..self.rotor.grid().len()]))
    }
}

impl<T: Real, P: Polar<T>, L: TipLoss<T>> Residual<T> for IsolatedSystem<'_, T, P, L> {
    fn dim(&self) -> usize {
        self.rotor.grid().len() + 1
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
        let n = self.diag.len();
        let w = n + 1;
        jacobian.iter_mut().for_each(|v| *v = T::zero());
        let dr = self.rotor.grid().dr;
        for i in 0..n {
            jacobian[i * w + i] = self.diag[i];
            jacobian[i * w + n] = self.column[i];
            jacobian[n * w + i] = self.locals.dq_dinflow[i] * dr;
        }
        jacobian[n * w + n] = self.locals.dct_dtheta;
        Ok(true)
    }

    fn evaluate_with_step(
        &mut self,
        x: &[T],
        f: &mut [T],
        step: &mut [T],
        needed_above: T,
    ) -> Result<bool, ResidualFailure> {
        self.assemble(x, f, true)?;
        Ok(crate::trim::norm2(f) < needed_above || self.bordered_step(f, step).is_some())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::SolverSettings;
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
    fn chord_prediction_takes_a_chord_step_only_deep_in_quadratic_convergence() {
        // Residual norms from a Ramasamy sweep's Newton histories: from a
        // Jacobian at 4.4e-5 a residual of 3.6e-10 is one chord step from
        // 1e-11 (2 · 3.6e-10² / 4.4e-5 = 6e-15); from 5.8e-4, 3.3e-7 is
        // not (3.7e-10), and neither is any residual that fell by less
        // than 1000.
        assert!(chord_step_converges(4.4e-5, 3.6e-10, 1e-11));
        assert!(!chord_step_converges(5.8e-4, 3.25e-7, 1e-11));
        assert!(!chord_step_converges(1e-9, 1e-11, 1e-11));
        assert!(!chord_step_converges(1e-8, 2e-11, 1e-11));
    }
}
