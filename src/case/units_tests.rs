//! Case files in physical units and pyBEMT's `.ini`: each conversion
//! against a hand computation, the physical and coefficient forms of one
//! case against each other, the mixed-form and missing-size errors, RPM
//! lists, and pyBEMT's keys.

use super::*;
use crate::models::{Chord, Twist};

/// A drone pair in physical units (R = 0.381 m, 3000 RPM, sea level),
/// with `operating` and `rotor` lines to add.
fn drone(rotor: &str, operating: &str) -> String {
    format!(
        r#"
        [rotor]
        blades = 2
        root_cutout = 0.15
        {rotor}
        [rotor.airfoil]
        kind = "linear"
        lift_slope = 5.73
        cd = [0.01, 0.0, 0.4]
        [operating]
        radius_m = 0.381
        density_kg_m3 = 1.225
        {operating}
        "#
    )
}

fn build(text: &str) -> Result<Case, CaseError> {
    CaseFile::from_toml(text)?.build()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn thrust_in_newtons_is_the_hand_computed_ct() {
    // Ω = 2π 3000/60 = 314.159 rad/s, ΩR = 119.6947 m/s, (ΩR)² = 14326.82;
    // ρ π R² (ΩR)² = 1.225 × 0.456037 m² × 14326.82 = 8003.604 N, so
    // C_T = 60 / 8003.604 = 0.0074966224799577.
    let case = build(&drone("chord = 0.1", "rpm = 3000\nthrust_n = 60\nz_over_d = 0.1")).unwrap();
    assert_eq!(case.ct.len(), 1);
    assert!(close(case.ct[0], 0.0074966224799576705), "{}", case.ct[0]);
    let d = case.dimensions.unwrap();
    assert!(close(d.tip_speed_m_s, 119.69468010177113));
    assert!(close(d.thrust_n(case.ct[0]), 60.0));
    // The free functions, one per conversion.
    assert!(close(omega_from_rpm(3000.0), 314.1592653589793));
    assert!(close(tip_speed_from_rpm(3000.0, 0.381), 119.69468010177113));
    assert!(close(thrust_coefficient(60.0, &d), 0.0074966224799576705));
}

#[test]
fn separation_and_chord_in_metres_are_by_the_radius() {
    // Z/d = 0.1 m / (2 × 0.381 m) = 0.131234; c/R = 0.045 / 0.381 = 0.118110.
    let case = build(&drone(
        "chord_m = 0.045",
        "rpm = 3000\nct = 0.0075\nseparation_m = [0.1, 0.2]",
    ))
    .unwrap();
    assert!(close(case.z_over_d[0], 0.13123359580052493));
    assert!(close(case.z_over_d[1], 0.26246719160104987));
    match &case.coaxial.upper.geometry().spec().chord {
        Chord::Constant(c) => assert!(close(*c, 0.11811023622047244), "{c}"),
        other => panic!("{other:?}"),
    }
    // Linear and tabulated: 0.05 → 0.03 m, and radii 0.1, 0.3 m.
    let case = build(&drone(
        "[upper]\nchord_m = { root_m = 0.05, tip_m = 0.03 }\n[lower]\nchord_m = { r_m = [0.1, 0.3], c_m = [0.04, 0.02] }",
        "rpm = 3000\nct = 0.0075\nz_over_d = 0.1",
    ))
    .unwrap();
    match &case.coaxial.upper.geometry().spec().chord {
        Chord::Linear { root, tip } => {
            assert!(close(*root, 0.13123359580052493) && close(*tip, 0.07874015748031496));
        }
        other => panic!("{other:?}"),
    }
    match &case.coaxial.lower.geometry().spec().chord {
        Chord::Table { r, chord } => {
            assert!(close(r[0], 0.26246719160104987) && close(r[1], 0.7874015748031495));
            assert!(close(chord[0], 0.10498687664041995) && close(chord[1], 0.05249343832020997));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_pitch_table_is_the_blade_at_fixed_pitch_and_the_shape_in_a_trim() {
    // 20° at 0.0762 m (r/R = 0.2) to 8° at the tip: at 0.75 R,
    // 20 − 12 (0.75 − 0.2)/0.8 = 11.75°.
    let table = "pitch_deg = { r_m = [0.0762, 0.381], deg = [20, 8] }\nchord = 0.1";
    let fixed =
        build(&(drone(table, "rpm = 3000\nz_over_d = 0.1") + "[trim]\nmode = \"collectives\"\n")).unwrap();
    let expected = 11.75_f64.to_radians();
    match fixed.trim {
        TrimMode::Collectives([u, l]) => assert!(close(u, expected) && close(l, expected), "{u} {l}"),
        other => panic!("{other:?}"),
    }
    match &fixed.coaxial.upper.geometry().spec().twist {
        Twist::Table { r, deg } => {
            assert!(close(r[0], 0.2) && close(r[1], 1.0));
            assert_eq!(deg, &vec![20.0, 8.0]);
        }
        other => panic!("{other:?}"),
    }
    // In a trim mode the same table is the blade's shape: the trim's
    // collective (pitch at 0.75 R) is the table's 11.75° plus an offset.
    let trimmed = build(&drone(table, "rpm = 3000\nthrust_n = 60\nz_over_d = 0.1")).unwrap();
    assert!(matches!(trimmed.trim, TrimMode::Trim(_)));
    let p = trimmed.point(trimmed.ct[0], 0.1).unwrap();
    let total = p.solution.upper.ct + p.solution.lower.ct;
    assert!((total - trimmed.ct[0]).abs() < 1e-8, "{total} {}", trimmed.ct[0]);
    // At the trimmed collectives, the fixed-pitch form reproduces the point.
    let offset = [
        p.solution.upper.collective_deg - 11.75,
        p.solution.lower.collective_deg - 11.75,
    ];
    let shifted = format!(
        "[upper]\npitch_deg = {{ r_m = [0.0762, 0.381], deg = [{}, {}] }}\n[lower]\npitch_deg = {{ r_m = [0.0762, 0.381], deg = [{}, {}] }}\n",
        20.0 + offset[0],
        8.0 + offset[0],
        20.0 + offset[1],
        8.0 + offset[1]
    );
    let again = build(
        &(drone("chord = 0.1", "rpm = 3000\nz_over_d = 0.1") + &shifted + "[trim]\nmode = \"collectives\"\n"),
    )
    .unwrap()
    .point(0.0, 0.1)
    .unwrap();
    let t = p.solution.upper.ct + p.solution.lower.ct;
    let t_again = again.solution.upper.ct + again.solution.lower.ct;
    assert!((t - t_again).abs() < 1e-9 * t, "{t} {t_again}");
}

#[test]
fn physical_and_coefficient_forms_give_identical_outputs() {
    // R = 0.5 m makes every length exact: c/R = 2 c, r/R = 2 r, Z/d = z.
    let physical = r#"
        [rotor]
        blades = 2
        root_cutout = 0.2
        chord_m = { root_m = 0.05, tip_m = 0.03 }
        pitch_deg = { r_m = [0.1, 0.5], deg = [20, 8] }
        [rotor.airfoil]
        kind = "linear"
        lift_slope = 5.73
        cd = [0.01, 0.0, 0.4]
        [operating]
        diameter_m = 1.0
        rpm = 3000
        thrust_n = 60
        separation_m = 0.2
    "#;
    let p = build(physical).unwrap();
    // C_T = 60 / (1.225 π 0.25 (2π 50 × 0.5)²) = 60 / 23868.43 = 0.0025137.
    let ct = 60.0 / (1.225 * std::f64::consts::PI * 0.25 * (std::f64::consts::PI * 50.0).powi(2));
    assert!(close(p.ct[0], ct), "{} {ct}", p.ct[0]);
    let coefficient = format!(
        r#"
        [rotor]
        blades = 2
        root_cutout = 0.2
        chord = {{ root = 0.1, tip = 0.06 }}
        twist_deg = {{ r = [0.2, 1.0], deg = [20, 8] }}
        [rotor.airfoil]
        kind = "linear"
        lift_slope = 5.73
        cd = [0.01, 0.0, 0.4]
        [operating]
        diameter_m = 1.0
        rpm = 3000
        ct = {}
        z_over_d = 0.2
    "#,
        p.ct[0]
    );
    let c = build(&coefficient).unwrap();
    assert_eq!(p.z_over_d, c.z_over_d);
    assert_eq!(p.coaxial.upper.geometry(), c.coaxial.upper.geometry());
    // Debug prints every float exactly: equal text, equal bits.
    let point = |case: &Case| format!("{:?}", case.point(case.ct[0], case.z_over_d[0]).unwrap());
    assert_eq!(point(&p), point(&c));
}

#[test]
fn one_quantity_both_ways_is_refused_naming_both_keys() {
    let cases = [
        (
            drone(
                "chord = 0.1\nchord_m = 0.04",
                "rpm = 3000\nct = 0.01\nz_over_d = 0.1",
            ),
            "rotor.chord",
            "rotor.chord_m",
        ),
        (
            drone(
                "chord = 0.1\n[upper]\ntwist_deg = -8\npitch_deg = { r = [0.2, 1], deg = [20, 8] }",
                "",
            )
            .replace(
                "[operating]",
                "[operating]\nrpm = 3000\nct = 0.01\nz_over_d = 0.1",
            ),
            "upper.twist_deg",
            "upper.pitch_deg",
        ),
        (
            drone(
                "chord = 0.1",
                "rpm = 3000\nct = 0.01\nthrust_n = 60\nz_over_d = 0.1",
            ),
            "operating.ct",
            "operating.thrust_n",
        ),
        (
            drone(
                "chord = 0.1",
                "rpm = 3000\nct = 0.01\nz_over_d = 0.1\nseparation_m = 0.1",
            ),
            "operating.z_over_d",
            "operating.separation_m",
        ),
        (
            drone(
                "chord = 0.1\npitch_deg = { r = [0.2, 1], deg = [20, 8] }",
                "rpm = 3000\nz_over_d = 0.1",
            ) + "[trim]\nmode = \"collectives\"\ncollectives_deg = [10, 10]\n",
            "trim.collectives_deg",
            "rotor.pitch_deg",
        ),
    ];
    for (text, a, b) in cases {
        match build(&text) {
            Err(CaseError::BothForms { first, second }) => {
                assert_eq!((first.as_str(), second.as_str()), (a, b));
                let m = CaseError::BothForms { first, second }.to_string();
                assert!(m.contains(a) && m.contains(b), "{m}");
            }
            other => panic!("{a} and {b}: {other:?}"),
        }
    }
    // Overriding one form in [lower] with the other is not a mix.
    let case = build(&drone(
        "chord = 0.1\n[lower]\nchord_m = 0.0381",
        "rpm = 3000\nct = 0.01\nz_over_d = 0.1",
    ))
    .unwrap();
    assert_eq!(case.coaxial.upper.geometry().spec().chord, Chord::Constant(0.1));
    match case.coaxial.lower.geometry().spec().chord {
        Chord::Constant(c) => assert!(close(c, 0.1)),
        ref other => panic!("{other:?}"),
    }
}

#[test]
fn keys_in_metres_or_newtons_without_a_size_or_speed_are_named() {
    let no_size = |rotor: &str, op: &str| {
        let text = drone(rotor, op).replace("radius_m = 0.381\n", "");
        build(&text).unwrap_err().to_string()
    };
    let m = no_size("chord_m = 0.045", "ct = 0.01\nz_over_d = 0.1");
    assert!(m.contains("upper.chord_m") && m.contains("radius_m"), "{m}");
    let m = no_size("chord = 0.1", "ct = 0.01\nseparation_m = 0.1");
    assert!(
        m.contains("operating.separation_m") && m.contains("radius_m"),
        "{m}"
    );
    let m = no_size("chord = 0.1", "thrust_n = 60\nz_over_d = 0.1");
    assert!(m.contains("operating.thrust_n") && m.contains("radius_m"), "{m}");
    let m = no_size(
        "chord = 0.1\npitch_deg = { r_m = [0.1, 0.3], deg = [20, 8] }",
        "ct = 0.01\nz_over_d = 0.1",
    );
    assert!(m.contains("upper.pitch_deg.r_m"), "{m}");
    // A size without a speed: the existing rule names the speed.
    let m = build(&drone("chord = 0.1", "thrust_n = 60\nz_over_d = 0.1"))
        .unwrap_err()
        .to_string();
    assert!(m.contains("operating.tip_speed_m_s") && m.contains("rpm"), "{m}");
    // Neither thrust form, in a trim mode.
    let m = build(&drone("chord = 0.1", "rpm = 3000\nz_over_d = 0.1"))
        .unwrap_err()
        .to_string();
    assert!(m.contains("operating.ct") && m.contains("thrust_n"), "{m}");
}

#[test]
fn an_rpm_list_is_one_case_per_speed() {
    let text = drone(
        "chord = 0.1",
        "rpm = [2500, 3000, 3500]\nthrust_n = 60\nz_over_d = [0.1, 0.2]",
    );
    let file = CaseFile::from_toml(&text).unwrap();
    // The list as a whole is not one case.
    let m = file.build().unwrap_err().to_string();
    assert!(m.contains("operating.rpm") && m.contains("3 speeds"), "{m}");
    let cases = build_each_rpm(&file, None).unwrap();
    assert_eq!(cases.len(), 3);
    // 60 N at each speed: C_T = 60 / (ρ π R² (2π rpm/60 · R)²), by hand
    // 0.0107951 at 2500, 0.0074966 at 3000, 0.0055077 at 3500 RPM.
    for (c, (rpm, ct)) in cases.iter().zip([
        (2500.0, 0.010795136371139047),
        (3000.0, 0.0074966224799576705),
        (3500.0, 0.005507722638336249),
    ]) {
        assert!(close(c.ct[0], ct), "{rpm}: {}", c.ct[0]);
        assert!(close(c.dimensions.unwrap().rpm(), rpm));
        assert_eq!(c.name, format!("case at {rpm} RPM"));
        assert_eq!(c.z_over_d.len(), 2);
    }
    assert_eq!(file.at_first_rpm().operating.rpm, Some(OneOrMany::One(2500.0)));
    assert_eq!(
        file.at_rpm(4000.0)
            .build()
            .unwrap()
            .dimensions
            .unwrap()
            .rpm()
            .round(),
        4000.0
    );
    // One speed is one case, as before.
    let one = CaseFile::from_toml(&drone("chord = 0.1", "rpm = 3000\nct = 0.01\nz_over_d = 0.1")).unwrap();
    assert_eq!(one.each_rpm(), vec![one.clone()]);
}

#[test]
fn the_coefficient_forms_are_unchanged() {
    for (name, _, _) in BUILTIN {
        let file = builtin(name).unwrap();
        let again = CaseFile::from_toml(&file.to_toml()).unwrap();
        assert_eq!(file, again);
        assert_eq!(file.each_rpm(), vec![file.clone()]);
        file.build().unwrap();
    }
}
