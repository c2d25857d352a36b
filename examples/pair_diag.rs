//! Diagnostic: one `pair_equilibrium` ensemble with extra scene overrides, bin by bin against Boltzmann.
//! cargo run --release --example pair_diag -- SCHEME DT_OVER_TAU DRIFT RUNS STEPS [key=value ...]
use dhd::problems::pair_trap::{ensemble, reference, Setup};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage = "usage: pair_diag SCHEME DT_OVER_TAU DRIFT(true|false) RUNS STEPS [key=value ...]";
    let parsed = (|| {
        Some((
            dhd::integrate::Scheme::parse(a.get(1)?)?,
            a.get(2)?.parse().ok()?,
            a.get(3)?.parse().ok()?,
            a.get(4)?.parse().ok()?,
            a.get(5)?.parse().ok()?,
        ))
    })();
    let Some((scheme, ratio, drift, runs, steps)) = parsed else {
        eprintln!("{usage}");
        std::process::exit(2);
    };
    let setup = Setup { extra: a[6..].to_vec(), ..Setup::new(scheme, ratio).drift(drift) };
    let r = reference();
    let t = std::time::Instant::now();
    let e = match ensemble(&setup, runs, steps, 777) {
        Ok(e) => e,
        Err(f) => {
            eprintln!("pair_diag: a run stopped: {f:?}");
            std::process::exit(1);
        }
    };
    println!("{scheme} {ratio} drift={drift} {:?} ({runs}x{steps}, {:.0} s)", setup.extra, t.elapsed().as_secs_f64());
    for b in 0..r.len() {
        println!(
            "  bin {b}: {:.5} +- {:.5}  ref {:.5}  ({:+.1} SE, x{:.2})",
            e.mean[b],
            e.se[b],
            r[b],
            (e.mean[b] - r[b]) / e.se[b],
            e.mean[b] / r[b]
        );
    }
}
