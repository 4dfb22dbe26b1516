//! pyBEMT's `.ini` case files: the published T-Motor pair read as a case,
//! and every key the tool does not read refused by name.

use super::*;
use std::path::Path;

const TMOTOR_INI: &str = include_str!("../../validation/data/tmotor28/tmotor28_coaxial.ini");

/// The file with `\n` line ends (it is written with `\r\n`), for editing.
fn tmotor_ini() -> String {
    TMOTOR_INI.replace("\r\n", "\n")
}

fn tmotor_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/validation/data/tmotor28"))
}

/// The pyBEMT error's key, or a panic showing what came instead.
fn ini_error_key(text: &str) -> (String, String) {
    match from_pybemt_ini(text, Some(tmotor_dir())).and_then(|f| f.build_in(Some(tmotor_dir()))) {
        Err(CaseError::PyBemt { key, problem }) => (key, problem),
        Err(other) => panic!("{other}"),
        Ok(_) => panic!("the case built"),
    }
}

#[test]
fn the_tmotor_ini_reads_as_its_published_geometry() {
    let file = from_pybemt_ini(TMOTOR_INI, Some(tmotor_dir())).unwrap();
    let op = &file.operating;
    assert_eq!(op.rpm, Some(OneOrMany::One(2200.0)));
    assert_eq!(op.diameter_m, Some(0.7112));
    assert_eq!(op.separation_m, Some(OneOrMany::One(0.115)));
    assert_eq!(
        (op.density_kg_m3, op.viscosity_pa_s),
        (Some(1.225), Some(1.81e-5))
    );
    assert_eq!(op.climb_ratio, None);
    assert_eq!(
        file.trim.as_ref().and_then(|t| t.mode),
        Some(TrimModeName::Collectives)
    );
    let upper = file.upper.as_ref().unwrap();
    assert_eq!(upper.blades, Some(2));
    // Hub 0.07 m of R = 0.3556 m.
    assert!((upper.root_cutout.unwrap() - 0.07 / 0.3556).abs() < 1e-15);
    match &upper.airfoil {
        Some(AirfoilInput::Sections { sections }) => {
            let files: Vec<&str> = sections.iter().map(|s| s.file.as_str()).collect();
            assert_eq!(files, ["GOE_450.dat", "GOE_408.dat"]);
            // GOE 408 from midway between 0.24892 and 0.28448 m: 0.75 R.
            assert!((sections[1].r_from - 0.75).abs() < 1e-15);
        }
        other => panic!("{other:?}"),
    }
    let case = file.build_in(Some(tmotor_dir())).unwrap();
    // Fixed pitch: both blades at the table's 0.75 R pitch, 7.8° (midway
    // between 8.4° at 0.7 R and 7.2° at 0.8 R).
    match case.trim {
        TrimMode::Collectives([u, l]) => {
            assert!((u.to_degrees() - 7.8).abs() < 1e-12 && (l.to_degrees() - 7.8).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    assert!((case.z_over_d[0] - 0.115 / 0.7112).abs() < 1e-15);
}

#[test]
fn each_rotor_keeps_its_own_speed_from_rpm2() {
    let file = from_pybemt_ini(&TMOTOR_INI.replace("rpm2 = 2200.0", "rpm2 = 2222.0"), None).unwrap();
    assert_eq!(file.operating.rpm_lower, Some(OneOrMany::One(2222.0)));
    let case = file.build_in(Some(tmotor_dir())).unwrap();
    assert!((case.coaxial.speed_ratio() - 2222.0 / 2200.0).abs() < 1e-15);
    let (key, problem) = ini_error_key(&TMOTOR_INI.replace("rpm2 = 2200.0", "rpm2 = -5"));
    assert_eq!(key, "[case] rpm2");
    assert!(problem.contains("> 0"), "{problem}");
}

#[test]
fn keys_the_tool_does_not_read_are_named() {
    let cases = [
        (
            tmotor_ini().replace("nblades = 2\n", "nblades = 2\ndr = 0.03\n"),
            "[rotor] dr",
        ),
        (
            tmotor_ini().replace("v_inf = 0.0", "v_inf = 0.0\nfoo = 1"),
            "[case] foo",
        ),
        (
            tmotor_ini().replace("mu=1.81e-5", "mu=1.81e-5\nnu=1.5e-5"),
            "[fluid] nu",
        ),
        (tmotor_ini() + "\n[solver]\nCs = 0.6\n", "[solver] cs"),
        (tmotor_ini() + "\n[turbine]\nnblades = 3\n", "[turbine]"),
        (tmotor_ini() + "\n[extra]\n", "[extra]"),
        (
            tmotor_ini().replace("coaxial = True", "coaxial = False"),
            "[case] coaxial",
        ),
        (tmotor_ini().replace("dz = 0.115\n", ""), "[case] dz"),
        (tmotor_ini().replace("rho=1.225\n", ""), "[fluid] rho"),
        (tmotor_ini().replacen("6.7\n", "6.7 6.5\n", 1), "[rotor] pitch"),
        (
            tmotor_ini().replacen("chord  = 0.031", "chord  = 0.0x1", 1),
            "[rotor] chord",
        ),
        (tmotor_ini().replace("v_inf = 0.0", "v_inf = -1"), "[case] v_inf"),
    ];
    for (text, expected) in cases {
        let (key, problem) = ini_error_key(&text);
        assert!(key.starts_with(expected), "{expected}: {key}: {problem}");
        assert!(!problem.is_empty());
    }
    // A repeated key names its line.
    let (key, problem) = ini_error_key(&tmotor_ini().replace("rpm = 2200.0", "rpm = 2200.0\nrpm = 2300"));
    assert_eq!((key.as_str(), problem.as_str()), ("[case] rpm", "given twice"));
}

#[test]
fn climb_speed_twist_and_continued_lines_are_read() {
    // v_inf = 2 m/s at ΩR = 2π 2200/60 × 0.3556 = 81.924 m/s: λ_c = 0.0244128.
    let text = TMOTOR_INI
        .replace("v_inf = 0.0", "v_inf = 2.0\ntwist = 1.5")
        .replacen("radius = 0.03556 0.07112", "radius = 0.03556\n    0.07112", 1);
    let file = from_pybemt_ini(&text, Some(tmotor_dir())).unwrap();
    let lambda = file.operating.climb_ratio.unwrap();
    assert!((lambda - 0.024412763537973513).abs() < 1e-12, "{lambda}");
    let case = file.build_in(Some(tmotor_dir())).unwrap();
    match case.trim {
        TrimMode::Collectives([u, l]) => {
            assert!((u.to_degrees() - 9.3).abs() < 1e-12, "{}", u.to_degrees());
            assert!((l.to_degrees() - 7.8).abs() < 1e-12, "{}", l.to_degrees());
        }
        other => panic!("{other:?}"),
    }
}
