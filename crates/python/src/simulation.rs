//! `dhd.Simulation`: a scene's simulation stepped from Python. The state is read as numpy copies (a step
//! never changes an array the caller holds); steps run without the GIL and stop cleanly on Ctrl-C.

use crate::arrays::matrix;
use crate::SimulationError;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use std::time::{Duration, Instant};

/// How long steps run between checks for Ctrl-C (and other Python signal handlers).
const SIGNAL_CHECK: Duration = Duration::from_millis(100);

/// A simulation: the state of the spheres at one time, stepped by the scene's scheme.
#[pyclass(module = "dhd")]
pub struct Simulation {
    sim: dhd::simulation::Simulation,
}

impl Simulation {
    pub fn new(sim: dhd::simulation::Simulation) -> Self {
        Simulation { sim }
    }

    /// Component `k..k+3` of each sphere's 6-vector of velocities, as `(N, 3)`.
    fn velocity_part<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let u = &self.sim.system.state.velocity;
        let n = self.sim.system.len();
        matrix(py, (0..n).flat_map(|i| u[6 * i + k..6 * i + k + 3].to_vec()).collect(), n, 3)
    }
}

#[pymethods]
impl Simulation {
    /// Takes `n` steps of `dt`. The GIL is released while stepping; Ctrl-C stops between two steps within
    /// about 0.1 s with `KeyboardInterrupt`, the state that of the last whole step (stepping may go on).
    /// A numerical failure raises `SimulationError` naming the step and particle; the state stays at the
    /// last good step.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let mut left = n;
        while left > 0 {
            let sim = &mut self.sim;
            let (done, result) = py.detach(|| {
                let start = Instant::now();
                let mut done = 0;
                while done < left && start.elapsed() < SIGNAL_CHECK {
                    // a failed step leaves the state as it was before it (Simulation::step)
                    if let Err(f) = sim.step() {
                        return (done, Err(f.to_string()));
                    }
                    done += 1;
                }
                (done, Ok(()))
            });
            left -= done;
            result.map_err(SimulationError::new_err)?;
            py.check_signals()?;
        }
        Ok(())
    }

    /// Number of spheres.
    fn __len__(&self) -> usize {
        self.sim.system.len()
    }

    /// Time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.sim.system.state.time
    }

    /// Steps taken since time 0.
    #[getter]
    fn timestep(&self) -> u64 {
        self.sim.system.state.step
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt
    }

    /// Centres, `(N, 3)`, m (a copy).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = &self.sim.system.state.positions;
        matrix(py, x.iter().flat_map(|p| [p.x, p.y, p.z]).collect(), x.len(), 3)
    }

    /// Translational velocities, `(N, 3)`, m/s (a copy).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.velocity_part(py, 0)
    }

    /// Angular velocities, `(N, 3)`, rad/s (a copy).
    #[getter]
    fn angular_velocities<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.velocity_part(py, 3)
    }

    /// Orientations as unit quaternions `(x, y, z, w)`, `(N, 4)` (a copy; the XYZ column's order).
    #[getter]
    fn orientations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = &self.sim.system.state.orientations;
        matrix(py, q.iter().flat_map(|q| q.coords.iter().copied().collect::<Vec<_>>()).collect(), q.len(), 4)
    }

    /// Radii, `(N,)`, m.
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.sim.system.particles.iter().map(|p| p.radius).collect())
    }

    /// The non-hydrodynamic forces and torques on the spheres now (gravity, contact, colloidal, traps),
    /// `(N, 6)`: `(F, T)` per sphere, N and N m.
    fn loads<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.sim.system.len();
        matrix(py, self.sim.forces_now().to_vec(), n, 6)
    }

    fn __repr__(&self) -> String {
        let s = &self.sim.system.state;
        format!("Simulation({} spheres, step {}, t = {:e} s)", self.sim.system.len(), s.step, s.time)
    }
}
