//! Studies and sweeps split over processes (docs/studies.md, "Many processes"): `--shard K/N` and
//! `dhd merge` write byte for byte what one process writes, on any number of threads; merging the wrong
//! shards is a one-line error.

use crate::common::{dhd, same_files};
use std::path::Path;

fn folder(name: &str) -> std::path::PathBuf {
    crate::common::folder("shards", name)
}

/// Runs `command` (`study KIND FILE ...` or `sweep FILE`) whole (2 threads) into `dir/one`, and in `n`
/// shards (threads alternating 1 and 2) into `dir/parts` merged into `dir/merged`.
fn split_and_merge(dir: &Path, command: &[&str], n: usize) {
    let one = dir.join("one");
    let (ok, text) = dhd(&[&["--threads", "2"], command, &["--out", one.to_str().unwrap()]].concat());
    assert!(ok, "{text}");
    let parts = dir.join("parts");
    for k in 0..n {
        let (shard, threads) = (format!("{k}/{n}"), format!("{}", 1 + k % 2));
        let (ok, text) =
            dhd(&[&["--threads", &threads], command, &["--out", parts.to_str().unwrap(), "--shard", &shard]].concat());
        assert!(ok && text.contains(&format!("shard {shard}")), "{text}");
    }
    let merged = dir.join("merged");
    let (ok, text) = dhd(&["merge", parts.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
    assert!(ok, "{text}");
}

/// A Brownian filtration study with an unfavourable double layer (each colloid also runs its favourable
/// twin) in three shards: `efficiency.json`, `captures.csv` and `deposition.png` as one process writes them.
#[test]
fn a_filtration_study_in_shards_merges_to_the_one_process_result() {
    let dir = folder("filtration");
    let study = dir.join("f.toml");
    let text = "[fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = 298.15\n\
        [flow]\nkind = \"happel\"\nradius = 1e-4\nporosity = 0.4\nvelocity = [0, 0, -1e-4]\ncollector_material = \"glass\"\n\
        [hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"overdamped\"\ndt = 1e-3\nsteps = 1\n\
        [van_der_waals]\nhamaker = 1e-20\n[double_layer]\ndebye_length = 3e-8\n\
        [materials.glass]\nyoung = 6e10\npoisson = 0.25\nsurface_potential = -0.05\n\
        [[particles]]\nposition = [0, 0, 1.1e-4]\nradius = 2e-6\ndensity = 1000\nmaterial = \"glass\"\n\
        [study]\ntrajectories = 12\nrelease_radius = 2.95e-5\nseed = 3\n";
    std::fs::write(&study, text).expect("write");
    split_and_merge(&dir, &["study", "filtration", study.to_str().unwrap()], 3);
    same_files(&dir.join("one"), &dir.join("merged"), true);
    let json = std::fs::read_to_string(dir.join("merged/efficiency.json")).expect("merged");
    assert!(json.contains("\"released\": 12") && json.contains("\"favourable_captured\""), "{json}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A collision sweep of two points (three units each) in four shards: the points' folders and the sweep's
/// table and figure as one process writes them. Merging an incomplete split, a shard twice or shards of
/// different studies are one-line errors.
#[test]
fn a_collision_sweep_in_shards_merges_to_the_one_process_result() {
    let dir = folder("collision");
    let study = dir.join("c.toml");
    let text = "[fluid]\nviscosity = 1e-3\ndensity = 1000\n[gravity]\nacceleration = [0, 0, -9.81]\n\
        [hydrodynamics]\nmodel = \"free-draining\"\n[integrator]\nscheme = \"overdamped\"\ndt = 0.02\nsteps = 1\n\
        [study]\nstart_distance = 10\n\
        [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 2500\n\
        [[particles]]\nposition = [0, 0, -1e-5]\nradius = 0.5e-6\ndensity = 2500\n";
    std::fs::write(&study, text).expect("write");
    let sweep = ["study", "collision", study.to_str().unwrap(), "--sweep", "particles.1.radius=0.3e-6,0.7e-6"];
    split_and_merge(&dir, &sweep, 4);
    same_files(&dir.join("one"), &dir.join("merged"), true);
    let parts = dir.join("parts");
    let shard = |k: usize| parts.join(format!("shard-{k}-of-4.json")).to_str().unwrap().to_string();
    let out = dir.join("x");
    let out = out.to_str().unwrap();
    let (ok, e) = dhd(&["merge", &shard(0), &shard(1), "--out", out]);
    assert!(!ok && e.contains("shards 2/4, 3/4 missing"), "{e}");
    let (ok, e) = dhd(&["merge", &shard(0), &shard(0), "--out", out]);
    assert!(!ok && e.contains("given twice"), "{e}");
    let other = dir.join("other");
    let s = study.to_str().unwrap();
    let (ok, e) = dhd(&["study", "collision", s, "--out", other.to_str().unwrap(), "--shard", "1/4"]);
    assert!(ok, "{e}");
    let (ok, e) = dhd(&["merge", &shard(0), other.join("shard-1-of-4.json").to_str().unwrap(), "--out", out]);
    assert!(!ok && e.contains("a shard of another study"), "{e}");
    let (ok, e) = dhd(&["study", "collision", s, "--out", out, "--shard", "4/4"]);
    assert!(!ok && e.contains("--shard 4/4: give K/N with 0 <= K < N"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sweep of two points over an ensemble of three seeds (six runs) in four shards: the merged sweep.csv,
/// runs.csv and figures are those of one process, and each shard's runs wrote the files one process's did.
#[test]
fn a_sweep_in_shards_merges_to_the_one_process_result() {
    let dir = folder("sweep");
    let file = dir.join("s.toml");
    std::fs::write(&file, crate::common::pair_sweep(3)).expect("write");
    split_and_merge(&dir, &["sweep", file.to_str().unwrap()], 4);
    let (one, parts, merged) = (dir.join("one"), dir.join("parts"), dir.join("merged"));
    same_files(&one, &merged, false);
    for p in 0..2 {
        same_files(&one.join(p.to_string()), &parts.join(p.to_string()), true);
    }
    let csv = std::fs::read_to_string(merged.join("runs.csv")).expect("runs.csv");
    assert_eq!(csv.lines().count(), 7, "six runs: {csv}");
    std::fs::remove_dir_all(&dir).unwrap();
}
