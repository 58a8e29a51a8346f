"""The frame driver: all solver sub-steps x all triangles of one frame in ONE compiled call.

:func:`advance_frame` advances the rigid body by ``substeps`` solver steps of size ``h``;
each solver step is the palindromic drift/kick sequence of
:func:`ship_sim.dynamics.integrators.stage_coefficients` (leapfrog 2.13, composition 2.14,
composition6): a drift (:func:`ship_sim.dynamics.kernel.rigid.drift`, with the controller's
error integrals over it), then a kick framed by two half velocity flows
(:func:`ship_sim.dynamics.kernel.terms.velocity_flow`).  The kick's forces at the frozen pose
and time: the pressure load (:mod:`ship_sim.dynamics.kernel.forces`, thesis 2.19), gravity
with its per-centroid torque, the PID position and integral terms and the heading torque,
and in ``control.mode: actuators`` thrust, resistance and wind
(:mod:`ship_sim.dynamics.kernel.vessel`).
With ``hydrodynamics.model: linear`` the kick is Cummins' (added mass, radiation memory, wave
excitation, viscous roll damping) between two half flows of the radiation states
(:mod:`ship_sim.dynamics.kernel.radiation`); with ``hydrodynamics.froude_krylov: nonlinear``
its pressure load is the incident pressure on the instantaneous wetted surface
(:mod:`ship_sim.dynamics.kernel.froude_krylov`, :func:`advance_frame_levels`).
"""
from __future__ import annotations

from numba import njit
import numpy as np

from ship_sim.dynamics.kernel.forces import (evaluate_at_precision, make_window, report_load,
                                             single_workspace)
from ship_sim.dynamics.kernel.froude_krylov import evaluate as incident_pressure_load, frame_top
from ship_sim.dynamics.kernel.radiation import linear_apply_load, radiation_flow
from ship_sim.dynamics.kernel.rigid import apply_load, drift, sync_angular
from ship_sim.dynamics.kernel.terms import (control, integrals_after, integrals_before,
                                            switches, velocity_flow)
from ship_sim.dynamics.kernel.vessel import vessel_load
from ship_sim.dynamics.layout import (C_FORCE, C_TORQUE_Z, CONTROL_SIZE, HYDRODYNAMICS_LINEAR,
                                      L_FORCE, L_TORQUE, LOAD_SIZE, M_FROUDE_KRYLOV,
                                      M_HYDRODYNAMICS,
                                      M_SUBSTEPS, M_VESSEL, O_EVALUATIONS, P_FIRST_MOMENT,
                                      P_GRAVITY, P_MASS, P_STEP, STATE_SIZE, WIN_INFO_SIZE)
from ship_sim.geometry.rotation import rotate


@njit(cache=True, inline='always')
def _pressure_load(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot,
                   acc, work, levels0, levels1, level_z, fk_top):
    """The mesh integral into acc: the incident pressure (hydrodynamics.froude_krylov
    nonlinear, :mod:`ship_sim.dynamics.kernel.froude_krylov`) or the hydrostatic one."""
    if modes[M_FROUDE_KRYLOV] != 0:
        incident_pressure_load(state, tri, verts, params, eta0, rate0, eta1, rate1, levels0,
                               levels1, level_z, fk_top, rot, acc)
    else:
        evaluate_at_precision(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win,
                              winfo, rot, acc, work)


@njit(cache=True, inline='always')
def _kick(state, dt, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot, acc,
          forcing, nu, hload, work, levels0, levels1, level_z, fk_top):
    """Velocities change by dt under the forces at the frozen pose and time (2.9, 2.11).

    ``forcing``: the controller's force and yaw torque (:data:`ship_sim.dynamics.layout.
    CONTROL`, zero when it is off); ``nu``, ``hload``: 6-vector scratch of the linear
    hydrodynamics (:func:`ship_sim.dynamics.kernel.radiation.linear_apply_load`); ``work``:
    the float32 sums' arrays (:func:`ship_sim.dynamics.kernel.forces.single_workspace`);
    ``levels0``, ``levels1``, ``level_z``, ``fk_top``: the incident pressure's depth levels
    and surface bound (:func:`advance_frame_levels`).
    """
    _pressure_load(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot,
                   acc, work, levels0, levels1, level_z, fk_top)
    g = params[P_GRAVITY]
    fx, fy, fz = rotate(rot, acc[L_FORCE], acc[L_FORCE + 1], acc[L_FORCE + 2])
    fz -= params[P_MASS] * g
    tx, ty, tz = rotate(rot, acc[L_TORQUE], acc[L_TORQUE + 1], acc[L_TORQUE + 2])
    # per-centroid gravity torque: (R sum m_a r_a) x (0, 0, -g)  (~0 about the COM)
    sx, sy, _ = rotate(rot, params[P_FIRST_MOMENT], params[P_FIRST_MOMENT + 1],
                       params[P_FIRST_MOMENT + 2])
    tx += -sy * g
    ty += sx * g
    fx += forcing[C_FORCE]               # PID position + integral terms (zero when off)
    fy += forcing[C_FORCE + 1]
    fz += forcing[C_FORCE + 2]
    tz += forcing[C_TORQUE_Z]            # heading torque
    if modes[M_VESSEL] != 0:
        # thrust, resistance and wind (control.mode actuators)
        vx, vy, vz, wx, wy, wz = vessel_load(state, params, modes, rot)
        fx += vx
        fy += vy
        fz += vz
        tx += wx
        ty += wy
        tz += wz
    if modes[M_HYDRODYNAMICS] == HYDRODYNAMICS_LINEAR:
        # Cummins: added mass, radiation memory, wave excitation, viscous roll damping
        linear_apply_load(state, dt, params, modes, rot, fx, fy, fz, tx, ty, tz, nu, hload)
    else:
        apply_load(state, dt, params, modes, rot, fx, fy, fz, tx, ty, tz)


@njit(cache=True, nogil=True)
def advance_frame(state, tri, verts, tables, params, modes, drift_coef, kick_coef, key_times,
                  key_pos, eta0, rate0, eta1, rate1, out):
    """:func:`advance_frame_levels` without depth levels (every model but
    ``hydrodynamics.froude_krylov: nonlinear``)."""
    advance_frame_levels(state, tri, verts, tables, params, modes, drift_coef, kick_coef,
                         key_times, key_pos, eta0, rate0, eta1, rate1, np.zeros((2, 0, 1, 1)),
                         np.zeros((2, 0, 1, 1)), np.zeros(1), out)


@njit(cache=True, nogil=True)
def advance_frame_levels(state, tri, verts, tables, params, modes, drift_coef, kick_coef,
                         key_times, key_pos, eta0, rate0, eta1, rate1, levels0, levels1, level_z,
                         out):
    """Advance ``state`` in place by ``modes[M_SUBSTEPS]`` solver steps; fill ``out``.

    ``state``, ``tri`` (F rows), ``verts`` (F rows), ``params``, ``modes`` (int64) and ``out``
    are packed as :mod:`ship_sim.dynamics.layout` declares, ``tables`` the hull's float32
    tables (:func:`ship_sim.dynamics.kernel.forces.precision_tables`); ``drift_coef`` and
    ``kick_coef`` the stage coefficients of one solver step, ``key_times`` (K,) /
    ``key_pos`` (K, 3) the keyframe trajectory, ``eta*``/``rate*`` the ocean grids at
    P_GRID_T0 / P_GRID_T1
    (excluding sea level).  ``levels0``/``levels1`` (2, L, N, N): the incident dynamic
    head's depth levels (head, rate) at P_GRID_T0 / P_GRID_T1, the surface level
    excluded, ``level_z`` (L + 1,) their stretched depths from 0 down
    (:mod:`ship_sim.ocean.pressure`; read only with ``hydrodynamics.froude_krylov:
    nonlinear``).  ``out`` gets the pressure force and torque about the COM (world) at the
    end state.  Releases the GIL (several simulations can run in threads).
    """
    rot = np.empty((3, 3))
    acc = np.empty(LOAD_SIZE)
    tp = np.empty(3)
    tv = np.empty(3)
    forcing = np.zeros(CONTROL_SIZE)
    winfo = np.zeros(WIN_INFO_SIZE)
    linear = modes[M_HYDRODYNAMICS] == HYDRODYNAMICS_LINEAR
    nu = np.zeros(6)
    hload = np.zeros(6)
    zbuf = np.zeros(state.shape[0] - STATE_SIZE)       # the radiation states' scratch
    win = make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo)
    work = single_workspace(tables, modes, win)          # solver.precision float32 (else empty)
    fk_top = 0.0
    if modes[M_FROUDE_KRYLOV] != 0:                      # the incident surface's bound
        fk_top = frame_top(params, eta0, rate0, eta1, rate1)
    h = params[P_STEP]
    n_stage = drift_coef.shape[0]
    evaluations = 0
    # The guards are loop-invariant, so the compiler hoists them and a switched-off
    # controller costs nothing in the loop.
    need_integral, need_heading_integral, need_control, need_flow = switches(params)
    sync_angular(state, params, modes, rot)
    for _ in range(modes[M_SUBSTEPS]):
        for k in range(n_stage):
            dc = drift_coef[k]
            if dc != 0.0:
                dt = dc * h
                e0 = 0.0
                if need_integral:
                    e0 = integrals_before(state, dt, params, modes, key_times, key_pos, rot,
                                          tp, tv)
                drift(state, dt, params, modes, rot)
                if need_heading_integral:
                    integrals_after(state, dt, params, rot, e0)
            kc = kick_coef[k]
            if kc != 0.0:
                half = 0.5 * kc
                if need_flow:
                    velocity_flow(state, half * h, half, params, modes, key_times, key_pos,
                                  rot, tp, tv)
                if linear:
                    radiation_flow(state, params, modes, rot, k, nu, zbuf)
                if need_control:
                    control(state, params, modes, key_times, key_pos, rot, tp, tv, forcing)
                _kick(state, kc * h, tri, verts, params, modes, eta0, rate0, eta1, rate1, win,
                      winfo, rot, acc, forcing, nu, hload, work, levels0, levels1, level_z,
                      fk_top)
                if linear:
                    radiation_flow(state, params, modes, rot, k, nu, zbuf)
                if need_flow:
                    velocity_flow(state, half * h, half, params, modes, key_times, key_pos,
                                  rot, tp, tv)
                evaluations += 1
    sync_angular(state, params, modes, rot)
    _pressure_load(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot,
                   acc, work, levels0, levels1, level_z, fk_top)
    report_load(rot, acc, out)
    out[O_EVALUATIONS] = float((evaluations + 1) * tri.shape[0])
