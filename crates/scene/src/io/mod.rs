//! Output files at the edge of the program: extended XYZ trajectories, observables CSV, contacts, H5MD,
//! checkpoints. Every writer flushes each frame, so a killed run keeps all frames written before.
//!
//! A run hands each frame to its outputs through [`Output`]: a new file format is a new writer that
//! implements it, not an edit of the run loop.

pub mod bodies;
pub mod checkpoint;
pub mod clusters;
pub mod contacts;
pub mod events;
#[cfg(feature = "hdf5")]
pub mod h5md;
pub mod observables;
pub mod xyz;

use dhd_core::contact::ContactRecord;
use dhd_core::system::System;
use std::fs::{self, File};
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// An I/O failure, with the path involved.
#[derive(Debug)]
pub struct OutputError {
    pub path: PathBuf,
    pub error: std::io::Error,
}

impl std::fmt::Display for OutputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let hint = match self.error.raw_os_error() {
            Some(28) => "the disk is full: free space or choose another --out",
            Some(13) | Some(30) => "permission denied or read-only: choose a writable --out",
            _ => "check that the folder exists and is writable",
        };
        write!(f, "{}: {} ({hint})", self.path.display(), self.error)
    }
}

impl std::error::Error for OutputError {}

impl OutputError {
    /// A failure that is not an operating-system one (e.g. from the HDF5 library), with its path.
    pub fn other(path: &Path, message: String) -> Self {
        OutputError { path: path.to_path_buf(), error: std::io::Error::other(message) }
    }
}

/// What one output frame holds, computed once by the run and handed to every [`Output`].
pub struct Frame<'a> {
    pub system: &'a System,
    /// Total non-hydrodynamic generalised force on every sphere, 6N (N, N m).
    pub forces: &'a [f64],
    /// The contacts of this frame (empty without a contact model).
    pub contacts: &'a [ContactRecord],
    /// Total contact force per sphere, 3N (N).
    pub contact_force: &'a [f64],
    /// The particles' stresslets, `(xx, yy, zz, xy, xz, yz)` per sphere (6N, N m), for models that carry them
    /// (`stokesian`, docs/physics.md §2.3).
    pub stresslets: Option<&'a [f64]>,
    /// The particle stress the suspension's observables sum (same layout): with `kT > 0` Brady's split, the
    /// stresslets of the noise-free velocities plus [`brownian`](Self::brownian); otherwise the stresslets.
    pub stress: Option<&'a [f64]>,
    /// The Brownian stresslets `-kT div (R_SU R_FU^-1)` (same layout, one random finite difference), with
    /// `kT > 0` (docs/physics.md §12).
    pub brownian: Option<&'a [f64]>,
    /// Every sticky merge of the run so far (since the start or the resume), in order.
    pub merges: &'a [dhd_core::merge::Merge],
}

/// One output of a run (a trajectory, a time series, a figure), fed every frame.
pub trait Output {
    /// Writes one frame; flushed before returning, so a killed run keeps it.
    fn write(&mut self, frame: &Frame) -> Result<()>;
    /// Whether it writes the suspension's stress ([`Frame::stress`], [`Frame::brownian`]), which costs a
    /// frame three hydrodynamic updates with `kT > 0`.
    fn uses_stress(&self) -> bool {
        false
    }
    /// Called once after the last frame (e.g. to draw a figure). Nothing by default.
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
    /// The file this output appends to, whose length a checkpoint records so that a resume can cut it
    /// back to the checkpointed frame. `None` for outputs that resume by other means (H5MD counts frames).
    fn appends_to(&self) -> Option<&Path> {
        None
    }
}

pub type Result<T> = std::result::Result<T, OutputError>;

/// Wraps an `io::Error` with its path.
pub fn at<T>(path: &Path, r: std::io::Result<T>) -> Result<T> {
    r.map_err(|error| OutputError { path: path.to_path_buf(), error })
}

/// Creates the output folder (and parents) and checks that it can be written.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    at(dir, fs::create_dir_all(dir))?;
    let probe = dir.join(".dhd-write-test");
    at(&probe, fs::write(&probe, b"ok"))?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

/// Opens `path` for appending after truncating it to `len` bytes (resuming a run).
pub fn append_at(path: &Path, len: u64) -> Result<BufWriter<File>> {
    let f = at(path, fs::OpenOptions::new().write(true).open(path))?;
    at(path, f.set_len(len))?;
    drop(f);
    Ok(BufWriter::new(at(path, fs::OpenOptions::new().append(true).open(path))?))
}

/// Current length of a file in bytes (0 if absent).
pub fn length(path: &Path) -> u64 {
    fs::metadata(path).map(|m| m.len()).unwrap_or(0)
}

/// A buffered file created (truncated) at `path`.
pub fn create(path: &Path) -> Result<BufWriter<File>> {
    Ok(BufWriter::new(at(path, File::create(path))?))
}

/// Writes `text` to `path` in one go.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    at(path, fs::write(path, text))
}
