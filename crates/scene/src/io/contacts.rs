//! `contacts.csv`: the contact network, one row per active contact per frame (for force-chain pictures).
//! `j = -1` marks a wall contact, with the wall's index in `wall`.

use super::{at, create, Result};
use dhd_core::contact::ContactRecord;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const HEADER: &str = "step,time,i,j,wall,overlap,normal_force,tangential_x,tangential_y,tangential_z";

pub struct ContactsWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

impl ContactsWriter {
    pub fn create(path: &Path) -> Result<Self> {
        let mut out = create(path)?;
        at(path, writeln!(out, "{HEADER}"))?;
        Ok(ContactsWriter { path: path.to_path_buf(), out })
    }

    /// Continues an existing file from byte `len` (resume).
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        Ok(ContactsWriter { path: path.to_path_buf(), out: super::append_at(path, len)? })
    }

    pub fn write_frame(&mut self, step: u64, time: f64, contacts: &[ContactRecord]) -> Result<()> {
        let mut b = String::new();
        for c in contacts {
            let (j, w) = match c.j {
                Some(j) => (j as i64, -1i64),
                None => (-1, c.wall as i64),
            };
            let t = c.tangential;
            b.push_str(&format!(
                "{step},{time:e},{},{j},{w},{:e},{:e},{:e},{:e},{:e}\n",
                c.i, c.overlap, c.normal, t.x, t.y, t.z
            ));
        }
        at(&self.path, self.out.write_all(b.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
}

impl super::Output for ContactsWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        self.write_frame(f.system.state.step, f.system.state.time, f.contacts)
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
