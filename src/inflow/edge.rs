//! A station whose annulus an edge of the other rotor crosses, split at
//! the edge: the sharp model integrated over the annulus. A lower station
//! is split at the upper wake's edge K_u r_tip,u (below); an upper station
//! at a lower span's edge, its annulus mapped to the lower rotor, the part
//! on the lower span seeing the lower loading and the part off it none
//! ([`upper_station_split_correction`]), the same way with the coverage
//! in place of f.
//!
//! The station's unknown λ_b solves the momentum balance with the inside
//! and outside coefficients weighted by the annulus's area inside the wake,
//! f C_in + (1 − f) C_out (`pair::lower_coefficients`): continuous in f, so
//! the unknowns stay continuous as the edge moves. Its *outputs* are those
//! of the two parts, each at its own inflow: the inside part (area f) at
//! the root of the inside balance and the outside part at the root of the
//! outside one (each solved as a station of its own, from λ_b),
//!
//! ```text
//! dC_T = f q(λ_in) dr + (1 − f) q(λ_out) dr, and likewise C_P,i and C_P,0,
//! ```
//!
//! with λ_part the root of λ = D + P √(E + q(λ)/(r F(λ))) for the part's
//! coefficients and q, F the station's own blade element and tip loss. The
//! blended λ_b alone gets the outputs right only to first order in the
//! jump between the two parts (the power λ q is quadratic in λ): its error
//! is a bump over each station the edge crosses, of one station's period,
//! which dominates the outputs' slopes. At f = 0 or 1 the part of zero
//! area has no weight and the other part's step is zero (λ_b is its root),
//! so the outputs stay continuous.

use super::element::{BladeSums, element_scales};
use super::pair::{PairMap, RotorView, Sample, outside_upper_wake};
use super::rotor::CtCp;
use super::station::{StationResidual, StationTolerance, angle_of_attack, solve_station, station_residual};
use crate::models::{RotorModel, StationGrid, WakeEdge};
use crate::traits::{
    CoaxialCoupling, LowerStationInput, Polar, Real, StationCoefficients, TipLoss, UpperStationInput,
};

/// Whether the area fraction `f` of an annulus on one side of an edge
/// splits it (0 < f < 1; not for NaN).
pub(crate) fn splits<T: Real>(f: T) -> bool {
    f > T::zero() && f < T::one()
}

/// One station's blade element at inflow λ and collective θ: its loading
/// density q and profile power ½ σ c_d r³ dr.
struct Element<T> {
    loading: T,
    profile: T,
}

/// The blade element of station `k` of `rotor` at inflow `lam`.
fn element_at<T: Real, P: Polar<T>, L: TipLoss<T>>(
    rotor: &RotorModel<T, P, L>,
    k: usize,
    lam: T,
    theta: T,
) -> Element<T> {
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let polar = &polars.polars[polars.by_station[k]];
    let rho = g.element_radius(k);
    let alpha = angle_of_attack(g.pitch(k, theta), lam, rho);
    let scales = element_scales(g.solidity[k], rho, g.dr);
    Element {
        loading: scales.loading * polar.cl(alpha),
        profile: scales.profile * polar.cd(alpha),
    }
}

/// One part's inflow: the root of its station equation with the part's
/// coefficients and the station's own blade element and tip loss
/// ([`solve_station`], the nested solve's station solver), from `start`
/// (λ_b, or the part's root at a nearby point), then
/// one Newton step from that root's value taken as a constant,
/// λ_0 − R(λ_0)/R'(λ_0): the step leaves the value (R(λ_0) = 0 to
/// rounding) and gives the root's derivatives (in dual numbers) by the
/// implicit function theorem, where the bracketed iteration's own would
/// not converge to them.
fn part_inflow<T: Real, P: Polar<T>, L: TipLoss<T>>(
    rotor: &RotorModel<T, P, L>,
    (k, lam, theta): (usize, T, T),
    c: &StationCoefficients<T>,
    start: T,
) -> T {
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let polar = &polars.polars[polars.by_station[k]];
    let setup = g.station_setup(k, theta);
    let solved = solve_station(
        polar,
        &rotor.tip_loss,
        &setup,
        c,
        start,
        &StationTolerance::default(),
    );
    if !solved.inflow.is_finite() {
        return lam;
    }
    let lam0 = T::constant(solved.inflow.to_f64());
    let at = part_slopes(rotor, (k, lam0, theta), c);
    let step = at.residual.value / at.residual_by_inflow;
    if at.residual_by_inflow > T::zero() && step.is_finite() {
        lam0 - step
    } else {
        solved.inflow
    }
}

/// The outputs (C_T, C_P,i, C_P,0) of station `k` at inflow `lam`.
fn outputs<T: Real>(lam: T, e: &Element<T>, dr: T) -> BladeSums<T> {
    let mut sums = BladeSums::zero();
    sums.add(lam, e.loading, e.profile, dr);
    sums
}

/// What the split of lower station `k` at the upper wake's edge adds to
/// its rotor's sums (C_T, C_P,i, C_P,0): f g(λ_in) + (1 − f) g(λ_out) −
/// g(λ_b), at its unknown `lam` (λ_b), collective `theta`, area fraction
/// inside `wake` (f) and the inside and outside coefficients, each part's
/// root sought from `starts` (λ_b for both, or their roots nearby). Zero
/// unless 0 < f < 1; with it, the parts' roots.
pub(crate) fn split_annulus_correction<T: Real, P: Polar<T>, L: TipLoss<T>>(
    rotor: &RotorModel<T, P, L>,
    (k, lam, theta): (usize, T, T),
    (wake, starts): (T, [T; 2]),
    inside: &StationCoefficients<T>,
    outside: &StationCoefficients<T>,
) -> ([T; 3], [T; 2]) {
    if !splits(wake) {
        return ([T::zero(); 3], starts);
    }
    let dr = rotor.grid().dr;
    let lam_in = part_inflow(rotor, (k, lam, theta), inside, starts[0]);
    let lam_out = part_inflow(rotor, (k, lam, theta), outside, starts[1]);
    let (g_b, g_in, g_out) = (
        outputs(lam, &element_at(rotor, k, lam, theta), dr),
        outputs(lam_in, &element_at(rotor, k, lam_in, theta), dr),
        outputs(lam_out, &element_at(rotor, k, lam_out, theta), dr),
    );
    let rest = T::one() - wake;
    let split = |b: T, i: T, o: T| wake * i + rest * o - b;
    let sums = [
        split(g_b.ct, g_in.ct, g_out.ct),
        split(g_b.cp_induced, g_in.cp_induced, g_out.cp_induced),
        split(g_b.cp_profile, g_in.cp_profile, g_out.cp_profile),
    ];
    (sums, [lam_in, lam_out])
}

/// [`split_annulus_correction`] of lower station `k` from its pair-map
/// sample (`sample`, the inside sample of [`PairMap::lower_sample`]) and the
/// coupling model's coefficients on either side of the edge, the parts'
/// roots sought from `starts` (`None`: from the station's inflow); with
/// the parts' roots.
pub(crate) fn station_split_correction<T, P, L, C>(
    lower: &RotorModel<T, P, L>,
    coupling: &C,
    sample: &Sample<LowerStationInput<T>, T>,
    (k, lam, theta): (usize, T, T),
    starts: Option<[T; 2]>,
) -> ([T; 3], [T; 2])
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: CoaxialCoupling<T>,
{
    let wake = sample.edges.wake.0;
    let starts = starts.unwrap_or([lam, lam]);
    if !splits(wake) {
        return ([T::zero(); 3], starts);
    }
    let inside = coupling.lower_station(&sample.input);
    let outside = coupling.lower_station(&outside_upper_wake(&sample.input));
    split_annulus_correction(lower, (k, lam, theta), (wake, starts), &inside, &outside)
}

/// The input of the part of an upper station's annulus off the lower
/// blade's span: no lower loading (the lower inflow and tip loss as
/// sampled).
pub(crate) fn off_lower_span<T: Real>(input: &UpperStationInput<T>) -> UpperStationInput<T> {
    UpperStationInput {
        lower_loading: T::zero(),
        ..*input
    }
}

/// [`split_annulus_correction`] of upper station `i`, whose annulus mapped
/// to the lower rotor, K_u [r − h, r + h], a lower span's edge crosses
/// (coverage c of [`Sample::edges`]`.span`, 0 < c < 1): the part on the
/// span sees the lower loading `uncovered` (the reconstruction's value,
/// not weighted by c), the part off it none ([`off_lower_span`]); the
/// parts' roots sought from `starts` (`None`: from the station's inflow).
/// The coefficients of the station's own balance are the coverage's
/// blend of the two for a coupling linear in the lower loading.
pub(crate) fn upper_station_split_correction<T, P, L, C>(
    upper: &RotorModel<T, P, L>,
    coupling: &C,
    (sample, uncovered): (&Sample<UpperStationInput<T>, T>, T),
    (i, lam, theta): (usize, T, T),
    starts: Option<[T; 2]>,
) -> ([T; 3], [T; 2])
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: CoaxialCoupling<T>,
{
    let cover = sample.edges.span.0;
    let starts = starts.unwrap_or([lam, lam]);
    if !splits(cover) {
        return ([T::zero(); 3], starts);
    }
    let on = UpperStationInput {
        lower_loading: uncovered,
        ..sample.input
    };
    let inside = coupling.upper_station(&on);
    let outside = coupling.upper_station(&off_lower_span(&sample.input));
    // A coupling blind to the lower loading (one-way) splits nothing.
    if inside == outside {
        return ([T::zero(); 3], starts);
    }
    split_annulus_correction(upper, (i, lam, theta), (cover, starts), &inside, &outside)
}

/// The lower station whose annulus the upper wake's edge e = K_u r_tip,u
/// crosses (a < e < b), if any: the nested solve's pass, which keeps no
/// samples, finds it here.
pub(crate) fn crossed_lower_station<T: Real>(
    map: &PairMap<T>,
    lower: &StationGrid<T>,
    upper_tip: T,
) -> Option<usize> {
    if map.edge != WakeEdge::Area {
        return None;
    }
    let e = map.contraction * upper_tip;
    let x = ((e - lower.root_radius) / lower.dr).to_f64();
    let k = x.floor();
    // An edge on an annulus boundary crosses none.
    (k >= 0.0 && (k as usize) < lower.len() && x > k).then_some(k as usize)
}

/// The split correction of the lower rotor's sums in the nested solve's
/// pass: that of the station the edge crosses ([`crossed_lower_station`]),
/// sampled afresh, or zero.
pub(crate) fn lower_split_correction<T, P, L, C>(
    map: &PairMap<T>,
    (lower, upper): (&RotorModel<T, P, L>, &RotorView<'_, T>),
    coupling: &C,
    inflow: &[T],
    theta: T,
) -> [T; 3]
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: CoaxialCoupling<T>,
{
    lower_split_at(map, (lower, upper), coupling, inflow, theta).map_or([T::zero(); 3], |(_, d)| d)
}

/// [`lower_split_correction`] with the station it corrects.
pub(crate) fn lower_split_at<T, P, L, C>(
    map: &PairMap<T>,
    (lower, upper): (&RotorModel<T, P, L>, &RotorView<'_, T>),
    coupling: &C,
    inflow: &[T],
    theta: T,
) -> Option<(usize, [T; 3])>
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: CoaxialCoupling<T>,
{
    let g = lower.grid();
    let k = crossed_lower_station(map, g, upper.grid.tip_radius)?;
    let sample = map.lower_sample((g.r[k], T::constant(0.5) * g.dr), upper, &mut 0);
    Some((
        k,
        station_split_correction(lower, coupling, &sample, (k, inflow[k], theta), None).0,
    ))
}

/// The upper stations whose annuli, mapped to the lower rotor as
/// K_u [r − h, r + h], a lower span's edge (root or tip) crosses: the
/// nested solve's pass, which keeps no samples, finds them here.
pub(crate) fn crossed_upper_stations<T: Real>(
    map: &PairMap<T>,
    upper: &StationGrid<T>,
    lower: &StationGrid<T>,
) -> [Option<usize>; 2] {
    let crossed = |edge: T| {
        if map.edge != WakeEdge::Area {
            return None;
        }
        let x = ((edge / map.contraction - upper.root_radius) / upper.dr).to_f64();
        let k = x.floor();
        (k >= 0.0 && (k as usize) < upper.len() && x > k).then_some(k as usize)
    };
    [crossed(lower.root_radius), crossed(lower.tip_radius)]
}

/// The split correction of the upper rotor's sums in the nested solve's
/// pass: those of the stations a lower span's edge crosses
/// ([`crossed_upper_stations`]), sampled afresh, or zero.
pub(crate) fn upper_split_correction<T, P, L, C>(
    map: &PairMap<T>,
    (upper, lower): (&RotorModel<T, P, L>, &RotorView<'_, T>),
    coupling: &C,
    inflow: &[T],
    theta: T,
) -> [T; 3]
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: CoaxialCoupling<T>,
{
    let mut total = [T::zero(); 3];
    for (_, d) in upper_split_at(map, (upper, lower), coupling, inflow, theta)
        .into_iter()
        .flatten()
    {
        for (t, dk) in total.iter_mut().zip(d) {
            *t += dk;
        }
    }
    total
}

/// [`upper_split_correction`] station by station: each crossed station
/// with its correction.
pub(crate) fn upper_split_at<T, P, L, C>(
    map: &PairMap<T>,
    (upper, lower): (&RotorModel<T, P, L>, &RotorView<'_, T>),
    coupling: &C,
    inflow: &[T],
    theta: T,
) -> [Option<(usize, [T; 3])>; 2]
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
    C: CoaxialCoupling<T>,
{
    let g = upper.grid();
    crossed_upper_stations(map, g, lower.grid).map(|station| {
        let i = station?;
        let sample = map.upper_sample((g.r[i], T::constant(0.5) * g.dr), inflow[i], lower, &mut 0);
        let uncovered = sample.weights.value(lower.loading) / sample.edges.radius.0;
        let at = (i, inflow[i], theta);
        Some((
            i,
            upper_station_split_correction(upper, coupling, (&sample, uncovered), at, None).0,
        ))
    })
}

/// A station's blade element at one inflow with its slopes: the outputs g
/// (C_T and C_P = C_P,i + C_P,0 of the station) and ∂g/∂λ, ∂g/∂θ, and its
/// momentum residual with ∂R/∂λ and ∂R/∂θ, for given coefficients.
pub(crate) struct PartSlopes<T> {
    /// g = (q dr, λ q dr + ½ σ c_d r³ dr).
    pub(crate) outputs: CtCp<T>,
    /// ∂g/∂λ.
    pub(crate) outputs_by_inflow: CtCp<T>,
    /// ∂g/∂θ_0.
    pub(crate) outputs_by_theta: CtCp<T>,
    /// The residual R = λ − D − P √(E + q/(r F)).
    pub(crate) residual: StationResidual<T>,
    /// ∂R/∂λ (q and F with λ).
    pub(crate) residual_by_inflow: T,
    /// ∂R/∂θ_0 (through q).
    pub(crate) residual_by_theta: T,
}

/// [`PartSlopes`] of station `k` at inflow `lam`, collective `theta` and
/// coefficients `c`: α = θ(r) − λ/r, q = ½ σ r² c_l(α), the profile power
/// ½ σ r³ dr c_d(α), their slopes by the polar's `cl_slope` and
/// `cd_slope`, F's by the tip loss's `inflow_slope`.
pub(crate) fn part_slopes<T: Real, P: Polar<T>, L: TipLoss<T>>(
    rotor: &RotorModel<T, P, L>,
    (k, lam, theta): (usize, T, T),
    c: &StationCoefficients<T>,
) -> PartSlopes<T> {
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let polar = &polars.polars[polars.by_station[k]];
    let (r, dr, pitch_by_theta) = (g.r[k], g.dr, g.pitch_scale[k]);
    // The element at ρ = s r (`StationGrid::speed`), its annulus at r.
    let rho = g.element_radius(k);
    let alpha = angle_of_attack(g.pitch(k, theta), lam, rho);
    let scales = element_scales(g.solidity[k], rho, dr);
    let (cl, dcl, cd, dcd) = (
        polar.cl(alpha),
        polar.cl_slope(alpha),
        polar.cd(alpha),
        polar.cd_slope(alpha),
    );
    let q = scales.loading * cl;
    let (dq_dl, dq_dt) = (-scales.loading * dcl / rho, scales.loading * dcl * pitch_by_theta);
    let (dp_dl, dp_dt) = (-scales.profile * dcd / rho, scales.profile * dcd * pitch_by_theta);
    let input = g.station_setup(k, theta).tip_loss_input(lam);
    let (f, df) = (
        rotor.tip_loss.factor(&input),
        rotor.tip_loss.inflow_slope(&input) / g.speed,
    );
    let residual = station_residual(lam, c, q, r, f);
    PartSlopes {
        outputs: CtCp {
            ct: q * dr,
            cp: lam * q * dr + scales.profile * cd,
        },
        outputs_by_inflow: CtCp {
            ct: dq_dl * dr,
            cp: (q + lam * dq_dl) * dr + dp_dl,
        },
        outputs_by_theta: CtCp {
            ct: dq_dt * dr,
            cp: lam * dq_dt * dr + dp_dt,
        },
        residual_by_inflow: T::one() + residual.dr_ds * (f * dq_dl - q * df) / (r * f * f),
        residual_by_theta: residual.dr_ds * dq_dt / (r * f),
        residual,
    }
}
