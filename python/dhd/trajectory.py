"""Reading a run's trajectory back: the extended XYZ every run writes, or its H5MD file (docs/outputs.md)."""

from __future__ import annotations

import os
import re
from typing import Dict, Optional

import numpy as np

# XYZ column names (Properties=...) and the attribute each is read into
_NAMES = {
    "pos": "positions",
    "radius": "radii",
    "velo": "velocities",
    "omega": "angular_velocities",
    "orientation": "orientations",
    "force": "forces",
    "contact": "contact_forces",
    "stresslet": "stresslets",
    "body": "bodies",
}
# H5MD datasets under /particles/all and their attribute
_H5MD = {
    "position": "positions",
    "velocity": "velocities",
    "angular_velocity": "angular_velocities",
    "orientation": "orientations",
    "force": "forces",
    "contact_force": "contact_forces",
    "stresslet": "stresslets",
    "body": "bodies",
}


class Trajectory:
    """The frames of a run, as arrays with the frame first (SI units).

    Attributes: ``time`` (F,) s and ``step`` (F,); ``positions`` (F, N, 3) m, ``radii`` (F, N) m,
    ``velocities`` (F, N, 3) m/s, ``angular_velocities`` (F, N, 3) rad/s, ``orientations`` (F, N, 4) as
    ``(x, y, z, w)``, ``forces`` (F, N, 3) N (the non-hydrodynamic force), ``contact_forces`` (F, N, 3) N;
    with ``stokesian``, ``stresslets`` (F, N, 6) N m (``xx, yy, zz, xy, xz, yz``); with bodies, ``bodies``
    (F, N) (the body index, -1 for none). ``columns`` holds the same arrays by these names. Every number is the
    file's to the bit (the XYZ is written with shortest round-trip formatting).
    """

    def __init__(self, time: np.ndarray, step: np.ndarray, columns: Dict[str, np.ndarray]):
        self.time = time
        self.step = step
        self.columns = columns
        for name, value in columns.items():
            setattr(self, name, value)

    def __len__(self) -> int:
        return len(self.time)

    def __repr__(self) -> str:
        n = self.positions.shape[1] if len(self) else 0
        return f"Trajectory({len(self)} frames, {n} spheres, t = {self.time[0] if len(self) else 0:g}..{self.time[-1] if len(self) else 0:g} s)"


def _properties(comment: str, path: str, line: int):
    m = re.search(r"Properties=(\S+)", comment)
    if m is None:
        raise ValueError(f"{path}: line {line}: no Properties= in the comment line: not an extended XYZ frame")
    fields = m.group(1).split(":")
    props, col = [], 0
    for k in range(0, len(fields), 3):
        name, kind, width = fields[k], fields[k + 1], int(fields[k + 2])
        props.append((name, kind, col, width))
        col += width
    return props, col


def _value(comment: str, key: str, path: str, line: int) -> str:
    m = re.search(rf"\b{key}=(\S+)", comment)
    if m is None:
        raise ValueError(f"{path}: line {line}: no {key}= in the comment line")
    return m.group(1)


def _read_xyz(path: str) -> Trajectory:
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    times, steps, frames, props = [], [], [], None
    k = 0
    while k < len(lines) and lines[k].strip():
        n = int(lines[k])
        comment = lines[k + 1]
        if len(lines) <= k + 2 + n:
            break  # a frame cut short, its last row without its newline (a run killed mid-write): keep the whole ones
        props, width = _properties(comment, path, k + 2)
        times.append(float(_value(comment, "Time", path, k + 2)))
        steps.append(int(_value(comment, "Step", path, k + 2)))
        rows = [line.split() for line in lines[k + 2 : k + 2 + n]]
        if any(len(r) != width for r in rows):
            raise ValueError(f"{path}: frame at line {k + 1}: rows of {width} columns expected")
        frames.append(rows)
        k += 2 + n
    columns: Dict[str, np.ndarray] = {}
    for name, kind, col, width in props or []:
        if kind == "S":
            continue
        dtype = np.int64 if kind == "I" else np.float64
        data = np.array([[r[col : col + width] for r in rows] for rows in frames], dtype=dtype)
        columns[_NAMES.get(name, name)] = data[..., 0] if width == 1 else data
    return Trajectory(np.array(times), np.array(steps, dtype=np.int64), columns)


def _read_h5md(path: str) -> Trajectory:
    try:
        import h5py
    except ImportError as e:
        raise ImportError(f"{path}: reading H5MD needs h5py (pip install h5py)") from e
    with h5py.File(path, "r") as f:
        group = f["particles/all"]
        columns = {attr: group[name]["value"][()] for name, attr in _H5MD.items() if name in group}
        n_frames = len(group["position/time"])
        radius = group["radius"]
        radii = radius["value"][()] if isinstance(radius, h5py.Group) else radius[()]
        if radii.ndim == 1:
            radii = np.broadcast_to(radii, (n_frames, len(radii)))
        columns["radii"] = radii
        return Trajectory(group["position/time"][()], group["position/step"][()].astype(np.int64), columns)


def read_trajectory(run: "str | os.PathLike[str]", format: Optional[str] = None) -> Trajectory:
    """The trajectory of a run folder (or of a trajectory file itself).

    ``format``: ``"xyz"`` (``trajectory.xyz``, every run has it), ``"h5md"`` (``trajectory.h5``, a run with
    ``output.format`` including ``"h5md"``, read with h5py) or ``None``: the file's extension, or in a folder
    the XYZ.
    """
    path = os.fspath(run)
    if os.path.isdir(path):
        path = os.path.join(path, "trajectory.h5" if format == "h5md" else "trajectory.xyz")
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such trajectory (run the scene first, or name the file)")
    kind = format or ("h5md" if path.endswith((".h5", ".hdf5")) else "xyz")
    if kind not in ("xyz", "h5md"):
        raise ValueError(f'format = "{format}": use "xyz" or "h5md"')
    return _read_h5md(path) if kind == "h5md" else _read_xyz(path)
