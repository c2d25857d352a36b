//! `dhd bench`: the filtration study's throughput (docs/studies.md), colloids per second on one thread and on
//! all, for the ready file `configs/filtration_collector.toml` with the collector's exact near field and with
//! free-draining colloids, and what a 10 % interval on `eta_0` then costs.

use crate::study::filtration::run;
use crate::study::StudyFile;
use std::time::Instant;

const STUDY: &str = include_str!("../../configs/filtration_collector.toml");

#[derive(Clone, Debug)]
pub struct FiltrationRow {
    pub model: &'static str,
    pub colloids: usize,
    pub captured: usize,
    /// Wall time per colloid on one thread, and colloids per second on all threads.
    pub per_colloid: f64,
    pub rate_all: f64,
    pub threads: usize,
}

impl FiltrationRow {
    /// Colloids for a relative 95 % half-width of 10 % at this capture fraction: `(1.96 / 0.1)^2 (1 - p) / p`.
    pub fn colloids_for_ten_percent(&self) -> f64 {
        let p = (self.captured as f64 / self.colloids as f64).max(1e-9);
        (1.96f64 / 0.1).powi(2) * (1.0 - p) / p
    }
}

fn timed(model: &str, colloids: usize) -> (f64, usize) {
    let text = STUDY.replace("model = \"rpy+lubrication\"", &format!("model = \"{model}\""));
    let sets = [format!("study.trajectories={colloids}")];
    let study = StudyFile::parse(&text, "configs/filtration_collector.toml", &sets).expect("the ready study");
    let start = Instant::now();
    let r = run(&study, false).expect("the ready study runs");
    (start.elapsed().as_secs_f64(), r.captured)
}

/// `colloids` released with each model, on one thread and on all.
pub fn measure_filtration(colloids: usize) -> Vec<FiltrationRow> {
    let threads = rayon::current_num_threads();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a one-thread pool");
    [("rpy+lubrication", colloids), ("free-draining", 4 * colloids)]
        .into_iter()
        .map(|(model, n)| {
            // the first colloid builds the near-field tables once per process: not a per-colloid cost
            timed(model, 1);
            let (serial, captured) = one.install(|| timed(model, n));
            let (parallel, _) = timed(model, n);
            FiltrationRow {
                model,
                colloids: n,
                captured,
                per_colloid: serial / n as f64,
                rate_all: n as f64 / parallel,
                threads,
            }
        })
        .collect()
}

pub fn filtration_table(rows: &[FiltrationRow]) -> String {
    let mut s = String::from(
        "The filtration study on `configs/filtration_collector.toml` (1 um colloids, Brownian, gravity, van der \
         Waals, Happel's cell): wall time per colloid on one thread, colloids per second on all threads, and the \
         time a relative 95 % half-width of 10 % on `eta_0` takes at the measured capture fraction (few colloids: \
         that fraction is itself uncertain).\n\n\
         | model | colloids | captured | s per colloid (1 thread) | colloids/s (all threads) | speed-up | \
         colloids for 10 % | time for 10 % (all threads) |\n|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let n10 = r.colloids_for_ten_percent();
        s.push_str(&format!(
            "| {} | {} | {} | {:.3e} | {:.1} | {:.2} on {} | {:.0} | {:.0} s |\n",
            r.model,
            r.colloids,
            r.captured,
            r.per_colloid,
            r.rate_all,
            r.rate_all * r.per_colloid,
            r.threads,
            n10,
            n10 / r.rate_all
        ));
    }
    s
}
