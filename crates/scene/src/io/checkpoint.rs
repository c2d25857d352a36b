//! Checkpoints: the full dynamic state, the random generator's position, the output files' lengths and
//! a hash of the resolved scene, written atomically (temporary file, fsync, rename) as JSON with
//! shortest round-trip numbers, so that a resumed run continues bit for bit.

use super::{at, Result};
use dhd_core::system::State;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;

#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub scene_hash: String,
    pub step: u64,
    pub time: f64,
    pub positions: Vec<[f64; 3]>,
    /// (x, y, z, w)
    pub orientations: Vec<[f64; 4]>,
    pub velocity: Vec<f64>,
    /// The accelerations hydrodynamic blocks lag their coupling by ([`dhd_core::simulation::Simulation::lagged_acceleration`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub acceleration: Vec<f64>,
    /// Position of the ChaCha8 noise stream (as a decimal string: it is a u128).
    pub noise_position: String,
    pub substeps: u64,
    pub refreshes: u64,
    pub frames: u64,
    /// Lengths in bytes of the output files at this checkpoint, to truncate to on resume.
    pub file_lengths: Vec<(String, u64)>,
    /// Every rigid body, exactly (sticky merges change them during a run).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<BodyRecord>,
}

/// A body in a checkpoint: [`dhd_core::body::BodyParts`] as plain numbers.
#[derive(Serialize, Deserialize, Debug, Clone, PartialEq)]
pub struct BodyRecord {
    pub members: Vec<usize>,
    /// `"rigid"` or `"distance"` (checkpoints without it hold rigid bodies).
    #[serde(default = "rigid")]
    pub joint: String,
    pub offsets: Vec<[f64; 3]>,
    pub mass: f64,
    pub moments: [f64; 3],
    pub centre: [f64; 3],
    /// (x, y, z, w)
    pub orientation: [f64; 4],
    /// A rigid body's own friction correction in its frame (36 numbers, column-major), if it has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub own_friction: Option<Vec<f64>>,
}

fn rigid() -> String {
    "rigid".into()
}

impl BodyRecord {
    pub fn of(b: &dhd_core::body::Body) -> Self {
        let p = b.parts();
        let q = p.orientation.quaternion();
        BodyRecord {
            members: p.members,
            joint: p.joint.name().into(),
            offsets: p.offsets.iter().map(|s| [s.x, s.y, s.z]).collect(),
            mass: p.mass,
            moments: [p.moments.x, p.moments.y, p.moments.z],
            centre: [p.centre.x, p.centre.y, p.centre.z],
            orientation: [q.i, q.j, q.k, q.w],
            own_friction: p.own_friction.map(|d| d.as_slice().to_vec()),
        }
    }

    pub fn body(&self) -> dhd_core::body::Body {
        use dhd_core::body::Joint;
        let [x, y, z, w] = self.orientation;
        dhd_core::body::Body::from_parts(dhd_core::body::BodyParts {
            members: self.members.clone(),
            joint: if self.joint == "distance" { Joint::Distance } else { Joint::Rigid },
            offsets: self.offsets.iter().map(|s| Vector3::from(*s)).collect(),
            mass: self.mass,
            moments: Vector3::from(self.moments),
            centre: Vector3::from(self.centre),
            orientation: UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)),
            own_friction: self
                .own_friction
                .as_ref()
                .filter(|d| d.len() == 36)
                .map(|d| nalgebra::Matrix6::from_column_slice(d)),
        })
    }
}

impl Checkpoint {
    pub fn state(&self) -> State {
        State {
            positions: self.positions.iter().map(|p| Vector3::new(p[0], p[1], p[2])).collect(),
            orientations: self
                .orientations
                .iter()
                .map(|q| UnitQuaternion::new_unchecked(Quaternion::new(q[3], q[0], q[1], q[2])))
                .collect(),
            velocity: self.velocity.clone(),
            step: self.step,
            time: self.time,
        }
    }

    pub fn positions_of(state: &State) -> (Vec<[f64; 3]>, Vec<[f64; 4]>) {
        (
            state.positions.iter().map(|p| [p.x, p.y, p.z]).collect(),
            state.orientations.iter().map(|q| [q.coords[0], q.coords[1], q.coords[2], q.coords[3]]).collect(),
        )
    }

    /// Writes `path` atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let tmp = path.with_extension("json.tmp");
        let text = serde_json::to_string(self).expect("checkpoint serialises");
        let mut f = at(&tmp, std::fs::File::create(&tmp))?;
        at(&tmp, f.write_all(text.as_bytes()))?;
        at(&tmp, f.sync_all())?;
        at(path, std::fs::rename(&tmp, path))
    }

    pub fn read(path: &Path) -> std::result::Result<Checkpoint, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read the checkpoint: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: not a dhd checkpoint: {e}", path.display()))
    }
}

/// FNV-1a 64-bit hash of a text, as hex (stable across platforms and Rust versions).
pub fn hash(text: &str) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}
