//! `clusters.csv`: the cluster-size distribution of an aggregating suspension per frame (docs/physics.md
//! §9): the number of clusters (rigid bodies and free spheres that move), the largest, the number-average
//! size `sum n / clusters` and the weight-average size `sum n^2 / sum n`, in spheres.

use super::{at, create, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

pub const HEADER: &str = "step,time,clusters,largest,number_average,weight_average";

pub struct ClustersWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

impl ClustersWriter {
    pub fn create(path: &Path) -> Result<Self> {
        let mut out = create(path)?;
        at(path, writeln!(out, "{HEADER}"))?;
        Ok(ClustersWriter { path: path.to_path_buf(), out })
    }

    /// Continues an existing file from byte `len` (resume).
    pub fn resume(path: &Path, len: u64) -> Result<Self> {
        Ok(ClustersWriter { path: path.to_path_buf(), out: super::append_at(path, len)? })
    }
}

impl super::Output for ClustersWriter {
    fn write(&mut self, f: &super::Frame) -> Result<()> {
        let kin = &f.system.kinematics;
        let sizes: Vec<usize> =
            kin.bodies().map(|(_, b)| b.members.len()).chain(kin.free_spheres().map(|_| 1)).collect();
        let total: usize = sizes.iter().sum();
        let squares: usize = sizes.iter().map(|n| n * n).sum();
        let s = &f.system.state;
        let line = format!(
            "{},{:e},{},{},{:e},{:e}\n",
            s.step,
            s.time,
            sizes.len(),
            sizes.iter().max().copied().unwrap_or(0),
            total as f64 / sizes.len().max(1) as f64,
            squares as f64 / total.max(1) as f64
        );
        at(&self.path, self.out.write_all(line.as_bytes()))?;
        at(&self.path, self.out.flush())
    }
    fn appends_to(&self) -> Option<&Path> {
        Some(&self.path)
    }
}
