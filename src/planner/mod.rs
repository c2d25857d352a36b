//! Model no more than a scene needs (docs/planner.md): the numbers of a scene that decide which hydrodynamic
//! interactions, noise, inertia and step it needs. This first part measures them (`dhd plan`); the choices
//! made from them by an error budget are not built yet.

pub mod numbers;
