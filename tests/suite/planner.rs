//! The planner's estimates against the real errors of what they drop (docs/planner.md §4): each decision's
//! estimate must bound the error measured by running, or solving, the scene both ways.

use dhd::hydro::Model;
use dhd::integrate::Scheme;
use dhd::planner::estimates::{far_field, largest_of, loads};
use dhd::planner::Plan;
use dhd::scene::Scene;
use nalgebra::Vector3;

/// Glass spheres of radius 10 um settling in water: `U = 3.27e-4 m/s`, `tau = 5.6e-5 s`.
const A: f64 = 1e-5;

fn scene(head: &str, positions: &[Vector3<f64>], radius: f64, density: f64) -> String {
    let mut t = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\n{head}\n[gravity]\nacceleration = [0, 0, -9.81]\n[output]\nevery = 100\n"
    );
    for x in positions {
        t.push_str(&format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {radius:e}\ndensity = {density}\n",
            x.x, x.y, x.z
        ));
    }
    t
}

/// A reproducible uniform number in [0, 1) (xorshift), so that the scenes need no seed plumbing.
fn uniform(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// `n` points at random in a ball of radius `r`, no two closer than `d`.
fn cloud(n: usize, d: f64, r: f64, seed: u64) -> Vec<Vector3<f64>> {
    let mut s = seed;
    let mut out: Vec<Vector3<f64>> = Vec::new();
    while out.len() < n {
        let x = Vector3::new(uniform(&mut s), uniform(&mut s), uniform(&mut s)).map(|v| (2.0 * v - 1.0) * r);
        if x.norm() < r && out.iter().all(|y| (x - y).norm() > d) {
            out.push(x);
        }
    }
    out
}

fn lattice(side: usize, spacing: f64, jitter: f64, seed: u64) -> Vec<Vector3<f64>> {
    let mut s = seed;
    let mut out = Vec::new();
    for i in 0..side {
        for j in 0..side {
            for k in 0..side {
                let d = Vector3::new(uniform(&mut s), uniform(&mut s), uniform(&mut s)).map(|v| (v - 0.5) * jitter);
                out.push(Vector3::new(i as f64, j as f64, k as f64) * spacing + d);
            }
        }
    }
    out
}

fn plan_of(scene: &Scene) -> &Plan {
    scene.plan.as_ref().expect("an auto scene has a plan")
}

fn decision<'a>(plan: &'a Plan, what: &str) -> &'a dhd::planner::Decision {
    plan.decisions.iter().find(|d| d.what == what).unwrap_or_else(|| panic!("no {what} decision: {plan:?}"))
}

/// Translational velocities of the scene now (noise-free).
fn velocities(scene: &Scene) -> Vec<Vector3<f64>> {
    let v = scene.simulation().velocities().expect("positive definite");
    v.chunks(6).map(|c| Vector3::new(c[0], c[1], c[2])).collect()
}

fn largest_relative(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a - b).norm() / b.norm()).fold(0.0, f64::max)
}

/// The case where the naive choice fails: a dilute cloud of 300 spheres (volume fraction 4e-4, at least 25
/// radii apart) and a budget of 5 %. No neighbour alone changes a sphere's velocity by the budget, but the
/// summed far field makes the cloud settle several times faster than one sphere: the planner must keep the far
/// field, and its summed estimate is the real error of dropping it (equal for forces alone: the far-field pass
/// is the RPY product).
#[test]
fn a_dilute_cloud_keeps_its_far_field() {
    let n = 300;
    let x = cloud(n, 25.0 * A, 150.0 * A, 7);
    let text = scene(
        "temperature = 0\n[hydrodynamics]\nmodel = \"auto\"\n[plan]\nreference = \"rpy\"\ntolerance = 0.05\n[integrator]\ndt = 1e-4\nsteps = 1",
        &x,
        A,
        2500.0,
    );
    let auto = Scene::parse(&text, "cloud", &[]).expect("scene");
    let plan = plan_of(&auto);
    assert_eq!(plan.model, Model::Rpy, "{:?}", plan.decisions);
    let free = Scene::parse(&text, "cloud", &["hydrodynamics.model=\"free-draining\"".into()]).expect("scene");
    let (u_rpy, u_free) = (velocities(&auto), velocities(&free));
    let mean = u_rpy.iter().map(|u| u.z).sum::<f64>() / n as f64 / u_free[0].z;
    assert!(mean > 2.0, "the cloud settles {mean} times faster than one sphere");
    let real = u_rpy.iter().zip(&u_free).map(|(a, b)| (a - b).norm() / b.norm()).fold(0.0, f64::max);
    let system = auto.system();
    let est = far_field(&system, &loads(&system, &vec![Vector3::zeros(); n]));
    assert!(est.nearest < plan.tolerance, "the nearest neighbour alone: {:e}", est.nearest);
    assert!(real > plan.tolerance, "dropping the far field errs by {real:e}");
    println!(
        "cloud: {mean:.2} times one sphere; nearest {:.3e}, summed {:.3e}, real {real:.3e}",
        est.nearest, est.coherent
    );
    assert!(est.coherent >= real * (1.0 - 1e-9) && est.coherent <= real * 1.01, "{:e} vs {real:e}", est.coherent);
}

/// The near-field cutoff from the budget (5 %), in a jittered lattice of 64 spheres at volume fraction 0.15:
/// the velocities with the planned cutoff against those with every pair the tables hold corrected (the
/// reference) differ by less than the estimate.
#[test]
fn the_near_field_cutoff_bounds_its_error() {
    let x = lattice(4, 3.0 * A, 0.4 * A, 3);
    let head =
        "temperature = 0\n[hydrodynamics]\nmodel = \"auto\"\n[plan]\ntolerance = 0.05\n[integrator]\ndt = 1e-6\nsteps = 1";
    let text = scene(head, &x, A, 2500.0);
    let auto = Scene::parse(&text, "bed", &[]).expect("scene");
    let plan = plan_of(&auto);
    assert_eq!(plan.model, Model::RpyLubrication, "{:?}", plan.decisions);
    let cutoff = plan.lubrication_cutoff.expect("a near field");
    assert!(cutoff < 10.0, "cutoff {cutoff}");
    let full = Scene::parse(
        &text,
        "bed",
        &["hydrodynamics.model=\"rpy+lubrication\"".into(), "hydrodynamics.lubrication_cutoff=10".into()],
    )
    .expect("scene");
    let real = largest_relative(&velocities(&auto), &velocities(&full));
    let est = decision(plan, "near field").error;
    println!("cutoff {cutoff:.3}: real {real:.3e}, estimated {est:.3e}");
    assert!(real > 0.0 && real <= est, "real {real:e} against the estimate {est:e}");
}

/// Heavy grains at `kT > 0`: the noise is dropped, and the positions with and without it differ by the
/// estimated Brownian displacement over the run, relative to Stokes' settling distance: its rms (27 spheres, 81
/// components: the sample's rms is within 8 % of its expectation; 5 standard errors allowed), and the largest of
/// the 27 below the estimate, which is the expected largest.
#[test]
fn heavy_grains_drop_their_noise() {
    let x = lattice(3, 40.0 * A, 0.0, 1);
    let head =
        "temperature = 300\n[hydrodynamics]\nmodel = \"auto\"\n[integrator]\nscheme = \"auto\"\ndt = 1e-3\nsteps = 100";
    let text = scene(head, &x, A, 2500.0);
    let auto = Scene::parse(&text, "grains", &[]).expect("scene");
    let plan = plan_of(&auto).clone();
    assert!(!plan.brownian, "{:?}", plan.decisions);
    let est = decision(&plan, "noise").error;
    assert!(est < plan.tolerance && est > 0.0);
    // the same plan with the noise kept
    let sets: Vec<String> = plan.sets.iter().filter(|s| !s.starts_with("fluid.temperature")).cloned().collect();
    let noisy = Scene::parse(&text.replace("\"auto\"", "\"drag-implicit\""), "grains", &sets).expect("scene");
    assert!(noisy.fluid.temperature > 0.0 && noisy.model() == plan.model);
    let run = |scene: &Scene| {
        let mut sim = scene.simulation();
        for _ in 0..scene.integrator.steps {
            sim.step().expect("step");
        }
        sim.system.state.positions.clone()
    };
    let (quiet, loud) = (run(&auto), run(&noisy));
    let travel = 2.0 / 9.0 * 1500.0 * 9.81 * A * A / 1e-3 * 0.1;
    let rms = (quiet.iter().zip(&loud).map(|(a, b)| (a - b).norm_squared()).sum::<f64>() / x.len() as f64).sqrt();
    let measured = rms / travel;
    let largest = quiet.iter().zip(&loud).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max) / travel;
    let rms_estimate = est / largest_of(x.len());
    println!("noise: rms {measured:.3e} (estimated {rms_estimate:.3e}), largest {largest:.3e} (estimated {est:.3e})");
    assert!((measured / rms_estimate - 1.0).abs() < 5.0 * 0.08, "measured {measured:e} against {rms_estimate:e}");
    assert!(largest <= est, "the largest {largest:e} against {est:e}");
}

/// A dilute Brownian suspension at `dt >> tau`: overdamped (the reference too, beyond 10 `tau_min`), the far
/// field kept and the near field dropped, at a fraction of the reference's cost. Against an inertial reference
/// (`scheme = "exponential"`, where the decision is advice) overdamped's estimated error is the collective
/// relaxation time over the frame interval, which bounds the exact Ornstein-Uhlenbeck lag of the mean-square
/// displacement, `tau (1 - exp(-t / tau)) / t`, at every frame.
#[test]
fn a_dilute_brownian_suspension_is_overdamped() {
    let (a, rho) = (5e-7, 1050.0);
    let x = lattice(4, 30.0 * a, 0.0, 1);
    let head = "temperature = 300\n[hydrodynamics]\nmodel = \"auto\"\n[integrator]\nscheme = \"auto\"\ndt = 1e-4\nsteps = 1000";
    let text = scene(head, &x, a, rho);
    let auto = Scene::parse(&text, "colloids", &[]).expect("scene");
    let plan = plan_of(&auto);
    assert_eq!((plan.scheme, plan.model), (Scheme::Overdamped, Model::Rpy), "{:?}", plan.decisions);
    assert!(plan.brownian && plan.cost < 0.5, "{plan:?}");
    let inertial = Scene::parse(&text, "colloids", &["integrator.scheme=\"exponential\"".into()]).expect("scene");
    let advice = plan_of(&inertial);
    assert_eq!(advice.scheme, Scheme::Exponential, "not auto: the scene's scheme runs");
    let est = decision(advice, "inertia and scheme").error;
    assert!(
        decision(advice, "inertia and scheme").chosen == "overdamped"
            && !decision(advice, "inertia and scheme").applied
    );
    let tau = 2.0 * rho * a * a / (9.0 * 1e-3);
    let frame = 100.0 * 1e-4;
    let system = inertial.system();
    let c = far_field(&system, &loads(&system, &vec![Vector3::zeros(); x.len()])).coherent;
    assert!((est / (tau * (1.0 + c) / frame) - 1.0).abs() < 1e-9, "{est:e} against tau (1 + {c}) / t_f");
    for k in 1..=10 {
        let t = frame * k as f64;
        assert!(tau * (1.0 - (-t / tau).exp()) / t <= est);
    }
}

/// The refresh: a settling cluster of 27 spheres (rpy, non-Brownian) holding its hydrodynamics for the planned
/// distance ends where updating every step puts it, within the estimate times the distance travelled.
#[test]
fn the_reuse_distance_bounds_its_error() {
    let x = lattice(3, 3.0 * A, 0.2 * A, 5);
    let head = "temperature = 0\n[hydrodynamics]\nmodel = \"auto\"\n[plan]\nreference = \"rpy\"\n[integrator]\ndt = 2e-5\nsteps = 400";
    let text = scene(head, &x, A, 2500.0);
    let auto = Scene::parse(&text, "cluster", &[]).expect("scene");
    let plan = plan_of(&auto).clone();
    assert_eq!(plan.model, Model::Rpy, "{:?}", plan.decisions);
    assert!(plan.reuse_distance > 0.0, "{:?}", plan.decisions);
    let every = Scene::parse(&text, "cluster", &["hydrodynamics.model=\"rpy\"".into()]).expect("scene");
    assert_eq!(every.hydrodynamics.reuse_distance, 0.0);
    let run = |scene: &Scene| {
        let mut sim = scene.simulation();
        for _ in 0..scene.integrator.steps {
            sim.step().expect("step");
        }
        (sim.system.state.positions.clone(), sim.updates)
    };
    let ((held, updates), (fresh, _)) = (run(&auto), run(&every));
    let travel = x.iter().zip(&fresh).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    let real = held.iter().zip(&fresh).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max) / travel;
    let est = decision(&plan, "refresh").error;
    println!("reuse {:.3e}: {updates} updates, real {real:.3e}, estimated {est:.3e}", plan.reuse_distance);
    assert!(updates < 400 && real > 0.0 && real <= est, "real {real:e} against {est:e}");
}

/// A colloid just upstream of a collector needs the near field for the collector alone (no pair, no wall): the
/// plan keeps it with the smallest cutoff the scene accepts, and the planned scene reads.
#[test]
fn a_colloid_at_a_collector_keeps_the_near_field() {
    let a = 5e-7;
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = 0\n[flow]\nkind = \"sphere\"\nradius = 1e-4\n\
         velocity = [0, 0, 1e-4]\n[hydrodynamics]\nmodel = \"auto\"\n[integrator]\ndt = 1e-4\nsteps = 10\n\
         [[particles]]\nposition = [0, 0, {:e}]\nradius = {a:e}\ndensity = 1050\n",
        -(1e-4 + a * 1.05)
    );
    let auto = Scene::parse(&text, "collector", &[]).expect("the planned scene reads");
    let plan = plan_of(&auto);
    assert_eq!(plan.model, Model::RpyLubrication, "{:?}", plan.decisions);
    assert!(plan.lubrication_cutoff.is_some_and(|c| c > auto.hydrodynamics.roughness), "{plan:?}");
}
