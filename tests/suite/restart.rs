//! Checkpoint and exact restart: a run killed (SIGKILL) or interrupted (SIGINT) and resumed gives
//! outputs bit-identical to an uninterrupted run with the same seed.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn dhd() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dhd"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dhd-restart-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

const SETS: [&str; 8] = [
    "--set",
    "integrator.steps=60",
    "--set",
    "output.every=5",
    "--set",
    "output.checkpoint_every=10",
    "--set",
    "integrator.seed=9",
];

fn run_args(out: &Path) -> Vec<String> {
    args_for("configs/colloid_cloud.toml", &SETS, out)
}

fn args_for(scene: &str, sets: &[&str], out: &Path) -> Vec<String> {
    let mut v = vec!["run".to_string(), scene.into(), "--out".into(), out.to_str().expect("utf8").into()];
    v.extend(sets.iter().map(|s| s.to_string()));
    v
}

fn outputs(dir: &Path) -> Vec<String> {
    ["trajectory.xyz", "observables.csv", "bodies.csv", "events.csv", "clusters.csv"]
        .iter()
        .filter_map(|f| std::fs::read_to_string(dir.join(f)).ok())
        .collect()
}

/// Asserts identical outputs, naming the first line that differs.
fn same(a: &[String], b: &[String]) {
    for (x, y) in a.iter().zip(b) {
        if x != y {
            let line = x.lines().zip(y.lines()).position(|(p, q)| p != q);
            panic!("outputs differ at line {line:?} (lengths {} and {})", x.len(), y.len());
        }
    }
}

/// Starts a run and stops it once a checkpoint exists, with `stop`.
fn start_and_stop(out: &Path, stop: impl Fn(&mut std::process::Child)) -> std::process::Output {
    start_and_stop_args(run_args(out), out, stop)
}

fn start_and_stop_args(args: Vec<String>, out: &Path, stop: impl Fn(&mut std::process::Child)) -> std::process::Output {
    let mut child = dhd().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("spawn");
    let t = Instant::now();
    while !out.join("checkpoint.json").exists() && t.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(30));
    stop(&mut child);
    child.wait_with_output().expect("wait")
}

#[test]
fn killed_and_resumed_run_is_bit_identical() {
    let reference = tmp("reference");
    let o = dhd().args(run_args(&reference)).output().expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let killed = tmp("killed");
    let o = start_and_stop(&killed, |c| c.kill().expect("SIGKILL"));
    assert!(!o.status.success(), "the run should have been killed before finishing");
    // every output is readable up to its last flushed frame
    let partial = std::fs::read_to_string(killed.join("observables.csv")).expect("csv");
    assert!(partial.lines().count() >= 2);
    let mut args = run_args(&killed);
    args.push("--resume".into());
    let o = dhd().args(&args).output().expect("resume");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same(&outputs(&killed), &outputs(&reference));
}

#[test]
fn sigint_writes_a_checkpoint_and_says_how_to_resume() {
    let reference = tmp("ref-int");
    assert!(dhd().args(run_args(&reference)).output().expect("run").status.success());
    let out = tmp("int");
    let o = start_and_stop(&out, |c| {
        let _ = Command::new("kill").args(["-INT", &c.id().to_string()]).status();
    });
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.success() {
        return; // finished before the signal arrived: nothing to test on this machine
    }
    assert!(err.contains("interrupted") && err.contains("--resume"), "{err}");
    let info = std::fs::read_to_string(out.join("run.json")).expect("run.json");
    assert!(info.contains("interrupted"), "{info}");
    let mut args = run_args(&out);
    args.push("--resume".into());
    let o = dhd().args(&args).output().expect("resume");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    same(&outputs(&out), &outputs(&reference));
}

#[test]
fn resume_refuses_another_scene() {
    let out = tmp("other");
    assert!(dhd().args(run_args(&out)).output().expect("run").status.success());
    let mut args = run_args(&out);
    args.extend(["--set".to_string(), "fluid.viscosity=2e-3".into(), "--resume".into()]);
    let o = dhd().args(&args).output().expect("resume");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("different scene"), "{err}");
}

/// Runs `scene` with `sets` uninterrupted and killed after its first checkpoint then resumed, and returns
/// both runs' outputs (`None` if the run finished before the kill landed).
fn killed_and_resumed(scene: &str, sets: &[&str], name: &str) -> Option<(Vec<String>, Vec<String>)> {
    let reference = tmp(&format!("{name}-reference"));
    let o = dhd().args(args_for(scene, sets, &reference)).output().expect("run");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let killed = tmp(&format!("{name}-killed"));
    let o = start_and_stop_args(args_for(scene, sets, &killed), &killed, |c| c.kill().expect("SIGKILL"));
    if o.status.success() {
        return None; // finished before the signal arrived: nothing to test on this machine
    }
    let mut args = args_for(scene, sets, &killed);
    args.push("--resume".into());
    let o = dhd().args(&args).output().expect("resume");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    Some((outputs(&killed), outputs(&reference)))
}

/// A rigid body and a distance-jointed one resume bit for bit: their joint, centre and orientation are in the
/// checkpoint, not only their members' positions (`bodies.csv` compared too).
#[test]
fn killed_and_resumed_body_run_is_bit_identical() {
    let sets =
        ["--set", "integrator.steps=40000", "--set", "output.every=500", "--set", "output.checkpoint_every=2000"];
    for joint in ["rigid", "distance"] {
        let scene = format!("configs/settling_{joint}_trimer.toml");
        let Some((a, b)) = killed_and_resumed(&scene, &sets, &format!("{joint}-body")) else { continue };
        assert_eq!(a.len(), 3, "trajectory, observables and bodies");
        same(&a, &b);
    }
}

/// Sticky merges resume bit for bit: the bodies they made are in the checkpoint (their members, frames and
/// poses), and events.csv and clusters.csv continue where they were cut.
#[test]
fn killed_and_resumed_sticky_run_is_bit_identical() {
    let sets = ["--set", "integrator.steps=3000", "--set", "output.every=100", "--set", "output.checkpoint_every=1000"];
    let Some((a, b)) = killed_and_resumed("configs/sticky_colloids.toml", &sets, "sticky") else { return };
    assert_eq!(a.len(), 5, "trajectory, observables, bodies, events and clusters");
    assert!(b[3].lines().count() > 5, "merges happened");
    same(&a, &b);
}

/// Hydrodynamic blocks stepped by an inertial scheme lag their coupling by the last sub-step's accelerations,
/// which the checkpoint keeps: a killed and resumed run is bit for bit the uninterrupted one.
#[test]
fn killed_and_resumed_block_run_is_bit_identical() {
    let sets = ["--set", "integrator.steps=1500", "--set", "output.every=50", "--set", "output.checkpoint_every=100"];
    let Some((a, b)) = killed_and_resumed("configs/settling_groups.toml", &sets, "blocks") else { return };
    same(&a, &b);
}
