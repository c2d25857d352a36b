//! Hydrodynamic blocks (`hydrodynamics.block_gap`, docs/planner.md §3): far-apart groups as separate dense
//! hydrodynamics, coupled through the far field they induce on each other.

use dhd::scene::Scene;
use nalgebra::Vector3;

const A: f64 = 1e-5;

/// Four compact groups of 27 glass spheres (3 x 3 x 3, `spacing` centre to centre), their centres 100 radii
/// apart along a tilted line, settling in water.
fn four_groups(head: &str, spacing: f64) -> String {
    groups(head, spacing, 4)
}

/// The first `count` of those groups.
fn groups(head: &str, spacing: f64, count: usize) -> String {
    let mut t = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\n{head}\n[gravity]\nacceleration = [0, 0, -9.81]\n[output]\nevery = 100\n"
    );
    for g in 0..count {
        let c = Vector3::new(100.0, 30.0, 20.0) * g as f64 * A;
        for i in 0..27 {
            let x = c + Vector3::new((i % 3) as f64, (i / 3 % 3) as f64, (i / 9) as f64) * spacing * A;
            t.push_str(&format!(
                "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {A:e}\ndensity = 2500\n",
                x.x, x.y, x.z
            ));
        }
    }
    t
}

fn parse(text: &str) -> Scene {
    Scene::parse(text, "blocks.toml", &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// Translational and rotational velocities now (noise-free), 6N.
fn velocities(scene: &Scene) -> Vec<f64> {
    scene.simulation().velocities().expect("positive definite")
}

/// The largest difference of translational velocities over the largest translational velocity.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let u = |v: &[f64]| v.chunks(6).map(|c| Vector3::new(c[0], c[1], c[2])).collect::<Vec<_>>();
    let (a, b) = (u(a), u(b));
    let largest = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    a.iter().zip(&b).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max) / largest
}

const HEAD: &str = "temperature = 0\n[integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 10";

/// With `rpy` alone the blocks and their coupling are the full mobility: `U = M Q` either way, so the
/// velocities agree to round-off, while dropping the coupling changes them by the groups' far field.
#[test]
fn rpy_blocks_with_their_coupling_are_the_full_mobility() {
    let text = four_groups(&format!("{HEAD}\n[hydrodynamics]\nmodel = \"rpy\""), 2.5);
    let dense = velocities(&parse(&text));
    let blocked_scene = parse(&text.replace("model = \"rpy\"", "model = \"rpy\"\nblock_gap = 4"));
    let mut sim = blocked_scene.simulation();
    let blocked = sim.velocities().expect("positive definite");
    assert_eq!(sim.hydro.blocks().map(|b| b.sizes()), Some(vec![27; 4]));
    // the memory stated before the run is what the groups hold: 4 x 27^2 against 108^2
    assert_eq!(dhd::planner::needs::matrix_bytes(&blocked_scene), sim.hydro.dense_bytes());
    let err = relative(&blocked, &dense);
    assert!(err < 1e-10, "blocks differ from the dense mobility by {err:e}");
    // without the coupling the first group would settle as if alone, which is far from the full answer
    let alone = velocities(&parse(&groups(&format!("{HEAD}\n[hydrodynamics]\nmodel = \"rpy\""), 2.5, 1)));
    let coupling = relative(&alone, &dense[..alone.len()]);
    eprintln!("the other groups' far field: {coupling:e} of the velocities");
    assert!(coupling > 1e-2, "{coupling:e}");
}

/// With the near field inside the groups the blocks differ from the dense model: the dense model's pairwise
/// corrections act on the motion the other groups induce, the blocks' do not (they carry it as a flow). The
/// planner's estimate of that difference (the coupling times twice the near field's share) bounds it.
#[test]
fn near_field_blocks_differ_within_the_planners_estimate() {
    let text = four_groups(&format!("{HEAD}\n[hydrodynamics]\nmodel = \"rpy+lubrication\""), 2.2);
    let dense = velocities(&parse(&text));
    let blocked = velocities(&parse(&text.replace("rpy+lubrication\"", "rpy+lubrication\"\nblock_gap = 10")));
    let err = relative(&blocked, &dense);
    let auto = text.replace(
        "model = \"rpy+lubrication\"",
        "model = \"auto\"\n[plan]\ntolerance = 0.6\nreference = \"rpy+lubrication\"",
    );
    let scene = parse(&auto);
    let plan = scene.plan.as_ref().expect("a plan");
    assert_eq!((plan.blocks, plan.block_gap), (4, 10.0), "{plan:?}");
    let estimate = plan.decisions.iter().find(|d| d.what == "blocks").expect("a blocks decision").error;
    eprintln!("rpy+lubrication blocks: {err:e} against the estimate {estimate:e}");
    assert!(err > 1e-6 && err <= estimate, "blocks differ from the dense model by {err:e}, estimated {estimate:e}");
}

/// A run with blocks follows the dense one: inertial (drag-implicit) settling over 40 steps.
#[test]
fn an_inertial_run_in_blocks_follows_the_dense_one() {
    let head = "temperature = 0\n[integrator]\nscheme = \"drag-implicit\"\ndt = 2e-5\nsteps = 40\n[hydrodynamics]\nmodel = \"rpy\"";
    let text = four_groups(head, 2.5);
    let run = |text: &str| {
        let mut sim = parse(text).simulation();
        let start = sim.system.state.positions.clone();
        for _ in 0..40 {
            sim.step().expect("step");
        }
        (start, sim.system.state.positions.clone())
    };
    let (start, dense) = run(&text);
    let (_, blocked) = run(&text.replace("model = \"rpy\"", "model = \"rpy\"\nblock_gap = 4"));
    let travel = start.iter().zip(&dense).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    let err = dense.iter().zip(&blocked).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max) / travel;
    eprintln!("drag-implicit blocks over 40 steps: {err:e} of the travel {travel:e} m");
    // one sub-step of lag in the acceleration: the coupling (5.5e-2) times dt over the groups' relaxation time
    // (27 m / (6 pi mu 3.5 a) = 4.3e-4 s): 2.6e-3
    assert!(err < 2.6e-3, "{err:e}");
}

/// Groups regroup as spheres move: two spheres beyond the gap are two blocks, brought close they are one,
/// and the velocities are the dense ones in both configurations (each block a single sphere, so no near field is
/// split: the far field carried as a flow is exact).
#[test]
fn groups_follow_the_configuration() {
    let pair = |d: f64| {
        format!(
            "[fluid]\nviscosity = 1e-3\ndensity = 1000\n{HEAD}\n[hydrodynamics]\nmodel = \"rpy+lubrication\"\nblock_gap = 4\n\
             [gravity]\nacceleration = [0, 0, -9.81]\n[[particles]]\nposition = [0, 0, 0]\nradius = {A:e}\ndensity = 2500\n\
             [[particles]]\nposition = [{:e}, 0, {:e}]\nradius = {A:e}\ndensity = 5000\n",
            d * A,
            0.5 * d * A
        )
    };
    for (d, groups) in [(12.0, 2), (2.5, 1)] {
        let text = pair(d);
        let scene = parse(&text);
        let mut sim = scene.simulation();
        let blocked = sim.velocities().expect("positive definite");
        assert_eq!(sim.hydro.blocks().map(|b| b.sizes().len()), Some(groups), "d = {d}");
        let dense = velocities(&parse(&text.replace("block_gap = 4\n", "")));
        let err = relative(&blocked, &dense);
        assert!(err < 1e-12, "d = {d}: {err:e}");
    }
}

/// Blocks that cannot work are refused with the key, the value and the fix.
#[test]
fn blocks_the_scene_cannot_take_are_refused() {
    for (model, scheme, said) in [
        ("stokesian", "overdamped", "far-field mobility"),
        ("rpy", "exponential", "exponential"),
        ("free-draining", "overdamped", "far-field mobility"),
    ] {
        let head = format!(
            "temperature = 300\n[integrator]\nscheme = \"{scheme}\"\ndt = 1e-3\nsteps = 10\n[hydrodynamics]\nmodel = \"{model}\"\nblock_gap = 4"
        );
        let e = Scene::parse(&four_groups(&head, 2.5), "blocks.toml", &[]).expect_err("refused").to_string();
        assert!(e.contains("block_gap") && e.contains(said), "{model}/{scheme}: {e}");
    }
    // a gap below the lubrication cutoff would split near-field pairs between groups
    let head = "temperature = 0\n[integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 10\n[hydrodynamics]\n\
                model = \"rpy+lubrication\"\nlubrication_cutoff = 6\nblock_gap = 5";
    let e = Scene::parse(&four_groups(head, 2.5), "blocks.toml", &[]).expect_err("refused").to_string();
    assert!(e.contains("block_gap") && e.contains("lubrication_cutoff (6)"), "{e}");
}

/// The planner splits four compact groups 100 radii apart (reference `rpy`, inertial) into four blocks, and
/// the planned run ends where the reference's does within the plan's estimated error.
#[test]
fn the_planner_splits_far_apart_groups_within_its_estimate() {
    let head = "temperature = 0\n[integrator]\nscheme = \"auto\"\ndt = 2e-5\nsteps = 40\n[hydrodynamics]\nmodel = \"auto\"\n[plan]\nreference = \"rpy\"";
    let text = four_groups(head, 2.5);
    let auto = parse(&text);
    let plan = auto.plan.clone().expect("a plan");
    assert_eq!(plan.blocks, 4, "{:?}", plan.decisions);
    let reference = Scene::parse(
        &text,
        "blocks.toml",
        &["hydrodynamics.model=\"rpy\"".into(), "integrator.scheme=\"drag-implicit\"".into()],
    )
    .expect("scene");
    let run = |scene: &Scene| {
        let mut sim = scene.simulation();
        for _ in 0..40 {
            sim.step().expect("step");
        }
        sim.system.state.positions.clone()
    };
    let start = reference.system().state.positions;
    let (planned, full) = (run(&auto), run(&reference));
    let travel = start.iter().zip(&full).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
    let real = planned.iter().zip(&full).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max) / travel;
    eprintln!("planned {} blocks: real {real:e}, estimated {:e}", plan.blocks, plan.error());
    assert!(real <= plan.error(), "real {real:e} against {:e}", plan.error());
}

/// Brownian blocks: each group's displacements have the covariance `2 kT dt M` of its own spheres (the
/// self term and the pair term inside a group are the dense model's), and different groups' are uncorrelated
/// (what the planner counts as the incoherent sum between groups). Two pairs of spheres 3 radii apart, the
/// pairs 100 radii apart, overdamped, 4000 one-step samples from the same start.
#[test]
fn brownian_blocks_have_their_groups_covariance() {
    let (a, kt_temp, dt, mu) = (1e-6, 300.0, 1e-3, 1e-3);
    let x = [[0.0, 0.0, 0.0], [3e-6, 0.0, 0.0], [1e-4, 0.0, 0.0], [1.03e-4, 0.0, 0.0]];
    let mut text = format!(
        "[fluid]\nviscosity = {mu:e}\ndensity = 1000\ntemperature = {kt_temp}\n[hydrodynamics]\nmodel = \"rpy\"\nblock_gap = 4\n\
         [integrator]\nscheme = \"overdamped\"\ndt = {dt:e}\nsteps = 1\nseed = 11\n"
    );
    for p in x {
        text.push_str(&format!(
            "[[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {a:e}\ndensity = 1000\n",
            p[0], p[1], p[2]
        ));
    }
    let mut sim = parse(&text).simulation();
    let start = sim.system.state.clone();
    let n = 4000;
    let (mut s00, mut s01, mut s02) = (0.0, 0.0, 0.0);
    for _ in 0..n {
        sim.system.state.clone_from(&start);
        sim.invalidate_hydrodynamics();
        sim.step().expect("step");
        let d = |i: usize| sim.system.state.positions[i].x - start.positions[i].x;
        s00 += d(0) * d(0);
        s01 += d(0) * d(1);
        s02 += d(0) * d(2);
    }
    assert_eq!(sim.hydro.blocks().map(|b| b.sizes()), Some(vec![2, 2]));
    let (m, v) = (n as f64, 2.0 * 1.380649e-23 * kt_temp * dt);
    let m00 = 1.0 / (6.0 * std::f64::consts::PI * mu * a);
    let m01 = dhd::hydro::rpy::pair_blocks(a, a, &Vector3::new(-3e-6, 0.0, 0.0), mu).tt[(0, 0)];
    let (var, cov, cross) = (s00 / m, s01 / m, s02 / m);
    let (e00, e01) = (v * m00, v * m01);
    // standard errors of a variance and of a covariance of normal variables
    let se00 = e00 * (2.0 / m).sqrt();
    let se01 = ((e00 * e00 + e01 * e01) / m).sqrt();
    eprintln!("var {var:e} ({e00:e}), cov {cov:e} ({e01:e}), cross-group {cross:e}");
    assert!((var - e00).abs() < 4.0 * se00, "self: {var:e} against {e00:e} +- {se00:e}");
    assert!((cov - e01).abs() < 4.0 * se01, "in a group: {cov:e} against {e01:e} +- {se01:e}");
    assert!(e01 > 8.0 * se01, "the pair correlation is resolved");
    assert!(cross.abs() < 4.0 * e00 / m.sqrt(), "across groups: {cross:e}");
}
