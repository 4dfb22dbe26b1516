//! The vortex-theory coupling: its exact limits where F = 1 (no tip loss),
//! the coplanar 2N_b-blade rotor at Z → 0 with K_u = 1 and the one-way
//! (Leishman) model far apart, in both solution methods; the upper rotor
//! isolated far apart with Prandtl's F; a trim of each built-in data case.

use coax_bemt::case::CouplingName;
use coax_bemt::inflow::{CoplanarCoupling, LeishmanCoupling, VortexCoupling, cylinder_upstream_weight};
use coax_bemt::models::{LinearPolar, NoTipLoss, PrandtlTipLoss, RotorModel};
use coax_bemt::wake::{ConstantContraction, Landgrebe};
use coax_bemt::{CoaxialRotor, SolverSettings, cases};

use crate::common::methods::{METHODS, largest_difference, settings};

#[test]
fn the_weight_is_the_cylinder_formula_and_its_limits() {
    for z in [0.0, 0.1, 0.5, 1.0, 3.0] {
        let direct = 1.0 - z / (1.0f64 + z * z).sqrt();
        assert!((cylinder_upstream_weight(z) - direct).abs() < 1e-15, "ζ = {z}");
    }
    assert_eq!(cylinder_upstream_weight(0.0), 1.0);
    // Far away 1/(2ζ²), without the cancellation of the direct form.
    let z = 1e6f64;
    assert!((cylinder_upstream_weight(z) * 2.0 * z * z - 1.0).abs() < 1e-9);
}

/// The Ramasamy rotors at 30 stations with no tip loss (F = 1).
fn rotors_without_tip_loss() -> [RotorModel<f64, LinearPolar<f64>, NoTipLoss>; 2] {
    let base = cases::ramasamy::<f64>(30).unwrap();
    [base.upper, base.lower].map(|r| RotorModel::new(r.geometry().clone(), *r.polar_at(0), NoTipLoss))
}

#[test]
fn at_zero_separation_with_no_contraction_it_is_the_coplanar_rotor() {
    // At ζ = 0 with K_u = 1 and F = 1, each rotor's balance 4 λ_i λ = T
    // with λ = λ_c + λ_i,u + λ_i,l adds up to the coplanar rotor's
    // 4 λ (λ − λ_c) = T_u + T_l: the same solution. (With Prandtl's F each
    // rotor sees the other's mean F λ_i, and the sum departs from the
    // coplanar rotor's in the tip-loss region.)
    let [upper, lower] = rotors_without_tip_loss();
    let vortex = CoaxialRotor::new(
        upper.clone(),
        lower.clone(),
        ConstantContraction(1.0),
        VortexCoupling,
        0.78,
    )
    .unwrap();
    let coplanar = CoaxialRotor::new(upper, lower, ConstantContraction(1.0), CoplanarCoupling, 0.78).unwrap();
    for method in METHODS {
        let s = settings(method);
        for (ct, climb) in [(0.008, 0.0), (0.014, 0.0), (0.01, 0.03)] {
            let a = vortex.trim(ct, 0.0, climb, &s).unwrap();
            let b = coplanar.trim(ct, 0.0, climb, &s).unwrap();
            let d = largest_difference(&a, &b);
            eprintln!("{method:?} C_T {ct} λ_c {climb}: largest difference {d:.1e}");
            assert!(d < 1e-10, "{method:?} C_T {ct} λ_c {climb}: {d:e}");
            for (x, y) in a
                .solution
                .upper_sections
                .inflow
                .iter()
                .zip(&b.solution.upper_sections.inflow)
            {
                assert!((x - y).abs() < 1e-10, "{method:?}: upper λ {x} vs {y}");
            }
        }
    }
}

/// A Ramasamy pair with tip loss `L`, wake model `W` and coupling `C`.
type Pair<L, W, C> = CoaxialRotor<f64, LinearPolar<f64>, L, W, C>;

/// The vortex pair and the one-way pair of `rotors` with wake model `wake`.
fn vortex_and_leishman<L, W>(
    [upper, lower]: [RotorModel<f64, LinearPolar<f64>, L>; 2],
    wake: W,
) -> (Pair<L, W, VortexCoupling>, Pair<L, W, LeishmanCoupling>)
where
    L: coax_bemt::traits::TipLoss<f64> + Clone,
    W: coax_bemt::traits::WakeContraction<f64> + Clone,
{
    let v = CoaxialRotor::new(upper.clone(), lower.clone(), wake.clone(), VortexCoupling, 0.78);
    let l = CoaxialRotor::new(upper, lower, wake, LeishmanCoupling, 0.78);
    (v.unwrap(), l.unwrap())
}

/// The Ramasamy rotors at 30 stations, with Prandtl's tip loss.
fn prandtl_rotors() -> [RotorModel<f64, LinearPolar<f64>, PrandtlTipLoss>; 2] {
    let base = cases::ramasamy::<f64>(30).unwrap();
    [base.upper, base.lower]
}

#[test]
fn far_apart_it_is_the_one_way_model_with_the_upper_rotor_isolated() {
    // ζ = 2e8: w = 1.25e-17, below the rounding of λ. With K_u = 1 every
    // sample falls on a station, and with F = 1 the lower rotor's slipstream
    // F λ_i,u is the one-way model's λ_u − λ_c: the same equations.
    let (vortex, leishman) = vortex_and_leishman(rotors_without_tip_loss(), ConstantContraction(1.0));
    let z = 1e8;
    for method in METHODS {
        let s = settings(method);
        for (ct, climb) in [(0.008, 0.0), (0.014, 0.0), (0.01, 0.03)] {
            let a = vortex.trim(ct, z, climb, &s).unwrap();
            let b = leishman.trim(ct, z, climb, &s).unwrap();
            let d = largest_difference(&a, &b);
            eprintln!("{method:?} C_T {ct} λ_c {climb}: largest difference {d:.1e}");
            assert!(d < 1e-10, "{method:?} C_T {ct} λ_c {climb}: {d:e}");
        }
    }
    // With Prandtl's F the upper rotor is the isolated rotor at its
    // collective, and the lower rotor meets less of its slipstream near its
    // tip than the one-way model's λ_i,u (F λ_i,u ≤ λ_i,u).
    let (vortex, leishman) = vortex_and_leishman(prandtl_rotors(), ConstantContraction(1.0));
    for method in METHODS {
        let s = settings(method);
        for (ct, climb) in [(0.008, 0.0), (0.014, 0.0), (0.01, 0.03)] {
            let a = vortex.trim(ct, z, climb, &s).unwrap();
            let theta = a.solution.upper.collective_deg.to_radians();
            let iso = vortex.upper.solve_isolated(theta, climb, &s).unwrap();
            assert!((a.solution.upper.ct - iso.performance.ct).abs() < 1e-10);
            assert!((a.solution.upper.cp - iso.performance.cp).abs() < 1e-10);
            let b = leishman.trim(ct, z, climb, &s).unwrap();
            assert!(a.solution.lower.cp < b.solution.lower.cp, "{method:?} C_T {ct}");
        }
    }
}

#[test]
fn far_apart_with_a_contracted_wake_the_upper_rotor_is_isolated() {
    // With Landgrebe's K_u the lower rotor samples the upper between its
    // stations, where the one-way model interpolates λ_u − λ_c and this one
    // T/(4λ) (equal at the stations with F = 1): equal to the
    // interpolation's order (measured 2e-5 relative in the lower rotor's
    // C_T at 30 stations), the upper rotor isolated exactly.
    let (vortex, leishman) = vortex_and_leishman(rotors_without_tip_loss(), Landgrebe::default());
    for method in METHODS {
        let s = settings(method);
        let a = vortex.trim(0.012, 1e8, 0.0, &s).unwrap();
        let b = leishman.trim(0.012, 1e8, 0.0, &s).unwrap();
        let theta = a.solution.upper.collective_deg.to_radians();
        let iso = vortex.upper.solve_isolated(theta, 0.0, &s).unwrap();
        assert!((a.solution.upper.ct - iso.performance.ct).abs() < 1e-10);
        assert!((a.solution.upper.cp - iso.performance.cp).abs() < 1e-10);
        let rel = (a.solution.lower.ct - b.solution.lower.ct).abs() / b.solution.lower.ct;
        eprintln!("{method:?}: lower C_T relative difference {rel:.1e}");
        assert!(rel < 1e-3, "{method:?}: {rel:e}");
    }
}

#[test]
fn the_lower_rotor_acts_on_the_upper_at_finite_separation() {
    // Two-way: at Z/d = 0.25 the lower rotor's induced inflow upstream
    // lowers the upper rotor's thrust at its collective below the isolated
    // rotor's (the one-way model leaves it isolated).
    let base = cases::ramasamy::<f64>(30).unwrap();
    let vortex = CoaxialRotor::new(
        base.upper.clone(),
        base.lower.clone(),
        Landgrebe::default(),
        VortexCoupling,
        0.78,
    )
    .unwrap();
    let s = SolverSettings::default();
    let th = [12f64.to_radians(), 13f64.to_radians()];
    let p = vortex.solve_at_collectives(th, 0.25, 0.0, &s).unwrap();
    let iso = base.upper.solve_isolated(th[0], 0.0, &s).unwrap();
    assert!(
        p.upper.ct < 0.999 * iso.performance.ct,
        "{} vs {}",
        p.upper.ct,
        iso.performance.ct
    );
}

#[test]
fn every_built_in_case_trims_with_the_vortex_coupling_in_both_methods() {
    // Every thrust of each built-in case, each method alone (no fallback).
    for (name, _, _) in coax_bemt::case::BUILTIN {
        let mut file = coax_bemt::case::builtin(name).unwrap();
        file.coupling.model = Some(CouplingName::Vortex);
        let case = file.build().unwrap_or_else(|e| panic!("{name}: {e}"));
        let z = case.z_over_d[0];
        for (&ct, method) in case
            .ct
            .iter()
            .flat_map(|ct| METHODS.iter().map(move |m| (ct, *m)))
        {
            let mut s = case.settings;
            s.method = method;
            let t = case
                .coaxial
                .trim(ct, z, 0.0, &s)
                .unwrap_or_else(|e| panic!("{name} C_T {ct} {method:?}: {e}"));
            let (u, l) = (&t.solution.upper, &t.solution.lower);
            assert!(
                (u.cp - l.cp).abs() < 1e-8 && (u.ct + l.ct - ct).abs() < 1e-8,
                "{name}"
            );
        }
    }
}

/// Harrington rotor 2's built-in case with `keys` added to its linear
/// airfoil table.
fn harrington2_with(keys: &str, dims: bool) -> Result<coax_bemt::case::Case, String> {
    let text = coax_bemt::case::builtin("harrington-2").unwrap().to_toml();
    let mut text = text.replace("[rotor.airfoil]\n", &format!("[rotor.airfoil]\n{keys}\n"));
    if !dims {
        text = text
            .lines()
            .filter(|l| !l.starts_with("radius_m") && !l.starts_with("tip_speed_m_s"))
            .collect::<Vec<_>>()
            .join("\n");
    }
    coax_bemt::case::CaseFile::from_toml(&text)
        .map_err(|e| e.to_string())?
        .build()
        .map_err(|e| e.to_string())
}

#[test]
fn reynolds_drag_keys_scale_the_drag_and_name_their_errors() {
    let plain = harrington2_with("", true).unwrap();
    let cp = |c: &coax_bemt::case::Case| {
        let t = c.coaxial.trim(0.004, 0.08, 0.0, &c.settings).unwrap();
        t.solution.upper.cp + t.solution.lower.cp
    };
    let base = cp(&plain);
    // n = 0 is no scaling at all.
    assert_eq!(
        cp(&harrington2_with("n = 0.0\nRe_ref = 2.0e6", true).unwrap()),
        base
    );
    // Re_ref far above every station's Re: more drag everywhere, more power.
    let scaled = cp(&harrington2_with("n = 0.2\nRe_ref = 1.0e9", true).unwrap());
    assert!(scaled > 1.05 * base, "{scaled} vs {base}");
    let e = harrington2_with("n = 0.2", true).unwrap_err();
    assert!(e.contains("Re_ref") && e.contains("needed with n"), "{e}");
    let e = harrington2_with("Re_ref = 2.0e6", true).unwrap_err();
    assert!(e.contains("airfoil.n"), "{e}");
    let e = harrington2_with("n = 0.2\nRe_ref = -1.0", true).unwrap_err();
    assert!(e.contains("Re_ref"), "{e}");
    let e = harrington2_with("n = 0.2\nRe_ref = 2.0e6", false).unwrap_err();
    assert!(e.contains("airfoil.n") && e.contains("radius_m"), "{e}");
}
