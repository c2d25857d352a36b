//! `dhd-core`: the simulation core of `dhd` (dissipative hydrodynamics of spheres in a viscous fluid).
//!
//! Layers (docs/ARCHITECTURE.md): [`system`] (state only), [`kinematics`] (which spheres move, and how), [`body`] (rigid bodies of spheres) and [`mass`],
//! [`geometry`] (neighbour search, planes) ->
//! [`flow`], [`hydro`], [`forces`] and [`contact`] (physics, unaware of each other) -> [`integrate`] (the
//! schemes) -> composed by [`simulation`]. Nothing here reads files, prints, draws or parses a command line:
//! scenes and I/O are the `dhd-scene` crate, the applications the `dhd` binary.
//!
//! The equations each module implements are in docs/physics.md, cited by section.

pub mod body;
pub mod contact;
pub mod dense;
pub mod flow;
pub mod forces;
pub mod geometry;
pub mod hydro;
pub mod integrate;
pub mod kinematics;
pub mod mass;
pub mod merge;
pub mod rattle;
pub mod simulation;
pub mod system;
