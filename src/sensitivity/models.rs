//! A case's models in dual numbers, every parameter seeded in its own lane:
//! the pair whose monolithic residual, evaluated at the trimmed unknowns,
//! gives ∂R/∂p in its dual parts.
//!
//! Models with numeric constants that are parameters (the linear polar,
//! the paper's coupling, the wake models) are rebuilt in dual numbers.
//! Any other polar or coupling model (a tabulated polar, a coupling model
//! added later) is *lifted*: evaluated in f64 at the real parts, its dual
//! part the chain rule through its own exact partial derivatives (the
//! cubic Hermite slopes of a tabulated polar; the station partials
//! every coupling model gives the Newton solve), so that every model the
//! monolithic Newton solve can run is differentiated without a change
//! here. The slopes a lifted model returns carry no dual part: they enter
//! only the Jacobian, which the sensitivities form in f64.

use super::lanes::{D, WIDTH};
use super::parameters::{Geometry, Parameter, Which, taper_of};
use crate::case::{CaseCoaxial, CouplingChoice, PolarChoice, TipLossChoice, WakeChoice};
use crate::error::InputError;
use crate::inflow::{CoplanarCoupling, IndependentCoupling, LeishmanCoupling, PaperCoupling, VortexCoupling};
use crate::models::{
    Chord, CoaxialRotor, LinearPolar, NoTipLoss, PrandtlTipLoss, PrandtlTipRootLoss, RotorGeometry,
    RotorModel, RotorSpec, Twist,
};
use crate::traits::{
    CoaxialCoupling, LinearLift, LowerStationInput, LowerStationPartials, Polar, StationCoefficients,
    TipLoss, TipLossInput, UpperStationInput, UpperStationPartials, WakeContraction, WakeInput, WakeSlopes,
    central_difference,
};
use crate::wake::{ConstantContraction, IdealContraction, Landgrebe};

/// `v` seeded in lane `lane` (derivative 1 there), a constant for `None`.
pub(super) fn seed(v: f64, lane: Option<usize>) -> D {
    D::seeded(v, lane)
}

/// f(x) with derivative f′(x) at a dual argument (the chain rule).
fn chain(value: f64, slope: f64, x: D) -> D {
    x.chain(value, slope)
}

/// The lane of each parameter of a pass (`None`: not seeded).
pub(super) type LaneOf<'a> = &'a dyn Fn(Parameter) -> Option<usize>;

/// A polar in dual numbers (one a section, built once a pass: the size of
/// the lanes is no concern).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)]
pub(super) enum DualPolar {
    /// A linear polar, its coefficients possibly seeded.
    Linear(LinearPolar<D>),
    /// Any other polar, lifted through its slopes.
    Lifted(PolarChoice),
}

impl Polar<D> for DualPolar {
    fn cl(&self, alpha: D) -> D {
        match self {
            Self::Linear(p) => p.cl(alpha),
            Self::Lifted(p) => chain(p.cl(alpha.re), p.cl_slope(alpha.re), alpha),
        }
    }
    fn cd(&self, alpha: D) -> D {
        match self {
            Self::Linear(p) => p.cd(alpha),
            Self::Lifted(p) => chain(p.cd(alpha.re), p.cd_slope(alpha.re), alpha),
        }
    }
    fn linear_lift(&self) -> Option<LinearLift<D>> {
        match self {
            Self::Linear(p) => p.linear_lift(),
            Self::Lifted(_) => None,
        }
    }
    fn cl_slope(&self, alpha: D) -> D {
        match self {
            Self::Linear(p) => p.cl_slope(alpha),
            Self::Lifted(p) => D::from_re(p.cl_slope(alpha.re)),
        }
    }
    fn cd_slope(&self, alpha: D) -> D {
        match self {
            Self::Linear(p) => p.cd_slope(alpha),
            Self::Lifted(p) => D::from_re(p.cd_slope(alpha.re)),
        }
    }
}

/// The tip-loss model in dual numbers (the built-in models are generic).
#[derive(Debug, Clone, Copy)]
pub(super) struct DualTipLoss(pub(super) TipLossChoice);

impl TipLoss<D> for DualTipLoss {
    fn factor(&self, input: &TipLossInput<D>) -> D {
        match self.0 {
            TipLossChoice::Prandtl => PrandtlTipLoss.factor(input),
            TipLossChoice::PrandtlTipRoot => PrandtlTipRootLoss.factor(input),
            TipLossChoice::None => TipLoss::<D>::factor(&NoTipLoss, input),
        }
    }
    fn is_constant(&self) -> bool {
        matches!(self.0, TipLossChoice::None)
    }
    fn inflow_slope(&self, input: &TipLossInput<D>) -> D {
        match self.0 {
            TipLossChoice::Prandtl => PrandtlTipLoss.inflow_slope(input),
            TipLossChoice::PrandtlTipRoot => PrandtlTipRootLoss.inflow_slope(input),
            TipLossChoice::None => D::from_re(0.0),
        }
    }
    fn factor_and_slope(&self, input: &TipLossInput<D>) -> (D, D) {
        match self.0 {
            TipLossChoice::Prandtl => PrandtlTipLoss.factor_and_slope(input),
            TipLossChoice::PrandtlTipRoot => PrandtlTipRootLoss.factor_and_slope(input),
            TipLossChoice::None => (D::from_re(1.0), D::from_re(0.0)),
        }
    }
}

/// The wake model in dual numbers, its constant possibly seeded.
#[derive(Debug, Clone, Copy)]
pub(super) enum DualWake {
    Landgrebe(Landgrebe<D>),
    Ideal,
    Constant(ConstantContraction<D>),
}

impl WakeContraction<D> for DualWake {
    fn upper_to_lower_contraction(&self, input: &WakeInput<D>) -> D {
        match self {
            Self::Landgrebe(w) => w.upper_to_lower_contraction(input),
            Self::Ideal => IdealContraction.upper_to_lower_contraction(input),
            Self::Constant(w) => w.upper_to_lower_contraction(input),
        }
    }
    fn contraction_slopes(&self, input: &WakeInput<D>) -> WakeSlopes<D> {
        match self {
            Self::Landgrebe(w) => w.contraction_slopes(input),
            Self::Ideal => IdealContraction.contraction_slopes(input),
            Self::Constant(w) => w.contraction_slopes(input),
        }
    }
}

/// The coupling model in dual numbers: the built-in ones rebuilt (the
/// paper's constants possibly seeded), any other lifted through its station
/// partials.
#[derive(Debug, Clone, Copy)]
#[allow(clippy::large_enum_variant)] // one a pass
pub(super) enum DualCoupling {
    Paper(PaperCoupling<D>),
    Leishman,
    Independent,
    Coplanar,
    Vortex,
    Lifted(CouplingChoice),
}

fn re_upper(s: &UpperStationInput<D>) -> UpperStationInput<f64> {
    UpperStationInput {
        climb: s.climb.re,
        contraction: s.contraction.re,
        far_wake_contraction: s.far_wake_contraction.re,
        own_induced_previous: s.own_induced_previous.re,
        lower_loading: s.lower_loading.re,
        lower_inflow: s.lower_inflow.re,
        lower_tip_loss: s.lower_tip_loss.re,
        separation_over_radius: s.separation_over_radius.re,
    }
}

fn re_lower(s: &LowerStationInput<D>) -> LowerStationInput<f64> {
    LowerStationInput {
        climb: s.climb.re,
        contraction: s.contraction.re,
        far_wake_contraction: s.far_wake_contraction.re,
        inside_upper_wake: s.inside_upper_wake,
        upper_loading: s.upper_loading.re,
        upper_induced: s.upper_induced.re,
        upper_tip_loss: s.upper_tip_loss.re,
        separation_over_radius: s.separation_over_radius.re,
    }
}

/// Σ partial · dual part, as the dual parts of the coefficients.
fn lifted(
    value: StationCoefficients<f64>,
    terms: &[(StationCoefficients<f64>, [f64; WIDTH])],
) -> StationCoefficients<D> {
    let sum = |re: f64, pick: fn(&StationCoefficients<f64>) -> f64| {
        let mut v = D::from_re(re);
        for (d, e) in terms {
            let p = pick(d);
            for (a, b) in v.eps.iter_mut().zip(e) {
                *a += p * b;
            }
        }
        v
    };
    StationCoefficients {
        prefactor: sum(value.prefactor, |c| c.prefactor),
        offset: sum(value.offset, |c| c.offset),
        radicand: sum(value.radicand, |c| c.radicand),
    }
}

/// ∂(P, D, E) with respect to an input the station partials leave out
/// (the climb ratio, K_t), by central differences, only when that input
/// carries a dual part.
fn difference(
    eps: [f64; WIDTH],
    at: f64,
    f: impl Fn(f64) -> StationCoefficients<f64>,
) -> Option<(StationCoefficients<f64>, [f64; WIDTH])> {
    eps.iter().any(|e| *e != 0.0).then(|| {
        let d = StationCoefficients {
            prefactor: central_difference(|v| f(v).prefactor, at),
            offset: central_difference(|v| f(v).offset, at),
            radicand: central_difference(|v| f(v).radicand, at),
        };
        (d, eps)
    })
}

fn constant_coefficients(c: StationCoefficients<f64>) -> StationCoefficients<D> {
    StationCoefficients {
        prefactor: D::from_re(c.prefactor),
        offset: D::from_re(c.offset),
        radicand: D::from_re(c.radicand),
    }
}

fn lift_upper_partials(d: UpperStationPartials<f64>) -> UpperStationPartials<D> {
    UpperStationPartials {
        own_induced: constant_coefficients(d.own_induced),
        lower_loading: constant_coefficients(d.lower_loading),
        lower_inflow: constant_coefficients(d.lower_inflow),
        lower_tip_loss: constant_coefficients(d.lower_tip_loss),
        contraction: constant_coefficients(d.contraction),
    }
}

fn lift_lower_partials(d: LowerStationPartials<f64>) -> LowerStationPartials<D> {
    LowerStationPartials {
        upper_loading: constant_coefficients(d.upper_loading),
        upper_induced: constant_coefficients(d.upper_induced),
        upper_tip_loss: constant_coefficients(d.upper_tip_loss),
        contraction: constant_coefficients(d.contraction),
    }
}

fn upper_lifted(c: &CouplingChoice, s: &UpperStationInput<D>) -> StationCoefficients<D> {
    let x = re_upper(s);
    let d = c.upper_station_partials(&x);
    let mut terms = vec![
        (d.own_induced, s.own_induced_previous.eps),
        (d.lower_loading, s.lower_loading.eps),
        (d.lower_inflow, s.lower_inflow.eps),
        (d.lower_tip_loss, s.lower_tip_loss.eps),
        (d.contraction, s.contraction.eps),
    ];
    terms.extend(difference(s.climb.eps, x.climb, |v| {
        c.upper_station(&UpperStationInput { climb: v, ..x })
    }));
    terms.extend(difference(
        s.far_wake_contraction.eps,
        x.far_wake_contraction,
        |v| {
            c.upper_station(&UpperStationInput {
                far_wake_contraction: v,
                ..x
            })
        },
    ));
    terms.extend(difference(
        s.separation_over_radius.eps,
        x.separation_over_radius,
        |v| {
            c.upper_station(&UpperStationInput {
                separation_over_radius: v,
                ..x
            })
        },
    ));
    lifted(c.upper_station(&x), &terms)
}

fn lower_lifted(c: &CouplingChoice, s: &LowerStationInput<D>) -> StationCoefficients<D> {
    let x = re_lower(s);
    let d = c.lower_station_partials(&x);
    let mut terms = vec![
        (d.upper_loading, s.upper_loading.eps),
        (d.upper_induced, s.upper_induced.eps),
        (d.upper_tip_loss, s.upper_tip_loss.eps),
        (d.contraction, s.contraction.eps),
    ];
    terms.extend(difference(s.climb.eps, x.climb, |v| {
        c.lower_station(&LowerStationInput { climb: v, ..x })
    }));
    terms.extend(difference(
        s.far_wake_contraction.eps,
        x.far_wake_contraction,
        |v| {
            c.lower_station(&LowerStationInput {
                far_wake_contraction: v,
                ..x
            })
        },
    ));
    terms.extend(difference(
        s.separation_over_radius.eps,
        x.separation_over_radius,
        |v| {
            c.lower_station(&LowerStationInput {
                separation_over_radius: v,
                ..x
            })
        },
    ));
    lifted(c.lower_station(&x), &terms)
}

impl CoaxialCoupling<D> for DualCoupling {
    fn upper_station(&self, s: &UpperStationInput<D>) -> StationCoefficients<D> {
        match self {
            Self::Paper(c) => c.upper_station(s),
            Self::Leishman => LeishmanCoupling.upper_station(s),
            Self::Independent => IndependentCoupling.upper_station(s),
            Self::Coplanar => CoplanarCoupling.upper_station(s),
            Self::Vortex => VortexCoupling.upper_station(s),
            Self::Lifted(c) => upper_lifted(c, s),
        }
    }
    fn lower_station(&self, s: &LowerStationInput<D>) -> StationCoefficients<D> {
        match self {
            Self::Paper(c) => c.lower_station(s),
            Self::Leishman => LeishmanCoupling.lower_station(s),
            Self::Independent => IndependentCoupling.lower_station(s),
            Self::Coplanar => CoplanarCoupling.lower_station(s),
            Self::Vortex => VortexCoupling.lower_station(s),
            Self::Lifted(c) => lower_lifted(c, s),
        }
    }
    fn fixed_contraction(&self) -> Option<D> {
        match self {
            Self::Coplanar => CoaxialCoupling::<D>::fixed_contraction(&CoplanarCoupling),
            Self::Lifted(c) => c.fixed_contraction().map(D::from_re),
            _ => None,
        }
    }
    fn upper_station_partials(&self, s: &UpperStationInput<D>) -> UpperStationPartials<D> {
        match self {
            Self::Paper(c) => c.upper_station_partials(s),
            Self::Leishman => LeishmanCoupling.upper_station_partials(s),
            Self::Independent => IndependentCoupling.upper_station_partials(s),
            Self::Coplanar => CoplanarCoupling.upper_station_partials(s),
            Self::Vortex => VortexCoupling.upper_station_partials(s),
            Self::Lifted(c) => lift_upper_partials(c.upper_station_partials(&re_upper(s))),
        }
    }
    fn lower_station_partials(&self, s: &LowerStationInput<D>) -> LowerStationPartials<D> {
        match self {
            Self::Paper(c) => c.lower_station_partials(s),
            Self::Leishman => LeishmanCoupling.lower_station_partials(s),
            Self::Independent => IndependentCoupling.lower_station_partials(s),
            Self::Coplanar => CoplanarCoupling.lower_station_partials(s),
            Self::Vortex => VortexCoupling.lower_station_partials(s),
            Self::Lifted(c) => lift_lower_partials(c.lower_station_partials(&re_lower(s))),
        }
    }
}

/// One rotor in dual numbers.
pub(super) type DualRotor = RotorModel<D, DualPolar, DualTipLoss>;

/// The pair in dual numbers.
pub(super) type DualPair = CoaxialRotor<D, DualPolar, DualTipLoss, DualWake, DualCoupling>;

/// A chord distribution scaled by `scale` and, with `taper`, made linear
/// with tip/root ratio `taper` at the same mean chord (root + tip)/2.
fn dual_chord(c: &Chord<f64>, scale: D, taper: Option<D>) -> Result<Chord<D>, InputError> {
    let d = D::from_re;
    let linear = |mean: D, t: D| {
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
fn dual_rotor(
    rotor: &RotorModel<f64, PolarChoice, TipLossChoice>,
    which: Which,
    lane: LaneOf,
) -> Result<RotorModel<D, DualPolar, DualTipLoss>, InputError> {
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
            r: r.iter().copied().map(D::from_re).collect(),
            deg: deg.iter().copied().map(D::from_re).collect(),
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

/// The upper rotor with twice its blades (the 2N_b reference of κ_sep, eq.
/// 27) in dual numbers, each parameter in its lane (as [`dual_pair`]'s
/// upper rotor with twice the blades, its grid built once).
pub(super) fn doubled_upper(pair: &CaseCoaxial, lane: LaneOf) -> Result<DualRotor, InputError> {
    let doubled = pair.upper.with_blades(2 * pair.upper.geometry().blades())?;
    dual_rotor(&doubled, Which::Upper, lane)
}

/// The thrust-weighted solidity 3 ∫₀^{r_tip} σ r² dr of `geometry` in dual
/// numbers: its value the f64 rotor's (the same geometry), its lanes by
/// Simpson's rule on two intervals where the chord is constant or linear
/// (σ r² a cubic, which Simpson integrates exactly, as the rotor's
/// 1000-point rule does), by that 1000-point rule for a chord table.
fn thrust_weighted_solidity(
    rotor: &RotorModel<f64, PolarChoice, TipLossChoice>,
    geometry: &RotorGeometry<D>,
) -> D {
    let mut s = match geometry.spec().chord {
        Chord::Table { .. } => geometry.thrust_weighted_solidity(),
        Chord::Constant(_) | Chord::Linear { .. } => {
            let tip = geometry.spec().tip_radius;
            let f = |r: D| geometry.local_solidity(r) * r * r;
            // 3 · (h/3)(f(0) + 4 f(h) + f(2h)), h = r_tip/2.
            let h = tip * 0.5;
            (f(D::from_re(0.0)) + f(h) * 4.0 + f(tip)) * h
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
    )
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
        #[allow(unreachable_patterns)] // a coupling model added later is lifted
        other => DualCoupling::Lifted(other),
    }
}
