//! The `dhd` command line: `run`, `check`, `plan`, `study`, `sweep`, `merge`, `validate`, `bench`, `chart`.

use clap::{Parser, Subcommand};
use dhd::{bench, runner, scene::Scene, validation};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "dhd", version, about = "Dissipative hydrodynamics of spheres in a viscous fluid")]
struct Cli {
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    threads: Option<usize>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scene and write trajectory.xyz, observables.csv, scene.resolved.toml and run.json to --out.
    Run {
        scene: PathBuf,
        /// Output folder (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// Override a scene key: --set fluid.viscosity=2e-3 --set particles.0.radius=2e-6
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Continue from DIR/checkpoint.json, appending to the outputs (bit-identical to an uninterrupted run).
        #[arg(long)]
        resume: bool,
    },
    /// Check a scene without running it; prints what the run would do.
    Check {
        scene: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// The numbers that decide what a scene needs: relaxation times against the step, Stokes, Peclet and
    /// Reynolds numbers per particle size, volume fraction, smallest gap, the step against the stiffest
    /// collision (docs/planner.md).
    Plan {
        scene: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Run a study: many trajectories of a scene with a number at the end (docs/studies.md).
    Study {
        #[command(subcommand)]
        kind: StudyKind,
    },
    /// Run a scene at every point of the file's `[[sweep]]` axes (and over a seed ensemble): sweep.csv with
    /// each point's summary observables, runs.csv, a figure per column, each run's files in OUT/P/.
    Sweep {
        sweep: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Run only every N-th run from the K-th (K from 0) and write OUT/shard-K-of-N.json; `dhd merge`
        /// combines the shards into the result one process writes.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Combine the shards of a study (`dhd study ... --shard K/N`) into the result one process writes.
    Merge {
        /// Shard files, or the folders holding them (all their shard-*.json).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Run validation cases (all if none named) and write a Markdown report with plots.
    Validate {
        cases: Vec<String>,
        /// Report folder.
        #[arg(long, default_value = "validation-report")]
        out: PathBuf,
        /// Fewer samples (as in `cargo test`): wider error bars, same checks.
        #[arg(long)]
        quick: bool,
    },
    /// Speed against accuracy of every scheme over dt/tau = 1e-3 .. 1e3: CSV and PNG charts.
    Chart {
        #[arg(long, default_value = "chart-report")]
        out: PathBuf,
        /// Fewer samples of the Brownian pair (seconds instead of minutes; wider error bars).
        #[arg(long)]
        quick: bool,
    },
    /// Time the dense kernels and whole steps against N; GFLOP/s against the measured peak, faer against
    /// nalgebra, fitted exponents, reuse across steps. Writes bench.md and scaling.png.
    Bench {
        /// Particle numbers to time, e.g. `--sizes 100 1000` or `--sizes 100,1000` (default 10,30,100,300,1000;
        /// with --solvers 30,100,300,1000,2000,5000,10000; N = 2000 of the kernels takes about 3 minutes and 8 GB).
        #[arg(long, num_args = 1.., value_delimiter = ',')]
        sizes: Vec<usize>,
        /// Folder for bench.md and scaling.png (with --plans: plans.md).
        #[arg(long, default_value = "bench-report")]
        out: PathBuf,
        /// Instead of the kernels: every scene in `configs/` and `validation/` and the planner's showcase scenes run with
        /// `auto` and with its reference, observables compared and time per step measured (docs/planner.md).
        #[arg(long)]
        plans: bool,
        /// With --plans: at most this many steps of each scene.
        #[arg(long, default_value_t = 40)]
        steps: u64,
        /// Instead of the kernels: a Brownian `rpy` step with the dense and the iterative solver against N,
        /// the memory held, the Krylov iterations and the crossover (solvers.md, solvers.png).
        #[arg(long)]
        solvers: bool,
    },
}

#[derive(Subcommand)]
enum StudyKind {
    /// Differential-settling collision efficiency of two spheres: efficiency.json, limiting.csv,
    /// trajectories.png.
    Collision {
        study: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Run the study at each value of one key: one table (sweep.csv) and one figure (sweep.png), each
        /// point's outputs in OUT/K/, e.g. --sweep particles.1.radius=0.3e-6,0.5e-6,0.7e-6
        #[arg(long, value_name = "KEY=V1,V2,...")]
        sweep: Option<String>,
        /// Run only every N-th unit of work from the K-th (K from 0) and write OUT/shard-K-of-N.json;
        /// `dhd merge` combines the shards into the result one process writes.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Single-collector contact efficiency of a filter grain: efficiency.json, captures.csv,
    /// deposition.png.
    Filtration {
        study: PathBuf,
        #[arg(long)]
        out: PathBuf,
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Run the study at each value of one key: sweep.csv and sweep.png (eta_0 with the published
        /// correlations), each point's outputs in OUT/K/, e.g. --sweep particles.0.radius=0.1e-6,0.5e-6,2e-6
        #[arg(long, value_name = "KEY=V1,V2,...")]
        sweep: Option<String>,
        /// Run only every N-th colloid (or sweep unit) from the K-th (K from 0) and write
        /// OUT/shard-K-of-N.json; `dhd merge` combines the shards into the result one process writes.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
}

fn load(path: &Path, sets: &[String]) -> Result<Scene, String> {
    Scene::load(path, sets).map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(t) = cli.threads {
        if t == 0 || rayon::ThreadPoolBuilder::new().num_threads(t).build_global().is_err() {
            eprintln!("error: --threads {t}: give a positive number of threads");
            return ExitCode::from(2);
        }
    }
    let result = match cli.command {
        Command::Run { scene, out, sets, resume } => cmd_run(&scene, &out, &sets, resume),
        Command::Check { scene, sets } => cmd_check(&scene, &sets),
        Command::Plan { scene, sets } => cmd_plan(&scene, &sets),
        Command::Study { kind: StudyKind::Collision { study, out, sets, sweep, shard } } => {
            cmd_study::<dhd::study::collision::Prepared>(&study, &out, &sets, sweep.as_deref(), shard.as_deref())
        }
        Command::Study { kind: StudyKind::Filtration { study, out, sets, sweep, shard } } => {
            cmd_study::<dhd::study::filtration::Prepared>(&study, &out, &sets, sweep.as_deref(), shard.as_deref())
        }
        Command::Sweep { sweep, out, sets, shard } => {
            // the runs stop cleanly at Ctrl-C (their files flushed, checkpoints written)
            let _ = ctrlc::set_handler(|| runner::INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
            cmd_study::<dhd::study::sweep::Prepared>(&sweep, &out, &sets, None, shard.as_deref())
        }
        Command::Merge { shards, out } => dhd::study::merge(&shards, &out).map(|text| println!("{text}")),
        Command::Validate { cases, out, quick } => cmd_validate(&cases, &out, quick),
        Command::Bench { out, plans: true, steps, .. } => cmd_bench_plans(&out, steps),
        Command::Bench { sizes, out, solvers: true, .. } => cmd_bench_solvers(&sizes, &out),
        Command::Bench { sizes, out, .. } if sizes.is_empty() => cmd_bench(&[10, 30, 100, 300, 1000], &out),
        Command::Bench { sizes, out, .. } => cmd_bench(&sizes, &out),
        Command::Chart { out, quick } => cmd_chart(&out, quick),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn cmd_run(path: &Path, out: &Path, sets: &[String], resume: bool) -> Result<(), String> {
    let scene = load(path, sets)?;
    runner::check_memory(&scene)?;
    dhd::io::prepare_dir(out).map_err(|e| format!("cannot write output: {e}"))?;
    for w in scene.warnings() {
        eprintln!("warning: {w}");
    }
    for line in runner::plan(&scene) {
        eprintln!("dhd: {line}");
    }
    let progress = std::io::stderr().is_terminal();
    let _ = ctrlc::set_handler(|| runner::INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
    let s = runner::run(&scene, path, out, progress, resume).map_err(|e| e.to_string())?;
    eprintln!(
        "dhd: {} steps, {} frames in {:.2} s ({:.1} steps/s) -> {}",
        s.steps,
        s.frames,
        s.wall_seconds,
        s.steps as f64 / s.wall_seconds.max(1e-12),
        out.display()
    );
    Ok(())
}

/// The scene of a scene file, or of a study or sweep file (a scene with a `[study]` table or `[[sweep]]` axes).
fn scene_of(path: &Path, sets: &[String]) -> Result<Scene, String> {
    let study = std::fs::read_to_string(path)
        .is_ok_and(|t| t.lines().any(|l| l.trim() == "[study]" || l.trim() == "[[sweep]]"));
    match study {
        true => Ok(dhd::study::StudyFile::load(path, sets)?.scene),
        false => load(path, sets),
    }
}

fn cmd_check(path: &Path, sets: &[String]) -> Result<(), String> {
    let scene = scene_of(path, sets)?;
    runner::check_memory(&scene)?;
    for w in scene.warnings() {
        println!("warning: {w}");
    }
    for line in runner::plan(&scene) {
        println!("{line}");
    }
    println!("{}: ok", path.display());
    Ok(())
}

fn cmd_plan(path: &Path, sets: &[String]) -> Result<(), String> {
    let read = |sets: &[String]| scene_of(path, sets);
    let scene = read(sets)?;
    // `auto`: the numbers are the reference's (the plan may have dropped the noise); otherwise the plan is advice
    let (reference, plan) = match &scene.plan {
        Some(plan) => {
            let mut all = sets.to_vec();
            all.push(format!("hydrodynamics.model=\"{}\"", plan.reference));
            all.push(format!("integrator.scheme=\"{}\"", plan.reference_scheme));
            (read(&all)?, plan.clone())
        }
        None => (scene.clone(), dhd::planner::plan(&scene)),
    };
    let numbers = dhd::planner::numbers::numbers(&reference);
    for line in dhd::planner::numbers::table(&reference, &numbers).into_iter().chain(plan.table()) {
        println!("{line}");
    }
    Ok(())
}

fn cmd_study<W: dhd::study::work::Work>(
    path: &Path,
    out: &Path,
    sets: &[String],
    sweep: Option<&str>,
    shard: Option<&str>,
) -> Result<(), String> {
    use dhd::study::work::{self, Split};
    let job = work::Job::load(W::KIND, path, sets, sweep)?;
    let split = shard.map(Split::parse).transpose()?.unwrap_or(Split::All);
    let progress = std::io::stderr().is_terminal();
    let plan = || -> Result<(), String> {
        if sweep.is_none() {
            for line in runner::plan(&dhd::study::StudyFile::load(path, sets)?.scene) {
                eprintln!("dhd: {line}");
            }
        }
        Ok(())
    };
    #[cfg(feature = "mpi")]
    if let Some(ranks) = dhd::study::ranks::Ranks::init().filter(|r| r.size() > 1) {
        if split != Split::All {
            return Err(format!(
                "--shard {}: under mpirun the ranks are the shards; drop --shard",
                shard.unwrap_or("")
            ));
        }
        if ranks.rank() == 0 {
            plan()?;
        }
        if let Some(text) = work::run_ranks::<W>(&job, &ranks, out, progress)? {
            println!("{text} ({} ranks)", ranks.size());
        }
        return Ok(());
    }
    plan()?;
    println!("{}", work::run::<W>(&job, split, out, progress)?);
    Ok(())
}

fn cmd_validate(names: &[String], out: &Path, quick: bool) -> Result<(), String> {
    let effort = if quick { validation::Effort::Quick } else { validation::Effort::Full };
    let progress = std::io::stderr().is_terminal();
    let reports = validation::run_cases(names, effort, Some(out), progress)?;
    let table = validation::markdown(&reports);
    println!("{table}");
    dhd::io::write_text(&out.join("validation.md"), &table).map_err(|e| e.to_string())?;
    let failed: Vec<_> = reports.iter().filter(|r| !r.passed()).map(|r| r.name.clone()).collect();
    eprintln!("report: {}", out.join("validation.md").display());
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("validation failed: {}", failed.join(", ")))
    }
}

fn cmd_chart(out: &Path, quick: bool) -> Result<(), String> {
    dhd::io::prepare_dir(out).map_err(|e| e.to_string())?;
    let points = dhd::chart::run(true, quick);
    let mut files = dhd::chart::write(&points, out)?;
    for p in &points {
        println!(
            "{:14} dt/tau = {:7.0e}  {:38} error {:9.2e}  cost {:9.2e} s/s  {}",
            p.scheme, p.ratio, p.quantity, p.error, p.cost, p.status
        );
    }
    eprintln!("chart: hydrodynamic models ...");
    let models = dhd::chart::models::run();
    files.extend(dhd::chart::models::write(&models, out)?);
    for p in &models {
        println!(
            "{:30} {:16} settling {:10.4e} m/s  error {:9.2e}  cost {:9.2e} s/step",
            p.cluster, p.model, p.velocity, p.error, p.cost
        );
    }
    eprintln!("chart: rigid bodies' own friction ...");
    let bodies = dhd::chart::bodies::run();
    files.extend(dhd::chart::bodies::write(&bodies, out)?);
    for p in &bodies {
        println!(
            "{:20} {:32} drag per sphere {:.5}  error {:9.2e}  cost {:9.2e} s/step  set-up {:.2e} s",
            p.cluster, p.alternative, p.drag, p.error, p.cost, p.setup
        );
    }
    eprintln!("chart: distance joints ...");
    let joints = dhd::chart::joints::run();
    files.extend(dhd::chart::joints::write(&joints, out)?);
    for p in &joints {
        println!(
            "{:6} {:14} {:14} dt/tau = {:7.0e}  settling velocity error {:9.2e}  cost {:9.2e} s/s  {}",
            p.solver, p.model, p.scheme, p.ratio, p.error, p.cost, p.status
        );
    }
    eprintln!("wrote {} in {}", files.join(", "), out.display());
    Ok(())
}

fn cmd_bench_solvers(sizes: &[usize], out: &Path) -> Result<(), String> {
    use bench::Suspension;
    let sizes = if sizes.is_empty() { vec![30, 100, 300, 1000, 2000, 5000, 10000] } else { sizes.to_vec() };
    if sizes.contains(&0) {
        return Err("bench --sizes: particle numbers must be positive".into());
    }
    dhd::io::prepare_dir(out).map_err(|e| e.to_string())?;
    // dense while its three 6N x 6N matrices take at most half the free memory, and up to N = 3000 (25 s a step)
    let avail = runner::available_memory().unwrap_or(u64::MAX);
    let dense_up_to = (1..=3000).rev().find(|&n| 3 * 8 * (6 * n as u64).pow(2) < avail / 2).unwrap_or(0);
    let mut rows = bench::measure_solvers(&sizes, dense_up_to, Suspension::dilute("overdamped"), 3);
    let largest = sizes.iter().copied().max().unwrap_or(0);
    let mut inertial: Vec<usize> = [1000, largest].into_iter().filter(|n| sizes.contains(n)).collect();
    inertial.dedup();
    rows.extend(bench::measure_solvers(&inertial, 1000, Suspension::dilute("drag-implicit"), 2));
    // the near field at volume fraction 0.2 (Fast Stokesian Dynamics' benchmark density); dense up to
    // N = 1000, whose lubricated Brownian step with its drift takes seconds
    let dense_lubricated = dense_up_to.min(1000);
    let lubricated = Suspension { model: "rpy+lubrication", phi: 0.2, scheme: "overdamped" };
    rows.extend(bench::measure_solvers(&sizes, dense_lubricated, lubricated, 2));
    let table = bench::solvers_report(&rows);
    println!("{table}");
    dhd::io::write_text(&out.join("solvers.md"), &table).map_err(|e| e.to_string())?;
    let overdamped: Vec<_> = rows.iter().filter(|r| r.case.scheme == "overdamped").cloned().collect();
    bench::solvers_chart(&overdamped, &out.join("solvers.png"))?;
    eprintln!("wrote solvers.md, solvers.png in {}", out.display());
    Ok(())
}

fn cmd_bench_plans(out: &Path, steps: u64) -> Result<(), String> {
    let configs = Path::new("configs");
    if !configs.is_dir() {
        return Err("bench --plans: run it from the repository's root (it reads the scenes in configs/)".into());
    }
    if steps == 0 {
        return Err("bench --plans --steps: give at least 1".into());
    }
    dhd::io::prepare_dir(out).map_err(|e| e.to_string())?;
    let rows = bench::measure_plans(&[configs, Path::new("validation")], steps);
    let table = bench::plans_table(&rows);
    let text = format!(
        "`dhd bench --plans --steps {steps}`: each scene of configs/ and validation/, and the showcases, run with `hydrodynamics.model = \"auto\"` and \
         `integrator.scheme = \"auto\"` and with the reference the plan simplifies (near-field cutoff 10), the same \
         steps and seed; {} threads.\n\n{table}",
        rayon::current_num_threads()
    );
    dhd::io::write_text(&out.join("plans.md"), &text).map_err(|e| e.to_string())?;
    print!("{table}");
    eprintln!("-> {}", out.join("plans.md").display());
    Ok(())
}

fn cmd_bench(sizes: &[usize], out: &Path) -> Result<(), String> {
    if sizes.contains(&0) {
        return Err("bench --sizes: particle numbers must be positive".into());
    }
    // the step of Brownian rpy+lubrication with its midpoint holds seven 6N x 6N matrices
    let largest = *sizes.iter().max().unwrap_or(&0) as u64;
    let need = 7 * 8 * (6 * largest).pow(2);
    if let Some(avail) = runner::available_memory() {
        if need > avail {
            return Err(format!(
                "bench --sizes: N = {largest} needs about {:.1} GB of matrices, {:.1} GB are available; choose smaller sizes",
                need as f64 / 1e9,
                avail as f64 / 1e9
            ));
        }
    }
    dhd::io::prepare_dir(out).map_err(|e| e.to_string())?;
    eprintln!("measuring matmul peak (n = 4000)...");
    let peak = bench::gemm_peak(4000);
    let (mut rows, mut steps) = (Vec::new(), Vec::new());
    for &n in sizes {
        eprintln!("N = {n}: kernels...");
        let k = bench::kernels(n);
        eprintln!("N = {n}: steps...");
        steps.extend(bench::steps(&k));
        rows.push(k);
    }
    let mut t = String::new();
    if sizes.iter().any(|&n| n >= 1000) {
        eprintln!("targets: n = 6000 Cholesky and inverse against matmul, best of 3...");
        let (p, c, i) = bench::targets(3);
        t.push_str(&format!(
            "Targets (n = 6000, best of 3, matmul peak measured just before at n = 6000: {p:.1} GFLOP/s): Cholesky {c:.1} GFLOP/s = \
             {:.0} % of peak (target 75 %), SPD inverse from the factor {i:.1} GFLOP/s = {:.0} % (target 70 %).\n\n",
            100.0 * c / p,
            100.0 * i / p
        ));
    }
    t.push_str(&bench::report(&rows, &steps, peak));
    let phi = 0.3;
    let mut lub = Vec::new();
    for n in [100, 1000].into_iter().filter(|n| sizes.iter().any(|s| s >= n)) {
        eprintln!("lubrication, N = {n}...");
        lub.push(bench::measure_lubrication(n, phi));
    }
    if !lub.is_empty() {
        t.push('\n');
        t.push_str(&bench::lubrication_table(&lub, phi));
    }
    let mut blob_rows = Vec::new();
    for n in [10, 20, 40] {
        eprintln!("multiblob, N = {n}...");
        blob_rows.push(bench::measure_multiblob(n, dhd::hydro::multiblob::Shell::B42));
    }
    t.push('\n');
    t.push_str(&bench::multiblob_table(&blob_rows, peak));
    let mut sd_rows = Vec::new();
    for n in [100, 300, 1000].into_iter().filter(|n| sizes.iter().any(|s| s >= n)) {
        eprintln!("stokesian, N = {n}...");
        sd_rows.push(bench::measure_stokesian(n));
    }
    if !sd_rows.is_empty() {
        t.push('\n');
        t.push_str(&bench::stokesian_table(&sd_rows, peak));
    }
    let mut agg_rows = Vec::new();
    for n in [100, 500].into_iter().filter(|n| sizes.iter().any(|s| s >= n)) {
        eprintln!("rigid aggregate, N = {n}...");
        agg_rows.push(bench::measure_aggregate(n));
    }
    if !agg_rows.is_empty() {
        t.push('\n');
        t.push_str(&bench::aggregate_table(&agg_rows));
    }
    let mut wall_rows = Vec::new();
    for n in [100, 1000].into_iter().filter(|n| sizes.iter().any(|s| s >= n)) {
        eprintln!("hydrodynamic wall, N = {n}...");
        wall_rows.push(bench::measure_wall(n));
    }
    if !wall_rows.is_empty() {
        t.push('\n');
        t.push_str(&bench::wall_table(&wall_rows));
    }
    eprintln!("filtration study throughput...");
    t.push('\n');
    t.push_str(&bench::filtration_table(&bench::measure_filtration(200)));
    let nr = 100.min(*sizes.iter().max().unwrap_or(&100));
    eprintln!("reuse across steps, N = {nr}...");
    t.push('\n');
    t.push_str(&bench::reuse_table(&bench::reuse_study(nr, 200, &[0.0, 0.003, 0.01, 0.03, 0.1]), nr));
    println!("{t}");
    bench::chart(&rows, &steps, &out.join("scaling.png"))?;
    dhd::io::write_text(&out.join("bench.md"), &t).map_err(|e| e.to_string())?;
    eprintln!("wrote bench.md and scaling.png in {}", out.display());
    Ok(())
}
