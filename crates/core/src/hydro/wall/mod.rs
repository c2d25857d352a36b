//! Hydrodynamic walls (docs/physics.md §10): no-slip planes that the hydrodynamics sees. The far field is
//! [`blake::RpyWalls`] (free-space RPY with Blake's images), the near field [`near::WallLubrication`] (the
//! exact sphere-plane resistance of [`sphere_plane`], tabulated in [`table`], minus the far field's own).

pub mod blake;
pub mod near;
pub mod shear;
mod shear_table;
pub mod shell;
pub mod sphere_plane;
pub mod table;
