//! A case's models in dual numbers, every parameter seeded in its own lane:
//! the pair whose monolithic residual, evaluated at the trimmed unknowns,
//! gives ∂R/∂p in its dual parts.
//!
//! Models with numeric constants that are parameters (the linear polar,
//! the paper's coupling, the wake models) are rebuilt in dual numbers; the
//! wake and coupling models are the case's own choices, generic over
//! `Real`, in lanes. Any other polar (a tabulated one) is *lifted*:
//! evaluated in f64 at the real parts, its dual part the chain rule through
//! its own exact partial derivatives (the cubic Hermite slopes), so that
//! every polar the monolithic Newton solve can run is differentiated
//! without a change here. The slopes a lifted polar returns carry no dual
//! part: they enter only the Jacobian, which the sensitivities form in f64.

use super::lanes::{D, Lanes, WIDTH};
use super::parameters::{Geometry, Parameter, Which, taper_of};
use crate::case::{CaseCoaxial, CouplingChoice, PolarChoice, TipLossChoice, WakeChoice};
use crate::error::InputError;
use crate::inflow::PaperCoupling;
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, NoTipLoss, PrandtlTipLoss, PrandtlTipRootLoss, RotorGeometry,
    RotorModel, RotorSpec, Twist,
};
use crate::traits::{LinearLift, Polar, TipLoss, TipLossInput};
use crate::wake::{ConstantContraction, Landgrebe};

/// `v` seeded in lane `lane` (derivative 1 there), a constant for `None`.
pub(super) fn seed<const N: usize>(v: f64, lane: Option<usize>) -> Lanes<N> {
    Lanes::seeded(v, lane)
}

/// f(x) with derivative f′(x) at a dual argument (the chain rule).
fn chain<const N: usize>(value: f64, slope: f64, x: Lanes<N>) -> Lanes<N> {
    x.chain(value, slope)
}

/// The lane of each parameter of a pass (`None`: not seeded).
pub(super) type LaneOf<'a> = &'a dyn Fn(Parameter) -> Option<usize>;

/// A polar in dual numbers of `N` lanes (one a section, built once a pass:
/// the size of the lanes is no concern).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub(super) enum DualPolar<const N: usize = WIDTH> {
    /// A linear polar, its coefficients possibly seeded.
    Linear(LinearPolar<Lanes<N>>),
    /// Any other polar, lifted through its slopes.
    Lifted(PolarChoice),
}

impl<const N: usize> Polar<Lanes<N>> for DualPolar<N> {
    fn cl(&self, alpha: Lanes<N>) -> Lanes<N> {
        match self {
            Self::Linear(p) => p.cl(alpha),
            Self::Lifted(p) => chain(p.cl(alpha.re), p.cl_slope(alpha.re), alpha),
        }
    }
    fn cd(&self, alpha: Lanes<N>) -> Lanes<N> {
        match self {
            Self::Linear(p) => p.cd(alpha),
            Self::Lifted(p) => chain(p.cd(alpha.re), p.cd_slope(alpha.re), alpha),
        }
    }
    fn linear_lift(&self) -> Option<LinearLift<Lanes<N>>> {
        match self {
            Self::Linear(p) => p.linear_lift(),
            Self::Lifted(_) => None,
        }
    }
    fn cl_slope(&self, alpha: Lanes<N>) -> Lanes<N> {
        match self {
            Self::Linear(p) => p.cl_slope(alpha),
            Self::Lifted(p) => Lanes::from_re(p.cl_slope(alpha.re)),
        }
    }
    fn cd_slope(&self, alpha: Lanes<N>) -> Lanes<N> {
        match self {
            Self::Linear(p) => p.cd_slope(alpha),
            Self::Lifted(p) => Lanes::from_re(p.cd_slope(alpha.re)),
        }
    }
}

/// The tip-loss model in dual numbers (the built-in models are generic).
#[derive(Debug, Clone, Copy)]
pub(super) struct DualTipLoss(pub(super) TipLossChoice);

impl<const N: usize> TipLoss<Lanes<N>> for DualTipLoss {
    fn factor(&self, input: &TipLossInput<Lanes<N>>) -> Lanes<N> {
        match self.0 {
            TipLossChoice::Prandtl => PrandtlTipLoss.factor(input),
            TipLossChoice::PrandtlTipRoot => PrandtlTipRootLoss.factor(input),
            TipLossChoice::None => TipLoss::<Lanes<N>>::factor(&NoTipLoss, input),
        }
    }
    fn is_constant(&self) -> bool {
        matches!(self.0, TipLossChoice::None)
    }
    fn inflow_slope(&self, input: &TipLossInput<Lanes<N>>) -> Lanes<N> {
        match self.0 {
            TipLossChoice::Prandtl => PrandtlTipLoss.inflow_slope(input),
            TipLossChoice::PrandtlTipRoot => PrandtlTipRootLoss.inflow_slope(input),
            TipLossChoice::None => Lanes::from_re(0.0),
        }
    }
    fn factor_and_slope(&self, input: &TipLossInput<Lanes<N>>) -> (Lanes<N>, Lanes<N>) {
        match self.0 {
            TipLossChoice::Prandtl => PrandtlTipLoss.factor_and_slope(input),
            TipLossChoice::PrandtlTipRoot => PrandtlTipRootLoss.factor_and_slope(input),
            TipLossChoice::None => (Lanes::from_re(1.0), Lanes::from_re(0.0)),
        }
    }
}

/// The wake model in dual numbers, its constant possibly seeded: the
/// case's own choice, in lanes.
pub(super) type DualWake = WakeChoice<D>;

/// The coupling model in dual numbers, the paper's constants possibly
/// seeded: the case's own choice, in lanes (every coupling a case can
/// select is generic over `Real`, so none needs lifting).
pub(super) type DualCoupling = CouplingChoice<D>;

/// One rotor in dual numbers of `N` lanes.
pub(super) type DualRotorOf<const N: usize> = RotorModel<Lanes<N>, DualPolar<N>, DualTipLoss>;

/// The pair in dual numbers.
pub(super) type DualPair = CoaxialRotor<D, DualPolar, DualTipLoss, DualWake, DualCoupling>;

/// A chord distribution scaled by `scale` and, with `taper`, made linear
/// with tip/root ratio `taper` at the same mean chord (root + tip)/2.
fn dual_chord<const N: usize>(
    c: &Chord<f64>,
    scale: Lanes<N>,
    taper: Option<Lanes<N>>,
) -> Result<Chord<Lanes<N>>, InputError> {
    let d = Lanes::<N>::from_re;
    let linear = |mean: Lanes<N>, t: Lanes<N>| {
        let root = mean * 2.0 / (t + 1.0);
        Chord::Linear {
            root: root * scale,
            tip: root * t * scale,
        }
    };
    Ok(match (c, taper) {
        (Chord::Constant(c), None) => Chord::Constant(d(*c) * scale),
        (Chord::Constant(c), Some(t)) => linear(d(*c), t),
        (Chord::Linear { root, tip }, None) => Chord::Linear {
            root: d(*root) * scale,
            tip: d(*tip) * scale,
        },
        (Chord::Linear { root, tip }, Some(t)) => linear(d(0.5 * (root + tip)), t),
        (Chord::Table { r, chord }, None) => Chord::Table {
            r: r.iter().copied().map(d).collect(),
            chord: chord.iter().map(|c| d(*c) * scale).collect(),
        },
        (Chord::Table { .. }, Some(_)) => {
            return Err(InputError::new(
                "taper",
                "a taper ratio needs a constant or linear chord",
            ));
        }
    })
}

/// One rotor in dual numbers, each of this rotor's parameters (and the
/// shared polar coefficients) seeded in its lane.
fn dual_rotor<const N: usize>(
    rotor: &RotorModel<f64, PolarChoice, TipLossChoice>,
    which: Which,
    lane: LaneOf,
) -> Result<RotorModel<Lanes<N>, DualPolar<N>, DualTipLoss>, InputError> {
    let own = |g: Geometry| lane(Parameter::Rotor(which, g));
    let s: &RotorSpec<f64> = rotor.geometry().spec();
    let taper_lane = own(Geometry::Taper);
    let taper = taper_lane.and_then(|k| taper_of(&s.chord).map(|t| seed(t, Some(k))));
    if taper_lane.is_some() && taper.is_none() {
        return Err(InputError::new(
            format!("{}.taper", which.name()),
            "a taper ratio needs a constant or linear chord",
        ));
    }
    let chord = dual_chord(&s.chord, seed(1.0, own(Geometry::ChordScale)), taper)?;
    let twist = match &s.twist {
        Twist::Linear(t) => Twist::Linear(seed(*t, own(Geometry::TwistDeg))),
        Twist::Ideal => Twist::Ideal,
        Twist::Table { r, deg } => Twist::Table {
            r: r.iter().copied().map(Lanes::from_re).collect(),
            deg: deg.iter().copied().map(Lanes::from_re).collect(),
        },
    };
    let spec = RotorSpec {
        blades: s.blades,
        root_cutout: seed(s.root_cutout, own(Geometry::RootCutout)),
        tip_radius: seed(s.tip_radius, own(Geometry::TipRadius)),
        chord,
        twist,
        stations: s.stations,
    };
    let on = lane;
    let polar = |pc: &PolarChoice| match pc {
        PolarChoice::Linear(l) => DualPolar::Linear(LinearPolar {
            lift_slope: seed(l.lift_slope, on(Parameter::LiftSlope)),
            drag: [
                seed(l.drag[0], on(Parameter::Cd0)),
                seed(l.drag[1], on(Parameter::Cd1)),
                seed(l.drag[2], on(Parameter::Cd2)),
            ],
        }),
        other => DualPolar::Lifted(other.clone()),
    };
    let (geometry, grid) = RotorGeometry::new_with_grid(spec)?;
    let solidity = thrust_weighted_solidity(rotor, &geometry);
    rotor.mapped_with(geometry, grid, solidity, polar, DualTipLoss(rotor.tip_loss))
}

/// The upper rotor in dual numbers of `N` lanes, each parameter that
/// moves it in its lane (`lane`): the reference rotors' rotor.
pub(super) fn reference_upper<const N: usize>(
    pair: &CaseCoaxial,
    lane: LaneOf,
) -> Result<DualRotorOf<N>, InputError> {
    dual_rotor(&pair.upper, Which::Upper, lane)
}

/// The upper rotor with twice its blades (the 2N_b reference of κ_sep, eq.
/// 27) in dual numbers: `upper` (a dual upper rotor, each parameter in its
/// lane) with twice the blades, its grid and polars kept (only σ and the
/// blade count change).
pub(super) fn doubled_upper<const N: usize>(upper: &DualRotorOf<N>) -> Result<DualRotorOf<N>, InputError> {
    upper.with_blades(2 * upper.geometry().blades())
}

/// The thrust-weighted solidity 3 ∫₀^{r_tip} σ r² dr of `geometry` in dual
/// numbers: its value the f64 rotor's (the same geometry), its lanes by
/// Simpson's rule on two intervals where the chord is constant or linear
/// (σ r² a cubic, which Simpson integrates exactly, as the rotor's
/// 1000-point rule does), by that 1000-point rule for a chord table.
fn thrust_weighted_solidity<const N: usize>(
    rotor: &RotorModel<f64, PolarChoice, TipLossChoice>,
    geometry: &RotorGeometry<Lanes<N>>,
) -> Lanes<N> {
    let mut s = match geometry.spec().chord {
        Chord::Table { .. } => geometry.thrust_weighted_solidity(),
        Chord::Constant(_) | Chord::Linear { .. } => {
            let tip = geometry.spec().tip_radius;
            let f = |r: Lanes<N>| geometry.local_solidity(r) * r * r;
            // 3 · (h/3)(f(0) + 4 f(h) + f(2h)), h = r_tip/2.
            let h = tip * 0.5;
            (f(Lanes::from_re(0.0)) + f(h) * 4.0 + f(tip)) * h
        }
    };
    s.re = rotor.solidity();
    s
}

/// The case's pair in dual numbers, each parameter seeded in its lane.
pub(super) fn dual_pair(pair: &CaseCoaxial, lane: LaneOf) -> Result<DualPair, InputError> {
    CoaxialRotor::new(
        dual_rotor(&pair.upper, Which::Upper, lane)?,
        dual_rotor(&pair.lower, Which::Lower, lane)?,
        dual_wake(pair, lane),
        dual_coupling(pair, lane),
        seed(pair.far_wake_contraction(), lane(Parameter::Kt)),
    )?
    .with_wake_edge(pair.wake_edge())
    .with_speed_ratio(seed(pair.speed_ratio(), lane(Parameter::SpeedRatio)))
}

fn dual_wake(pair: &CaseCoaxial, lane: LaneOf) -> DualWake {
    match pair.wake {
        WakeChoice::Landgrebe(w) => DualWake::Landgrebe(Landgrebe {
            asymptotic_radius: D::from_re(w.asymptotic_radius),
        }),
        WakeChoice::Ideal => DualWake::Ideal,
        WakeChoice::Constant(w) => {
            DualWake::Constant(ConstantContraction(seed(w.0, lane(Parameter::WakeConstant))))
        }
    }
}

fn dual_coupling(pair: &CaseCoaxial, lane: LaneOf) -> DualCoupling {
    let on = lane;
    match pair.coupling {
        CouplingChoice::Paper(c) => DualCoupling::Paper(PaperCoupling {
            lower_on_upper: seed(c.lower_on_upper, on(Parameter::A)),
            upper_on_lower: seed(c.upper_on_lower, on(Parameter::B)),
            upper_prefactor: c.upper_prefactor,
        }),
        CouplingChoice::Leishman => DualCoupling::Leishman,
        CouplingChoice::Independent => DualCoupling::Independent,
        CouplingChoice::Coplanar => DualCoupling::Coplanar,
        CouplingChoice::Vortex => DualCoupling::Vortex,
        CouplingChoice::BiotSavart => DualCoupling::BiotSavart,
    }
}
