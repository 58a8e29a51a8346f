"""Rotations: unit quaternions (x, y, z, w; body -> world) and the matrices and angles of them.

The one set of rotation formulas of the package.  The scalar functions are numba-compiled
(``inline='always'``: the compiled kernel inlines them, and they are callable from Python
too; scalars in, tuples out, nothing allocated); the array functions below them apply the
same formulas to many quaternions.  Angles follow REP 103: fixed-axis roll-pitch-yaw
(``R = Rz(yaw) Ry(pitch) Rx(roll)``), yaw counter-clockwise from +x.
"""
from __future__ import annotations

import math
from typing import Sequence

from numba import njit
import numpy as np


# --- scalar functions (compiled) ------------------------------------------------------------

@njit(cache=True, inline='always')
def quat_multiply(ax, ay, az, aw, bx, by, bz, bw):
    """Hamilton product a b of x, y, z, w quaternions."""
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


@njit(cache=True, inline='always')
def quat_exp(wx, wy, wz, dt):
    """Unit quaternion of the rotation by angle |w| dt about w (thesis 2.6: Rodrigues)."""
    norm = math.sqrt(wx * wx + wy * wy + wz * wz)
    half = 0.5 * norm * dt
    if abs(half) < 1e-6:
        s = 0.5 * dt * (1.0 - half * half / 6.0)   # sin(half)/|w|, series
    else:
        s = math.sin(half) / norm
    return s * wx, s * wy, s * wz, math.cos(half)


@njit(cache=True, inline='always')
def quat_normalized(x, y, z, w):
    """The quaternion divided by its norm (as one multiplication by 1/norm per component)."""
    inv = 1.0 / math.sqrt(x * x + y * y + z * z + w * w)
    return x * inv, y * inv, z * inv, w * inv


@njit(cache=True, inline='always')
def fill_rotation(x, y, z, w, rot):
    """Fill rot (3, 3) with the rotation matrix of the unit quaternion (x, y, z, w)."""
    rot[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    rot[0, 1] = 2.0 * (x * y - z * w)
    rot[0, 2] = 2.0 * (x * z + y * w)
    rot[1, 0] = 2.0 * (x * y + z * w)
    rot[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    rot[1, 2] = 2.0 * (y * z - x * w)
    rot[2, 0] = 2.0 * (x * z - y * w)
    rot[2, 1] = 2.0 * (y * z + x * w)
    rot[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@njit(cache=True, inline='always')
def rotate(rot, x, y, z):
    """rot v: a body-frame vector in the world."""
    return (rot[0, 0] * x + rot[0, 1] * y + rot[0, 2] * z,
            rot[1, 0] * x + rot[1, 1] * y + rot[1, 2] * z,
            rot[2, 0] * x + rot[2, 1] * y + rot[2, 2] * z)


@njit(cache=True, inline='always')
def rotate_back(rot, x, y, z):
    """rot^T v: a world vector in the body frame."""
    return (rot[0, 0] * x + rot[1, 0] * y + rot[2, 0] * z,
            rot[0, 1] * x + rot[1, 1] * y + rot[2, 1] * z,
            rot[0, 2] * x + rot[1, 2] * y + rot[2, 2] * z)


@njit(cache=True, inline='always')
def rotate_diagonal(rot, d0, d1, d2, x, y, z):
    """rot diag(d) rot^T v: a body-diagonal tensor (e.g. inertia, thesis 2.4) applied in the
    world, rotated and not re-summed."""
    bx, by, bz = rotate_back(rot, x, y, z)
    return rotate(rot, bx * d0, by * d1, bz * d2)


@njit(cache=True, inline='always')
def axis_heading(rot, ax, ay, az):
    """Heading (rad, counter-clockwise about world z from +x) of body axis a = rot a_body."""
    return math.atan2(rot[1, 0] * ax + rot[1, 1] * ay + rot[1, 2] * az,
                      rot[0, 0] * ax + rot[0, 1] * ay + rot[0, 2] * az)


@njit(cache=True, inline='always')
def quat_yaw(x, y, z, w):
    """REP 103 yaw of the quaternion (x, y, z, w), rad; it need not be normalised."""
    return math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)


@njit(cache=True)
def _fill_rotations(q, out):
    for k in range(q.shape[0]):
        fill_rotation(q[k, 0], q[k, 1], q[k, 2], q[k, 3], out[k])


# --- array functions ------------------------------------------------------------------------

def quaternion_matrices(q: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (n, 4) quaternions x, y, z, w (normalised here)."""
    q = np.asarray(q, dtype=float).reshape(-1, 4)
    q = np.ascontiguousarray(q / np.linalg.norm(q, axis=1, keepdims=True))
    out = np.empty((q.shape[0], 3, 3))
    _fill_rotations(q, out)
    return out


def rotation_matrix(quaternion: Sequence[float]) -> np.ndarray:
    """Rotation matrix (3, 3) of a unit quaternion ``(x, y, z, w)`` (body -> world)."""
    x, y, z, w = (float(c) for c in quaternion)
    rot = np.empty((3, 3))
    fill_rotation(x, y, z, w, rot)
    return rot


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


def yaw_from_quaternion(quaternion: Sequence[float]) -> float:
    """Yaw (rad, counter-clockwise about world z from +x) of a quaternion ``(x, y, z, w)``.

    The fixed-axis x-y-z (roll, pitch, yaw) convention of REP 103; the quaternion need not be
    normalised.
    """
    x, y, z, w = (float(c) for c in quaternion)
    return float(quat_yaw(x, y, z, w))


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """Unit quaternion ``(x, y, z, w)`` of a pure rotation by ``yaw`` (rad) about z."""
    return (0.0, 0.0, math.sin(0.5 * yaw), math.cos(0.5 * yaw))
