//! The surface gaps that short-range colloidal forces act across (docs/physics.md §11): sphere pairs within a
//! reach, and spheres within the reach of the scene's fixed surfaces (plane walls, a collector ball).

use crate::geometry::{CellList, Surface};
use crate::system::System;
use nalgebra::Vector3;
use std::sync::Mutex;

/// What sphere `i` faces across a gap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Other {
    Sphere(usize),
    /// Index into the force's surfaces.
    Surface(usize),
}

/// Calls `f(i, other, gap, n)` for every pair of `active` spheres and every `active` sphere and surface whose
/// surface gap is below `reach`, in a fixed order; `n` is the unit normal from the other to sphere `i`.
pub fn each_gap(
    cells: &Mutex<CellList>,
    system: &System,
    reach: f64,
    surfaces: &[Surface],
    active: impl Fn(usize) -> bool,
    mut f: impl FnMut(usize, Other, f64, Vector3<f64>),
) {
    let x = &system.state.positions;
    let a = |i: usize| system.particles[i].radius;
    let amax = system.particles.iter().map(|p| p.radius).fold(0.0, f64::max);
    let mut cells = cells.lock().unwrap_or_else(|e| e.into_inner());
    for &(i, j) in cells.pairs_within(x, 2.0 * amax + reach, |i, j| a(i) + a(j) + reach) {
        if active(i) && active(j) {
            let d = x[i] - x[j];
            let r = d.norm();
            f(i, Other::Sphere(j), r - a(i) - a(j), d / r);
        }
    }
    for (k, s) in surfaces.iter().enumerate() {
        for (i, xi) in x.iter().enumerate().filter(|(i, _)| active(*i)) {
            let gap = s.height(xi) - a(i);
            if gap < reach {
                f(i, Other::Surface(k), gap, s.normal(xi));
            }
        }
    }
}

/// Adds a central force `force n` on `i` (and its opposite on a sphere `other`) into `q`.
pub fn add_central(q: &mut [f64], i: usize, other: Other, force: f64, n: &Vector3<f64>) {
    for k in 0..3 {
        q[6 * i + k] += force * n[k];
        if let Other::Sphere(j) = other {
            q[6 * j + k] -= force * n[k];
        }
    }
}
