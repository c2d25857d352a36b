//! `cargo bench`: criterion timings of the kernels of a DHD step (the same kernels `dhd bench` times
//! against N, with GFLOP/s and fitted exponents). Sizes are kept small enough for criterion's
//! repetitions; `dhd bench --sizes ...` covers N up to 2000.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use dhd::bench::lattice_system;
use dhd::dense;
use dhd::hydro::mobility;
use dhd::simulation::Simulation;
use faer::Mat;

fn kernels(c: &mut Criterion) {
    let mut g = c.benchmark_group("kernels");
    g.sample_size(10);
    for n in [10usize, 100, 300] {
        let sys = lattice_system(n, 298.15);
        let dim = 6 * n;
        let radii = sys.radii();
        let mut m = Mat::<f64>::zeros(dim, dim);
        let mut buf = dense::scratch(dim);
        g.bench_with_input(BenchmarkId::new("rpy_assembly", n), &n, |b, _| {
            b.iter(|| mobility::assemble_rpy_lower(m.as_mut(), &sys.state.positions, &radii, 1e-3))
        });
        let m0 = m.clone();
        g.bench_with_input(BenchmarkId::new("cholesky", n), &n, |b, _| {
            b.iter(|| {
                m.copy_from(&m0);
                dense::cholesky(m.as_mut(), &mut buf).expect("SPD")
            })
        });
        let mut r = Mat::<f64>::zeros(dim, dim);
        g.bench_with_input(BenchmarkId::new("spd_inverse", n), &n, |b, _| {
            b.iter(|| dense::spd_inverse(r.as_mut(), m.as_ref(), &mut buf))
        });
        g.bench_with_input(BenchmarkId::new("triangular_gram", n), &n, |b, _| {
            b.iter(|| dense::lower_gram(r.as_mut(), m.as_ref()))
        });
        let lub =
            dhd::hydro::lubrication::Lubrication::new(Default::default(), dhd::hydro::lubrication::Baseline::RpyPair);
        let corr: Vec<Box<dyn dhd::hydro::PairCorrection>> = vec![Box::new(lub)];
        let mut cells = dhd::geometry::CellList::new();
        g.bench_with_input(BenchmarkId::new("lubrication", n), &n, |b, _| {
            b.iter(|| dhd::hydro::add_corrections(&corr, &mut cells, &mut r, &sys, 1.0))
        });
    }
    g.finish();
}

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    g.sample_size(10);
    for n in [10usize, 100] {
        for (label, scheme, model) in dhd::bench::STEPS {
            let sys = lattice_system(n, 298.15);
            let forces = dhd::forces::for_system(&sys);
            let dt = if scheme == dhd::integrate::Scheme::Explicit { 1e-8 } else { 1e-6 };
            let mut sim = Simulation::new(sys, model, Default::default(), forces, scheme.build(), dt, 1);
            g.bench_with_input(BenchmarkId::new(label.replace(' ', "_"), n), &n, |b, _| {
                b.iter(|| sim.step().expect("step"))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, kernels, steps);
criterion_main!(benches);
