//! `dhd plan` (docs/planner.md): the numbers that decide what a scene needs, against hand-computed values.

use dhd::planner::numbers::numbers;
use dhd::scene::Scene;
use std::f64::consts::PI;

/// Two glass spheres settling in water above a glass floor: `tau = 2 rho a^2 / (9 mu)`, Stokes' settling speed,
/// its Stokes, Peclet and Reynolds numbers, the smallest gap (the pair's), and `dt` over the Hertz time of a
/// sphere hitting the floor at that speed, `2.87 (m^2 / (a E*^2 v))^(1/5)`.
#[test]
fn the_numbers_of_a_settling_pair() {
    let (a, rho, mu, dt) = (1e-5, 2500.0, 1e-3, 1e-4);
    let text = format!(
        "[fluid]\nviscosity = {mu:e}\ndensity = 1000\ntemperature = 300\n[gravity]\nacceleration = [0, 0, -9.81]\n\
         [integrator]\ndt = {dt:e}\nsteps = 1\n[materials.glass]\nyoung = 6.3e10\npoisson = 0.22\n\
         [[walls]]\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = \"glass\"\n\
         [[particles]]\nposition = [0, 0, 3e-5]\nradius = {a:e}\ndensity = {rho}\nmaterial = \"glass\"\n\
         [[particles]]\nposition = [2.1e-5, 0, 3e-5]\nradius = {a:e}\ndensity = {rho}\nmaterial = \"glass\"\n"
    );
    let scene = Scene::parse(&text, "plan", &[]).expect("scene");
    let n = numbers(&scene);
    assert_eq!(n.particles, 2);
    assert_eq!(n.classes.len(), 1);
    let c = &n.classes[0];
    let close =
        |got: f64, want: f64, what: &str| assert!((got / want - 1.0).abs() < 1e-12, "{what}: {got:e} vs {want:e}");
    close(c.tau, 2.0 * rho * a * a / (9.0 * mu), "tau");
    let u = 2.0 / 9.0 * (rho - 1000.0) * 9.81 * a * a / mu;
    close(c.speed, u, "settling speed");
    assert_eq!(c.driven_by, "settling");
    close(c.stokes(), c.tau * u / a, "Stokes");
    close(c.peclet(mu, 1.380649e-23 * 300.0), 6.0 * PI * mu * a * a * u / (1.380649e-23 * 300.0), "Peclet");
    close(c.reynolds(1000.0, mu), 1000.0 * u * 2.0 * a / mu, "Reynolds");
    let gap = n.smallest_gap.expect("a pair 0.1 a apart");
    assert!((gap.over_radius - 0.1).abs() < 1e-9 && gap.between == "particles 0 and 1", "{gap:?}");
    let e_star: f64 = 6.3e10 / (2.0 * (1.0 - 0.22 * 0.22));
    let m = rho * 4.0 / 3.0 * PI * a.powi(3);
    // glass on glass: the sphere against the floor (R = a, m) and against one like it (a/2, m/2)
    let floor = 2.87 * (m * m / (a * e_star * e_star * u)).powf(0.2);
    let like = 2.87 * ((m / 2.0).powi(2) / (a / 2.0 * e_star * e_star * u)).powf(0.2);
    close(n.dt_over_collision.expect("materials"), dt / floor.min(like), "dt / t_c");
    let box_volume = 4.1e-5 * 2e-5 * 2e-5;
    close(n.volume_fraction, 2.0 * 4.0 / 3.0 * PI * a.powi(3) / box_volume, "volume fraction");
}

/// `dhd plan` reads every ready scene and study file.
#[test]
fn plan_reads_every_config() {
    for entry in std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/configs")).expect("configs") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let out = std::process::Command::new(env!("CARGO_BIN_EXE_dhd"))
                .arg("plan")
                .arg(&path)
                .output()
                .expect("dhd plan");
            assert!(out.status.success(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
            assert!(String::from_utf8_lossy(&out.stdout).contains("| radius (m) |"), "{}", path.display());
        }
    }
}

/// `auto` as users run it: `dhd run` with both keys `auto` prints the plan, records it in `run.json` and names
/// the choices in `scene.resolved.toml` (which then runs as it is).
#[test]
fn an_auto_run_records_its_plan() {
    let out = std::env::temp_dir().join(format!("dhd-auto-run-{}", std::process::id()));
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_dhd"))
        .args(["run", concat!(env!("CARGO_MANIFEST_DIR"), "/configs/settling_doublet.toml"), "--out"])
        .arg(&out)
        .args([
            "--set",
            "hydrodynamics.model=\"auto\"",
            "--set",
            "integrator.scheme=\"auto\"",
            "--set",
            "integrator.steps=20",
        ])
        .output()
        .expect("dhd run");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(stderr.contains("plan at tolerance 1e-2 against rpy+lubrication"), "{stderr}");
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).expect("run.json")).expect("json");
    let plan = &info["plan"];
    assert_eq!(plan["model"], "rpy+lubrication", "{plan}");
    assert_eq!(plan["scheme"], "drag-implicit", "{plan}");
    assert!(plan["decisions"].as_array().is_some_and(|d| d.len() >= 3), "{plan}");
    let resolved = std::fs::read_to_string(out.join("scene.resolved.toml")).expect("resolved");
    assert!(!resolved.contains("\"auto\"") && resolved.contains("rpy+lubrication"), "{resolved}");
    let again = dhd::scene::Scene::load(&out.join("scene.resolved.toml"), &[]).expect("the resolved scene reads");
    assert!(again.plan.is_none() && again.hydrodynamics.reuse_distance == plan["reuse_distance"].as_f64().unwrap());
    std::fs::remove_dir_all(&out).ok();
}
