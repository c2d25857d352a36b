//! Fixed spheres (`[[particles]] fixed = true`): no degrees of freedom, but they take part in the
//! hydrodynamics and in contact (docs/physics.md §9, `kinematics`).

use dhd::integrate::Scheme;
use dhd::scene::Scene;
use nalgebra::Vector3;

/// A small sphere (radius a/100) near a fixed sphere of radius a in a uniform stream U moves with
/// Stokes's (1851) flow past a sphere,
/// `u(x) = U - (3a / 4r) (U + (U.e) e) - (a^3 / 4r^3) (U - 3 (U.e) e)`.
/// The RPY pair coupling of the fixed sphere's drag reproduces exactly this field (plus the tracer's
/// Faxen term, (a/100)^2 / r^2 ~ 1e-5); the tracer's own reflection on the fixed sphere is O(a_t a / r^2)
/// ~ 1e-3 of U at r = 3a. Tolerance: 3e-3 U. Every scheme, with rpy and rpy+lubrication.
#[test]
fn a_tracer_near_a_fixed_sphere_follows_the_stokes_flow_past_it() {
    let (a, u) = (1e-5, Vector3::new(1e-4, 0.0, 0.0));
    for model in ["rpy", "rpy+lubrication"] {
        for scheme in Scheme::ALL {
            for pos in [[0.0, 3.0 * a, 0.0], [2.0 * a, 2.0 * a, 0.5 * a], [-4.0 * a, 0.0, 1.0 * a]] {
                // tracer: tau = 2 rho a_t^2 / (9 mu) = 2.2e-9 s (tau_r = 0.3 tau bounds explicit): 200 steps
                // of 4.5 tau, or 2000 of 0.36 tau, leave nothing of the start from rest
                let dt = if scheme == Scheme::Explicit { 8e-10 } else { 1e-8 };
                let text = format!(
                    "[fluid]\nviscosity = 1e-3\n[flow]\nkind = \"uniform\"\nvelocity = [{:e}, 0, 0]\n\
                     [hydrodynamics]\nmodel = \"{model}\"\n[integrator]\nscheme = \"{}\"\ndt = {dt:e}\nsteps = 1\n\
                     [[particles]]\nposition = [0, 0, 0]\nradius = {a:e}\ndensity = 1000\nfixed = true\n\
                     [[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {:e}\ndensity = 1000\n",
                    u.x,
                    scheme.name(),
                    pos[0],
                    pos[1],
                    pos[2],
                    a / 100.0
                );
                let mut sim = Scene::parse(&text, "tracer", &[]).expect("scene").simulation();
                let steps = if scheme == Scheme::Explicit { 2000 } else { 200 };
                for _ in 0..steps {
                    sim.step().unwrap_or_else(|e| panic!("{model} {scheme}: {e}"));
                }
                let s = &sim.system.state;
                assert_eq!(s.positions[0], Vector3::zeros(), "the fixed sphere stays");
                assert_eq!(s.translational(0), Vector3::zeros());
                let x = s.positions[1];
                let (r, e) = (x.norm(), x.normalize());
                let ue = u.dot(&e);
                let stokes = u - (u + e * ue) * (0.75 * a / r) - (u - e * (3.0 * ue)) * (0.25 * a.powi(3) / r.powi(3));
                let got = s.translational(1);
                assert!(
                    (got - stokes).norm() < 3e-3 * u.norm(),
                    "{model} {scheme} at {pos:?}: tracer moves at {got:?}, Stokes flow {stokes:?} (disturbance {:.3} U)",
                    (stokes - u).norm() / u.norm()
                );
            }
        }
    }
}

/// A sphere dropped in vacuum onto a fixed sphere bounces and comes to rest on top of it (dissipative
/// Hertz contact), the fixed sphere never moving: its Hertz overlap at rest is the static one,
/// `xi = (3 m g / (4 E* sqrt(R_eff)))^(2/3)`.
#[test]
fn a_sphere_comes_to_rest_on_a_fixed_one() {
    let text = "[hydrodynamics]\nmodel = \"none\"\n[gravity]\nacceleration = [0, 0, -9.81]\n\
                [materials.glass]\nyoung = 1e8\npoisson = 0.3\ndamping = 1e-4\n\
                [integrator]\ndt = 1e-4\nsteps = 3000\n\
                [[particles]]\nposition = [0, 0, 0]\nradius = 1e-3\ndensity = 2500\nmaterial = \"glass\"\nfixed = true\n\
                [[particles]]\nposition = [0, 0, 2.2e-3]\nradius = 1e-3\ndensity = 2500\nmaterial = \"glass\"\n";
    let scene = Scene::parse(text, "rest", &[]).expect("scene");
    let mut sim = scene.simulation();
    for _ in 0..scene.integrator.steps {
        sim.step().expect("step");
    }
    let s = &sim.system.state;
    assert_eq!(s.positions[0], Vector3::zeros());
    let p = &sim.system.particles[1];
    let e_star = 1e8 / (2.0 * (1.0 - 0.09));
    let xi = (3.0 * p.mass() * 9.81 / (4.0 * e_star * (0.5e-3f64).sqrt())).powf(2.0 / 3.0);
    let gap = s.positions[1].z - 2e-3;
    assert!((gap + xi).abs() < 1e-3 * xi, "overlap {:e}, static Hertz {xi:e}", -gap);
    assert!(s.translational(1).norm() < 1e-6, "at rest: {:?}", s.translational(1));
}

#[test]
fn fixed_spheres_are_checked() {
    let base = "[fluid]\nviscosity = 1e-3\n[integrator]\ndt = 1e-6\nsteps = 1\n\
                [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 1000\nfixed = true\n";
    let moving = base.replace("fixed = true", "fixed = true\nvelocity = [1, 0, 0]");
    let e = Scene::parse(&moving, "scene.toml", &[]).expect_err("moving fixed").to_string();
    assert!(e.contains("particles.0.velocity") && e.contains("does not move"), "{e}");
    let e = Scene::parse(base, "scene.toml", &[]).expect_err("all fixed").to_string();
    assert!(e.contains("every sphere is fixed"), "{e}");
    let two = format!("{base}[[particles]]\nposition = [3e-6, 0, 0]\nradius = 1e-6\ndensity = 1000\n");
    let scene = Scene::parse(&two, "scene.toml", &[]).expect("one fixed, one free");
    assert_eq!(Scene::parse(&scene.to_toml(), "resolved", &[]).expect("resolved"), scene);
    assert_eq!(scene.simulation().system.kinematics.dofs(), 6);
}
