//! The `dhd` command line: `run`, `check`, `plan`, `study`, `sweep`, `merge`, `validate`, `bench`, `chart`.

mod cli;

use clap::{Parser, Subcommand};
use dhd::runner;
use std::path::PathBuf;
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(t) = cli.threads {
        if t == 0 || rayon::ThreadPoolBuilder::new().num_threads(t).build_global().is_err() {
            eprintln!("error: --threads {t}: give a positive number of threads");
            return ExitCode::from(2);
        }
    }
    let result = match cli.command {
        Command::Run { scene, out, sets, resume } => cli::scene::run(&scene, &out, &sets, resume),
        Command::Check { scene, sets } => cli::scene::check(&scene, &sets),
        Command::Plan { scene, sets } => cli::scene::plan(&scene, &sets),
        Command::Study { kind: StudyKind::Collision { study, out, sets, sweep, shard } } => {
            cli::study::run::<dhd::study::collision::Prepared>(&study, &out, &sets, sweep.as_deref(), shard.as_deref())
        }
        Command::Study { kind: StudyKind::Filtration { study, out, sets, sweep, shard } } => {
            cli::study::run::<dhd::study::filtration::Prepared>(&study, &out, &sets, sweep.as_deref(), shard.as_deref())
        }
        Command::Sweep { sweep, out, sets, shard } => {
            // the runs stop cleanly at Ctrl-C (their files flushed, checkpoints written)
            let _ = ctrlc::set_handler(|| runner::INTERRUPTED.store(true, std::sync::atomic::Ordering::SeqCst));
            cli::study::run::<dhd::study::sweep::Prepared>(&sweep, &out, &sets, None, shard.as_deref())
        }
        Command::Merge { shards, out } => dhd::study::merge(&shards, &out).map(|text| println!("{text}")),
        Command::Validate { cases, out, quick } => cli::report::validate(&cases, &out, quick),
        Command::Bench { out, plans: true, steps, .. } => cli::bench::plans(&out, steps),
        Command::Bench { sizes, out, solvers: true, .. } => cli::bench::solvers(&sizes, &out),
        Command::Bench { sizes, out, .. } if sizes.is_empty() => cli::bench::kernels(&[10, 30, 100, 300, 1000], &out),
        Command::Bench { sizes, out, .. } => cli::bench::kernels(&sizes, &out),
        Command::Chart { out, quick } => cli::report::chart(&out, quick),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
