//! `dhd sweep`: a scene run at every point of a grid of `[[sweep]]` axes (`key` and `values`, each applied as
//! `--set key=value`), optionally each point over a seed ensemble (`[[sweep]] seeds = N`: the scene's
//! `integrator.seed` plus 0 .. N-1), with one table of the scene's summary observables per point
//! (docs/studies.md, "Sweeps"). A run is a unit of work: threads, shards and MPI ranks split the runs, and each
//! run writes what `dhd run` writes in `OUT/P/` (`OUT/P/seed-S/` with an ensemble).

mod table;

pub use table::{Point, Sweep};

use super::StudyFile;
use crate::runner::{self, RunError};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The `[study]` keys of a sweep file.
const KNOWN: &[&str] = &["from", "columns"];

/// One run's summary: each column of its `observables.csv` (and `clusters.csv`) averaged over the frames
/// from `from` times the run's last time on.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Run {
    pub seed: u64,
    /// `completed`, or `failed: ...` with the step and particle (a run that fails is a result, not an error).
    pub status: String,
    pub frames: usize,
    pub averaged: usize,
    pub columns: Vec<String>,
    pub means: Vec<f64>,
}

impl Run {
    pub fn completed(&self) -> bool {
        self.status == "completed"
    }

    pub fn mean(&self, column: &str) -> Option<f64> {
        self.columns.iter().position(|c| c == column).map(|k| self.means[k])
    }
}

/// A sweep file read: its grid of points, the ensemble, and what to summarise.
pub struct Prepared {
    study: StudyFile,
    keys: Vec<String>,
    /// Each point's values, in the order of `keys` (first axis slowest).
    points: Vec<Vec<toml::Value>>,
    /// Each point's `integrator.seed`, the first of its ensemble.
    seeds: Vec<u64>,
    replicas: usize,
    from: f64,
    columns: Option<Vec<String>>,
    out: PathBuf,
}

impl Prepared {
    /// The `--set`s of point `p`.
    fn sets(&self, p: usize) -> Vec<String> {
        self.keys.iter().zip(&self.points[p]).map(|(k, v)| format!("{k}={v}")).collect()
    }

    /// Where run `r` of point `p` writes its files.
    fn dir(&self, p: usize, seed: u64) -> PathBuf {
        match self.replicas {
            1 => self.out.join(p.to_string()),
            _ => self.out.join(p.to_string()).join(format!("seed-{seed}")),
        }
    }
}

/// The axes of `[[sweep]]`: value axes, and the ensemble's size (1 without a `seeds` axis).
/// A value axis: the key and its values.
type Axis = (String, Vec<toml::Value>);

fn axes(study: &StudyFile) -> Result<(Vec<Axis>, usize), String> {
    let file = &study.file;
    if study.axes.is_empty() {
        return Err(format!(
            "{file}: a sweep file needs [[sweep]] axes, e.g. [[sweep]] key = \"fluid.temperature\" values = [280, 300]"
        ));
    }
    let (mut values, mut replicas) = (Vec::new(), None);
    for (k, axis) in study.axes.iter().enumerate() {
        let at = format!("{file}: sweep.{k}");
        if let Some(unknown) = axis.keys().find(|key| !["key", "values", "seeds"].contains(&key.as_str())) {
            return Err(format!("{at}.{unknown}: unknown key; an axis has key and values, or seeds"));
        }
        match (axis.get("key"), axis.get("values"), axis.get("seeds")) {
            (Some(toml::Value::String(key)), Some(toml::Value::Array(v)), None) if !v.is_empty() => {
                values.push((key.clone(), v.clone()))
            }
            (None, None, Some(s)) => match (s.as_integer(), replicas) {
                (_, Some(_)) => return Err(format!("{at}: a sweep has at most one seeds axis")),
                (Some(n), None) if (1..=1_000_000).contains(&n) => replicas = Some(n as usize),
                _ => return Err(format!("{at}.seeds = {s}: give the ensemble's size, 1 .. 1000000")),
            },
            _ => {
                return Err(format!("{at}: give key = \"a.scene.key\" and values = [...] (at least one), or seeds = N"))
            }
        }
    }
    Ok((values, replicas.unwrap_or(1)))
}

/// Every combination of the axes' values, the first axis slowest.
fn grid(axes: &[Axis]) -> Vec<Vec<toml::Value>> {
    axes.iter().fold(vec![Vec::new()], |points, (_, values)| {
        points.iter().flat_map(|p| values.iter().map(move |v| [p.clone(), vec![v.clone()]].concat())).collect()
    })
}

impl super::work::Work for Prepared {
    type Unit = Run;
    type Output = Sweep;
    const KIND: &'static str = "sweep";
    const AXES: bool = true;

    fn prepare(study: &StudyFile, out: &Path, _progress: bool) -> Result<Prepared, String> {
        let file = &study.file;
        study.known(KNOWN)?;
        let from =
            study.study.get("from").map_or(Ok(0.5), |v| match v.as_float().or(v.as_integer().map(|i| i as f64)) {
                Some(x) if (0.0..1.0).contains(&x) => Ok(x),
                _ => Err(format!(
                    "{file}: study.from = {v}: the fraction of each run after which frames are averaged, 0 <= from < 1"
                )),
            })?;
        let columns = match study.study.get("columns") {
            None => None,
            Some(toml::Value::Array(a)) if !a.is_empty() && a.iter().all(|c| c.is_str()) => {
                Some(a.iter().filter_map(|c| c.as_str().map(String::from)).collect())
            }
            Some(v) => {
                return Err(format!(
                    "{file}: study.columns = {v}: give column names of observables.csv, e.g. [\"com_vz\"]"
                ))
            }
        };
        if !study.scene.output.format.iter().any(|f| f == "csv") {
            return Err(format!(
                "{file}: output.format = {:?}: a sweep summarises observables.csv; add \"csv\"",
                study.scene.output.format
            ));
        }
        let (values, replicas) = axes(study)?;
        let keys: Vec<String> = values.iter().map(|a| a.0.clone()).collect();
        let points = grid(&values);
        let mut prepared = Prepared {
            study: study.clone(),
            keys,
            points,
            seeds: Vec::new(),
            replicas,
            from,
            columns,
            out: out.into(),
        };
        // every point's scene is read now, so that a bad value stops the sweep before any run
        for p in 0..prepared.points.len() {
            let sets = prepared.sets(p);
            let scene =
                study.scene_with(&sets).map_err(|e| format!("{file}: sweep point {p} ({}): {e}", sets.join(", ")))?;
            let seed = scene.integrator.seed;
            if seed.checked_add(replicas as u64).is_none_or(|s| s > i64::MAX as u64) {
                return Err(format!("{file}: integrator.seed = {seed}: its ensemble of {replicas} passes 2^63"));
            }
            prepared.seeds.push(seed);
        }
        Ok(prepared)
    }

    fn units(&self) -> usize {
        self.points.len() * self.replicas
    }

    fn unit(&self, k: usize) -> Result<Run, String> {
        let (p, r) = (k / self.replicas, k % self.replicas);
        let seed = self.seeds[p] + r as u64;
        let mut sets = self.sets(p);
        let named = format!("point {p} ({})", sets.join(", "));
        sets.push(format!("integrator.seed={seed}"));
        let scene = self.study.scene_with(&sets)?;
        runner::check_memory(&scene).map_err(|e| format!("{named}: {e}"))?;
        let dir = self.dir(p, seed);
        let status = match runner::run(&scene, Path::new(&self.study.file), &dir, false, false) {
            Ok(_) => "completed".to_string(),
            Err(RunError::Step { failure, .. }) => format!("failed: {failure}"),
            Err(e) => return Err(format!("{named}, seed {seed}: {e}")),
        };
        let read = table::Frames::read(&dir)?;
        let (frames, averaged, means) = read.averages(self.from);
        let run = Run { seed, status, frames, averaged, columns: read.columns, means };
        match &self.columns {
            None => Ok(run),
            Some(chosen) => table::select(run, chosen, &self.study.file),
        }
    }

    fn finish(&self, runs: Vec<Run>) -> Result<Sweep, String> {
        let mut runs = runs.into_iter();
        let points = (0..self.points.len())
            .map(|p| Point { values: self.points[p].clone(), runs: runs.by_ref().take(self.replicas).collect() })
            .collect();
        Ok(Sweep::new(self.keys.clone(), points, self.columns.clone(), self.from))
    }

    fn write(sweep: &Sweep, out: &Path) -> Result<(), String> {
        sweep.write(out)
    }

    fn write_sweep(_: &str, _: &[f64], _: &[Sweep], _: &Path) -> Result<(), String> {
        Err("dhd sweep reads its axes from the file's [[sweep]] tables; --sweep is for dhd study".into())
    }

    fn report(sweep: &Sweep) -> String {
        sweep.report()
    }

    fn line(sweep: &Sweep) -> String {
        format!("{} points, {} runs", sweep.points.len(), sweep.points.iter().map(|p| p.runs.len()).sum::<usize>())
    }
}
