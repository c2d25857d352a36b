//! PNG charts with labelled axes and legends (plotters, bitmap backend, bundled DejaVu Sans font so that
//! no system font library is needed).

use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

pub(crate) fn register_font() {
    FONT.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    Line,
    Points,
    Dashed,
}

/// One labelled series of (x, y) points, optionally with a text next to each point and vertical error
/// bars (each point's y interval; empty: none).
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
    pub point_labels: Vec<String>,
    pub y_bars: Vec<(f64, f64)>,
}

impl Series {
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series { name: name.into(), points, style, point_labels: Vec::new(), y_bars: Vec::new() }
    }
    /// A text drawn next to each point (same order as `points`).
    pub fn with_point_labels(mut self, labels: Vec<String>) -> Self {
        self.point_labels = labels;
        self
    }
    /// Vertical error bars `y +- e` (same order as `points`).
    pub fn with_y_errors(mut self, e: Vec<f64>) -> Self {
        self.y_bars = self.points.iter().zip(e).map(|(p, e)| (p.1 - e, p.1 + e)).collect();
        self
    }
    /// Vertical error bars from `low` to `high` (same order as `points`), e.g. a confidence interval.
    pub fn with_y_intervals(mut self, bars: Vec<(f64, f64)>) -> Self {
        self.y_bars = bars;
        self
    }
}

/// Axes of a chart; a log axis needs positive data.
#[derive(Clone, Debug)]
pub struct Axes {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
}

fn range(vals: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let v: Vec<f64> = vals.filter(|x| x.is_finite() && (!log || *x > 0.0)).collect();
    let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return (if log { 0.1 } else { 0.0 }, 1.0);
    }
    if log {
        (lo / 1.5, hi * 1.5)
    } else {
        let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1e-300) };
        (lo - pad, hi + pad)
    }
}

/// Compact tick labels: 0.001 -> 1e-3, 3.5e-7 -> 3.5e-7, 250 -> 250 (three significant digits at most).
pub(crate) fn fmt_tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-2..1e4).contains(&a) {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exponent}", mantissa.trim_end_matches('0').trim_end_matches('.'))
    } else {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

/// The corner of the plot with the fewest data points, for the legend.
fn legend_corner(series: &[Series], axes: &Axes, xr: (f64, f64), yr: (f64, f64)) -> SeriesLabelPosition {
    let unit = |v: f64, (lo, hi): (f64, f64), log: bool| {
        if log {
            (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        }
    };
    let mut counts = [0usize; 4]; // upper left, upper right, lower left, lower right
    for p in series.iter().flat_map(|s| s.points.iter()) {
        let (u, v) = (unit(p.0, xr, axes.log_x), unit(p.1, yr, axes.log_y));
        if !(u.is_finite() && v.is_finite()) {
            continue;
        }
        let right = u > 0.5;
        let upper = v > 0.5;
        counts[(!upper as usize) * 2 + right as usize] += 1;
    }
    let best = (0..4).min_by_key(|&k| (counts[k], if k == 1 { 0 } else { 1 })).unwrap_or(1);
    match best {
        0 => SeriesLabelPosition::UpperLeft,
        1 => SeriesLabelPosition::UpperRight,
        2 => SeriesLabelPosition::LowerLeft,
        _ => SeriesLabelPosition::LowerRight,
    }
}

/// Draws `series` into a PNG at `path`.
pub fn xy_chart(path: &Path, axes: &Axes, series: &[Series]) -> Result<(), String> {
    register_font();
    let all = || series.iter().flat_map(|s| s.points.iter());
    let (x0, x1) = range(all().map(|p| p.0), axes.log_x);
    let bars = series.iter().flat_map(|s| s.y_bars.iter().flat_map(|b| [b.0, b.1]));
    let (y0, y1) = range(all().map(|p| p.1).chain(bars), axes.log_y);
    let root = BitMapBackend::new(path, (900, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let colors = [
        BLUE,
        RED,
        GREEN,
        MAGENTA,
        CYAN,
        BLACK,
        RGBColor(255, 140, 0),
        RGBColor(128, 0, 128),
        RGBColor(0, 128, 128),
        RGBColor(128, 128, 0),
        RGBColor(139, 69, 19),
        RGBColor(255, 105, 180),
        RGBColor(112, 128, 144),
        RGBColor(0, 0, 128),
    ];
    let corner = legend_corner(series, axes, (x0, x1), (y0, y1));
    macro_rules! draw {
        ($chart:expr) => {{
            let mut chart = $chart;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| fmt_tick(*v))
                .y_label_formatter(&|v| fmt_tick(*v))
                .x_desc(axes.x_label.as_str())
                .y_desc(axes.y_label.as_str())
                .label_style(("sans-serif", 16))
                .draw()
                .map_err(|e| e.to_string())?;
            for (k, s) in series.iter().enumerate() {
                let c = colors[k % colors.len()];
                let shown = |p: &(f64, f64)| {
                    p.0.is_finite() && p.1.is_finite() && (!axes.log_x || p.0 > 0.0) && (!axes.log_y || p.1 > 0.0)
                };
                let pts: Vec<(f64, f64)> = s.points.iter().cloned().filter(shown).collect();
                for (p, &(lo, hi)) in s.points.iter().zip(&s.y_bars) {
                    if shown(p) && lo.is_finite() && hi.is_finite() && hi > lo {
                        let lo = if axes.log_y { lo.max(y0) } else { lo };
                        chart
                            .draw_series(std::iter::once(PathElement::new(
                                vec![(p.0, lo), (p.0, hi.min(y1))],
                                c.stroke_width(1),
                            )))
                            .map_err(|e| e.to_string())?;
                    }
                }
                for (p, l) in s.points.iter().zip(&s.point_labels) {
                    if shown(p) {
                        chart
                            .draw_series(std::iter::once(
                                EmptyElement::at(*p)
                                    + Circle::new((0, 0), 3, c.filled())
                                    + Text::new(l.clone(), (5, -14), ("sans-serif", 12).into_font().color(&c)),
                            ))
                            .map_err(|e| e.to_string())?;
                    }
                }
                let anno = match s.style {
                    Style::Line => chart.draw_series(LineSeries::new(pts, c.stroke_width(2))),
                    Style::Dashed => chart.draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2))),
                    Style::Points => chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, c.filled()))),
                }
                .map_err(|e| e.to_string())?;
                anno.label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
            }
            chart
                .configure_series_labels()
                .position(corner)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 15))
                .draw()
                .map_err(|e| e.to_string())?;
        }};
    }
    let mut b = ChartBuilder::on(&root);
    b.caption(axes.title.as_str(), ("sans-serif", 22)).margin(15).x_label_area_size(50).y_label_area_size(80);
    match (axes.log_x, axes.log_y) {
        (false, false) => draw!(b.build_cartesian_2d(x0..x1, y0..y1).map_err(|e| e.to_string())?),
        (true, false) => draw!(b.build_cartesian_2d((x0..x1).log_scale(), y0..y1).map_err(|e| e.to_string())?),
        (false, true) => draw!(b.build_cartesian_2d(x0..x1, (y0..y1).log_scale()).map_err(|e| e.to_string())?),
        (true, true) => {
            draw!(b.build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale()).map_err(|e| e.to_string())?)
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// A segment of a force network: end points in data units and the force.
pub type Segment = ((f64, f64), (f64, f64), f64);

/// A force network: discs `(x, z, radius)` in data units and segments `((x1, z1), (x2, z2), force)`, drawn
/// with widths proportional to the force.
pub fn force_network(path: &Path, title: &str, discs: &[(f64, f64, f64)], segments: &[Segment]) -> Result<(), String> {
    register_font();
    let x0 = discs.iter().map(|d| d.0 - d.2).fold(f64::INFINITY, f64::min);
    let x1 = discs.iter().map(|d| d.0 + d.2).fold(f64::NEG_INFINITY, f64::max);
    let z0 = discs.iter().map(|d| d.1 - d.2).fold(f64::INFINITY, f64::min);
    let z1 = discs.iter().map(|d| d.1 + d.2).fold(f64::NEG_INFINITY, f64::max);
    let (w, h) = (1000u32, (1000.0 * (z1 - z0) / (x1 - x0)).clamp(300.0, 1600.0) as u32 + 80);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, z0..z1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("z (m)")
        .x_label_formatter(&|v| fmt_tick(*v))
        .y_label_formatter(&|v| fmt_tick(*v))
        .draw()
        .map_err(|e| e.to_string())?;
    let px = (w as f64 - 100.0) / (x1 - x0);
    chart
        .draw_series(
            discs
                .iter()
                .map(|d| Circle::new((d.0, d.1), (d.2 * px).max(1.0) as i32, RGBColor(170, 170, 170).stroke_width(1))),
        )
        .map_err(|e| e.to_string())?;
    let fmax = segments.iter().map(|s| s.2).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
    chart
        .draw_series(segments.iter().map(|s| {
            let t = s.2 / fmax;
            let c = RGBColor((255.0 * t) as u8, 0, (255.0 * (1.0 - t)) as u8);
            PathElement::new(vec![s.0, s.1], c.stroke_width((1.0 + 9.0 * t) as u32))
        }))
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::fmt_tick;

    #[test]
    fn ticks_are_compact_and_distinct() {
        assert_eq!(fmt_tick(1e-3), "1e-3");
        assert_eq!(fmt_tick(3.5e-7), "3.5e-7");
        assert_eq!(fmt_tick(4e-7), "4e-7");
        assert_eq!(fmt_tick(250.0), "250");
        assert_eq!(fmt_tick(0.125), "0.125");
        assert_ne!(fmt_tick(3.0e-7), fmt_tick(3.5e-7));
    }
}
