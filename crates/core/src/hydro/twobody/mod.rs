//! Exact hydrodynamics of two spheres: Jeffrey & Onishi (1984) resistance functions (docs/physics.md §3).

pub mod functions;
pub mod recurrence;
pub mod table;

pub use functions::{AtRatio, Scalars, StrainScalars};
pub use table::PairTable;
