//! One blade station: the momentum equation λ = D + P √(E + T(λ)/F) with the
//! blade-element loading T(λ) and the tip-loss factor F(λ) (contract §3-6).

use crate::inflow::element::element_scales;
use crate::models::StationSetup;
use crate::traits::{Polar, Real, StationCoefficients, TipLoss};

/// How tightly a station's λ-F fixed point is solved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationTolerance<T> {
    /// Converged when |Δλ| between fixed-point iterations is below this.
    pub inflow: T,
    /// Cap on fixed-point iterations. Zero means one pass with F taken at
    /// the starting inflow (for outer iterations that converge λ and F
    /// together).
    pub max_iterations: usize,
}

impl<T: Real> Default for StationTolerance<T> {
    fn default() -> Self {
        Self {
            inflow: (T::epsilon() * T::constant(64.0)).max(T::constant(1e-14)),
            max_iterations: 100,
        }
    }
}

/// A station's solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationSolution<T> {
    /// Total inflow λ.
    pub inflow: T,
    /// Tip-loss factor F at that inflow.
    pub tip_loss: T,
    /// False when the momentum equation had no admissible root and the
    /// station took λ = D (contract §6).
    pub has_root: bool,
    /// False when the λ-F fixed point hit its iteration cap.
    pub converged: bool,
}

/// Inflow angle φ = λ / r (contract §3).
pub fn inflow_angle<T: Real>(inflow: T, r: T) -> T {
    inflow / r
}

/// Angle of attack α = θ − φ (contract §3).
pub fn angle_of_attack<T: Real>(pitch: T, inflow: T, r: T) -> T {
    pitch - inflow_angle(inflow, r)
}

/// Blade-element loading T = dC_T/(r dr) = ½ σ c_l(α) r (contract §3, §6);
/// at speed s, ½ σ c_l(α) s² r with α = θ − λ/(s r) (the element at s r,
/// its annulus at r).
pub fn blade_element_loading<T: Real, P: Polar<T>>(polar: &P, s: &StationSetup<T>, inflow: T) -> T {
    let rho = s.element_radius();
    let lift = element_scales(s.solidity, rho, T::zero()).lift * s.speed;
    lift * polar.cl(angle_of_attack(s.pitch, inflow, rho))
}

/// Residual of the momentum equation in x = λ − D ≥ 0:
/// h(x) = x² − P² (E + T(D + x)/F). A root of h with x ≥ 0 solves the station.
pub fn momentum_residual<T: Real, P: Polar<T>>(
    polar: &P,
    s: &StationSetup<T>,
    c: &StationCoefficients<T>,
    tip_loss: T,
    x: T,
) -> T {
    let p2 = c.prefactor * c.prefactor;
    x * x - p2 * (c.radicand + blade_element_loading(polar, s, c.offset + x) / tip_loss)
}

/// Closed-form root for a linear lift curve (contract §6): with
/// T(λ) = k (θ_e r − λ), k = ½ σ a, θ_e = θ − α_0, the equation
/// x² + (P² k/F) x − P² (E + k (θ_e r − D)/F) = 0, multiplied through by F
/// so that no division by F is formed: F x² + b x − C = 0, b = P² k,
/// C = P² (F E + k (θ_e r − D)). Returns (λ, has_root); without an
/// admissible root (C < 0), λ = D.
pub fn solve_linear_lift<T: Real>(
    s: &StationSetup<T>,
    c: &StationCoefficients<T>,
    slope: T,
    zero_lift_angle: T,
    tip_loss: T,
) -> (T, bool) {
    LinearRoot::new(s, c, slope, zero_lift_angle).at(tip_loss)
}

/// [`solve_linear_lift`]'s terms that do not depend on F, formed once a
/// station (contract §6): D, E, P², b = P² k, b² and k (θ_e r − D), so that
/// a station iteration forms only the F-dependent rest at each step, with
/// the same operations in the same order (the same bits).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LinearRoot<T> {
    offset: T,
    radicand: T,
    p2: T,
    b: T,
    b2: T,
    loading: T,
}

impl<T: Real> LinearRoot<T> {
    /// The station's constant terms: k = ½ σ a, b = P² k, k (θ_e r − D);
    /// at speed s, T(λ) = k s (θ_e s r − λ), so k s and s r stand for k
    /// and r.
    pub(crate) fn new(s: &StationSetup<T>, c: &StationCoefficients<T>, slope: T, zero_lift_angle: T) -> Self {
        let p2 = c.prefactor * c.prefactor;
        let k = T::constant(0.5) * s.solidity * slope * s.speed;
        let b = p2 * k;
        Self {
            offset: c.offset,
            radicand: c.radicand,
            p2,
            b,
            b2: b * b,
            loading: k * ((s.pitch - zero_lift_angle) * s.element_radius() - c.offset),
        }
    }

    /// A placeholder with every term zero (a lane that never runs).
    pub(crate) fn idle() -> Self {
        let zero = T::zero();
        Self {
            offset: zero,
            radicand: zero,
            p2: zero,
            b: zero,
            b2: zero,
            loading: zero,
        }
    }

    /// The root of F x² + b x − C = 0, C = P² (F E + k (θ_e r − D)), at
    /// tip-loss factor `tip_loss` (contract §6): (λ, has_root), λ = D
    /// without an admissible root (C < 0).
    #[inline]
    pub(crate) fn at(&self, tip_loss: T) -> (T, bool) {
        let cc = self.p2 * (tip_loss * self.radicand + self.loading);
        if cc < T::zero() {
            return (self.offset, false);
        }
        // x = (−b + √(b² + 4 F C))/(2F), written without cancellation.
        let two_c = cc + cc;
        let den = self.b + (self.b2 + T::constant(2.0) * tip_loss * two_c).sqrt();
        let x = if den > T::zero() { two_c / den } else { T::zero() };
        (self.offset + x, true)
    }
}

/// The same station equation for any polar, by safeguarded bisection on
/// h(x), x ≥ 0: bracket by doubling, then halve until the bracket is at
/// rounding level. Always terminates. Returns (λ, has_root).
pub fn solve_bracketed<T: Real, P: Polar<T>>(
    polar: &P,
    s: &StationSetup<T>,
    c: &StationCoefficients<T>,
    tip_loss: T,
) -> (T, bool) {
    let h = |x: T| momentum_residual(polar, s, c, tip_loss, x);
    let h0 = h(T::zero());
    if !(h0 <= T::zero()) {
        return (c.offset, false);
    }
    if h0 == T::zero() {
        return (c.offset, true);
    }
    // Start from the root with the loading frozen at x = 0.
    let mut hi = (-h0).sqrt().max(T::constant(1e-6));
    let mut lo = T::zero();
    let mut expansions = 0;
    while !(h(hi) > T::zero()) {
        lo = hi;
        hi *= T::constant(2.0);
        expansions += 1;
        if expansions > 200 || !hi.is_finite() {
            return (c.offset, false);
        }
    }
    for _ in 0..200 {
        let mid = T::constant(0.5) * (lo + hi);
        if !(mid > lo && mid < hi) {
            break;
        }
        if h(mid) > T::zero() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (c.offset + T::constant(0.5) * (lo + hi), true)
}

/// A station's momentum root as a function of F alone (contract §5-6):
/// the closed form with its constant terms formed once for a linear lift
/// curve, bracketed otherwise.
#[derive(Debug)]
pub(crate) enum StationRoot<'a, T, P> {
    /// Closed form ([`solve_linear_lift`]).
    Linear(LinearRoot<T>),
    /// Safeguarded bisection ([`solve_bracketed`]).
    Bracketed {
        polar: &'a P,
        setup: StationSetup<T>,
        coefficients: StationCoefficients<T>,
    },
}

impl<T: Copy, P> Clone for StationRoot<'_, T, P> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T: Copy, P> Copy for StationRoot<'_, T, P> {}

impl<'a, T: Real, P: Polar<T>> StationRoot<'a, T, P> {
    /// The root of station `s` with coefficients `c` and polar `polar`.
    pub(crate) fn new(polar: &'a P, s: &StationSetup<T>, c: &StationCoefficients<T>) -> Self {
        match polar.linear_lift() {
            Some(l) => Self::Linear(LinearRoot::new(s, c, l.slope, l.zero_lift_angle)),
            None => Self::Bracketed {
                polar,
                setup: *s,
                coefficients: *c,
            },
        }
    }

    /// (λ, has_root) at tip-loss factor `f`.
    #[inline]
    pub(crate) fn at(&self, f: T) -> (T, bool) {
        match self {
            Self::Linear(root) => root.at(f),
            Self::Bracketed {
                polar,
                setup,
                coefficients,
            } => solve_bracketed(*polar, setup, coefficients, f),
        }
    }
}

/// The secant step of the λ-F iteration on g(λ) = G(λ) − λ (contract §4),
/// G(x) = `gx` the root at F(x): `None` once converged (|g| ≤ tol (1 +
/// |G|)), else the next iterate and g(x); a step the secant cannot take
/// (flat or non-finite) is a plain fixed-point step, x ← G(x).
#[inline]
pub(crate) fn secant_step<T: Real>(x: T, x_prev: T, g_prev: T, gx: T, tol: T) -> Option<(T, T)> {
    let g = gx - x;
    if g.abs() <= tol * (T::one() + gx.abs()) {
        return None;
    }
    let slope = g - g_prev;
    let secant = x - g * (x - x_prev) / slope;
    let next = if slope != T::zero() && secant.is_finite() {
        secant
    } else {
        gx
    };
    Some((next, g))
}

/// A station's momentum residual (the station equation of eqs. 17-19 and
/// contract §5 as a residual) R = λ − D − P √(max(0, S)), S = E + T/F, and the
/// pieces of its derivative. Zero exactly where [`solve_station`] stops: a
/// station without an admissible root has λ = D and S < 0 (contract §6).
#[derive(Clone, Copy)]
pub(crate) struct StationResidual<T> {
    pub(crate) value: T,
    /// √S where S > 0, else 0.
    pub(crate) root: T,
    /// ∂R/∂S = −P/(2√S) where S > 0, else 0.
    pub(crate) dr_ds: T,
    pub(crate) radicand: T,
}

/// The station's residual with its own loading over tip loss,
/// T/F = q/(r F), formed with one division.
pub(crate) fn station_residual<T: Real>(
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
    pub(crate) fn along(&self, d: &StationCoefficients<T>) -> T {
        -d.offset - self.root * d.prefactor + self.dr_ds * d.radicand
    }
}

/// Solves one station for fixed coefficients: the momentum equation for a
/// given F, iterated with F(λ) to a fixed point (contract §4) by the secant
/// iteration on g(λ) = G(λ) − λ, G(λ) the root at F(λ) (`secant_step`; a
/// step the secant cannot take is a plain fixed-point step, so the
/// iteration never leaves the fixed-point map). `start` is the inflow used
/// to evaluate the first F (a warm start; λ_c or 0 when cold). For a
/// constant F or with no iterations asked the first pass is the solution
/// (then F lags one pass behind λ, for outer iterations that converge λ and
/// F together); at the iteration cap F is taken at the inflow returned,
/// unconverged. A rotor's station pass runs the same steps for a group of
/// stations in lockstep (`inflow::rotor`), tested equal to this one.
pub fn solve_station<T: Real, P: Polar<T>, L: TipLoss<T>>(
    polar: &P,
    tip: &L,
    s: &StationSetup<T>,
    c: &StationCoefficients<T>,
    start: T,
    tol: &StationTolerance<T>,
) -> StationSolution<T> {
    let root = StationRoot::new(polar, s, c);
    let tip_loss_at = |inflow: T| tip.factor(&s.tip_loss_input(inflow));
    let mut tip_loss = tip_loss_at(start);
    let (mut inflow, mut has_root) = root.at(tip_loss);
    let mut converged = tip.is_constant() || tol.max_iterations == 0;
    let (mut x_prev, mut g_prev, mut x) = (start, inflow - start, inflow);
    let mut steps = 0;
    while !converged {
        if steps == tol.max_iterations {
            tip_loss = tip_loss_at(inflow);
            break;
        }
        steps += 1;
        tip_loss = tip_loss_at(x);
        (inflow, has_root) = root.at(tip_loss);
        match secant_step(x, x_prev, g_prev, inflow, tol.inflow) {
            None => converged = true,
            Some((next, g)) => (x_prev, g_prev, x) = (x, g, next),
        }
    }
    StationSolution {
        inflow,
        tip_loss,
        has_root,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inflow::isolated_coefficients;
    use crate::models::{LinearPolar, PrandtlTipLoss};
    use crate::traits::TipLossInput;

    fn setup(pitch: f64, r: f64) -> StationSetup<f64> {
        StationSetup {
            r,
            solidity: 0.084,
            pitch,
            blades: 3.0,
            root_radius: 0.191,
            tip_radius: 1.0,
            speed: 1.0,
        }
    }

    #[test]
    fn isolated_closed_form_matches_spec_section_5() {
        let s = setup(0.15, 0.6);
        let (sa, f, climb) = (0.084 * 5.73, 0.9, 0.02);
        let c = isolated_coefficients(climb);
        let (l, ok) = solve_linear_lift(&s, &c, 5.73, 0.0, f);
        let g = sa / (16.0 * f) - climb / 2.0;
        let expect = (g * g + sa * 0.15 * 0.6 / (8.0 * f)).sqrt() - g;
        assert!(ok);
        assert!((l - expect).abs() < 1e-15, "{l} vs {expect}");
    }

    #[test]
    fn closed_form_agrees_with_bisection() {
        // Isolated and coaxial-like coefficients, hover and climb, positive
        // and negative offsets, several tip-loss factors.
        let polar = LinearPolar {
            lift_slope: 5.73,
            drag: [0.01, 0.0, 0.0],
        };
        let coeffs = [
            isolated_coefficients(0.0),
            isolated_coefficients(0.04),
            StationCoefficients {
                prefactor: 0.6084,
                offset: -0.01,
                radicand: 0.002,
            },
            StationCoefficients {
                prefactor: 1.0,
                offset: 0.03,
                radicand: 0.0,
            },
            StationCoefficients {
                prefactor: 0.8,
                offset: 0.05,
                radicand: 0.004,
            },
        ];
        for c in &coeffs {
            for &(pitch, r) in &[(0.2, 0.3), (0.1, 0.7), (0.05, 0.95), (0.3, 0.5)] {
                for &f in &[1.0, 0.7, 0.2] {
                    let s = setup(pitch, r);
                    let (a, oka) = solve_linear_lift(&s, c, 5.73, 0.0, f);
                    let (b, okb) = solve_bracketed(&polar, &s, c, f);
                    assert_eq!(oka, okb);
                    assert!(
                        (a - b).abs() < 1e-13,
                        "{a} vs {b} for {c:?} θ={pitch} r={r} F={f}"
                    );
                    if oka {
                        // And it really solves λ = D + P √(E + T/F).
                        let t = blade_element_loading(&polar, &s, a);
                        let rhs = c.offset + c.prefactor * (c.radicand + t / f).sqrt();
                        assert!((a - rhs).abs() < 1e-14);
                    }
                }
            }
        }
    }

    #[test]
    fn no_root_takes_the_offset() {
        // Negative pitch: the loading under the root would be negative.
        let s = setup(-0.3, 0.5);
        let c = StationCoefficients {
            prefactor: 0.6,
            offset: 0.01,
            radicand: 0.0,
        };
        let (l, ok) = solve_linear_lift(&s, &c, 5.73, 0.0, 1.0);
        assert!(!ok);
        assert_eq!(l, 0.01);
        let polar = LinearPolar {
            lift_slope: 5.73,
            drag: [0.01, 0.0, 0.0],
        };
        let (l2, ok2) = solve_bracketed(&polar, &s, &c, 1.0);
        assert!(!ok2);
        assert_eq!(l2, 0.01);
    }

    #[test]
    fn tip_loss_fixed_point_is_self_consistent() {
        let polar = LinearPolar {
            lift_slope: 5.73,
            drag: [0.01, 0.0, 0.0],
        };
        let s = setup(0.2, 0.97);
        let c = isolated_coefficients(0.0);
        let sol = solve_station(&polar, &PrandtlTipLoss, &s, &c, 0.0, &StationTolerance::default());
        assert!(sol.converged && sol.has_root);
        let f = PrandtlTipLoss.factor(&TipLossInput {
            r: 0.97,
            inflow: sol.inflow,
            blades: 3.0,
            root_radius: 0.191,
            tip_radius: 1.0,
        });
        assert!((f - sol.tip_loss).abs() < 1e-12);
        let (again, _) = solve_linear_lift(&s, &c, 5.73, 0.0, f);
        assert!((again - sol.inflow).abs() < 1e-12);
        assert!(f < 0.9);
    }
}
