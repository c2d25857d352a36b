//! Creeping flow around a fixed collector sphere (`[flow] kind = "happel"` and `kind = "sphere"`;
//! docs/physics.md §10): Happel's (1958) sphere-in-cell model of a packed bed, and Stokes flow past an
//! isolated sphere, its limit as the porosity tends to 1.
//!
//! Collector radius `a_c`, porosity `f`, `gamma = (1 - f)^(1/3)`: the cell is a sphere of radius
//! `b = a_c / gamma` around the collector, holding the bed's fluid share per grain. Stokes stream function
//! about the approach direction `e = U / |U|`, `r = R / a_c`, `theta` the angle from `e`:
//! `psi = (|U| a_c^2 / 2) sin^2(theta) (K1 / r + K2 r + K3 r^2 + K4 r^4)` with `w = 2 - 3 gamma + 3 gamma^5
//! - 2 gamma^6`, `K1 = 1/w`, `K2 = -(3 + 2 gamma^5)/w`, `K3 = (2 + 3 gamma^5)/w`, `K4 = -gamma^5/w`. Then
//! `u_R = |U| cos(theta) A(r)`, `u_theta = -|U| sin(theta) B(r)`,
//! `A = K1/r^3 + K2/r + K3 + K4 r^2`, `B = -K1/(2 r^3) + K2/(2 r) + K3 + 2 K4 r^2`,
//! which in vector form, `n = (x - centre) / R`, is `u = (A - B) (U . n) n + B U` (no axis singularity).
//! Boundary conditions (tested below): no slip on the collector (`A(1) = B(1) = 0`); on the cell surface the
//! radial velocity of the approach stream, `u_R = U . n` (`A(1/gamma) = 1`), and no tangential stress
//! (Happel's condition; zero vorticity there would be Kuwabara's cell). `gamma = 0` is Stokes' solution
//! (`K1 = 1/2`, `K2 = -3/2`, `K3 = 1`, `K4 = 0`).
//!
//! Inside the collector the fluid velocity is zero (it is solid). The flow is only Happel's inside the cell:
//! beyond it the fluid moves with the approach stream `U` (Happel's polynomial grows as `r^2` there, which
//! would fling a stray particle away), and the runner reports particles that leave the cell.

use super::Flow;
use nalgebra::{Matrix3, Vector3};

/// Flow around a collector sphere (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Collector {
    /// Collector centre, m.
    pub centre: Vector3<f64>,
    /// Collector radius `a_c`, m.
    pub radius: f64,
    /// `gamma = (1 - porosity)^(1/3)`: 0 for an isolated sphere.
    pub gamma: f64,
    /// Approach (superficial) velocity `U`, m/s: the flow is axisymmetric about it.
    pub velocity: Vector3<f64>,
    /// `K1..K4` of the stream function.
    k: [f64; 4],
}

impl Collector {
    /// Happel's sphere-in-cell flow for a bed of `porosity` (0 < porosity < 1).
    pub fn happel(centre: Vector3<f64>, radius: f64, porosity: f64, velocity: Vector3<f64>) -> Self {
        Collector::with_gamma(centre, radius, (1.0 - porosity).cbrt(), velocity)
    }

    /// Stokes flow past an isolated fixed sphere.
    pub fn sphere(centre: Vector3<f64>, radius: f64, velocity: Vector3<f64>) -> Self {
        Collector::with_gamma(centre, radius, 0.0, velocity)
    }

    fn with_gamma(centre: Vector3<f64>, radius: f64, gamma: f64, velocity: Vector3<f64>) -> Self {
        let g5 = gamma.powi(5);
        let w = 2.0 - 3.0 * gamma + 3.0 * g5 - 2.0 * gamma.powi(6);
        let k = [1.0 / w, -(3.0 + 2.0 * g5) / w, (2.0 + 3.0 * g5) / w, -g5 / w];
        Collector { centre, radius, gamma, velocity, k }
    }

    /// The cell radius `b = a_c / gamma` (infinite for an isolated sphere), m.
    pub fn cell_radius(&self) -> f64 {
        self.radius / self.gamma
    }

    /// Happel's `A_s = 2 (1 - gamma^5) / w` (1 for an isolated sphere): the wall shear stress on the collector
    /// is `mu 1.5 A_s |U| sin(theta) / a_c`.
    pub fn a_s(&self) -> f64 {
        2.0 * (1.0 - self.gamma.powi(5)) * self.k[0]
    }

    /// The stream function `psi` at `x`, m^3/s (constant along streamlines).
    pub fn stream_function(&self, x: &Vector3<f64>) -> f64 {
        let d = x - self.centre;
        let (speed, big_r) = (self.velocity.norm(), d.norm());
        if speed == 0.0 || big_r == 0.0 {
            return 0.0;
        }
        let cos = self.velocity.dot(&d) / (speed * big_r);
        let r = big_r / self.radius;
        let [k1, k2, k3, k4] = self.k;
        0.5 * speed * self.radius * self.radius * (1.0 - cos * cos) * (k1 / r + k2 * r + k3 * r * r + k4 * r.powi(4))
    }

    /// `(A, B, A', B')` at `r` (module docs; primes are `d/dr`).
    fn radial(&self, r: f64) -> (f64, f64, f64, f64) {
        let [k1, k2, k3, k4] = self.k;
        let (r2, r3, r4) = (r * r, r * r * r, r.powi(4));
        (
            k1 / r3 + k2 / r + k3 + k4 * r2,
            -k1 / (2.0 * r3) + k2 / (2.0 * r) + k3 + 2.0 * k4 * r2,
            -3.0 * k1 / r4 - k2 / r2 + 2.0 * k4 * r,
            1.5 * k1 / r4 - 0.5 * k2 / r2 + 4.0 * k4 * r,
        )
    }

    /// The velocity gradient `G_ij = d u_i / d x_j` at `x` (zero inside the collector), 1/s:
    /// `G = (C'/a_c)(U.n) n n^T + (C/R)[n (U - (U.n) n)^T + (U.n)(I - n n^T)] + (B'/a_c) U n^T`, `C = A - B`.
    pub fn gradient(&self, x: &Vector3<f64>) -> Matrix3<f64> {
        let d = x - self.centre;
        let big_r = d.norm();
        if big_r <= self.radius || big_r > self.cell_radius() {
            return Matrix3::zeros();
        }
        let n = d / big_r;
        let u = &self.velocity;
        let un = u.dot(&n);
        let (a, b, da, db) = self.radial(big_r / self.radius);
        let (c, dc) = (a - b, da - db);
        let nn = n * n.transpose();
        nn * (dc / self.radius * un)
            + (n * (u - n * un).transpose() + (Matrix3::identity() - nn) * un) * (c / big_r)
            + u * n.transpose() * (db / self.radius)
    }
}

impl Flow for Collector {
    fn name(&self) -> &'static str {
        if self.gamma == 0.0 {
            "sphere"
        } else {
            "happel"
        }
    }
    fn velocity(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let d = x - self.centre;
        let big_r = d.norm();
        if big_r <= self.radius {
            return Vector3::zeros();
        }
        if big_r > self.cell_radius() {
            return self.velocity;
        }
        let n = d / big_r;
        let (a, b, _, _) = self.radial(big_r / self.radius);
        n * ((a - b) * self.velocity.dot(&n)) + self.velocity * b
    }
    fn angular_velocity(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let g = self.gradient(x);
        Vector3::new(g[(2, 1)] - g[(1, 2)], g[(0, 2)] - g[(2, 0)], g[(1, 0)] - g[(0, 1)]) * 0.5
    }
    fn strain_rate(&self, x: &Vector3<f64>) -> Matrix3<f64> {
        let g = self.gradient(x);
        (g + g.transpose()) * 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn bed() -> Collector {
        Collector::happel(Vector3::new(1e-4, -2e-4, 3e-4), 2.5e-4, 0.4, Vector3::new(1e-3, -2e-3, 0.5e-3))
    }

    /// A point at `r` collector radii and angle `theta` from the approach direction.
    fn at(c: &Collector, r: f64, theta: f64) -> Vector3<f64> {
        let e = c.velocity.normalize();
        let side = e.cross(&Vector3::new(0.3, 0.5, -0.2)).normalize();
        c.centre + (e * theta.cos() + side * theta.sin()) * (r * c.radius)
    }

    #[test]
    fn the_constants_are_happels() {
        let c = bed();
        // A_s at porosity 0.4 (Happel 1958; Tufenkji & Elimelech 2004 quote 37.9791 for f = 0.4)
        assert!((c.a_s() - 37.9791).abs() < 1e-3, "A_s = {}", c.a_s());
        let s = Collector::sphere(Vector3::zeros(), 1.0, Vector3::x());
        assert_eq!(s.k, [0.5, -1.5, 1.0, 0.0]);
        assert_eq!(s.a_s(), 1.0);
        // beyond the cell the fluid moves with the approach stream
        let c = bed();
        let far = c.centre + c.velocity.normalize() * (1.01 * c.cell_radius());
        assert_eq!((c.velocity(&far), c.gradient(&far)), (c.velocity, Matrix3::zeros()));
    }

    #[test]
    fn no_slip_on_the_collector_and_the_approach_stream_on_the_cell() {
        let c = bed();
        let speed = c.velocity.norm();
        let b = 1.0 / c.gamma;
        for k in 0..=12 {
            let theta = PI * k as f64 / 12.0;
            // just outside the collector the velocity vanishes linearly
            let u = c.velocity(&at(&c, 1.0 + 1e-12, theta));
            assert!(u.norm() < 1e-9 * speed, "slip {u} at theta = {theta}");
            // on the cell surface the radial velocity is the approach stream's
            let x = at(&c, b, theta);
            let n = (x - c.centre).normalize();
            let ur = c.velocity(&x).dot(&n);
            assert!((ur - c.velocity.dot(&n)).abs() < 1e-12 * speed, "u_R {ur} at theta = {theta}");
            // and the tangential traction vanishes (Happel's condition; just inside, as beyond the cell the
            // flow is the approach stream)
            let g = c.gradient(&at(&c, b * (1.0 - 1e-12), theta));
            assert!(g.norm() > 0.0);
            let t = (g + g.transpose()) * n;
            let tangential = t - n * t.dot(&n);
            assert!(tangential.norm() < 1e-9 * speed / c.radius, "tangential stress {tangential} at {theta}");
        }
    }

    #[test]
    fn the_flux_through_the_cell_and_the_shear_on_the_collector() {
        let c = bed();
        let speed = c.velocity.norm();
        let b = c.cell_radius();
        // the volume flux through the cell's equatorial disc is 2 pi psi(b, pi/2) = U pi b^2
        let flux = 2.0 * PI * c.stream_function(&at(&c, 1.0 / c.gamma, PI / 2.0));
        assert!((flux / (speed * PI * b * b) - 1.0).abs() < 1e-12, "flux {flux}");
        // wall shear rate 1.5 A_s U sin(theta) / a_c, from the gradient just outside the collector
        for theta in [0.3, PI / 2.0, 2.5] {
            let x = at(&c, 1.0 + 1e-9, theta);
            let n = (x - c.centre).normalize();
            let g = c.gradient(&x);
            let shear = ((g + g.transpose()) * n - n * n.dot(&((g + g.transpose()) * n))).norm();
            let want = 1.5 * c.a_s() * speed * theta.sin() / c.radius;
            assert!((shear / want - 1.0).abs() < 1e-6, "shear {shear} against {want} at {theta}");
        }
    }

    #[test]
    fn the_gradient_rotation_and_strain_agree_with_the_velocity() {
        for c in [bed(), Collector::sphere(Vector3::zeros(), 1e-5, Vector3::new(0.0, 0.0, -1e-3))] {
            let scale = c.velocity.norm() / c.radius;
            // inside Happel's cell (b = 1.186 a_c)
            for (r, theta) in [(1.1, 0.4), (1.15, 1.7), (1.05, 3.0), (1.13, 0.0)] {
                let x = at(&c, r, theta);
                let g = c.gradient(&x);
                assert!(
                    (g - crate::flow::central_gradient(&c, &x, 1e-6 * c.radius)).norm() < 1e-7 * scale,
                    "gradient at {r}, {theta}"
                );
                // incompressible
                assert!(g.trace().abs() < 1e-12 * scale);
                assert!(c.strain_rate(&x).trace().abs() < 1e-12 * scale);
            }
        }
        // Stokes flow past a sphere: vorticity -(3/2) U a sin(theta) / R^2 about e_phi = e x n / sin(theta)
        let s = Collector::sphere(Vector3::zeros(), 1.0, Vector3::z());
        let x = Vector3::new(1.5, 0.0, 1.0);
        let n = x.normalize();
        let sin = n.cross(&Vector3::z()).norm();
        let want = Vector3::z().cross(&n).normalize() * (-1.5 * sin / x.norm_squared());
        assert!((s.angular_velocity(&x) * 2.0 - want).norm() < 1e-12);
    }

    #[test]
    fn the_velocity_follows_the_stream_function() {
        // u . grad psi = 0: streamlines are the level sets of psi
        let c = bed();
        for (r, theta) in [(1.1, 0.5), (1.15, 2.0), (1.05, 1.2)] {
            let x = at(&c, r, theta);
            let h = 1e-5 * c.radius;
            let grad = Vector3::from_fn(|j, _| {
                let e = Vector3::ith(j, h);
                (c.stream_function(&(x + e)) - c.stream_function(&(x - e))) / (2.0 * h)
            });
            let u = c.velocity(&x);
            // central differences of step 1e-5 a_c: O(1e-10) relative
            let cos = u.dot(&grad) / (u.norm() * grad.norm());
            assert!(cos.abs() < 1e-7, "u . grad psi at {r}, {theta}: cosine {cos:e}");
        }
    }
}
