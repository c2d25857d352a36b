//! Geometry that several physics modules share: neighbour search (contact and the hydrodynamic near field),
//! the surfaces of a scene (planes, and balls such as a collector) and fractal aggregates of touching spheres.
//! No physics here.

mod ball;
mod cells;
pub mod fractal;
mod plane;

pub use ball::{Ball, Surface};
pub use cells::CellList;
pub use plane::Plane;
