//! Continuity of the coupled models in separation, lower tip radius and
//! grid (the upper wake's edge K_u r_tip,u against the lower stations):
//! the cases, sweeps and the jump detector shared by `tests/it/continuity.rs`
//! and `examples/continuity_baseline.rs` (`crate::common::continuity` here,
//! `#[path = "../tests/it/common/continuity.rs"] mod continuity;` there).
//!
//! The wake edge is chosen through the case file's text, `[coupling]
//! wake_edge = "area" | "midpoint"`.

#![allow(dead_code)]

use coax_bemt::case::{BUILTIN, Case, CaseFile};

/// Whether the case file has `[coupling] wake_edge` (it has).
pub const WAKE_EDGE_KEY: bool = true;

/// Every coupling model of the case file (`[coupling] model`).
pub const MODELS: [&str; 6] = [
    "paper",
    "leishman",
    "independent",
    "coplanar",
    "vortex",
    "biot-savart",
];

/// The edge of the upper wake a case asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// No `wake_edge` key: the library's default.
    Default,
    /// `wake_edge = "area"`: the continuous, area-weighted edge.
    Area,
    /// `wake_edge = "midpoint"`: the step at each lower station midpoint
    /// (today's model, byte for byte).
    Midpoint,
}

impl Edge {
    /// The edge the environment asks for: `COAX_BEMT_TEST_WAKE_EDGE` =
    /// `area` or `midpoint`; unset or empty, the default edge.
    pub fn from_env() -> Edge {
        match std::env::var("COAX_BEMT_TEST_WAKE_EDGE").as_deref() {
            Err(_) | Ok("") => Edge::Default,
            Ok("area") => Edge::Area,
            Ok("midpoint") => Edge::Midpoint,
            Ok(other) => panic!("COAX_BEMT_TEST_WAKE_EDGE = {other:?}: give area or midpoint"),
        }
    }

    /// The key's line in `[coupling]`, if any.
    fn key(self) -> Option<&'static str> {
        match (self, WAKE_EDGE_KEY) {
            (Edge::Default, _) => None,
            (Edge::Area, true) => Some("wake_edge = \"area\""),
            (Edge::Midpoint, true) => Some("wake_edge = \"midpoint\""),
            // Today's parser rejects the key, and today's edge is the
            // midpoint edge.
            (Edge::Midpoint, false) => None,
            (Edge::Area, false) => panic!(
                "wake_edge = \"area\" needs the case key [coupling] wake_edge \
                 (set WAKE_EDGE_KEY in tests/it/common/continuity.rs once it exists)"
            ),
        }
    }
}

/// How a case differs from the built-in `ramasamy`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variant {
    /// `[coupling] model`.
    pub model: &'static str,
    /// The wake edge.
    pub edge: Edge,
    /// Stations per rotor (`[rotor] stations`).
    pub stations: usize,
    /// `[lower] tip_radius`, if set.
    pub lower_tip: Option<f64>,
}

impl Variant {
    /// The built-in case (50 stations) with coupling `model` and `edge`.
    pub fn new(model: &'static str, edge: Edge) -> Self {
        Self {
            model,
            edge,
            stations: 50,
            lower_tip: None,
        }
    }

    /// With `n` stations per rotor.
    pub fn stations(self, n: usize) -> Self {
        Self { stations: n, ..self }
    }

    /// With the lower rotor's tip radius `r` (by the upper's).
    pub fn lower_tip(self, r: f64) -> Self {
        Self {
            lower_tip: Some(r),
            ..self
        }
    }

    /// The case file's text: `ramasamy`'s with these keys.
    pub fn text(&self) -> String {
        let (_, _, base) = BUILTIN
            .iter()
            .find(|(n, _, _)| *n == "ramasamy")
            .expect("the built-in ramasamy case");
        let stations = format!("stations = {}", self.stations);
        assert!(base.contains("stations = 50"), "ramasamy's station count moved");
        let mut coupling = format!("[coupling]\nmodel = \"{}\"\n", self.model);
        if let Some(line) = self.edge.key() {
            coupling.push_str(line);
            coupling.push('\n');
        }
        let mut text = without_model_line(base)
            .replace("stations = 50", &stations)
            .replacen("[coupling]\n", &coupling, 1);
        if let Some(r) = self.lower_tip {
            text.push_str(&format!("\n[lower]\ntip_radius = {r}\n"));
        }
        text
    }

    /// The case file.
    pub fn file(&self) -> CaseFile {
        CaseFile::from_toml(&self.text()).unwrap_or_else(|e| panic!("{self:?}: {e}"))
    }

    /// The built case.
    pub fn case(&self) -> Case {
        self.file().build().unwrap_or_else(|e| panic!("{self:?}: {e}"))
    }
}

/// `n` points from `a` to `b`, evenly spaced in ln.
pub fn log_space(a: f64, b: f64, n: usize) -> Vec<f64> {
    let (la, lb) = (a.ln(), b.ln());
    (0..n)
        .map(|i| (la + (lb - la) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// `n` points from `a` to `b`, evenly spaced.
pub fn lin_space(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect()
}

/// One trimmed point as the checks read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Total C_P of the pair.
    pub cp: f64,
    /// Lower collective θ_l, degrees.
    pub theta_lower_deg: f64,
    /// K_u.
    pub ku: f64,
}

/// A sweep's trimmed points and the points that did not trim.
#[derive(Debug, Clone, PartialEq)]
pub struct Swept {
    /// The swept values of the points that trimmed.
    pub x: Vec<f64>,
    /// Their outputs.
    pub points: Vec<Outputs>,
    /// The swept values that did not trim, with why.
    pub failures: Vec<(f64, String)>,
}

impl Swept {
    /// Total C_P at each trimmed point.
    pub fn cp(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.cp).collect()
    }

    /// θ_l at each trimmed point.
    pub fn theta_lower_deg(&self) -> Vec<f64> {
        self.points.iter().map(|p| p.theta_lower_deg).collect()
    }

    /// Panics (naming `what`) if any point did not trim: a failure is a
    /// discontinuity too.
    pub fn all_trimmed(&self, what: &str) -> &Self {
        assert!(
            self.failures.is_empty(),
            "{what}: {} of {} points did not trim: at {:?}; the first: {}",
            self.failures.len(),
            self.failures.len() + self.points.len(),
            self.failures.iter().map(|f| f.0).collect::<Vec<_>>(),
            self.failures[0].1
        );
        self
    }
}

/// Trims `case` at `ct` over `z_over_d` as one warm-started sweep (the
/// case's `sweep`).
pub fn z_sweep(case: &Case, ct: f64, z_over_d: &[f64]) -> Swept {
    let mut case = case.clone();
    case.z_over_d = z_over_d.to_vec();
    let sweep = case
        .sweep(ct, |_, _| {})
        .unwrap_or_else(|e| panic!("C_T {ct}: {e}"));
    Swept {
        x: sweep.points.iter().map(|p| p.solution.z_over_d).collect(),
        points: sweep.points.iter().map(outputs).collect(),
        failures: sweep
            .failures
            .into_iter()
            .map(|f| (f.z_over_d, f.error))
            .collect(),
    }
}

/// A trimmed point's [`Outputs`].
pub fn outputs(p: &coax_bemt::solve::CoaxialTrim<f64>) -> Outputs {
    let s = &p.solution;
    Outputs {
        cp: s.upper.cp + s.lower.cp,
        theta_lower_deg: s.lower.collective_deg,
        ku: s.ku,
    }
}

/// One cold trim of `variant` at `ct`, `z_over_d`.
pub fn try_point(variant: Variant, ct: f64, z_over_d: f64) -> Result<Outputs, String> {
    variant
        .case()
        .point(ct, z_over_d)
        .map(|p| outputs(&p))
        .map_err(|e| format!("{variant:?} C_T {ct} Z/d {z_over_d}: {e}"))
}

/// [`try_point`], panicking if it does not trim.
pub fn point(variant: Variant, ct: f64, z_over_d: f64) -> Outputs {
    try_point(variant, ct, z_over_d).unwrap_or_else(|e| panic!("{e}"))
}

/// What counts as a large step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Floor {
    /// Larger than this fraction of the larger of the step's two values.
    Relative(f64),
    /// Larger than this.
    Absolute(f64),
}

/// An isolated jump: the step from `y[index]` to `y[index + 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// The step's first point.
    pub index: usize,
    /// y[index + 1] − y[index].
    pub step: f64,
    /// The step relative to the larger of its two values.
    pub relative: f64,
}

/// How many times its neighbouring steps a step must be to be isolated.
pub const ISOLATION: f64 = 4.0;

/// Every isolated jump of `y`: a step between neighbouring points larger
/// than `floor` and larger than [`ISOLATION`] times each neighbouring step
/// (the one neighbour at either end). A smooth curve sampled finely has
/// none; a staircase has one at each stair.
pub fn isolated_jumps(y: &[f64], floor: Floor) -> Vec<Jump> {
    let steps: Vec<f64> = y.windows(2).map(|w| w[1] - w[0]).collect();
    let mut out = Vec::new();
    for (i, &d) in steps.iter().enumerate() {
        let scale = y[i].abs().max(y[i + 1].abs());
        let large = match floor {
            Floor::Relative(f) => d.abs() > f * scale,
            Floor::Absolute(f) => d.abs() > f,
        };
        let before = i.checked_sub(1).map(|j| steps[j].abs());
        let after = steps.get(i + 1).map(|s| s.abs());
        let isolated = [before, after].iter().flatten().all(|n| d.abs() > ISOLATION * n);
        if large && isolated && (before.is_some() || after.is_some()) {
            out.push(Jump {
                index: i,
                step: d,
                relative: d / scale,
            });
        }
    }
    out
}

/// The largest |step| of `y`, relative to the larger of its two values.
pub fn largest_relative_step(y: &[f64]) -> f64 {
    y.windows(2)
        .map(|w| (w[1] - w[0]).abs() / w[0].abs().max(w[1].abs()))
        .fold(0.0, f64::max)
}

/// The largest |step| of `y`.
pub fn largest_step(y: &[f64]) -> f64 {
    y.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max)
}

/// A small fixed-seed generator (64-bit LCG, top bits) for the
/// sensitivity checks' points: the same points on every run.
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [a, b).
    pub fn in_range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// The checks' C_T for the Z/d and tip-radius sweeps.
pub const CT: f64 = 0.0099;
/// A second, lighter C_T for the Z/d sweep.
pub const CT_LIGHT: f64 = 0.005;
/// The Z/d sweep's point count (log-spaced 0.01..1).
pub const Z_POINTS: usize = 801;
/// The tip-radius sweep's point count (0.90..1.02).
pub const TIP_POINTS: usize = 241;
/// The jump floor in total C_P: 0.05 % of C_P.
pub const CP_FLOOR: Floor = Floor::Relative(5e-4);
/// The jump floor in θ_l: 0.01°.
pub const THETA_FLOOR: Floor = Floor::Absolute(0.01);

/// The tip-radius sweep: `variant` with each lower tip radius of `tips`,
/// trimmed at `ct`, `z_over_d` (a cold trim each: every point is its own
/// geometry).
pub fn tip_sweep(variant: Variant, ct: f64, z_over_d: f64, tips: &[f64]) -> Swept {
    let mut out = Swept {
        x: vec![],
        points: vec![],
        failures: vec![],
    };
    for &r in tips {
        match try_point(variant.lower_tip(r), ct, z_over_d) {
            Ok(p) => {
                out.x.push(r);
                out.points.push(p);
            }
            Err(e) => out.failures.push((r, e)),
        }
    }
    out
}

/// The wide secant's half steps: several station widths (a lower station
/// is (1 − 0.191)/50 ≈ 0.016 wide; K_u moves the edge by about 0.004 a
/// 0.004 step in Z/d at small Z/d).
pub const Z_HALF_STEP: f64 = 0.004;
/// The lower tip radius's half step.
pub const TIP_HALF_STEP: f64 = 0.01;

/// One exact sensitivity against its wide central difference.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityCheck {
    /// The case.
    pub variant: Variant,
    /// C_T,req.
    pub ct: f64,
    /// Z/d.
    pub z_over_d: f64,
    /// `z_over_d` or `lower.tip_radius`.
    pub parameter: &'static str,
    /// `cp` or `theta_lower_deg`.
    pub output: &'static str,
    /// d output / d parameter from `sensitivity::trimmed_point`.
    pub exact: f64,
    /// The central difference over ± the half step.
    pub secant: f64,
    /// Why the point is not differentiable, if the library says so.
    pub non_differentiable: Vec<String>,
}

impl SensitivityCheck {
    /// exact / secant.
    pub fn ratio(&self) -> f64 {
        self.exact / self.secant
    }
}

/// `count` pseudo-random points (C_T, Z/d, lower tip radius) from a fixed
/// `seed`: C_T 0.006..0.013, Z/d 0.02..0.5 (log-uniform), lower tip
/// radius 0.93..0.99.
pub fn sensitivity_points(seed: u64, count: usize) -> Vec<(f64, f64, f64)> {
    let mut rng = Lcg(seed);
    (0..count)
        .map(|_| {
            let ct = rng.in_range(0.006, 0.013);
            let z = rng.in_range(0.02f64.ln(), 0.5f64.ln()).exp();
            let tip = rng.in_range(0.93, 0.99);
            (ct, z, tip)
        })
        .collect()
}

/// At one point of `model` with `edge`: d C_P and d θ_l by Z/d and by the
/// lower tip radius, exact (`sensitivity::trimmed_point`) and by the wide
/// central difference; an error if a trim does not converge.
pub fn sensitivity_at(
    model: &'static str,
    edge: Edge,
    (ct, z, tip): (f64, f64, f64),
) -> Result<Vec<SensitivityCheck>, String> {
    use coax_bemt::sensitivity::{Geometry, Parameter, Which, trimmed_point};
    let variant = Variant::new(model, edge).lower_tip(tip);
    let z_param = Parameter::ZOverD;
    let tip_param = Parameter::Rotor(Which::Lower, Geometry::TipRadius);
    let s = trimmed_point(&variant.file(), ct, z, &[z_param, tip_param])
        .map_err(|e| format!("{variant:?} C_T {ct} Z/d {z}: sensitivities: {e}"))?;
    let by_z = [
        try_point(variant, ct, z + Z_HALF_STEP)?,
        try_point(variant, ct, z - Z_HALF_STEP)?,
    ];
    let by_tip = [
        try_point(variant.lower_tip(tip + TIP_HALF_STEP), ct, z)?,
        try_point(variant.lower_tip(tip - TIP_HALF_STEP), ct, z)?,
    ];
    let cases = [
        ("z_over_d", z_param, by_z, Z_HALF_STEP),
        ("lower.tip_radius", tip_param, by_tip, TIP_HALF_STEP),
    ];
    let mut out = Vec::new();
    for (parameter, p, [plus, minus], h) in cases {
        for output in ["cp", "theta_lower_deg"] {
            let value = |o: &Outputs| if output == "cp" { o.cp } else { o.theta_lower_deg };
            out.push(SensitivityCheck {
                variant,
                ct,
                z_over_d: z,
                parameter,
                output,
                exact: s
                    .get(output, p)
                    .ok_or_else(|| format!("no d {output} / d {parameter}"))?,
                secant: (value(&plus) - value(&minus)) / (2.0 * h),
                non_differentiable: s.non_differentiable.clone(),
            });
        }
    }
    Ok(out)
}

/// The grid check's separations.
pub const GRID_Z: [f64; 5] = [0.03, 0.08, 0.15, 0.3, 0.7];
/// The sensitivity checks' seed.
pub const SENSITIVITY_SEED: u64 = 0x5EED_C0A7;
/// The sensitivity checks' point count per model.
pub const SENSITIVITY_POINTS: usize = 4;

/// A case file's text without its `[coupling] model = ...` line (the
/// built-in cases write `model = "paper"`), so that a check sets its own.
fn without_model_line(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("model ="))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// How far the slopes of `y` over `x` (the secants of neighbouring points)
/// swing about a cubic least-squares fit of them over the sweep: the
/// largest deviation, in per cent of their mean. The fit takes the trend;
/// what is left is the swing with the stations' period, which shrinks as
/// the stations are refined where the model's derivatives converge.
pub fn slope_swing(x: &[f64], y: &[f64]) -> f64 {
    let mid: Vec<f64> = x.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
    swing_about_a_cubic(&mid, &secants(x, y))
}

/// The secants of `y` over `x` between neighbouring points.
fn secants(x: &[f64], y: &[f64]) -> Vec<f64> {
    x.windows(2)
        .zip(y.windows(2))
        .map(|(x, y)| (y[1] - y[0]) / (x[1] - x[0]))
        .collect()
}

/// The largest |v − cubic fit of v over x| in per cent of |mean v|.
fn swing_about_a_cubic(x: &[f64], v: &[f64]) -> f64 {
    const TERMS: usize = 4;
    let (lo, hi) = (x[0], x[x.len() - 1]);
    let t = |x: f64| (2.0 * x - lo - hi) / (hi - lo);
    let powers = |x: f64| std::array::from_fn::<f64, TERMS, _>(|k| t(x).powi(k as i32));
    // The normal equations, solved by Gauss-Jordan elimination.
    let mut a = [[0.0; TERMS + 1]; TERMS];
    for (&x, &y) in x.iter().zip(v) {
        let p = powers(x);
        for i in 0..TERMS {
            for j in 0..TERMS {
                a[i][j] += p[i] * p[j];
            }
            a[i][TERMS] += p[i] * y;
        }
    }
    for i in 0..TERMS {
        let pivot = a[i][i];
        a[i].iter_mut().for_each(|e| *e /= pivot);
        for r in (0..TERMS).filter(|&r| r != i) {
            let f = a[r][i];
            let row = a[i];
            a[r].iter_mut().zip(row).for_each(|(e, p)| *e -= f * p);
        }
    }
    let fit = |x: f64| {
        powers(x)
            .iter()
            .zip(&a)
            .map(|(p, row)| p * row[TERMS])
            .sum::<f64>()
    };
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let worst = x
        .iter()
        .zip(v)
        .map(|(&x, &y)| (y - fit(x)).abs())
        .fold(0.0, f64::max);
    100.0 * worst / mean.abs()
}
