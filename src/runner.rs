//! Running a scene to its output folder: the glue between a [`Scene`] and the writers in `io`.

use crate::hydro::stokes;
use crate::hydro::{Hydrodynamics, Model};
use crate::io::checkpoint::{self, Checkpoint};
use crate::io::{self, contacts::ContactsWriter, observables::ObservablesWriter, xyz::XyzWriter};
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

/// What the scene needs and what is skipped (printed before a run: "model no more than a scene needs").
pub fn plan(scene: &Scene) -> Vec<String> {
    let n = scene.particles.len();
    let mut p = vec![format!(
        "{n} particles, hydrodynamics `{}`, scheme `{}`, dt = {:e} s, {} steps",
        scene.hydrodynamics.model, scene.integrator.scheme, scene.integrator.dt, scene.integrator.steps
    )];
    let model = scene.model();
    if model.near_field() {
        p.push(format!(
            "near field: exact two-sphere corrections for gaps 2h/(a_i + a_j) < {} (roughness {})",
            scene.hydrodynamics.lubrication_cutoff, scene.hydrodynamics.roughness
        ));
    }
    if model == Model::Lubrication {
        p.push("lubrication: pairwise-additive resistance, no many-body far field (an approximation)".into());
    }
    let mb = matrix_bytes(scene) as f64 / 1e6;
    match model {
        Model::None => p.push("no fluid: dry granular matter, no drag".into()),
        Model::FreeDraining => p.push("free-draining: diagonal resistance, no dense linear algebra".into()),
        Model::Lubrication => {
            p.push(format!("dense {0} x {0} resistance, no mobility inversion ({mb:.1} MB of matrices)", 6 * n))
        }
        Model::Rpy => p.push(format!(
            "rpy: dense {0} x {0} mobility, Cholesky of M each step, no inverse and no factor of R ({mb:.1} MB of matrices)",
            6 * n
        )),
        Model::RpyLubrication => p.push(format!(
            "rpy+lubrication: dense {0} x {0} mobility, Cholesky + SPD inverse + near field each step ({mb:.1} MB of matrices)",
            6 * n
        )),
    }
    let fixed = scene.particles.iter().filter(|q| q.fixed).count();
    if fixed > 0 && Hydrodynamics::dense_matrices(model, false, false) > 0 {
        p.push(format!(
            "{fixed} fixed spheres: R of all spheres is formed, reduced to the {} free ones and factored (it sets the flow they see)",
            n - fixed
        ));
    }
    let scheme = scene.integrator.scheme.build();
    if scene.fluid.temperature == 0.0 {
        p.push("temperature = 0: no Brownian force, no factor of R".into());
    } else if model.near_field() {
        match scheme.drift_method() {
            None => p.push("drift kT div M (docs/physics.md §5.5): none needed (the scheme resolves tau)".into()),
            Some(m) if scene.integrator.drift_correction => {
                p.push(format!("drift kT div M (docs/physics.md §5.5): {}", m.description))
            }
            Some(_) => p.push(
                "drift correction OFF (integrator.drift_correction = false): the equilibrium is wrong once dt > tau"
                    .into(),
            ),
        }
    }
    let sys = scene.system();
    let (tau, tau_min) = (stokes::tau(&sys), stokes::tau_min(&sys));
    let dt = scene.integrator.dt;
    p.push(format!(
        "dt / tau = {:.3e} (tau = {tau:e} s, translational relaxation of the fastest sphere); dt / tau_min = {:.3e} \
         (tau_min = {tau_min:e} s, its rotational relaxation)",
        dt / tau,
        dt / tau_min
    ));
    p
}

/// Bytes of the dense matrices a scene allocates, before allocating them: the hydrodynamics' own
/// ([`Hydrodynamics::dense_matrices`]), the copies a drift correction keeps ([`crate::integrate::DriftMethod`]) and the
/// scheme's own (the exponential scheme's eigenvectors).
pub fn matrix_bytes(scene: &Scene) -> u64 {
    let model = scene.model();
    let n = 6 * scene.particles.len() as u64;
    let scheme = scene.integrator.scheme.build();
    let brownian = scene.fluid.temperature > 0.0;
    let fixed = scene.particles.iter().any(|p| p.fixed);
    let mut count = Hydrodynamics::dense_matrices(model, brownian || scheme.solves_with_resistance(), fixed);
    if model.near_field() && brownian && scene.integrator.drift_correction {
        if let Some(m) = scheme.drift_method() {
            count += m.copies as u64 * Hydrodynamics::dense_matrices(model, m.copies_factor_r, fixed);
        }
    }
    if Hydrodynamics::dense_matrices(model, false, false) > 0 {
        count += scheme.own_matrices() as u64;
    }
    count * 8 * n * n
}

/// Memory available to this process, bytes (Linux `MemAvailable`), if known.
pub fn available_memory() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb: u64 = info.lines().find(|l| l.starts_with("MemAvailable:"))?.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Refuses a scene whose matrices cannot fit in memory, before anything is allocated.
pub fn check_memory(scene: &Scene) -> Result<(), String> {
    let need = matrix_bytes(scene);
    match available_memory() {
        Some(avail) if need > avail => Err(format!(
            "{} particles with hydrodynamics.model = \"{}\" need {:.1} GB of dense matrices, but only {:.1} GB of memory \
             is available; use fewer particles or hydrodynamics.model = \"free-draining\"",
            scene.particles.len(),
            scene.hydrodynamics.model,
            need as f64 / 1e9,
            avail as f64 / 1e9
        )),
        _ => Ok(()),
    }
}

/// Runs `scene`, writing `trajectory.xyz`, `observables.csv`, `scene.resolved.toml` and `run.json`
/// into `out`. `progress` shows a progress bar on stderr.
pub fn run(scene: &Scene, scene_path: &Path, out: &Path, progress: bool, resume: bool) -> Result<RunSummary, RunError> {
    io::prepare_dir(out)?;
    let resolved = scene.to_toml();
    let scene_hash = checkpoint::hash(&resolved);
    let spec = &scene.integrator;
    let mut sim = scene.simulation();
    let files = ["trajectory.xyz", "observables.csv", "contacts.csv"];
    let ck = if resume {
        let ck = Checkpoint::read(&out.join("checkpoint.json")).map_err(RunError::Resume)?;
        if ck.scene_hash != scene_hash {
            return Err(RunError::Resume(format!(
                "{} was written by a different scene (hash {} here, {} there); resume with the same scene and --set options",
                out.join("checkpoint.json").display(),
                scene_hash,
                ck.scene_hash
            )));
        }
        sim.system.state = ck.state();
        sim.noise
            .seek(ck.noise_position.parse().map_err(|_| RunError::Resume("bad noise position in checkpoint".into()))?);
        sim.substeps = ck.substeps;
        sim.refreshes = ck.refreshes;
        Some(ck)
    } else {
        io::write_text(&out.join("scene.resolved.toml"), &resolved)?;
        None
    };
    let len_of =
        |name: &str| ck.as_ref().and_then(|c| c.file_lengths.iter().find(|f| f.0 == name).map(|f| f.1)).unwrap_or(0);
    let (mut xyz, mut obs) = match &ck {
        Some(_) => (
            XyzWriter::resume(&out.join(files[0]), len_of(files[0]))?,
            ObservablesWriter::resume(&out.join(files[1]), len_of(files[1]))?,
        ),
        None => (XyzWriter::create(&out.join(files[0]))?, ObservablesWriter::create(&out.join(files[1]))?),
    };
    let first_step = sim.system.state.step + 1;
    let wants = |f: &str| scene.output.format.iter().any(|x| x == f);
    #[cfg(feature = "hdf5")]
    let mut h5 = match (wants("h5md"), &ck) {
        (false, _) => None,
        (true, Some(c)) => {
            Some(io::h5md::H5mdWriter::resume(&out.join("trajectory.h5"), c.frames as usize).map_err(RunError::Hdf5)?)
        }
        (true, None) => {
            let p = [
                ("dt", spec.dt.to_string()),
                ("steps", spec.steps.to_string()),
                ("seed", spec.seed.to_string()),
                ("scheme", spec.scheme.to_string()),
                ("model", scene.hydrodynamics.model.to_string()),
                ("viscosity", scene.fluid.viscosity.to_string()),
                ("temperature", scene.fluid.temperature.to_string()),
                ("fluid_density", scene.fluid.density.to_string()),
            ];
            Some(
                io::h5md::H5mdWriter::create(
                    &out.join("trajectory.h5"),
                    &sim.system,
                    &resolved,
                    &p,
                    sim.contact.is_some(),
                )
                .map_err(RunError::Hdf5)?,
            )
        }
    };
    let (use_xyz, use_csv) = (wants("xyz"), wants("csv"));

    let bar = if progress { ProgressBar::new(spec.steps) } else { ProgressBar::hidden() };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} steps  {per_sec}  ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let mut contacts_out = match (&sim.contact, &ck) {
        (Some(_), Some(_)) => Some(ContactsWriter::resume(&out.join(files[2]), len_of(files[2]))?),
        (Some(_), None) => Some(ContactsWriter::create(&out.join(files[2]))?),
        (None, _) => None,
    };
    // the frame with the strongest contact force, drawn as a force network at the end
    let mut strongest: Option<(f64, crate::system::System, Vec<crate::contact::ContactRecord>)> = None;
    let network_time = scene.output.network_time;
    let start = Instant::now();
    let mut frames = ck.as_ref().map_or(0, |c| c.frames);
    let mut write = |sim: &mut Simulation, frames: &mut u64| -> Result<(), RunError> {
        let qp = sim.forces_now().to_vec();
        let (records, per_particle) = match &sim.contact {
            Some(c) => {
                let r = c.contacts(&sim.system);
                let f = c.per_particle(&sim.system, &r);
                (r, f)
            }
            None => (Vec::new(), vec![0.0; 3 * sim.system.len()]),
        };
        if use_xyz {
            xyz.write_frame(&sim.system, &qp, &per_particle)?;
        }
        if use_csv {
            obs.write_frame(&sim.system)?;
        }
        #[cfg(feature = "hdf5")]
        if let Some(h) = h5.as_mut() {
            h.write_frame(&sim.system, &qp, &per_particle, &crate::io::observables::observe(&sim.system), &records)
                .map_err(RunError::Hdf5)?;
        }
        if let Some(w) = contacts_out.as_mut() {
            if use_csv {
                w.write_frame(sim.system.state.step, sim.system.state.time, &records)?;
            }
            let fmax = records.iter().map(|c| c.normal).fold(0.0, f64::max);
            // score: closeness to the requested time, else the strength of the strongest contact
            let score = match network_time {
                Some(t) => -(sim.system.state.time - t).abs(),
                None => fmax,
            };
            if strongest.as_ref().is_none_or(|s| score > s.0) {
                strongest = Some((score, sim.system.clone(), records));
            }
        }
        *frames += 1;
        Ok(())
    };
    if ck.is_none() {
        write(&mut sim, &mut frames)?;
    }
    let save = |sim: &Simulation, frames: u64, name: &str| -> Result<(), RunError> {
        let (positions, orientations) = Checkpoint::positions_of(&sim.system.state);
        let c = Checkpoint {
            scene_hash: scene_hash.clone(),
            step: sim.system.state.step,
            time: sim.system.state.time,
            positions,
            orientations,
            velocity: sim.system.state.velocity.clone(),
            noise_position: sim.noise.position().to_string(),
            substeps: sim.substeps,
            refreshes: sim.refreshes,
            frames,
            file_lengths: files.iter().map(|f| (f.to_string(), io::length(&out.join(f)))).collect(),
        };
        c.write(&out.join(name))?;
        Ok(())
    };
    let mut failure = None;
    let mut interrupted = None;
    for step in first_step..=spec.steps {
        if let Err(f) = sim.step() {
            failure = Some(f);
            break;
        }
        if step % scene.output.every == 0 || step == spec.steps {
            write(&mut sim, &mut frames)?;
        }
        let every = scene.output.checkpoint_every;
        if every > 0 && step % every == 0 {
            save(&sim, frames, "checkpoint.json")?;
        }
        if INTERRUPTED.load(std::sync::atomic::Ordering::SeqCst) {
            save(&sim, frames, "checkpoint.json")?;
            interrupted = Some(step);
            break;
        }
        if step % 64 == 0 {
            bar.set_position(step);
        }
    }
    if failure.is_some() {
        save(&sim, frames, "checkpoint-failed.json")?;
    }
    bar.finish_and_clear();
    if let (Some((_, system, records)), Some(c)) = (strongest, &sim.contact) {
        let fmax = records.iter().map(|r| r.normal).fold(0.0, f64::max);
        let segments: Vec<_> = records
            .iter()
            .map(|r| {
                let (a, b) = c.ends(&system, r);
                ((a.x, a.z), (b.x, b.z), r.normal)
            })
            .collect();
        let discs: Vec<_> = (0..system.len())
            .map(|i| (system.state.positions[i].x, system.state.positions[i].z, system.particles[i].radius))
            .collect();
        let title = format!(
            "Contact force network at t = {:.4e} s (strongest normal force {fmax:.3e} N), x-z projection",
            system.state.time
        );
        if let Err(e) = crate::plot::force_network(&out.join("force_network.png"), &title, &discs, &segments) {
            eprintln!("warning: force network plot failed: {e}");
        }
    }
    let wall = start.elapsed().as_secs_f64();
    let done = sim.system.state.step;
    let status = match (&failure, interrupted) {
        (Some(f), _) => format!("failed: {f}"),
        (None, Some(s)) => format!("interrupted after step {s}"),
        (None, None) => "completed".to_string(),
    };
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
        "hydrodynamic_updates_within_steps": sim.refreshes,
        "status": status,
    });
    io::write_text(&out.join("run.json"), &serde_json::to_string_pretty(&info).expect("json"))?;
    match (failure, interrupted) {
        (Some(failure), _) => Err(RunError::Step { failure, frames }),
        (None, Some(step)) => Err(RunError::Interrupted { step }),
        (None, None) => Ok(RunSummary { steps: done, frames, wall_seconds: wall }),
    }
}
