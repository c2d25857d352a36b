//! `dhd bench`: what a hydrodynamic wall costs (docs/physics.md §10.1). The wall adds Blake's image terms to
//! the assembly of the mobility and nothing to the dense algebra; with Brownian motion the mobility's
//! divergence brings the drift correction, which is the scheme's cost, not the wall's.

use super::{best, lattice_system};
use crate::geometry::Plane;
use crate::hydro::wall::blake::RpyWalls;
use crate::hydro::FarField;
use crate::hydro::{far_field::Rpy, Model};
use crate::integrate::Scheme;
use crate::simulation::Simulation;
use faer::Mat;
use nalgebra::Vector3;

#[derive(Clone, Debug)]
pub struct WallRow {
    pub n: usize,
    pub assembly: f64,
    pub assembly_wall: f64,
    pub step: f64,
    pub step_wall: f64,
    pub brownian: f64,
    pub brownian_wall: f64,
}

/// The lattice of [`lattice_system`] with its lowest layer 1.5 radii above a floor.
fn floor() -> Plane {
    Plane { point: Vector3::new(0.0, 0.0, -1.5e-6), normal: Vector3::z() }
}

fn step_time(n: usize, temperature: f64, wall: bool, reps: usize) -> f64 {
    let mut sys = lattice_system(n, temperature);
    if wall {
        sys.walls.push(floor());
    }
    let forces = crate::forces::for_system(&sys);
    let mut sim = Simulation::new(sys, Model::Rpy, Default::default(), forces, Scheme::DragImplicit.build(), 1e-6, 1);
    sim.step().expect("benchmark step");
    best(reps, || sim.step().expect("benchmark step"))
}

/// Assembly of the `rpy` mobility with and without a floor, and one drag-implicit step of each, without noise
/// and with it (the drift then adds two updates per step).
pub fn measure_wall(n: usize) -> WallRow {
    let sys = lattice_system(n, 298.15);
    let radii = sys.radii();
    let reps = if n <= 100 { 10 } else { 2 };
    let mut m = Mat::<f64>::zeros(6 * n, 6 * n);
    let x = &sys.state.positions;
    let assembly = best(reps, || Rpy.assemble_lower(m.as_mut(), x, &radii, 1e-3));
    let walls = RpyWalls::new(&[floor()]);
    let assembly_wall = best(reps, || walls.assemble_lower(m.as_mut(), x, &radii, 1e-3));
    drop(m);
    let reps = reps.min(3);
    WallRow {
        n,
        assembly,
        assembly_wall,
        step: step_time(n, 0.0, false, reps),
        step_wall: step_time(n, 0.0, true, reps),
        brownian: step_time(n, 298.15, false, reps),
        brownian_wall: step_time(n, 298.15, true, reps),
    }
}

pub fn wall_table(rows: &[WallRow]) -> String {
    let mut s = String::from(
        "A hydrodynamic floor under the lattice (`rpy`, lowest layer 1.5 radii above it): the assembly of the \
         mobility with Blake's images against free-space RPY, and one drag-implicit step with and without the \
         wall. Without noise the wall costs its image terms only; with noise the mobility's divergence brings \
         the drift (random finite differences: two more updates per step).\n\n\
         | N | assembly (s) | with wall (s) | ratio | step kT = 0 (s) | with wall (s) | ratio | Brownian step (s) | \
         with wall and drift (s) | ratio |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.3e} | {:.3e} | {:.2} | {:.3e} | {:.3e} | {:.2} | {:.3e} | {:.3e} | {:.2} |\n",
            r.n,
            r.assembly,
            r.assembly_wall,
            r.assembly_wall / r.assembly,
            r.step,
            r.step_wall,
            r.step_wall / r.step,
            r.brownian,
            r.brownian_wall,
            r.brownian_wall / r.brownian
        ));
    }
    s
}
