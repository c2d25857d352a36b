//! Checkpoints of a run (docs/outputs.md): the state, the noise stream's position and the length of every
//! appended file, so that `--resume` continues bit for bit.

use super::RunError;
use crate::io::checkpoint::{BodyRecord, Checkpoint};
use crate::io::{self, Output};
use crate::simulation::Simulation;
use std::path::{Path, PathBuf};

/// Writes checkpoints of one run into its folder.
pub struct Checkpointer {
    dir: PathBuf,
    scene_hash: String,
}

impl Checkpointer {
    pub fn new(dir: &Path, scene_hash: String) -> Self {
        Checkpointer { dir: dir.to_path_buf(), scene_hash }
    }

    /// Reads `checkpoint.json` of this folder, refuses one written by another scene, and puts `sim`
    /// where it stopped (state, noise position, counters).
    pub fn resume(&self, sim: &mut Simulation) -> Result<Checkpoint, RunError> {
        let path = self.dir.join("checkpoint.json");
        let ck = Checkpoint::read(&path).map_err(RunError::Resume)?;
        if ck.scene_hash != self.scene_hash {
            return Err(RunError::Resume(format!(
                "{} was written by a different scene (hash {} here, {} there); resume with the same scene and --set options",
                path.display(),
                self.scene_hash,
                ck.scene_hash
            )));
        }
        sim.system.state = ck.state();
        if !ck.bodies.is_empty() || sim.system.kinematics.has_bodies() {
            // the bodies as they were (sticky merges may have changed them since the start)
            let kin = &sim.system.kinematics;
            let fixed: Vec<bool> = (0..sim.system.len()).map(|i| kin.is_fixed(i)).collect();
            // a damaged or edited checkpoint must not panic: every member a moving sphere, in one body
            let mut seen = vec![false; fixed.len()];
            for b in &ck.bodies {
                let ok = !b.members.is_empty()
                    && b.offsets.len() == b.members.len()
                    && (b.joint == "rigid" || b.joint == "distance")
                    && b.own_friction.as_ref().is_none_or(|d| d.len() == 36)
                    && b.members.iter().all(|&i| i < seen.len() && !fixed[i] && !std::mem::replace(&mut seen[i], true));
                if !ok {
                    return Err(RunError::Resume(format!(
                        "{}: a body's members {:?} are not moving spheres of this scene, each in one body; the \
                         checkpoint is damaged: run again without --resume",
                        path.display(),
                        b.members
                    )));
                }
            }
            let bodies = ck.bodies.iter().map(|b| b.body()).collect();
            sim.system.kinematics = std::sync::Arc::new(crate::kinematics::Kinematics::with_bodies(&fixed, bodies));
            sim.rebuild();
        }
        let position =
            ck.noise_position.parse().map_err(|_| RunError::Resume("bad noise position in checkpoint".into()))?;
        sim.noise.seek(position);
        sim.substeps = ck.substeps;
        sim.refreshes = ck.refreshes;
        sim.set_lagged_acceleration(ck.acceleration.clone());
        Ok(ck)
    }

    /// Writes `name` (e.g. `checkpoint.json`) for `sim` after `frames` frames, with the current length of
    /// every file the outputs append to.
    pub fn save(&self, sim: &Simulation, frames: u64, outputs: &[Box<dyn Output>], name: &str) -> Result<(), RunError> {
        let (positions, orientations) = Checkpoint::positions_of(&sim.system.state);
        let file_lengths = outputs
            .iter()
            .filter_map(|o| o.appends_to())
            .filter_map(|p| Some((p.file_name()?.to_string_lossy().into_owned(), io::length(p))))
            .collect();
        let c = Checkpoint {
            scene_hash: self.scene_hash.clone(),
            step: sim.system.state.step,
            time: sim.system.state.time,
            positions,
            orientations,
            velocity: sim.system.state.velocity.clone(),
            acceleration: sim.lagged_acceleration().to_vec(),
            noise_position: sim.noise.position().to_string(),
            substeps: sim.substeps,
            refreshes: sim.refreshes,
            frames,
            file_lengths,
            bodies: sim.system.kinematics.bodies().map(|(_, b)| BodyRecord::of(b)).collect(),
        };
        c.write(&self.dir.join(name))?;
        Ok(())
    }
}
