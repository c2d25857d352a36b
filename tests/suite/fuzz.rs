//! Randomised robustness of the scene parser and `--set` overrides: many seeded mutations of real
//! scenes (byte flips, deleted and duplicated lines, replaced values, random overrides) must give a
//! result or a one-line error, never a panic. `DHD_FUZZ_CASES=1000000 cargo test --release --test suite fuzz::`
//! runs longer.

use dhd::scene::Scene;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const VALUES: [&str; 14] = [
    "-1",
    "0",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "\"x\"",
    "[1, 2]",
    "[]",
    "true",
    "{ a = 1 }",
    "1e-320",
    "[1, 2, 3]",
    "\"none\"",
];

fn mutate(rng: &mut ChaCha8Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(|l| l.to_string()).collect();
    for _ in 0..rng.random_range(1..4) {
        if lines.is_empty() {
            break;
        }
        let i = rng.random_range(0..lines.len());
        match rng.random_range(0..5) {
            0 => {
                lines.remove(i);
            }
            1 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            2 => {
                if let Some((k, _)) = lines[i].split_once('=') {
                    lines[i] = format!("{k}= {}", VALUES[rng.random_range(0..VALUES.len())]);
                }
            }
            3 => {
                let mut b = lines[i].clone().into_bytes();
                if !b.is_empty() {
                    let j = rng.random_range(0..b.len());
                    b[j] = rng.random_range(32..127);
                }
                lines[i] = String::from_utf8_lossy(&b).into_owned();
            }
            _ => lines[i] = format!("{} ", lines[i]).replace(' ', ""),
        }
    }
    lines.join("\n")
}

#[test]
fn mutated_scenes_never_panic() {
    let cases: usize = std::env::var("DHD_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(3000);
    let scenes: Vec<String> = [
        "brownian_pair",
        "settling_doublet",
        "settling_cluster",
        "colloid_cloud",
        "sheared_suspension",
        "fractal_aggregate",
    ]
    .iter()
    .map(|s| std::fs::read_to_string(format!("configs/{s}.toml")).expect("scene"))
    .collect();
    let keys = [
        "fluid.viscosity",
        "integrator.dt",
        "particles.0.radius",
        "particles.9.radius",
        "hydrodynamics.model",
        "output.every",
        "gravity",
        "x.y.z",
        "particles.0",
        "materials.a.young",
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let mut errors = 0;
    for _ in 0..cases {
        let pick = rng.random_range(0..scenes.len());
        let text = mutate(&mut rng, &scenes[pick]);
        let sets: Vec<String> = (0..rng.random_range(0..3))
            .map(|_| format!("{}={}", keys[rng.random_range(0..keys.len())], VALUES[rng.random_range(0..VALUES.len())]))
            .collect();
        let r = std::panic::catch_unwind(|| Scene::parse(&text, "fuzz.toml", &sets).map(|s| s.warnings()));
        match r {
            Err(_) => panic!("parser panicked on\n{text}\nwith --set {sets:?}"),
            Ok(Err(e)) => {
                errors += 1;
                assert!(!e.to_string().contains('\n'), "multi-line error: {e}");
            }
            Ok(Ok(_)) => {}
        }
    }
    assert!(errors > cases / 10, "the mutations should mostly be caught ({errors} of {cases})");
}
