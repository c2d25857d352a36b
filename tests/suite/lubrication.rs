//! Near-field models in many-body scenes: the corrected resistance stays positive definite (its
//! Cholesky factor drives the noise) down to the roughness gap, and for overlapping spheres.

use dhd::scene::Scene;

fn packing(model: &str, spacing_over_2a: f64, roughness: f64) -> Scene {
    let a = 1e-6;
    let text = format!(
        "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[hydrodynamics]\nmodel = \"{model}\"\nroughness = {roughness:e}\n\
         [integrator]\ndt = 1e-6\nsteps = 3\n[[lattice]]\ncount = [4, 4, 3]\nspacing = {:e}\nradius = {a:e}\ndensity = 1050.0\n",
        2.0 * a * spacing_over_2a
    );
    Scene::parse(&text, "packing.toml", &[]).expect("scene")
}

#[test]
fn resistance_stays_positive_definite_down_to_the_roughness_gap() {
    for model in ["rpy+lubrication", "lubrication"] {
        // gaps of 1e-4 a, 1e-6 a with roughness 1e-6, and overlap of 5e-4 a (regularised to the roughness gap)
        for (spacing, roughness) in [(1.00005, 1e-4), (1.0000005, 1e-6), (0.99975, 1e-3)] {
            let mut sim = packing(model, spacing, roughness).simulation();
            for _ in 0..3 {
                sim.step().unwrap_or_else(|e| panic!("{model}, spacing {spacing}: {e}"));
            }
        }
    }
}

#[test]
fn far_apart_lubrication_changes_nothing() {
    // beyond the cutoff the near-field model's R is the far-field one, to the bit (the rpy step itself
    // never forms R: it works from the factor of M, so the trajectories differ in the noise realisation)
    let a = packing("rpy", 4.0, 1e-3);
    let b = packing("rpy+lubrication", 4.0, 1e-3);
    let (mut sa, mut sb) = (a.simulation(), b.simulation());
    sa.hydro.update(&sa.system).expect("rpy");
    sb.hydro.update(&sb.system).expect("rpy+lubrication");
    let ra = sa.hydro.dense_resistance().expect("dense").to_owned();
    let rb = sb.hydro.dense_resistance().expect("dense").to_owned();
    for j in 0..ra.ncols() {
        for i in j..ra.nrows() {
            assert_eq!(ra[(i, j)], rb[(i, j)], "R[{i}, {j}]");
        }
    }
}
