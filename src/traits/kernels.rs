//! The f64 kernel of Prandtl's factor (contract §4): u = e^{−f} for f in
//! [0, 50] as straight-line code without branches or library calls over
//! the `wide` crate's four-lane vectors, so that a batch of lanes runs as
//! vector instructions (on baseline x86-64, two f64 lanes per SSE2
//! register; no `target-cpu` and no FMA is assumed, and there is no unsafe
//! code here); arccos(u) is libm's `acos`, lane by lane. The one-value
//! function runs the same vector code on one lane, so a value is the same
//! bits alone or in a batch.
//!
//! e^{−f}: Cody-Waite reduction −f = k ln 2 + r, |r| ≤ ln 2 / 2 (ln 2 split
//! in a high part, k times which is exact, and a low part), e^r by its Taylor
//! polynomial to degree 13 (truncation below 5e-18 relative; its tail by
//! Estrin's scheme, a short dependency chain), and 2^k
//! built in the exponent bits (k ≥ −73, so no subnormal result).
//!
//! Error bound, tested in this module against the platform's libm over the
//! whole input range (a million exponents over (0, 50] and down to
//! 1e-300): e^{−f} within [`DECAY_ULP_BOUND`] ulp of libm's `exp(−f)`, so
//! arccos(e^{−f}) within that ulp of u carried through arccos's slope,
//! ulp(u)/√(1 − u²), plus one ulp of the result, of libm's
//! `acos(exp(−f))` (exactly libm's where the two decays round alike).
//! Near f = 0 (a station at the tip) one ulp of u is many ulp of arccos,
//! in libm's result as in this one: in F it is below
//! 6e-17/f relative (6e-15 at f = 0.01, the tip station of a 400-station
//! grid at λ = 0.1).
//!
//! fdlibm's arccos in the same vector form (within 1 ulp of libm) was
//! tried and not kept: its two divisions and square root per lane in SSE2
//! made exp and arccos together slower than glibc's (2.0 against 1.6 µs for
//! 112 pairs), while this exp with glibc's acos takes 1.3 µs
//! (docs/PERFORMANCE.md).

use wide::{f64x4, u64x4};

/// Lanes of one batch: the lockstep round of a rotor's stations.
pub const LANES: usize = 16;

/// Largest distance of the kernel's e^{−f} from libm's `exp(−f)`, in ulp of
/// the result, over f in (0, 50] (tested).
pub const DECAY_ULP_BOUND: u64 = 1;

const LOG2_E: f64 = std::f64::consts::LOG2_E;
/// ln 2 in two parts: the high part has 32 significant bits (21 trailing
/// zero bits), so k·LN2_HI is exact for |k| < 2^21.
const LN2_HI: f64 = 6.931_471_803_691_238e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
/// 1.5 · 2^52: adding and subtracting it rounds to the nearest integer.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// 1/n! for n = 2..=13, the Taylor coefficients of e^r beyond 1 + r.
const INV_FACTORIAL: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// e^{−f}, four lanes.
#[inline]
fn decay4(f: f64x4) -> f64x4 {
    let x = -f;
    let rounder = f64x4::splat(ROUNDER);
    let t = x * f64x4::splat(LOG2_E) + rounder;
    let k = t - rounder;
    let k_bits = t.to_bits() - rounder.to_bits();
    let r = (x - k * f64x4::splat(LN2_HI)) - k * f64x4::splat(LN2_LO);
    // The tail p(r) = Σ r^i/(i+2)!, i = 0..=11, by Estrin's scheme: pairs
    // c_2j + c_2j+1 r, combined by r², r⁴ and r⁸, about a third of
    // Horner's chain of twelve dependent steps (the lockstep waits on it).
    let c = |i: usize| f64x4::splat(INV_FACTORIAL[i]);
    let (r2, pair) = (r * r, |i: usize| c(i) + c(i + 1) * r);
    let (r4, q) = (r2 * r2, [pair(0), pair(2), pair(4), pair(6), pair(8), pair(10)]);
    let (s0, s1, s2) = (q[0] + q[1] * r2, q[2] + q[3] * r2, q[4] + q[5] * r2);
    let p = (s0 + s1 * r4) + s2 * (r4 * r4);
    let er = f64x4::splat(1.0) + (r + r2 * p);
    let scale = f64x4::from_bits((k_bits + u64x4::splat(1023)) << 52u64);
    er * scale
}

/// e^{−f} for f in [0, 50] (outside it the result is not specified).
#[inline]
pub fn decay(f: f64) -> f64 {
    decay4(f64x4::splat(f)).to_array()[0]
}

/// [`decay`] over a batch of lanes, four at a time (a group of four
/// without a `needed` lane is skipped), and libm's arccos of the needed
/// lanes; the other lanes' results are 0.
#[inline]
pub fn decay_and_arccos_lanes(f: &[f64; LANES], needed: &[bool; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let (mut u, mut a) = ([0.0; LANES], [0.0; LANES]);
    for h in 0..LANES / 4 {
        if !needed[4 * h..4 * h + 4].contains(&true) {
            continue;
        }
        let fh = f64x4::from_array([f[4 * h], f[4 * h + 1], f[4 * h + 2], f[4 * h + 3]]);
        u[4 * h..4 * h + 4].copy_from_slice(&decay4(fh).to_array());
    }
    for k in 0..LANES {
        if needed[k] {
            a[k] = u[k].acos();
        }
    }
    (u, a)
}

/// The arc cosines of [`decay_and_arccos_lanes`] alone, written into the
/// needed lanes of `out` (the others are left as they are): the same
/// vector decays and libm arc cosines, bit for bit, without forming or
/// returning the decays.
#[inline]
pub fn arccos_of_decay_lanes(f: &[f64; LANES], needed: &[bool; LANES], out: &mut [f64; LANES]) {
    for h in 0..LANES / 4 {
        let group = 4 * h..4 * h + 4;
        if !needed[group.clone()].contains(&true) {
            continue;
        }
        let u = decay4(f64x4::from_array([
            f[4 * h],
            f[4 * h + 1],
            f[4 * h + 2],
            f[4 * h + 3],
        ]))
        .to_array();
        for (k, u) in group.zip(u) {
            if needed[k] {
                out[k] = u.acos();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in ulp between two non-negative finite doubles.
    fn ulp(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// The spacing of doubles at `v` (v ≥ 0).
    fn spacing(v: f64) -> f64 {
        f64::from_bits(v.to_bits() + 1) - v
    }

    /// A million exponents over (0, 50]: evenly spaced, and log-spaced
    /// down to 1e-300 (where e^{−f} rounds to 1 and arccos to 0).
    fn exponents() -> Vec<f64> {
        let n = 500_000;
        let mut v: Vec<f64> = (1..=n).map(|i| 50.0 * i as f64 / n as f64).collect();
        v.extend((0..n).map(|i| 10f64.powf(-300.0 + 301.69 * i as f64 / n as f64)));
        v.extend([
            f64::MIN_POSITIVE,
            1e-17,
            0.5 * f64::EPSILON,
            50.0,
            std::f64::consts::LN_2,
        ]);
        v
    }

    #[test]
    fn decay_within_its_bound_of_libm() {
        let worst = exponents()
            .into_iter()
            .map(|f| ulp(decay(f), (-f).exp()))
            .max()
            .unwrap();
        assert!(worst <= DECAY_ULP_BOUND, "worst {worst} ulp");
    }

    #[test]
    fn arccos_of_decay_within_its_bound_of_libm() {
        // The composite is as close to libm's acos(exp(−f)) as the decay's
        // DECAY_ULP_BOUND ulp of u carried through arccos's slope
        // 1/√(1 − u²), and one ulp of the result, allow (near f = 0 a
        // one-ulp difference in u moves arccos by many of its own ulp, in
        // libm's result as in ours).
        let mut used: f64 = 0.0;
        for f in exponents() {
            let u = (-f).exp();
            let (ours, libm) = (decay(f).acos(), u.acos());
            let carried = DECAY_ULP_BOUND as f64 * spacing(u) / (1.0 - u * u).sqrt();
            // Plus one ulp of the result: libm's acos rounds its values at
            // two neighbouring inputs each its own way.
            let allowed = carried + spacing(libm);
            let error = (ours - libm).abs();
            assert!(error <= allowed, "f = {f}: {ours} vs {libm}");
            used = used.max(error / allowed);
        }
        assert!(used > 0.0, "the bound is exercised");
    }

    #[test]
    fn by_hand() {
        assert_eq!(decay(0.0), 1.0);
        assert!((decay(std::f64::consts::LN_2) - 0.5).abs() <= 0.5 * f64::EPSILON);
        assert!((decay(1.0) - 0.367_879_441_171_442_3).abs() <= 0.5 * f64::EPSILON);
        // e^{−50}, the largest exponent the tip loss passes (no subnormal).
        assert!((decay(50.0) / (-50f64).exp() - 1.0).abs() <= f64::EPSILON);
    }

    #[test]
    fn lanes_equal_the_one_value_kernel_exactly() {
        let listed = [1e-9, 0.3, 0.7, 1.0, 2.5, 7.0, 21.0, 49.9];
        let f: [f64; LANES] = std::array::from_fn(|k| listed[k % 8] * (1.0 - 1e-3 * (k / 8) as f64));
        let (u, a) = decay_and_arccos_lanes(&f, &[true; LANES]);
        for k in 0..LANES {
            assert_eq!(u[k].to_bits(), decay(f[k]).to_bits());
            assert_eq!(a[k].to_bits(), decay(f[k]).acos().to_bits());
        }
        // The arc cosines alone, some lanes not needed (left as they were).
        let needed: [bool; LANES] = std::array::from_fn(|k| k % 3 != 1 && k / 4 != 2);
        let mut out = [-1.0; LANES];
        arccos_of_decay_lanes(&f, &needed, &mut out);
        for k in 0..LANES {
            let expect = if needed[k] { a[k] } else { -1.0 };
            assert_eq!(out[k].to_bits(), expect.to_bits(), "lane {k}");
        }
    }
}
