//! A structured linear solve: a square matrix over two blocks of unknowns,
//! diagonal within each block with up to four entries a row into the other
//! block, plus a rank-one term u vᵀ, optionally bordered by two columns,
//! two dense rows and their 2 × 2 corner. Its step costs O(N b²) for a
//! band half-width b instead of a dense O(N³) factorisation.
//!
//! The solver knows only the matrix; the monolithic formulation
//! (`formulation::monolithic`) fills its entries.

use crate::traits::Real;

/// The matrix, with the unknowns ordered as the first block
/// (`first_size` of them), the second block (`second_size`) and, when
/// `bordered`, the two bordering unknowns:
///
/// ```text
/// J = [ D + E + u vᵀ   C + u (v_b, 0) ]
///     [ B              Z              ]
/// ```
///
/// D diagonal, E up to four entries a row in the other block, C the two
/// bordering columns, u and v the rank-one term's left and right vectors
/// (v_b the right vector's entry in the first bordering column), B the two
/// bordering rows and Z the corner. Without the border, J = D + E + u vᵀ.
#[derive(Debug, Clone)]
pub(crate) struct StructuredJacobian<T> {
    /// Unknowns in the first block.
    pub(crate) first_size: usize,
    /// Unknowns in the second block.
    pub(crate) second_size: usize,
    /// Whether the two bordering columns and rows are present.
    pub(crate) bordered: bool,
    /// D, the diagonal over both blocks.
    pub(crate) diag: Vec<T>,
    /// E: up to four (column, value) entries a row in the other block (an
    /// unused slot holds the value zero).
    pub(crate) off_block: Vec<[(usize, T); 4]>,
    /// C: each block row's entries in the two bordering columns, not
    /// counting the rank-one term.
    pub(crate) border_columns: Vec<[T; 2]>,
    /// u, the rank-one term's left vector (over the block rows).
    pub(crate) rank_one_left: Vec<T>,
    /// v, the rank-one term's right vector over the block columns.
    pub(crate) rank_one_right: Vec<T>,
    /// v_b, the right vector's entry in the first bordering column (its
    /// entry in the second is zero).
    pub(crate) rank_one_right_border: T,
    /// B, the two bordering rows over the block columns.
    pub(crate) border_rows: [Vec<T>; 2],
    /// Z, the bordering rows' entries in the bordering columns.
    pub(crate) corner: [[T; 2]; 2],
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
            first_size: 0,
            second_size: 0,
            bordered: false,
            diag: Vec::new(),
            off_block: Vec::new(),
            border_columns: Vec::new(),
            rank_one_left: Vec::new(),
            rank_one_right: Vec::new(),
            rank_one_right_border: z,
            border_rows: [Vec::new(), Vec::new()],
            corner: [[z, z], [z, z]],
            scratch: StepScratch::default(),
        }
    }
}

impl<T: Real> StructuredJacobian<T> {
    /// Sizes the entries for blocks of `first_size` and `second_size`
    /// unknowns, with or without the border, without zeroing them: the
    /// caller writes every entry it uses (the diagonal, E's four slots, the
    /// bordering columns, u, v over both blocks and, bordered, the rows, v_b
    /// and the corner). Without the border, the rows and the corner are
    /// zeroed (the lane sums read the rows).
    pub(crate) fn size_for(&mut self, first_size: usize, second_size: usize, bordered: bool) {
        let (m, z) = (first_size + second_size, T::zero());
        self.first_size = first_size;
        self.second_size = second_size;
        self.bordered = bordered;
        for vector in [&mut self.diag, &mut self.rank_one_left, &mut self.rank_one_right] {
            vector.resize(m, z);
        }
        self.off_block.resize(m, [(0, z); 4]);
        self.border_columns.resize(m, [z, z]);
        for row in &mut self.border_rows {
            row.resize(m, z);
            if !bordered {
                row.fill(z);
            }
        }
        if !bordered {
            self.rank_one_right_border = z;
            self.corner = [[z, z], [z, z]];
        }
    }

    /// Unknowns in both blocks: the rows and columns before the border.
    fn block_dim(&self) -> usize {
        self.first_size + self.second_size
    }

    /// Rows (and columns) of the whole matrix.
    pub(crate) fn dim(&self) -> usize {
        self.block_dim() + if self.bordered { 2 } else { 0 }
    }

    /// The dense matrix, row-major.
    pub(crate) fn expand(&self, jac: &mut [T]) {
        let (m, n) = (self.block_dim(), self.dim());
        jac.iter_mut().for_each(|v| *v = T::zero());
        for i in 0..m {
            let row = &mut jac[i * n..(i + 1) * n];
            row[i] += self.diag[i];
            for (c, v) in self.off_block[i] {
                row[c] += v;
            }
            for (c, right) in self.rank_one_right.iter().enumerate() {
                row[c] += self.rank_one_left[i] * *right;
            }
            if self.bordered {
                row[m] += self.border_columns[i][0] + self.rank_one_left[i] * self.rank_one_right_border;
                row[m + 1] += self.border_columns[i][1];
            }
        }
        if self.bordered {
            for t in 0..2 {
                let row = &mut jac[(m + t) * n..(m + t + 1) * n];
                row[..m].copy_from_slice(&self.border_rows[t]);
                row[m] = self.corner[t][0];
                row[m + 1] = self.corner[t][1];
            }
        }
    }

    /// J·x, from the structure.
    pub(crate) fn apply(&self, x: &[T], out: &mut [T]) {
        let m = self.block_dim();
        // Every per-row slice cut to m, so that the loops need no index
        // checks of their own (the sums in the same order).
        let (xb, right) = (&x[..m], &self.rank_one_right[..m]);
        let dot = |w: &[T]| w.iter().zip(xb).fold(T::zero(), |a, (w, v)| a + *w * *v);
        let right_x = dot(right)
            + if self.bordered {
                self.rank_one_right_border * x[m]
            } else {
                T::zero()
            };
        let (x_border, out_block) = (&x[m..], &mut out[..m]);
        let rows = (self.diag[..m].iter())
            .zip(&self.rank_one_left[..m])
            .zip(&self.off_block[..m])
            .zip(&self.border_columns[..m]);
        for (i, (((d, left), entries), columns)) in rows.enumerate() {
            let mut acc = *d * xb[i] + *left * right_x;
            for (c, w) in *entries {
                acc += w * x[c];
            }
            if self.bordered {
                acc += columns[0] * x_border[0] + columns[1] * x_border[1];
            }
            out_block[i] = acc;
        }
        if self.bordered {
            for t in 0..2 {
                out[m + t] =
                    dot(&self.border_rows[t][..m]) + self.corner[t][0] * x[m] + self.corner[t][1] * x[m + 1];
            }
        }
    }

    /// The step −J⁻¹f into `out`, by the structure: the block part S =
    /// [[D₁, E₁₂], [E₂₁, D₂]] is solved through its Schur complement on
    /// the second block, M = D₂ − E₂₁ D₁⁻¹ E₁₂, a band matrix factored
    /// without pivoting; the rank-one term and the bordering columns are
    /// eliminated through a 3 × 3 system (1 × 1 without the border;
    /// Woodbury). O(N b²) for a band half-width b. The factors stay in the
    /// work space for [`StructuredJacobian::chord_step`]. False when the
    /// band is wider than 16, a pivot vanishes or the step is not finite;
    /// the caller then factors J densely.
    pub(crate) fn step(&mut self, f: &[T], out: &mut [T]) -> bool {
        let mut scratch = std::mem::take(&mut self.scratch);
        let ok = self.factor_in(&mut scratch).is_some() && self.substitute_in(f, out, &mut scratch).is_some();
        self.scratch = scratch;
        ok
    }

    /// The step −J⁻¹f with the factors that the last [`StructuredJacobian::step`]
    /// left (J as it was then): the chord (simplified Newton) step.
    pub(crate) fn chord_step(&mut self, f: &[T], out: &mut [T]) -> bool {
        let mut scratch = std::mem::take(&mut self.scratch);
        let ok = self.substitute_in(f, out, &mut scratch).is_some();
        self.scratch = scratch;
        ok
    }

    /// [`StructuredJacobian::chord_step`] for many right-hand sides at once
    /// (the implicit function theorem's tangent solves), the same numbers
    /// bit for bit: the three columns every right-hand side shares (u and
    /// the two bordering columns) go through S⁻¹ once, the right-hand sides
    /// four at a time (the lanes are independent). Whether each step is
    /// finite; all false when the small system is singular.
    pub(crate) fn chord_steps(&mut self, rhs: &[Vec<T>], out: &mut [Vec<T>]) -> Vec<bool> {
        let mut sc = std::mem::take(&mut self.scratch);
        let m = self.block_dim();
        sc.y.clear();
        sc.y.extend((0..m).map(|i| {
            let border = self.border_columns[i];
            [T::zero(), self.rank_one_left[i], border[0], border[1]]
        }));
        self.solve_blocks_in(&mut sc);
        let shared = sc.y.clone();
        // Each lane's sums are its own (`lane_sums`): the shared columns'
        // (lanes 1-3) once, and each group's right-hand sides' four at once.
        let shared_sums = self.lane_sums(&shared);
        let mut ok = vec![false; rhs.len()];
        for (group, (fs, outs)) in rhs.chunks(4).zip(out.chunks_mut(4)).enumerate() {
            sc.y.clear();
            sc.y.extend((0..m).map(|i| {
                let mut row = [T::zero(); 4];
                for (r, f) in row.iter_mut().zip(fs) {
                    *r = f[i];
                }
                row
            }));
            self.solve_blocks_in(&mut sc);
            let group_sums = self.lane_sums(&sc.y);
            for (k, (f, o)) in fs.iter().zip(outs.iter_mut()).enumerate() {
                let mut sums = shared_sums;
                for (row, group_row) in sums.iter_mut().zip(&group_sums) {
                    row[0] = group_row[k];
                }
                let (order, mut sys) = self.small_system(&sums, f);
                let Some(small) = solve_small(order, &mut sys[..order * (order + 1)]) else {
                    self.scratch = sc;
                    return vec![false; rhs.len()];
                };
                self.assemble_step(&sc.y, k, &shared, &small, o);
                ok[4 * group + k] = o.iter().all(|v| v.is_finite());
            }
        }
        self.scratch = sc;
        ok
    }

    /// The factors of [`StructuredJacobian::step`]: D₁⁻¹ and the LU of the
    /// Schur band M, into the work space.
    fn factor_in(&self, sc: &mut StepScratch<T>) -> Option<()> {
        let (first, second) = (self.first_size, self.second_size);
        // M's band: second-block row j couples to second-block columns
        // through the first-block columns of its entries in E.
        let mut half = 0usize;
        for j in 0..second {
            for (c, w) in self.off_block[first + j] {
                if w == T::zero() {
                    continue;
                }
                for (column, v) in self.off_block[c] {
                    if v != T::zero() {
                        half = half.max((column - first).abs_diff(j));
                    }
                }
            }
        }
        if half > 16 {
            return None;
        }
        let inv_d = &mut sc.inv_d;
        inv_d.clear();
        inv_d.reserve(first);
        for d in &self.diag[..first] {
            if !(d.abs() > T::zero()) {
                return None;
            }
            inv_d.push(T::one() / *d);
        }
        let width = 2 * half + 1;
        let band = &mut sc.band; // band[j][half + col − j]
        band.clear();
        band.resize(second * width, T::zero());
        for j in 0..second {
            band[j * width + half] += self.diag[first + j];
            for (c, w) in self.off_block[first + j] {
                if w == T::zero() {
                    continue;
                }
                // An entry of value zero (an unused slot) may lie outside
                // row j's band; it adds ±0 wherever it lands in `band`.
                for (column, v) in self.off_block[c] {
                    let col = column - first;
                    band[j * width + (half + col) - j] -= w * v * inv_d[c];
                }
            }
        }
        // LU of the band in place (no pivoting); the pivots' inverses kept.
        let scale = band.iter().fold(T::zero(), |a, v| a.max(v.abs()));
        let inv_pivot = &mut sc.inv_pivot;
        inv_pivot.clear();
        inv_pivot.reserve(second);
        for p in 0..second {
            let pivot = band[p * width + half];
            if !(pivot.abs() > T::constant(1e-10) * scale) {
                return None;
            }
            let ip = T::one() / pivot;
            inv_pivot.push(ip);
            // Rows i = p + 1 .. end below the pivot; row p's entries in
            // columns p + 1 .. end (band[p][half + c − p]), eliminated from
            // each row i's entries there (band[i][half + c − i]), in the
            // order of the loops over i and c.
            let end = (p + half + 1).min(second);
            let (above, below) = band.split_at_mut((p + 1) * width);
            let pivot_row = &above[p * width + half + 1..p * width + half + (end - p)];
            for (k, row) in below.chunks_exact_mut(width).take(end - p - 1).enumerate() {
                // Row i = p + 1 + k has its column-p entry at half + p − i.
                let at = half - 1 - k;
                let l = row[at] * ip;
                row[at] = l;
                for (target, &u) in row[at + 1..at + 1 + pivot_row.len()].iter_mut().zip(pivot_row) {
                    *target -= l * u;
                }
            }
        }
        sc.half = half;
        Some(())
    }

    /// The substitutions of [`StructuredJacobian::step`] with the factors in
    /// the work space, for the right-hand side `f`.
    fn substitute_in(&self, f: &[T], out: &mut [T], sc: &mut StepScratch<T>) -> Option<()> {
        let m = self.block_dim();
        // S⁻¹ for all right-hand sides at once: f, u and (bordered) the two
        // bordering columns C, as the four lanes of y (zero border lanes
        // without the border; fixed width so the loops vectorize).
        sc.y.clear();
        sc.y.extend((0..m).map(|i| {
            let border = self.border_columns[i];
            [f[i], self.rank_one_left[i], border[0], border[1]]
        }));
        self.solve_blocks_in(sc);
        let sums = self.lane_sums(&sc.y);
        let (order, mut sys) = self.small_system(&sums, f);
        let small = solve_small(order, &mut sys[..order * (order + 1)])?;
        self.assemble_step(&sc.y, 0, &sc.y, &small, out);
        out.iter().all(|v| v.is_finite()).then_some(())
    }

    /// S⁻¹ applied to the four lanes of the work space's y in place, with
    /// the factors of [`StructuredJacobian::factor_in`].
    fn solve_blocks_in(&self, sc: &mut StepScratch<T>) {
        let (first, second) = (self.first_size, self.second_size);
        let m = first + second;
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
        // Second-block right-hand side of the Schur system: b₂ − E₂₁ D₁⁻¹ b₁.
        for j in first..m {
            for (c, w) in self.off_block[j] {
                axpy(y, j, w * inv_d[c], c);
            }
        }
        // M⁻¹ on the second block: forward substitution with L, then
        // backward with U and the inverse pivots.
        for i in 0..second {
            for p in i.saturating_sub(half)..i {
                axpy(y, first + i, band[i * width + half + p - i], first + p);
            }
        }
        for i in (0..second).rev() {
            for c in i + 1..(i + half + 1).min(second) {
                axpy(y, first + i, band[i * width + half + c - i], first + c);
            }
            scale_row(&mut y[first + i], inv_pivot[i]);
        }
        // The first block: D₁⁻¹ (b₁ − E₁₂ y₂).
        for i in 0..first {
            for (c, w) in self.off_block[i] {
                axpy(y, i, w, c);
            }
            scale_row(&mut y[i], inv_d[i]);
        }
    }

    /// The lane sums Σ_i w_i y_i[lane] for w = v and the two bordering rows
    /// B, in one pass: [v·y, B₀·y, B₁·y].
    fn lane_sums(&self, y: &[[T; 4]]) -> [[T; 4]; 3] {
        let mut sums = [[T::zero(); 4]; 3];
        for (i, yi) in y.iter().enumerate() {
            let weights = [
                self.rank_one_right[i],
                self.border_rows[0][i],
                self.border_rows[1][i],
            ];
            for (acc, weight) in sums.iter_mut().zip(weights) {
                for (a, v) in acc.iter_mut().zip(yi) {
                    *a += weight * *v;
                }
            }
        }
        sums
    }

    /// The small system of [`StructuredJacobian::step`], as its order (3
    /// with the border, else 1) and its augmented matrix, row-major, in
    /// the first order × (order + 1) entries (no allocation). Its
    /// unknowns are s = v·Δx + v_b Δx_b0 (the rank-one term's scale), then
    /// the bordering unknowns Δx_b0, Δx_b1. With a = S⁻¹f (lane 0), b =
    /// S⁻¹u (lane 1) and S⁻¹C_t (lanes 2, 3), the block unknowns are Δx =
    /// −a − b s − Σ_t S⁻¹C_t Δx_bt, and
    ///   (1 + v·b) s + Σ_t (v·S⁻¹C_t − v_bt) Δx_bt = −v·a
    ///   (B_r·b) s + Σ_t (B_r·S⁻¹C_t − Z_rt) Δx_bt = f_r − B_r·a
    /// for the bordering rows r (f_r their entries of f, v_b1 = 0).
    fn small_system(&self, sums: &[[T; 4]; 3], f: &[T]) -> (usize, [T; 12]) {
        let m = self.block_dim();
        let dot = |row: usize, lane: usize| sums[row][lane];
        let order = if self.bordered { 3 } else { 1 };
        let mut sys = [T::zero(); 12];
        sys[0] = T::one() + dot(0, 1);
        sys[order] = -dot(0, 0);
        if self.bordered {
            let right_border = [self.rank_one_right_border, T::zero()];
            for t in 0..2 {
                sys[1 + t] = dot(0, 2 + t) - right_border[t];
            }
            for r in 0..2 {
                let row = (1 + r) * (order + 1);
                sys[row] = dot(1 + r, 1);
                for t in 0..2 {
                    sys[row + 1 + t] = dot(1 + r, 2 + t) - self.corner[r][t];
                }
                sys[row + order] = f[m + r] - dot(1 + r, 0);
            }
        }
        (order, sys)
    }

    /// The step from the lanes and the small system's solution: Δx =
    /// −a − b s − Σ_t S⁻¹C_t Δx_bt over the blocks, then (bordered) the
    /// bordering unknowns; a = S⁻¹f is lane `lane` of `y`, b and S⁻¹C_t
    /// are lanes 1-3 of `shared` (for one right-hand side, `y` itself with
    /// lane 0).
    fn assemble_step(&self, y: &[[T; 4]], lane: usize, shared: &[[T; 4]], small: &[T], out: &mut [T]) {
        let m = self.block_dim();
        for ((dx, yi), ci) in out.iter_mut().zip(y.iter()).zip(shared) {
            *dx = -yi[lane] - ci[1] * small[0];
            if self.bordered {
                *dx -= ci[2] * small[1] + ci[3] * small[2];
            }
        }
        if self.bordered {
            out[m] = small[1];
            out[m + 1] = small[2];
        }
    }

    /// Whether `step` solves J·step = −f to rounding: ‖J·step + f‖ ≤
    /// 1e-9 ‖f‖ (+ a floor at ε/1000).
    pub(crate) fn solves(&mut self, step: &[T], f: &[T]) -> bool {
        let mut residual = std::mem::take(&mut self.scratch.check);
        // Sized only: `apply` writes every entry.
        residual.resize(f.len(), T::zero());
        self.apply(step, &mut residual);
        residual.iter_mut().zip(f.iter()).for_each(|(ri, fi)| *ri += *fi);
        let norm = |vector: &[T]| vector.iter().fold(T::zero(), |a, v| a + *v * *v).sqrt();
        let ok = norm(&residual) <= T::constant(1e-9) * norm(f) + T::epsilon() * T::constant(1e-3);
        self.scratch.check = residual;
        ok
    }
}

/// Row update y_j −= factor · y_c on all four lanes.
fn axpy<T: Real>(y: &mut [[T; 4]], j: usize, factor: T, c: usize) {
    let yc = y[c];
    for (target, source) in y[j].iter_mut().zip(yc) {
        *target -= factor * source;
    }
}

/// Scales the four lanes of a row by `factor`.
fn scale_row<T: Real>(row: &mut [T; 4], factor: T) {
    for v in row.iter_mut() {
        *v *= factor;
    }
}

/// Gaussian elimination with partial pivoting on an augmented system of
/// `order` ≤ 3 rows and `order` + 1 columns, row-major: the solution in
/// the first `order` entries; `None` when singular.
fn solve_small<T: Real>(order: usize, aug: &mut [T]) -> Option<[T; 3]> {
    let width = order + 1;
    for p in 0..order {
        let best = (p..order).max_by(|&i, &j| {
            aug[i * width + p]
                .abs()
                .partial_cmp(&aug[j * width + p].abs())
                .unwrap_or(std::cmp::Ordering::Equal)
        })?;
        if !(aug[best * width + p].abs() > T::zero()) {
            return None;
        }
        for c in 0..width {
            aug.swap(p * width + c, best * width + c);
        }
        for i in p + 1..order {
            let l = aug[i * width + p] / aug[p * width + p];
            for c in p..width {
                let u = aug[p * width + c];
                aug[i * width + c] -= l * u;
            }
        }
    }
    let mut solution = [T::zero(); 3];
    for i in (0..order).rev() {
        let mut v = aug[i * width + order];
        for c in i + 1..order {
            v -= aug[i * width + c] * solution[c];
        }
        solution[i] = v / aug[i * width + i];
    }
    Some(solution)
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
