"""``trajectory.csv`` and ``params.yaml``: the run directory's two always-written files.

One row per frame (frame 0 included), the columns of :data:`COLUMNS` (SI units, world frame:
time, centre-of-mass position, body -> world quaternion x y z w, velocity, angular velocity,
hydrostatic force and its torque about the centre of mass).  Floats are written with
``repr``, which round-trips float64 exactly, so a trajectory read back is bit-identical to
the simulated one.  This module is the only place the format is defined: the writer of
``ship-sim run`` and of the thesis' experiments, and the reader of every analysis, use it.
"""
from __future__ import annotations

from dataclasses import dataclass
import os
from typing import Any, Optional

import numpy as np

from ship_sim.config import Config
from ship_sim.errors import ShipSimError
from ship_sim.hull.loading import load_hull

COLUMNS = ('t', 'x', 'y', 'z', 'qx', 'qy', 'qz', 'qw', 'vx', 'vy', 'vz', 'wx', 'wy', 'wz',
           'fx', 'fy', 'fz', 'tx', 'ty', 'tz')
CSV_HEADER = ','.join(COLUMNS)


@dataclass(frozen=True)
class Trajectory:
    """Per-frame state arrays (world frame, SI units)."""

    time: np.ndarray              # (n,) s
    position: np.ndarray          # (n, 3) m, centre of mass
    orientation: np.ndarray       # (n, 4) unit quaternions x, y, z, w (body -> world)
    velocity: np.ndarray          # (n, 3) m/s
    angular_velocity: np.ndarray  # (n, 3) rad/s
    force: np.ndarray             # (n, 3) N, hydrostatic
    torque: np.ndarray            # (n, 3) N m, hydrostatic about the COM

    @property
    def frames(self) -> int:
        return len(self.time)

    @classmethod
    def from_array(cls, data: np.ndarray) -> 'Trajectory':
        data = np.atleast_2d(np.asarray(data, dtype=float))
        return cls(data[:, 0].copy(), data[:, 1:4].copy(), data[:, 4:8].copy(),
                   data[:, 8:11].copy(), data[:, 11:14].copy(), data[:, 14:17].copy(),
                   data[:, 17:20].copy())

    @classmethod
    def from_states(cls, states: list) -> 'Trajectory':
        """Build from :class:`ship_sim.dynamics.simulation.ShipState` objects."""
        rows = [state_row(s) for s in states]
        return cls.from_array(np.array(rows, dtype=float).reshape(len(rows), len(COLUMNS)))


def state_row(state: Any) -> list[float]:
    """One trajectory.csv row (the COLUMNS order) for a ShipState."""
    return [float(state.time), *map(float, state.position), *map(float, state.orientation),
            *map(float, state.velocity), *map(float, state.angular_velocity),
            *map(float, state.force), *map(float, state.torque)]


def load_trajectory(path: str) -> Trajectory:
    """Read ``trajectory.csv`` (header ``t,x,y,z,qx,...``); raise ShipSimError if unusable."""
    try:
        with open(path, encoding='utf-8') as stream:
            header = stream.readline().strip().split(',')
    except OSError:
        raise ShipSimError(f"trajectory file '{path}' cannot be read.") from None
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise ShipSimError(
            f"trajectory file '{path}' expects columns {','.join(COLUMNS)}, lacks "
            f"{','.join(missing)}.")
    data = np.loadtxt(path, delimiter=',', skiprows=1, ndmin=2)
    if data.shape[0] == 0:
        raise ShipSimError(f"trajectory file '{path}' has no rows.")
    index = [header.index(c) for c in COLUMNS]
    return Trajectory.from_array(data[:, index])


class TrajectoryCsvWriter:
    """``trajectory.csv``: time, COM pose, velocities, hydrostatic force and torque."""

    filename = 'trajectory.csv'

    def __init__(self, args: Any = None) -> None:
        self._file = None

    def open(self, out_dir: str, sim: Any) -> None:
        self._file = open(os.path.join(out_dir, self.filename), 'w', encoding='utf-8',
                          newline='\n')
        self._file.write(CSV_HEADER + '\n')

    def write(self, state: Any) -> None:
        self._file.write(','.join(repr(v) for v in state_row(state)) + '\n')

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


class ParamsYamlWriter:
    """``params.yaml``: the configuration of the run (``config.to_params_yaml()``)."""

    filename = 'params.yaml'

    def __init__(self, args: Optional[Any] = None) -> None:
        pass

    def open(self, out_dir: str, sim: Any) -> None:
        with open(os.path.join(out_dir, self.filename), 'w', encoding='utf-8') as stream:
            stream.write(sim.config.to_params_yaml())

    def write(self, state: Any) -> None:
        pass

    def close(self) -> None:
        pass


def load_run(run_dir: str) -> tuple[Trajectory, Any, Any]:
    """(Trajectory, Config, Hull or None) of a run directory written by ``ship-sim run``."""
    trajectory = load_trajectory(os.path.join(run_dir, 'trajectory.csv'))
    params = os.path.join(run_dir, 'params.yaml')
    config = Config.load([params]) if os.path.exists(params) else Config()
    try:
        hull = load_hull(config)
    except ShipSimError:
        hull = None
    return trajectory, config, hull
