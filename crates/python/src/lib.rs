//! The `dhd._dhd` extension module: the Rust core behind the Python package `dhd` (python/dhd, docs/python.md).
//! Nothing here computes physics: hydrodynamics, scenes, steps and runs are the workspace's own, so the numbers
//! are the command line's to the bit.

mod arrays;
mod hydro;
mod run;
mod scene;
mod simulation;

use pyo3::prelude::*;

pyo3::create_exception!(
    _dhd,
    SceneError,
    pyo3::exceptions::PyValueError,
    "A scene that cannot be read: the same one-line message as the command line (file, key, value, fix)."
);
pyo3::create_exception!(
    _dhd,
    SimulationError,
    pyo3::exceptions::PyRuntimeError,
    "A step or a run that failed numerically, or output that could not be written; the message names the step and particle."
);

#[pymodule]
fn _dhd(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("MODELS", dhd::hydro::Model::NAMES.to_vec())?;
    m.add_function(wrap_pyfunction!(hydro::mobility, m)?)?;
    m.add_function(wrap_pyfunction!(hydro::resistance, m)?)?;
    m.add_function(wrap_pyfunction!(hydro::velocities, m)?)?;
    m.add_function(wrap_pyfunction!(hydro::stimson_jeffery, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<simulation::Simulation>()?;
    Ok(())
}
