//! The `trim` command's table on stdout.

use crate::Failure;
use coax_bemt::case::{self, Case};
use coax_bemt::report;
use coax_bemt::solve::CoaxialTrim;

/// The trim table's rows in RPM, newtons, watts and newton-metres, the
/// lower rotor at `ratio` times the upper's speed.
fn print_rotor_dimensions(
    s: &coax_bemt::solve::CoaxialSolution<f64>,
    d: &case::Dimensions,
    ratio: f64,
) -> Result<(), Failure> {
    outln!(
        "speed (RPM)      {:>10}  {:>10}",
        report::sig(d.rpm()),
        report::sig(d.rpm() * ratio)
    );
    outln!(
        "thrust (N)       {:>10}  {:>10}",
        report::sig(d.thrust_n(s.upper.ct)),
        report::sig(d.thrust_n(s.lower.ct))
    );
    outln!(
        "power (W)        {:>10}  {:>10}",
        report::sig(d.power_w(s.upper.cp)),
        report::sig(d.power_w(s.lower.cp))
    );
    outln!(
        "torque (N·m)     {:>10}  {:>10}",
        report::sig(d.torque_n_m(s.upper.cp)),
        report::sig(d.torque_at_speed_n_m(s.lower.cp, ratio))
    );
    Ok(())
}

/// The trim table of one point: per-rotor coefficients, losses, the
/// pair's totals and, for a dimensional case, RPM, newtons and watts.
pub(crate) fn print_trim(p: &CoaxialTrim<f64>, c: &Case) -> Result<(), Failure> {
    let (dims, ratio) = (c.dimensions.as_ref(), c.coaxial.speed_ratio());
    let s = &p.solution;
    let opt = |v: Option<f64>| v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "-".into());
    outln!(
        "Z/d = {}, C_T,req = {}, climb ratio λ_c = {}",
        s.z_over_d,
        p.ct_required,
        s.climb_ratio
    );
    if ratio != 1.0 {
        outln!(
            "coefficients by the upper rotor's Ω R; the lower rotor at s = {ratio:.6} times its speed, C_Q = C_P/s"
        );
    }
    outln!("                      upper       lower");
    outln!(
        "collective (°)   {:>10.4}  {:>10.4}",
        s.upper.collective_deg,
        s.lower.collective_deg
    );
    outln!("C_T              {:>10.6}  {:>10.6}", s.upper.ct, s.lower.ct);
    outln!("C_P              {:>10.7}  {:>10.7}", s.upper.cp, s.lower.cp);
    outln!(
        "C_Q              {:>10.7}  {:>10.7}",
        s.upper.cp,
        s.lower.cp / ratio
    );
    outln!(
        "  induced        {:>10.7}  {:>10.7}",
        s.upper.cp_induced,
        s.lower.cp_induced
    );
    outln!(
        "  profile        {:>10.7}  {:>10.7}",
        s.upper.cp_profile,
        s.lower.cp_profile
    );
    outln!(
        "FM               {:>10}  {:>10}",
        opt(s.upper.fm),
        opt(s.lower.fm)
    );
    outln!(
        "κ (eq. 26)       {:>10}  {:>10}",
        opt(p.losses.kappa_upper),
        opt(p.losses.kappa_lower)
    );
    if let Some(d) = dims {
        print_rotor_dimensions(s, d, ratio)?;
    }
    let (ct, cp) = (s.upper.ct + s.lower.ct, s.upper.cp + s.lower.cp);
    outln!(
        "pair: C_T = {ct:.6}, C_P = {cp:.7}, thrust ratio C_Tl/C_Tu = {}, wake contraction K_u = {:.4}, K_l = {:.4}",
        opt(s.thrust_ratio),
        s.ku,
        s.kl
    );
    outln!(
        "      FM eq. 23 (total thrust) = {}, FM eq. 24 (Ramasamy's) = {}, κ_sep = {}, κ_int = {}",
        opt(s.fm_coax_eq23),
        opt(s.fm_coax_eq24),
        opt(p.losses.kappa_sep),
        opt(p.losses.kappa_int)
    );
    if let Some(d) = dims {
        let (t, pw) = (d.thrust_n(ct), d.power_w(cp));
        outln!(
            "      R = {:.4} m, {:.0} RPM (ΩR = {:.2} m/s): thrust {} N ({} g), power {} W, \
             power loading {} N/W, disk loading {} N/m²",
            d.radius_m,
            d.rpm(),
            d.tip_speed_m_s,
            report::sig(t),
            report::sig(d.thrust_gf(ct)),
            report::sig(pw),
            case::power_loading_n_w(t, pw)
                .map(|x| format!("{x:.4}"))
                .unwrap_or_else(|| "-".into()),
            report::sig(d.disk_loading_n_m2(ct))
        );
    }
    outln!(
        "trim: {} iterations, ‖F‖ = {:.2e}, {} coupling sweeps",
        p.trim.iterations,
        p.trim.residual_norm,
        p.trim.coupling_sweeps
    );
    Ok(())
}
