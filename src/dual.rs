//! `Real` for num-dual's first-order dual numbers (feature `derivatives`):
//! the physics runs in dual numbers unchanged, so a derivative of any output
//! with respect to any input comes out of one solve with that input seeded.
//!
//! Control flow (branches, convergence tests) compares real parts, which is
//! what num-dual's `PartialOrd` does.

use crate::traits::Real;
use num_dual::{Dual64, DualNum};

impl Real for Dual64 {
    fn constant(v: f64) -> Self {
        Dual64::from_re(v)
    }
    fn to_f64(self) -> f64 {
        self.re
    }
    fn epsilon() -> Self {
        Dual64::from_re(f64::EPSILON)
    }
    fn sqrt(self) -> Self {
        DualNum::sqrt(&self)
    }
    fn exp(self) -> Self {
        DualNum::exp(&self)
    }
    fn ln(self) -> Self {
        DualNum::ln(&self)
    }
    fn acos(self) -> Self {
        DualNum::acos(&self)
    }
    fn decay_arccos(self) -> (Self, Self) {
        // The value from f64's kernel, as the f64 physics has it.
        let (u, a) = self.re.decay_arccos();
        let da = u / (1.0 - u * u).sqrt();
        (Dual64::new(u, -u * self.eps), Dual64::new(a, da * self.eps))
    }
    fn powf(self, n: Self) -> Self {
        DualNum::powd(&self, n)
    }
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.eps.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{SolverSettings, cases};

    #[test]
    fn isolated_thrust_derivative_matches_central_differences() {
        let rotor = cases::ramasamy::<f64>(40).unwrap().upper;
        let rotor_d = cases::ramasamy::<Dual64>(40).unwrap().upper;
        let theta = 10f64.to_radians();
        let s = SolverSettings::<Dual64>::default();
        let d = rotor_d
            .solve_isolated(Dual64::from_re(theta).derivative(), Dual64::from_re(0.0), &s)
            .unwrap();
        let h = 1e-6;
        let f = |t: f64| {
            rotor
                .solve_isolated(t, 0.0, &SolverSettings::default())
                .unwrap()
                .performance
        };
        let (p, m) = (f(theta + h), f(theta - h));
        let fd_ct = (p.ct - m.ct) / (2.0 * h);
        let fd_cp = (p.cp - m.cp) / (2.0 * h);
        assert!(
            (d.performance.ct.eps - fd_ct).abs() < 1e-6 * fd_ct.abs(),
            "{} vs {fd_ct}",
            d.performance.ct.eps
        );
        assert!(
            (d.performance.cp.eps - fd_cp).abs() < 1e-6 * fd_cp.abs(),
            "{} vs {fd_cp}",
            d.performance.cp.eps
        );
    }

    #[test]
    fn coaxial_derivatives_flow_through_the_coupling_iteration() {
        // d(C_Tu + C_Tl)/dθ_u and d(C_Pu − C_Pl)/dθ_u at fixed collectives,
        // through every coupling sweep and the Landgrebe contraction, against
        // central differences. Both solves are converged to rounding (the
        // coupling tolerances at their f64 floor) so that the difference
        // quotient is not dominated by the stopping noise of the iteration.
        let pair = cases::ramasamy::<f64>(40).unwrap();
        let pair_d = cases::ramasamy::<Dual64>(40).unwrap();
        let th = [14.5f64.to_radians(), 16.5f64.to_radians()];
        let mut s = SolverSettings::<Dual64>::default();
        s.coupling.ct = Dual64::from_re(0.0);
        s.coupling.cp = Dual64::from_re(0.0);
        s.coupling.max_sweeps = 5000;
        let mut s64 = SolverSettings::<f64>::default();
        s64.coupling.ct = 0.0;
        s64.coupling.cp = 0.0;
        s64.coupling.max_sweeps = 5000;
        let zd = Dual64::from_re(0.25);
        let d = pair_d
            .solve_at_collectives(
                [Dual64::from_re(th[0]).derivative(), Dual64::from_re(th[1])],
                zd,
                Dual64::from_re(0.0),
                &s,
            )
            .unwrap();
        let f = |t: f64| {
            let r = pair.solve_at_collectives([t, th[1]], 0.25, 0.0, &s64).unwrap();
            (r.upper.ct + r.lower.ct, r.upper.cp - r.lower.cp)
        };
        let h = 1e-5;
        let (p, m) = (f(th[0] + h), f(th[0] - h));
        let fd = ((p.0 - m.0) / (2.0 * h), (p.1 - m.1) / (2.0 * h));
        let ad = (d.upper.ct.eps + d.lower.ct.eps, d.upper.cp.eps - d.lower.cp.eps);
        assert!((ad.0 - fd.0).abs() < 1e-6 * fd.0.abs(), "{} vs {}", ad.0, fd.0);
        assert!((ad.1 - fd.1).abs() < 1e-6 * fd.1.abs(), "{} vs {}", ad.1, fd.1);
    }
}
