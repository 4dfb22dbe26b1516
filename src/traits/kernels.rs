//! The f64 kernel of Prandtl's factor (SPEC §4): u = e^{−f} and arccos(u)
//! for f in (0, 50], as straight-line code without branches or library
//! calls over the `wide` crate's four-lane vectors, so that a batch of
//! lanes runs as vector instructions (on baseline x86-64, two f64 lanes per
//! SSE2 register; no `target-cpu` and no FMA is assumed, and there is no
//! unsafe code here). The one-value functions run the same vector code on
//! one lane, so a value is the same bits alone or in a batch.
//!
//! - e^{−f}: Cody-Waite reduction −f = k ln 2 + r, |r| ≤ ln 2 / 2 (ln 2 split
//!   in a high part exact for |k| < 2^{11} and a low part), e^r by its
//!   Taylor polynomial to degree 13 (truncation below 5e-18 relative), and
//!   2^k built in the exponent bits (k ≥ −73, so no subnormal result).
//! - arccos(u), u in [0, 1]: fdlibm's rational approximation of asin
//!   (the one glibc's and FreeBSD's libm derive from): below 1/2,
//!   acos u = π/2 − (u + u R(u²)); above, acos u = 2 asin √((1 − u)/2) with
//!   the square root's rounding carried in a correction term. Both branches
//!   share one evaluation of R, selected per lane.
//!
//! Error bound, tested in this module against the platform's libm over the
//! whole input range (f in (0, 50], a million points, and u over [0, 1]):
//! e^{−f} within [`DECAY_ULP_BOUND`] ulp of libm's `exp(−f)`; arccos(u)
//! within [`ARCCOS_ULP_BOUND`] ulp of libm's `acos(u)`; so arccos(e^{−f})
//! within 1 ulp of libm's `acos(exp(−f))` plus the decay's ulp carried
//! through arccos's slope, ulp(u)/√(1 − u²). That second term is the
//! conditioning of the route through u, which libm's result has too: near
//! f = 0 (a station at the tip) one ulp of u is many ulp of arccos. In F
//! it is below 6e-17/f relative (6e-15 at f = 0.01, the tip station of a
//! 400-station grid at λ = 0.1), and zero wherever both decays round alike.

use wide::{f64x4, u64x4};

/// Lanes of one batch: the lockstep round of a rotor's stations.
pub const LANES: usize = 8;

/// Largest distance of the kernel's e^{−f} from libm's `exp(−f)`, in ulp of
/// the result, over f in (0, 50] (tested).
pub const DECAY_ULP_BOUND: u64 = 1;

/// Largest distance of the kernel's arccos(u) from libm's `acos(u)`, in
/// ulp of the result, over u in [0, 1] (tested).
pub const ARCCOS_ULP_BOUND: u64 = 1;

const LOG2_E: f64 = std::f64::consts::LOG2_E;
/// ln 2 in two parts: the high part has 32 trailing zero bits, so k·LN2_HI
/// is exact for |k| < 2^{20}.
const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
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

// fdlibm e_asin.c / e_acos.c.
const PIO2_HI: f64 = 1.570_796_326_794_896_558_00e+00;
const PIO2_LO: f64 = 6.123_233_995_736_766_035_87e-17;
const PS0: f64 = 1.666_666_666_666_666_574_15e-01;
const PS1: f64 = -3.255_658_186_224_009_154_05e-01;
const PS2: f64 = 2.012_125_321_348_629_258_81e-01;
const PS3: f64 = -4.005_553_450_067_941_140_27e-02;
const PS4: f64 = 7.915_349_942_898_145_321_76e-04;
const PS5: f64 = 3.479_331_075_960_211_675_70e-05;
const QS1: f64 = -2.403_394_911_734_414_218_78e+00;
const QS2: f64 = 2.020_945_760_233_505_694_71e+00;
const QS3: f64 = -6.882_839_716_054_532_930_30e-01;
const QS4: f64 = 7.703_815_055_590_193_527_91e-02;


/// e^{−f}, four lanes.
#[inline]
fn decay4(f: f64x4) -> f64x4 {
    let x = -f;
    let rounder = f64x4::splat(ROUNDER);
    let t = x * f64x4::splat(LOG2_E) + rounder;
    let k = t - rounder;
    let k_bits = t.to_bits() - rounder.to_bits();
    let r = (x - k * f64x4::splat(LN2_HI)) - k * f64x4::splat(LN2_LO);
    let mut p = f64x4::splat(INV_FACTORIAL[11]);
    for c in INV_FACTORIAL[..11].iter().rev() {
        p = p * r + f64x4::splat(*c);
    }
    let er = f64x4::splat(1.0) + (r + r * r * p);
    let scale = f64x4::from_bits((k_bits + u64x4::splat(1023)) << 52u64);
    er * scale
}

/// arccos(u), four lanes.
#[inline]
fn arccos4(u: f64x4) -> f64x4 {
    let half = f64x4::splat(0.5);
    let small = u.simd_lt(half);
    let z = small.select(u * u, (f64x4::splat(1.0) - u) * half);
    let s = |c: f64| f64x4::splat(c);
    let p = z * (s(PS0) + z * (s(PS1) + z * (s(PS2) + z * (s(PS3) + z * (s(PS4) + z * s(PS5))))));
    let q = s(1.0) + z * (s(QS1) + z * (s(QS2) + z * (s(QS3) + z * s(QS4))));
    let ratio = p / q;
    let near_zero = s(PIO2_HI) - (u - (s(PIO2_LO) - u * ratio));
    let root = z.sqrt();
    let df = f64x4::from_bits(root.to_bits() & u64x4::splat(0xffff_ffff_0000_0000));
    let den = root + df;
    let den = den.simd_gt(s(0.0)).select(den, s(1.0));
    let c = (z - df * df) / den;
    let near_one = s(2.0) * (df + (ratio * root + c));
    small.select(near_zero, near_one)
}

/// e^{−f} for f in [0, 50] (outside it the result is not specified).
#[inline]
pub fn decay(f: f64) -> f64 {
    decay4(f64x4::splat(f)).to_array()[0]
}

/// arccos(u) for u in [0, 1] (outside it the result is not specified).
#[inline]
pub fn arccos(u: f64) -> f64 {
    arccos4(f64x4::splat(u)).to_array()[0]
}

/// [`decay`] and [`arccos`] of it over a batch of lanes, four at a time:
/// a group of four without a `needed` lane is skipped (its results 0).
#[inline]
pub fn decay_and_arccos_lanes(f: &[f64; LANES], needed: &[bool; LANES]) -> ([f64; LANES], [f64; LANES]) {
    let (mut u, mut a) = ([0.0; LANES], [0.0; LANES]);
    for h in 0..LANES / 4 {
        if !needed[4 * h..4 * h + 4].contains(&true) {
            continue;
        }
        let fh = f64x4::from_array([f[4 * h], f[4 * h + 1], f[4 * h + 2], f[4 * h + 3]]);
        let uh = decay4(fh);
        u[4 * h..4 * h + 4].copy_from_slice(&uh.to_array());
        a[4 * h..4 * h + 4].copy_from_slice(&arccos4(uh).to_array());
    }
    (u, a)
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
        v.extend([f64::MIN_POSITIVE, 1e-17, 0.5 * f64::EPSILON, 50.0, std::f64::consts::LN_2]);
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
    fn arccos_within_its_bound_of_libm_on_the_unit_interval() {
        // u evenly spaced over [0, 1], and within 4e-7 of 1.
        let n = 400_000;
        let mut worst = 0;
        for i in 0..=n {
            for u in [i as f64 / n as f64, 1.0 - 1e-12 * i as f64] {
                let ours = arccos(u);
                assert!(ours >= 0.0, "u = {u}");
                worst = worst.max(ulp(ours, u.acos()));
            }
        }
        assert!(worst <= ARCCOS_ULP_BOUND, "worst {worst} ulp");
    }

    #[test]
    fn arccos_of_decay_within_its_bound_of_libm() {
        // The composite is as close to libm's acos(exp(−f)) as its two
        // bounds allow: ARCCOS_ULP_BOUND ulp of the result, plus the
        // decay's DECAY_ULP_BOUND ulp of u carried through arccos's slope
        // 1/√(1 − u²) (near f = 0 a one-ulp difference in u moves arccos
        // by many of its own ulp, in libm's result as in ours).
        let mut used: f64 = 0.0;
        for f in exponents() {
            let u = (-f).exp();
            let (ours, libm) = (arccos(decay(f)), u.acos());
            let carried = DECAY_ULP_BOUND as f64 * spacing(u) / (1.0 - u * u).sqrt();
            let allowed = ARCCOS_ULP_BOUND as f64 * spacing(libm) + carried;
            let error = (ours - libm).abs();
            assert!(error <= allowed, "f = {f}: {ours} vs {libm}");
            used = used.max(error / allowed);
        }
        assert!(used > 0.0, "the bound is exercised");
    }

    #[test]
    fn by_hand() {
        assert_eq!(decay(0.0), 1.0);
        assert_eq!(arccos(1.0), 0.0);
        assert!((arccos(0.0) - std::f64::consts::FRAC_PI_2).abs() <= f64::EPSILON);
        assert!((decay(std::f64::consts::LN_2) - 0.5).abs() <= 0.5 * f64::EPSILON);
        assert!((arccos(0.5) - std::f64::consts::FRAC_PI_3).abs() <= 2.0 * f64::EPSILON);
        // e^{−50}, the largest exponent the tip loss passes (no subnormal).
        assert!((decay(50.0) / (-50f64).exp() - 1.0).abs() <= f64::EPSILON);
    }

    #[test]
    fn lanes_equal_the_one_value_kernel_exactly() {
        let f = [1e-9, 0.3, 0.7, 1.0, 2.5, 7.0, 21.0, 49.9];
        let (u, a) = decay_and_arccos_lanes(&f, &[true; LANES]);
        for k in 0..LANES {
            assert_eq!(u[k].to_bits(), decay(f[k]).to_bits());
            assert_eq!(a[k].to_bits(), arccos(decay(f[k])).to_bits());
        }
    }
}
