//! `bodies.csv`: the bodies, one row per body per frame: centre of mass, orientation (the rotation from the
//! body's principal axes to the lab, `x, y, z, w`), velocity of the centre of mass and angular velocity of
//! the frame (a distance joint's members spin on their own: `trajectory.xyz`), lab frame, SI units.

use super::{at, create, Result};
use dhd_core::system::System;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const HEADER: &str = "step,time,body,members,x,y,z,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz";

pub struct BodiesWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

impl BodiesWriter {
    pub fn create(path: &Path) -> Result<Self> {
        let mut out = create(path)?;
        at(path, writeln!(out, "{HEADER}"))?;
        Ok(BodiesWriter { path: path.to_path_buf(), out })
    }

    /// Continues an existing file from byte `len` (resume).
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        Ok(BodiesWriter { path: path.to_path_buf(), out: super::append_at(path, len)? })
    }

    pub fn write_frame(&mut self, system: &System) -> Result<()> {
        let s = &system.state;
        let mut b = String::new();
        for (k, (_, body)) in system.kinematics.bodies().enumerate() {
            let (v, w) = body.velocity(s);
            let (x, q) = (body.centre, body.orientation.quaternion());
            b.push_str(&format!(
                "{},{:e},{k},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
                s.step,
                s.time,
                body.members.len(),
                x.x,
                x.y,
                x.z,
                q.i,
                q.j,
                q.k,
                q.w,
                v.x,
                v.y,
                v.z,
                w.x,
                w.y,
                w.z
            ));
        }
        at(&self.path, self.out.write_all(b.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
}

impl super::Output for BodiesWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        self.write_frame(f.system)
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
