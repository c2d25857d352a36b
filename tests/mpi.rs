//! Studies over MPI ranks (feature `mpi`; docs/studies.md, "Many processes"): `mpirun -np P dhd study ...`
//! writes byte for byte what one process writes. Needs `mpirun` (Open MPI) on the path; run as root it is
//! given the flags Open MPI asks for in a container.
#![cfg(feature = "mpi")]

// the helpers of the suite's study and sweep tests; this program uses a part of them
#[allow(dead_code)]
#[path = "suite/common.rs"]
mod common;

use std::path::Path;
use std::process::Command;

/// `args` run alone and under `mpirun -np ranks` (one thread each) into two folders of `dir`, compared.
fn alone_and_over_ranks(dir: &Path, ranks: usize, args: &[&str]) -> String {
    let bin = env!("CARGO_BIN_EXE_dhd");
    let (one, many) = (dir.join("one"), dir.join("ranks"));
    let o = Command::new(bin).args(args).args(["--out", one.to_str().unwrap()]).output().expect("dhd runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let np = ranks.to_string();
    let o = Command::new("mpirun")
        .args(["--allow-run-as-root", "--oversubscribe", "-np", &np, bin, "--threads", "1"])
        .args(args)
        .args(["--out", many.to_str().unwrap()])
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .output()
        .expect("mpirun on the path (apt-get install openmpi-bin)");
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{text}{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        text.contains(&format!("({ranks} ranks)")) && text.matches("->").count() == 1,
        "rank 0 alone writes: {text}"
    );
    common::same_files(&one, &many, true);
    text
}

fn folder(name: &str) -> std::path::PathBuf {
    common::folder("mpi", name)
}

/// The ready filtration study (Brownian colloids, van der Waals, Happel's cell), 60 colloids over 2 ranks.
#[test]
fn a_filtration_study_over_two_ranks_is_the_one_process_result() {
    let dir = folder("filtration");
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/filtration_collector.toml");
    let text = alone_and_over_ranks(&dir, 2, &["study", "filtration", study, "--set", "study.trajectories=60"]);
    assert!(text.contains("60 released"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A collision sweep of two points (six units) over three ranks.
#[test]
fn a_collision_sweep_over_three_ranks_is_the_one_process_result() {
    let dir = folder("collision");
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/collision_pair.toml");
    let sweep = "particles.1.radius=0.3e-6,0.5e-6";
    alone_and_over_ranks(&dir, 3, &["study", "collision", study, "--sweep", sweep]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A sweep of two temperatures over an ensemble of two seeds (four runs) over two ranks: the table, the
/// figures and every run's files (each rank writes its runs into the same --out).
#[test]
fn a_sweep_over_two_ranks_is_the_one_process_result() {
    let dir = folder("sweep");
    let file = dir.join("s.toml");
    std::fs::write(&file, common::pair_sweep(2)).expect("write");
    alone_and_over_ranks(&dir, 2, &["sweep", file.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).unwrap();
}
