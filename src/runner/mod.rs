//! Running a scene to its output folder: the loop that steps a [`Simulation`], hands frames to the
//! [`Output`]s and writes checkpoints ([`Checkpointer`]); the plan and memory check it runs before.

mod cell;
mod checkpointer;
pub mod dlvo;
pub mod outputs;
mod paths;
mod plan;
mod snapshots;

pub use crate::planner::needs::{available_memory, check_memory, matrix_bytes};
pub use checkpointer::Checkpointer;
pub use plan::plan;

use crate::contact::Contact;
use crate::io::checkpoint;
use crate::io::{self, Frame, Output};
use crate::scene::Scene;
use crate::simulation::{Simulation, StepFailure};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
use std::time::Instant;

/// What ended a run.
#[derive(Debug)]
pub enum RunError {
    Output(io::OutputError),
    /// The run stopped on a numerical failure; every frame before it is on disk.
    Step {
        failure: StepFailure,
        frames: u64,
    },
    /// SIGINT or SIGTERM: the step finished, outputs flushed, a checkpoint written.
    Interrupted {
        step: u64,
    },
    /// `--resume` could not continue.
    Resume(String),
    /// The H5MD file could not be written.
    Hdf5(String),
}

/// Set by the SIGINT/SIGTERM handler; the run loop stops cleanly after the current step.
pub static INTERRUPTED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Output(e) => write!(f, "cannot write output: {e}"),
            RunError::Step { failure, frames } => {
                write!(f, "run stopped at {failure} ({frames} frames kept on disk; last good state in checkpoint-failed.json)")
            }
            RunError::Interrupted { step } => write!(
                f,
                "interrupted after step {step}; outputs flushed and checkpoint.json written: continue with the same command plus --resume"
            ),
            RunError::Resume(m) => write!(f, "cannot resume: {m}"),
            RunError::Hdf5(m) => write!(f, "cannot write H5MD output: {m}"),
        }
    }
}

impl From<io::OutputError> for RunError {
    fn from(e: io::OutputError) -> Self {
        RunError::Output(e)
    }
}

/// Summary of a finished run.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub steps: u64,
    pub frames: u64,
    pub wall_seconds: f64,
}

/// Runs `scene`, writing its outputs ([`outputs::open`]), `scene.resolved.toml` and `run.json` into `out`,
/// with checkpoints as the scene asks. `progress` shows a progress bar on stderr; `resume` continues from
/// `out/checkpoint.json`.
pub fn run(scene: &Scene, scene_path: &Path, out: &Path, progress: bool, resume: bool) -> Result<RunSummary, RunError> {
    io::prepare_dir(out)?;
    let resolved = scene.to_toml();
    let scene_hash = checkpoint::hash(&resolved);
    let spec = &scene.integrator;
    let mut sim = scene.simulation();
    let checkpointer = Checkpointer::new(out, scene_hash.clone());
    let ck = if resume {
        Some(checkpointer.resume(&mut sim)?)
    } else {
        io::write_text(&out.join("scene.resolved.toml"), &resolved)?;
        None
    };
    let mut outputs = outputs::open(scene, &sim, out, &resolved, ck.as_ref())?;
    let mut frames = ck.as_ref().map_or(0, |c| c.frames);
    if ck.is_none() {
        write_frame(&mut sim, &mut outputs)?;
        frames += 1;
    }

    let bar = if progress { ProgressBar::new(spec.steps) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps  {per_sec}  ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let start = Instant::now();
    let mut watch = cell::CellWatch::new(scene);
    let mut failure = None;
    let mut interrupted = None;
    for step in sim.system.state.step + 1..=spec.steps {
        if let Err(f) = sim.step() {
            failure = Some(f);
            break;
        }
        if let Some(w) = &mut watch {
            for line in w.check(&sim) {
                bar.suspend(|| eprintln!("note: {line}"));
            }
        }
        if step % scene.output.every == 0 || step == spec.steps {
            write_frame(&mut sim, &mut outputs)?;
            frames += 1;
        }
        let every = scene.output.checkpoint_every;
        if every > 0 && step % every == 0 {
            checkpointer.save(&sim, frames, &outputs, "checkpoint.json")?;
        }
        if INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst) {
            checkpointer.save(&sim, frames, &outputs, "checkpoint.json")?;
            interrupted = Some(step);
            break;
        }
        if step % 64 == 0 {
            bar.set_position(step);
        }
    }
    if failure.is_some() {
        checkpointer.save(&sim, frames, &outputs, "checkpoint-failed.json")?;
    }
    bar.finish_and_clear();
    for o in outputs.iter_mut() {
        o.finish()?;
    }
    let wall = start.elapsed().as_secs_f64();
    let done = sim.system.state.step;
    let status = match (&failure, interrupted) {
        (Some(f), _) => format!("failed: {f}"),
        (None, Some(s)) => format!("interrupted after step {s}"),
        (None, None) => "completed".to_string(),
    };
    let krylov = sim.hydro.matrix_free_state().map(|mf| mf.take_iterations());
    if let Some(it) = krylov.filter(|it| it.unconverged > 0) {
        eprintln!(
            "warning: {} of {} Krylov solves stopped short of their tolerance at {} iterations (run.json, krylov): \
             raise hydrodynamics.tolerance or noise_tolerance, or use hydrodynamics.solver = \"dense\"",
            it.unconverged, it.solves, it.most
        );
    }
    let info = serde_json::json!({
        "program": "dhd",
        "version": env!("CARGO_PKG_VERSION"),
        "scene": scene_path.display().to_string(),
        "resolved_scene": "scene.resolved.toml",
        "scene_hash": scene_hash,
        "command": std::env::args().collect::<Vec<_>>(),
        "resumed_from_step": ck.as_ref().map(|c| c.step),
        "seed": spec.seed,
        "threads": rayon::current_num_threads(),
        "particles": scene.particles.len(),
        "model": scene.hydrodynamics.model,
        "scheme": spec.scheme,
        "dt": spec.dt,
        "steps_requested": spec.steps,
        "steps_done": done,
        "frames": frames,
        "wall_time_s": wall,
        "steps_per_second": done as f64 / wall.max(1e-12),
        "substeps": sim.substeps,
        "krylov": krylov.map(|it| {
            let pairs = sim.hydro.matrix_free_state().map(|mf| mf.near_pairs());
            serde_json::json!({"products": it.products, "solves": it.solves, "unconverged": it.unconverged,
                "most_iterations": it.most, "near_field_pairs_at_end": pairs})
        }),
        "hydrodynamic_updates_within_steps": sim.refreshes,
        "status": status,
        "collector_events": watch.map(|w| w.exits),
        "plan": scene.plan,
    });
    io::write_text(&out.join("run.json"), &serde_json::to_string_pretty(&info).expect("json"))?;
    match (failure, interrupted) {
        (Some(failure), _) => Err(RunError::Step { failure, frames }),
        (None, Some(step)) => Err(RunError::Interrupted { step }),
        (None, None) => Ok(RunSummary { steps: done, frames, wall_seconds: wall }),
    }
}

/// One frame to every output: the forces and contacts of the current state, computed once.
fn write_frame(sim: &mut Simulation, outputs: &mut [Box<dyn Output>]) -> Result<(), RunError> {
    let forces = sim.forces_now().to_vec();
    let contacts = sim.force::<Contact>().map(|c| c.contacts(&sim.system)).unwrap_or_default();
    let contact_force = crate::contact::per_particle(sim.system.len(), &contacts);
    let stresslets = stresslet_tensors(sim);
    let split = if outputs.iter().any(|o| o.uses_stress()) { brownian_split(sim) } else { None };
    let frame = Frame {
        system: &sim.system,
        forces: &forces,
        contacts: &contacts,
        contact_force: &contact_force,
        stresslets: stresslets.as_deref(),
        stress: split.as_ref().map(|s| &s.0[..]).or(stresslets.as_deref()),
        brownian: split.as_ref().map(|s| &s.1[..]),
        merges: &sim.merges,
    };
    for o in outputs.iter_mut() {
        o.write(&frame)?;
    }
    Ok(())
}

/// Per-sphere stresslets (5N) as tensor components `(xx, yy, zz, xy, xz, yz)` (6N).
fn tensors(s: &[f64]) -> Vec<f64> {
    s.chunks(5)
        .flat_map(|v| {
            let t = crate::hydro::stresslet::to_tensor(v);
            [t[(0, 0)], t[(1, 1)], t[(2, 2)], t[(0, 1)], t[(0, 2)], t[(1, 2)]]
        })
        .collect()
}

/// Brady's split of the particle stress with `kT > 0` ([`Simulation::brownian_split`]), as tensor components
/// per sphere (6N each): the total (noise-free hydrodynamic plus Brownian) and the Brownian part. NaN where
/// the hydrodynamics cannot be formed, as [`stresslet_tensors`].
pub fn brownian_split(sim: &mut Simulation) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = sim.system.len();
    let (mut h, mut b) = (vec![0.0; 5 * n], vec![0.0; 5 * n]);
    match sim.brownian_split(&mut h, &mut b) {
        Ok(false) => None,
        Ok(true) => {
            h.iter_mut().zip(&b).for_each(|(h, b)| *h += b);
            Some((tensors(&h), tensors(&b)))
        }
        Err(_) => Some((vec![f64::NAN; 6 * n], vec![f64::NAN; 6 * n])),
    }
}

/// The particles' stresslets as tensor components `(xx, yy, zz, xy, xz, yz)` per sphere (6N, N m), for models
/// that carry them (`stokesian`). Where the hydrodynamics cannot be formed they are NaN: the next step
/// reports the failure with its step and particle, and this frame is still written.
pub fn stresslet_tensors(sim: &mut Simulation) -> Option<Vec<f64>> {
    let n = sim.system.len();
    let mut s = vec![0.0; 5 * n];
    match sim.stresslets(&mut s) {
        Ok(false) => None,
        Ok(true) => Some(tensors(&s)),
        Err(_) => Some(vec![f64::NAN; 6 * n]),
    }
}
