//! Every rejected input names its field (and never panics).

use coax_bemt::inflow::PaperCoupling;
use coax_bemt::models::{Chord, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, Twist};
use coax_bemt::wake::{ConstantContraction, Landgrebe};
use coax_bemt::{CoaxialRotor, InputError, SolveError, SolverSettings, cases};

fn field_of(e: SolveError) -> String {
    match e {
        SolveError::Input(InputError { field, .. }) => field,
        other => panic!("expected an input error, got {other}"),
    }
}

fn spec() -> RotorSpec<f64> {
    cases::ramasamy_geometry(20)
}

#[test]
fn geometry_errors_name_the_field() {
    let cases: Vec<(RotorSpec<f64>, &str)> = vec![
        (RotorSpec { blades: 0, ..spec() }, "blades"),
        (
            RotorSpec {
                root_cutout: -0.01,
                ..spec()
            },
            "root_cutout",
        ),
        (
            RotorSpec {
                root_cutout: 1.2,
                ..spec()
            },
            "root_cutout",
        ),
        (
            RotorSpec {
                root_cutout: f64::NAN,
                ..spec()
            },
            "root_cutout",
        ),
        (
            RotorSpec {
                tip_radius: 0.0,
                ..spec()
            },
            "tip_radius",
        ),
        (
            RotorSpec {
                chord: Chord::Constant(0.0),
                ..spec()
            },
            "chord",
        ),
        (
            RotorSpec {
                chord: Chord::Constant(f64::INFINITY),
                ..spec()
            },
            "chord",
        ),
        (
            RotorSpec {
                chord: Chord::Linear {
                    root: -0.1,
                    tip: 0.05,
                },
                ..spec()
            },
            "chord.root",
        ),
        (
            RotorSpec {
                stations: 1,
                ..spec()
            },
            "stations",
        ),
        (
            RotorSpec {
                stations: 0,
                ..spec()
            },
            "stations",
        ),
        (
            RotorSpec {
                twist: Twist::Linear(f64::NAN),
                ..spec()
            },
            "twist",
        ),
        (
            RotorSpec {
                twist: Twist::Table {
                    r: vec![0.2],
                    deg: vec![0.0],
                },
                ..spec()
            },
            "twist.r",
        ),
        (
            RotorSpec {
                twist: Twist::Table {
                    r: vec![0.2, 0.9],
                    deg: vec![0.0],
                },
                ..spec()
            },
            "twist.deg",
        ),
        (
            RotorSpec {
                chord: Chord::Table {
                    r: vec![0.5, 0.2],
                    chord: vec![0.1, 0.1],
                },
                ..spec()
            },
            "chord.r",
        ),
        (
            RotorSpec {
                chord: Chord::Linear {
                    root: 0.1,
                    tip: f64::NAN,
                },
                ..spec()
            },
            "chord.tip",
        ),
    ];
    for (s, field) in cases {
        let e = RotorGeometry::new(s).unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert!(!e.problem.is_empty());
    }
}

#[test]
fn table_chords_must_be_positive() {
    let s = RotorSpec {
        chord: Chord::Table {
            r: vec![0.2, 1.0],
            chord: vec![0.1, 0.1],
        },
        ..spec()
    };
    assert!(RotorGeometry::new(s).is_ok());
    let s = RotorSpec {
        chord: Chord::Table {
            r: vec![0.2, 1.0],
            chord: vec![0.1, -0.1],
        },
        ..spec()
    };
    assert_eq!(RotorGeometry::new(s).unwrap_err().field, "chord.chord[1]");
}

#[test]
fn operating_point_errors_name_the_field() {
    let pair = cases::ramasamy::<f64>(20).unwrap();
    let s = SolverSettings::default();
    assert_eq!(field_of(pair.trim(-0.01, 0.1, 0.0, &s).unwrap_err()), "ct");
    assert_eq!(field_of(pair.trim(0.0, 0.1, 0.0, &s).unwrap_err()), "ct");
    assert_eq!(field_of(pair.trim(f64::NAN, 0.1, 0.0, &s).unwrap_err()), "ct");
    assert_eq!(
        field_of(pair.trim(0.01, f64::INFINITY, 0.0, &s).unwrap_err()),
        "z_over_d"
    );
    assert_eq!(field_of(pair.trim(0.01, -0.1, 0.0, &s).unwrap_err()), "z_over_d");
    assert_eq!(
        field_of(pair.trim(0.01, 0.1, f64::NAN, &s).unwrap_err()),
        "climb_ratio"
    );
    assert_eq!(
        field_of(pair.trim(0.01, 0.1, -0.01, &s).unwrap_err()),
        "climb_ratio"
    );
    assert_eq!(
        field_of(pair.sweep(0.01, 0.0, &[0.1, f64::NAN], &s).unwrap_err()),
        "z_over_d[1]"
    );
    assert_eq!(
        field_of(
            pair.solve_at_collectives([f64::NAN, 0.1], 0.1, 0.0, &s)
                .unwrap_err()
        ),
        "collective_upper"
    );
    assert_eq!(
        field_of(pair.solve_at_collectives([0.1, 2.0], 0.1, 0.0, &s).unwrap_err()),
        "collective_lower"
    );
    assert_eq!(
        field_of(pair.upper.trim_isolated(-0.005, 0.0, &s).unwrap_err()),
        "ct"
    );
    assert_eq!(
        field_of(pair.upper.solve_isolated(f64::NAN, 0.0, &s).unwrap_err()),
        "collective"
    );
}

#[test]
fn model_errors_name_the_field() {
    assert_eq!(
        LinearPolar::new(f64::NAN, [0.01, 0.0, 0.0]).unwrap_err().field,
        "lift_slope"
    );
    assert_eq!(
        LinearPolar::new(-5.7, [0.01, 0.0, 0.0]).unwrap_err().field,
        "lift_slope"
    );
    assert_eq!(
        LinearPolar::new(5.7, [0.01, f64::INFINITY, 0.0])
            .unwrap_err()
            .field,
        "cd[1]"
    );
    assert_eq!(
        ConstantContraction::new(0.0).unwrap_err().field,
        "coupling.wake.constant"
    );
    let c = PaperCoupling {
        lower_on_upper: f64::NAN,
        ..PaperCoupling::default()
    };
    assert_eq!(c.validate().unwrap_err().field, "coupling.a");
    let rotor = || {
        RotorModel::new(
            RotorGeometry::new(spec()).unwrap(),
            cases::ramasamy_polar(),
            PrandtlTipLoss,
        )
    };
    let e = CoaxialRotor::new(
        rotor(),
        rotor(),
        Landgrebe::default(),
        PaperCoupling::default(),
        f64::NAN,
    )
    .unwrap_err();
    assert_eq!(e.field, "coupling.kt");
}

#[test]
fn errors_read_as_sentences() {
    let e = RotorGeometry::new(RotorSpec {
        root_cutout: 1.5,
        ..spec()
    })
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "root_cutout: must lie in [0, tip_radius = 1), got 1.5"
    );
}
