//! `dhd.run`: a scene run to an output folder by the command line's own runner, so the folder holds exactly
//! what `dhd run` writes (docs/outputs.md).

use crate::scene::Scene;
use crate::SimulationError;
use dhd::runner::{self, RunError, INTERRUPTED};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Duration;

/// Runs `scene` into `out` (created if missing) and returns `{"steps", "frames", "wall_seconds"}`. The run
/// goes on a thread of its own without the GIL; Ctrl-C finishes the step, flushes the outputs, writes
/// `checkpoint.json` and raises `KeyboardInterrupt` (continue with `resume=True`). `progress`: a progress bar
/// on stderr (default: when stderr is a terminal). Scene warnings go to Python's `warnings`.
#[pyfunction]
#[pyo3(signature = (scene, out, resume = false, progress = None))]
pub fn run<'py>(
    py: Python<'py>,
    scene: &Scene,
    out: PathBuf,
    resume: bool,
    progress: Option<bool>,
) -> PyResult<Bound<'py, PyDict>> {
    scene.fits_in_memory()?;
    let warn = py.import("warnings")?;
    for w in scene.scene.warnings() {
        warn.call_method1("warn", (w,))?;
    }
    let progress = progress.unwrap_or_else(|| std::io::stderr().is_terminal());
    let path = PathBuf::from(&scene.source);
    let (result, interrupt) = py.detach(|| {
        INTERRUPTED.store(false, Ordering::SeqCst);
        std::thread::scope(|s| {
            let h = s.spawn(|| runner::run(&scene.scene, &path, &out, progress, resume));
            let mut interrupt = None;
            while !h.is_finished() {
                std::thread::sleep(Duration::from_millis(20));
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        INTERRUPTED.store(true, Ordering::SeqCst);
                        interrupt = Some(e);
                    }
                }
            }
            (h.join(), interrupt)
        })
    });
    INTERRUPTED.store(false, Ordering::SeqCst);
    let result = result.map_err(|_| SimulationError::new_err("the run panicked (a bug: please report it)"))?;
    match (result, interrupt) {
        (Ok(s), None) => {
            let d = PyDict::new(py);
            d.set_item("steps", s.steps)?;
            d.set_item("frames", s.frames)?;
            d.set_item("wall_seconds", s.wall_seconds)?;
            Ok(d)
        }
        (Err(RunError::Interrupted { .. }), Some(e)) | (Ok(_), Some(e)) => Err(e),
        (Err(e @ RunError::Output(_)), _) => Err(PyOSError::new_err(e.to_string())),
        (Err(e), _) => Err(SimulationError::new_err(e.to_string())),
    }
}
