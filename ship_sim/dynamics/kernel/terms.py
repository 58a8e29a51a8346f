"""Control and damping terms of the kernel (thesis 2.24 PID, heading controller, damping).

- The PID position and integral force and the heading torque at the current pose
  (:func:`control`), added to the kick's forces.
- The error integrals over a drift (:func:`integrals_before` / :func:`integrals_after`):
  ``int (p_target(t) - p) dt`` (exact for a constant or piecewise-linear target, clamped per
  axis), the heading error by the trapezoid rule.
- The velocity flow, ``dt/2`` before and after each kick (:func:`velocity_flow`): the linear,
  velocity-dependent terms solved in closed form, per axis
  ``v' = -(kd/M + c) v + kd/M v_target`` (PID derivative + linear damping), the thesis'
  angular damping as omega (or L) times ``(1 - c)^(kick fraction / 2)`` (so one whole solver
  step removes the fraction c, as in the thesis), and the heading derivative term
  ``-kd omega_z`` as the exact exponential of its rank-one matrix.
"""
from __future__ import annotations

import math

from numba import njit

from ship_sim.dynamics.control import keyframe_target, wrap_angle
from ship_sim.dynamics.kernel.rigid import state_matrix, world_inverse_inertia_apply
from ship_sim.dynamics.layout import (C_FORCE, C_TORQUE_Z, M_FIXED_VELOCITY, M_ROTATION,
                                      M_TRAJECTORY, P_ANGULAR_DAMPING, P_BOW, P_HEADING_KD,
                                      P_HEADING_KI, P_HEADING_KP, P_HEADING_TARGET,
                                      P_INTEGRAL_LIMIT, P_KD, P_KI, P_KP, P_LINEAR_DAMPING, P_MASS,
                                      P_TARGET_POS, P_TARGET_VEL, ROTATION_MOMENTUM, S_HEADING,
                                      S_INTEGRAL, S_MOMENTUM, S_OMEGA, S_POS, S_TIME, S_VEL)
from ship_sim.geometry.rotation import axis_heading


@njit(cache=True, inline='always')
def target(params, modes, key_times, key_pos, t, out_p, out_v):
    """PID target position and velocity at time t (fixed or keyframe trajectory)."""
    if modes[M_TRAJECTORY] != 0:
        keyframe_target(key_times, key_pos, t, out_p, out_v)
    else:
        for i in range(3):
            out_p[i] = params[P_TARGET_POS + i]
            out_v[i] = params[P_TARGET_VEL + i]
    if modes[M_FIXED_VELOCITY] != 0:
        for i in range(3):
            out_v[i] = params[P_TARGET_VEL + i]


@njit(cache=True, inline='always')
def heading_error(state, params, rot):
    """Wrapped yaw error of the model x (bow) axis, rad; fills rot."""
    state_matrix(state, rot)
    yaw = axis_heading(rot, params[P_BOW], params[P_BOW + 1], params[P_BOW + 2])
    return wrap_angle(params[P_HEADING_TARGET] - yaw)


@njit(cache=True, inline='always')
def integrals_before(state, dt, params, modes, key_times, key_pos, rot, tp, tv):
    """Error integrals over a drift of dt, part 1; returns the heading error at its start.

    PID: ``int_0^dt (p_t(t + s) - p - v s) ds`` with the target by the trapezoid rule (exact
    for a constant or piecewise-linear target), clamped per axis (anti-windup).
    """
    t = state[S_TIME]
    if params[P_KI] != 0.0 or params[P_KI + 1] != 0.0 or params[P_KI + 2] != 0.0:
        target(params, modes, key_times, key_pos, t, tp, tv)
        a0 = tp[0]
        a1 = tp[1]
        a2 = tp[2]
        target(params, modes, key_times, key_pos, t + dt, tp, tv)
        limit = params[P_INTEGRAL_LIMIT]
        for i in range(3):
            target_mean = 0.5 * ((a0 if i == 0 else (a1 if i == 1 else a2)) + tp[i])
            value = state[S_INTEGRAL + i] + dt * (
                target_mean - state[S_POS + i] - 0.5 * dt * state[S_VEL + i])
            if limit > 0.0:
                value = min(max(value, -limit), limit)   # anti-windup
            state[S_INTEGRAL + i] = value
    return heading_error(state, params, rot)


@njit(cache=True, inline='always')
def integrals_after(state, dt, params, rot, e0):
    """Error integrals, part 2: heading error integral by the trapezoid rule over the drift."""
    e1 = heading_error(state, params, rot)
    state[S_HEADING] += 0.5 * dt * (e0 + e1)


@njit(cache=True, inline='always')
def _linear_flow(state, dt, params, modes, key_times, key_pos, tp, tv):
    """PID derivative + linear damping: each velocity relaxes exactly towards its target."""
    mass = params[P_MASS]
    c_lin = params[P_LINEAR_DAMPING]
    have_kd = params[P_KD] != 0.0 or params[P_KD + 1] != 0.0 or params[P_KD + 2] != 0.0
    if have_kd or c_lin != 0.0:
        target(params, modes, key_times, key_pos, state[S_TIME], tp, tv)
        for i in range(3):
            kd_m = params[P_KD + i] / mass
            rate = kd_m + c_lin
            if rate > 0.0:
                v_inf = kd_m * tv[i] / rate
                state[S_VEL + i] = v_inf + (state[S_VEL + i] - v_inf) * math.exp(-rate * dt)


@njit(cache=True, inline='always')
def velocity_flow(state, dt, fraction, params, modes, key_times, key_pos, rot, tp, tv):
    """Exact flow over dt of the linear velocity terms (PID derivative, damping, heading kd).

    ``fraction`` is dt / h, for the per-solver-step angular damping (1 - c)^fraction.
    """
    _linear_flow(state, dt, params, modes, key_times, key_pos, tp, tv)
    momentum = modes[M_ROTATION] == ROTATION_MOMENTUM
    c_ang = params[P_ANGULAR_DAMPING]
    if c_ang > 0.0:
        factor = 0.0 if c_ang >= 1.0 else math.exp(fraction * math.log1p(-c_ang))
        base = S_MOMENTUM if momentum else S_OMEGA
        for i in range(3):
            state[base + i] *= factor
    kd_h = params[P_HEADING_KD]
    if kd_h > 0.0:
        state_matrix(state, rot)
        ux, uy, uz = world_inverse_inertia_apply(rot, params, 0.0, 0.0, 1.0)  # I_w^-1 e_z
        growth = math.expm1(-kd_h * uz * dt)    # exp(lambda dt) - 1, lambda = -kd u_z
        if momentum:
            wz = ux * state[S_MOMENTUM] + uy * state[S_MOMENTUM + 1] + uz * state[
                S_MOMENTUM + 2]
            state[S_MOMENTUM + 2] += growth * wz / uz
        else:
            scale = growth * state[S_OMEGA + 2] / uz
            state[S_OMEGA] += scale * ux
            state[S_OMEGA + 1] += scale * uy
            state[S_OMEGA + 2] += scale * uz


@njit(cache=True, inline='always')
def control(state, params, modes, key_times, key_pos, rot, tp, tv, out):
    """PID (2.24) position and integral force and the heading torque at the current pose.

    Into ``out`` (:data:`ship_sim.dynamics.layout.CONTROL`): the force (N, world) and the
    torque about world z (N m).  The velocity terms (kd) are exact flows in
    :func:`velocity_flow`.
    """
    target(params, modes, key_times, key_pos, state[S_TIME], tp, tv)
    for i in range(3):
        out[C_FORCE + i] = (params[P_KP + i] * (tp[i] - state[S_POS + i])
                            + params[P_KI + i] * state[S_INTEGRAL + i])
    error = heading_error(state, params, rot)
    out[C_TORQUE_Z] = params[P_HEADING_KP] * error + params[P_HEADING_KI] * state[S_HEADING]


@njit(cache=True, inline='always')
def switches(params):
    """What is switched on, decided once per frame: (integral, heading integral, control,
    velocity flow)."""
    need_integral = (params[P_KI] != 0.0 or params[P_KI + 1] != 0.0 or params[P_KI + 2] != 0.0
                     or params[P_HEADING_KI] != 0.0)
    need_heading_integral = params[P_HEADING_KI] != 0.0
    need_control = (need_integral or params[P_KP] != 0.0 or params[P_KP + 1] != 0.0
                    or params[P_KP + 2] != 0.0 or params[P_HEADING_KP] != 0.0)
    need_flow = (params[P_KD] != 0.0 or params[P_KD + 1] != 0.0 or params[P_KD + 2] != 0.0
                 or params[P_LINEAR_DAMPING] != 0.0 or params[P_ANGULAR_DAMPING] != 0.0
                 or params[P_HEADING_KD] != 0.0)
    return need_integral, need_heading_integral, need_control, need_flow
