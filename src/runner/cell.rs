//! Watching particles against a collector flow's domain (docs/physics.md §10): Happel's flow holds inside
//! its cell only, so a particle that leaves the cell is reported (once per particle and event), not silently
//! kept; one that reaches the collector's surface too (a deposit where the collector has a material).

use crate::scene::{FlowSpec, Scene};
use crate::simulation::Simulation;
use nalgebra::Vector3;

/// One report: the particle, what happened, the step and time.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Exit {
    pub particle: usize,
    pub event: &'static str,
    pub step: u64,
    pub time: f64,
}

pub struct CellWatch {
    centre: Vector3<f64>,
    /// The approach direction.
    axis: Vector3<f64>,
    radius: f64,
    cell: f64,
    reported: Vec<[bool; 2]>,
    pub exits: Vec<Exit>,
}

impl CellWatch {
    /// A watch for scenes with a collector flow.
    pub fn new(scene: &Scene) -> Option<Self> {
        let (c, radius, cell, u) = scene.flow.as_ref().and_then(FlowSpec::collector)?;
        let axis = Vector3::new(u[0], u[1], u[2]).normalize();
        let reported = vec![[false; 2]; scene.particles.len()];
        Some(CellWatch { centre: Vector3::new(c[0], c[1], c[2]), axis, radius, cell, reported, exits: Vec::new() })
    }

    /// Checks every particle after a step; returns the new reports, as one line each.
    pub fn check(&mut self, sim: &Simulation) -> Vec<String> {
        let s = &sim.system.state;
        let mut lines = Vec::new();
        for (i, x) in s.positions.iter().enumerate() {
            let d = (x - self.centre).norm();
            let left = if (x - self.centre).dot(&self.axis) > 0.0 {
                "left the cell downstream"
            } else {
                "left the cell upstream"
            };
            let events = [
                (d > self.cell, left),
                (d < self.radius + sim.system.particles[i].radius, "reached the collector's surface"),
            ];
            for (k, (happened, event)) in events.into_iter().enumerate() {
                if happened && !self.reported[i][k] {
                    self.reported[i][k] = true;
                    self.exits.push(Exit { particle: i, event, step: s.step, time: s.time });
                    lines.push(format!("particle {i} {event} at step {} (t = {:e} s)", s.step, s.time));
                }
            }
        }
        lines
    }
}
