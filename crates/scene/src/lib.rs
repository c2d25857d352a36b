//! `dhd-scene`: scenes (TOML in SI units, with defaults and one-line errors) and the files a run writes
//! (trajectories, observables, contacts, checkpoints; H5MD behind the `hdf5` feature).
//!
//! A scene builds a [`dhd_core::simulation::Simulation`]; the keys are documented in docs/scenes.md and the
//! files in docs/outputs.md.

pub mod io;
pub mod plan;
pub mod scene;
