//! Van der Waals attraction (docs/physics.md §11.2) between spheres, and between a sphere and the scene's
//! fixed surfaces (plane walls, a collector), with one Hamaker constant `A` for every pair.
//!
//! Unretarded, Hamaker's (1937) full expressions, at surface gap `h`:
//! - two spheres `a1, a2` (and a sphere and the collector): with `p = h (h + 2 a1 + 2 a2)` and
//!   `q = (h + 2 a1)(h + 2 a2)` (`r^2 - (a1 + a2)^2` and `r^2 - (a1 - a2)^2`, written so that no difference of
//!   large numbers is formed at a size ratio of 1e4), `V = -(A/6) [2 a1 a2 / p + 2 a1 a2 / q + ln(p / q)]`;
//! - a sphere and a plane: `V = -(A/6) [a/h + a/(h + 2a) + ln(h / (h + 2a))]`, the first's limit `a2 -> inf`.
//!
//! Both tend to Derjaguin's `-A R / (6 h)` at contact (`R = a1 a2 / (a1 + a2)`, or `a`) and to London's
//! `-(16/9) A a1^3 a2^3 / r^6` far apart. Retarded (`retardation_wavelength = lambda > 0`): Gregory's (1981)
//! Derjaguin form `V = -(A R / 6 h) / (1 + 14 h / lambda)`, valid for gaps well below the radii.
//!
//! Gaps below `minimum_gap` (a Born-like floor) are seen as it: the force is held at its value there and the
//! energy continued linearly. Pairs beyond `cutoff` are skipped. The force changes on the scale of the gap,
//! so the step is limited to move an approaching sphere at most `STEP_FRACTION` of its gap.

use super::gaps::{add_central, each_gap, Other};
use super::Force;
use crate::geometry::{CellList, Surface};
use crate::system::System;
use std::sync::Mutex;

/// The largest fraction of its gap a sphere approaching another surface may move in one sub-step.
pub const STEP_FRACTION: f64 = 0.1;

/// Van der Waals attraction (module docs).
pub struct VanDerWaals {
    /// Hamaker constant `A`, J (positive: attraction).
    pub hamaker: f64,
    /// Retardation wavelength `lambda`, m (0: unretarded).
    pub retardation_wavelength: f64,
    /// Surface gap beyond which pairs are skipped, m.
    pub cutoff: f64,
    /// The floor of the gaps, m: a fixed value, or `None` for `roughness` times the pair's mean radius (the
    /// sphere's for a surface), the floor the hydrodynamics uses.
    pub minimum_gap: Option<f64>,
    pub roughness: f64,
    /// The fixed surfaces the spheres are attracted to.
    pub surfaces: Vec<Surface>,
    cells: Mutex<CellList>,
}

/// The other body of a pair: a sphere of some radius, a fixed ball (a collector) of some radius, or a plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Partner {
    Sphere(f64),
    Ball(f64),
    Plane,
}

impl VanDerWaals {
    pub fn new(
        hamaker: f64,
        retardation_wavelength: f64,
        cutoff: f64,
        minimum_gap: Option<f64>,
        roughness: f64,
        surfaces: Vec<Surface>,
    ) -> Self {
        let cells = Mutex::new(CellList::new());
        VanDerWaals { hamaker, retardation_wavelength, cutoff, minimum_gap, roughness, surfaces, cells }
    }

    /// The floor of the gap between a sphere of radius `a` and `partner`, m: against a fixed surface (a plane or
    /// a ball) the sphere's own radius sets it, as for the hydrodynamics of walls and collectors.
    pub fn floor(&self, a: f64, partner: Partner) -> f64 {
        let mean = match partner {
            Partner::Sphere(b) => 0.5 * (a + b),
            Partner::Ball(_) | Partner::Plane => a,
        };
        self.minimum_gap.unwrap_or(self.roughness * mean)
    }

    /// Energy `V(h)` and force `-dV/dh` (negative: attraction) between a sphere of radius `a` and `partner`
    /// at gap `h`, floored (module docs), J and N.
    pub fn law(&self, a: f64, partner: Partner, h: f64) -> (f64, f64) {
        let floor = self.floor(a, partner);
        let (v, f) = self.bare(a, partner, h.max(floor));
        if h < floor {
            return (v - f * (h - floor), f);
        }
        (v, f)
    }

    /// The law without its floor.
    fn bare(&self, a: f64, partner: Partner, h: f64) -> (f64, f64) {
        let c = self.hamaker / 6.0;
        if self.retardation_wavelength > 0.0 {
            let r = match partner {
                Partner::Sphere(b) | Partner::Ball(b) => a * b / (a + b),
                Partner::Plane => a,
            };
            let k = 14.0 / self.retardation_wavelength;
            let d = h * (1.0 + k * h);
            return (-c * r / d, -c * r * (1.0 + 2.0 * k * h) / (d * d));
        }
        match partner {
            Partner::Sphere(b) | Partner::Ball(b) => {
                let (p, q) = (h * (h + 2.0 * (a + b)), (h + 2.0 * a) * (h + 2.0 * b));
                let ab2 = 2.0 * a * b;
                let v = -c * (ab2 / p + ab2 / q + (p / q).ln());
                // dp/dh = dq/dh = 2 r
                let r2 = 2.0 * (h + a + b);
                (v, c * r2 * (-ab2 / (p * p) - ab2 / (q * q) + 1.0 / p - 1.0 / q))
            }
            Partner::Plane => {
                let w = h + 2.0 * a;
                let v = -c * (a / h + a / w + (h / w).ln());
                (v, c * (-a / (h * h) - a / (w * w) + 1.0 / h - 1.0 / w))
            }
        }
    }

    fn partner(&self, system: &System, other: Other) -> Partner {
        match other {
            Other::Sphere(j) => Partner::Sphere(system.particles[j].radius),
            Other::Surface(k) => match &self.surfaces[k] {
                Surface::Ball(b) => Partner::Ball(b.radius),
                Surface::Plane(_) => Partner::Plane,
            },
        }
    }

    /// Calls `f(i, other, V, F, n, h, floor)` for every pair within the cutoff.
    fn each(&self, system: &System, mut f: impl FnMut(usize, Other, f64, f64, nalgebra::Vector3<f64>, f64, f64)) {
        each_gap(
            &self.cells,
            system,
            self.cutoff,
            &self.surfaces,
            |_| true,
            |i, other, h, n| {
                let (a, partner) = (system.particles[i].radius, self.partner(system, other));
                let (v, force) = self.law(a, partner, h);
                f(i, other, v, force, n, h, self.floor(a, partner));
            },
        );
    }
}

impl Force for VanDerWaals {
    fn name(&self) -> &'static str {
        "van der Waals"
    }
    fn add(&self, system: &System, q: &mut [f64]) {
        self.each(system, |i, other, _, force, n, _, _| add_central(q, i, other, force, &n));
    }
    /// The sum of `V(h)` over the pairs within the cutoff (zero at infinite separation).
    fn energy(&self, system: &System) -> f64 {
        let mut total = 0.0;
        self.each(system, |_, _, v, _, _, _, _| total += v);
        total
    }
    /// `STEP_FRACTION` of the gap over the approach speed, for the approaching pairs that would close more than
    /// that fraction within `dt`. Below the floor the force is constant and sets no limit.
    fn step_limit(&self, system: &System, dt: f64) -> Option<f64> {
        let s = &system.state;
        let mut limit = f64::INFINITY;
        self.each(system, |i, other, _, _, n, gap, floor| {
            if gap <= floor {
                return;
            }
            let mut v = -s.translational(i).dot(&n);
            if let Other::Sphere(j) = other {
                v += s.translational(j).dot(&n);
            }
            if v * dt > STEP_FRACTION * gap {
                limit = limit.min(STEP_FRACTION * gap / v);
            }
        });
        limit.is_finite().then_some(limit)
    }
}

#[cfg(test)]
mod tests;
