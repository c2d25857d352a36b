//! `dhd`: dissipative hydrodynamics of spheres in a viscous fluid (see README.md and docs/physics.md).
//!
//! A workspace in three parts (docs/ARCHITECTURE.md): the simulation core `dhd-core` ([`system`],
//! [`kinematics`], [`flow`], [`hydro`], [`forces`], [`contact`], [`integrate`], [`simulation`]), scenes and
//! I/O `dhd-scene` ([`scene`], [`io`]), and this crate, the applications behind the `dhd` binary
//! ([`runner`], [`validation`], [`chart`], [`bench`]). The first two are re-exported here under short paths.
//!
//! A scene from a string, stepped, and a position read back (`examples/first_steps.rs`, run by
//! `tests/suite/examples.rs`; `no_run` here because doctests linked against thin-LTO libraries can be
//! miscompiled, rust-lang/rust#92869):
//!
//! ```no_run
#![doc = include_str!("../examples/first_steps.rs")]
//! ```

pub use dhd_core::{
    body, contact, dense, flow, forces, geometry, hydro, integrate, kinematics, mass, simulation, system,
};
pub use dhd_scene::{io, plan as planner, scene};

pub mod bench;
pub mod chart;
pub mod plot;
pub mod problems;
pub mod runner;
pub mod study;
pub mod validation;
