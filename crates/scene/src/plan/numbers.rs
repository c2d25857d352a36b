//! The numbers of a scene that decide what it needs (docs/planner.md): per particle size the relaxation time
//! against the step, the driven speed and its Stokes, Peclet and Reynolds numbers; for the scene the volume
//! fraction, the smallest gap and the step against the stiffest collision.

use crate::scene::{FlowSpec, Scene};
use dhd_core::geometry::CellList;
use dhd_core::system::System;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// Particles of one radius and density.
#[derive(Clone, Debug, PartialEq)]
pub struct SizeClass {
    pub radius: f64,
    pub density: f64,
    pub count: usize,
    /// Translational relaxation time `m / (6 pi mu a) = 2 rho_p a^2 / (9 mu)`, s.
    pub tau: f64,
    /// The largest speed relative to the fluid the scene drives a particle of this class at, m/s: the most of
    /// its settling speed, its applied force over Stokes' drag, the flow's velocity gradient times its radius
    /// (the relative velocity across it) and its initial velocity relative to the flow, over the class.
    pub speed: f64,
    /// What sets `speed`: "settling", "force", "flow gradient", "initial velocity" or "none".
    pub driven_by: &'static str,
}

impl SizeClass {
    /// `tau speed / a`: inertia against the time to cross a radius.
    pub fn stokes(&self) -> f64 {
        self.tau * self.speed / self.radius
    }
    /// `speed a / D`, `D = kT / (6 pi mu a)`: drift against diffusion over a radius (infinite without noise).
    pub fn peclet(&self, mu: f64, kt: f64) -> f64 {
        if kt > 0.0 {
            6.0 * PI * mu * self.radius * self.radius * self.speed / kt
        } else {
            f64::INFINITY
        }
    }
    /// `rho_f speed 2a / mu`: the particle Reynolds number (Stokes flow needs it small).
    pub fn reynolds(&self, rho_f: f64, mu: f64) -> f64 {
        rho_f * self.speed * 2.0 * self.radius / mu
    }
}

/// The smallest surface gap of the scene over the smaller radius, and between what.
#[derive(Clone, Debug, PartialEq)]
pub struct Gap {
    pub over_radius: f64,
    pub between: String,
}

#[derive(Clone, Debug)]
pub struct SceneNumbers {
    pub particles: usize,
    pub classes: Vec<SizeClass>,
    /// Sum of the spheres' volumes over `output.volume`, or over their bounding box.
    pub volume_fraction: f64,
    pub volume_basis: &'static str,
    /// `None` when nothing is within 10 radii of anything.
    pub smallest_gap: Option<Gap>,
    /// `dt` over the shortest Hertz collision time at the driven speeds; `None` without contact materials.
    pub dt_over_collision: Option<f64>,
}

/// The numbers of `scene` (its system built, no hydrodynamics: cheap at any size).
pub fn numbers(scene: &Scene) -> SceneNumbers {
    let system = scene.system();
    let mu = scene.fluid.viscosity;
    let speeds = driven(scene, &system);
    let mut classes: Vec<SizeClass> = Vec::new();
    for (p, &(speed, by)) in system.particles.iter().zip(&speeds) {
        match classes.iter_mut().find(|c| c.radius == p.radius && c.density == p.density) {
            Some(c) => {
                c.count += 1;
                if speed > c.speed {
                    (c.speed, c.driven_by) = (speed, by);
                }
            }
            None => classes.push(SizeClass {
                radius: p.radius,
                density: p.density,
                count: 1,
                tau: 2.0 * p.density * p.radius * p.radius / (9.0 * mu),
                speed,
                driven_by: by,
            }),
        }
    }
    let solid: f64 = system.particles.iter().map(|p| 4.0 / 3.0 * PI * p.radius.powi(3)).sum();
    let (volume, volume_basis) = match scene.output.volume {
        Some(v) => (v, "output.volume"),
        None if system.len() > 1 => (bounding_box(&system), "the spheres' bounding box"),
        None => (f64::NAN, "one particle and no output.volume"),
    };
    let dt_over_collision = dt_over_collision(scene, &system, &speeds);
    SceneNumbers {
        particles: system.len(),
        classes,
        volume_fraction: solid / volume,
        volume_basis,
        smallest_gap: smallest_gap(scene, &system),
        dt_over_collision,
    }
}

/// `dt` over the shortest Hertz collision time at the driven `speeds`; `None` without contact materials.
pub fn dt_over_collision(scene: &Scene, system: &System, speeds: &[(f64, &'static str)]) -> Option<f64> {
    scene.contact().and_then(|c| {
        (0..system.len())
            .filter_map(|i| c.shortest_collision(system, i, speeds[i].0.max(1e-12)))
            .reduce(f64::min)
            .map(|t| scene.integrator.dt / t)
    })
}

/// Each particle's driven speed relative to the fluid and what sets it (see [`SizeClass::speed`]).
pub fn driven(scene: &Scene, system: &System) -> Vec<(f64, &'static str)> {
    let mu = scene.fluid.viscosity;
    let g = Vector3::from(scene.gravity.acceleration);
    system
        .particles
        .iter()
        .zip(&scene.particles)
        .zip(&system.state.positions)
        .map(|((p, spec), x)| {
            let drag = 6.0 * PI * mu * p.radius;
            let volume = 4.0 / 3.0 * PI * p.radius.powi(3);
            let settling = ((p.density - scene.fluid.density) * volume * g).norm() / drag;
            let force = Vector3::from(spec.force).norm() / drag;
            let launched = (Vector3::from(spec.velocity) - system.flow.velocity(x)).norm();
            let gradient = if system.flow.is_zero() {
                0.0
            } else {
                dhd_core::flow::central_gradient(&*system.flow, x, 1e-3 * p.radius).norm() * p.radius
            };
            [(settling, "settling"), (force, "force"), (gradient, "flow gradient"), (launched, "initial velocity")]
                .into_iter()
                .fold((0.0, "none"), |best, c| if c.0 > best.0 { c } else { best })
        })
        .collect()
}

fn bounding_box(system: &System) -> f64 {
    let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
    for (p, x) in system.particles.iter().zip(&system.state.positions) {
        lo = lo.inf(&x.add_scalar(-p.radius));
        hi = hi.sup(&x.add_scalar(p.radius));
    }
    (hi - lo).product()
}

/// The smallest gap between spheres (within 10 of the larger radius), to a wall or to a collector, over the
/// smaller radius of the two.
fn smallest_gap(scene: &Scene, system: &System) -> Option<Gap> {
    let x = &system.state.positions;
    let a = |i: usize| system.particles[i].radius;
    let amax = system.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
    let mut best: Option<Gap> = None;
    let mut offer = |over_radius: f64, between: &dyn Fn() -> String| {
        if best.as_ref().is_none_or(|b| over_radius < b.over_radius) {
            best = Some(Gap { over_radius, between: between() });
        }
    };
    let mut cells = CellList::new();
    for &(i, j) in cells.pairs_within(x, 12.0 * amax, |i, j| 11.0 * a(i).max(a(j))) {
        let gap = (x[i] - x[j]).norm() - a(i) - a(j);
        offer(gap / a(i).min(a(j)), &|| format!("particles {} and {}", i.min(j), i.max(j)));
    }
    for (k, w) in scene.walls.iter().enumerate() {
        for (i, xi) in x.iter().enumerate() {
            let h = (xi - Vector3::from(w.point)).dot(&Vector3::from(w.normal));
            offer((h - a(i)) / a(i), &|| format!("particle {i} and walls.{k}"));
        }
    }
    if let Some(FlowSpec::Happel { centre, radius, .. } | FlowSpec::Sphere { centre, radius, .. }) = &scene.flow {
        for (i, xi) in x.iter().enumerate() {
            let gap = (xi - Vector3::from(*centre)).norm() - radius - a(i);
            offer(gap / a(i), &|| format!("particle {i} and the collector"));
        }
    }
    best.filter(|g| g.over_radius <= 10.0)
}

/// The numbers as lines of a table (docs/planner.md).
pub fn table(scene: &Scene, n: &SceneNumbers) -> Vec<String> {
    let (mu, kt, rho) = (scene.fluid.viscosity, dhd_core::system::K_B * scene.fluid.temperature, scene.fluid.density);
    let dt = scene.integrator.dt;
    let mut out = vec![
        if n.volume_fraction.is_nan() {
            format!("{} particle; volume fraction undefined ({})", n.particles, n.volume_basis)
        } else {
            format!("{} particles; volume fraction {:.3e} (over {})", n.particles, n.volume_fraction, n.volume_basis)
        },
        match &n.smallest_gap {
            Some(g) => format!("smallest gap / radius {:.3e} ({})", g.over_radius, g.between),
            None => "smallest gap / radius: above 10 (nothing near anything)".to_string(),
        },
        match n.dt_over_collision {
            Some(r) => format!("dt / t_c of the stiffest contact: {r:.3e} (Hertz, at the driven speeds)"),
            None => "dt / t_c: no contact materials".to_string(),
        },
        "| radius (m) | density | count | dt / tau | speed (m/s) | driven by | Stokes | Peclet | Reynolds |"
            .to_string(),
        "|---|---|---|---|---|---|---|---|---|".to_string(),
    ];
    for c in &n.classes {
        out.push(format!(
            "| {:.3e} | {} | {} | {:.3e} | {:.3e} | {} | {:.3e} | {:.3e} | {:.3e} |",
            c.radius,
            c.density,
            c.count,
            dt / c.tau,
            c.speed,
            c.driven_by,
            c.stokes(),
            c.peclet(mu, kt),
            c.reynolds(rho, mu)
        ));
    }
    out
}
