//! Geometry that several physics modules share: neighbour search (contact and the hydrodynamic near field)
//! planes (contact walls now, hydrodynamic walls next) and fractal aggregates of touching spheres. No physics here.

mod cells;
pub mod fractal;
mod plane;

pub use cells::CellList;
pub use plane::Plane;
