//! `dhd bench`: kernels and steps against N, dense against iterative solvers, the planner's choices
//! (docs/performance.md).

use dhd::{bench, runner};
use std::path::Path;

pub fn solvers(sizes: &[usize], out: &Path) -> Result<(), String> {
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

pub fn plans(out: &Path, steps: u64) -> Result<(), String> {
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

pub fn kernels(sizes: &[usize], out: &Path) -> Result<(), String> {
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
