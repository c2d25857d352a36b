//! Studies: many trajectories of one scene with a number at the end (docs/studies.md). A study file is a scene
//! with a `[study]` table; the table is read here and the rest is an ordinary scene.

pub mod collision;
pub mod correlations;
pub mod filtration;
#[cfg(feature = "mpi")]
pub mod ranks;
pub mod sweep;
pub mod work;

use crate::scene::Scene;
use std::path::Path;

/// A study file's scene, its `[study]` table and its `[[sweep]]` axes (read by `dhd sweep`).
#[derive(Clone)]
pub struct StudyFile {
    pub scene: Scene,
    pub study: toml::Table,
    pub axes: Vec<toml::Table>,
    pub file: String,
    /// The scene's text (the file without its study tables) and its `--set`s, to read it again with more.
    rest: String,
    scene_sets: Vec<String>,
}

impl StudyFile {
    /// Reads `path`, takes its `[study]` table (empty if absent) and parses the rest as a scene with `sets`.
    pub fn load(path: &Path, sets: &[String]) -> Result<StudyFile, String> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
        StudyFile::parse(&text, &file, sets)
    }

    pub fn parse(text: &str, file: &str, sets: &[String]) -> Result<StudyFile, String> {
        let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| format!("{file}: {}", e.message()))?;
        let study = match table.remove("study") {
            None => toml::Table::new(),
            Some(toml::Value::Table(t)) => t,
            Some(_) => return Err(format!("{file}: study: must be a table, e.g. [study] tolerance = 1e-3")),
        };
        let axes = match table.remove("sweep") {
            None => Vec::new(),
            Some(toml::Value::Array(a)) if a.iter().all(|v| v.is_table()) => {
                a.into_iter().filter_map(|v| v.as_table().cloned()).collect()
            }
            Some(_) => {
                return Err(format!(
                    "{file}: sweep: must be [[sweep]] tables, e.g. [[sweep]] key = \"fluid.temperature\" values = [280, 300]"
                ))
            }
        };
        let mut study = study;
        // `--set study.KEY=VALUE` sets the study table; the other sets go to the scene
        let (ours, scene_sets): (Vec<&String>, Vec<&String>) = sets.iter().partition(|s| s.starts_with("study."));
        for set in ours {
            let (key, value) = set["study.".len()..].split_once('=').unwrap_or((&set["study.".len()..], ""));
            let parsed: toml::Table = format!("v = {value}").parse().map_err(|_| {
                format!("--set {set}: give study.KEY=VALUE with a TOML value, e.g. study.trajectories=500")
            })?;
            study.insert(key.trim().to_string(), parsed["v"].clone());
        }
        let rest = toml::to_string(&table).map_err(|e| format!("{file}: {e}"))?;
        let scene_sets: Vec<String> = scene_sets.into_iter().cloned().collect();
        let scene = Scene::parse(&rest, file, &scene_sets).map_err(|e| e.to_string())?;
        Ok(StudyFile { scene, study, axes, file: file.to_string(), rest, scene_sets })
    }

    /// The scene read again with `more` sets after the file's (a sweep's point, a replica's seed).
    pub fn scene_with(&self, more: &[String]) -> Result<Scene, String> {
        let sets = [self.scene_sets.clone(), more.to_vec()].concat();
        Scene::parse(&self.rest, &self.file, &sets).map_err(|e| e.to_string())
    }

    /// `study.KEY` as a positive number, or `default`.
    pub fn positive(&self, key: &str, default: f64, unit: &str) -> Result<f64, String> {
        match self.study.get(key) {
            None => Ok(default),
            Some(v) => match v.as_float().or_else(|| v.as_integer().map(|i| i as f64)) {
                Some(x) if x > 0.0 && x.is_finite() => Ok(x),
                _ => Err(format!("{}: study.{key} = {v}: must be a positive number ({unit})", self.file)),
            },
        }
    }

    /// Unknown `[study]` keys are an error naming the known ones.
    pub fn known(&self, keys: &[&str]) -> Result<(), String> {
        match self.study.keys().find(|k| !keys.contains(&k.as_str())) {
            Some(k) => Err(format!("{}: study.{k}: unknown key; known: {}", self.file, keys.join(", "))),
            None => Ok(()),
        }
    }
}

/// One axis of a sweep: `KEY=V1,V2,...` (the `--sweep` flag), applied as `--set KEY=V` to each point.
pub fn parse_sweep(arg: &str) -> Result<(String, Vec<String>), String> {
    let (key, values) = arg
        .split_once('=')
        .ok_or_else(|| format!("--sweep {arg}: give KEY=V1,V2,..., e.g. --sweep particles.1.radius=0.3e-6,0.5e-6"))?;
    let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).filter(|v| !v.is_empty()).collect();
    if key.is_empty() || values.is_empty() {
        return Err(format!(
            "--sweep {arg}: give a key and at least one value, e.g. --sweep particles.1.radius=0.5e-6"
        ));
    }
    Ok((key.to_string(), values))
}

/// Merges the shard files among `inputs` (`dhd merge`) into the study's result in `out`, the same as one
/// process would have written; returns what the command prints.
pub fn merge(inputs: &[std::path::PathBuf], out: &Path) -> Result<String, String> {
    let (job, units) = work::read_shards(inputs)?;
    match job.kind.as_str() {
        "collision" => work::merge::<collision::Prepared>(&job, units, out),
        "filtration" => work::merge::<filtration::Prepared>(&job, units, out),
        "sweep" => work::merge::<sweep::Prepared>(&job, units, out),
        other => Err(format!("merge: shards of an unknown study kind {other:?}")),
    }
}

/// The bracket `(lo, hi)` of the largest `x` at which `hit(x)` holds, bisected to a relative width
/// `tolerance`: `hit` holds at `lo` and not at `hi`; with `lo = 0` it is tried there first, and where it fails
/// there too the bracket is `(0, 0)` (nothing hits).
pub fn bisect(
    mut lo: f64,
    mut hi: f64,
    tolerance: f64,
    mut hit: impl FnMut(f64) -> Result<bool, String>,
) -> Result<(f64, f64), String> {
    if lo == 0.0 && !hit(0.0)? {
        return Ok((0.0, 0.0));
    }
    while hi - lo > tolerance * hi {
        let mid = 0.5 * (lo + hi);
        if hit(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((lo, hi))
}

/// A sweep's values are drawn on a log axis when all are positive and they span more than a decade.
pub fn log_axis(values: &[f64]) -> bool {
    let (lo, hi) = values.iter().fold((f64::INFINITY, 0.0f64), |(l, h), &x| (l.min(x.abs()), h.max(x.abs())));
    values.iter().all(|&x| x > 0.0) && hi > 10.0 * lo
}
