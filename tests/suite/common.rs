//! Helpers of the tests that run the binary on studies and sweeps (`shards.rs`, `sweep.rs`, and `tests/mpi.rs`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `dhd args`: success, and stdout followed by stderr.
pub fn dhd(args: &[&str]) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_dhd")).args(args).output().expect("binary runs");
    (o.status.success(), String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr))
}

/// An empty temporary folder `dhd-KIND-PID-NAME`.
pub fn folder(kind: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dhd-{kind}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("dir");
    d
}

/// Every file of `a` is in `b` with the same bytes, but `run.json` (which records how a run ran: threads,
/// command, wall time); with `folders`, in `a`'s folders too.
pub fn same_files(a: &Path, b: &Path, folders: bool) {
    for e in std::fs::read_dir(a).expect("dir") {
        let p = e.expect("entry").path();
        let name = p.file_name().expect("name").to_owned();
        if p.is_dir() {
            if folders {
                same_files(&p, &b.join(&name), true);
            }
        } else if name != "run.json" {
            let (x, y) = (std::fs::read(&p).expect("file"), std::fs::read(b.join(&name)).expect("the other file"));
            assert!(x == y, "{} differs from the one-process result", b.join(&name).display());
        }
    }
}

/// A sweep file: a Brownian pair (RPY, 1 and 0.5 um) at 200 and 400 K over `seeds` seeds, 400 steps.
pub fn pair_sweep(seeds: usize) -> String {
    format!(
        "[[sweep]]\nkey = \"fluid.temperature\"\nvalues = [200.0, 400.0]\n[[sweep]]\nseeds = {seeds}\n\
         [fluid]\nviscosity = 1e-3\ndensity = 1000\ntemperature = 300\n[hydrodynamics]\nmodel = \"rpy\"\n\
         [integrator]\nscheme = \"exponential\"\ndt = 2e-8\nsteps = 400\n[output]\nevery = 20\n\
         [[particles]]\nposition = [0, 0, 0]\nradius = 1e-6\ndensity = 1050\n\
         [[particles]]\nposition = [3e-6, 0, 0]\nradius = 0.5e-6\ndensity = 1050\n"
    )
}
