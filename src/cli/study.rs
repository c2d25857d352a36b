//! `dhd study` and `dhd sweep`: many runs of one scene, over threads, shards or MPI ranks (docs/studies.md).

use dhd::runner;
use std::io::IsTerminal;
use std::path::Path;

pub fn run<W: dhd::study::work::Work>(
    path: &Path,
    out: &Path,
    sets: &[String],
    sweep: Option<&str>,
    shard: Option<&str>,
) -> Result<(), String> {
    use dhd::study::work::{self, Split};
    let job = work::Job::load(W::KIND, path, sets, sweep)?;
    let split = shard.map(Split::parse).transpose()?.unwrap_or(Split::All);
    let progress = std::io::stderr().is_terminal();
    let plan = || -> Result<(), String> {
        if sweep.is_none() {
            for line in runner::plan(&dhd::study::StudyFile::load(path, sets)?.scene) {
                eprintln!("dhd: {line}");
            }
        }
        Ok(())
    };
    #[cfg(feature = "mpi")]
    if let Some(ranks) = dhd::study::ranks::Ranks::init().filter(|r| r.size() > 1) {
        if split != Split::All {
            return Err(format!(
                "--shard {}: under mpirun the ranks are the shards; drop --shard",
                shard.unwrap_or("")
            ));
        }
        if ranks.rank() == 0 {
            plan()?;
        }
        if let Some(text) = work::run_ranks::<W>(&job, &ranks, out, progress)? {
            println!("{text} ({} ranks)", ranks.size());
        }
        return Ok(());
    }
    plan()?;
    println!("{}", work::run::<W>(&job, split, out, progress)?);
    Ok(())
}
