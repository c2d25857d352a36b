//! An independent reference for `dhd study collision`: the limiting trajectory of two settling spheres from
//! Batchelor's (1982) relative-velocity formulation. The relative velocity of the smaller sphere is the
//! difference of the two rows of the torque-free pair mobility (the inverse of the `rpy+lubrication` pair
//! resistance: the exact two-sphere functions within the cutoff, RPY beyond) applied to gravity and the van der
//! Waals force; the trajectory is integrated with classical Runge-Kutta at a step a fiftieth of the time to
//! close the gap (or to cross the distance), with no simulation, integrator or study code involved.

use crate::forces::van_der_waals::{Partner, VanDerWaals};
use crate::hydro::lubrication::{exact_pair, rpy_pair_mobility, ScalarCache};
use nalgebra::{SVector, Vector3};
use std::f64::consts::PI;

/// Two spheres settling in a quiescent fluid.
pub struct SettlingPair {
    pub radii: [f64; 2],
    pub densities: [f64; 2],
    pub fluid_density: f64,
    pub viscosity: f64,
    pub gravity: Vector3<f64>,
    pub roughness: f64,
    pub cutoff: f64,
    pub vdw: Option<VanDerWaals>,
    cache: ScalarCache,
}

impl SettlingPair {
    pub fn new(radii: [f64; 2], densities: [f64; 2], vdw: Option<VanDerWaals>) -> Self {
        SettlingPair {
            radii,
            densities,
            fluid_density: 1000.0,
            viscosity: 1e-3,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            roughness: 1e-3,
            cutoff: 4.0,
            vdw,
            cache: ScalarCache::default(),
        }
    }

    fn weight(&self, i: usize) -> Vector3<f64> {
        self.gravity * (self.densities[i] - self.fluid_density) * 4.0 / 3.0 * PI * self.radii[i].powi(3)
    }

    /// The isolated spheres' relative settling velocity (smaller minus larger).
    pub fn far_velocity(&self) -> Vector3<f64> {
        let u = |i: usize| self.weight(i) / (6.0 * PI * self.viscosity * self.radii[i]);
        u(1) - u(0)
    }

    /// The gap below which the spheres collide (the study's floor).
    pub fn floor(&self) -> f64 {
        let [a, b] = self.radii;
        self.vdw.as_ref().map_or(self.roughness * 0.5 * (a + b), |v| v.floor(a, Partner::Sphere(b)))
    }

    /// `dr/dt` of `r = x_2 - x_1`.
    pub fn relative_velocity(&self, r: &Vector3<f64>) -> Vector3<f64> {
        let [a, b] = self.radii;
        let mu = self.viscosity;
        let d = r.norm();
        let rij = -r; // x_1 - x_2
        let mut res = rpy_pair_mobility(a, b, &rij, mu).try_inverse().expect("RPY pair");
        let xi = 2.0 * (d - a - b) / (a + b);
        if xi < self.cutoff {
            let exact = exact_pair(&self.cache, a, b, &rij, xi.max(self.roughness), mu);
            res += exact - rpy_pair_mobility(a, b, &rij, mu).try_inverse().expect("RPY pair");
        }
        let m = res.try_inverse().expect("the pair resistance is positive definite");
        let n = r / d;
        let f = self
            .vdw
            .as_ref()
            .filter(|v| d - a - b < v.cutoff)
            .map_or(0.0, |v| v.law(a, Partner::Sphere(b), d - a - b).1);
        let (f1, f2) = (self.weight(0) - n * f, self.weight(1) + n * f);
        let mut q = SVector::<f64, 12>::zeros();
        q.fixed_rows_mut::<3>(0).copy_from(&f1);
        q.fixed_rows_mut::<3>(6).copy_from(&f2);
        let u: SVector<f64, 12> = m * q;
        let pick = |k: usize| Vector3::new(u[k], u[k + 1], u[k + 2]);
        pick(6) - pick(0)
    }

    /// Whether the smaller sphere, started `start` contact distances upstream at offset `y` (m), collides.
    pub fn collides(&self, start: f64, y: f64) -> bool {
        let [a, b] = self.radii;
        let contact = a + b;
        let w = self.far_velocity();
        let along = w.normalize();
        let helper = if along.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let across = (helper - along * along.dot(&helper)).normalize();
        let mut r = -along * (start * contact) + across * y;
        let floor = self.floor();
        for _ in 0..2_000_000 {
            let gap = r.norm() - contact;
            if gap < floor {
                return true;
            }
            if r.dot(&along) > 2.0 * contact {
                return false;
            }
            let v = self.relative_velocity(&r);
            let dt = 0.02 * gap.min(r.norm()) / v.norm();
            let k1 = v;
            let k2 = self.relative_velocity(&(r + k1 * (0.5 * dt)));
            let k3 = self.relative_velocity(&(r + k2 * (0.5 * dt)));
            let k4 = self.relative_velocity(&(r + k3 * dt));
            r += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
        }
        false
    }

    /// The efficiency `(y_c / (a1 + a2))^2` from `start` contact distances upstream, by bisection to `tolerance`
    /// (relative on the efficiency).
    pub fn efficiency(&self, start: f64, tolerance: f64) -> f64 {
        let contact = self.radii[0] + self.radii[1];
        let (mut lo, mut hi) = (0.0, contact);
        while self.collides(start, hi) {
            lo = hi;
            hi *= 2.0;
        }
        while hi - lo > tolerance * hi {
            let mid = 0.5 * (lo + hi);
            if self.collides(start, mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (0.5 * (lo + hi) / contact).powi(2)
    }
}
