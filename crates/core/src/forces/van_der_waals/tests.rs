use super::*;
use crate::geometry::{Ball, Plane};
use nalgebra::Vector3;

const A_H: f64 = 1e-20;

fn vdw(wavelength: f64, surfaces: Vec<Surface>) -> VanDerWaals {
    VanDerWaals::new(A_H, wavelength, 1e-6, None, 1e-3, surfaces)
}

/// The laws' forces are minus their energies' derivatives (central differences), for two unequal spheres, a
/// sphere and a collector 1e4 times larger, and a plane, unretarded and retarded.
#[test]
fn force_is_minus_the_derivative() {
    for wavelength in [0.0, 1e-7] {
        let v = vdw(wavelength, vec![]);
        for partner in [Partner::Sphere(0.4e-6), Partner::Sphere(1e-2), Partner::Plane] {
            for h in [3e-9, 1e-8, 1e-7, 8e-7] {
                let (_, f) = v.law(1e-6, partner, h);
                let d = 1e-6 * h;
                let want = -(v.law(1e-6, partner, h + d).0 - v.law(1e-6, partner, h - d).0) / (2.0 * d);
                assert!((f / want - 1.0).abs() < 1e-6, "{partner:?} at {h:e} (lambda {wavelength}): {f:e} vs {want:e}");
                assert!(f < 0.0, "attraction");
            }
        }
    }
}

/// Near contact each law is Derjaguin's `-A R / (6 h)` (to `O((h/a) ln(a/h))`: bound `3 (h/a) ln(a/h)`); far apart two
/// spheres are London's `-(16/9) A a^3 b^3 / r^6` (to `O(a^2/r^2)`, 1e-3 at `r = 100 a`).
#[test]
fn the_contact_and_far_limits() {
    let v = vdw(0.0, vec![]);
    let a = 1e-6;
    for (partner, r) in
        [(Partner::Sphere(a), 0.5 * a), (Partner::Sphere(1e4 * a), a * 1e4 / (1.0 + 1e4)), (Partner::Plane, a)]
    {
        let h = 1e-5 * a;
        let (u, _) = v.bare(a, partner, h);
        let want = -A_H * r / (6.0 * h);
        let bound = 3.0 * (h / a) * (a / h).ln();
        assert!((u / want - 1.0).abs() < bound, "{partner:?}: {u:e} vs Derjaguin {want:e}");
    }
    let b = 0.3 * a;
    let r = 100.0 * a;
    let (u, _) = v.bare(a, Partner::Sphere(b), r - a - b);
    let want = -16.0 / 9.0 * A_H * a.powi(3) * b.powi(3) / r.powi(6);
    assert!((u / want - 1.0).abs() < 1e-3, "{u:e} vs London {want:e}");
}

/// A plane is the limit of a large sphere: at `b = 1e8 a` the sphere law is the plane's to 1e-7; and retardation
/// divides Derjaguin's energy by `1 + 14 h / lambda`.
#[test]
fn the_plane_is_a_large_sphere_and_retardation_weakens() {
    let (a, lambda) = (1e-6, 1e-7);
    let (unret, ret) = (vdw(0.0, vec![]), vdw(lambda, vec![]));
    for h in [1e-9, 3e-8, 2e-7] {
        let (s, p) = (unret.bare(a, Partner::Sphere(1e8 * a), h), unret.bare(a, Partner::Plane, h));
        assert!((s.0 / p.0 - 1.0).abs() < 1e-7 && (s.1 / p.1 - 1.0).abs() < 1e-7, "h {h:e}: {s:?} vs {p:?}");
        let (u, _) = ret.bare(a, Partner::Plane, h);
        assert!((u / (-A_H * a / (6.0 * h)) * (1.0 + 14.0 * h / lambda) - 1.0).abs() < 1e-14);
    }
}

/// Below the floor (`roughness` times the mean radius) the force is held and the energy continues linearly.
#[test]
fn below_the_floor_the_force_is_held() {
    let v = vdw(0.0, vec![]);
    let (a, b) = (1e-6, 3e-6);
    let floor = v.floor(a, Partner::Sphere(b));
    assert_eq!(floor, 2e-9);
    let at = v.law(a, Partner::Sphere(b), floor);
    for h in [0.5 * floor, 0.0, -floor] {
        let (u, f) = v.law(a, Partner::Sphere(b), h);
        assert_eq!(f, at.1);
        assert!((u - (at.0 - at.1 * (h - floor))).abs() < 1e-12 * at.0.abs());
    }
    let fixed = VanDerWaals::new(A_H, 0.0, 1e-6, Some(4e-10), 1e-3, vec![]);
    assert_eq!(fixed.floor(a, Partner::Plane), 4e-10);
}

/// Through the `Force` trait: the forces on two spheres near a floor and a collector are minus the gradient
/// of the energy.
#[test]
fn forces_are_the_energy_gradient() {
    let floor = Surface::Plane(Plane { point: Vector3::zeros(), normal: Vector3::z() });
    let ball = Surface::Ball(Ball { centre: Vector3::new(0.0, 12.0e-6, 1.0e-6), radius: 10.0e-6 });
    let v = vdw(0.0, vec![floor, ball]);
    let x = vec![Vector3::new(0.0, 1.05e-6, 1.03e-6), Vector3::new(1.1e-6, 0.8e-6, 0.6e-6)];
    let s = crate::forces::spheres_at(x, &[1e-6, 0.5e-6], 0.0);
    crate::forces::assert_minus_gradient(&v, &s, 1e-12, 1e-5);
}

/// An approaching pair may close a tenth of its gap per sub-step; a receding one sets no limit.
#[test]
fn the_step_resolves_the_approach() {
    let v = vdw(0.0, vec![]);
    let (a, gap, speed) = (1e-6, 5e-8, 1e-3);
    let mut s = crate::forces::spheres_at(vec![Vector3::zeros(), Vector3::new(2.0 * a + gap, 0.0, 0.0)], &[a, a], 0.0);
    s.state.velocity[0] = speed;
    let limit = v.step_limit(&s, 1.0).expect("approaching");
    assert!((limit - STEP_FRACTION * gap / speed).abs() < 1e-12 * limit);
    assert_eq!(v.step_limit(&s, 0.5 * STEP_FRACTION * gap / speed), None, "the step closes less than a tenth");
    s.state.velocity[0] = -speed;
    assert_eq!(v.step_limit(&s, 1.0), None);
}
