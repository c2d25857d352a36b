"""dhd: dissipative hydrodynamics of spheres in a viscous fluid, from Python.

The Rust solver behind the ``dhd`` command line, as a library (docs/python.md):

- hydrodynamics as functions: :func:`mobility`, :func:`resistance`, :func:`velocities` (6N order
  ``(U_1, W_1, U_2, W_2, ...)``, SI units) for every model of the scene language (:data:`MODELS`);
- scenes and simulations: :class:`Scene` (a TOML file, string or dict; the command line's keys, defaults and
  errors, raised as :class:`SceneError`), ``scene.simulation()``, ``sim.step(n)`` and the state as numpy arrays;
- runs: :func:`run` writes exactly what ``dhd run`` writes; :func:`read_trajectory` reads it back.
"""

from ._dhd import (
    MODELS,
    Scene,
    SceneError,
    Simulation,
    SimulationError,
    __version__,
    mobility,
    resistance,
    run,
    stimson_jeffery,
    velocities,
)
from .trajectory import Trajectory, read_trajectory

__all__ = [
    "MODELS",
    "Scene",
    "SceneError",
    "Simulation",
    "SimulationError",
    "Trajectory",
    "__version__",
    "mobility",
    "read_trajectory",
    "resistance",
    "run",
    "stimson_jeffery",
    "velocities",
]
