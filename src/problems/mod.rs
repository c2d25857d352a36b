//! Reference problems shared by `dhd validate` and `dhd chart`: their scenes, set-ups and exact answers, so
//! that neither application depends on the other.

pub mod doublet;
pub mod pair_trap;
pub mod settling_pair;
pub mod stats;

use crate::scene::Scene;

/// A validation scene from `validation/NAME.toml` with overrides.
pub fn scene(name: &str, sets: &[String]) -> Scene {
    let text = match name {
        "single_sphere" => include_str!("../../validation/single_sphere.toml"),
        "ensemble" => include_str!("../../validation/ensemble.toml"),
        "pair" => include_str!("../../validation/pair.toml"),
        "pair_trap" => include_str!("../../validation/pair_trap.toml"),
        other => panic!("no validation scene {other}"),
    };
    Scene::parse(text, &format!("validation/{name}.toml"), sets).unwrap_or_else(|e| panic!("validation scene: {e}"))
}
