"""Rotations: unit quaternions (x, y, z, w; body -> world) and the matrices and angles of them.

Numpy functions here work on arrays of quaternions; the compiled kernel's scalar versions are
in :mod:`ship_sim.dynamics.kernel`.  Angles follow REP 103: fixed-axis roll-pitch-yaw
(``R = Rz(yaw) Ry(pitch) Rx(roll)``), yaw counter-clockwise from +x.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np


def quaternion_matrices(q: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (n, 4) quaternions x, y, z, w (normalised here)."""
    q = np.asarray(q, dtype=float).reshape(-1, 4)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)


def euler_angles(q: np.ndarray) -> np.ndarray:
    """(n, 3) roll, pitch, yaw in rad: fixed-axis x-y-z (R = Rz(yaw) Ry(pitch) Rx(roll))."""
    m = quaternion_matrices(q)
    roll = np.arctan2(m[:, 2, 1], m[:, 2, 2])
    pitch = np.arcsin(np.clip(-m[:, 2, 0], -1.0, 1.0))
    yaw = np.arctan2(m[:, 1, 0], m[:, 0, 0])
    return np.stack([roll, pitch, yaw], axis=1)


def tilt_angles(q: np.ndarray) -> np.ndarray:
    """(n,) angle between the body z axis and world z, rad (0 upright, pi upside down)."""
    m = quaternion_matrices(q)
    return np.arccos(np.clip(m[:, 2, 2], -1.0, 1.0))


def rotation_matrix(quaternion: Sequence[float]) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion ``(x, y, z, w)`` (body -> world)."""
    x, y, z, w = (float(c) for c in quaternion)
    return np.array([
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
        [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
        [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
    ])


def yaw_from_quaternion(quaternion: Sequence[float]) -> float:
    """Yaw (rad, counter-clockwise about world z from +x) of a quaternion ``(x, y, z, w)``.

    The fixed-axis x-y-z (roll, pitch, yaw) convention of REP 103; the quaternion need not be
    normalised.
    """
    x, y, z, w = (float(c) for c in quaternion)
    return math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """Unit quaternion ``(x, y, z, w)`` of a pure rotation by ``yaw`` (rad) about z."""
    return (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))
