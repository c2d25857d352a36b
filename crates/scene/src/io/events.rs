//! `events.csv`: the sticky merges of a run, one row each (docs/physics.md §9): the step and time, the
//! bodies of the touching pair before (`-1`: a free sphere) and the new body after, as `bodies.csv`
//! numbers them, the members of the new body, the touching spheres and the kinetic energy lost (J).

use super::{at, create, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const HEADER: &str = "step,time,body_a,body_b,new_body,members,i,j,energy_lost";

pub struct EventsWriter {
    path: PathBuf,
    out: BufWriter<File>,
    /// Merges of the run written so far.
    written: usize,
}

impl EventsWriter {
    pub fn create(path: &Path) -> Result<Self> {
        let mut out = create(path)?;
        at(path, writeln!(out, "{HEADER}"))?;
        Ok(EventsWriter { path: path.to_path_buf(), out, written: 0 })
    }

    /// Continues an existing file from byte `len` (resume: the run's merges start again from none).
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        Ok(EventsWriter { path: path.to_path_buf(), out: super::append_at(path, len)?, written: 0 })
    }
}

impl super::Output for EventsWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        let mut b = String::new();
        for m in &f.merges[self.written.min(f.merges.len())..] {
            let id = |b: Option<usize>| b.map_or(-1, |b| b as i64);
            b.push_str(&format!(
                "{},{:e},{},{},{},{},{},{},{:e}\n",
                m.step,
                m.time,
                id(m.bodies.0),
                id(m.bodies.1),
                m.new_body,
                m.members,
                m.spheres.0,
                m.spheres.1,
                m.energy_lost
            ));
        }
        self.written = f.merges.len();
        at(&self.path, self.out.write_all(b.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
