//! Case files that name polar files: one table, sections by radius, and
//! tables by Reynolds number.

use coax_bemt::case::{CaseError, CaseFile};
use coax_bemt::traits::Polar;

use crate::common::temp;

fn data(f: &str) -> String {
    format!("{}/validation/data/{f}", env!("CARGO_MANIFEST_DIR"))
}

fn case_with(airfoil: &str, operating_extra: &str) -> String {
    format!(
        r#"
[rotor]
blades = 2
root_cutout = 0.2
chord = 0.12
stations = 30
[rotor.airfoil]
{airfoil}
[operating]
ct = 0.006
z_over_d = 0.1
{operating_extra}
"#
    )
}

#[test]
fn one_table_and_sections_by_radius() {
    let text = case_with(
        &format!(
            "kind = \"table\"\nfile = \"{}\"\ncd_add = 0.002",
            data("airfoils/naca0012v2.txt")
        ),
        "",
    );
    let case = CaseFile::from_toml(&text).unwrap().build().unwrap();
    let p = case.point(0.006, 0.1).unwrap();
    assert!((p.solution.upper.cp - p.solution.lower.cp).abs() < 1e-8);
    let text = case_with(
        &format!(
            "kind = \"sections\"\nsections = [{{ r_from = 0.0, file = \"{}\" }}, {{ r_from = 0.75, file = \"{}\" }}]",
            data("tmotor28/GOE_450.dat"),
            data("tmotor28/GOE_408.dat")
        ),
        "",
    );
    let case = CaseFile::from_toml(&text).unwrap().build().unwrap();
    let u = &case.coaxial.upper;
    let grid = u.grid();
    for (i, r) in grid.r.iter().enumerate() {
        assert_eq!(u.station_polars()[i], usize::from(*r >= 0.75));
    }
    assert!(case.point(0.006, 0.1).is_ok());
}

#[test]
fn tables_by_reynolds_number_are_resolved_per_station() {
    let airfoil = format!(
        "kind = \"reynolds\"\nfiles = [\"{}\", \"{}\"]\nreynolds = [1e5, 1e6]",
        data("tmotor28/GOE_450.dat"),
        data("tmotor28/NACA_4412.dat")
    );
    // Without dimensions there is no Reynolds number.
    let e = CaseFile::from_toml(&case_with(&airfoil, ""))
        .unwrap()
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("airfoil.reynolds"), "{e}");
    // R = 1 m, ΩR = 50 m/s, c = 0.12 m: Re = ρ ΩR r c / μ from 8e4 to 4e5.
    let case = CaseFile::from_toml(&case_with(&airfoil, "radius_m = 1.0\ntip_speed_m_s = 50.0"))
        .unwrap()
        .build()
        .unwrap();
    let u = &case.coaxial.upper;
    assert_eq!(u.polars().len(), 30, "one polar per station");
    // The tip station's polar sits between the two tables (ln-Re weight),
    // exactly so at a tabulated angle (5°, a row of both files).
    let re_tip = 1.225 * 50.0 * u.grid().r[29] * 0.12 / 1.81e-5;
    let w = (re_tip.ln() - 1e5_f64.ln()) / (1e6_f64.ln() - 1e5_f64.ln());
    let a = coax_bemt::models::TabulatedPolar::<f64>::parse(
        &std::fs::read_to_string(data("tmotor28/GOE_450.dat")).unwrap(),
    )
    .unwrap();
    let b = coax_bemt::models::TabulatedPolar::<f64>::parse(
        &std::fs::read_to_string(data("tmotor28/NACA_4412.dat")).unwrap(),
    )
    .unwrap();
    let x = 5f64.to_radians();
    let expect = (1.0 - w) * a.cl(x) + w * b.cl(x);
    assert!((u.polar_at(29).cl(x) - expect).abs() < 1e-12);
    assert!(case.point(0.006, 0.1).is_ok());
}

#[test]
fn a_missing_or_broken_polar_file_is_an_error() {
    let e = CaseFile::from_toml(&case_with("kind = \"table\"\nfile = \"/no/such/polar.dat\"", ""))
        .unwrap()
        .build()
        .unwrap_err();
    assert!(matches!(e, CaseError::Io { .. }), "{e}");
    let dir = temp::TempDir::new("polar");
    let bad = dir.join("bad.dat");
    std::fs::write(&bad, "name\n0\n0\n0 0 0.01\n1 x 0.01\n").unwrap();
    let e = CaseFile::from_toml(&case_with(
        &format!("kind = \"table\"\nfile = \"{}\"", bad.display()),
        "",
    ))
    .unwrap()
    .build()
    .unwrap_err();
    assert!(e.to_string().contains("line 5"), "{e}");
}
