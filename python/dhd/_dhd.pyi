"""Type hints of the extension module (crates/python); the documentation is docs/python.md."""

import os
from typing import Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
#: The hydrodynamic models, as ``hydrodynamics.model`` names them.
MODELS: List[str]

class SceneError(ValueError):
    """A scene that cannot be read; the message is the command line's (file, key, value, fix)."""

class SimulationError(RuntimeError):
    """A step or run that failed numerically; the message names the step and particle."""

_Array = npt.ArrayLike
_Radii = Union[float, Sequence[float], npt.NDArray[np.float64]]

def mobility(
    positions: _Array,
    radii: _Radii,
    viscosity: float,
    model: str = "rpy",
    roughness: float = 1e-3,
    lubrication_cutoff: float = 4.0,
) -> npt.NDArray[np.float64]:
    """The 6N x 6N mobility ``R^-1`` of free spheres (order ``(U_1, W_1, U_2, W_2, ...)``, SI units).

    ``positions`` (N, 3) m, ``radii`` (N,) or one value, m, ``viscosity`` Pa s; ``model`` one of
    :data:`MODELS` except ``"none"``; ``roughness`` and ``lubrication_cutoff`` as the scene keys of the
    near-field models (relative gaps). Raises ``ValueError`` for bad input, ``SimulationError`` if ``R`` is
    not positive definite. The GIL is released while it is computed.
    """

def resistance(
    positions: _Array,
    radii: _Radii,
    viscosity: float,
    model: str = "rpy",
    roughness: float = 1e-3,
    lubrication_cutoff: float = 4.0,
) -> npt.NDArray[np.float64]:
    """The 6N x 6N resistance ``R`` (``R = M_inf^-1 + sum (R2B_exact - R2B_inf)`` for ``rpy+lubrication``)."""

def velocities(
    positions: _Array,
    radii: _Radii,
    viscosity: float,
    forces: _Array,
    torques: Optional[_Array] = None,
    model: str = "rpy",
    roughness: float = 1e-3,
    lubrication_cutoff: float = 4.0,
) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """``(U, W)``, each (N, 3), m/s and rad/s: free spheres under ``forces`` (N, 3) N and ``torques``
    (N, 3) N m in a quiescent fluid, by one solve with the factor of ``R`` (no inverse formed)."""

def stimson_jeffery(r_over_a: float) -> float:
    """Stimson & Jeffery (1926): the exact drag factor ``F / (6 pi mu a U)`` of two equal spheres moving
    together along their line of centres, ``r_over_a > 2`` their distance in radii."""

class Scene:
    """A scene (docs/scenes.md), every default resolved. ``Scene(dict)`` takes the keys of a scene file."""

    def __init__(self, scene: Dict[str, object], sets: Optional[List[str]] = None) -> None: ...
    @staticmethod
    def from_toml(path: Union[str, "os.PathLike[str]"], sets: Optional[List[str]] = None) -> "Scene":
        """A scene file; ``sets`` are ``--set KEY=VALUE`` overrides."""
    @staticmethod
    def from_string(text: str, sets: Optional[List[str]] = None, name: str = "<string>") -> "Scene":
        """A scene from TOML text; ``name`` stands for the file in errors."""
    def with_sets(self, sets: List[str]) -> "Scene":
        """This scene with more overrides (a sweep's point, another seed)."""
    def to_toml(self) -> str:
        """The resolved scene (``scene.resolved.toml`` of a run)."""
    def check(self) -> List[str]:
        """What ``dhd check`` prints: warnings, then what the scene needs and costs."""
    def simulation(self) -> "Simulation":
        """A simulation at time 0, the state ``dhd run`` starts from."""
    def __len__(self) -> int: ...
    @property
    def dt(self) -> float:
        """Time step, s."""
    @property
    def steps(self) -> int:
        """Steps a run takes."""

class Simulation:
    """A scene's simulation. The state properties are numpy copies, SI units."""

    def step(self, n: int = 1) -> None:
        """Takes ``n`` steps without the GIL; Ctrl-C raises ``KeyboardInterrupt`` between two steps."""
    def __len__(self) -> int: ...
    @property
    def time(self) -> float:
        """Time, s."""
    @property
    def timestep(self) -> int:
        """Steps taken since time 0."""
    @property
    def dt(self) -> float:
        """Time step, s."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """Centres (N, 3), m."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """Translational velocities (N, 3), m/s."""
    @property
    def angular_velocities(self) -> npt.NDArray[np.float64]:
        """Angular velocities (N, 3), rad/s."""
    @property
    def orientations(self) -> npt.NDArray[np.float64]:
        """Unit quaternions (N, 4) as ``(x, y, z, w)``."""
    @property
    def radii(self) -> npt.NDArray[np.float64]:
        """Radii (N,), m."""
    def loads(self) -> npt.NDArray[np.float64]:
        """Non-hydrodynamic forces and torques now, (N, 6): ``(F, T)`` per sphere, N and N m."""

def run(
    scene: Scene,
    out: Union[str, "os.PathLike[str]"],
    resume: bool = False,
    progress: Optional[bool] = None,
) -> Dict[str, float]:
    """Runs ``scene`` into ``out`` exactly as ``dhd run`` does; returns ``steps``, ``frames``,
    ``wall_seconds``. Ctrl-C writes ``checkpoint.json`` and raises ``KeyboardInterrupt``."""
