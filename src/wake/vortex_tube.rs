//! Biot-Savart kernels of axisymmetric vortex wakes: complete elliptic
//! integrals by Carlson's symmetric forms, the axial velocity of a vortex
//! ring and of a semi-infinite right vortex cylinder, each with a finite
//! vortex core.
//!
//! The core is the Rosenhead-Moore regularisation of the Biot-Savart
//! kernel, |d|³ → (|d|² + ε²)^{3/2}: a straight vortex of it has the
//! swirl Γ/(2π) h/(h² + ε²), Vatistas' profile with n = 1 (Scully's core)
//! of core radius ε. It keeps both closed forms (a ring at (r, z) is the
//! singular ring at (r, √(z² + ε²)); the tube's integral over its rings is
//! again K, E and Π) and makes the velocity smooth across a tube's wall,
//! which it smears over about ±ε. ε = 0 is the singular sheet.
//!
//! Coordinates: a field point at radius r ≥ 0 and axial position z; the
//! ring lies in z = 0, the cylinder starts at z = 0 and extends to
//! z → +∞ (its far wake). Velocities are per unit circulation Γ (ring)
//! or per unit sheet strength γ (cylinder), positive along +z.
//! Every function is generic over [`Real`] (f64, [`crate::traits::Tangent`],
//! dual numbers) and branch-free in the derivative parts.

use crate::traits::Real;
use num_traits::Signed;

/// Largest number of duplication steps; each divides the spread of the
/// arguments by about 4, so 60 reach any f64 spread (1e-300 to 1e300).
const MAX_DUPLICATIONS: usize = 60;

/// Largest number of Gauss steps of [`bulirsch_cel`]; each squares the
/// relative spread, so 40 reach any f64 argument.
const MAX_GAUSS_STEPS: usize = 40;

/// √x, with the exact 0 at x = 0 (no infinite slope in dual numbers for a
/// constant 0 argument).
fn root<T: Real>(x: T) -> T {
    if x == T::zero() { T::zero() } else { x.sqrt() }
}

/// Carlson's R_C(x, y), y > 0, by duplication (Carlson 1995, *Numer.
/// Algorithms* 10, eqs. 2.13-2.15; Numerical Recipes §6.11 `rc`); relative
/// error below 1e-16 at the stopping spread 1.2e-3.
pub fn carlson_rc<T: Real>(x: T, y: T) -> T {
    let (mut x, mut y) = (x, y);
    let third = T::constant(1.0 / 3.0);
    let quarter = T::constant(0.25);
    let mut ave = (x + y + y) * third;
    let mut s = (y - ave) / ave;
    for _ in 0..MAX_DUPLICATIONS {
        if Signed::abs(&s) <= T::constant(1.2e-3) {
            break;
        }
        let lambda = T::constant(2.0) * root(x) * root(y) + y;
        x = quarter * (x + lambda);
        y = quarter * (y + lambda);
        ave = (x + y + y) * third;
        s = (y - ave) / ave;
    }
    let c = |v: f64| T::constant(v);
    (T::one() + s * s * (c(0.3) + s * (c(1.0 / 7.0) + s * (c(0.375) + s * c(9.0 / 22.0))))) / ave.sqrt()
}

/// The three arguments of a duplication step and their λ (Carlson 1995,
/// eq. 2.2): λ = √x√y + √y√z + √z√x, each argument → (argument + λ)/4.
fn duplicate<T: Real>(x: &mut T, y: &mut T, z: &mut T) -> (T, [T; 3]) {
    let roots = [root(*x), root(*y), root(*z)];
    let lambda = roots[0] * (roots[1] + roots[2]) + roots[1] * roots[2];
    let quarter = T::constant(0.25);
    *x = quarter * (*x + lambda);
    *y = quarter * (*y + lambda);
    *z = quarter * (*z + lambda);
    (lambda, roots)
}

/// The largest of the relative deviations |A − v|/A.
fn spread<T: Real>(ave: T, values: &[T]) -> T {
    values
        .iter()
        .fold(T::zero(), |m, &v| m.max(Signed::abs(&((ave - v) / ave))))
}

/// Carlson's R_F(x, y, z) (at most one argument zero) by duplication
/// (Carlson 1995, eqs. 2.2-2.4); the fifth-order series at a spread of
/// 2.5e-3 leaves a relative error below 1e-15.
pub fn carlson_rf<T: Real>(x: T, y: T, z: T) -> T {
    let (mut x, mut y, mut z) = (x, y, z);
    let third = T::constant(1.0 / 3.0);
    for _ in 0..MAX_DUPLICATIONS {
        let ave = (x + y + z) * third;
        if spread(ave, &[x, y, z]) <= T::constant(2.5e-3) {
            break;
        }
        duplicate(&mut x, &mut y, &mut z);
    }
    let ave = (x + y + z) * third;
    let (dx, dy, dz) = ((ave - x) / ave, (ave - y) / ave, (ave - z) / ave);
    let e2 = dx * dy - dz * dz;
    let e3 = dx * dy * dz;
    let c = |v: f64| T::constant(v);
    (T::one() + (c(1.0 / 24.0) * e2 - c(0.1) - c(3.0 / 44.0) * e3) * e2 + c(1.0 / 14.0) * e3) / ave.sqrt()
}

/// Carlson's R_D(x, y, z) (x, y not both zero, z > 0) by duplication
/// (Carlson 1995, eqs. 2.28-2.30; Numerical Recipes §6.11 `rd`).
pub fn carlson_rd<T: Real>(x: T, y: T, z: T) -> T {
    let (mut x, mut y, mut z) = (x, y, z);
    let (mut sum, mut fac) = (T::zero(), T::one());
    let fifth = T::constant(0.2);
    let three = T::constant(3.0);
    for _ in 0..MAX_DUPLICATIONS {
        let ave = fifth * (x + y + three * z);
        if spread(ave, &[x, y, z]) <= T::constant(1.5e-3) {
            break;
        }
        let z0 = z;
        let (lambda, roots) = duplicate(&mut x, &mut y, &mut z);
        sum += fac / (roots[2] * (z0 + lambda));
        fac *= T::constant(0.25);
    }
    let ave = fifth * (x + y + three * z);
    let (dx, dy, dz) = ((ave - x) / ave, (ave - y) / ave, (ave - z) / ave);
    let (ea, eb) = (dx * dy, dz * dz);
    let ec = ea - eb;
    let ed = ea - T::constant(6.0) * eb;
    let ee = ed + ec + ec;
    let c = |v: f64| T::constant(v);
    let (c1, c2, c3, c4) = (3.0 / 14.0, 1.0 / 6.0, 9.0 / 22.0, 3.0 / 26.0);
    let (c5, c6) = (0.25 * c3, 1.5 * c4);
    let series = T::one()
        + ed * (-c(c1) + c(c5) * ed - c(c6) * dz * ee)
        + dz * (c(c2) * ee + dz * (-c(c3) * ec + dz * c(c4) * ea));
    three * sum + fac * series / (ave * ave.sqrt())
}

/// Carlson's R_J(x, y, z, p) (at most one of x, y, z zero, p > 0) by
/// duplication (Carlson 1995, eqs. 2.35-2.39; Numerical Recipes §6.11 `rj`).
pub fn carlson_rj<T: Real>(x: T, y: T, z: T, p: T) -> T {
    let (mut x, mut y, mut z, mut p) = (x, y, z, p);
    let (mut sum, mut fac) = (T::zero(), T::one());
    let fifth = T::constant(0.2);
    let two = T::constant(2.0);
    for _ in 0..MAX_DUPLICATIONS {
        let ave = fifth * (x + y + z + two * p);
        if spread(ave, &[x, y, z, p]) <= T::constant(1.5e-3) {
            break;
        }
        let p0 = p;
        let (lambda, [sx, sy, sz]) = duplicate(&mut x, &mut y, &mut z);
        let alpha = p0 * (sx + sy + sz) + sx * sy * sz;
        let beta = p0 * (p0 + lambda) * (p0 + lambda);
        sum += fac * carlson_rc(alpha * alpha, beta);
        fac *= T::constant(0.25);
        p = T::constant(0.25) * (p0 + lambda);
    }
    let ave = fifth * (x + y + z + two * p);
    let (dx, dy, dz, dp) = ((ave - x) / ave, (ave - y) / ave, (ave - z) / ave, (ave - p) / ave);
    let ea = dx * (dy + dz) + dy * dz;
    let eb = dx * dy * dz;
    let ec = dp * dp;
    let ed = ea - T::constant(3.0) * ec;
    let ee = eb + two * dp * (ea - ec);
    let c = |v: f64| T::constant(v);
    let (c1, c2, c3, c4) = (3.0 / 14.0, 1.0 / 3.0, 3.0 / 22.0, 3.0 / 26.0);
    let (c5, c6, c7, c8) = (0.75 * c3, 1.5 * c4, 0.5 * c2, c3 + c3);
    let series = T::one()
        + ed * (-c(c1) + c(c5) * ed - c(c6) * ee)
        + eb * (c(c7) + dp * (-c(c8) + dp * c(c4)))
        + dp * ea * (c(c2) - dp * c(c3))
        - c(c2) * dp * ec;
    T::constant(3.0) * sum + fac * series / (ave * ave.sqrt())
}

/// The complete elliptic integral of the first kind, K(m) = R_F(0, 1 − m, 1)
/// (parameter m = k², m < 1; DLMF 19.25.1).
pub fn elliptic_k<T: Real>(m: T) -> T {
    carlson_rf(T::zero(), T::one() - m, T::one())
}

/// The complete elliptic integral of the second kind,
/// E(m) = R_F(0, 1 − m, 1) − (m/3) R_D(0, 1 − m, 1) (m ≤ 1; DLMF 19.25.1).
pub fn elliptic_e<T: Real>(m: T) -> T {
    let y = T::one() - m;
    if y == T::zero() {
        return T::one();
    }
    carlson_rf(T::zero(), y, T::one()) - m / T::constant(3.0) * carlson_rd(T::zero(), y, T::one())
}

/// The complete elliptic integral of the third kind,
/// Π(n, m) = ∫₀^{π/2} dθ / ((1 − n sin²θ) √(1 − m sin²θ))
/// = R_F(0, 1 − m, 1) + (n/3) R_J(0, 1 − m, 1, 1 − n) (n, m < 1; DLMF 19.25.2).
pub fn elliptic_pi<T: Real>(n: T, m: T) -> T {
    let y = T::one() - m;
    let rf = carlson_rf(T::zero(), y, T::one());
    if n == T::zero() {
        return rf;
    }
    rf + n / T::constant(3.0) * carlson_rj(T::zero(), y, T::one(), T::one() - n)
}

/// Bulirsch's general complete elliptic integral
/// cel(k_c, p, a, b) = ∫₀^{π/2} (a cos²θ + b sin²θ) / ((cos²θ + p sin²θ)
/// √(cos²θ + k_c² sin²θ)) dθ, k_c ≠ 0, p > 0 (Bulirsch 1969, *Numer. Math.*
/// 13, 305-315; Numerical Recipes §6.11 `cel`), by its Gauss (AGM-type)
/// transformation, which converges quadratically: the stop at a relative
/// change of 1e-8 leaves a relative error near 1e-16. K(m) = cel(√(1 − m),
/// 1, 1, 1), Π(n, m) = cel(√(1 − m), 1 − n, 1, 1), and any a K + b Π in one
/// evaluation. Non-finite (not a panic) outside its domain.
pub fn bulirsch_cel<T: Real>(kc: T, p: T, a: T, b: T) -> T {
    let ca = T::constant(1e-8);
    let two = T::constant(2.0);
    let mut qc = Signed::abs(&kc);
    let (mut a, mut b) = (a, b);
    let mut p = p.sqrt();
    b /= p;
    let mut e = qc;
    let mut em = T::one();
    for _ in 0..MAX_GAUSS_STEPS {
        let f = a;
        a += b / p;
        let g = e / p;
        b = two * (b + f * g);
        p += g;
        let g = em;
        em += qc;
        if !(Signed::abs(&(g - qc)) > g * ca) {
            break;
        }
        qc = two * e.sqrt();
        e = qc * em;
    }
    T::PI() * T::constant(0.5) * (b + a * em) / (em * (em + p))
}

/// Axial velocity per unit circulation of a vortex ring of radius R in
/// z = 0 at (r, z), with a core of radius ε (the singular ring at
/// z_e = √(z² + ε²)): u = 1/(2π √((R + r)² + z_e²)) [K(m) + (R² − r² − z_e²)
/// / ((R − r)² + z_e²) E(m)], m = 4rR/((R + r)² + z_e²) (Yoon & Heister
/// 2004, eq. 19). Finite except on a zero-core ring itself.
pub fn ring_axial_velocity<T: Real>(r: T, z: T, ring_radius: T, core: T) -> T {
    let big = ring_radius;
    let ze2 = z * z + core * core;
    let plus = (big + r) * (big + r) + ze2;
    let minus = (big - r) * (big - r) + ze2;
    let m = T::constant(4.0) * r * big / plus;
    let bracket = elliptic_k(m) + (big * big - r * r - ze2) / minus * elliptic_e(m);
    bracket / (T::constant(2.0) * T::PI() * plus.sqrt())
}

/// Axial velocity per unit sheet strength γ of a semi-infinite right vortex
/// cylinder of radius R from z = 0 to +∞ at (r, z), with a core ε:
/// the rings' closed form integrated along z (Branlard & Gaunaa 2015,
/// *Wind Energy* 18, eq. 26, with ε² added to every distance squared),
///
/// u/γ = ½ [½ + c/(2√(P M))] + z/(2π √(P + z²)) [K(m) + c/P Π(n, m)],
///
/// c = R² − r² − ε², P = (R + r)² + ε², M = (R − r)² + ε², n = 4rR/P,
/// m = 4rR/(P + z²). With ε = 0 it is Branlard & Gaunaa's: ½ inside and 0
/// outside at z = 0, ¼ on the wall there, 1 inside far downstream.
/// Finite everywhere for ε > 0; with ε = 0, finite except on the wall at
/// z = 0 taken as ¼ (the mean of its sides).
pub fn tube_axial_velocity<T: Real>(r: T, z: T, tube_radius: T, core: T) -> T {
    let big = tube_radius;
    let eps2 = core * core;
    let half = T::constant(0.5);
    let c = big * big - r * r - eps2;
    let plus = (big + r) * (big + r) + eps2;
    let minus = (big - r) * (big - r) + eps2;
    // c/√(P M): the smoothed step across the wall (±1 away from it).
    let step = if c == T::zero() {
        T::zero()
    } else {
        c / (plus * minus).sqrt()
    };
    let near = half * (half + half * step);
    if z == T::zero() {
        return near;
    }
    let far = plus + z * z;
    // K(m) + (c/P) Π(n, m) in one Bulirsch integral, with 1 − m = (M + z²)/
    // (P + z²) and 1 − n = M/P (P − 4rR = M), P + c = 2R(R + r) and
    // M + c = 2R(R − r): (2R/P) cel(√(1 − m), M/P, R + r, R − r). On the
    // wall of a zero-core sheet (M = 0, where c = 0) it is K(m) alone.
    let kc = ((minus + z * z) / far).sqrt();
    let bracket = if minus == T::zero() {
        bulirsch_cel(kc, T::one(), T::one(), T::one())
    } else {
        T::constant(2.0) * big / plus * bulirsch_cel(kc, minus / plus, big + r, big - r)
    };
    near + z / (T::constant(2.0) * T::PI() * far.sqrt()) * bracket
}

#[cfg(test)]
#[path = "vortex_tube_tests.rs"]
mod tests;
