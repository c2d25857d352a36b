//! The contact law against its closed forms (docs/physics.md §6): Hertz's normal force for unequal spheres and
//! materials, Newton's third law with the torques of seed eqs. 57-58, the Coulomb cap on friction, a wall as
//! the limit of a sphere of infinite radius and mass, and the sub-step limit.

use super::*;
use crate::geometry::{Ball, Plane, Surface};
use crate::system::{Fluid, Particle};
use std::f64::consts::PI;

fn glass() -> Material {
    Material { young: 6e10, poisson: 0.23, damping: 0.0, friction: 0.4, tangential_damping: 2e-4, sticky: false }
}

fn steel() -> Material {
    Material { young: 2e11, poisson: 0.3, damping: 0.0, friction: 0.2, tangential_damping: 6e-4, sticky: false }
}

/// Two spheres (radii `a`, `b`) at centre distance `r` along x, with 6N velocity `v`.
fn pair(a: f64, b: f64, r: f64, v: [f64; 12]) -> System {
    let fluid = Fluid { viscosity: 1e-3, density: 1000.0, temperature: 0.0 };
    let spheres = vec![Particle::sphere(a, 2500.0), Particle::sphere(b, 7800.0)];
    let mut s = System::at_rest(fluid, spheres, vec![Vector3::new(r, 0.0, 0.0), Vector3::zeros()]);
    s.state.velocity.copy_from_slice(&v);
    s
}

fn e_star(p: &Material, q: &Material) -> f64 {
    1.0 / ((1.0 - p.poisson.powi(2)) / p.young + (1.0 - q.poisson.powi(2)) / q.young)
}

#[test]
fn static_overlap_gives_hertz_force_and_no_torque() {
    let (a, b, xi) = (1e-3, 2e-3, 1e-6);
    let sys = pair(a, b, a + b - xi, [0.0; 12]);
    let contact = Contact::new(vec![Some(glass()), Some(steel())], vec![], 50.0);
    let mut q = vec![0.0; 12];
    contact.add(&sys, &mut q);
    let want = 4.0 / 3.0 * e_star(&glass(), &steel()) * (a * b / (a + b)).sqrt() * xi.powf(1.5);
    assert!((q[0] - want).abs() < 1e-12 * want, "F = {:e}, Hertz {want:e}", q[0]);
    assert_eq!(q[6], -q[0], "Newton's third law");
    assert!(q[1..6].iter().chain(&q[7..12]).all(|v| v.abs() < 1e-12 * want), "{q:?}");
    let e = contact.energy(&sys);
    let want_e = 8.0 / 15.0 * e_star(&glass(), &steel()) * (a * b / (a + b)).sqrt() * xi.powf(2.5);
    assert!((e - want_e).abs() < 1e-12 * want_e);
}

/// A sliding contact: the tangential force opposes the slip at the contact point, `gamma_t |g_t|` while
/// below `mu F_n` and `mu F_n` beyond. The torques are `-a n x F_t` on each sphere (arm `a`, seed eqs. 57-58),
/// so the total angular momentum about the origin changes at the rate `-xi n x F_t`: zero at contact, O(xi/a).
#[test]
fn friction_is_viscous_then_coulomb_and_conserves_angular_momentum() {
    let (a, b, xi): (f64, f64, f64) = (1e-3, 2e-3, 1e-9);
    let (m1, m2) = (glass(), steel());
    let contact = Contact::new(vec![Some(m1.clone()), Some(m2.clone())], vec![], 50.0);
    let r = a + b - xi;
    // the overlap as the contact computes it (a + b - r differs from xi by eps (a + b) / xi = 3e-10)
    let f_n = 4.0 / 3.0 * e_star(&m1, &m2) * (a * b / (a + b)).sqrt() * (a + b - r).powf(1.5);
    let (mu, gamma) = (0.5 * (m1.friction + m2.friction), 0.5 * (m1.tangential_damping + m2.tangential_damping));
    // sphere 0 moves in +y and spins about z; the contact point's slip is v_y - (w0 a + w1 b) x n
    for (v, coulomb) in [(2e-3, false), (10.0, true)] {
        let (w0, w1) = (3.0, -1.0);
        let sys = pair(a, b, r, [0.0, v, 0.0, 0.0, 0.0, w0, 0.0, 0.0, 0.0, 0.0, 0.0, w1]);
        let slip = v - (w0 * a + w1 * b); // n = +x, (w z) x x = w y
        let mut q = vec![0.0; 12];
        contact.add(&sys, &mut q);
        assert_eq!(gamma * slip.abs() > mu * f_n, coulomb, "the case is in the regime it tests");
        let want = -(gamma * slip.abs()).min(mu * f_n) * slip.signum();
        assert!((q[1] - want).abs() < 1e-12 * want.abs(), "v = {v}: F_t = {:e}, expected {want:e}", q[1]);
        assert_eq!(q[7], -q[1]);
        let x = [Vector3::new(r, 0.0, 0.0), Vector3::zeros()];
        let mut total = Vector3::zeros();
        for k in 0..2 {
            let f = Vector3::new(q[6 * k], q[6 * k + 1], q[6 * k + 2]);
            total += x[k].cross(&f) + Vector3::new(q[6 * k + 3], q[6 * k + 4], q[6 * k + 5]);
        }
        let want = Vector3::new(0.0, 0.0, -xi * q[1]);
        // round-off: eps (a + b) / xi = 3e-10 of the change
        assert!((total - want).norm() < 1e-8 * (xi * q[1]).abs(), "dL/dt {total:?}, expected {want:?}");
    }
}

/// Sphere 0 (radius 1 mm, glass) pressed into sphere 1 (radius `big`, steel, `heavier` times denser) by
/// `1e-6` m and sliding and spinning against it, and the same sphere against `surface` in its place: the
/// forces on sphere 0 and the step limits agree to `tol`. Returns the surface's contact.
fn surface_against_sphere(
    big: f64,
    heavier: f64,
    surface: impl Fn(Vector3<f64>) -> Surface,
    tol: f64,
) -> ContactRecord {
    let (a, xi) = (1e-3, 1e-6);
    let v = [-0.01, 0.002, 0.0, 0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut spheres = pair(a, big, a + big - xi, v);
    spheres.particles[1].density *= heavier;
    let against_sphere = Contact::new(vec![Some(glass()), Some(steel())], vec![], 50.0);
    let mut alone = spheres.clone();
    alone.particles[1].density = 0.0; // no mass, no material: only the surface touches sphere 0
    let wall = Wall { surface: surface(spheres.state.positions[1]), material: steel() };
    let against_surface = Contact::new(vec![Some(glass()), None], vec![wall], 50.0);
    let (mut qs, mut qw) = (vec![0.0; 12], vec![0.0; 12]);
    against_sphere.add(&spheres, &mut qs);
    against_surface.add(&alone, &mut qw);
    for k in 0..6 {
        assert!((qs[k] - qw[k]).abs() < tol * qs[0].abs().max(qs[k].abs()), "component {k}: {qs:?} {qw:?}");
    }
    let (ls, lw) = (against_sphere.step_limit(&spheres, 1.0), against_surface.step_limit(&alone, 1.0));
    let (ls, lw) = (ls.expect("in contact"), lw.expect("in contact"));
    assert!((ls / lw - 1.0).abs() < tol, "step limits {ls:e} {lw:e}");
    against_surface.contacts(&alone).remove(0)
}

/// A wall is a sphere of infinite radius and mass: the same overlap and speeds give the same force and
/// step limit as against a sphere of a thousand times the radius and a million times the mass, to O(1e-3).
#[test]
fn a_wall_is_the_limit_of_a_large_sphere() {
    // the plane at sphere 1's surface
    let plane =
        |c: Vector3<f64>| Surface::Plane(Plane { point: c + Vector3::new(1.0, 0.0, 0.0), normal: Vector3::x() });
    surface_against_sphere(1.0, 1.0, plane, 2e-3);
}

/// A ball (a collector) is a sphere of infinite mass: the same overlap and speeds give the force and step
/// limit of a sphere of the ball's radius a billion times denser, to its mass ratio (1e-6 in `m_eff`).
#[test]
fn a_ball_is_the_limit_of_a_heavy_sphere() {
    let ball = |c: Vector3<f64>| Surface::Ball(Ball { centre: c, radius: 5e-3 });
    let record = surface_against_sphere(5e-3, 1e9, ball, 1e-6);
    assert_eq!(record.direction, Vector3::x(), "from the ball to the sphere");
}

/// The sub-step limit is a fiftieth of Hertz's collision time `2.87 (m_eff^2 / (R_eff E*^2 v))^(1/5)` at
/// the approach speed, and there is none while the gap stays open over the step.
#[test]
fn step_limit_is_the_hertz_time_over_the_substeps() {
    let (a, b, gap, v) = (1e-3, 2e-3, 1e-5, 0.1);
    let sys = pair(a, b, a + b + gap, [-v, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let contact = Contact::new(vec![Some(glass()), Some(steel())], vec![], 50.0);
    assert_eq!(contact.step_limit(&sys, 0.5 * gap / v), None, "the gap does not close within dt");
    let limit = contact.step_limit(&sys, 2.0 * gap / v).expect("the gap closes within dt");
    let (m1, m2) = (2500.0 * 4.0 / 3.0 * PI * a.powi(3), 7800.0 * 4.0 / 3.0 * PI * b.powi(3));
    let m_eff = m1 * m2 / (m1 + m2);
    let tc = 2.87 * (m_eff * m_eff / (a * b / (a + b) * e_star(&glass(), &steel()).powi(2) * v)).powf(0.2);
    assert!((limit - tc / 50.0).abs() < 1e-12 * limit, "limit {limit:e}, t_c/50 {:e}", tc / 50.0);
    // the records carry what the outputs need
    assert!(contact.contacts(&sys).is_empty());
}
