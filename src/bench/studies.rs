//! The studies of `dhd bench` beyond the kernels and whole steps: the near field in a random suspension,
//! the multiblob step against `rpy+lubrication`, and reusing the hydrodynamics across steps.

use super::{best, lattice_system, time_cholesky};
use crate::forces;
use crate::hydro::Model;
use crate::integrate::{DragImplicit, Scheme};
use crate::scene::Scene;
use crate::simulation::Simulation;
use faer::Mat;
use nalgebra::Vector3;
use std::time::Instant;

/// A random non-overlapping suspension of `n` spheres (radius 1 um) at volume fraction `phi`.
pub fn suspension(n: usize, phi: f64, model: &str) -> crate::scene::Scene {
    let a: f64 = 1e-6;
    let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) / phi).cbrt();
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[hydrodynamics]\nmodel = \"{model}\"\n[integrator]\ndt = 1e-6\nsteps = 1\n\
         [[random]]\ncount = {n}\nbox_min = [0.0, 0.0, 0.0]\nbox_max = [{side:e}, {side:e}, {side:e}]\nradius = {a:e}\ndensity = 1050.0\nseed = 4\n"
    );
    crate::scene::Scene::parse(&text, "bench", &[]).expect("bench suspension")
}

/// Cost of the near-field pair corrections against the whole Brownian `rpy+lubrication` step.
#[derive(Clone, Debug)]
pub struct LubricationRow {
    pub n: usize,
    pub pairs: usize,
    pub corrections: f64,
    pub step: f64,
}

pub fn measure_lubrication(n: usize, phi: f64) -> LubricationRow {
    let scene = suspension(n, phi, "rpy+lubrication");
    let mut sim = scene.simulation();
    sim.step().expect("lubrication benchmark step");
    let lub =
        crate::hydro::lubrication::Lubrication::new(scene.lubrication(), crate::hydro::lubrication::Baseline::RpyPair);
    let x = &sim.system.state.positions;
    let radii = sim.system.radii();
    let reach = crate::hydro::PairCorrection::cutoff(&lub, radii[0], radii[0]);
    let mut cells = crate::geometry::CellList::new();
    let pairs = cells.pairs_within(x, reach, |_, _| reach).len();
    let corrections: Vec<Box<dyn crate::hydro::PairCorrection>> = vec![Box::new(lub)];
    let mut r = Mat::<f64>::zeros(6 * n, 6 * n);
    crate::hydro::add_corrections(&corrections, &mut cells, &mut r, &sim.system, 1.0); // warm the table cache
    let reps = if n <= 100 { 10 } else { 2 };
    let corr = best(reps, || crate::hydro::add_corrections(&corrections, &mut cells, &mut r, &sim.system, 1.0));
    let step = best(reps.min(2), || sim.step().expect("step"));
    LubricationRow { n, pairs, corrections: corr, step }
}

pub fn lubrication_table(rows: &[LubricationRow], phi: f64) -> String {
    let mut s = format!(
        "Near-field pair corrections (`rpy+lubrication`, random suspension at volume fraction {phi}, cutoff gap 4 \
         mean radii, cell list) against one whole Brownian drag-implicit step.\n\n\
         | N | corrected pairs | corrections (s) | whole step (s) | share of step |\n|---|---|---|---|---|\n"
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {:.3e} | {:.3e} | {:.1} % |\n",
            r.n,
            r.pairs,
            r.corrections,
            r.step,
            100.0 * r.corrections / r.step
        ));
    }
    s
}

/// One Brownian drag-implicit step of `multiblob` against `rpy+lubrication` on the same lattice.
#[derive(Clone, Debug)]
pub struct MultiblobRow {
    pub n: usize,
    pub blobs: usize,
    pub multiblob: f64,
    pub lubrication: f64,
    /// GFLOP/s of the step counted as its blob Cholesky factorisations alone, `(3 N n_b)^3 / 3` each, two
    /// per step (the midpoint's update).
    pub gflops: f64,
}

/// Times the step of both models at `n` spheres (`shell` blobs per sphere).
pub fn measure_multiblob(n: usize, shell: crate::hydro::multiblob::Shell) -> MultiblobRow {
    let time = |model: Model| {
        let sys = lattice_system(n, 298.15);
        let forces = forces::for_system(&sys);
        let mut sim = Simulation::new(sys, model, Default::default(), forces, Scheme::DragImplicit.build(), 1e-6, 1);
        sim.step().expect("benchmark step");
        best(2, || sim.step().expect("benchmark step"))
    };
    let multiblob = time(Model::Multiblob(shell));
    let lubrication = time(Model::RpyLubrication);
    let b = (3 * n * shell.blobs()) as f64;
    MultiblobRow { n, blobs: shell.blobs(), multiblob, lubrication, gflops: 2.0 * b.powi(3) / 3.0 / multiblob / 1e9 }
}

pub fn multiblob_table(rows: &[MultiblobRow], peak: f64) -> String {
    let mut s = format!(
        "Multiblob against rpy+lubrication: one Brownian drag-implicit step (with the midpoint: two hydrodynamic \
         updates) on the lattice of spacing 3 radii. GFLOP/s counts only the two blob Cholesky factorisations, \
         against the matmul peak {peak:.1} GFLOP/s.\n\n\
         | N | blobs per sphere | blob matrix | multiblob step (s) | rpy+lubrication step (s) | ratio | GFLOP/s (% of peak) |\n\
         |---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {:.3e} | {:.3e} | {:.0} | {:.1} ({:.0} %) |\n",
            r.n,
            r.blobs,
            3 * r.n * r.blobs,
            r.multiblob,
            r.lubrication,
            r.multiblob / r.lubrication,
            r.gflops,
            100.0 * r.gflops / peak
        ));
    }
    s
}

/// Reusing the hydrodynamics across steps (`hydrodynamics.reuse_distance`): cost and error.
#[derive(Clone, Debug)]
pub struct ReuseRow {
    pub distance: f64,
    pub seconds: f64,
    pub updates: u64,
    pub steps: u64,
    /// Largest position difference from the run that updates every step, in radii.
    pub error: f64,
    /// Distance the cluster settled, in radii.
    pub travel: f64,
}

/// A non-Brownian `rpy` lattice cluster of `n` spheres settling for `steps` drag-implicit steps of
/// 2e-4 a / U_Stokes (the cluster settles about 0.004 a per step), once per reuse distance (the first
/// distance should be 0: the reference), after one untimed warm-up run.
pub fn reuse_study(n: usize, steps: u64, distances: &[f64]) -> Vec<ReuseRow> {
    let mut reference: Option<Vec<Vector3<f64>>> = None;
    let mut out = Vec::new();
    let warm = std::iter::once(&distances[0]);
    for (k, &d) in warm.chain(distances.iter()).enumerate() {
        let sys = lattice_system(n, 0.0);
        let a = sys.particles[0].radius;
        let us = 2.0 * (1050.0 - 1000.0) * 9.81 * a * a / (9.0 * 1e-3);
        let start = sys.state.positions.clone();
        let forces = forces::for_system(&sys);
        let mut sim = Simulation::new(
            sys,
            Model::Rpy,
            Default::default(),
            forces,
            Box::new(DragImplicit::default()),
            2e-4 * a / us,
            1,
        );
        sim.reuse = d;
        let t = Instant::now();
        for _ in 0..steps {
            sim.step().expect("reuse study step");
        }
        let seconds = t.elapsed().as_secs_f64();
        if k == 0 {
            continue; // warm-up
        }
        let x = sim.system.state.positions.clone();
        let travel = (0..n).map(|i| (x[i] - start[i]).norm()).fold(0.0, f64::max) / a;
        let error = match &reference {
            None => {
                reference = Some(x);
                0.0
            }
            Some(r) => (0..n).map(|i| (x[i] - r[i]).norm()).fold(0.0, f64::max) / a,
        };
        out.push(ReuseRow { distance: d, seconds, updates: sim.updates, steps, error, travel });
    }
    out
}

pub fn reuse_table(rows: &[ReuseRow], n: usize) -> String {
    let mut s = format!(
        "Reusing the hydrodynamics across steps (`hydrodynamics.reuse_distance`): {n} non-Brownian spheres settling \
         (rpy, drag-implicit, dt = 2e-4 a / U_Stokes). Error: largest position difference from the run that updates \
         every step, in radii.\n\n| reuse_distance (radii) | updates / steps | wall time (s) | speed-up | error (radii) | cluster travel (radii) |\n|---|---|---|---|---|---|\n"
    );
    let base = rows.first().map_or(1.0, |r| r.seconds);
    for r in rows {
        s.push_str(&format!(
            "| {} | {} / {} | {:.3} | {:.2} | {:.2e} | {:.2} |\n",
            r.distance,
            r.updates,
            r.steps,
            r.seconds,
            base / r.seconds,
            r.error,
            r.travel
        ));
    }
    s
}

/// The `stokesian` update against `rpy+lubrication`'s (both non-Brownian, one hydrodynamic update).
#[derive(Clone, Debug)]
pub struct StokesianRow {
    pub n: usize,
    /// Filling the stresslet blocks `B^T` and `D`, s.
    pub assembly: f64,
    /// The far-field friction `(A - B D^-1 B^T)^-1`, s (assembly included).
    pub far: f64,
    /// The whole update (far field and near field), s.
    pub update: f64,
    /// `rpy+lubrication`'s whole update, s.
    pub lubrication: f64,
    /// GFLOP/s of the far field's dense kernels, counted as `Chol(5N) + trsm + syrk + Chol(6N) + inverse(6N)`
    /// `= (125/3 + 150 + 180 + 72 + 144) N^3` flops, over `far - assembly`.
    pub gflops: f64,
}

/// Times the pieces of the `stokesian` update for `n` spheres of a random suspension at volume fraction 0.2.
pub fn measure_stokesian(n: usize) -> StokesianRow {
    use crate::hydro::stokesian::{assemble_strain, Stokesian};
    use crate::hydro::{FarResistance, Hydrodynamics};
    let reps = if n <= 100 { 5 } else { 2 };
    let update = |model: &str| {
        let scene = suspension(n, 0.2, model);
        let sim = scene.simulation();
        let mut h = Hydrodynamics::new(scene.model(), &sim.system, false, scene.lubrication());
        h.update(&sim.system).expect("benchmark update");
        (best(reps, || h.update(&sim.system).expect("benchmark update")), sim)
    };
    let (update_sd, sim) = update("stokesian");
    let (lubrication, _) = update("rpy+lubrication");
    let (x, radii, mu) = (&sim.system.state.positions, sim.system.radii(), sim.system.fluid.viscosity);
    let (mut bt, mut d) = (Mat::<f64>::zeros(5 * n, 6 * n), Mat::<f64>::zeros(5 * n, 5 * n));
    let assembly = best(reps, || assemble_strain(bt.as_mut(), d.as_mut(), x, &radii, mu));
    let (far_field, mut r) = (Stokesian::default(), Mat::<f64>::zeros(6 * n, 6 * n));
    far_field.resistance_lower(r.as_mut(), x, &radii, mu).expect("spd");
    let far = best(reps, || far_field.resistance_lower(r.as_mut(), x, &radii, mu).expect("spd"));
    let flops = (125.0 / 3.0 + 150.0 + 180.0 + 72.0 + 144.0) * (n as f64).powi(3);
    StokesianRow { n, assembly, far, update: update_sd, lubrication, gflops: flops / (far - assembly) / 1e9 }
}

pub fn stokesian_table(rows: &[StokesianRow], peak: f64) -> String {
    let mut s = format!(
        "The `stokesian` update (stresslet-level far field by its Schur complement, and the near field) against \
         `rpy+lubrication`'s, one non-Brownian update of a random suspension at volume fraction 0.2. GFLOP/s of the \
         far field's dense kernels (Cholesky of the 5N strain block, triangular solve, `Y^T Y`, Cholesky and inverse \
         of the 6N Schur complement) against the matmul peak {peak:.1} GFLOP/s.\n\n\
         | N | stresslet assembly (s) | far field (s) | stokesian update (s) | rpy+lubrication update (s) | ratio | \
         dense GFLOP/s (% of peak) | extra memory (MB) |\n|---|---|---|---|---|---|---|---|\n"
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.2} | {:.1} ({:.0} %) | {:.0} |\n",
            r.n,
            r.assembly,
            r.far,
            r.update,
            r.lubrication,
            r.update / r.lubrication,
            r.gflops,
            100.0 * r.gflops / peak,
            crate::hydro::stokesian::Stokesian::bytes(r.n) as f64 / 1e6
        ));
    }
    s
}

/// A rigid aggregate against the same spheres free (`dhd bench`, issue #14).
#[derive(Clone, Debug)]
pub struct AggregateRow {
    pub n: usize,
    /// One non-Brownian drag-implicit step of the free primaries, and of the rigid body (s).
    pub free: f64,
    pub rigid: f64,
    /// The rigid step's hydrodynamic update (far field, corrections and `K^T R K`), the projection
    /// `K^T R K` alone, and the 6x6 body solve `(M_m + dt R_b)^-1` (s).
    pub update: f64,
    pub projection: f64,
    pub solve: f64,
    /// One dense Cholesky factorisation of the 6N sphere resistance, for scale (s).
    pub cholesky: f64,
}

/// Times a settling fractal aggregate of `n` primaries (cluster-cluster, D_f 1.8) with `rpy+lubrication`,
/// free and as one rigid body.
pub fn measure_aggregate(n: usize) -> AggregateRow {
    use crate::hydro::Hydrodynamics;
    let text = |joint: &str| {
        format!(
            "[fluid]\nviscosity = 1e-3\ndensity = 1000.0\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n\
             [hydrodynamics]\nmodel = \"rpy+lubrication\"\n[integrator]\ndt = 1e-4\nsteps = 10\n\
             [[aggregate]]\ncount = {n}\nradius = 1e-6\ndensity = 2500.0\n{joint}"
        )
    };
    let reps = if n <= 100 { 5 } else { 2 };
    let step = |joint: &str| {
        let mut sim = Scene::parse(&text(joint), "bench/aggregate", &[]).expect("aggregate scene").simulation();
        sim.step().expect("benchmark step");
        (best(reps, || sim.step().expect("benchmark step")), sim)
    };
    let (free, _) = step("");
    let (rigid, sim) = step("joint = \"rigid\"\n");
    let scene = Scene::parse(&text("joint = \"rigid\"\n"), "bench/aggregate", &[]).expect("aggregate scene");
    let mut h = Hydrodynamics::new(scene.model(), &sim.system, false, scene.lubrication());
    h.update(&sim.system).expect("benchmark update");
    let update = best(reps, || h.update(&sim.system).expect("benchmark update"));
    // the sphere resistance of the configuration, for the projection and a Cholesky of its size
    let mut free_sys = sim.system.clone();
    free_sys.kinematics = std::sync::Arc::new(crate::kinematics::Kinematics::free(n));
    let mut hf = Hydrodynamics::new(scene.model(), &free_sys, false, scene.lubrication());
    hf.update(&free_sys).expect("benchmark update");
    let r = hf.dense_resistance().expect("dense").to_owned();
    let mut out = Mat::<f64>::zeros(6, 6);
    let projection = best(reps, || sim.system.kinematics.project_lower(r.as_ref(), out.as_mut()));
    let mass = crate::mass::Mass::of(&sim.system);
    let mut rhs = vec![1.0; 6];
    let solve = best(reps, || {
        rhs.fill(1.0);
        h.solve_shifted(&mass, 1e-4, &mut rhs).expect("body solve");
    });
    let (mut m, mut buf) = (Mat::<f64>::zeros(6 * n, 6 * n), crate::dense::scratch(6 * n));
    let cholesky = time_cholesky(&mut m, &r, &mut buf, reps);
    AggregateRow { n, free, rigid, update, projection, solve, cholesky }
}

pub fn aggregate_table(rows: &[AggregateRow]) -> String {
    let mut s = String::from(
        "A rigid fractal aggregate (cluster-cluster, D_f 1.8, `rpy+lubrication`) against the same primaries free: \
         one non-Brownian drag-implicit step each, and the rigid step's parts. The projection `K^T R K` is \
         against one dense Cholesky factorisation of the 6N sphere resistance.\n\n\
         | N | free step (s) | rigid step (s) | rigid update (s) | projection K^T R K (s) | body solve (s) | \
         6N Cholesky (s) | projection / Cholesky |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.1e} | {:.3e} | {:.2} |\n",
            r.n,
            r.free,
            r.rigid,
            r.update,
            r.projection,
            r.solve,
            r.cholesky,
            r.projection / r.cholesky
        ));
    }
    s
}
