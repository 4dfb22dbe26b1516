//! Small dense linear algebra for the trim solvers (generic over `Real`, so
//! it runs in f32, f64 and dual numbers alike).

use crate::traits::Real;

/// Inverts the row-major n×n matrix `a` in place by Gauss-Jordan elimination
/// with partial pivoting. Returns false (leaving `a` unspecified) when the
/// matrix is singular to working precision or not finite.
pub fn invert_in_place<T: Real>(n: usize, a: &mut [T]) -> bool {
    debug_assert_eq!(a.len(), n * n);
    let scale = a.iter().fold(T::zero(), |m, v| m.max(v.abs()));
    if !(scale > T::zero()) || !scale.is_finite() {
        return false;
    }
    let mut inv = vec![T::zero(); n * n];
    for i in 0..n {
        inv[i * n + i] = T::one();
    }
    for col in 0..n {
        let pivot_row = (col..n)
            .max_by(|&i, &j| {
                a[i * n + col]
                    .abs()
                    .partial_cmp(&a[j * n + col].abs())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(col);
        let pivot = a[pivot_row * n + col];
        if !(pivot.abs() > T::epsilon() * T::constant(16.0) * scale) {
            return false;
        }
        if pivot_row != col {
            for k in 0..n {
                a.swap(pivot_row * n + k, col * n + k);
                inv.swap(pivot_row * n + k, col * n + k);
            }
        }
        for k in 0..n {
            a[col * n + k] /= pivot;
            inv[col * n + k] /= pivot;
        }
        for row in 0..n {
            if row != col {
                let factor = a[row * n + col];
                for k in 0..n {
                    let (ak, ik) = (a[col * n + k], inv[col * n + k]);
                    a[row * n + k] -= factor * ak;
                    inv[row * n + k] -= factor * ik;
                }
            }
        }
    }
    a.copy_from_slice(&inv);
    a.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverts_by_hand() {
        // [[2, 1], [1, 3]]⁻¹ = [[3, −1], [−1, 2]] / 5.
        let mut a = [2.0_f64, 1.0, 1.0, 3.0];
        assert!(invert_in_place(2, &mut a));
        let expect = [0.6, -0.2, -0.2, 0.4];
        for (x, e) in a.iter().zip(expect) {
            assert!((x - e).abs() < 1e-15);
        }
    }

    #[test]
    fn needs_pivoting() {
        let mut a = [0.0, 1.0, 1.0, 0.0];
        assert!(invert_in_place(2, &mut a));
        assert_eq!(a, [0.0, 1.0, 1.0, 0.0]);
    }

    #[test]
    fn singular_is_refused() {
        let mut a = [1.0, 2.0, 2.0, 4.0];
        assert!(!invert_in_place(2, &mut a));
        let mut z = [0.0; 4];
        assert!(!invert_in_place(2, &mut z));
        let mut nan = [f64::NAN, 0.0, 0.0, 1.0];
        assert!(!invert_in_place(2, &mut nan));
    }
}
