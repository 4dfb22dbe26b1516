//! One rotor's blade-element quantities at given inflows and collective,
//! with their derivatives: the loading q = dC_T/dr = ½ σ c_l r², the
//! tip-loss factor, and the integrated C_T and C_P (contract §3) with their
//! slopes in each station's λ and in θ_0. The monolithic formulations
//! (coaxial and isolated) are built on them.

use crate::inflow::element::{BladeSums, element_scales};
use crate::inflow::station::{StationResidual, angle_of_attack};
use crate::inflow::{CtCp, RotorInflow};
use crate::models::{RotorModel, StationGrid};
use crate::traits::kernels::LANES;
use crate::traits::{Polar, Real, TipLoss, TipLossInput};

/// One rotor's station quantities at given inflows and collective, with
/// their derivatives (each station's depend only on its own λ and θ).
#[derive(Debug, Clone)]
pub(crate) struct RotorLocals<T> {
    /// Loading density q = dC_T/dr = ½ σ c_l r².
    pub(crate) q: Vec<T>,
    pub(crate) dq_dinflow: Vec<T>,
    pub(crate) dq_dtheta: Vec<T>,
    /// Tip-loss factor F and ∂F/∂λ.
    pub(crate) tip: Vec<T>,
    pub(crate) dtip_dinflow: Vec<T>,
    pub(crate) alpha: Vec<T>,
    /// ∂C_P/∂λ per station.
    pub(crate) dcp_dinflow: Vec<T>,
    /// Whether the station's momentum equation has an admissible root at
    /// the current point: at a solution λ = D + P√S with S ≥ 0 where it
    /// has one, and λ = D with S < 0 where it has not (contract §6).
    pub(crate) has_root: Vec<bool>,
    pub(crate) ct: T,
    pub(crate) dct_dtheta: T,
    pub(crate) cp_induced: T,
    pub(crate) cp_profile: T,
    pub(crate) dcp_dtheta: T,
}

pub(crate) fn rotor_locals<T, P, L>(
    rotor: &RotorModel<T, P, L>,
    inflow: &[T],
    theta: T,
    out: &mut RotorLocals<T>,
) where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
{
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let n = g.len();
    // Every entry is written below: size the buffers, do not clear them.
    out.has_root.resize(n, true);
    for v in [
        &mut out.q,
        &mut out.dq_dinflow,
        &mut out.dq_dtheta,
        &mut out.tip,
        &mut out.dtip_dinflow,
        &mut out.alpha,
        &mut out.dcp_dinflow,
    ] {
        v.resize(n, T::zero());
    }
    let mut sums = BladeSums::zero();
    let (mut dct, mut dcp) = (T::zero(), T::zero());
    // Every per-station slice cut to n, so that the loop's index checks
    // fold into these.
    let (radii, solidity, scale) = (&g.r[..n], &g.solidity[..n], &g.pitch_scale[..n]);
    let (inflow, by_station) = (&inflow[..n], &polars.by_station[..n]);
    let (q_out, dq_dl_out, dq_dt_out) = (&mut out.q[..n], &mut out.dq_dinflow[..n], &mut out.dq_dtheta[..n]);
    let (tip_out, dtip_out, alpha_out) = (&mut out.tip[..n], &mut out.dtip_dinflow[..n], &mut out.alpha[..n]);
    let (dcp_out, roots_out) = (&mut out.dcp_dinflow[..n], &mut out.has_root[..n]);
    for k in 0..n {
        let (r, sigma, lam, pitch_scale) = (radii[k], solidity[k], inflow[k], scale[k]);
        let polar = &polars.polars[by_station[k]];
        // The element at s r (`StationGrid::speed`).
        let rho = g.speed * r;
        let alpha = angle_of_attack(g.pitch(k, theta), lam, rho);
        let (cl, cl1) = (polar.cl(alpha), polar.cl_slope(alpha));
        let (cd, cd1) = (polar.cd(alpha), polar.cd_slope(alpha));
        // q = ½σ c_l ρ², ∂α/∂λ = −1/ρ, ∂α/∂θ = pitch_scale; the profile
        // power ½σ c_d ρ³ dr (ρ = s r).
        let scales = element_scales(sigma, rho, g.dr);
        let (lift_scale, q_scale, profile_scale) = (scales.lift, scales.loading, scales.profile);
        let q = q_scale * cl;
        let dq_dl = -lift_scale * cl1;
        let dq_dt = q_scale * cl1 * pitch_scale;
        let profile = profile_scale * cd;
        let dprofile_dl = -q_scale * g.dr * cd1;
        let dprofile_dt = profile_scale * cd1 * pitch_scale;
        q_out[k] = q;
        dq_dl_out[k] = dq_dl;
        dq_dt_out[k] = dq_dt;
        alpha_out[k] = alpha;
        roots_out[k] = true;
        dcp_out[k] = (q + lam * dq_dl) * g.dr + dprofile_dl;
        sums.add(lam, q, profile, g.dr);
        dct += dq_dt * g.dr;
        dcp += lam * dq_dt * g.dr + dprofile_dt;
    }
    tip_loss_and_slopes(rotor, (radii, inflow), (tip_out, dtip_out));
    out.ct = sums.ct;
    out.dct_dtheta = dct;
    out.cp_induced = sums.cp_induced;
    out.cp_profile = sums.cp_profile;
    out.dcp_dtheta = dcp;
}

/// Each station's tip-loss factor F and ∂F/∂λ into `tip_out` and
/// `dtip_out`, in groups of LANES stations, each group one batch for the
/// model (`TipLoss::factor_and_slope_lanes`).
fn tip_loss_and_slopes<T, P, L>(
    rotor: &RotorModel<T, P, L>,
    (radii, inflow): (&[T], &[T]),
    (tip_out, dtip_out): (&mut [T], &mut [T]),
) where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
{
    let g = rotor.grid();
    let n = radii.len();
    // The tip loss at the rotor's own inflow ratio λ/s; ∂F/∂λ = F'(λ/s)/s.
    let input = |r: T, inflow: T| TipLossInput {
        r,
        inflow: inflow / g.speed,
        blades: g.blades,
        root_radius: g.root_radius,
        tip_radius: g.tip_radius,
    };
    for first in (0..n).step_by(LANES) {
        let count = LANES.min(n - first);
        // Each input written once; the lanes past `count` (not computed)
        // repeat the group's first station. A full group reads its
        // stations through slices of LANES (no index checks).
        let inputs: [TipLossInput<T>; LANES] = if count == LANES {
            let (r, lam) = (&radii[first..first + LANES], &inflow[first..first + LANES]);
            std::array::from_fn(|lane| input(r[lane], lam[lane]))
        } else {
            std::array::from_fn(|lane| {
                let k = if lane < count { first + lane } else { first };
                input(radii[k], inflow[k])
            })
        };
        let mut lanes = [(T::zero(), T::zero()); LANES];
        rotor.tip_loss.factor_and_slope_lanes(&inputs, count, &mut lanes);
        let group = first..first + count;
        let (tips, slopes) = (&mut tip_out[group.clone()], &mut dtip_out[group]);
        for ((tip, slope), &(f, d)) in tips.iter_mut().zip(slopes.iter_mut()).zip(&lanes) {
            *tip = f;
            *slope = d / g.speed;
        }
    }
}

/// [`rotor_locals`] without the slopes: the values a residual that is not
/// linearized needs (q, F, α, the roots' flags reset, C_T, C_P), for the
/// sensitivities' dual-number evaluations, whose Jacobian is formed in
/// f64. The slope entries of `out` are left as they were (not valid).
pub(crate) fn rotor_values<T, P, L>(
    rotor: &RotorModel<T, P, L>,
    inflow: &[T],
    theta: T,
    out: &mut RotorLocals<T>,
) where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
{
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let n = g.len();
    out.has_root.resize(n, true);
    for v in [&mut out.q, &mut out.tip, &mut out.alpha] {
        v.resize(n, T::zero());
    }
    let mut sums = BladeSums::zero();
    #[allow(clippy::needless_range_loop)] // k indexes the grid's and the outputs' arrays
    for k in 0..n {
        let (r, sigma, lam) = (g.r[k], g.solidity[k], inflow[k]);
        let polar = &polars.polars[polars.by_station[k]];
        let rho = g.speed * r;
        let alpha = angle_of_attack(g.pitch(k, theta), lam, rho);
        let scales = element_scales(sigma, rho, g.dr);
        let q = scales.loading * polar.cl(alpha);
        let profile = scales.profile * polar.cd(alpha);
        out.q[k] = q;
        out.alpha[k] = alpha;
        out.has_root[k] = true;
        out.tip[k] = rotor.tip_loss.factor(&TipLossInput {
            r,
            inflow: lam / g.speed,
            blades: g.blades,
            root_radius: g.root_radius,
            tip_radius: g.tip_radius,
        });
        sums.add(lam, q, profile, g.dr);
    }
    out.ct = sums.ct;
    out.cp_induced = sums.cp_induced;
    out.cp_profile = sums.cp_profile;
}

impl<T: Real> Default for RotorLocals<T> {
    /// No stations ([`RotorLocals::empty`]).
    fn default() -> Self {
        Self::empty()
    }
}

impl<T: Real> RotorLocals<T> {
    pub(crate) fn empty() -> Self {
        Self {
            q: Vec::new(),
            dq_dinflow: Vec::new(),
            dq_dtheta: Vec::new(),
            tip: Vec::new(),
            dtip_dinflow: Vec::new(),
            alpha: Vec::new(),
            dcp_dinflow: Vec::new(),
            has_root: Vec::new(),
            ct: T::zero(),
            dct_dtheta: T::zero(),
            cp_induced: T::zero(),
            cp_profile: T::zero(),
            dcp_dtheta: T::zero(),
        }
    }

    /// The station data of ∂R_k/∂λ_k and ∂R_k/∂θ through the station's own
    /// loading and tip loss ([`OwnSlopeData::at`]), each slice cut to the
    /// first `n` stations (a loop over them then needs no index checks of
    /// its own).
    pub(crate) fn own_slope_data(&self, n: usize) -> OwnSlopeData<'_, T> {
        OwnSlopeData {
            q: &self.q[..n],
            dq_dinflow: &self.dq_dinflow[..n],
            dq_dtheta: &self.dq_dtheta[..n],
            tip: &self.tip[..n],
            dtip_dinflow: &self.dtip_dinflow[..n],
        }
    }

    /// The stations at `inflow` as a converged solve leaves them.
    pub(crate) fn to_inflow(&self, inflow: &[T]) -> RotorInflow<T> {
        RotorInflow {
            inflow: inflow.to_vec(),
            tip_loss: self.tip.clone(),
            loading: self.q.clone(),
            alpha: self.alpha.clone(),
            has_root: self.has_root.clone(),
            ct: self.ct,
            cp_induced: self.cp_induced,
            cp_profile: self.cp_profile,
            stations_without_root: self.has_root.iter().filter(|h| !**h).count(),
            stations_unconverged: 0,
        }
    }

    /// C_T and C_P, as the trim equations take them.
    pub(crate) fn thrust_power(&self) -> CtCp<T> {
        CtCp {
            ct: self.ct,
            cp: self.cp_induced + self.cp_profile,
        }
    }

    /// Station `k`'s ∂q/∂s and ∂F/∂s along its rotor's speed ratio `s` at
    /// inflow `lam`: the element at s r and F at λ/s make q homogeneous of
    /// degree 2 in (λ, s) and F of degree 0, so ∂q/∂s = (2q − λ ∂q/∂λ)/s
    /// and ∂F/∂s = −λ (∂F/∂λ)/s.
    pub(crate) fn speed_slopes(&self, k: usize, lam: T, s: T) -> (T, T) {
        (
            (T::constant(2.0) * self.q[k] - lam * self.dq_dinflow[k]) / s,
            -lam * self.dtip_dinflow[k] / s,
        )
    }

    /// ∂C_T/∂λ_k = ∂q_k/∂λ dr.
    pub(crate) fn dct_dinflow(&self, k: usize, grid: &StationGrid<T>) -> T {
        self.dq_dinflow[k] * grid.dr
    }
}

/// One rotor's station loading and tip loss with their slopes
/// ([`RotorLocals::own_slope_data`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct OwnSlopeData<'a, T> {
    q: &'a [T],
    dq_dinflow: &'a [T],
    dq_dtheta: &'a [T],
    tip: &'a [T],
    dtip_dinflow: &'a [T],
}

impl<T: Real> OwnSlopeData<'_, T> {
    /// ∂R_k/∂λ_k and ∂R_k/∂θ through station `k`'s own loading T = q/r and
    /// tip loss F, with the momentum coefficients held: R depends on them
    /// through S = E + T/F, and ∂(q/(r F))/∂λ = (F ∂q/∂λ − q ∂F/∂λ)/(r F²),
    /// with one division.
    #[inline(always)]
    pub(crate) fn at(&self, k: usize, r: T, s: &StationResidual<T>) -> (T, T) {
        let f = self.tip[k];
        let inv = T::one() / (r * f * f);
        let ds_dl = (f * self.dq_dinflow[k] - self.q[k] * self.dtip_dinflow[k]) * inv;
        (s.dr_ds * ds_dl, s.dr_ds * self.dq_dtheta[k] * f * inv)
    }

    /// ∂R_k along a change of the rotor's speed ratio, from station `k`'s
    /// ∂q/∂s and ∂F/∂s (`dq_ds`, `dtip_ds`), as [`Self::at`] forms ∂R_k/∂λ_k.
    pub(crate) fn speed_slope(&self, k: usize, r: T, s: &StationResidual<T>, (dq_ds, dtip_ds): (T, T)) -> T {
        let f = self.tip[k];
        s.dr_ds * (f * dq_ds - self.q[k] * dtip_ds) / (r * f * f)
    }
}

/// The slopes of one rotor's integrated coefficients C_T, C_P,i and C_P,0
/// in each station's λ and in θ_0 (the sums of [`BladeSums`]), at given
/// inflows and collective: what the sensitivities need to carry the
/// tangents dx/dp into the outputs without a second dual-number pass.
#[cfg(feature = "derivatives")]
#[derive(Debug, Clone, Default)]
pub(crate) struct SumSlopes<T> {
    /// ∂C_T/∂λ_k.
    pub(crate) ct: Vec<T>,
    /// ∂C_P,i/∂λ_k.
    pub(crate) cp_induced: Vec<T>,
    /// ∂C_P,0/∂λ_k.
    pub(crate) cp_profile: Vec<T>,
    /// ∂C_T/∂θ_0, ∂C_P,i/∂θ_0, ∂C_P,0/∂θ_0.
    pub(crate) theta: [T; 3],
}

/// [`SumSlopes`] of `rotor` at `inflow` and `theta`, by the partials of
/// [`rotor_locals`] (the same formulas, the induced and profile parts of
/// C_P kept apart).
#[cfg(feature = "derivatives")]
pub(crate) fn sum_slopes<T, P, L>(rotor: &RotorModel<T, P, L>, inflow: &[T], theta: T) -> SumSlopes<T>
where
    T: Real,
    P: Polar<T>,
    L: TipLoss<T>,
{
    let g = rotor.grid();
    let polars = rotor.section_polars();
    let n = g.len();
    let mut out = SumSlopes {
        ct: Vec::with_capacity(n),
        cp_induced: Vec::with_capacity(n),
        cp_profile: Vec::with_capacity(n),
        theta: [T::zero(); 3],
    };
    #[allow(clippy::needless_range_loop)] // k indexes the grid's arrays and the inflows
    for k in 0..n {
        let (r, lam) = (g.r[k], inflow[k]);
        let polar = &polars.polars[polars.by_station[k]];
        let rho = g.speed * r;
        let alpha = angle_of_attack(g.pitch(k, theta), lam, rho);
        let (cl, cl1, cd1) = (polar.cl(alpha), polar.cl_slope(alpha), polar.cd_slope(alpha));
        let scales = element_scales(g.solidity[k], rho, g.dr);
        let q = scales.loading * cl;
        // ∂α/∂λ = −1/ρ, ∂α/∂θ = pitch_scale (ρ = s r).
        let dq_dl = -scales.lift * cl1;
        let dq_dt = scales.loading * cl1 * g.pitch_scale[k];
        out.ct.push(dq_dl * g.dr);
        out.cp_induced.push((q + lam * dq_dl) * g.dr);
        out.cp_profile.push(-scales.loading * g.dr * cd1);
        out.theta[0] += dq_dt * g.dr;
        out.theta[1] += lam * dq_dt * g.dr;
        out.theta[2] += scales.profile * cd1 * g.pitch_scale[k];
    }
    out
}
