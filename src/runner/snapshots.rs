//! `members.png`: six snapshots of the first body's members seen from a camera that moves with its centre of
//! mass (as in the seed's Figures 4 and 5), each sphere with a marker turned by its own orientation, so
//! that the members' spins show: a rigid body's markers turn with it, a distance joint's on their own.
//! Drawn at the end of a run from `trajectory.xyz` (so a resumed run draws its whole history).

use crate::io::{Frame, Output, Result};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use plotters::prelude::*;
use std::path::Path;
use std::path::PathBuf;

/// Bodies with more members than this are not drawn (the picture is for small clusters).
pub const MAX_MEMBERS: usize = 30;

pub struct MemberPlot {
    pub xyz: PathBuf,
    pub png: PathBuf,
    /// Mass of every sphere, kg (for the centre of mass).
    pub masses: Vec<f64>,
    /// Gravity, m/s^2: "down" in the picture where the view allows.
    pub gravity: Vector3<f64>,
}

/// One sphere of one frame: centre, radius and orientation.
type Sphere = (Vector3<f64>, f64, UnitQuaternion<f64>);

/// The frames of `trajectory.xyz`: time and, per sphere of body 0, its index, centre, radius and
/// orientation.
fn read(text: &str) -> Vec<(f64, Vec<(usize, Sphere)>)> {
    let mut lines = text.lines();
    let mut frames = Vec::new();
    while let Some(count) = lines.next().and_then(|l| l.trim().parse::<usize>().ok()) {
        let header = lines.next().unwrap_or_default();
        let time = header.split_whitespace().find_map(|w| w.strip_prefix("Time=")).and_then(|t| t.parse().ok());
        let mut spheres = Vec::new();
        for i in 0..count {
            let v: Vec<f64> =
                lines.next().unwrap_or_default().split_whitespace().skip(1).filter_map(|w| w.parse().ok()).collect();
            // pos 3, radius, velo 3, omega 3, orientation (x, y, z, w), ..., body last
            if v.len() >= 21 && v.last() == Some(&0.0) {
                let q = nalgebra::Quaternion::new(v[13], v[10], v[11], v[12]);
                spheres.push((i, (Vector3::new(v[0], v[1], v[2]), v[3], UnitQuaternion::from_quaternion(q))));
            }
        }
        match time {
            Some(t) if !spheres.is_empty() => frames.push((t, spheres)),
            _ => {}
        }
    }
    frames
}

/// The picture's axes `(right, up, view)`: the view along the members' largest principal axis (the normal
/// of a planar cluster); where that is not unique (collinear members), the one across gravity; "up"
/// against gravity where it lies in the picture.
fn view_axes(arms: &[Vector3<f64>], gravity: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let inertia: Matrix3<f64> = arms.iter().map(|r| Matrix3::identity() * r.norm_squared() - r * r.transpose()).sum();
    let e = inertia.symmetric_eigen();
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| e.eigenvalues[b].total_cmp(&e.eigenvalues[a]));
    let top = e.eigenvalues[order[0]];
    let mut view = e.eigenvectors.column(order[0]).into_owned();
    if (top - e.eigenvalues[order[1]]).abs() <= 1e-6 * top.abs() {
        // collinear: look across both the line and gravity
        let line = e.eigenvectors.column(order[2]).into_owned();
        let across = line.cross(gravity);
        if across.norm() > 1e-9 * gravity.norm() {
            view = across.normalize();
        }
    }
    // a right-handed picture whose "right" leans to +x (or +y): the view from the side of -y
    if view.dot(&Vector3::y()) > 0.0 || (view.y.abs() < 1e-9 && view.dot(&Vector3::z()) < 0.0) {
        view = -view;
    }
    let down = gravity - view * view.dot(gravity);
    let up = if down.norm() > 1e-6 * gravity.norm() {
        -down.normalize()
    } else {
        view.cross(&Vector3::x()).try_normalize(1e-9).unwrap_or(Vector3::y())
    };
    (up.cross(&view), up, view)
}

impl MemberPlot {
    pub fn draw(&self) -> std::result::Result<(), String> {
        crate::plot::register_font();
        let text = std::fs::read_to_string(&self.xyz).map_err(|e| e.to_string())?;
        let frames = read(&text);
        if frames.len() < 2 {
            return Err("fewer than two frames".into());
        }
        let centre = |s: &[(usize, Sphere)]| {
            let m: f64 = s.iter().map(|(i, _)| self.masses[*i]).sum();
            s.iter().map(|(i, p)| p.0 * self.masses[*i]).sum::<Vector3<f64>>() / m
        };
        let first = &frames[0].1;
        let c0 = centre(first);
        let (right, up, _) = view_axes(&first.iter().map(|(_, p)| p.0 - c0).collect::<Vec<_>>(), &self.gravity);
        let extent = frames
            .iter()
            .flat_map(|(_, s)| {
                let c = centre(s);
                s.iter().map(move |(_, p)| (p.0 - c).norm() + p.1)
            })
            .fold(0.0, f64::max)
            * 1.1;
        let panels = 6;
        let root = BitMapBackend::new(&self.png, (260 * panels as u32, 330)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (title, body) = root.split_vertically(40);
        title
            .titled("Members seen from their centre of mass (markers turn with each sphere)", ("sans-serif", 20))
            .map_err(|e| e.to_string())?;
        let colours = [RGBColor(200, 60, 60), RGBColor(60, 90, 200), RGBColor(60, 160, 80), RGBColor(200, 140, 0)];
        for (k, area) in body.split_evenly((1, panels)).iter().enumerate() {
            let (time, spheres) = &frames[k * (frames.len() - 1) / (panels - 1)];
            let c = centre(spheres);
            let mut chart = ChartBuilder::on(area)
                .caption(format!("t = {} s", crate::plot::fmt_tick(*time)), ("sans-serif", 15))
                .margin(8)
                .build_cartesian_2d(-extent..extent, -extent..extent)
                .map_err(|e| e.to_string())?;
            let project = |x: Vector3<f64>| (x.dot(&right), x.dot(&up));
            for (n, (_, (x, a, q))) in spheres.iter().enumerate() {
                let (px, py) = project(x - c);
                let colour = colours[n % colours.len()];
                let rim: Vec<(f64, f64)> = (0..=48)
                    .map(|s| {
                        let t = s as f64 / 48.0 * std::f64::consts::TAU;
                        (px + a * t.cos(), py + a * t.sin())
                    })
                    .collect();
                chart
                    .draw_series(std::iter::once(Polygon::new(rim.clone(), colour.mix(0.35))))
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(std::iter::once(PathElement::new(rim, colour.stroke_width(2))))
                    .map_err(|e| e.to_string())?;
                // the sphere's own "right" and "up" turned with it: a line and a dot on its rim
                let (mx, my) = project(q * right * *a);
                let (dx, dy) = project(q * up * (0.7 * a));
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(px, py), (px + mx, py + my)],
                        BLACK.stroke_width(3),
                    )))
                    .map_err(|e| e.to_string())?;
                let dot: Vec<(f64, f64)> = (0..=16)
                    .map(|s| {
                        let t = s as f64 / 16.0 * std::f64::consts::TAU;
                        (px + dx + 0.12 * a * t.cos(), py + dy + 0.12 * a * t.sin())
                    })
                    .collect();
                chart.draw_series(std::iter::once(Polygon::new(dot, BLACK.filled()))).map_err(|e| e.to_string())?;
            }
        }
        root.present().map_err(|e| e.to_string())
    }
}

/// A picture drawn once at the end of a run from what the run wrote (`members.png`, `paths.png`): it
/// writes nothing per frame, and a failure to draw is a warning, not a failed run (the data stays).
pub struct AtEnd<D: Fn() -> std::result::Result<(), String>> {
    pub what: &'static str,
    pub png: PathBuf,
    pub draw: D,
}

impl<D: Fn() -> std::result::Result<(), String>> Output for AtEnd<D> {
    fn write(&mut self, _: &Frame) -> Result<()> {
        Ok(())
    }

    fn finish(&mut self) -> Result<()> {
        if let Err(e) = (self.draw)() {
            eprintln!("warning: {} ({}) failed: {e}", self.what, Path::display(&self.png));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A horizontal dimer falling along -z is seen from across (the view along y), with gravity down; an
    /// L in the horizontal plane is seen from above.
    #[test]
    fn the_view_looks_across_a_dimer_and_onto_a_planar_cluster() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let (right, up, view) = view_axes(&[Vector3::new(-1.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0)], &g);
        assert!((view.y.abs() - 1.0).abs() < 1e-12 && (up - Vector3::z()).norm() < 1e-12, "{view} {up}");
        assert!(right.x.abs() > 1.0 - 1e-12);
        let l = [Vector3::new(-1.0, -1.0, 0.0), Vector3::new(2.0, -1.0, 0.0), Vector3::new(-1.0, 2.0, 0.0)];
        let (_, up, view) = view_axes(&l, &g);
        assert!((view.z.abs() - 1.0).abs() < 1e-12 && up.z.abs() < 1e-12, "{view} {up}");
    }
}
