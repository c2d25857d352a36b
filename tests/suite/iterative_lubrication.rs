//! `rpy+lubrication` with the matrix-free solver (docs/methods.md, "Large N"): the sparse near field and
//! the far field in one saddle-point solve, against the dense `R = M_inf^-1 + sum (R2B_exact - R2B_inf)`:
//! deterministic steps to the solver's tolerance, and the Brownian operators' covariances column by column.

use dhd::scene::Scene;

/// `n` spheres of radii 1 and 1.5 um at random at volume fraction `phi`, in water.
fn scene(n: usize, phi: f64, scheme: &str, dt: f64, temperature: f64, solver: &str) -> Scene {
    let volume = n as f64 / 2.0 * 4.0 / 3.0 * std::f64::consts::PI * (1.0 + 1.5f64.powi(3)) * 1e-18;
    let side = (volume / phi).cbrt();
    let g = if temperature > 0.0 { 0.0 } else { -9.81 };
    let half = n / 2;
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = {temperature}\n\
         [gravity]\nacceleration = [0, 0, {g}]\n\
         [hydrodynamics]\nmodel = \"rpy+lubrication\"\nsolver = \"{solver}\"\ntolerance = 1e-10\nnoise_tolerance = 1e-8\n\
         [integrator]\nscheme = \"{scheme}\"\ndt = {dt:e}\nsteps = 10\nseed = 5\n\
         [[random]]\ncount = {half}\nradius = 1e-6\ndensity = 1050\nbox_min = [0, 0, 0]\nbox_max = [{side:e}, {side:e}, {side:e}]\n\
         [[random]]\ncount = {half}\nradius = 1.5e-6\ndensity = 2000\nbox_min = [0, 0, 0]\nbox_max = [{side:e}, {side:e}, {side:e}]\n"
    );
    Scene::parse(&text, "lubrication.toml", &[]).expect("scene")
}

fn relative(a: &[f64], b: &[f64]) -> f64 {
    let d: f64 = a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum();
    (d / b.iter().map(|y| y * y).sum::<f64>()).sqrt()
}

fn velocities(scene: &Scene, steps: usize) -> (Vec<f64>, String) {
    let mut sim = scene.simulation();
    for _ in 0..steps {
        sim.step().expect("a step");
    }
    let counts = sim.hydro.matrix_free_state().map(|m| format!("{:?}", m.take_iterations())).unwrap_or_default();
    (sim.system.state.velocity.clone(), counts)
}

/// 120 settling spheres of two sizes at volume fraction 0.2 (many pairs within the cutoff, some a few
/// percent of a radius apart): the overdamped and drag-implicit velocities of the saddle-point solve at
/// tolerance 1e-10 against the dense Cholesky, to 1e-8 (the residual's norm is the preconditioner's, whose
/// scale differs from the velocities' by the spread of the drag coefficients).
#[test]
fn deterministic_steps_agree_with_the_dense_solver() {
    for (scheme, dt) in [("overdamped", 1e-4), ("drag-implicit", 3e-6)] {
        let (d, _) = velocities(&scene(120, 0.2, scheme, dt, 0.0, "dense"), 2);
        let (i, counts) = velocities(&scene(120, 0.2, scheme, dt, 0.0, "iterative"), 2);
        let e = relative(&i, &d);
        eprintln!("{scheme}: iterative against dense {e:e} ({counts})");
        assert!(e < 1e-8, "{scheme}: {e:e}");
    }
}

/// The Brownian operators are linear in the normals: applied to every unit vector they give their
/// matrices, whose products with their transposes must be the dense `R^-1` (the displacement) and `R`
/// (the force), for 24 spheres at volume fraction 0.3, to a few times the Lanczos tolerance 1e-8.
#[test]
fn brownian_covariances_are_the_dense_ones() {
    use nalgebra::DMatrix;
    let dense = scene(24, 0.3, "overdamped", 1e-4, 300.0, "dense");
    let system = dense.system();
    let n = 6 * system.len();
    let mut hd = dense.simulation().hydro;
    hd.update(&system).expect("dense update");
    let mut r = DMatrix::zeros(n, n);
    let mut mob = DMatrix::zeros(n, n);
    for k in 0..n {
        let mut e = vec![0.0; n];
        e[k] = 1.0;
        let mut col = vec![0.0; n];
        hd.resistance_mul(&e, &mut col);
        r.set_column(k, &nalgebra::DVector::from_vec(col));
        hd.solve_resistance(&mut e);
        mob.set_column(k, &nalgebra::DVector::from_vec(e));
    }
    let mut hi = scene(24, 0.3, "overdamped", 1e-4, 300.0, "iterative").simulation().hydro;
    hi.update(&system).expect("iterative update");
    let len = hi.noise_len();
    assert!(len > n, "the near field has pairs ({len} normals for {n} degrees of freedom)");
    let (mut b, mut c) = (DMatrix::zeros(n, len), DMatrix::zeros(n, len));
    for k in 0..len {
        let mut xi = vec![0.0; len];
        xi[k] = 1.0;
        let mut force = vec![0.0; n];
        hi.noise_mul(&xi, &mut force);
        c.set_column(k, &nalgebra::DVector::from_vec(force));
        hi.noise_displacement(&mut xi);
        b.set_column(k, &nalgebra::DVector::from_row_slice(&xi[..n]));
    }
    let e_m = (&b * b.transpose() - &mob).norm() / mob.norm();
    let e_r = (&c * c.transpose() - &r).norm() / r.norm();
    eprintln!("covariance of the displacement against R^-1: {e_m:e}; of the force against R: {e_r:e}");
    assert!(e_m < 1e-6 && e_r < 1e-6, "{e_m:e} {e_r:e}");
}

/// The drift `kT div M` by random finite differences (two solves at `x +- delta W / 2`, `delta = 1e-4 a`,
/// divided by `delta`) with the iterative solver at tolerance 1e-6 against the dense one for the same 20
/// draws `W`: the solver's error cancels in the difference (the two solves are paired to the same iteration
/// count, `matrix_free`'s unit tests) instead of being divided by `delta`; measured worst 3.7e-5.
#[test]
fn the_drift_keeps_the_solver_tolerance() {
    use dhd::integrate::drift::RandomFiniteDifference;
    use dhd::integrate::Noise;
    let drift = |solver: &str| {
        let mut s = scene(24, 0.3, "overdamped", 1e-4, 300.0, solver);
        s.hydrodynamics.tolerance = 1e-6;
        let system = s.system();
        let sim = s.simulation();
        let mut rfd = RandomFiniteDifference::new(&system, &sim.hydro);
        let mut out = vec![0.0; 6 * system.len()];
        let mut all = Vec::new();
        let mut noise = Noise::new(11);
        for _ in 0..20 {
            rfd.drift(&system, &mut noise, &mut out).expect("drift");
            all.extend_from_slice(&out);
        }
        all
    };
    let (d, i) = (drift("dense"), drift("iterative"));
    let n = d.len() / 20;
    let worst = (0..20).map(|k| relative(&i[k * n..(k + 1) * n], &d[k * n..(k + 1) * n])).fold(0.0, f64::max);
    eprintln!("RFD drift, iterative (tolerance 1e-6) against dense: worst of 20 draws {worst:e}");
    assert!(worst < 1e-4, "{worst:e}");
}
