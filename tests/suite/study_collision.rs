//! `dhd study collision` (docs/studies.md) against its exact limits: without hydrodynamic interactions or
//! attraction the spheres collide exactly when their paths come within the floor of touching (efficiency 1
//! but for the floor); with the exact two-sphere hydrodynamics and no attraction smooth spheres never touch,
//! and the efficiency falls with the roughness that lets them.

use dhd::study::collision::{run, Outcome};
use dhd::study::StudyFile;

fn study(model: &str, roughness: f64, extra: &str) -> String {
    format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\n[gravity]\nacceleration = [0, 0, -9.81]\n\
         [hydrodynamics]\nmodel = \"{model}\"\nroughness = {roughness:e}\n\
         [integrator]\nscheme = \"overdamped\"\ndt = 0.02\nsteps = 1\n[study]\nstart_distance = 10\n{extra}\
         [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 2500\n\
         [[particles]]\nposition = [0, 0, -1e-5]\nradius = 0.5e-6\ndensity = 2500\n"
    )
}

#[test]
fn without_interactions_the_efficiency_is_geometric() {
    let s = StudyFile::parse(&study("free-draining", 1e-3, ""), "c.toml", &[]).expect("study");
    let e = run(&s, false).expect("runs");
    // straight relative paths collide within the floor (roughness x mean radius) of touching
    let want = ((1.5e-6 + e.floor) / 1.5e-6f64).powi(2);
    assert!((e.efficiency / want - 1.0).abs() < e.tolerance, "{} vs {want}", e.efficiency);
    for a in &e.at_start {
        // straight paths do not depend on the start: each bisection is within its own third of the tolerance
        assert!((a.efficiency / want - 1.0).abs() < e.tolerance / 3.0, "from {}: {}", a.start_distance, a.efficiency);
    }
    assert!(e.trajectories.iter().any(|t| t.outcome == Outcome::Passed));
}

#[test]
fn smooth_spheres_without_attraction_hardly_collide() {
    let rough = run(&StudyFile::parse(&study("rpy+lubrication", 1e-3, ""), "c.toml", &[]).unwrap(), false).unwrap();
    let smooth = run(&StudyFile::parse(&study("rpy+lubrication", 1e-5, ""), "c.toml", &[]).unwrap(), false).unwrap();
    assert!(rough.efficiency < 1e-2, "{}", rough.efficiency);
    assert!(smooth.efficiency < 0.5 * rough.efficiency, "{} vs {}", smooth.efficiency, rough.efficiency);
}

#[test]
fn bad_studies_are_one_line_errors() {
    let base = study("free-draining", 1e-3, "");
    let cases = [
        (base.replace("radius = 0.5e-6", "radius = 2e-6"), "particles.1.radius"),
        (base.replace("viscosity = 1e-3", "viscosity = 1e-3\ntemperature = 300"), "fluid.temperature"),
        (base.replace("start_distance = 10", "start_distance = 10\nstarting = 3"), "study.starting"),
        (base.replace("start_distance = 10", "start_distance = -1"), "study.start_distance"),
        (base.replace("acceleration = [0, 0, -9.81]", "acceleration = [0, 0, 0]"), "gravity.acceleration"),
    ];
    for (text, key) in cases {
        let e = StudyFile::parse(&text, "c.toml", &[]).and_then(|s| run(&s, false).map(|_| ())).expect_err(key);
        assert!(e.contains(key) && e.lines().count() == 1, "{key}: {e}");
    }
}

/// A sweep runs each value as its own study and tabulates them: without interactions each point is
/// geometric but for its floor.
#[test]
fn a_sweep_tabulates_each_point() {
    let dir = std::env::temp_dir().join(format!("dhd_sweep_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("study.toml");
    std::fs::write(&path, study("free-draining", 1e-3, "")).unwrap();
    use dhd::study::{collision::Prepared, work};
    let job = work::Job::load("collision", &path, &[], Some("particles.1.radius=0.3e-6,0.7e-6")).unwrap();
    let results = work::outputs::<Prepared>(&job, std::path::Path::new(""), false).unwrap();
    work::write::<Prepared>(&job, &results, &dir.join("out")).unwrap();
    for (r, a2) in results.iter().zip([0.3e-6, 0.7e-6]) {
        let want = ((1e-6 + a2 + r.floor) / (1e-6 + a2)).powi(2);
        assert!((r.efficiency / want - 1.0).abs() < r.tolerance, "{a2:e}: {}", r.efficiency);
    }
    let csv = std::fs::read_to_string(dir.join("out/sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.starts_with("particles.1.radius,efficiency") && dir.join("out/1/efficiency.json").exists());
    let e = dhd::study::parse_sweep("particles.1.radius").unwrap_err();
    assert!(e.contains("KEY=V1,V2"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
