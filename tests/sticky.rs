//! Sticky merges (docs/physics.md §9): two free spheres of a sticky material that touch become one rigid
//! body, keeping linear and angular momentum to round-off, and move rigidly afterwards.

use dhd::scene::Scene;
use dhd::simulation::Simulation;
use nalgebra::Vector3;

const SCENE: &str = r#"
[hydrodynamics]
model = "none"
[integrator]
scheme = "explicit"
dt = 1.0e-4
steps = 400
[materials.glue]
young = 1.0e7
poisson = 0.3
sticky = true
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-3
density = 2500.0
velocity = [0.02, 0.0, 0.001]
angular_velocity = [0.0, 3.0, 1.0]
material = "glue"
[[particles]]
position = [3.0e-3, 1.0e-3, 0.0]
radius = 1.4e-3
density = 1500.0
angular_velocity = [-2.0, 0.0, 0.0]
material = "glue"
"#;

/// Total linear momentum and angular momentum about the origin (orbital and spin), and kinetic energy.
fn totals(sim: &Simulation) -> (Vector3<f64>, Vector3<f64>, f64) {
    let s = &sim.system.state;
    let (mut p, mut l, mut e) = (Vector3::zeros(), Vector3::zeros(), 0.0);
    for (i, q) in sim.system.particles.iter().enumerate() {
        let (u, w) = (s.translational(i), s.angular(i));
        p += u * q.mass();
        l += s.positions[i].cross(&u) * q.mass() + w * q.inertia();
        e += 0.5 * q.mass() * u.norm_squared() + 0.5 * q.inertia() * w.norm_squared();
    }
    (p, l, e)
}

#[test]
fn touching_sticky_spheres_merge_keeping_momentum_and_move_rigidly() {
    let mut sim = Scene::parse(SCENE, "sticky.toml", &[]).expect("scene").simulation();
    let (p0, l0, e0) = totals(&sim);
    let mut steps = 0;
    while sim.merges.is_empty() {
        sim.step().expect("step");
        steps += 1;
        assert!(steps < 1000, "the spheres meet within 0.1 s");
    }
    assert!(steps > 1, "they start apart");
    assert_eq!(sim.merges.len(), 1);
    assert_eq!(sim.system.kinematics.bodies().count(), 1);
    assert_eq!(sim.system.kinematics.dofs(), 6);
    let (p, l, e) = totals(&sim);
    assert!((p - p0).norm() < 1e-13 * p0.norm(), "linear momentum {p} against {p0}");
    assert!((l - l0).norm() < 1e-13 * l0.norm(), "angular momentum {l} against {l0}");
    let lost = sim.merges[0].energy_lost;
    assert!(lost > 0.0 && (e0 - lost - e).abs() < 1e-12 * e0, "energy {e0} - {lost} against {e}");
    // rigid from then on: the centres keep their distance
    let d = |s: &Simulation| (s.system.state.positions[1] - s.system.state.positions[0]).norm();
    let d0 = d(&sim);
    for _ in 0..200 {
        sim.step().expect("step");
    }
    assert!((d(&sim) / d0 - 1.0).abs() < 1e-12, "the merged body keeps its shape");
    // and its momenta, to round-off (measured 7.6e-16 and 6.6e-13 over these 200 steps: a few eps per step,
    // as for a free body in vacuum, docs/physics.md §9)
    let (p2, l2, _) = totals(&sim);
    let (dp, dl) = ((p2 - p0).norm() / p0.norm(), (l2 - l0).norm() / l0.norm());
    assert!(dp < 1e-13 && dl < 2e-12, "momentum drift {dp:e}, angular {dl:e}");
}
