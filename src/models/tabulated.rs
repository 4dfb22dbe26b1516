//! Tabulated airfoil polars: c_l(α), c_d(α) from a table, read from the
//! CCBlade format (`shared/data/airfoils/naca0012v2.txt`) or the AeroDyn
//! format (`shared/data/tmotor28/*.dat`), interpolated by a monotone cubic
//! Hermite spline in α (C¹, so the station root finder and derivatives see
//! a smooth curve; no overshoot between points).

use crate::traits::{Polar, Real, Tangent};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A malformed polar table.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("polar table{}: {problem}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
pub struct TableError {
    /// 1-based line of the text, where one is to blame.
    pub line: Option<usize>,
    /// What is wrong.
    pub problem: String,
}

impl TableError {
    fn at(line: usize, problem: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            problem: problem.into(),
        }
    }
    fn whole(problem: impl Into<String>) -> Self {
        Self {
            line: None,
            problem: problem.into(),
        }
    }
}

/// The α, c_l and c_d columns of a table.
type Columns = (Vec<f64>, Vec<f64>, Vec<f64>);

/// A polar given as a table against α, interpolated by monotone cubic
/// Hermite splines (Fritsch-Carlson slopes), held at the end values outside
/// the table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabulatedPolar<T> {
    alpha: Vec<T>,
    cl: Vec<T>,
    cd: Vec<T>,
    cl_slope: Vec<T>,
    cd_slope: Vec<T>,
}

/// Fritsch-Carlson slopes of a monotone piecewise-cubic Hermite interpolant.
fn monotone_slopes<T: Real>(x: &[T], y: &[T]) -> Vec<T> {
    let n = x.len();
    let secant: Vec<T> = (0..n - 1)
        .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
        .collect();
    let mut m = vec![T::zero(); n];
    m[0] = secant[0];
    m[n - 1] = secant[n - 2];
    for i in 1..n - 1 {
        let (a, b) = (secant[i - 1], secant[i]);
        m[i] = if a * b > T::zero() {
            // Weighted harmonic mean (Fritsch-Butland), which keeps monotonicity.
            let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
            let (w1, w2) = (T::constant(2.0) * h1 + h0, h1 + T::constant(2.0) * h0);
            (w1 + w2) / (w1 / a + w2 / b)
        } else {
            T::zero()
        };
    }
    m
}

/// Cubic Hermite value on [x0, x1].
fn hermite<T: Real>(x0: T, x1: T, y0: T, y1: T, m0: T, m1: T, x: T) -> T {
    let h = x1 - x0;
    let t = (x - x0) / h;
    let (t2, t3) = (t * t, t * t * t);
    let two = T::constant(2.0);
    let three = T::constant(3.0);
    (two * t3 - three * t2 + T::one()) * y0
        + (t3 - two * t2 + t) * h * m0
        + (-two * t3 + three * t2) * y1
        + (t3 - t2) * h * m1
}

impl<T: Real> TabulatedPolar<T> {
    /// A polar from α in degrees (strictly increasing), c_l and c_d.
    pub fn new(alpha_deg: &[f64], cl: &[f64], cd: &[f64]) -> Result<Self, TableError> {
        let n = alpha_deg.len();
        if n < 2 {
            return Err(TableError::whole("needs at least 2 rows"));
        }
        if cl.len() != n || cd.len() != n {
            return Err(TableError::whole("α, c_l and c_d columns differ in length"));
        }
        for i in 0..n {
            if !(alpha_deg[i].is_finite() && cl[i].is_finite() && cd[i].is_finite()) {
                return Err(TableError::whole(format!("row {} is not finite", i + 1)));
            }
            if !(alpha_deg[i].abs() <= 360.0 && cl[i].abs() <= 100.0 && cd[i].abs() <= 100.0) {
                return Err(TableError::whole(format!(
                    "row {}: α must lie within ±360° and |c_l|, |c_d| ≤ 100, got ({}, {}, {})",
                    i + 1,
                    alpha_deg[i],
                    cl[i],
                    cd[i]
                )));
            }
            if i > 0 && !(alpha_deg[i] > alpha_deg[i - 1] + 1e-6) {
                return Err(TableError::whole(format!(
                    "α must increase strictly (by more than 1e-6°): {}° follows {}° (row {})",
                    alpha_deg[i],
                    alpha_deg[i - 1],
                    i + 1
                )));
            }
        }
        let alpha: Vec<T> = alpha_deg.iter().map(|a| T::constant(a.to_radians())).collect();
        let cl: Vec<T> = cl.iter().map(|&v| T::constant(v)).collect();
        let cd: Vec<T> = cd.iter().map(|&v| T::constant(v)).collect();
        let cl_slope = monotone_slopes(&alpha, &cl);
        let cd_slope = monotone_slopes(&alpha, &cd);
        Ok(Self {
            alpha,
            cl,
            cd,
            cl_slope,
            cd_slope,
        })
    }

    /// A polar from α in radians (strictly increasing) and finite values.
    fn from_radians(alpha: Vec<T>, cl: Vec<T>, cd: Vec<T>) -> Self {
        let cl_slope = monotone_slopes(&alpha, &cl);
        let cd_slope = monotone_slopes(&alpha, &cd);
        Self {
            alpha,
            cl,
            cd,
            cl_slope,
            cd_slope,
        }
    }

    /// (1 − w) · self + w · other, tabulated on the union of both α grids
    /// (points closer than 1e-5° merged).
    pub fn blend(&self, other: &Self, w: T) -> Self {
        let mut grid: Vec<T> = self.alpha.iter().chain(&other.alpha).copied().collect();
        grid.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        let gap = T::constant(1e-5).to_radians();
        let mut alpha: Vec<T> = Vec::with_capacity(grid.len());
        for a in grid {
            if alpha.last().is_none_or(|&l| a - l > gap) {
                alpha.push(a);
            }
        }
        let one = T::one();
        let cl = alpha
            .iter()
            .map(|&a| (one - w) * self.cl(a) + w * other.cl(a))
            .collect();
        let cd = alpha
            .iter()
            .map(|&a| (one - w) * self.cd(a) + w * other.cd(a))
            .collect();
        Self::from_radians(alpha, cl, cd)
    }

    /// The same polar with `add` added to every c_d.
    pub fn with_added_drag(mut self, add: T) -> Self {
        self.cd.iter_mut().for_each(|c| *c += add);
        self
    }

    /// Rows of numbers (α, c_l, c_d, ...) from `lines`, skipping `skip` lines.
    fn rows(text: &str, skip: usize, stop_at_text: bool) -> Result<Columns, TableError> {
        let (mut a, mut l, mut d) = (vec![], vec![], vec![]);
        for (i, line) in text.lines().enumerate().skip(skip) {
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') || t.starts_with('!') {
                continue;
            }
            let nums: Result<Vec<f64>, _> = t.split_whitespace().take(3).map(str::parse::<f64>).collect();
            match nums {
                Ok(v) if v.len() == 3 => {
                    a.push(v[0]);
                    l.push(v[1]);
                    d.push(v[2]);
                }
                _ if stop_at_text && !a.is_empty() => break,
                _ => {
                    return Err(TableError::at(
                        i + 1,
                        format!("expected `α c_l c_d ...`, got `{t}`"),
                    ));
                }
            }
        }
        Ok((a, l, d))
    }

    fn checked(rows: Columns, first_line: usize) -> Result<Self, TableError> {
        Self::new(&rows.0, &rows.1, &rows.2).map_err(|e| TableError {
            line: e.line.or(Some(first_line)),
            problem: e.problem,
        })
    }

    /// CCBlade's format: three header lines (name, Re, Mach), then rows of
    /// α \[deg\], c_l, c_d (and optionally c_m).
    pub fn parse_ccblade(text: &str) -> Result<Self, TableError> {
        if text.lines().count() < 5 {
            return Err(TableError::whole(
                "a CCBlade polar has 3 header lines and at least 2 rows",
            ));
        }
        Self::checked(Self::rows(text, 3, false)?, 4)
    }

    /// AeroDyn's format (v13, as QBlade writes it): header lines, then the
    /// table of α \[deg\], c_l, c_d (c_m optional); the table starts at the
    /// first line that holds three or more numbers after the line naming the
    /// minimum c_d, and ends at the first line that does not.
    pub fn parse_aerodyn(text: &str) -> Result<Self, TableError> {
        let lines: Vec<&str> = text.lines().collect();
        let start = lines
            .iter()
            .rposition(|l| l.to_ascii_lowercase().contains("minimum cd value"))
            .map(|i| i + 1)
            .ok_or_else(|| TableError::whole("no `Minimum CD value` header line: not an AeroDyn polar"))?;
        Self::checked(Self::rows(text, start, true)?, start + 1)
    }

    /// Either format, told apart by the AeroDyn header.
    pub fn parse(text: &str) -> Result<Self, TableError> {
        if text.to_ascii_lowercase().contains("minimum cd value") {
            Self::parse_aerodyn(text)
        } else {
            Self::parse_ccblade(text)
        }
    }

    /// The table's α range, radians.
    pub fn alpha_range(&self) -> (T, T) {
        (self.alpha[0], self.alpha[self.alpha.len() - 1])
    }

    fn interpolate(&self, y: &[T], m: &[T], a: T) -> T {
        let n = self.alpha.len();
        if !(a > self.alpha[0]) {
            return y[0];
        }
        if !(a < self.alpha[n - 1]) {
            return y[n - 1];
        }
        let j = self.alpha.partition_point(|&x| x <= a).clamp(1, n - 1);
        hermite(
            self.alpha[j - 1],
            self.alpha[j],
            y[j - 1],
            y[j],
            m[j - 1],
            m[j],
            a,
        )
    }

    /// d/dα of [`Self::interpolate`]: the Hermite cubic's own derivative
    /// (taken exactly with a [`Tangent`] number); 0 where the table is held.
    fn interpolate_slope(&self, y: &[T], m: &[T], a: T) -> T {
        let n = self.alpha.len();
        if !(a > self.alpha[0]) || !(a < self.alpha[n - 1]) {
            return T::zero();
        }
        let j = self.alpha.partition_point(|&x| x <= a).clamp(1, n - 1);
        let c = Tangent::constant;
        hermite(
            c(self.alpha[j - 1]),
            c(self.alpha[j]),
            c(y[j - 1]),
            c(y[j]),
            c(m[j - 1]),
            c(m[j]),
            Tangent::variable(a),
        )
        .slope
    }
}

/// One airfoil tabulated at several Reynolds numbers. [`ReynoldsTables::at`]
/// gives the polar at a Reynolds number, linear in ln Re between the two
/// tables that bracket it and the end table outside their range. A rotor
/// uses it per station, with each station's Re from the tip speed (the
/// inflow's share of the local speed is left out: λ ≪ r in hover).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReynoldsTables<T> {
    reynolds: Vec<T>,
    tables: Vec<TabulatedPolar<T>>,
}

impl<T: Real> ReynoldsTables<T> {
    /// Tables at strictly increasing, positive Reynolds numbers.
    pub fn new(reynolds: Vec<T>, tables: Vec<TabulatedPolar<T>>) -> Result<Self, TableError> {
        if reynolds.is_empty() || reynolds.len() != tables.len() {
            return Err(TableError::whole(
                "needs one Reynolds number per table, and at least one table",
            ));
        }
        for (i, &re) in reynolds.iter().enumerate() {
            if !(re > T::zero() && re.is_finite()) || (i > 0 && !(re > reynolds[i - 1])) {
                return Err(TableError::whole(
                    "Reynolds numbers must be finite, positive and strictly increasing",
                ));
            }
        }
        Ok(Self { reynolds, tables })
    }

    /// The polar at Reynolds number `re`.
    pub fn at(&self, re: T) -> TabulatedPolar<T> {
        let n = self.reynolds.len();
        if n == 1 || !(re > self.reynolds[0]) {
            return self.tables[0].clone();
        }
        if !(re < self.reynolds[n - 1]) {
            return self.tables[n - 1].clone();
        }
        let j = self.reynolds.partition_point(|&x| x <= re).clamp(1, n - 1);
        let (lo, hi) = (self.reynolds[j - 1], self.reynolds[j]);
        let w = (re.ln() - lo.ln()) / (hi.ln() - lo.ln());
        self.tables[j - 1].blend(&self.tables[j], w)
    }
}

impl<T: Real> Polar<T> for TabulatedPolar<T> {
    fn cl(&self, alpha: T) -> T {
        self.interpolate(&self.cl, &self.cl_slope, alpha)
    }
    fn cd(&self, alpha: T) -> T {
        self.interpolate(&self.cd, &self.cd_slope, alpha)
    }
    fn cl_slope(&self, alpha: T) -> T {
        self.interpolate_slope(&self.cl, &self.cl_slope, alpha)
    }
    fn cd_slope(&self, alpha: T) -> T {
        self.interpolate_slope(&self.cd, &self.cd_slope, alpha)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_the_table_and_straight_lines() {
        let p = TabulatedPolar::<f64>::new(
            &[-10.0, 0.0, 10.0, 20.0],
            &[-1.0, 0.0, 1.0, 2.0],
            &[0.02, 0.01, 0.02, 0.05],
        )
        .unwrap();
        for (a, l) in [(-10.0_f64, -1.0), (0.0, 0.0), (10.0, 1.0), (20.0, 2.0)] {
            assert!((p.cl(a.to_radians()) - l).abs() < 1e-14);
        }
        // A linear c_l stays exactly linear between points.
        assert!((p.cl(5.0_f64.to_radians()) - 0.5).abs() < 1e-14);
        // Held outside the table.
        assert_eq!(p.cl(1.0), 2.0);
        // Monotone data, monotone interpolant: no overshoot.
        let mut last = f64::NEG_INFINITY;
        for i in 0..=300 {
            let v = p.cd((i as f64 / 10.0).to_radians());
            assert!(v >= last - 1e-15 && v <= 0.05 + 1e-15);
            last = v;
        }
    }

    #[test]
    fn reynolds_tables_interpolate_in_log_reynolds() {
        let a =
            TabulatedPolar::<f64>::new(&[-10.0, 0.0, 10.0], &[-1.0, 0.0, 1.0], &[0.02, 0.01, 0.02]).unwrap();
        let b = TabulatedPolar::<f64>::new(
            &[-10.0, 0.0, 5.0, 10.0],
            &[-1.2, 0.0, 0.6, 1.2],
            &[0.012, 0.006, 0.008, 0.012],
        )
        .unwrap();
        let t = ReynoldsTables::new(vec![1e5, 1e6], vec![a.clone(), b.clone()]).unwrap();
        let x = 10f64.to_radians();
        // Halfway in ln Re: √(1e5 · 1e6).
        let mid = t.at((1e5_f64 * 1e6).sqrt());
        assert!((mid.cl(x) - 1.1).abs() < 1e-12 && (mid.cd(x) - 0.016).abs() < 1e-12);
        assert_eq!(t.at(1e3).cl(x), a.cl(x));
        assert_eq!(t.at(1e7).cd(x), b.cd(x));
        assert!(ReynoldsTables::new(vec![1e6, 1e5], vec![a.clone(), b]).is_err());
        assert!(ReynoldsTables::new(vec![1e5], vec![]).is_err());
    }

    #[test]
    fn parses_both_formats() {
        let cc = "NACA\n1\n0\n-2 -0.2 0.01 0\n0 0 0.008 0\n2 0.2 0.01 0\n";
        let p = TabulatedPolar::<f64>::parse(cc).unwrap();
        assert!((p.cl(0.0)).abs() < 1e-15);
        let ad = "AeroDyn\nx\n0.00 Angle of attack for minimum CD (deg)\n0.0120 Minimum CD value\n-2 -0.2 0.01\n0 0 0.008\n2 0.2 0.01\nEOT\n";
        let q = TabulatedPolar::<f64>::parse(ad).unwrap();
        assert!((q.cd(0.0) - 0.008).abs() < 1e-15);
    }

    #[test]
    fn malformed_tables_name_the_line() {
        let e = TabulatedPolar::<f64>::parse("a\nb\nc\n0 0 0.01\n1 oops 0.01\n").unwrap_err();
        assert_eq!(e.line, Some(5));
        let e = TabulatedPolar::<f64>::parse("a\nb\nc\n0 0 0.01\n0 0.1 0.01\n").unwrap_err();
        assert!(e.problem.contains("increase"), "{e}");
        let e = TabulatedPolar::<f64>::parse("a\nb\n").unwrap_err();
        assert!(e.line.is_none());
        let e = TabulatedPolar::<f64>::parse("a\nb\nc\n0 0 NaN\n1 0 0.01\n").unwrap_err();
        assert!(e.problem.contains("finite"), "{e}");
        // Values whose interpolation slopes would overflow are refused:
        // |c| ≤ 100, α within ±360°, spacing above 1e-6°.
        let e = TabulatedPolar::<f64>::parse("a\nb\nc\n0 1e308 0.01\n1 -1e308 0.01\n").unwrap_err();
        assert!(e.problem.contains("≤ 100"), "{e}");
        let e = TabulatedPolar::<f64>::parse("a\nb\nc\n0 0 0.01\n1e-300 0.1 0.01\n").unwrap_err();
        assert!(e.problem.contains("increase"), "{e}");
    }

    #[test]
    fn the_shipped_polars_load() {
        let base = concat!(env!("CARGO_MANIFEST_DIR"), "/validation/data/");
        let files = [
            "airfoils/naca0012v2.txt",
            "tmotor28/GOE_408.dat",
            "tmotor28/GOE_450.dat",
            "tmotor28/NACA_4412.dat",
        ];
        for f in files {
            let text = std::fs::read_to_string(format!("{base}{f}")).unwrap();
            let p = TabulatedPolar::<f64>::parse(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
            let (lo, hi) = p.alpha_range();
            assert!(lo < -3.0 && hi > 3.0, "{f} covers ±180°");
        }
    }
}
