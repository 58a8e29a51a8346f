"""Rigid-body flows of the kernel: the drift of the pose and the velocity change of a kick.

drift ``dt``
    ``p += v dt`` (thesis 2.8) and the ocean time ``t += dt``.  Rotation mode ``thesis``:
    ``R <- R(omega, dt) R`` (2.6/2.7, the unit-quaternion exponential: the same rotation as
    Rodrigues' formula), omega frozen.  Mode ``momentum``: the free rigid body with world
    angular momentum L frozen, by the symmetric splitting of its kinetic energy over the
    principal axes (Dullweber, Leimkuhler, McLachlan 1997: rotations about body axes 1, 2, 3,
    2, 1), which conserves L exactly and the energy to O(dt^2) without drift.  The quaternion
    is renormalised after every drift, so R stays orthonormal.
kick ``dt``
    ``v += F dt / M`` (2.9) and ``omega += I_w^-1 tau dt`` (2.5, ``thesis``) or
    ``L += tau dt`` (``momentum``), with ``I_w^-1 = R I_b^-1 R^T``.

The body frame is the principal frame of the inertia tensor (COM origin).  Everything works
in place on the state vector (:data:`ship_sim.dynamics.layout.STATE`).
"""
from __future__ import annotations

import math

from numba import njit

from ship_sim.dynamics.layout import (M_ROTATION, P_INERTIA, P_INV_INERTIA, P_MASS,
                                      ROTATION_THESIS, S_MOMENTUM, S_OMEGA, S_POS, S_QUAT,
                                      S_TIME, S_VEL)
from ship_sim.geometry.rotation import (fill_rotation, quat_exp, quat_multiply, quat_normalized,
                                        rotate_back, rotate_diagonal)


@njit(cache=True, inline='always')
def state_matrix(state, rot):
    """Fill rot with the rotation matrix of the state's quaternion (no slicing)."""
    fill_rotation(state[S_QUAT], state[S_QUAT + 1], state[S_QUAT + 2], state[S_QUAT + 3], rot)


@njit(cache=True, inline='always')
def _store_quat(state, x, y, z, w):
    state[S_QUAT] = x
    state[S_QUAT + 1] = y
    state[S_QUAT + 2] = z
    state[S_QUAT + 3] = w


@njit(cache=True, inline='always')
def world_inverse_inertia_apply(rot, params, vx, vy, vz):
    """I_w^-1 v = R diag(1/I) R^T v (thesis 2.4 rotated, not re-summed)."""
    return rotate_diagonal(rot, params[P_INV_INERTIA], params[P_INV_INERTIA + 1],
                           params[P_INV_INERTIA + 2], vx, vy, vz)


@njit(cache=True, inline='always')
def world_inertia_apply(rot, params, vx, vy, vz):
    """I_w v = R diag(I) R^T v."""
    return rotate_diagonal(rot, params[P_INERTIA], params[P_INERTIA + 1],
                           params[P_INERTIA + 2], vx, vy, vz)


@njit(cache=True, inline='always')
def _rotate_world(state, wx, wy, wz, dt):
    """R <- R(w, dt) R (world-frame angular velocity), thesis (2.10)."""
    ex, ey, ez, ew = quat_exp(wx, wy, wz, dt)
    x, y, z, w = quat_multiply(ex, ey, ez, ew, state[S_QUAT], state[S_QUAT + 1],
                               state[S_QUAT + 2], state[S_QUAT + 3])
    x, y, z, w = quat_normalized(x, y, z, w)
    _store_quat(state, x, y, z, w)


@njit(cache=True, inline='always')
def _body_turn(qx, qy, qz, qw, p0, p1, p2, axis, angle):
    """Turn about principal body axis ``axis`` by ``angle``: q <- q (x) exp, Pi <- E^T Pi.

    Pi = R^T L is the body-frame angular momentum (its ``axis`` component is unchanged).
    """
    sh = math.sin(0.5 * angle)
    ch = math.cos(0.5 * angle)
    s = 2.0 * sh * ch                                  # sin(angle)
    c = 1.0 - 2.0 * sh * sh                            # cos(angle)
    if axis == 0:
        qx, qy, qz, qw = quat_multiply(qx, qy, qz, qw, sh, 0.0, 0.0, ch)
        p1, p2 = c * p1 + s * p2, c * p2 - s * p1
    elif axis == 1:
        qx, qy, qz, qw = quat_multiply(qx, qy, qz, qw, 0.0, sh, 0.0, ch)
        p0, p2 = c * p0 - s * p2, s * p0 + c * p2
    else:
        qx, qy, qz, qw = quat_multiply(qx, qy, qz, qw, 0.0, 0.0, sh, ch)
        p0, p1 = c * p0 + s * p1, c * p1 - s * p0
    return qx, qy, qz, qw, p0, p1, p2


@njit(cache=True, inline='always')
def _free_drift(state, dt, params, rot):
    """Free rigid body for dt with world L fixed: T1(dt/2) T2(dt/2) T3(dt) T2(dt/2) T1(dt/2).

    T_i = Pi_i^2 / (2 I_i) is a rotation about principal axis i at rate Pi_i / I_i (exact);
    the symmetric sequence is second order, conserves L exactly and the energy to O(dt^2).
    """
    state_matrix(state, rot)
    p0, p1, p2 = rotate_back(rot, state[S_MOMENTUM], state[S_MOMENTUM + 1],
                             state[S_MOMENTUM + 2])                     # Pi = R^T L
    qx = state[S_QUAT]
    qy = state[S_QUAT + 1]
    qz = state[S_QUAT + 2]
    qw = state[S_QUAT + 3]
    i0 = params[P_INV_INERTIA] * dt
    i1 = params[P_INV_INERTIA + 1] * dt
    i2 = params[P_INV_INERTIA + 2] * dt
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 0, 0.5 * p0 * i0)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 1, 0.5 * p1 * i1)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 2, p2 * i2)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 1, 0.5 * p1 * i1)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 0, 0.5 * p0 * i0)
    qx, qy, qz, qw = quat_normalized(qx, qy, qz, qw)
    _store_quat(state, qx, qy, qz, qw)


@njit(cache=True, inline='always')
def drift(state, dt, params, modes, rot):
    """Positions, rotation and ocean time advance by dt, velocities frozen (2.8, 2.10)."""
    for i in range(3):
        state[S_POS + i] += state[S_VEL + i] * dt          # thesis (2.8)
    if modes[M_ROTATION] == ROTATION_THESIS:
        _rotate_world(state, state[S_OMEGA], state[S_OMEGA + 1], state[S_OMEGA + 2], dt)
    else:
        _free_drift(state, dt, params, rot)
    state[S_TIME] += dt


@njit(cache=True, inline='always')
def apply_load(state, dt, params, modes, rot, fx, fy, fz, tx, ty, tz):
    """Velocities change by dt under the world force F and torque tau (2.9, 2.5 / L += tau dt)."""
    inv_m = dt / params[P_MASS]
    state[S_VEL] += fx * inv_m                               # thesis (2.9)
    state[S_VEL + 1] += fy * inv_m
    state[S_VEL + 2] += fz * inv_m
    if modes[M_ROTATION] == ROTATION_THESIS:
        ax, ay, az = world_inverse_inertia_apply(rot, params, tx, ty, tz)
        state[S_OMEGA] += ax * dt                            # thesis (2.5)
        state[S_OMEGA + 1] += ay * dt
        state[S_OMEGA + 2] += az * dt
    else:
        state[S_MOMENTUM] += tx * dt                         # L += tau dt
        state[S_MOMENTUM + 1] += ty * dt
        state[S_MOMENTUM + 2] += tz * dt


@njit(cache=True)
def sync_angular(state, params, modes, rot):
    """Make omega and L consistent (L = I_w omega) from the mode's own variable."""
    state_matrix(state, rot)
    if modes[M_ROTATION] == ROTATION_THESIS:
        lx, ly, lz = world_inertia_apply(rot, params, state[S_OMEGA], state[S_OMEGA + 1],
                                         state[S_OMEGA + 2])
        state[S_MOMENTUM] = lx
        state[S_MOMENTUM + 1] = ly
        state[S_MOMENTUM + 2] = lz
    else:
        wx, wy, wz = world_inverse_inertia_apply(rot, params, state[S_MOMENTUM],
                                                 state[S_MOMENTUM + 1], state[S_MOMENTUM + 2])
        state[S_OMEGA] = wx
        state[S_OMEGA + 1] = wy
        state[S_OMEGA + 2] = wz
