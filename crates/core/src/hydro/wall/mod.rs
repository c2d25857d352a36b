//! Hydrodynamic walls (docs/physics.md §10): the exact resistance of a sphere near a plane wall.

pub mod blake;
pub mod sphere_plane;
pub mod table;
