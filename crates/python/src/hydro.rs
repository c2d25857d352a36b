//! Hydrodynamics as functions of a configuration, in the spirit of libMobility's uniform interface: the
//! mobility, the resistance and the velocities under given loads, for every model of the scene language
//! (docs/physics.md §2-§3), from the core's own `Hydrodynamics`. Order `(U_1, W_1, U_2, W_2, ...)`, SI units.

use crate::arrays::{matrix, rows};
use crate::SimulationError;
use dhd::hydro::lubrication::LubricationParams;
use dhd::hydro::{Hydrodynamics, Model};
use dhd::system::{Fluid, Particle, System};
use faer::Mat;
use nalgebra::Vector3;
use numpy::PyArray2;
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;

type Array<'py> = Bound<'py, PyArray2<f64>>;

/// Spheres at rest in a quiescent fluid, with their hydrodynamics formed (and `R` factored).
fn configure(
    positions: &Bound<'_, PyAny>,
    radii: &Bound<'_, PyAny>,
    viscosity: f64,
    model: &str,
    lub: LubricationParams,
) -> PyResult<(System, Hydrodynamics)> {
    let x: Vec<Vector3<f64>> = rows(positions, 3, "positions")?.chunks(3).map(Vector3::from_column_slice).collect();
    let n = x.len();
    if n == 0 {
        return Err(PyValueError::new_err("positions: no spheres (expected shape (N, 3), N >= 1)"));
    }
    let a: Vec<f64> = match radii.extract::<f64>() {
        Ok(a) => vec![a; n],
        Err(_) => radii.extract().map_err(|_| PyValueError::new_err("radii: expected a number or N numbers (m)"))?,
    };
    if a.len() != n {
        return Err(PyValueError::new_err(format!("radii: {} values for {n} positions", a.len())));
    }
    if let Some((i, r)) = a.iter().enumerate().find(|(_, r)| !(r.is_finite() && **r > 0.0)) {
        return Err(PyValueError::new_err(format!("radii[{i}] = {r:e}: a radius is a positive length (m)")));
    }
    if !(viscosity.is_finite() && viscosity > 0.0) {
        return Err(PyValueError::new_err(format!("viscosity = {viscosity}: must be positive (Pa s)")));
    }
    let model = Model::parse(model)
        .ok_or_else(|| PyValueError::new_err(format!("model = \"{model}\": unknown; use one of {}", Model::names())))?;
    if model == Model::None {
        return Err(PyValueError::new_err(
            "model = \"none\": no fluid, so no finite mobility; use one of the other models",
        ));
    }
    // the model's dense matrices and the two 6N x 6N arrays handed back (its lower triangle, then numpy's)
    let need = (Hydrodynamics::dense_matrices(model, true, false) + 2) * 8 * (6 * n as u64).pow(2);
    if let Some(available) = dhd::runner::available_memory().filter(|&a| need > a) {
        return Err(PyMemoryError::new_err(format!(
            "{n} spheres with model \"{model}\" need {:.1} GB of 6N x 6N matrices, {:.1} GB is available: \
             use fewer spheres, or a scene with hydrodynamics.solver = \"iterative\"",
            need as f64 / 1e9,
            available as f64 / 1e9
        )));
    }
    for i in 0..n {
        for j in 0..i {
            if (x[i] - x[j]).norm() <= 1e-12 * a[i].min(a[j]) {
                return Err(PyValueError::new_err(format!("positions: spheres {j} and {i} have the same centre")));
            }
        }
    }
    let fluid = Fluid { viscosity, density: 0.0, temperature: 0.0 };
    // the density plays no part in the hydrodynamics
    let particles = a.iter().map(|&r| Particle::sphere(r, 1000.0)).collect();
    let system = System::at_rest(fluid, particles, x);
    let mut hydro = Hydrodynamics::new(model, &system, true, lub);
    hydro.update(&system).map_err(|e| SimulationError::new_err(e.to_string()))?;
    Ok((system, hydro))
}

/// The full symmetric matrix of a lower triangle, row-major (numpy's order).
fn full(lower: &Mat<f64>) -> Vec<f64> {
    let n = lower.nrows();
    (0..n * n).map(|k| (k / n, k % n)).map(|(i, j)| if i >= j { lower[(i, j)] } else { lower[(j, i)] }).collect()
}

/// Whether every entry is finite, else the error for it.
fn finite(values: &[f64], what: &str) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(SimulationError::new_err(format!(
            "the {what} is not finite at entry {k} (sphere {}): the configuration is outside the model",
            k / 6
        ))),
    }
}

/// One of the two matrices of a configuration, `fill` writing its lower triangle.
#[allow(clippy::too_many_arguments)]
fn six_n<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    radii: &Bound<'py, PyAny>,
    viscosity: f64,
    model: &str,
    lub: LubricationParams,
    what: &str,
    fill: fn(&mut Hydrodynamics, faer::MatMut<'_, f64>),
) -> PyResult<Array<'py>> {
    let (system, mut hydro) = configure(positions, radii, viscosity, model, lub)?;
    let n = 6 * system.len();
    let m = py.detach(move || {
        let mut m = Mat::zeros(n, n);
        fill(&mut hydro, m.as_mut());
        full(&m)
    });
    finite(&m, what)?;
    matrix(py, m, n, n)
}

/// The 6N x 6N mobility `R^-1` (m/s per N, rad/s per N m, ...; order `(U_1, W_1, U_2, W_2, ...)`).
#[pyfunction]
#[pyo3(signature = (positions, radii, viscosity, model = "rpy", roughness = 1e-3, lubrication_cutoff = 4.0))]
pub fn mobility<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    radii: &Bound<'py, PyAny>,
    viscosity: f64,
    model: &str,
    roughness: f64,
    lubrication_cutoff: f64,
) -> PyResult<Array<'py>> {
    let lub = LubricationParams { roughness, cutoff: lubrication_cutoff };
    six_n(py, positions, radii, viscosity, model, lub, "mobility", Hydrodynamics::mobility_matrix)
}

/// The 6N x 6N resistance `R` (N per m/s, ...; order `(F_1, T_1, ...)` by `(U_1, W_1, ...)`).
#[pyfunction]
#[pyo3(signature = (positions, radii, viscosity, model = "rpy", roughness = 1e-3, lubrication_cutoff = 4.0))]
pub fn resistance<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    radii: &Bound<'py, PyAny>,
    viscosity: f64,
    model: &str,
    roughness: f64,
    lubrication_cutoff: f64,
) -> PyResult<Array<'py>> {
    let lub = LubricationParams { roughness, cutoff: lubrication_cutoff };
    six_n(py, positions, radii, viscosity, model, lub, "resistance", Hydrodynamics::resistance_matrix)
}

/// Velocities `(U, W)`, each `(N, 3)` (m/s, rad/s), of free spheres under forces (N) and torques (N m) in a
/// quiescent fluid: one solve with the factor of `R`, no inverse formed.
#[pyfunction]
#[pyo3(signature = (positions, radii, viscosity, forces, torques = None, model = "rpy", roughness = 1e-3, lubrication_cutoff = 4.0))]
#[allow(clippy::too_many_arguments)]
pub fn velocities<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    radii: &Bound<'py, PyAny>,
    viscosity: f64,
    forces: &Bound<'py, PyAny>,
    torques: Option<&Bound<'py, PyAny>>,
    model: &str,
    roughness: f64,
    lubrication_cutoff: f64,
) -> PyResult<(Array<'py>, Array<'py>)> {
    let lub = LubricationParams { roughness, cutoff: lubrication_cutoff };
    let (system, mut hydro) = configure(positions, radii, viscosity, model, lub)?;
    let n = system.len();
    let f = rows(forces, 3, "forces")?;
    let t = match torques {
        Some(t) => rows(t, 3, "torques")?,
        None => vec![0.0; 3 * n],
    };
    for (name, v) in [("forces", &f), ("torques", &t)] {
        if v.len() != 3 * n {
            return Err(PyValueError::new_err(format!("{name}: {} rows for {n} positions", v.len() / 3)));
        }
    }
    // (F_1, T_1, F_2, T_2, ...)
    let mut q: Vec<f64> = f.chunks(3).zip(t.chunks(3)).flat_map(|(f, t)| f.iter().chain(t).copied()).collect();
    py.detach(|| hydro.solve_resistance(&mut q));
    finite(&q, "velocity")?;
    let part = |k: usize| q.chunks(6).flat_map(|u| u[k..k + 3].iter().copied()).collect::<Vec<_>>();
    Ok((matrix(py, part(0), n, 3)?, matrix(py, part(3), n, 3)?))
}

/// Stimson & Jeffery (1926): the exact drag factor `F / (6 pi mu a U)` of two equal spheres translating
/// together along their line of centres, `r_over_a` the centre distance in radii (> 2); a doublet settles at
/// the Stokes velocity divided by it.
#[pyfunction]
pub fn stimson_jeffery(r_over_a: f64) -> PyResult<f64> {
    if !(r_over_a.is_finite() && r_over_a > 2.0) {
        return Err(PyValueError::new_err(format!(
            "r_over_a = {r_over_a}: the bispherical series needs r_over_a > 2 (at 2.0001 it is 0.645, the touching limit)"
        )));
    }
    Ok(dhd::validation::nearfield::stimson_jeffery(r_over_a))
}
