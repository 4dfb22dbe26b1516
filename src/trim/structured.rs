//! The structured linear solve of the monolithic Newton systems: a matrix
//! over two blocks of unknowns, diagonal within each block with up to two
//! entries a row into the other block, plus a rank-one term in every row,
//! optionally bordered by two columns and two dense rows. Its step costs
//! O(N b²) for a band half-width b instead of a dense O(N³) factorisation.
//! It knows nothing of rotors: the formulation fills the entries.
//!
//! The physics that gives this structure (docs/MODEL.md): each station's
//! momentum residual depends on its own inflow, on the two stations of the
//! other rotor that the pair map interpolates between, on K_u (a function
//! of the upper rotor's thrust, hence of every upper inflow: the rank-one
//! term) and on the collectives; the trim equations are dense.

use crate::traits::Real;

/// The Jacobian of the monolithic system in the structure the physics
/// gives it: over the station inflows it is diagonal within each rotor
/// plus two interpolation neighbours in the other rotor (S), plus the
/// rank-one term that K_u(C_Tu) puts in every row (∂R/∂K_u times
/// ∂K_u/∂x); then two collective columns and two dense trim rows.
#[derive(Debug, Clone)]
pub(crate) struct StructuredJacobian<T> {
    pub(crate) nu: usize,
    pub(crate) nl: usize,
    pub(crate) trimmed: bool,
    /// ∂R_k/∂λ_k.
    pub(crate) diag: Vec<T>,
    /// Up to two (column, ∂R_k/∂λ_column) entries in the other rotor.
    pub(crate) neighbours: Vec<[(usize, T); 2]>,
    /// ∂R_k/∂θ_u, ∂R_k/∂θ_l, not counting the K_u term.
    pub(crate) theta: Vec<[T; 2]>,
    /// ∂R_k/∂K_u.
    pub(crate) dr_dk: Vec<T>,
    /// ∂K_u/∂λ (zero for the lower rotor's inflows).
    pub(crate) dk_dinflow: Vec<T>,
    /// ∂K_u/∂θ_u.
    pub(crate) dk_dtheta: T,
    /// The trim rows over the inflows and over the collectives.
    pub(crate) trim_inflow: [Vec<T>; 2],
    pub(crate) trim_theta: [[T; 2]; 2],
    /// Work space of [`StructuredJacobian::step`], kept between steps.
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

impl<T: Real> Default for StructuredJacobian<T> {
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

impl<T: Real> StructuredJacobian<T> {
    /// Zeroes every entry for a system of `nu` + `nl` stations.
    pub(crate) fn reset(&mut self, nu: usize, nl: usize, trimmed: bool) {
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

    pub(crate) fn dim(&self) -> usize {
        self.nu + self.nl + if self.trimmed { 2 } else { 0 }
    }

    /// The dense Jacobian, row-major.
    pub(crate) fn expand(&self, jac: &mut [T]) {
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
    pub(crate) fn apply(&self, v: &[T], out: &mut [T]) {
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
    pub(crate) fn step(&mut self, f: &[T], out: &mut [T]) -> bool {
        let mut scratch = std::mem::take(&mut self.scratch);
        let ok = self.factor_in(&mut scratch).is_some() && self.substitute_in(f, out, &mut scratch).is_some();
        self.scratch = scratch;
        ok
    }

    /// The step −J⁻¹f with the factors that the last [`StructuredJacobian::step`]
    /// left (J as linearized then): the chord (simplified Newton) step.
    pub(crate) fn chord_step(&mut self, f: &[T], out: &mut [T]) -> bool {
        let mut scratch = std::mem::take(&mut self.scratch);
        let ok = self.substitute_in(f, out, &mut scratch).is_some();
        self.scratch = scratch;
        ok
    }

    /// The factors of [`StructuredJacobian::step`]: D_u⁻¹ and the LU of the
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

    /// The substitutions of [`StructuredJacobian::step`] with the factors in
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
    pub(crate) fn solves(&mut self, step: &[T], f: &[T]) -> bool {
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
pub(crate) fn station_sums_noise_floor<T: Real>(n: usize) -> T {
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
pub(crate) fn chord_step_converges<T: Real>(at: T, norm: T, tolerance: T) -> bool {
    norm <= T::constant(1e-3) * at && T::constant(4.0) * norm * norm < tolerance * at
}

#[cfg(test)]
mod tests {
    use super::*;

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
