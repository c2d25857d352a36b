//! `dhd study filtration` (docs/studies.md) against its exact limit: with interception only (no Brownian
//! motion, gravity, colloidal forces or hydrodynamic interactions) a colloid follows the streamlines of
//! Happel's flow and is captured if its stream tube comes within its radius of the collector, so that
//! `eta_0 = K1 / r + K2 r + K3 r^2 + K4 r^4` at `r = 1 + N_R` (2 psi / (U a_c^2) at the equator). With
//! gravity along the flow the colloid moves with `u + u_s e`, still divergence-free, so the captured flux is
//! that velocity's inflow through the sphere `r_c = a_c + a_p`: `(U f(r) + u_s r^2) pi a_c^2` over the released
//! `(U + u_s) pi R^2`, i.e. `eta_0 = (f(r) + N_G r^2) / (1 + N_G)`, `N_G = u_s / U` (the gravity-only limit
//! `N_G / (1 + N_G)` for point colloids).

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

/// The efficiency extrapolated to `dt -> 0` from two steps (Euler's first-order error in following the
/// curved streamlines), and the bound on what remains: half the change, and the bisection's 1e-4.
fn extrapolated(text: impl Fn(f64) -> String) -> (f64, f64, dhd::study::filtration::Filtration) {
    let eta = |dt: f64| run(&StudyFile::parse(&text(dt), "f.toml", &[]).unwrap(), false).unwrap();
    let (coarse, fine) = (eta(1e-3), eta(0.5e-3));
    let value = 2.0 * fine.efficiency - coarse.efficiency;
    (value, 0.5 * (fine.efficiency - coarse.efficiency).abs() + 1e-4 * value, fine)
}

#[test]
fn interception_alone_follows_happels_stream_function() {
    let (extrapolated, bound, fine) = extrapolated(|dt| study(dt, ""));
    let want = interception();
    assert!((extrapolated - want).abs() < bound, "{extrapolated} vs {want} (bound {bound:e})");
    assert!(fine.escaped > 0 && fine.captured > 0 && fine.timed_out == 0);
    let cell = fine.efficiency_cell.expect("Happel");
    assert!((cell / fine.efficiency - 0.6f64.powf(2.0 / 3.0)).abs() < 1e-12, "the cell basis is gamma^2 smaller");
}

/// Settling along the flow at `u_s = 0.02 U` (density contrast 229.36 kg/m^3 for a 2 um colloid in water):
/// `eta_0 = (f(1.02) + 0.02 x 1.02^2) / 1.02`, twice the interception alone.
#[test]
fn gravity_along_the_flow_adds_the_settling_flux() {
    let (u, a, mu, g) = (1e-4, 2e-6, 1e-3, 9.81);
    let contrast = 9.0 * mu * 0.02 * u / (2.0 * a * a * g);
    let (extrapolated, bound, _) = extrapolated(|dt| {
        study(dt, "[gravity]\nacceleration = [0, 0, -9.81]\n")
            .replace("radius = 2e-6\ndensity = 1000", &format!("radius = 2e-6\ndensity = {}", 1000.0 + contrast))
    });
    let n_g = 0.02;
    let want = (interception() + n_g * 1.02f64.powi(2)) / (1.0 + n_g);
    assert!((extrapolated - want).abs() < bound, "{extrapolated} vs {want} (bound {bound:e})");
    assert!(want > 1.9 * interception());
}

/// With (nearly no) Brownian motion the Monte Carlo release over a wider tube finds the deterministic
/// efficiency within its Wilson interval, the same on one thread as on two.
#[test]
fn the_monte_carlo_release_agrees_with_the_limiting_tube() {
    let deterministic = run(&StudyFile::parse(&study(0.5e-3, ""), "f.toml", &[]).unwrap(), false).unwrap().efficiency;
    let text =
        study(0.5e-3, "temperature = 1.0\n") + "[study]\ntrajectories = 400\nrelease_radius = 2.95e-5\nseed = 3\n";
    let s = StudyFile::parse(&text, "f.toml", &[]).unwrap();
    let mc = run(&s, false).unwrap();
    assert!(
        mc.ci_low < deterministic && deterministic < mc.ci_high,
        "{deterministic} not in [{}, {}]",
        mc.ci_low,
        mc.ci_high
    );
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| run(&s, false).unwrap());
    assert_eq!(one.captured, mc.captured);
    // a release tube narrower than the capture tube is refused
    let narrow = text.replace("release_radius = 2.95e-5", "release_radius = 1e-5");
    let e = run(&StudyFile::parse(&narrow, "f.toml", &[]).unwrap(), false).unwrap_err();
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

/// `--set study.KEY=VALUE` sets the study table; `--sweep` writes one row and one output folder per value, and
/// draws the figure; bad values are one-line errors.
#[test]
fn sets_and_sweeps_of_a_study() {
    let text = study(1e-3, "temperature = 1.0\n") + "[study]\ntrajectories = 400\nrelease_radius = 2.95e-5\n";
    let s = StudyFile::parse(&text, "f.toml", &["study.trajectories=20".into()]).unwrap();
    assert_eq!(s.study["trajectories"].as_integer(), Some(20));
    let e = StudyFile::parse(&text, "f.toml", &["study.seed=[".into()]).err().unwrap();
    assert!(e.contains("--set study.seed=["), "{e}");
    let dir = std::env::temp_dir().join(format!("dhd-filtration-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("study.toml");
    std::fs::write(&path, &text).unwrap();
    let sets = ["study.trajectories=20".to_string()];
    use dhd::study::{filtration::Prepared, work};
    let job = work::Job::load("filtration", &path, &sets, Some("particles.0.radius=1.5e-6,2e-6")).unwrap();
    let results = work::outputs::<Prepared>(&job, std::path::Path::new(""), false).unwrap();
    work::write::<Prepared>(&job, &results, &dir).unwrap();
    assert_eq!(results.iter().map(|r| r.released).collect::<Vec<_>>(), [20, 20]);
    assert!(results[0].correlations.is_empty() && results[0].correlations_skipped.is_some(), "no Hamaker constant");
    let csv = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    assert!(csv.lines().nth(2).unwrap().starts_with("2e-6,4e-6,"), "{csv}");
    for f in ["sweep.png", "0/efficiency.json", "1/captures.csv", "1/deposition.png"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An unfavourable double layer (both surfaces at -50 mV, Debye length 30 nm) puts a barrier of thousands of
/// kT in the colloid's way: the study runs its favourable twin from the same seeds, and the attachment
/// efficiency is the fraction of the twin's captures that the barrier lets through, here none; a favourable
/// study has no twin.
#[test]
fn an_unfavourable_double_layer_gives_the_attachment_efficiency() {
    let dl = "[van_der_waals]\nhamaker = 1e-20\n[double_layer]\ndebye_length = 3e-8\n\
              [materials.glass]\nyoung = 6e10\npoisson = 0.25\nsurface_potential = -0.05\n";
    let text = study(1e-3, &format!("temperature = 298.15\n{dl}"))
        .replace("porosity = 0.4\n", "porosity = 0.4\ncollector_material = \"glass\"\n")
        .replace("density = 1000\n", "density = 1000\nmaterial = \"glass\"\n")
        .replacen("density = 1000\nmaterial = \"glass\"\n", "density = 1000\n", 1)
        + "[study]\ntrajectories = 40\nrelease_radius = 2.95e-5\nseed = 3\n";
    let r = run(&StudyFile::parse(&text, "f.toml", &[]).unwrap(), false).unwrap();
    let p = r.profile.expect("colloidal forces");
    assert!(p.barrier.expect("a barrier").0 > 1e3, "{p:?}");
    let a = r.attachment.expect("a favourable twin");
    assert!(a.favourable_captured >= 4 && r.captured == 0 && a.alpha == 0.0, "{a:?}, {} captured", r.captured);
    assert!(a.ci_high < 0.5 && a.ci_low == 0.0);
    let favourable = text.replace("[double_layer]\ndebye_length = 3e-8\n", "");
    let f = run(&StudyFile::parse(&favourable, "f.toml", &[]).unwrap(), false).unwrap();
    assert!(f.attachment.is_none() && f.captured == a.favourable_captured, "the twin is the favourable study");
}
