//! The `dhd` binary as users call it: runs, outputs, reproducibility, errors and exit codes.

use std::path::{Path, PathBuf};
use std::process::Command;

fn dhd() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dhd"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dhd-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// A fresh test folder `name` holding the scene `file` with `text`: (folder, scene path).
fn scene_file(name: &str, file: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = tmp(name);
    std::fs::create_dir_all(&dir).expect("dir");
    let scene = dir.join(file);
    std::fs::write(&scene, text).expect("write scene");
    (dir, scene)
}

fn run(args: &[&str]) -> (bool, String, String) {
    let o = dhd().args(args).output().expect("binary runs");
    (o.status.success(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

/// Frames of an extended XYZ file: (header line, rows of numbers).
fn read_xyz(path: &Path) -> Vec<(String, Vec<Vec<f64>>)> {
    let text = std::fs::read_to_string(path).expect("xyz");
    let mut lines = text.lines();
    let mut frames = Vec::new();
    while let Some(n) = lines.next() {
        let n: usize = n.trim().parse().expect("atom count");
        let header = lines.next().expect("comment line").to_string();
        let rows = (0..n)
            .map(|_| {
                lines.next().expect("row").split_whitespace().skip(1).map(|v| v.parse().expect("number")).collect()
            })
            .collect();
        frames.push((header, rows));
    }
    frames
}

#[test]
fn brownian_pair_runs_and_writes_every_output() {
    let out = tmp("pair");
    let o = out.to_str().expect("utf8");
    let (ok, _, err) = run(&["run", "configs/brownian_pair.toml", "--out", o, "--set", "integrator.steps=1000"]);
    assert!(ok, "{err}");
    let frames = read_xyz(&out.join("trajectory.xyz"));
    assert_eq!(frames.len(), 11, "frame 0 and every 100 steps");
    let (header, rows) = &frames[10];
    assert!(header.contains("Properties=species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:orientation:R:4:force:R:3"));
    assert!(header.contains("Time=") && header.contains("Step=1000"));
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0].len(), 20);
    let q = &rows[0][10..14];
    let norm: f64 = q.iter().map(|v| v * v).sum();
    assert!((norm - 1.0).abs() < 1e-12, "unit quaternion, |q|^2 = {norm}");
    let csv = std::fs::read_to_string(out.join("observables.csv")).expect("csv");
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .expect("header")
        .starts_with("step,time,kinetic_translational,kinetic_rotational,temperature_kinetic"));
    assert_eq!(lines.count(), 11);
    let info: String = std::fs::read_to_string(out.join("run.json")).expect("run.json");
    for key in [
        "\"version\"",
        "\"seed\": 1",
        "\"threads\"",
        "\"wall_time_s\"",
        "\"steps_per_second\"",
        "\"completed\"",
        "\"scene_hash\"",
        "\"command\"",
    ] {
        assert!(info.contains(key), "run.json lacks {key}: {info}");
    }
    // the resolved scene repeats the run exactly
    let again = tmp("pair-again");
    let (ok, _, err) =
        run(&["run", out.join("scene.resolved.toml").to_str().expect("utf8"), "--out", again.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read(out.join("trajectory.xyz")).expect("a"),
        std::fs::read(again.join("trajectory.xyz")).expect("b"),
        "same scene and seed must give the same trajectory"
    );
}

#[test]
fn same_trajectory_on_one_and_two_threads() {
    // 160 particles: the assembly runs in parallel
    let scene = "configs/colloid_cloud.toml";
    let (a, b) = (tmp("t1"), tmp("t2"));
    for (t, d) in [("1", &a), ("2", &b)] {
        let (ok, _, err) = run(&[
            "--threads",
            t,
            "run",
            scene,
            "--out",
            d.to_str().expect("utf8"),
            "--set",
            "integrator.steps=4",
            "--set",
            "output.every=1",
        ]);
        assert!(ok, "{err}");
    }
    assert_eq!(
        std::fs::read(a.join("trajectory.xyz")).expect("a"),
        std::fs::read(b.join("trajectory.xyz")).expect("b")
    );
}

#[test]
fn same_trajectory_on_one_and_two_threads_with_parallel_factorisations() {
    // 216 particles (n = 1296): faer factors, inverts and forms L^T M_m L on both threads
    let (dir, scene) = scene_file(
        "t-par",
        "lattice.toml",
        "[fluid]\nviscosity = 1e-3\ntemperature = 298.15\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n[integrator]\ndt = 1e-6\nsteps = 2\n\
         [output]\nevery = 1\n[[lattice]]\ncount = [6, 6, 6]\nspacing = 3e-6\nradius = 1e-6\ndensity = 1050.0\n",
    );
    // and the matrix-free solver: products summed per row in a fixed order, pair blocks placed in order
    for (model, solver) in
        [("rpy", "dense"), ("rpy+lubrication", "dense"), ("rpy", "iterative"), ("rpy+lubrication", "iterative")]
    {
        let (a, b) = (dir.join(format!("{model}-{solver}-1")), dir.join(format!("{model}-{solver}-2")));
        for (t, d) in [("1", &a), ("2", &b)] {
            let set = format!("hydrodynamics.model=\"{model}\"");
            let solver = format!("hydrodynamics.solver=\"{solver}\"");
            let (ok, _, err) = run(&[
                "--threads",
                t,
                "run",
                scene.to_str().expect("utf8"),
                "--out",
                d.to_str().expect("utf8"),
                "--set",
                &set,
                "--set",
                &solver,
            ]);
            assert!(ok, "{err}");
        }
        assert_eq!(
            std::fs::read(a.join("trajectory.xyz")).expect("a"),
            std::fs::read(b.join("trajectory.xyz")).expect("b"),
            "{model}, {solver}"
        );
    }
}

#[test]
fn output_numbers_round_trip() {
    let out = tmp("roundtrip");
    let (ok, _, err) = run(&[
        "run",
        "configs/settling_doublet.toml",
        "--out",
        out.to_str().expect("utf8"),
        "--set",
        "integrator.steps=20",
    ]);
    assert!(ok, "{err}");
    let frames = read_xyz(&out.join("trajectory.xyz"));
    // the first frame holds the scene's exact positions
    assert_eq!(frames[0].1[1][0], 3.0e-5);
    let text = std::fs::read_to_string(out.join("trajectory.xyz")).expect("xyz");
    for tok in text.split_whitespace().filter(|t| t.contains('e') && t.parse::<f64>().is_ok()) {
        let v: f64 = tok.parse().expect("number");
        assert_eq!(format!("{v:e}"), tok, "shortest round-trip formatting");
    }
}

#[test]
fn check_reports_plan_and_bad_scenes_exit_non_zero() {
    let (ok, out, _) = run(&["check", "configs/settling_doublet.toml"]);
    assert!(ok && out.contains("ok") && out.contains("no Brownian force"), "{out}");
    let (ok, out, _) = run(&["check", "configs/settling_rigid_trimer.toml"]);
    assert!(ok && out.contains("1 body (6 degrees of freedom") && out.contains("trimer (rigid): 3 spheres"), "{out}");
    let text = std::fs::read_to_string("configs/settling_doublet.toml").expect("scene").replacen(
        "radius = 1.0e-5",
        "radius = -1.0e-5",
        1,
    );
    let (dir, bad) = scene_file("bad", "bad.toml", &text);
    let (ok, _, err) = run(&["check", bad.to_str().expect("utf8")]);
    assert!(!ok);
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.contains("bad.toml") && err.contains("particles.0.radius") && err.contains("positive"), "{err}");
    assert!(!err.contains("panicked"));
    let binary = dir.join("binary.toml");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x41]).expect("write");
    let (ok, _, err) = run(&["check", binary.to_str().expect("utf8")]);
    assert!(!ok && err.contains("UTF-8"), "{err}");
    let (ok, _, err) = run(&["check", dir.join("missing.toml").to_str().expect("utf8")]);
    assert!(!ok && err.contains("cannot read"), "{err}");
    let (ok, _, err) = run(&["run", "configs/settling_doublet.toml", "--out", "/proc/dhd-cannot-write-here"]);
    assert!(!ok && err.lines().count() == 1 && err.contains("/proc/dhd-cannot-write-here"), "{err}");
    let (ok, _, err) = run(&["validate", "no_such_case"]);
    assert!(!ok && err.contains("known cases"), "{err}");
}

#[test]
fn a_diverging_run_stops_with_step_and_particle_and_keeps_its_frames() {
    let out = tmp("diverge");
    let (ok, _, err) = run(&[
        "run",
        "configs/settling_doublet.toml",
        "--out",
        out.to_str().expect("utf8"),
        "--set",
        "particles.1.force=[1e308, 0, 0]",
    ]);
    assert!(!ok);
    assert!(err.contains("step 0") && err.contains("particle 1") && err.contains("not finite"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(read_xyz(&out.join("trajectory.xyz")).len(), 1, "frame 0 kept");
    let info = std::fs::read_to_string(out.join("run.json")).expect("run.json");
    assert!(info.contains("failed"), "{info}");
    assert!(out.join("checkpoint-failed.json").exists(), "diagnostic checkpoint of the last good state");
}

#[test]
fn a_dry_collision_writes_the_contact_network_and_sub_steps() {
    let (dir, scene) = scene_file(
        "dry",
        "drop.toml",
        "[hydrodynamics]\nmodel = \"none\"\n[gravity]\nacceleration = [0.0, 0.0, -9.81]\n[integrator]\ndt = 1e-3\nsteps = 40\n\
         [output]\nevery = 2\n[materials.glass]\nyoung = 4.0e7\npoisson = 0.4\ndamping = 2.5e-5\nfriction = 0.3\ntangential_damping = 1e-3\n\
         [[walls]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"glass\"\n\
         [[particles]]\nposition = [0.0, 0.0, 1.05e-3]\nradius = 1e-3\ndensity = 2750.0\nvelocity = [0.0, 0.0, -0.05]\nmaterial = \"glass\"\n\
         [[particles]]\nposition = [0.0, 0.0, 3.2e-3]\nradius = 1e-3\ndensity = 2750.0\nmaterial = \"glass\"\n",
    );
    let out = dir.join("out");
    let (ok, _, err) = run(&["run", scene.to_str().expect("utf8"), "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    let contacts = std::fs::read_to_string(out.join("contacts.csv")).expect("contacts.csv");
    assert!(contacts.starts_with("step,time,i,j,wall,overlap,normal_force"));
    assert!(contacts.lines().skip(1).any(|l| l.split(',').nth(3) == Some("-1")), "a wall contact is listed");
    assert!(std::fs::metadata(out.join("force_network.png")).expect("png").len() > 1000);
    let info = std::fs::read_to_string(out.join("run.json")).expect("run.json");
    let substeps: u64 = info
        .split("\"substeps\": ")
        .nth(1)
        .and_then(|s| s.split(',').next())
        .and_then(|s| s.trim().parse().ok())
        .expect("substeps");
    assert!(substeps > 40 * 10, "contacts are sub-stepped: {substeps} sub-steps for 40 steps");
    // and a scene without contacts takes one sub-step per step
    let plain = tmp("plain");
    let (ok, _, err) = run(&[
        "run",
        "configs/settling_doublet.toml",
        "--out",
        plain.to_str().expect("utf8"),
        "--set",
        "integrator.steps=30",
    ]);
    assert!(ok, "{err}");
    let info = std::fs::read_to_string(plain.join("run.json")).expect("run.json");
    assert!(info.contains("\"substeps\": 30,"), "{info}");
}

#[test]
fn chart_maps_stability_and_cost() {
    let out = tmp("chart");
    let (ok, stdout, err) = run(&["chart", "--quick", "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    for f in [
        "chart.csv",
        "stability_map.png",
        "error_vs_cost_kinetic_temperature.png",
        "error_vs_cost_pair_near_contact_gap_0_05_a.png",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("chart.csv")).expect("csv");
    let status = |scheme: &str, ratio: &str, q: &str| {
        csv.lines()
            .find(|l| l.starts_with(&format!("{scheme},{ratio},{q},")))
            .and_then(|l| l.rsplit(',').next())
            .map(str::to_string)
            .unwrap_or_else(|| panic!("no row {scheme} {ratio} {q}\n{stdout}"))
    };
    assert_eq!(status("explicit", "1e0", "kinetic temperature"), "unstable");
    assert_eq!(status("explicit", "1e-2", "kinetic temperature"), "accurate");
    assert_eq!(status("drag-implicit", "1e1", "kinetic temperature"), "biased");
    for r in ["1e-2", "1e0", "1e2"] {
        assert_eq!(status("exponential", r, "kinetic temperature"), "accurate", "exponential at dt/tau = {r}");
    }
    // the pair near contact (4 runs x 2 a^2/D: SE about 20 %): without the drift the pair piles up at
    // contact (2-3 times the Boltzmann time), with it the time is right within 3 SE
    let pair = "pair near contact (gap < 0.05 a)";
    assert_eq!(status("drag-implicit without drift correction", "1e1", pair), "biased");
    assert_eq!(status("drag-implicit", "1e1", pair), "accurate");
    assert_eq!(status("explicit", "1e0", pair), "unstable");
}

#[test]
fn a_full_disk_is_reported_as_such() {
    let out = tmp("full");
    std::fs::create_dir_all(&out).expect("dir");
    // trajectory.xyz is a link to /dev/full: every write fails with ENOSPC
    if std::os::unix::fs::symlink("/dev/full", out.join("trajectory.xyz")).is_err() || !Path::new("/dev/full").exists()
    {
        return;
    }
    let (ok, _, err) = run(&[
        "run",
        "configs/settling_doublet.toml",
        "--out",
        out.to_str().expect("utf8"),
        "--set",
        "integrator.steps=10",
    ]);
    assert!(!ok);
    assert!(err.contains("disk is full") && !err.contains("panicked"), "{err}");
}

#[test]
fn an_empty_scene_file_is_an_error() {
    let (_, empty) = scene_file("empty", "empty.toml", "");
    let (ok, _, err) = run(&["check", empty.to_str().expect("utf8")]);
    assert!(
        !ok && err.lines().count() == 1 && err.contains("empty.toml") && err.contains("missing table [fluid]"),
        "{err}"
    );
}

/// `stokesian` writes each sphere's stresslet (trajectory.xyz) and the particle stress (observables.csv): a
/// sphere alone in simple shear has Batchelor's `S_xy = (20/3) pi mu a^3 rate / 2`, and with `output.volume`
/// the relative viscosity is Einstein's `1 + (5/2) phi` to round-off.
#[test]
fn stokesian_runs_write_stresslets_and_the_relative_viscosity() {
    let (a, mu, rate, volume): (f64, f64, f64, f64) = (1e-6, 1e-3, 10.0, 1e-15);
    let text = format!(
        "[fluid]\nviscosity = {mu:e}\n[flow]\nkind = \"shear\"\nrate = {rate}\n[hydrodynamics]\nmodel = \"stokesian\"\n\
         [integrator]\nscheme = \"overdamped\"\ndt = 1e-4\nsteps = 4\n[output]\nevery = 2\nvolume = {volume:e}\n\
         [[particles]]\nposition = [0.0, 1e-6, 0.0]\nradius = {a:e}\ndensity = 1000.0\n"
    );
    let (dir, scene) = scene_file("stresslets", "one.toml", &text);
    let out = dir.join("out");
    let (ok, _, err) = run(&["run", scene.to_str().expect("utf8"), "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    let frames = read_xyz(&out.join("trajectory.xyz"));
    assert!(frames[0].0.contains(":stresslet:R:6"), "{}", frames[0].0);
    let want = 20.0 / 3.0 * std::f64::consts::PI * mu * a.powi(3) * rate / 2.0;
    for (_, rows) in &frames {
        let s = &rows[0][rows[0].len() - 6..];
        assert!((s[3] / want - 1.0).abs() < 1e-12, "S_xy = {} against {want}", s[3]);
        assert!(s.iter().enumerate().all(|(k, v)| k == 3 || v.abs() < 1e-12 * want), "{s:?}");
    }
    let csv = std::fs::read_to_string(out.join("observables.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let phi = 4.0 / 3.0 * std::f64::consts::PI * a.powi(3) / volume;
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().expect("number")).collect();
        assert!((v[col("intrinsic_viscosity")] - 2.5).abs() < 1e-12);
        assert!((v[col("relative_viscosity")] - (1.0 + 2.5 * phi)).abs() < 1e-12);
        assert!((v[col("stresslet_xy")] / want - 1.0).abs() < 1e-12);
    }
    // Brownian: a sphere alone has R_SU = 0, so Brady's split gives the same stress and no Brownian part
    let warm = text.replace("[fluid]\n", "[fluid]\ntemperature = 300.0\n");
    let (dir, scene) = scene_file("stresslets-warm", "one.toml", &warm);
    let out = dir.join("out");
    let (ok, _, err) = run(&["run", scene.to_str().expect("utf8"), "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    let csv = std::fs::read_to_string(out.join("observables.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    for line in csv.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().expect("number")).collect();
        assert!((v[col("stresslet_xy")] / want - 1.0).abs() < 1e-12, "{line}");
        for c in ["xx", "yy", "zz", "xy", "xz", "yz"] {
            assert!(v[col(&format!("brownian_{c}"))].abs() < 1e-12 * want, "{line}");
        }
    }
    // the force-torque-level models have no stresslets: no such columns
    let plain = text.replace("stokesian", "rpy").replace("volume = 1e-15\n", "");
    let (dir, scene) = scene_file("no-stresslets", "one.toml", &plain);
    let out = dir.join("out");
    let (ok, _, err) = run(&["run", scene.to_str().expect("utf8"), "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    assert!(!std::fs::read_to_string(out.join("observables.csv")).expect("csv").contains("stresslet"));
    assert!(!read_xyz(&out.join("trajectory.xyz"))[0].0.contains("stresslet"));
}

/// `observables.csv` writes the contact stress `-sum sym(r_ij F_ij)` of sphere-sphere contacts: two dry spheres
/// overlapping by `xi` along a diagonal, at rest, at the first frame: Hertz's `F = (4/3) E* sqrt(a/2) xi^3/2`.
#[test]
fn contact_stress_is_the_contacts_virial() {
    let (a, young, nu, xi): (f64, f64, f64, f64) = (1e-3, 1e9, 0.3, 5e-7);
    let e = nalgebra::Vector3::new(1.0, 2.0, 2.0) / 3.0;
    let x = e * (2.0 * a - xi);
    let text = format!(
        "[hydrodynamics]\nmodel = \"none\"\n[integrator]\nscheme = \"explicit\"\ndt = 1e-9\nsteps = 1\n\
         [materials.glass]\nyoung = {young:e}\npoisson = {nu}\n\
         [[particles]]\nposition = [0.0, 0.0, 0.0]\nradius = {a:e}\ndensity = 2500.0\nmaterial = \"glass\"\n\
         [[particles]]\nposition = [{:e}, {:e}, {:e}]\nradius = {a:e}\ndensity = 2500.0\nmaterial = \"glass\"\n",
        x.x, x.y, x.z
    );
    let (dir, scene) = scene_file("contact-stress", "pair.toml", &text);
    let out = dir.join("out");
    let (ok, _, err) = run(&["run", scene.to_str().expect("utf8"), "--out", out.to_str().expect("utf8")]);
    assert!(ok, "{err}");
    let csv = std::fs::read_to_string(out.join("observables.csv")).expect("csv");
    let header: Vec<&str> = csv.lines().next().expect("header").split(',').collect();
    let v: Vec<f64> = csv.lines().nth(1).expect("frame 0").split(',').map(|x| x.parse().expect("number")).collect();
    let e_star = young / (2.0 * (1.0 - nu * nu));
    let f = 4.0 / 3.0 * e_star * (a / 2.0).sqrt() * xi.powf(1.5);
    // r_ij F_ij for i = 0: r = -x, F = -f e, so -sym(r F) = -(2a - xi) f e e
    let want = -(2.0 * a - xi) * f * (e * e.transpose());
    for (name, w) in [
        ("contact_xx", want[(0, 0)]),
        ("contact_yy", want[(1, 1)]),
        ("contact_zz", want[(2, 2)]),
        ("contact_xy", want[(0, 1)]),
        ("contact_xz", want[(0, 2)]),
        ("contact_yz", want[(1, 2)]),
    ] {
        let k = header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
        assert!((v[k] / w - 1.0).abs() < 1e-9, "{name} = {} against {w}", v[k]);
    }
}

/// `dhd check` warns when `rpy+lubrication` meets a cluster of close spheres, where its pairwise near field
/// over-counts, and names the model that does not.
#[test]
fn check_warns_of_clusters_under_pairwise_lubrication() {
    let (ok, out, err) =
        run(&["check", "configs/fractal_aggregate.toml", "--set", "hydrodynamics.model=rpy+lubrication"]);
    assert!(ok, "{err}");
    let all = format!("{out}{err}");
    assert!(all.contains("warning: 150 spheres in one close cluster") && all.contains("stokesian"), "{all}");
    let (ok, out, err) = run(&["check", "configs/fractal_aggregate.toml"]);
    assert!(ok, "{err}");
    assert!(!format!("{out}{err}").contains("close cluster"));
}
