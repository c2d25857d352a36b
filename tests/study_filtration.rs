//! `dhd study filtration` (docs/studies.md) against its exact limit: with interception only (no Brownian
//! motion, gravity, colloidal forces or hydrodynamic interactions) a colloid follows the streamlines of
//! Happel's flow and is captured if its stream tube comes within its radius of the collector, so that
//! `eta_0 = K1 / r + K2 r + K3 r^2 + K4 r^4` at `r = 1 + N_R` (2 psi / (U a_c^2) at the equator).

use dhd::flow::Collector;
use dhd::study::filtration::{run, wilson};
use dhd::study::StudyFile;
use nalgebra::Vector3;

fn study(dt: f64, extra: &str) -> String {
    format!(
        "[fluid]\nviscosity = 1e-3\ndensity = 1000\n{extra}\
         [flow]\nkind = \"happel\"\nradius = 1e-4\nporosity = 0.4\nvelocity = [0, 0, -1e-4]\n\
         [hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"overdamped\"\ndt = {dt:e}\nsteps = 1\n\
         [[particles]]\nposition = [0, 0, 1.1e-4]\nradius = 2e-6\ndensity = 1000\n"
    )
}

fn interception() -> f64 {
    let c = Collector::happel(Vector3::zeros(), 1e-4, 0.4, Vector3::new(0.0, 0.0, -1e-4));
    2.0 * c.stream_function(&Vector3::new(1.02e-4, 0.0, 0.0)) / (1e-4 * 1e-8)
}

/// Euler's first-order error in following the curved streamlines is removed by Richardson's extrapolation
/// from two steps; what remains is bounded by half the change.
#[test]
fn interception_alone_follows_happels_stream_function() {
    let eta = |dt: f64| run(&StudyFile::parse(&study(dt, ""), "f.toml", &[]).unwrap()).unwrap();
    let (coarse, fine) = (eta(1e-3), eta(0.5e-3));
    let extrapolated = 2.0 * fine.efficiency - coarse.efficiency;
    let want = interception();
    let bound = 0.5 * (fine.efficiency - coarse.efficiency).abs() + 1e-4 * want;
    assert!((extrapolated - want).abs() < bound, "{extrapolated} vs {want} (bound {bound:e})");
    assert!(fine.escaped > 0 && fine.captured > 0 && fine.timed_out == 0);
    let cell = fine.efficiency_cell.expect("Happel");
    assert!((cell / fine.efficiency - 0.6f64.powf(2.0 / 3.0)).abs() < 1e-12, "the cell basis is gamma^2 smaller");
}

/// With (nearly no) Brownian motion the Monte Carlo release over a wider tube finds the deterministic
/// efficiency within its Wilson interval, the same on one thread as on two.
#[test]
fn the_monte_carlo_release_agrees_with_the_limiting_tube() {
    let deterministic = run(&StudyFile::parse(&study(0.5e-3, ""), "f.toml", &[]).unwrap()).unwrap().efficiency;
    let text =
        study(0.5e-3, "temperature = 1.0\n") + "[study]\ntrajectories = 400\nrelease_radius = 2.95e-5\nseed = 3\n";
    let s = StudyFile::parse(&text, "f.toml", &[]).unwrap();
    let mc = run(&s).unwrap();
    assert!(
        mc.ci_low < deterministic && deterministic < mc.ci_high,
        "{deterministic} not in [{}, {}]",
        mc.ci_low,
        mc.ci_high
    );
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| run(&s).unwrap());
    assert_eq!(one.captured, mc.captured);
    // a release tube narrower than the capture tube is refused
    let narrow = text.replace("release_radius = 2.95e-5", "release_radius = 1e-5");
    let e = run(&StudyFile::parse(&narrow, "f.toml", &[]).unwrap()).unwrap_err();
    assert!(e.contains("study.release_radius") && e.contains("wider"), "{e}");
}

/// Wilson's interval: 50 of 100 gives 0.4038 .. 0.5962; 0 of 20 gives 0 .. 0.1611.
#[test]
fn wilson_interval() {
    let (lo, hi) = wilson(50, 100);
    assert!((lo - 0.40383).abs() < 1e-5 && (hi - 0.59617).abs() < 1e-5, "{lo} {hi}");
    let (lo, hi) = wilson(0, 20);
    assert!(lo == 0.0 && (hi - 0.16113).abs() < 1e-5, "{hi}");
}
