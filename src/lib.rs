//! `dhd`: dissipative hydrodynamics of spheres in a viscous fluid (see README.md and docs/physics.md).
//!
//! Layers, from inputs to outputs: [`scene`] (TOML, defaults, errors) -> [`system`] (state only) ->
//! [`hydro`] and [`forces`] (physics, unaware of each other) -> [`integrate`] (schemes) -> composed by
//! [`simulation`]; [`io`], [`runner`] and the binary sit at the edges.

pub mod bench;
pub mod chart;
pub mod contact;
pub mod dense;
pub mod flow;
pub mod forces;
pub mod hydro;
pub mod integrate;
pub mod io;
pub mod kinematics;
pub mod plot;
pub mod runner;
pub mod scene;
pub mod simulation;
pub mod system;
pub mod validation;
