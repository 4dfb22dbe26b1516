//! Case files: the built-ins, overrides, round trips and error messages.

use super::*;

#[test]
fn builtins_parse_and_build() {
    for (name, _, _) in BUILTIN {
        let case = builtin(name).unwrap().build().unwrap();
        assert!(!case.ct.is_empty() && !case.z_over_d.is_empty(), "{name}");
    }
}

#[test]
fn builtin_ramasamy_is_the_library_case() {
    let case = builtin("ramasamy").unwrap().build().unwrap();
    let lib = crate::cases::ramasamy::<f64>(50).unwrap();
    assert_eq!(case.coaxial.upper.geometry(), lib.upper.geometry());
    assert_eq!(case.coaxial.lower.solidity(), lib.lower.solidity());
}

#[test]
fn round_trip_through_toml() {
    let file = builtin("harrington-1").unwrap();
    let again = CaseFile::from_toml(&file.to_toml()).unwrap();
    assert_eq!(file, again);
}

#[test]
fn upper_and_lower_override_rotor() {
    let text = r#"
        [rotor]
        blades = 3
        root_cutout = 0.2
        chord = 0.08
        [rotor.airfoil]
        kind = "linear"
        lift_slope = 5.73
        cd = [0.01, 0.0, 0.0]
        [lower]
        blades = 4
        chord = { root = 0.1, tip = 0.05 }
        [operating]
        ct = 0.01
        z_over_d = [0.1, 0.2]
    "#;
    let case = CaseFile::from_toml(text).unwrap().build().unwrap();
    assert_eq!(case.coaxial.upper.geometry().blades(), 3);
    assert_eq!(case.coaxial.lower.geometry().blades(), 4);
    assert_eq!(case.z_over_d, vec![0.1, 0.2]);
}

#[test]
fn errors_name_line_key_and_range() {
    let e = CaseFile::from_toml("[rotor]\nblade = 3\n[operating]\nct = 0.01\nz_over_d = 0.1\n").unwrap_err();
    let m = e.to_string();
    assert!(m.contains("line 2") && m.contains("blade"), "{m}");
    let text = builtin("ramasamy")
        .unwrap()
        .to_toml()
        .replace("root_cutout = 0.191", "root_cutout = 1.5");
    let m = CaseFile::from_toml(&text)
        .unwrap()
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("upper.root_cutout") && m.contains("[0, tip_radius"),
        "{m}"
    );
    let m = CaseFile::from_toml("[operating]\nct = 0.01\nz_over_d = 0.1\n")
        .unwrap()
        .build()
        .unwrap_err()
        .to_string();
    assert!(m.contains("upper.chord") && m.contains("missing"), "{m}");
    // The case file applies the solver's own thrust range (C_T,req ≥ 1e-6).
    let mut file = builtin("ramasamy").unwrap();
    file.operating.ct = Some(OneOrMany::Many(vec![0.014, 1e-7]));
    let m = file.build().unwrap_err().to_string();
    assert!(m.contains("operating.ct[1]") && m.contains("≥ 0.000001"), "{m}");
}

#[test]
fn newton_tolerance_and_cap_reach_the_settings_and_bad_ones_are_named() {
    let with = |extra: &str| {
        let text = builtin("ramasamy").unwrap().to_toml() + "\n[solver]\n" + extra;
        CaseFile::from_toml(&text).unwrap().build()
    };
    let case = with("newton_tolerance = 1e-13\nnewton_max_iterations = 7\n").unwrap();
    assert_eq!(case.settings.newton.tolerance, 1e-13);
    assert_eq!(case.settings.newton.max_iterations, 7);
    let defaults = with("").unwrap().settings.newton;
    assert_eq!(defaults, crate::trim::Newton::default());
    for (bad, says) in [
        ("newton_tolerance = 0.0", "must be > 0"),
        ("newton_tolerance = -1e-12", "must be > 0"),
        ("newton_tolerance = 1e-3", "at most 1e-6"),
        ("newton_tolerance = nan", "finite"),
    ] {
        let m = with(bad).unwrap_err().to_string();
        assert!(
            m.contains("solver.newton_tolerance") && m.contains(says),
            "{bad}: {m}"
        );
    }
}
