//! Diagnostic: pair_equilibrium ensembles with extra scene overrides.
//! cargo run --release --example pair_diag -- SCHEME RATIO DRIFT RUNS STEPS [key=value ...]
use dhd::validation::equilibrium::{ensemble, reference, Setup};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (scheme, ratio, drift, runs, steps) = (&a[1], a[2].parse().unwrap(), a[3].parse().unwrap(), a[4].parse().unwrap(), a[5].parse().unwrap());
    let extra: Vec<String> = a[6..].to_vec();
    let r = reference();
    let t = std::time::Instant::now();
    let setup = Setup { extra: extra.clone(), ..Setup::new(scheme, ratio).drift(drift) };
    let e = ensemble(&setup, runs, steps, 777).unwrap_or_else(|f| panic!("{f:?}"));
    println!("{scheme} {ratio} drift={drift} {extra:?} ({runs}x{steps}, {:.0} s)", t.elapsed().as_secs_f64());
    for b in 0..r.len() {
        println!("  bin {b}: {:.5} +- {:.5}  ref {:.5}  ({:+.1} SE, x{:.2})", e.mean[b], e.se[b], r[b], (e.mean[b] - r[b]) / e.se[b], e.mean[b] / r[b]);
    }
}
