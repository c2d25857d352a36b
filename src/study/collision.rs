//! `dhd study collision`: the differential-settling collision efficiency of two spheres (docs/studies.md;
//! Batchelor 1982, Davis 1984). The first `[[particles]]` entry is the larger sphere, the second the smaller;
//! both settle under the scene's gravity with its hydrodynamics and colloidal forces, non-Brownian.
//!
//! In the larger sphere's frame the smaller one approaches at the isolated spheres' relative velocity `w`.
//! Each trajectory starts it `start_distance` (in `a1 + a2`) upstream along `w`, at an offset `y` across it,
//! and ends when it collides (gap below the floor: the van der Waals `minimum_gap`, else the roughness times
//! the mean radius), passes (two contact distances downstream) or times out. The limiting offset `y_c` is found
//! by bisection, and the efficiency is `(y_c / (a1 + a2))^2`, relative to the geometric rate. Relative
//! trajectories bend as `1/r` far upstream, so the efficiency from a finite start converges as
//! `1/start_distance`: the study bisects from half, once and twice the start distance and extrapolates
//! (`2 E(2d) - E(d)`), the extrapolation from the nearer pair being its error estimate. Each bisection stops
//! at a third of `tolerance` (relative on the efficiency), so that the extrapolation keeps it.

use super::StudyFile;
use crate::forces::van_der_waals::Partner;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::Path;

/// How a trajectory ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    Collided,
    Passed,
    TimedOut,
}

/// One trajectory: its start offset (m), outcome, duration (s), smallest gap (m) and path in the larger
/// sphere's frame (along `w` and off its axis, in `a1 + a2`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Trajectory {
    /// Start distance, in `a1 + a2`.
    pub start_distance: f64,
    pub offset: f64,
    pub outcome: Outcome,
    pub time: f64,
    pub min_gap: f64,
    /// Steps and sub-steps taken.
    pub steps: u64,
    pub substeps: u64,
    /// Not in `efficiency.json` (`limiting.csv` and the figure have it), but in a unit's.
    #[serde(skip_serializing, default)]
    pub path: Vec<(f64, f64)>,
}

/// The limiting offset found from one start distance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AtStart {
    /// In `a1 + a2`.
    pub start_distance: f64,
    /// `(y / (a1 + a2))^2` at the middle of the bracket.
    pub efficiency: f64,
    /// The largest offset that collided and the smallest that did not, m.
    pub bracket: [f64; 2],
}

/// The study's result (`efficiency.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Efficiency {
    /// `(y_c / (a1 + a2))^2` with `y_c` the limiting offset far upstream, extrapolated from the start distances.
    pub efficiency: f64,
    /// The difference between the extrapolations from the two nearer and the two farther start distances.
    pub extrapolation_error: f64,
    /// `y_c`, m.
    pub offset: f64,
    /// The efficiency from each start distance (half, once and twice `start_distance`).
    pub at_start: Vec<AtStart>,
    pub radii: [f64; 2],
    /// The isolated spheres' relative settling speed, m/s.
    pub relative_speed: f64,
    /// The attraction number `Q = A / ((4/3) pi (rho_p - rho_f) g a1^4)` (with van der Waals).
    pub attraction_number: Option<f64>,
    pub tolerance: f64,
    pub floor: f64,
    pub model: String,
    pub trajectories: Vec<Trajectory>,
}

/// The study's settings, from `[study]`.
#[derive(Clone)]
struct Setup {
    a: [f64; 2],
    /// Unit relative velocity of the smaller sphere and a unit vector across it.
    along: Vector3<f64>,
    across: Vector3<f64>,
    speed: f64,
    start: f64,
    max_time: f64,
    floor: f64,
}

/// Runs the study of `study`'s scene (a line per trajectory on stderr if `progress`).
pub fn run(study: &StudyFile, progress: bool) -> Result<Efficiency, String> {
    super::work::alone::<Prepared>(study, progress)
}

/// A study ready to run: three units, the bisections from half, once and twice the start distance.
pub struct Prepared {
    study: StudyFile,
    setup: Setup,
    tolerance: f64,
    progress: bool,
}

/// One start distance: its limiting offset and the trajectories that found it (with their paths).
#[derive(Serialize, Deserialize)]
pub struct Unit {
    at_start: AtStart,
    trajectories: Vec<Trajectory>,
    paths: Vec<Vec<(f64, f64)>>,
}

fn prepare(study: &StudyFile, progress: bool) -> Result<Prepared, String> {
    study.known(&["start_distance", "tolerance", "max_time"])?;
    let s = &study.scene;
    let file = &study.file;
    if s.particles.len() != 2 {
        return Err(format!(
            "{file}: particles: the collision study takes two spheres, the larger first ({} given)",
            s.particles.len()
        ));
    }
    let (p1, p2) = (&s.particles[0], &s.particles[1]);
    if p2.radius > p1.radius {
        return Err(format!(
            "{file}: particles.1.radius = {:e}: the second sphere must be the smaller (the first is {:e} m); swap them",
            p2.radius, p1.radius
        ));
    }
    if s.fluid.temperature > 0.0 {
        return Err(format!(
            "{file}: fluid.temperature = {}: the collision study is non-Brownian; set it to 0",
            s.fluid.temperature
        ));
    }
    let system = s.system();
    let g = system.gravity;
    let mu = system.fluid.viscosity;
    let settle = |i: usize| {
        let p = &system.particles[i];
        g * (p.mass() - system.fluid.density * p.volume()) / (6.0 * PI * mu * p.radius)
    };
    let w = settle(1) - settle(0);
    if w.norm() == 0.0 {
        return Err(format!(
            "{file}: gravity.acceleration: the spheres settle at the same velocity ({:?} m/s): no differential settling; \
             give them gravity and different sizes or densities",
            settle(0).as_slice()
        ));
    }
    let along = w.normalize();
    let helper = if along.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let across = (helper - along * along.dot(&helper)).normalize();
    let a = [p1.radius, p2.radius];
    let contact = a[0] + a[1];
    let start = study.positive("start_distance", 100.0, "in a1 + a2")?;
    if start < 3.0 {
        return Err(format!("{file}: study.start_distance = {start}: start at least 3 contact distances upstream"));
    }
    let tolerance = study.positive("tolerance", 1e-3, "relative, on the limiting offset")?;
    let passage = (start + 2.0) * contact / w.norm();
    let max_time = study.positive("max_time", 3.0 * passage, "s")?;
    let floor = match s.van_der_waals() {
        Some(v) => v.floor(a[0], Partner::Sphere(a[1])),
        None => s.hydrodynamics.roughness * 0.5 * contact,
    };
    let setup = Setup { a, along, across, speed: w.norm(), start, max_time, floor };
    Ok(Prepared { study: study.clone(), setup, tolerance, progress })
}

impl super::work::Work for Prepared {
    type Unit = Unit;
    type Output = Efficiency;
    const KIND: &'static str = "collision";
    const BAR: bool = false;

    fn prepare(study: &StudyFile, _out: &Path, progress: bool) -> Result<Prepared, String> {
        prepare(study, progress)
    }

    fn units(&self) -> usize {
        3
    }

    /// The limiting offset from `d/2`, `d` or `2d` (`k` = 0, 1, 2), each bisection to a third of the tolerance.
    fn unit(&self, k: usize) -> Result<Unit, String> {
        let s = &self.setup;
        let d = s.start * [0.5, 1.0, 2.0][k];
        let setup = Setup { start: d, max_time: s.max_time * (d + 2.0) / (s.start + 2.0), ..s.clone() };
        let mut trajectories = Vec::new();
        let (lo, hi) = limiting(&self.study, &setup, self.tolerance / 3.0, self.progress, &mut trajectories)?;
        let contact = s.a[0] + s.a[1];
        let at_start =
            AtStart { start_distance: d, efficiency: (0.5 * (lo + hi) / contact).powi(2), bracket: [lo, hi] };
        let paths = trajectories.iter_mut().map(|t| std::mem::take(&mut t.path)).collect();
        Ok(Unit { at_start, trajectories, paths })
    }

    /// The offset far upstream from the three start distances: `E(d) = E_inf + c / d + ...`, so
    /// `E_inf = 2 E(2d) - E(d)`, with the same extrapolation from `(d/2, d)` as its error.
    fn finish(&self, units: Vec<Unit>) -> Result<Efficiency, String> {
        let (s, a) = (&self.study.scene, self.setup.a);
        let mut trajectories = Vec::new();
        let mut at_start = Vec::new();
        for u in units {
            at_start.push(u.at_start);
            trajectories.extend(u.trajectories.into_iter().zip(u.paths).map(|(t, path)| Trajectory { path, ..t }));
        }
        let e: Vec<f64> = at_start.iter().map(|a| a.efficiency).collect();
        let (near, far) = (2.0 * e[1] - e[0], 2.0 * e[2] - e[1]);
        let g = Vector3::from(s.gravity.acceleration);
        let attraction_number = s.van_der_waals.as_ref().filter(|_| g.norm() > 0.0).map(|v| {
            v.hamaker / (4.0 / 3.0 * PI * (s.particles[0].density - s.fluid.density) * g.norm() * a[0].powi(4))
        });
        Ok(Efficiency {
            efficiency: far,
            extrapolation_error: (far - near).abs(),
            offset: (a[0] + a[1]) * far.max(0.0).sqrt(),
            at_start,
            radii: a,
            relative_speed: self.setup.speed,
            attraction_number,
            tolerance: self.tolerance,
            floor: self.setup.floor,
            model: s.hydrodynamics.model.to_string(),
            trajectories,
        })
    }

    fn write(output: &Efficiency, out: &Path) -> Result<(), String> {
        write(output, out)
    }

    fn write_sweep(key: &str, values: &[f64], outputs: &[Efficiency], out: &Path) -> Result<(), String> {
        sweep(key, values, outputs, out)
    }

    fn report(r: &Efficiency) -> String {
        let mut text = String::new();
        for a in &r.at_start {
            text.push_str(&format!(
                "from {} contact distances upstream: efficiency {:.6}\n",
                a.start_distance, a.efficiency
            ));
        }
        text.push_str(&format!(
            "collision efficiency {:.5} +- {:.1e} (extrapolated from three start distances; limiting offset {:.5e} m, {} trajectories)",
            r.efficiency,
            r.extrapolation_error.max(r.tolerance * r.efficiency),
            r.offset,
            r.trajectories.len()
        ));
        text
    }

    fn line(r: &Efficiency) -> String {
        format!("collision efficiency {:.5} +- {:.1e}", r.efficiency, r.extrapolation_error)
    }
}

/// The bracket `[lo, hi]` of the limiting offset from one start distance, to `tolerance` (relative on the
/// efficiency): `lo` collides (or is 0 and nothing collides), `hi` does not.
fn limiting(
    study: &StudyFile,
    setup: &Setup,
    tolerance: f64,
    progress: bool,
    trajectories: &mut Vec<Trajectory>,
) -> Result<(f64, f64), String> {
    let contact = setup.a[0] + setup.a[1];
    let mut follow = |y: f64| -> Result<bool, String> {
        let t = trajectory(study, setup, y)?;
        if progress {
            eprintln!(
                "start {} (a1 + a2), offset {:.6}: {:?} after {:.4e} s",
                setup.start,
                y / contact,
                t.outcome,
                t.time
            );
        }
        let hit = t.outcome == Outcome::Collided;
        trajectories.push(t);
        Ok(hit)
    };
    let (mut lo, mut hi) = (0.0, contact);
    while follow(hi)? {
        lo = hi;
        hi *= 2.0;
        if hi > 64.0 * contact {
            return Err(format!(
                "{}: spheres collide from offsets beyond 64 contact distances; the attraction is too strong for this study",
                study.file
            ));
        }
    }
    super::bisect(lo, hi, tolerance, follow)
}

/// One trajectory from offset `y`.
fn trajectory(study: &StudyFile, setup: &Setup, y: f64) -> Result<Trajectory, String> {
    let contact = setup.a[0] + setup.a[1];
    let mut scene = study.scene.clone();
    let rel0 = -setup.along * (setup.start * contact) + setup.across * y;
    scene.particles[0].position = [0.0; 3];
    scene.particles[1].position = [rel0.x, rel0.y, rel0.z];
    let mut sim = scene.simulation();
    let mut path = Vec::new();
    let mut min_gap = f64::INFINITY;
    let record = |rel: &Vector3<f64>, path: &mut Vec<(f64, f64)>| {
        let z = rel.dot(&setup.along);
        path.push((z / contact, (rel - setup.along * z).norm() / contact));
    };
    record(&rel0, &mut path);
    let dt = sim.dt;
    loop {
        // near the larger sphere the steps shrink to a tenth of the gap at the approach speed, so that the
        // collision is seen when the gap crosses the floor, not a step later inside the other sphere
        let (x, s) = (&sim.system.state.positions, &sim.system.state);
        let rel = x[1] - x[0];
        let approach = -(s.translational(1) - s.translational(0)).dot(&rel.normalize());
        let gap = rel.norm() - contact;
        sim.dt = if approach > 0.0 { dt.min((0.1 * gap / approach).max(1e-6 * dt)) } else { dt };
        sim.step().map_err(|e| format!("{}: the trajectory from offset {y:e} m failed: {e}", study.file))?;
        let x = &sim.system.state.positions;
        let rel = x[1] - x[0];
        let gap = rel.norm() - contact;
        min_gap = min_gap.min(gap);
        // a point per step near the larger sphere, every tenth far from it
        if rel.norm() < 3.0 * contact || sim.system.state.step.is_multiple_of(10) {
            record(&rel, &mut path);
        }
        let t = sim.system.state.time;
        let outcome = if gap < setup.floor {
            Outcome::Collided
        } else if rel.dot(&setup.along) > 2.0 * contact {
            Outcome::Passed
        } else if t > setup.max_time {
            Outcome::TimedOut
        } else {
            continue;
        };
        record(&rel, &mut path);
        let (steps, substeps) = (sim.system.state.step, sim.substeps);
        return Ok(Trajectory {
            start_distance: setup.start,
            offset: y,
            outcome,
            time: t,
            min_gap,
            steps,
            substeps,
            path,
        });
    }
}

/// Writes `efficiency.json`, `limiting.csv` (the path from the largest colliding offset) and `trajectories.png`.
pub fn write(result: &Efficiency, out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let json = serde_json::to_string_pretty(result).map_err(|e| e.to_string())?;
    crate::io::write_text(&out.join("efficiency.json"), &json).map_err(|e| e.to_string())?;
    let limiting = result
        .trajectories
        .iter()
        .filter(|t| t.outcome == Outcome::Collided && t.start_distance == result.at_start[2].start_distance)
        .max_by(|p, q| p.offset.total_cmp(&q.offset));
    let mut csv = String::from("along,across\n");
    for (z, r) in limiting.map(|t| t.path.as_slice()).unwrap_or(&[]) {
        csv.push_str(&format!("{z:e},{r:e}\n"));
    }
    crate::io::write_text(&out.join("limiting.csv"), &csv).map_err(|e| e.to_string())?;
    use crate::plot::{Axes, Series, Style};
    let contact: Vec<(f64, f64)> = (0..=90).map(|k| (PI * k as f64 / 90.0 - PI / 2.0).sin_cos()).collect();
    let mut series = vec![Series::new("contact (distance a1 + a2)", contact, Style::Dashed)];
    for t in result.trajectories.iter().filter(|t| t.start_distance == result.at_start[2].start_distance) {
        let near: Vec<(f64, f64)> = t.path.iter().copied().filter(|p| p.0 > -3.0).collect();
        let name = format!("{:.4} ({:?})", t.offset / (result.radii[0] + result.radii[1]), t.outcome);
        series.push(Series::new(name, near, Style::Line));
    }
    let axes = Axes {
        title: format!("Collision trajectories: efficiency {:.4}", result.efficiency),
        x_label: "along the relative settling velocity / (a1 + a2)".into(),
        y_label: "off the axis / (a1 + a2)".into(),
        log_x: false,
        log_y: false,
    };
    crate::plot::xy_chart(&out.join("trajectories.png"), &axes, &series)
}

/// A sweep's table and figure (each point's outputs are in `out/K/`): `out/sweep.csv` and `out/sweep.png`
/// (efficiency against the swept value).
pub fn sweep(key: &str, numbers: &[f64], results: &[Efficiency], out: &Path) -> Result<(), String> {
    let mut csv = format!("{key},efficiency,extrapolation_error,offset,attraction_number,trajectories\n");
    for (x, r) in numbers.iter().zip(results) {
        let q = r.attraction_number.map_or(String::new(), |q| format!("{q:e}"));
        csv.push_str(&format!(
            "{x:e},{:e},{:e},{:e},{q},{}\n",
            r.efficiency,
            r.extrapolation_error,
            r.offset,
            r.trajectories.len()
        ));
    }
    crate::io::write_text(&out.join("sweep.csv"), &csv).map_err(|e| e.to_string())?;
    use crate::plot::{Axes, Series, Style};
    let points: Vec<(f64, f64)> = numbers.iter().zip(results).map(|(&x, r)| (x, r.efficiency)).collect();
    let errors = results.iter().map(|r| r.extrapolation_error.max(r.tolerance * r.efficiency)).collect();
    let axes = Axes {
        title: "Collision efficiency".into(),
        x_label: key.to_string(),
        y_label: "collision efficiency".into(),
        log_x: super::log_axis(numbers),
        log_y: false,
    };
    let series = [Series::new("dhd study collision", points, Style::Line).with_y_errors(errors)];
    crate::plot::xy_chart(&out.join("sweep.png"), &axes, &series)
}
