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

/// `events.csv` names bodies as `bodies.csv` does: a rigid doublet (body 0) that a third sphere joins
/// becomes body 0 again (the only body left), while two free spheres elsewhere first make body 1, and the
/// merge of the two bodies is recorded with both indices.
#[test]
fn merges_name_the_bodies_they_join() {
    let sphere = |x: f64, y: f64, v: f64, body: &str| {
        format!(
            "[[particles]]\nposition = [{x:e}, {y:e}, 0.0]\nradius = 1.0e-3\ndensity = 2500.0\nvelocity = [{v:e}, 0.0, 0.0]\n\
             material = \"glue\"\n{body}"
        )
    };
    let mut text = String::from(
        "[hydrodynamics]\nmodel = \"none\"\n[integrator]\nscheme = \"explicit\"\ndt = 1.0e-4\nsteps = 4000\n\
         [materials.glue]\nyoung = 1.0e7\npoisson = 0.3\nsticky = true\n[bodies.d]\njoint = \"rigid\"\n",
    );
    // the doublet at rest; a free pair meeting at once 10 mm away, then drifting onto the doublet's far end
    text += &sphere(0.0, 0.0, 0.0, "body = \"d\"\n");
    text += &sphere(2.0e-3, 0.0, 0.0, "body = \"d\"\n");
    text += &sphere(-10.0e-3, 0.0, 0.05, "");
    text += &sphere(-7.99e-3, 0.0, 0.0, "");
    let mut sim = Scene::parse(&text, "sticky.toml", &[]).expect("scene").simulation();
    while sim.merges.len() < 2 {
        sim.step().expect("step");
        assert!(sim.system.state.step < 4000, "both merges within 0.4 s");
    }
    let (first, second) = (&sim.merges[0], &sim.merges[1]);
    assert_eq!((first.bodies, first.new_body, first.members), ((None, None), 1, 2), "{first:?}");
    // the pair (body 1) meets the doublet (body 0): one body left, numbered 0
    let met = [second.bodies.0, second.bodies.1];
    assert!(met.contains(&Some(0)) && met.contains(&Some(1)), "{second:?}");
    assert_eq!((second.new_body, second.members), (0, 4), "{second:?}");
    assert_eq!(sim.system.kinematics.bodies().count(), 1);
}
