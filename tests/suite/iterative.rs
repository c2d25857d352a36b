//! The matrix-free far field (`hydrodynamics.solver = "iterative"`, docs/methods.md, "Large N") against the
//! dense one: deterministic steps to the solver's tolerance at N = 300, the Brownian square root to its
//! tolerance, equipartition with the inertial scheme, and what it refuses.

use dhd::scene::Scene;

/// `n` spheres of radius 1 um (density 1050) placed at random at volume fraction 0.05, in water; settling
/// under gravity without noise, free of gravity with.
fn scene(n: usize, scheme: &str, dt: f64, temperature: f64, solver: &str) -> Scene {
    let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * 1e-18 / 0.05).cbrt();
    // settling without noise; Brownian spheres without gravity (they would settle out of equilibrium)
    let g = if temperature > 0.0 { 0.0 } else { -9.81 };
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = {temperature}\n\
         [gravity]\nacceleration = [0, 0, {g}]\n\
         [hydrodynamics]\nmodel = \"rpy\"\nsolver = \"{solver}\"\n\
         [integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = 10\nseed = 3\n\
         [[random]]\ncount = {n}\nradius = 1e-6\ndensity = 1050\nbox_min = [0, 0, 0]\nbox_max = [{side:e}, {side:e}, {side:e}]\n"
    );
    Scene::parse(&text, "iterative.toml", &[]).expect("scene")
}

fn relative(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    (d / b.iter().map(|y| y * y).sum::<f64>()).sqrt()
}

/// Steps of `scene`: the velocities after `steps` (6N).
fn velocities(scene: &Scene, steps: usize) -> Vec<f64> {
    let mut sim = scene.simulation();
    for _ in 0..steps {
        sim.step().expect("a step");
    }
    sim.system.state.velocity.clone()
}

/// Without noise, 300 settling spheres: the overdamped step is one mobility product (the same velocities
/// as the dense Cholesky to round-off), the drag-implicit steps solve `(M_m + dt R) u = b` by CG to a
/// relative residual of 1e-6, which the velocities keep to 1e-6 as well (dt/tau = 10: the system is
/// dominated by `dt R`, whose condition number the preconditioned CG sees).
#[test]
fn deterministic_steps_agree_with_the_dense_solver() {
    let (dense, iterative) =
        (scene(300, "overdamped", 1e-4, 0.0, "dense"), scene(300, "overdamped", 1e-4, 0.0, "iterative"));
    let e = relative(&velocities(&iterative, 2), &velocities(&dense, 2));
    eprintln!("overdamped: iterative against dense {e:e}");
    assert!(e < 1e-11, "overdamped: {e:e}");
    let tau = 2.0 * 1050.0 * 1e-12 / (9.0 * 1e-3);
    let (dense, iterative) = (
        scene(300, "drag-implicit", 10.0 * tau, 0.0, "dense"),
        scene(300, "drag-implicit", 10.0 * tau, 0.0, "iterative"),
    );
    let e = relative(&velocities(&iterative, 3), &velocities(&dense, 3));
    eprintln!("drag-implicit: iterative against dense {e:e}");
    assert!(e < 1e-6, "drag-implicit: {e:e}");
}

/// The Brownian displacement `B xi` (`B B^T = M`) and force `C xi` (`C C^T = R`) of 120 spheres: the
/// Lanczos results against the dense symmetric ones, `D^-1 (D M D)^1/2 xi` and `D (D M D)^-1/2 xi`, to a
/// few times the tolerance (the stopping rule measures the last change, which bounds the error of a
/// geometrically converging iteration by the change over one minus its rate), at 1e-3 and 1e-6.
#[test]
fn brownian_square_roots_agree_with_the_dense_ones_to_the_tolerance() {
    use nalgebra::{DMatrix, DVector};
    let s = scene(120, "overdamped", 1e-4, 300.0, "dense");
    let system = s.system();
    let n = 6 * system.len();
    let mut m = faer::Mat::<f64>::zeros(n, n);
    let radii: Vec<f64> = system.particles.iter().map(|p| p.radius).collect();
    dhd::hydro::mobility::assemble_rpy_lower(m.as_mut(), &system.state.positions, &radii, 1e-3);
    let d = DVector::from_fn(n, |k, _| 1.0 / m[(k, k)].sqrt());
    let dmd = DMatrix::from_fn(n, n, |i, j| d[i] * m[(i.max(j), i.min(j))] * d[j]);
    let eig = dmd.symmetric_eigen();
    let xi: Vec<f64> = (0..n).map(|k| ((k * 7919) % 101) as f64 / 50.0 - 1.0).collect();
    let f = |g: fn(f64) -> f64| {
        let gd = DMatrix::from_diagonal(&eig.eigenvalues.map(g));
        &eig.eigenvectors * gd * eig.eigenvectors.transpose() * DVector::from_column_slice(&xi)
    };
    let sqrt: Vec<f64> = f(f64::sqrt).component_div(&d).iter().copied().collect();
    let inverse: Vec<f64> = f(|l| 1.0 / l.sqrt()).component_mul(&d).iter().copied().collect();
    for tolerance in [1e-3, 1e-6] {
        let mut h = dhd::hydro::Hydrodynamics::matrix_free(&system, true, (1e-6, tolerance), None);
        h.update(&system).expect("update");
        let mut y = xi.clone();
        h.noise_displacement(&mut y);
        let e = relative(&y, &sqrt);
        eprintln!("M^1/2 xi at tolerance {tolerance:e}: {e:e}");
        assert!(e < 5.0 * tolerance, "M^1/2 at tolerance {tolerance:e}: {e:e}");
        h.noise_mul(&xi, &mut y);
        let e = relative(&y, &inverse);
        eprintln!("M^-1/2 xi at tolerance {tolerance:e}: {e:e}");
        assert!(e < 5.0 * tolerance, "M^-1/2 at tolerance {tolerance:e}: {e:e}");
    }
}

/// Equipartition with the inertial drag-implicit scheme, whose noise is the Lanczos `C xi`: 64 Brownian
/// spheres at dt/tau = 0.02 (the scheme's own cooling `1/(1 + dt/2tau)` is 1 %), the translational kinetic
/// temperature over 20000 steps within four standard errors (ten block means) of `T / (1 + dt/2 tau)`.
#[test]
fn the_iterative_solver_keeps_equipartition() {
    let tau = 2.0 * 1050.0 * 1e-12 / (9.0 * 1e-3);
    let dt = 0.02 * tau;
    let s = scene(64, "drag-implicit", dt, 300.0, "iterative");
    let mut sim = s.simulation();
    let mut blocks = vec![0.0; 10];
    let (steps, every) = (20_000, 10);
    for k in 0..steps {
        sim.step().expect("a step");
        if k % every == 0 {
            blocks[k * 10 / steps] += dhd::io::observables::observe(&sim.system)[3] / (steps / every / 10) as f64;
        }
    }
    let (mean, se) = dhd::problems::stats::mean_se(&blocks);
    let expected = 300.0 / (1.0 + dt / (2.0 * tau));
    eprintln!("T = {mean} +- {se} K against {expected} K");
    assert!((mean - expected).abs() < 4.0 * se, "T = {mean} +- {se} K against {expected} K");
    assert!(se < 0.02 * expected, "{se} K: too few samples to test");
}

/// What the iterative solver cannot run is refused in one line with the fix; `auto` stays dense there.
#[test]
fn the_iterative_solver_refuses_what_it_cannot_run() {
    let text = |model: &str, scheme: &str, solver: &str| {
        format!(
            "[fluid]\nviscosity = 1e-3\n[hydrodynamics]\nmodel = \"{model}\"\nsolver = \"{solver}\"\n\
             [integrator]\nscheme = \"{scheme}\"\ndt = 1e-4\nsteps = 1\n\
             [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 1050\n[[particles]]\nposition = [3e-6, 0, 0]\nradius = 1e-6\ndensity = 1050\n"
        )
    };
    let refused = |t: String| Scene::parse(&t, "s.toml", &[]).err().map(|e| e.to_string()).unwrap_or_default();
    let e = refused(text("lubrication", "overdamped", "iterative"));
    assert!(
        e.contains("hydrodynamics.solver") && e.contains("applies to models \"rpy\" and \"rpy+lubrication\""),
        "{e}"
    );
    let e = refused(text("rpy+lubrication", "explicit", "iterative"));
    assert!(e.contains("\"overdamped\" and \"drag-implicit\"") && e.contains("integrator.scheme"), "{e}");
    assert!(Scene::parse(&text("rpy+lubrication", "overdamped", "iterative"), "s.toml", &[]).is_ok());
    let e = refused(text("rpy", "exponential", "iterative"));
    assert!(e.contains("forms no modes for the exponential scheme"), "{e}");
    let e = refused(text("rpy", "overdamped", "multigrid"));
    assert!(e.contains("hydrodynamics.solver") && e.contains("unknown solver"), "{e}");
    let auto = Scene::parse(&text("rpy+lubrication", "overdamped", "auto"), "s.toml", &[]).expect("auto");
    assert_eq!(auto.hydrodynamics.solver, dhd::scene::solver::Solver::Dense);
}

/// `dhd bench --solvers` on two small sizes: a row per size and solver, iterations counted for the
/// iterative one only; the crossover interpolated on log axes (synthetic times of `N^3` and `N^2`, equal
/// at N = 100: dense 1e-6 N^3 against iterative 1e-4 N^2).
#[test]
fn the_solver_bench_measures_both_and_finds_the_crossover() {
    use dhd::bench::{crossover, measure_solvers, Crossover, SolverRow, Suspension};
    let rows = measure_solvers(&[20, 40], 40, Suspension::dilute("overdamped"), 1);
    assert_eq!(rows.len(), 4, "{rows:?}");
    for r in &rows {
        assert!(r.seconds_per_step > 0.0 && r.bytes > 0 && r.peak_bytes >= r.bytes, "{r:?}");
        assert_eq!(r.products_per_step > 0.0, r.solver == "iterative", "{r:?}");
    }
    let row = |n: usize, solver: &'static str, t: f64| SolverRow {
        n,
        solver,
        case: Suspension::dilute("overdamped"),
        seconds_per_step: t,
        bytes: 1,
        peak_bytes: 0,
        products_per_step: 0.0,
        most_iterations: 0,
        pairs: 0,
    };
    let synthetic: Vec<SolverRow> = [30usize, 300]
        .iter()
        .flat_map(|&n| [row(n, "dense", 1e-6 * (n as f64).powi(3)), row(n, "iterative", 1e-4 * (n as f64).powi(2))])
        .collect();
    match crossover(&synthetic) {
        Crossover::At(n) => assert!((n - 100.0).abs() < 1e-9, "{n}"),
        other => panic!("{other:?}"),
    }
    assert_eq!(crossover(&synthetic[2..]), Crossover::Unknown);
}
