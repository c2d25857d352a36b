//! Extended XYZ trajectory (OVITO, ASE, VMD-readable). Numbers use Rust's shortest round-trip
//! formatting, so every f64 reads back bit for bit.

use super::{at, create, Result};
use dhd_core::system::System;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The per-atom columns, in order.
pub const PROPERTIES: &str = "species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:orientation:R:4:force:R:3:contact:R:3";

pub struct XyzWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

impl XyzWriter {
    pub fn create(path: &Path) -> Result<Self> {
        Ok(XyzWriter { path: path.to_path_buf(), out: create(path)? })
    }

    /// Continues an existing file from byte `len` (resume).
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        Ok(XyzWriter { path: path.to_path_buf(), out: super::append_at(path, len)? })
    }

    /// One frame: positions (m), radii (m), velocities (m/s), angular velocities (rad/s), orientation
    /// quaternions (x, y, z, w), the total non-hydrodynamic force `qp` (N) and the total contact force
    /// per particle (N, 3 per particle). Flushed before returning.
    /// With `stresslet` (6N: `xx, yy, zz, xy, xz, yz`, N m) a column `stresslet:R:6` follows; with rigid
    /// bodies, a column `body:I:1` (the body's index in `bodies.csv`, -1 for a sphere of no body).
    pub fn write_frame(
        &mut self,
        system: &System,
        qp: &[f64],
        contact: &[f64],
        stresslet: Option<&[f64]>,
    ) -> Result<()> {
        let s = &system.state;
        let bodies = system.kinematics.has_bodies();
        let mut b = String::with_capacity(200 * (system.len() + 1));
        use std::fmt::Write as _;
        let _ = writeln!(b, "{}", system.len());
        let _ = writeln!(
            b,
            "Time={:e} Step={} pbc=\"F F F\" Properties={PROPERTIES}{}{} units=\"SI: m, m/s, rad/s, N{}\"",
            s.time,
            s.step,
            if stresslet.is_some() { ":stresslet:R:6" } else { "" },
            if bodies { ":body:I:1" } else { "" },
            if stresslet.is_some() { ", N m" } else { "" }
        );
        for i in 0..system.len() {
            let x = s.positions[i];
            let q = s.orientations[i].coords;
            let u = &s.velocity[6 * i..6 * i + 6];
            let f = &qp[6 * i..6 * i + 3];
            let _ =
                writeln!(
                b,
                "P {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e}",
                x[0], x[1], x[2], system.particles[i].radius, u[0], u[1], u[2], u[3], u[4], u[5],
                q[0], q[1], q[2], q[3], f[0], f[1], f[2], contact[3 * i], contact[3 * i + 1], contact[3 * i + 2]
            );
            if let Some(st) = stresslet {
                b.pop(); // the newline
                for v in &st[6 * i..6 * i + 6] {
                    let _ = write!(b, " {v:e}");
                }
                b.push('\n');
            }
            if bodies {
                b.pop();
                let body = system.kinematics.body_of(i).map_or(-1, |k| k as i64);
                let _ = writeln!(b, " {body}");
            }
        }
        at(&self.path, self.out.write_all(b.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
}

impl super::Output for XyzWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        self.write_frame(f.system, f.forces, f.contact_force, f.stresslets)
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
