//! A small, dependency-free SVG line-plot writer for the paper's figures.

/// One line of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend label.
    pub name: String,
    /// (x, y) points; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Markers only, no line: measured data.
    pub markers_only: bool,
    /// Colour index (default: the series' own index), so that a model
    /// and the data it is compared with share a colour.
    pub color: Option<usize>,
    /// Drawn wide and light, so that a series drawn over it (equal to it,
    /// say) stays visible.
    pub wide: bool,
}

impl Series {
    /// A solid series.
    pub fn solid(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            dashed: false,
            markers_only: false,
            color: None,
            wide: false,
        }
    }
    /// A dashed series.
    pub fn dashed(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            dashed: true,
            ..Self::solid(name, points)
        }
    }
    /// Measured data: markers, no line.
    pub fn measured(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            markers_only: true,
            ..Self::solid(name, points)
        }
    }
    /// The same series in colour `index` (of the plot's palette).
    pub fn in_color(self, index: usize) -> Self {
        Self {
            color: Some(index),
            ..self
        }
    }
    /// The same series drawn wide and light (see [`Series::wide`]).
    pub fn wide(self) -> Self {
        Self { wide: true, ..self }
    }
}

/// A line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title above the plot.
    pub title: String,
    /// x-axis label, with units.
    pub x_label: String,
    /// y-axis label, with units.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// The plot area's width (the SVG's width adds the legend's).
const PLOT_W: f64 = 546.0;
const H: f64 = 440.0;
const LEFT: f64 = 84.0;
const TOP: f64 = 44.0;
const BOTTOM: f64 = 60.0;
const COLORS: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"];

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Text for an SVG `<text>`: escaped, with `X_abc` set as X with the
/// subscript abc (C_T, N_b, κ_sep, C_T,req).
fn label(s: &str) -> String {
    let mut out = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '_' {
            let mut sub = String::new();
            while let Some(&n) = chars.peek() {
                if n.is_alphanumeric() || (n == ',' && !sub.is_empty()) {
                    sub.push(n);
                    chars.next();
                } else {
                    break;
                }
            }
            if sub.is_empty() {
                out.push('_');
            } else {
                out.push_str(&format!(
                    "<tspan baseline-shift=\"sub\" font-size=\"75%\">{}</tspan>",
                    escape(&sub)
                ));
            }
        } else {
            out.push_str(&escape(&c.to_string()));
        }
    }
    out
}

/// A width for a label's text at the plots' 13 px font (an upper bound
/// for ordinary characters; subscripts are narrower).
fn text_width(s: &str) -> f64 {
    7.6 * s.chars().filter(|&c| c != '_').count() as f64
}

/// The marker of series `i`: a circle, square, diamond or triangle, each a
/// little larger than the next, so coincident series all show.
fn marker(i: usize, cx: f64, cy: f64, color: &str, hollow: bool) -> String {
    let r = 3.6 - 0.4 * (i % 4) as f64 + if hollow { 0.8 } else { 0.0 };
    let paint = if hollow {
        format!("fill=\"white\" stroke=\"{color}\" stroke-width=\"1.5\"")
    } else {
        format!("fill=\"{color}\"")
    };
    match i % 4 {
        0 => format!("<circle class=\"marker\" cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"{r:.2}\" {paint}/>\n"),
        1 => format!(
            "<rect class=\"marker\" x=\"{:.2}\" y=\"{:.2}\" width=\"{:.2}\" height=\"{:.2}\" {paint}/>\n",
            cx - r,
            cy - r,
            2.0 * r,
            2.0 * r
        ),
        2 => format!(
            "<polygon class=\"marker\" points=\"{:.2},{cy:.2} {cx:.2},{:.2} {:.2},{cy:.2} {cx:.2},{:.2}\" {paint}/>\n",
            cx - 1.3 * r,
            cy - 1.3 * r,
            cx + 1.3 * r,
            cy + 1.3 * r
        ),
        _ => format!(
            "<polygon class=\"marker\" points=\"{:.2},{:.2} {:.2},{:.2} {cx:.2},{:.2}\" {paint}/>\n",
            cx - 1.2 * r,
            cy + r,
            cx + 1.2 * r,
            cy + r,
            cy - 1.4 * r
        ),
    }
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) for a span.
fn nice_step(span: f64, target_ticks: f64) -> f64 {
    let raw = span / target_ticks;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Axis range padded to whole ticks; a flat or empty range is widened.
fn axis(values: impl Iterator<Item = f64>) -> (f64, f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0, 0.2);
    }
    if hi - lo <= 1e-12 * (1.0 + hi.abs()) {
        let pad = if hi.abs() > 0.0 { 0.05 * hi.abs() } else { 1.0 };
        lo -= pad;
        hi += pad;
    }
    let step = nice_step(hi - lo, 5.0);
    ((lo / step).floor() * step, (hi / step).ceil() * step, step)
}

fn fmt_tick(v: f64, step: f64) -> String {
    if v.abs() < step * 1e-9 {
        return "0".into();
    }
    let a = step.abs();
    if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        let decimals = (-a.log10().floor()).max(0.0) as usize;
        format!("{v:.decimals$}")
    }
}

impl LinePlot {
    /// A plot with no series yet.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
        }
    }

    /// Adds a series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// The SVG document.
    pub fn to_svg(&self) -> String {
        let pts = || self.series.iter().flat_map(|s| s.points.iter());
        let (x0, x1, xs) = axis(pts().map(|p| p.0));
        let (y0, y1, ys) = axis(pts().map(|p| p.1));
        let legend = self
            .series
            .iter()
            .map(|s| text_width(&s.name))
            .fold(0.0, f64::max);
        let (pw, ph) = (PLOT_W, H - TOP - BOTTOM);
        // The legend sits right of the plot: the SVG is as wide as it needs.
        let w = (LEFT + pw + 14.0 + 32.0 + legend + 16.0).ceil();
        let px = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
        let py = |y: f64| TOP + ph - (y - y0) / (y1 - y0) * ph;
        let mut o = String::new();
        o.push_str(&format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{H}\" viewBox=\"0 0 {w} {H}\" \
             font-family=\"Helvetica, Arial, sans-serif\" font-size=\"13\">\n"
        ));
        o.push_str(&format!("<rect width=\"{w}\" height=\"{H}\" fill=\"white\"/>\n"));
        o.push_str(&format!(
            "<text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">{}</text>\n",
            LEFT + pw / 2.0,
            label(&self.title)
        ));
        // Grid and ticks.
        let mut x = x0;
        while x <= x1 + xs * 1e-9 {
            let xp = px(x);
            o.push_str(&format!(
                "<line x1=\"{xp:.2}\" y1=\"{TOP}\" x2=\"{xp:.2}\" y2=\"{:.2}\" stroke=\"#e6e6e6\"/>\n\
                 <text x=\"{xp:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>\n",
                TOP + ph,
                TOP + ph + 18.0,
                fmt_tick(x, xs)
            ));
            x += xs;
        }
        let mut y = y0;
        while y <= y1 + ys * 1e-9 {
            let yp = py(y);
            o.push_str(&format!(
                "<line x1=\"{LEFT}\" y1=\"{yp:.2}\" x2=\"{:.2}\" y2=\"{yp:.2}\" stroke=\"#e6e6e6\"/>\n\
                 <text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"end\">{}</text>\n",
                LEFT + pw,
                LEFT - 6.0,
                yp + 4.0,
                fmt_tick(y, ys)
            ));
            y += ys;
        }
        o.push_str(&format!(
            "<rect x=\"{LEFT}\" y=\"{TOP}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"black\"/>\n"
        ));
        o.push_str(&format!(
            "<text x=\"{:.2}\" y=\"{:.2}\" text-anchor=\"middle\">{}</text>\n",
            LEFT + pw / 2.0,
            H - 16.0,
            label(&self.x_label)
        ));
        o.push_str(&format!(
            "<text transform=\"translate(20 {:.2}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
            TOP + ph / 2.0,
            label(&self.y_label)
        ));
        o.push_str(&self.series_svg(&px, &py, pw));
        o.push_str("</svg>\n");
        o
    }

    /// Every series' polyline, markers and legend entry, at plot
    /// coordinates `px`, `py` (plot width `pw`).
    fn series_svg(&self, px: &dyn Fn(f64) -> f64, py: &dyn Fn(f64) -> f64, pw: f64) -> String {
        let mut o = String::new();
        for (i, s) in self.series.iter().enumerate() {
            let color = COLORS[s.color.unwrap_or(i) % COLORS.len()];
            let dash = if s.dashed { " stroke-dasharray=\"7 4\"" } else { "" };
            let shown: Vec<(f64, f64)> = s
                .points
                .iter()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .map(|p| (px(p.0), py(p.1)))
                .collect();
            let coords: Vec<String> = shown.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
            let (width, opacity) = if s.wide {
                (6.0, " stroke-opacity=\"0.35\"")
            } else {
                (2.0, "")
            };
            let stroke = if s.markers_only {
                "none".to_string()
            } else {
                color.to_string()
            };
            o.push_str(&format!(
                "<polyline class=\"series\" data-name=\"{}\" fill=\"none\" stroke=\"{stroke}\" stroke-width=\"{width}\"{opacity}{dash} points=\"{}\"/>\n",
                escape(&s.name),
                coords.join(" ")
            ));
            for &(cx, cy) in &shown {
                o.push_str(&marker(i, cx, cy, color, s.markers_only));
            }
            o.push_str(&legend_entry(i, s, color, dash, pw));
        }
        o
    }
}

/// The legend entry of the `i`-th series, right of a plot area `pw` wide:
/// its line (none for measured data) and its marker.
fn legend_entry(i: usize, s: &Series, color: &str, dash: &str, pw: f64) -> String {
    let ly = TOP + 16.0 + 18.0 * i as f64;
    let lx = LEFT + pw + 14.0;
    let line = if s.markers_only {
        String::new()
    } else {
        format!(
            "<line x1=\"{lx:.2}\" y1=\"{ly:.2}\" x2=\"{:.2}\" y2=\"{ly:.2}\" stroke=\"{color}\" stroke-width=\"{}\"{}{dash}/>\n",
            lx + 26.0,
            if s.wide { 6.0 } else { 2.0 },
            if s.wide { " stroke-opacity=\"0.35\"" } else { "" }
        )
    };
    format!(
        "{line}{}<text x=\"{:.2}\" y=\"{:.2}\">{}</text>\n",
        marker(i, lx + 13.0, ly, color, s.markers_only),
        lx + 32.0,
        ly + 4.0,
        label(&s.name)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps() {
        assert_eq!(nice_step(1.0, 5.0), 0.2);
        assert_eq!(nice_step(0.013, 5.0), 0.002);
        assert_eq!(nice_step(70.0, 5.0), 10.0);
    }

    #[test]
    fn svg_holds_its_series_and_escapes_text() {
        let svg = LinePlot::new("a < b", "Z/d", "κ")
            .with(Series::solid(
                "upper",
                vec![(0.0, 1.0), (1.0, 2.0), (2.0, f64::NAN)],
            ))
            .with(Series::dashed("lower & more", vec![(0.0, 0.5)]))
            .to_svg();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert_eq!(svg.matches("class=\"series\"").count(), 2);
        assert!(svg.contains("a &lt; b") && svg.contains("lower &amp; more"));
        assert!(!svg.contains("NaN"));
    }

    #[test]
    fn the_legend_fits_and_measured_data_are_markers() {
        let long = "κ_int (vs 2 rotors in one plane), a long label for the legend";
        let svg = LinePlot::new("t", "x", "C_T")
            .with(Series::solid(long, vec![(0.0, 1.0), (1.0, 2.0)]))
            .with(Series::measured("measured", vec![(0.5, 1.5)]).in_color(0))
            .to_svg();
        let width: f64 = svg
            .split("width=\"")
            .nth(1)
            .and_then(|w| w.split('"').next())
            .and_then(|w| w.parse().ok())
            .unwrap();
        assert!(width >= LEFT + PLOT_W + 46.0 + text_width(long), "{width}");
        assert!(svg.contains("stroke=\"none\""), "measured data have no line");
        assert!(svg.contains("baseline-shift=\"sub\""), "C_T has a subscript");
        assert!(!svg.contains(">C_T<"));
    }

    #[test]
    fn empty_and_flat_plots_are_well_formed() {
        let svg = LinePlot::new("t", "x", "y")
            .with(Series::solid("flat", vec![(0.0, 3.0), (1.0, 3.0)]))
            .to_svg();
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        let svg = LinePlot::new("t", "x", "y").to_svg();
        assert!(!svg.contains("NaN"));
    }
}
