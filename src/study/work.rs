//! A study as independent units of work (docs/studies.md, "Many processes"): the Monte Carlo colloids of a
//! filtration study, the start distances of a collision study, and over a sweep the units of every point, one
//! after the other. Each unit owns its seed, so any split of them (threads, `--shard K/N` job-array tasks, MPI
//! ranks) computes the same units bit for bit, and the result is assembled from them in their order.

use super::StudyFile;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One kind of study, split into units (`collision::Prepared`, `filtration::Prepared`).
pub trait Work: Sized + Sync {
    /// What one unit returns: written to shard files and gathered over MPI, so it must carry everything
    /// [`Work::finish`] and the outputs read (and survive JSON exactly: `serde_json`'s `float_roundtrip`).
    type Unit: Serialize + DeserializeOwned + Send;
    type Output: Send;
    /// The subcommand: `dhd study KIND`.
    const KIND: &'static str;
    /// Whether a progress bar of the units helps (not where the units print their own lines).
    const BAR: bool = true;
    /// Whether it reads the file's `[[sweep]]` axes (`dhd sweep`); the others refuse them.
    const AXES: bool = false;
    /// Reads the study's settings and everything its units share (per-trajectory progress on stderr if
    /// `progress`); `out` is the folder of this process's result, where units that write files put them.
    fn prepare(study: &StudyFile, out: &Path, progress: bool) -> Result<Self, String>;
    fn units(&self) -> usize;
    /// Unit `k`: deterministic, a function of the study and `k` alone.
    fn unit(&self, k: usize) -> Result<Self::Unit, String>;
    /// The result from all units, in order.
    fn finish(&self, units: Vec<Self::Unit>) -> Result<Self::Output, String>;
    /// The study's files in `out`.
    fn write(output: &Self::Output, out: &Path) -> Result<(), String>;
    /// A sweep's table and figure in `out`, from the swept values and each point's result.
    fn write_sweep(key: &str, values: &[f64], outputs: &[Self::Output], out: &Path) -> Result<(), String>;
    /// What the command prints for a study, and for one point of a sweep.
    fn report(output: &Self::Output) -> String;
    fn line(output: &Self::Output) -> String;
}

/// What to run: the study file's text (so that a merge needs neither the file nor the machine it was on),
/// its `--set`s and its sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    pub kind: String,
    pub file: String,
    pub text: String,
    pub sets: Vec<String>,
    /// `--sweep KEY=V1,V2,...`: the key and its values as given.
    pub sweep: Option<(String, Vec<String>)>,
}

impl Job {
    /// The job of `dhd study KIND PATH --set ... [--sweep KEY=V1,...]`.
    pub fn load(kind: &str, path: &Path, sets: &[String], sweep: Option<&str>) -> Result<Job, String> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
        let sweep = sweep.map(super::parse_sweep).transpose()?;
        let job = Job { kind: kind.to_string(), file, text, sets: sets.to_vec(), sweep };
        job.values()?;
        Ok(job)
    }

    /// The swept values as numbers (empty without a sweep).
    fn values(&self) -> Result<Vec<f64>, String> {
        let Some((key, values)) = &self.sweep else { return Ok(Vec::new()) };
        let number =
            |v: &String| v.parse::<f64>().map_err(|_| format!("--sweep {key}={v}: the swept values must be numbers"));
        values.iter().map(number).collect()
    }

    /// The study at each point: the file with its sets, and with the swept key set to each value.
    fn points(&self) -> Result<Vec<StudyFile>, String> {
        let parse = |sets: &[String]| StudyFile::parse(&self.text, &self.file, sets);
        match &self.sweep {
            None => Ok(vec![parse(&self.sets)?]),
            Some((key, values)) => {
                values.iter().map(|v| parse(&[self.sets.clone(), vec![format!("{key}={v}")]].concat())).collect()
            }
        }
    }
}

/// Which of the units this process computes: all, or every `count`-th from `index` (round robin, so that a
/// sweep's costly points are spread too).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    All,
    Shard { index: usize, count: usize },
}

impl Split {
    /// `--shard K/N`, `K` from 0 (as SLURM's `$SLURM_ARRAY_TASK_ID` with `--array=0-(N-1)`).
    pub fn parse(arg: &str) -> Result<Split, String> {
        let bad = || format!("--shard {arg}: give K/N with 0 <= K < N, e.g. --shard 0/4 (the first of four)");
        let (k, n) = arg.split_once('/').ok_or_else(bad)?;
        let (index, count) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Split::Shard { index, count })
    }

    pub fn takes(&self, unit: usize) -> bool {
        match *self {
            Split::All => true,
            Split::Shard { index, count } => unit % count == index,
        }
    }
}

/// The points of `job`, prepared, their files in `out`.
pub fn prepare<W: Work>(job: &Job, out: &Path, progress: bool) -> Result<Vec<W>, String> {
    let prepare = |p: &StudyFile| match p.axes.is_empty() || W::AXES {
        true => W::prepare(p, out, progress),
        false => Err(format!(
            "{}: [[sweep]] axes are read by `dhd sweep`; `dhd study {}` sweeps one key with --sweep KEY=V1,V2,...",
            p.file,
            W::KIND
        )),
    };
    job.points()?.iter().map(prepare).collect()
}

/// One study run whole in this process, its result not written (for studies whose units write no files).
pub fn alone<W: Work>(study: &StudyFile, progress: bool) -> Result<W::Output, String> {
    let work = W::prepare(study, Path::new(""), progress)?;
    let units = compute(std::slice::from_ref(&work), Split::All, progress)?;
    work.finish(units.into_iter().map(|u| u.1).collect())
}

/// The units `split` takes of all points' (numbered through the points in order), computed in parallel,
/// with a progress bar on stderr if `progress`.
pub fn compute<W: Work>(points: &[W], split: Split, progress: bool) -> Result<Vec<(usize, W::Unit)>, String> {
    use rayon::prelude::*;
    let mut todo = Vec::new();
    for (p, w) in points.iter().enumerate() {
        todo.extend((0..w.units()).map(|k| (p, k)));
    }
    let todo: Vec<(usize, usize, usize)> =
        todo.into_iter().enumerate().filter(|(g, _)| split.takes(*g)).map(|(g, (p, k))| (g, p, k)).collect();
    let bar = if progress && W::BAR {
        indicatif::ProgressBar::new(todo.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} units  {per_sec}  ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let done = todo
        .into_par_iter()
        .map(|(g, p, k)| {
            let unit = points[p].unit(k)?;
            bar.inc(1);
            Ok((g, unit))
        })
        .collect::<Result<Vec<_>, String>>();
    bar.finish_and_clear();
    done
}

/// Each point's result from all units (in any order; each exactly once).
pub fn assemble<W: Work>(points: &[W], mut units: Vec<(usize, W::Unit)>) -> Result<Vec<W::Output>, String> {
    units.sort_by_key(|u| u.0);
    let total: usize = points.iter().map(|w| w.units()).sum();
    if let Some((g, _)) = units.iter().enumerate().find(|(k, u)| u.0 != *k) {
        return Err(format!("the results lack unit {g} of {total} (or hold it twice): merge every shard once"));
    }
    if units.len() != total {
        return Err(format!("{} results for {total} units: merge every shard once", units.len()));
    }
    let mut units = units.into_iter().map(|u| u.1);
    points.iter().map(|w| w.finish(units.by_ref().take(w.units()).collect())).collect()
}

/// Each point's result of `job`, run whole in this process.
pub fn outputs<W: Work>(job: &Job, out: &Path, progress: bool) -> Result<Vec<W::Output>, String> {
    let points = prepare::<W>(job, out, progress)?;
    let units = compute(&points, Split::All, progress)?;
    assemble(&points, units)
}

/// Writes a job's result in `out` and returns what the command prints: the study's files and report, or for a
/// sweep each point's files in `out/K/`, the table and figure, and a line per point.
pub fn write<W: Work>(job: &Job, outputs: &[W::Output], out: &Path) -> Result<String, String> {
    match &job.sweep {
        None => {
            W::write(&outputs[0], out)?;
            Ok(format!("{}\n-> {}", W::report(&outputs[0]), out.display()))
        }
        Some((key, values)) => {
            let mut text = String::new();
            for (k, (v, o)) in values.iter().zip(outputs).enumerate() {
                W::write(o, &out.join(k.to_string()))?;
                text.push_str(&format!("{key} = {v}: {}\n", W::line(o)));
            }
            W::write_sweep(key, &job.values()?, outputs, out)?;
            Ok(format!("{text}-> {} (sweep.csv, sweep.png)", out.display()))
        }
    }
}

/// Runs `job` (all of it, or the shard `split` names) and writes its result, or the shard's partial result
/// `out/shard-K-of-N.json`, in `out`; returns what the command prints.
pub fn run<W: Work>(job: &Job, split: Split, out: &Path, progress: bool) -> Result<String, String> {
    let points = prepare::<W>(job, out, progress)?;
    let units = compute(&points, split, progress)?;
    match split {
        Split::All => write::<W>(job, &assemble(&points, units)?, out),
        Split::Shard { index, count } => {
            let total = points.iter().map(|w| w.units()).sum();
            let shard =
                Shard { dhd: env!("CARGO_PKG_VERSION").into(), job: job.clone(), shard: [index, count], total, units };
            let path = shard.write(out)?;
            Ok(format!("shard {index}/{count}: {} of {total} units -> {}", shard.units.len(), path.display()))
        }
    }
}

/// Runs `job` over MPI ranks: each computes its shard (rank `r` of `P`: `r/P`), rank 0 gathers all units (or
/// the first rank's error) and writes the result; returns what rank 0 prints (`None` on the others).
#[cfg(feature = "mpi")]
pub fn run_ranks<W: Work>(
    job: &Job,
    ranks: &super::ranks::Ranks,
    out: &Path,
    progress: bool,
) -> Result<Option<String>, String> {
    let root = ranks.rank() == 0;
    // an error here is the same on every rank (the same file, the same checks): all stop before gathering
    let points = prepare::<W>(job, out, progress && root)?;
    let split = Split::Shard { index: ranks.rank(), count: ranks.size() };
    let mine = compute(&points, split, progress && root);
    let bytes = serde_json::to_vec(&mine).map_err(|e| format!("rank {}: {e}", ranks.rank()))?;
    let Some(all) = ranks.gather(&bytes) else { return Ok(None) };
    let mut units = Vec::new();
    for (rank, bytes) in all.iter().enumerate() {
        let theirs: Result<Vec<(usize, W::Unit)>, String> =
            serde_json::from_slice(bytes).map_err(|e| format!("rank {rank}: its units did not arrive whole ({e})"))?;
        units.extend(theirs.map_err(|e| format!("rank {rank}: {e}"))?);
    }
    write::<W>(job, &assemble(&points, units)?, out).map(Some)
}

/// A shard's partial result (`shard-K-of-N.json`): the job, which shard, and its units with their numbers.
#[derive(Serialize, Deserialize)]
pub struct Shard<U> {
    pub dhd: String,
    pub job: Job,
    pub shard: [usize; 2],
    pub total: usize,
    pub units: Vec<(usize, U)>,
}

impl<U: Serialize> Shard<U> {
    fn write(&self, out: &Path) -> Result<PathBuf, String> {
        crate::io::prepare_dir(out).map_err(|e| format!("cannot write output: {e}"))?;
        let path = out.join(format!("shard-{}-of-{}.json", self.shard[0], self.shard[1]));
        let json = serde_json::to_string(self).map_err(|e| format!("{}: {e}", path.display()))?;
        crate::io::write_text(&path, &json).map_err(|e| e.to_string())?;
        Ok(path)
    }
}

/// The shard files among `inputs` (files, or folders whose `shard-*.json` are taken), read and checked to be
/// the shards of one job, each once and none missing; returns the job and all units, still as JSON.
pub fn read_shards(inputs: &[PathBuf]) -> Result<(Job, Vec<(usize, serde_json::Value)>), String> {
    let mut files = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let entries = std::fs::read_dir(input).map_err(|e| format!("{}: {e}", input.display()))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_name()
                        .and_then(|n| n.to_str())
                        .is_some_and(|n| n.starts_with("shard-") && n.ends_with(".json"))
                })
                .collect();
            if found.is_empty() {
                return Err(format!(
                    "{}: no shard-K-of-N.json here; give the --out folders of `dhd study ... --shard K/N`",
                    input.display()
                ));
            }
            found.sort();
            files.extend(found);
        } else {
            files.push(input.clone());
        }
    }
    let mut first: Option<(Job, usize, usize)> = None;
    let mut seen = Vec::new();
    let mut units = Vec::new();
    for f in &files {
        let name = f.display();
        let text = std::fs::read_to_string(f).map_err(|e| format!("{name}: cannot read: {e}"))?;
        let shard: Shard<serde_json::Value> =
            serde_json::from_str(&text).map_err(|e| format!("{name}: not a shard file of dhd ({e})"))?;
        let [index, count] = shard.shard;
        match &first {
            None => {
                seen = vec![false; count];
                first = Some((shard.job.clone(), count, shard.total));
            }
            Some((job, n, total)) => {
                if shard.job != *job {
                    return Err(format!(
                        "{name}: a shard of another study (file, sets or sweep differ from the first shard's)"
                    ));
                }
                if count != *n || shard.total != *total {
                    return Err(format!(
                        "{name}: shard {index}/{count} of a split into {n}: merge the shards of one split"
                    ));
                }
            }
        }
        if index >= count || std::mem::replace(&mut seen[index], true) {
            return Err(format!("{name}: shard {index}/{count} given twice"));
        }
        if shard.dhd != env!("CARGO_PKG_VERSION") {
            return Err(format!(
                "{name}: written by dhd {}, this is {}: merge with the version that ran the shards",
                shard.dhd,
                env!("CARGO_PKG_VERSION")
            ));
        }
        units.extend(shard.units);
    }
    let (job, count, _) = first.ok_or("merge: give the shard files or their folders")?;
    let missing: Vec<String> = (0..count).filter(|&k| !seen[k]).map(|k| format!("{k}/{count}")).collect();
    if !missing.is_empty() {
        return Err(format!(
            "merge: shards {} missing: run `dhd study {} ... --shard K/N` for them",
            missing.join(", "),
            job.kind
        ));
    }
    Ok((job, units))
}

/// Finishes and writes a merged job of kind `W` from its shards' units; returns what the command prints.
pub fn merge<W: Work>(job: &Job, units: Vec<(usize, serde_json::Value)>, out: &Path) -> Result<String, String> {
    let points = prepare::<W>(job, out, false)?;
    let units = units
        .into_iter()
        .map(|(g, v)| serde_json::from_value(v).map(|u| (g, u)).map_err(|e| format!("merge: unit {g}: {e}")))
        .collect::<Result<Vec<_>, String>>()?;
    write::<W>(job, &assemble(&points, units)?, out)
}
