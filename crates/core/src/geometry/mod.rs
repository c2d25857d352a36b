//! Geometry that several physics modules share: neighbour search (contact and the hydrodynamic near field)
//! and planes (contact walls now, hydrodynamic walls next). No physics here.

mod cells;
mod plane;

pub use cells::CellList;
pub use plane::Plane;
