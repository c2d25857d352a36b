//! The random-finite-difference drift (src/integrate/drift.rs, docs/physics.md §5.5) against the same
//! contraction of `d M` computed by deterministic central differences, for an unequal pair near contact
//! with `rpy+lubrication` (where `div M` is large and not along one axis only).

use dhd::integrate::drift::RandomFiniteDifference;
use dhd::integrate::Noise;
use dhd::scene::Scene;
use dhd::simulation::Simulation;

fn pair() -> Simulation {
    // radii 1 and 0.6 um, centres 1.63 um apart (gap 0.03 um) along (1.2, 0.8, 0.6)
    let text = "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[hydrodynamics]\nmodel = \"rpy+lubrication\"\n\
                [integrator]\nscheme = \"overdamped\"\ndt = 1e-4\nsteps = 1\n\
                [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = 1e-6\ndensity = 1050.0\n\
                [[particles]]\nposition = [1.252201e-6, 0.834800e-6, 0.626100e-6]\nradius = 0.6e-6\ndensity = 1050.0\n";
    Scene::parse(text, "pair.toml", &[]).expect("scene").simulation()
}

/// `kT sum_k d_k (M P)_lk` for a constant diagonal `P = diag(p)`, by central differences of `M` applied
/// to `P e_k` (translational `k`; `M` does not depend on orientations).
fn exact(sim: &mut Simulation, p: &[f64]) -> Vec<f64> {
    let n = p.len();
    let kt = sim.system.fluid.kt();
    let eps = 1e-11;
    let mut out = vec![0.0; n];
    let base = sim.system.clone();
    for i in 0..2 {
        for c in 0..3 {
            let k = 6 * i + c;
            for sign in [1.0, -1.0] {
                let mut s = base.clone();
                s.state.positions[i][c] += sign * eps;
                sim.hydro.update(&s).expect("update");
                let mut v = vec![0.0; n];
                v[k] = p[k];
                sim.hydro.solve_resistance(&mut v);
                for l in 0..n {
                    out[l] += sign * kt * v[l] / (2.0 * eps);
                }
            }
        }
    }
    sim.hydro.update(&base).expect("update");
    out
}

fn check(p: Vec<f64>, seed: u64) {
    let mut sim = pair();
    let reference = exact(&mut sim, &p);
    let mut rfd = RandomFiniteDifference::new(&sim.system, &sim.hydro);
    let mut noise = Noise::new(seed);
    let n = p.len();
    let draws = 20_000;
    let (mut sum, mut sq) = (vec![0.0; n], vec![0.0; n]);
    let mut out = vec![0.0; n];
    for _ in 0..draws {
        let pp = p.clone();
        rfd.drift_paired(
            &sim.system,
            &mut noise,
            |w, pw| {
                for k in 0..w.len() {
                    pw[k] = pp[k] * w[k];
                }
            },
            &mut out,
        )
        .expect("drift");
        for l in 0..n {
            sum[l] += out[l];
            sq[l] += out[l] * out[l];
        }
    }
    let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for l in 0..n {
        let mean = sum[l] / draws as f64;
        let se = ((sq[l] / draws as f64 - mean * mean) / (draws as f64 - 1.0)).sqrt();
        // 20 000 draws: 4 standard errors per component
        assert!(
            (mean - reference[l]).abs() <= 4.0 * se + 1e-6 * scale,
            "component {l}: {mean:e} +- {se:e} against {:e}",
            reference[l]
        );
        if reference[l].abs() == scale {
            assert!(scale > 10.0 * se, "the drift must be resolved: {scale:e} against SE {se:e}");
        }
    }
}

#[test]
fn random_finite_differences_give_div_m() {
    check(vec![1.0; 12], 1);
}

#[test]
fn paired_random_finite_differences_give_the_weighted_contraction() {
    // a weight per coordinate, as the exponential scheme's modal weights would give
    let p = (0..12).map(|k| 0.2 + 0.15 * (k % 5) as f64).collect();
    check(p, 2);
}
