//! Numerical faults are detected and reported with the step, the matrix and the particle.

use dhd::hydro::{Model, PairCorrection};
use dhd::integrate::SchemeError;
use dhd::scene::Scene;
use dhd::simulation::{FailureKind, Simulation};
use nalgebra::Vector3;

/// A deliberately broken near-field correction that makes `R` indefinite.
struct Broken;

impl PairCorrection for Broken {
    fn cutoff(&self, _: f64, _: f64) -> f64 {
        f64::INFINITY
    }
    fn correction(&self, _: f64, _: f64, _: &Vector3<f64>, _: f64) -> Option<[[f64; 12]; 12]> {
        let mut d = [[0.0; 12]; 12];
        d[2][2] = -1.0; // F_z of sphere i (= 1 for the pair (1, 0)): far more negative than 6 pi mu a ~ 2e-8
        Some(d)
    }
}

fn pair(temperature: f64) -> Simulation {
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = {temperature}\n[integrator]\ndt = 1e-6\nsteps = 5\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-6\ndensity = 1050.0\n\
         [[particles]]\nposition = [3e-6, 0.0, 0.0]\nradius = 1e-6\ndensity = 1050.0\n"
    );
    let scene = Scene::parse(&text, "pair.toml", &[]).expect("scene");
    assert_eq!(scene.model(), Model::Rpy);
    scene.simulation()
}

#[test]
fn indefinite_resistance_is_reported_with_particle() {
    for (temperature, matrix) in [(298.15, "R"), (0.0, "M_m + dt R")] {
        let mut sim = pair(temperature);
        sim.step().expect("a good step first");
        sim.hydro.add_correction(Box::new(Broken));
        let before = sim.system.state.clone();
        let f = sim.step().expect_err("indefinite R must fail");
        assert_eq!(f.step, 1);
        match &f.kind {
            FailureKind::Scheme(SchemeError::NotPositiveDefinite(e)) => {
                assert_eq!(e.matrix, matrix);
                assert_eq!(e.particle(), 1);
            }
            other => panic!("wrong failure {other:?}"),
        }
        assert_eq!(sim.system.state, before, "a failed step leaves the last good state");
        let msg = f.to_string();
        assert!(msg.contains("step 1") && msg.contains("particle 1") && msg.contains("not positive definite"), "{msg}");
    }
}

#[test]
fn nan_in_the_state_is_reported() {
    let mut sim = pair(0.0);
    sim.system.state.velocity[3] = f64::NAN;
    let f = sim.step().expect_err("NaN must stop the run");
    assert!(matches!(f.kind, FailureKind::NonFinite { particle: 0, .. }), "{f:?}");
}

#[test]
fn huge_dense_scenes_are_refused_before_allocating() {
    let text = "[fluid]\nviscosity = 1e-3\n[integrator]\ndt = 1e-6\nsteps = 5\n\
                [[lattice]]\ncount = [60, 60, 60]\nspacing = 3e-6\nradius = 1e-6\ndensity = 1050.0\n";
    let sets = ["hydrodynamics.solver=\"dense\"".to_string()];
    let scene = Scene::parse(text, "huge.toml", &sets).expect("scene");
    let e = dhd::runner::check_memory(&scene).expect_err("216000 particles with dense rpy cannot fit");
    assert!(e.contains("216000 particles") && e.contains("solver = \"iterative\""), "{e}");
    // `auto` takes the matrix-free far field, whose Krylov vectors fit
    let scene = Scene::parse(text, "huge.toml", &[]).expect("scene");
    assert_eq!(scene.hydrodynamics.solver, dhd::scene::solver::Solver::Iterative);
    dhd::runner::check_memory(&scene).expect("the iterative solver's vectors fit");
}

/// A failed step leaves a rigid body where it was too: its pose is part of `K`, not of the state.
#[test]
fn a_failed_step_leaves_bodies_in_place() {
    let text = std::fs::read_to_string("configs/settling_rigid_trimer.toml").expect("scene file");
    let mut sim = Scene::parse(&text, "trimer.toml", &[]).expect("scene").simulation();
    sim.step().expect("a good step first");
    let pose = |s: &Simulation| {
        let (_, b) = s.system.kinematics.bodies().next().expect("a body");
        (b.centre, b.orientation)
    };
    let (before, state) = (pose(&sim), sim.system.state.clone());
    sim.system.state.velocity[3] = f64::NAN;
    sim.step().expect_err("NaN must stop the run");
    assert_eq!(pose(&sim), before, "the body's centre and orientation are those of the last good step");
    assert_eq!(sim.system.state.positions, state.positions);
}
