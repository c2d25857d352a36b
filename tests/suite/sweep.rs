//! `dhd sweep` (docs/studies.md, "Sweeps"): a scene over a grid of `[[sweep]]` axes and a seed ensemble.
//! Equipartition at every point to the ensemble's standard error, each run repeatable from its resolved scene
//! bit for bit, a failing run kept as a result, and bad sweep files refused in one line.

use crate::common::dhd;
use std::path::Path;

fn folder(name: &str) -> std::path::PathBuf {
    crate::common::folder("sweep", name)
}

/// The Brownian pair of `configs/brownian_pair.toml` (RPY coupled, 1 and 0.5 um) with `head` before it.
fn pair(head: &str, scheme: &str, steps: u64) -> String {
    format!(
        "{head}
[fluid]
viscosity = 1.0e-3
density = 1000.0
temperature = 298.15
[hydrodynamics]
model = \"rpy\"
[integrator]
scheme = \"{scheme}\"
dt = 2.0e-8
steps = {steps}
seed = 1
[output]
every = 20
format = [\"csv\"]
[[particles]]
position = [0.0, 0.0, 0.0]
radius = 1.0e-6
density = 1050.0
[[particles]]
position = [3.0e-6, 0.0, 0.0]
radius = 0.5e-6
density = 1050.0
"
    )
}

/// `sweep.csv` as a header and rows of fields.
fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("table");
    let mut lines = text.lines().map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
    (lines.next().expect("header"), lines.collect())
}

fn field(header: &[String], row: &[String], name: &str) -> f64 {
    let k = header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    row[k].parse().unwrap_or_else(|_| panic!("{name} = {:?}", row[k]))
}

/// The exponential scheme samples the velocities' Boltzmann distribution exactly for a frozen `R`: each
/// point's kinetic temperature (translation and rotation), averaged over the second half of 8 runs, equals
/// the fluid's to 4 standard errors of the ensemble (the runs are independent; 8 runs leave the error's
/// estimate 7 degrees of freedom). Each point's value is the mean of its runs in `runs.csv`, and a run's
/// `scene.resolved.toml` repeats it bit for bit with `dhd run`.
#[test]
fn every_point_of_a_temperature_sweep_keeps_equipartition() {
    let dir = folder("equipartition");
    let head = "[study]\ncolumns = [\"temperature_translational\", \"temperature_rotational\"]\n\
                [[sweep]]\nkey = \"fluid.temperature\"\nvalues = [150.0, 600.0]\n[[sweep]]\nseeds = 8\n";
    let file = dir.join("sweep.toml");
    std::fs::write(&file, pair(head, "exponential", 20_000)).unwrap();
    let out = dir.join("out");
    let (ok, text) = dhd(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(ok, "{text}");
    let (header, rows) = table(&out.join("sweep.csv"));
    let (run_header, runs) = table(&out.join("runs.csv"));
    assert_eq!((rows.len(), runs.len()), (2, 16), "two points of eight runs");
    for (p, row) in rows.iter().enumerate() {
        let kelvin = field(&header, row, "fluid.temperature");
        for c in ["temperature_translational", "temperature_rotational"] {
            let (mean, err) = (field(&header, row, c), field(&header, row, &format!("{c}_err")));
            assert!((mean - kelvin).abs() < 4.0 * err, "point {p}: {c} = {mean} +- {err} K against {kelvin} K");
            assert!(err < 0.05 * kelvin, "point {p}: {c} error {err} K: the ensemble is too small to test");
            let mine: Vec<f64> =
                runs.iter().filter(|r| r[0] == p.to_string()).map(|r| field(&run_header, r, c)).collect();
            let direct = mine.iter().sum::<f64>() / mine.len() as f64;
            assert!((direct - mean).abs() <= 1e-12 * mean, "point {p}: {c} {mean} is not its runs' mean {direct}");
        }
    }
    let run = out.join("1").join("seed-3");
    let again = dir.join("again");
    let resolved = run.join("scene.resolved.toml");
    let (ok, text) = dhd(&["run", resolved.to_str().unwrap(), "--out", again.to_str().unwrap()]);
    assert!(ok, "{text}");
    let read = |d: &Path| std::fs::read(d.join("observables.csv")).expect("observables");
    assert!(read(&run) == read(&again), "the run of point 1, seed 3 is not repeated by dhd run");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A run that fails (the explicit scheme beyond its stability bound) is a row of the result with its
/// reason; the other points stand and the command succeeds.
#[test]
fn a_failing_run_is_reported_and_the_sweep_goes_on() {
    let dir = folder("failing");
    let file = dir.join("sweep.toml");
    std::fs::write(&file, pair("[[sweep]]\nkey = \"integrator.dt\"\nvalues = [1e-8, 1e-6]\n", "explicit", 200))
        .unwrap();
    let out = dir.join("out");
    let (ok, text) = dhd(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(ok, "{text}");
    assert!(text.contains("(1 of 1 runs failed: runs.csv)"), "{text}");
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    assert!(runs.contains("0,1e-8,1,completed") && runs.contains("\"failed: step 0"), "{runs}");
    assert!(runs.contains("is unstable here"), "the reason is kept: {runs}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Bad sweep files: one line naming the file, the key and the fix, a non-zero exit, no run started.
#[test]
fn bad_sweep_files_are_refused_in_one_line() {
    let dir = folder("bad");
    let axis = "[[sweep]]\nkey = \"fluid.temperature\"\nvalues = [300.0]\n";
    let cases: Vec<(String, &str)> = vec![
        (pair("", "exponential", 10), "a sweep file needs [[sweep]] axes"),
        (pair("[[sweep]]\nkey = \"fluid.temperature\"\n", "exponential", 10), "sweep.0: give key"),
        (pair("[[sweep]]\nkey = \"fluid.temperature\"\nvalues = []\n", "exponential", 10), "sweep.0: give key"),
        (pair("[[sweep]]\nseeds = 2\n[[sweep]]\nseeds = 3\n", "exponential", 10), "at most one seeds axis"),
        (pair("[[sweep]]\nseeds = 0\n", "exponential", 10), "sweep.0.seeds = 0"),
        (
            pair("[[sweep]]\nkey = \"fluid.temperature\"\nvalue = [1.0]\n", "exponential", 10),
            "sweep.0.value: unknown key",
        ),
        (pair("sweep = 3\n", "exponential", 10), "sweep: must be [[sweep]] tables"),
        (
            pair(&format!("[study]\nlast = 0.5\n{axis}"), "exponential", 10),
            "study.last: unknown key; known: from, columns",
        ),
        (pair(&format!("[study]\nfrom = 1.0\n{axis}"), "exponential", 10), "study.from = 1.0"),
        (pair(&format!("[study]\ncolumns = \"com_z\"\n{axis}"), "exponential", 10), "study.columns = \"com_z\""),
        (pair(&format!("[study]\ncolumns = [\"com_w\"]\n{axis}"), "exponential", 10), "\"com_w\" is not a column"),
        (
            pair("[[sweep]]\nkey = \"fluid.temperature\"\nvalues = [300.0, -1.0]\n", "exponential", 10),
            "fluid.temperature = -1",
        ),
        (pair("[[sweep]]\nkey = \"fluid.temprature\"\nvalues = [300.0]\n", "exponential", 10), "fluid.temprature"),
        (pair(axis, "exponential", 10).replace("format = [\"csv\"]", "format = [\"xyz\"]"), "add \"csv\""),
    ];
    for (k, (text, expected)) in cases.iter().enumerate() {
        let file = dir.join(format!("bad{k}.toml"));
        std::fs::write(&file, text).unwrap();
        let out = dir.join(format!("out{k}"));
        let (ok, msg) = dhd(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let error = msg.lines().find(|l| l.starts_with("error: ")).unwrap_or("");
        assert!(!ok && error.contains(expected), "case {k}: expected {expected:?} in one line, got:\n{msg}");
        assert!(error.contains(&format!("bad{k}.toml")), "case {k}: the file is named: {error}");
        assert!(!msg.contains("panicked"), "case {k}: {msg}");
    }
    // a study refuses [[sweep]] axes and says which command reads them
    let file = dir.join("study.toml");
    std::fs::write(&file, pair(axis, "exponential", 10)).unwrap();
    let (ok, msg) = dhd(&["study", "collision", file.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap()]);
    assert!(!ok && msg.contains("[[sweep]] axes are read by `dhd sweep`"), "{msg}");
    std::fs::remove_dir_all(&dir).unwrap();
}
