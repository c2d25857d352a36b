//! `paths.png`: the particles' paths around a collector (`[flow] kind = "happel"` or `"sphere"`), in the
//! meridian plane of the axisymmetric flow: distance from the axis across, position along the approach
//! velocity downwards, both in collector radii, with the collector and Happel's cell drawn to scale. Drawn
//! at the end of a run from `trajectory.xyz` (so a resumed run draws its whole history).

use nalgebra::Vector3;
use plotters::prelude::*;
use std::path::PathBuf;

/// At most this many particles are drawn (the first ones).
const MAX_PATHS: usize = 200;

pub struct PathPlot {
    pub xyz: PathBuf,
    pub png: PathBuf,
    pub centre: Vector3<f64>,
    /// Unit approach direction.
    pub axis: Vector3<f64>,
    /// Collector radius and cell radius (infinite for an isolated sphere), m.
    pub radius: f64,
    pub cell: f64,
}

/// Per particle, its centres over the frames of `trajectory.xyz`.
fn read(text: &str) -> Vec<Vec<Vector3<f64>>> {
    let mut lines = text.lines();
    let mut paths: Vec<Vec<Vector3<f64>>> = Vec::new();
    while let Some(count) = lines.next().and_then(|l| l.trim().parse::<usize>().ok()) {
        lines.next();
        paths.resize(paths.len().max(count.min(MAX_PATHS)), Vec::new());
        for i in 0..count {
            let v: Vec<f64> = lines
                .next()
                .unwrap_or_default()
                .split_whitespace()
                .skip(1)
                .take(3)
                .filter_map(|w| w.parse().ok())
                .collect();
            if i < MAX_PATHS && v.len() == 3 {
                paths[i].push(Vector3::new(v[0], v[1], v[2]));
            }
        }
    }
    paths
}

impl PathPlot {
    pub fn draw(&self) -> std::result::Result<(), String> {
        crate::plot::register_font();
        let text = std::fs::read_to_string(&self.xyz).map_err(|e| e.to_string())?;
        let paths = read(&text);
        // meridian coordinates: (distance from the axis, -position along the axis), in collector radii
        let meridian = |x: &Vector3<f64>| {
            let d = (x - self.centre) / self.radius;
            let along = d.dot(&self.axis);
            ((d - self.axis * along).norm(), -along)
        };
        // Happel's cell and a margin (paths beyond it, in the approach stream, are cut); an isolated sphere's
        // view reaches the farthest particle, up to ten collector radii
        let reach = paths.iter().flatten().map(|x| (x - self.centre).norm() / self.radius).fold(1.0, f64::max);
        let extent = if self.cell.is_finite() { 1.25 * self.cell / self.radius } else { 1.05 * reach.min(10.0) };
        // about equal scales across and along: the plot area is half as wide as it is tall
        let root = BitMapBackend::new(&self.png, (490, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .caption("Paths around the collector (meridian plane; flow downwards)", ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..extent, -extent..extent)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("distance from the axis / collector radius")
            .y_desc("position against the flow / collector radius")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        let arc = |r: f64| {
            (0..=90).map(move |k| {
                (r * (k as f64 * std::f64::consts::PI / 90.0).sin(), r * (k as f64 * std::f64::consts::PI / 90.0).cos())
            })
        };
        let collector: Vec<(f64, f64)> = arc(1.0).collect();
        chart
            .draw_series(std::iter::once(Polygon::new(collector, RGBColor(150, 150, 150).filled())))
            .map_err(|e| e.to_string())?;
        if self.cell.is_finite() {
            chart
                .draw_series(DashedLineSeries::new(arc(self.cell / self.radius), 6, 4, BLACK.stroke_width(1)))
                .map_err(|e| e.to_string())?;
        }
        for (i, p) in paths.iter().enumerate() {
            let colour = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(p.iter().map(meridian), colour.stroke_width(2)))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())
    }
}
