//! Groups of spheres far apart as separate dense hydrodynamics (docs/planner.md §3, "Blocks").
//!
//! Spheres closer than `gap` (relative gap `(r - a_i - a_j) / ((a_i + a_j) / 2)`, the unit of
//! `lubrication_cutoff`) to another of a group belong to it (single linkage). Each group gets its own
//! [`Hydrodynamics`] on a system of its spheres alone, so `R` is block diagonal and an update costs
//! `sum n_k^3` instead of `N^3`. The far field the groups induce on each other is added back as a flow:
//! sphere `i` of group `A` sees `sum_{j not in A} M_ij Q_j`, with `M_ij` the far field's pair blocks and `Q_j`
//! the non-hydrodynamic force and torque on sphere `j`, the force it exerts on the fluid in Stokes flow.
//!
//! What that leaves out, all estimated by the planner: for `rpy` without near field and without inertia the
//! velocities are exact (`U = M Q` either way); a near field inside the groups makes the error second
//! order (the coupling velocity times the near field's share of the groups' motion); inertia makes the
//! force on the fluid lag `Q` for a relaxation time; and the Brownian displacements of different groups
//! are uncorrelated (in the full model they correlate through `M_ij`).
//!
//! The grouping is recomputed at every update and the groups rebuilt (allocating) only when it changes.

use super::{Hydrodynamics, NotPositiveDefinite};
use crate::geometry::CellList;
use crate::mass::Mass;
use crate::system::System;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::sync::Mutex;

/// The groups of spheres of a configuration: `of[i]` is the group of sphere `i`; groups are numbered in the
/// order of their first sphere. `gap` is relative, as `lubrication_cutoff`.
pub fn partition(positions: &[Vector3<f64>], radii: &[f64], gap: f64, cells: &mut CellList) -> Vec<usize> {
    let mut of = Vec::new();
    partition_into(positions, radii, gap, cells, &mut Vec::new(), &mut of);
    of
}

/// [`partition`] into `of`, with `root` as scratch (both caller-owned, resized here).
fn partition_into(
    positions: &[Vector3<f64>],
    radii: &[f64],
    gap: f64,
    cells: &mut CellList,
    root: &mut Vec<usize>,
    of: &mut Vec<usize>,
) {
    let n = positions.len();
    let reach = |i: usize, j: usize| 0.5 * (radii[i] + radii[j]) * (2.0 + gap);
    let largest = radii.iter().cloned().fold(0.0, f64::max);
    root.clear();
    root.extend(0..n);
    fn find(root: &mut [usize], mut i: usize) -> usize {
        while root[i] != i {
            root[i] = root[root[i]];
            i = root[i];
        }
        i
    }
    for &(i, j) in cells.pairs_within(positions, largest * (2.0 + gap), reach) {
        let (ri, rj) = (find(root, i), find(root, j));
        // the smaller index is the root, so a group's root is its first sphere
        root[ri.max(rj)] = ri.min(rj);
    }
    of.clear();
    of.resize(n, usize::MAX);
    let mut count = 0;
    for i in 0..n {
        let r = find(root, i);
        if of[r] == usize::MAX {
            of[r] = count;
            count += 1;
        }
        of[i] = of[r];
    }
}

/// One group: its spheres, a system of them alone, and its hydrodynamics.
struct Group {
    spheres: Vec<usize>,
    system: System,
    hydro: Hydrodynamics,
    /// The group's mass matrix, taken from the first [`Blocks::solve_shifted`] call.
    mass: Option<Mass>,
    /// Two scratch vectors of the group's length (behind a lock so that products can take `&self`).
    scratch: Mutex<[Vec<f64>; 2]>,
}

impl Group {
    fn gather(spheres: &[usize], x: &[f64], v: &mut [f64]) {
        for (k, &i) in spheres.iter().enumerate() {
            v[6 * k..6 * k + 6].copy_from_slice(&x[6 * i..6 * i + 6]);
        }
    }
    /// A failure of the group's matrices, its pivot named as a row of the whole system.
    fn in_system(spheres: &[usize], e: NotPositiveDefinite) -> NotPositiveDefinite {
        NotPositiveDefinite { matrix: e.matrix, pivot: 6 * spheres[e.pivot / 6] + e.pivot % 6 }
    }
    fn scatter(spheres: &[usize], v: &[f64], x: &mut [f64]) {
        for (k, &i) in spheres.iter().enumerate() {
            x[6 * i..6 * i + 6].copy_from_slice(&v[6 * k..6 * k + 6]);
        }
    }
}

/// The block-diagonal hydrodynamics of far-apart groups (the storage of a [`Hydrodynamics`] built with a
/// block gap). Every sphere is free (the scene refuses blocks with bodies and fixed spheres).
pub struct Blocks {
    gap: f64,
    of: Vec<usize>,
    groups: Vec<Group>,
    cells: CellList,
    /// Scratch for the regrouping at each update: the radii, the union-find roots, the new grouping.
    radii: Vec<f64>,
    root: Vec<usize>,
    next: Vec<usize>,
}

impl Blocks {
    pub fn new(gap: f64) -> Blocks {
        Blocks {
            gap,
            of: Vec::new(),
            groups: Vec::new(),
            cells: CellList::new(),
            radii: Vec::new(),
            root: Vec::new(),
            next: Vec::new(),
        }
    }

    pub fn gap(&self) -> f64 {
        self.gap
    }

    /// The group of each sphere at the last update.
    pub fn groups(&self) -> &[usize] {
        &self.of
    }

    /// The groups' sizes at the last update.
    pub fn sizes(&self) -> Vec<usize> {
        self.groups.iter().map(|g| g.spheres.len()).collect()
    }

    /// The groups are rebuilt at the next update (a correction or a far field was registered).
    pub fn invalidate(&mut self) {
        self.of.clear();
    }

    /// Regroups `system`'s spheres (rebuilding the groups with `make` when the grouping changed) and
    /// updates every group's hydrodynamics. A matrix that is not positive definite names the sphere of
    /// `system`.
    pub fn update(
        &mut self,
        system: &System,
        make: impl Fn(&System) -> Hydrodynamics,
    ) -> Result<(), NotPositiveDefinite> {
        self.radii.clear();
        self.radii.extend(system.particles.iter().map(|p| p.radius));
        let x = &system.state.positions;
        partition_into(x, &self.radii, self.gap, &mut self.cells, &mut self.root, &mut self.next);
        if self.next != self.of {
            std::mem::swap(&mut self.next, &mut self.of);
            let of = &self.of;
            let count = of.iter().max().map_or(0, |m| m + 1);
            let mut members = vec![Vec::new(); count];
            for (i, &g) in of.iter().enumerate() {
                members[g].push(i);
            }
            self.groups = members
                .into_iter()
                .map(|spheres| {
                    let sub = alone(system, &spheres);
                    let hydro = make(&sub);
                    let n = 6 * spheres.len();
                    Group { spheres, system: sub, hydro, mass: None, scratch: Mutex::new([vec![0.0; n], vec![0.0; n]]) }
                })
                .collect();
        }
        for g in &mut self.groups {
            for (k, &i) in g.spheres.iter().enumerate() {
                g.system.state.positions[k] = system.state.positions[i];
            }
            g.hydro.update(&g.system).map_err(|e| Group::in_system(&g.spheres, e))?;
        }
        Ok(())
    }

    /// `x = op(x)` group by group (a solve or a factor applied in place).
    pub fn in_place(&mut self, x: &mut [f64], mut op: impl FnMut(&mut Hydrodynamics, &mut [f64])) {
        for g in &mut self.groups {
            let a = &mut g.scratch.get_mut().unwrap_or_else(|e| e.into_inner())[0];
            Group::gather(&g.spheres, x, a);
            op(&mut g.hydro, a);
            Group::scatter(&g.spheres, a, x);
        }
    }

    /// `out = op(x)` group by group (a product).
    pub fn map(&self, x: &[f64], out: &mut [f64], op: impl Fn(&Hydrodynamics, &[f64], &mut [f64])) {
        for g in &self.groups {
            let mut guard = g.scratch.lock().unwrap_or_else(|e| e.into_inner());
            let [a, b] = &mut *guard;
            Group::gather(&g.spheres, x, a);
            op(&g.hydro, a, b);
            Group::scatter(&g.spheres, b, out);
        }
    }

    /// `(M_m + dt R) x = rhs` group by group.
    pub fn solve_shifted(&mut self, m: &Mass, dt: f64, rhs: &mut [f64]) -> Result<(), NotPositiveDefinite> {
        for g in &mut self.groups {
            let mass = g.mass.get_or_insert_with(|| {
                let d = m.diagonal();
                Mass::from_diagonal(g.spheres.iter().flat_map(|&i| d[6 * i..6 * i + 6].iter().copied()).collect())
            });
            let a = &mut g.scratch.get_mut().unwrap_or_else(|e| e.into_inner())[0];
            Group::gather(&g.spheres, rhs, a);
            g.hydro.solve_shifted(mass, dt, a).map_err(|e| Group::in_system(&g.spheres, e))?;
            Group::scatter(&g.spheres, a, rhs);
        }
        Ok(())
    }

    /// Adds to `out` (6N, the flow the spheres see) the far-field velocity the other groups induce at each
    /// sphere, `sum_{j not in A} M_ij q_j`, from the loads `q` (6N) on the spheres of `system`. Spheres are
    /// summed in parallel, each in a fixed order, so the result does not depend on the number of threads.
    pub fn add_coupling(&self, far: &dyn super::FarField, system: &System, q: &[f64], out: &mut [f64]) {
        if self.groups.len() < 2 {
            return;
        }
        let (x, p, mu) = (&system.state.positions, &system.particles, system.fluid.viscosity);
        let of = &self.of;
        let one = |(i, o): (usize, &mut [f64])| {
            for j in (0..x.len()).filter(|&j| of[j] != of[i]) {
                let b = far.pair(p[i].radius, p[j].radius, &x[i], &x[j], mu);
                let f = Vector3::new(q[6 * j], q[6 * j + 1], q[6 * j + 2]);
                let t = Vector3::new(q[6 * j + 3], q[6 * j + 4], q[6 * j + 5]);
                let (u, w) = (b.tt * f + b.tr * t, b.rt * f + b.rr * t);
                for k in 0..3 {
                    o[k] += u[k];
                    o[3 + k] += w[k];
                }
            }
        };
        if x.len() < 64 {
            out.chunks_mut(6).enumerate().for_each(one);
        } else {
            out.par_chunks_mut(6).enumerate().for_each(one);
        }
    }

    /// Bytes of the groups' dense matrices.
    pub fn dense_bytes(&self) -> u64 {
        self.groups.iter().map(|g| g.hydro.dense_bytes()).sum()
    }
}

/// A system of the spheres `spheres` of `system` alone, with its fluid, flow, gravity, walls and collector.
fn alone(system: &System, spheres: &[usize]) -> System {
    let particles = spheres.iter().map(|&i| system.particles[i].clone()).collect();
    let positions = spheres.iter().map(|&i| system.state.positions[i]).collect();
    let mut sub = System::at_rest(system.fluid.clone(), particles, positions);
    sub.flow = system.flow.clone();
    sub.gravity = system.gravity;
    sub.walls = system.walls.clone();
    sub.collector = system.collector.clone();
    sub
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Single linkage: a chain of spheres each within the gap of the next is one group however long; a
    /// sphere beyond the gap of all is its own; groups are numbered by their first sphere.
    #[test]
    fn groups_link_through_chains() {
        let x: Vec<_> = [0.0, 2.5, 5.0, 30.0, 7.4].iter().map(|&x| Vector3::new(x, 0.0, 0.0)).collect();
        let a = vec![1.0; 5];
        // gaps of 0.5 radii along the chain 0-1-2-4, 22.6 to the fourth
        assert_eq!(partition(&x, &a, 1.0, &mut CellList::new()), vec![0, 0, 0, 1, 0]);
        assert_eq!(partition(&x, &a, 0.4, &mut CellList::new()), vec![0, 1, 2, 3, 4]);
        // unequal radii: the gap is relative to the mean radius
        let a = vec![1.0, 1.0, 1.0, 20.0, 1.0];
        assert_eq!(partition(&x, &a, 1.0, &mut CellList::new()), vec![0, 0, 0, 0, 0]);
    }
}
