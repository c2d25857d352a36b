//! `observables.csv`: scalar time series, one row per frame.

use super::{at, create, Result};
use dhd_core::system::{System, K_B};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const HEADER: &str = "step,time,kinetic_translational,kinetic_rotational,temperature_kinetic,\
temperature_translational,temperature_rotational,com_x,com_y,com_z,com_vx,com_vy,com_vz";

/// Units of the columns of [`HEADER`], in order.
pub const UNITS: &str = "1,s,J,J,K,K,K,m,m,m,m/s,m/s,m/s";

pub struct ObservablesWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

/// The observables of one frame, in the order of [`HEADER`] after step and time.
pub fn observe(system: &System) -> [f64; 11] {
    let (et, er) = system.kinetic_energy();
    let n = system.free_count().max(1) as f64;
    let t_tr = 2.0 * et / (3.0 * n * K_B);
    let t_rot = 2.0 * er / (3.0 * n * K_B);
    let mut mass = 0.0;
    let mut com = nalgebra::Vector3::zeros();
    let mut mom = nalgebra::Vector3::zeros();
    for (i, p) in system.particles.iter().enumerate() {
        let m = p.mass();
        mass += m;
        com += system.state.positions[i] * m;
        mom += system.state.translational(i) * m;
    }
    com /= mass;
    mom /= mass;
    [et, er, 0.5 * (t_tr + t_rot), t_tr, t_rot, com.x, com.y, com.z, mom.x, mom.y, mom.z]
}

impl ObservablesWriter {
    pub fn create(path: &Path) -> Result<Self> {
        let mut out = create(path)?;
        at(path, writeln!(out, "{HEADER}"))?;
        Ok(ObservablesWriter { path: path.to_path_buf(), out })
    }

    /// Continues an existing file from byte `len` (resume).
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        Ok(ObservablesWriter { path: path.to_path_buf(), out: super::append_at(path, len)? })
    }

    pub fn write_frame(&mut self, system: &System) -> Result<()> {
        let mut line = format!("{},{:e}", system.state.step, system.state.time);
        for v in observe(system) {
            line.push_str(&format!(",{v:e}"));
        }
        line.push('\n');
        at(&self.path, self.out.write_all(line.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
}

impl super::Output for ObservablesWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        self.write_frame(f.system)
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
