"""Per-run statistics (``summary.json``) from a trajectory: pure numpy, no ROS.

A :class:`Trajectory` is the content of ``trajectory.csv`` (one row per frame, frame 0
included).  :func:`summarize` turns it (plus the hull for draft and energy, and the config for
gravity, sea level and the PID target) into a flat dict a person compares runs by:

- ``mean_draft`` (m): depth of the hull's lowest simulation vertex below the mean sea level,
  averaged over the frames;
- ``heave`` / ``roll`` / ``pitch``: ``amplitude`` (half the peak-to-peak range), ``rms``
  (about the mean), ``mean`` and ``period`` (dominant period from a windowed FFT, ``None``
  when the signal does not oscillate); heave in m, angles in degrees (roll, pitch: fixed-axis
  x-y-z Euler angles, REP 103);
- ``drift`` (m): horizontal distance between the first and last centre-of-mass positions,
  ``max_drift`` the largest horizontal distance from the start;
- ``max_tilt`` (deg): largest angle between the body z axis and world z;
- ``capsizes``: how many times the tilt rose through 90 degrees;
- ``energy_start`` / ``energy_end`` (J): kinetic (translation + rotation) plus gravitational
  potential energy relative to the first frame (hydrostatic energy is not included);
- ``quarters``: heave amplitude, roll/pitch rms and maximum tilt in the first and the last
  quarter of the run (does a motion decay or grow?); ``min_draft`` (negative: the hull left
  the water), ``min_top_height`` (the hull's highest point above the sea level; negative:
  fully submerged); ``force_roughness`` / ``torque_roughness``: how jerky the vertical
  hydrostatic force and the torque magnitude are from frame to frame (:func:`roughness`);
- ``manoeuvre`` (with ``manoeuvre.kind`` turning_circle or zigzag): the IMO MSC.137(76)
  figures of :mod:`ship_sim.vessel.manoeuvres` -- advance, transfer, tactical and steady
  turning diameters (m and ship lengths), or the zig-zag's initial turning time and distance
  and first and second overshoot angles (deg) -- with IMO's limits and ``imo_pass``;
- ``hydrodynamics`` (``ship-sim run``, :class:`SummaryWriter`): the model that ran,
  ``linear`` or ``thesis``, and ``note``, the sentence saying why ``linear`` fell back ('').
"""
from __future__ import annotations

import json
import math
import os
from typing import Any, Optional

import numpy as np

from ship_sim.geometry.rotation import euler_angles, quaternion_matrices, tilt_angles
from ship_sim.io.trajectory import state_row, Trajectory
from ship_sim.vessel.manoeuvres import figures_of, ship_length


# --- signals -------------------------------------------------------------------------------

def dominant_period(signal: np.ndarray, dt: float, min_cycles: float = 1.0) -> Optional[float]:
    """Dominant period (s) of a sampled signal: Hann-windowed, zero-padded FFT peak.

    The peak is refined by parabolic interpolation of the log magnitude.  Returns ``None``
    when the signal is constant or the peak lies below ``min_cycles`` cycles in the record.
    """
    x = np.asarray(signal, dtype=float)
    n = len(x)
    if n < 8 or not np.all(np.isfinite(x)):
        return None
    x = x - x.mean()
    scale = max(np.max(np.abs(x)), 1e-300)
    if np.std(x) <= 1e-9 * max(1.0, scale) or np.ptp(x) < 1e-12:
        return None
    x = x - np.polyval(np.polyfit(np.arange(n), x, 1), np.arange(n))  # remove a drift
    window = np.hanning(n)
    size = 1 << int(math.ceil(math.log2(n * 8)))
    spectrum = np.abs(np.fft.rfft(x * window, size))
    freqs = np.fft.rfftfreq(size, dt)
    low = int(math.ceil(min_cycles / (n * dt) / freqs[1]))
    if low >= len(spectrum) - 1:
        return None
    k = low + int(np.argmax(spectrum[low:]))
    if spectrum[k] <= 0.0:
        return None
    if 0 < k < len(spectrum) - 1:
        a, b, c = np.log(spectrum[k - 1:k + 2] + 1e-300)
        denom = a - 2 * b + c
        shift = 0.5 * (a - c) / denom if denom != 0 else 0.0
        freq = (k + float(np.clip(shift, -0.5, 0.5))) * freqs[1]
    else:
        freq = freqs[k]
    return 1.0 / freq if freq > 0 else None


def oscillation(signal: np.ndarray, dt: float) -> dict[str, Optional[float]]:
    """Mean, amplitude (half peak-to-peak), rms about the mean and dominant period."""
    x = np.asarray(signal, dtype=float)
    return {
        'mean': float(np.mean(x)),
        'amplitude': float(0.5 * np.ptp(x)),
        'rms': float(np.sqrt(np.mean((x - x.mean()) ** 2))),
        'period': dominant_period(x, dt),
    }


def _rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean((x - x.mean()) ** 2))) if len(x) else 0.0


def roughness(signal: np.ndarray) -> Optional[float]:
    """rms of the second difference over the rms about the mean (per frame, no unit).

    A smooth signal sampled finely scores near 0 (a sine of angular frequency w sampled every
    dt scores exactly 4 sin^2(w dt / 2)); frame-to-frame jitter scores up to 4.  Thesis figs
    2.2/2.3: render geometry gives a jerkier force than an even proxy mesh.
    """
    x = np.asarray(signal, dtype=float)
    if len(x) < 3:
        return None
    spread = _rms(x)
    if spread <= 1e-12 * max(1.0, float(np.max(np.abs(x)))):
        return None
    return float(np.sqrt(np.mean(np.diff(x, 2) ** 2)) / spread)


def upward_crossings(signal: np.ndarray, level: float) -> int:
    """How many times ``signal`` rises from below ``level`` to at or above it."""
    above = np.asarray(signal) >= level
    return int(np.count_nonzero(~above[:-1] & above[1:]))


# --- the summary ---------------------------------------------------------------------------

def world_vertices(trajectory: Trajectory, vertices: np.ndarray,
                   center: np.ndarray) -> np.ndarray:
    """(n, V, 3) world positions p + R (v - c) of model-frame vertices (thesis 2.6)."""
    rot = quaternion_matrices(trajectory.orientation)
    local = np.asarray(vertices, dtype=float) - np.asarray(center, dtype=float)
    return trajectory.position[:, None, :] + np.einsum('nij,vj->nvi', rot, local)


def energies(trajectory: Trajectory, mass: float, inertia_body: np.ndarray,
             gravity: float) -> np.ndarray:
    """(n,) kinetic + gravitational energy (J) relative to the first frame's height."""
    rot = quaternion_matrices(trajectory.orientation)
    inertia = np.einsum('nij,jk,nlk->nil', rot, np.asarray(inertia_body, float), rot)
    w = trajectory.angular_velocity
    rotational = 0.5 * np.einsum('ni,nij,nj->n', w, inertia, w)
    translational = 0.5 * mass * np.sum(trajectory.velocity ** 2, axis=1)
    potential = mass * gravity * (trajectory.position[:, 2] - trajectory.position[0, 2])
    return translational + rotational + potential


def target_path(config: Any, time: np.ndarray) -> Optional[np.ndarray]:
    """(n, 3) PID target position at each time, or ``None`` when no position target acts."""
    if not config['pid.enabled'] or not any(k > 0 for k in config['pid.kp']):
        return None
    times = np.asarray(config['pid.trajectory_times'], dtype=float)
    time = np.asarray(time, dtype=float)
    if len(times) == 0:
        return np.tile(np.asarray(config['pid.target_position'], float), (len(time), 1))
    keys = np.asarray(config['pid.trajectory_positions'], dtype=float).reshape(-1, 3)
    return np.stack([np.interp(time, times, keys[:, i]) for i in range(3)], axis=1)


def summarize(trajectory: Trajectory, hull: Any = None, config: Any = None) -> dict[str, Any]:
    """Statistics of one run (see the module docstring); hull/config add draft and energy."""
    n = trajectory.frames
    dt = float(np.median(np.diff(trajectory.time))) if n > 1 else 1.0
    angles = np.degrees(np.unwrap(euler_angles(trajectory.orientation), axis=0))
    tilt = np.degrees(tilt_angles(trajectory.orientation))
    horizontal = trajectory.position[:, :2] - trajectory.position[0, :2]
    distance = np.linalg.norm(horizontal, axis=1)
    summary: dict[str, Any] = {
        'frames': n,
        'duration': float(trajectory.time[-1] - trajectory.time[0]),
        'heave': oscillation(trajectory.position[:, 2], dt),
        'roll': oscillation(angles[:, 0], dt),
        'pitch': oscillation(angles[:, 1], dt),
        'yaw_change': float(angles[-1, 2] - angles[0, 2]),
        'drift': float(distance[-1]),
        'max_drift': float(distance.max()),
        'max_tilt': float(tilt.max()),
        'capsizes': upward_crossings(tilt, 90.0),
        'final_tilt': float(tilt[-1]),
        'max_speed': float(np.linalg.norm(trajectory.velocity, axis=1).max()),
        'max_angular_speed': float(np.linalg.norm(trajectory.angular_velocity, axis=1).max()),
        'finite': bool(np.all(np.isfinite(trajectory.position))),
    }
    quarter = max(1, n // 4)
    early, late = slice(0, quarter), slice(n - quarter, n)
    summary['quarters'] = {
        'heave_amplitude': [float(0.5 * np.ptp(trajectory.position[s, 2])) for s in (early, late)],
        'roll_rms': [_rms(angles[s, 0]) for s in (early, late)],
        'pitch_rms': [_rms(angles[s, 1]) for s in (early, late)],
        'max_tilt': [float(tilt[s].max()) for s in (early, late)],
    }
    summary['force_roughness'] = roughness(trajectory.force[:, 2])
    summary['torque_roughness'] = roughness(np.linalg.norm(trajectory.torque, axis=1))
    summary['max_horizontal_speed'] = float(
        np.linalg.norm(trajectory.velocity[:, :2], axis=1).max())
    sea_level = float(config['ocean.sea_level']) if config is not None else 0.0
    if hull is not None:
        step = max(1, len(hull.vertices) // 4000)  # cap the work on dense hulls
        world = world_vertices(trajectory, hull.vertices[::step], hull.center_of_mass)
        keel = world[:, :, 2].min(axis=1)
        summary['mean_draft'] = float(np.mean(sea_level - keel))
        summary['min_draft'] = float(np.min(sea_level - keel))
        summary['min_top_height'] = float(np.min(world[:, :, 2].max(axis=1) - sea_level))
        gravity = float(config['gravity']) if config is not None else 9.8
        energy = energies(trajectory, float(hull.total_mass), hull.inertia, gravity)
        summary['energy_start'] = float(energy[0])
        summary['energy_end'] = float(energy[-1])
    if config is not None:
        target = target_path(config, trajectory.time)
        if target is not None:
            summary['tracking'] = tracking(trajectory, target)
        if config['manoeuvre.kind'] != 'none' and hull is not None:
            summary['manoeuvre'] = manoeuvre(trajectory, hull, config)
    return summary


def manoeuvre(trajectory: Trajectory, hull: Any, config: Any) -> dict[str, Any]:
    """The IMO figures of the run's manoeuvre (``manoeuvre.*``), the heading from the yaw."""
    yaw = euler_angles(trajectory.orientation)[:, 2]
    return figures_of(config['manoeuvre.kind'], trajectory.time, trajectory.position, yaw,
                      float(config['manoeuvre.start_time']),
                      float(config['manoeuvre.check_angle']), ship_length(hull))


def tracking(trajectory: Trajectory, target: np.ndarray) -> dict[str, float]:
    """PID tracking along the main direction of target motion: lag and overshoot (m).

    ``max_lag``: largest distance the ship trails behind the target; ``max_overshoot``:
    largest distance it runs ahead; ``final_error``: 3-D distance at the last frame.
    """
    motion = target[-1] - target[0]
    span = np.linalg.norm(motion[:2])
    direction = motion / np.linalg.norm(motion) if np.linalg.norm(motion) > 0 else None
    if direction is None or span == 0:
        error = np.linalg.norm(trajectory.position - target, axis=1)
        return {'max_lag': float(error.max()), 'max_overshoot': 0.0,
                'final_error': float(error[-1]), 'lag_frame': int(np.argmax(error)),
                'overshoot_frame': 0}
    ahead = (trajectory.position - target) @ direction  # > 0: the ship is ahead of the target
    return {
        'max_lag': float(max(0.0, -ahead.min())),
        'lag_frame': int(np.argmin(ahead)),
        'max_overshoot': float(max(0.0, ahead.max())),
        'overshoot_frame': int(np.argmax(ahead)),
        'final_error': float(np.linalg.norm(trajectory.position[-1] - target[-1])),
    }


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_summary(summary: dict[str, Any], path: str) -> None:
    """Write ``summary`` as indented JSON (non-finite numbers become null)."""
    with open(path, 'w', encoding='utf-8') as stream:
        json.dump(_jsonable(summary), stream, indent=2)
        stream.write('\n')


class SummaryWriter:
    """Run writer (``open(out_dir, sim)``, ``write(state)``, ``close()``) for summary.json."""

    filename = 'summary.json'

    def __init__(self, args: Any = None) -> None:
        self._rows: list[list[float]] = []
        self._sim = None
        self._dir = ''
        self.summary: Optional[dict[str, Any]] = None

    def open(self, out_dir: str, sim: Any) -> None:
        self._dir, self._sim, self._rows = out_dir, sim, []

    def write(self, state: Any) -> None:
        self._rows.append(state_row(state))

    def close(self) -> None:
        if not self._rows:
            return
        trajectory = Trajectory.from_array(np.array(self._rows))
        self.summary = summarize(trajectory, self._sim.hull, self._sim.config)
        self.summary['hydrodynamics'] = {     # what ran, not only what was asked for
            'model': 'thesis' if self._sim.hydrodynamics is None else 'linear',
            'note': self._sim.hydrodynamics_note}
        write_summary(self.summary, os.path.join(self._dir, 'summary.json'))
