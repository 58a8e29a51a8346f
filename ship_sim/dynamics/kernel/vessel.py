"""The vessel's load in the kick (``control.mode: actuators``): thrust, resistance, wind.

Evaluated at every kick at the frozen pose and velocity, in the hull's model frame (x bow,
y port, z up) about the centre of mass, then turned into the world (principal frame ->
world by the state's rotation):

- the actuators' wrench (model frame, held for the frame: the controllers and the thrust
  allocation run once per frame, :mod:`ship_sim.vessel`);
- surge resistance on the velocity relative to the current: ITTC-57 friction with a form
  factor, or a user curve (:mod:`ship_sim.vessel.resistance`);
- sway/yaw cross-flow drag strip by strip over the lateral profile (Faltinsen 2005 §10.7),
  each strip's force at half its draft;
- with ``vessel.linear_derivatives`` the hull's linear lift from drift and yaw rate, the
  Clarke, Gedling & Hine (1983) derivatives made dimensional with the forward speed |u|
  through the water (the prime system's U at small drift; Fossen 2021 ch. 6 and App. D): at
  midship, v_m = v + x_m r, Y = |u| (1/2 rho L^2 Y'_v v_m + 1/2 rho L^3 Y'_r r),
  N = |u| (1/2 rho L^3 N'_v v_m + 1/2 rho L^4 N'_r r) + x_m Y about the COM, at half the
  draft (:mod:`ship_sim.vessel.resistance`);
- viscous roll damping -(b1 + b2 |p|) p about the model x axis, p the roll rate, under
  ``hydrodynamics.model: thesis`` (the linear model applies its own,
  :mod:`ship_sim.dynamics.kernel.radiation`), b1 and b2 from :meth:`ship_sim.vessel.model.
  Vessel.roll_damping`;
- wind on the above-water areas, on the air velocity relative to the ship
  (:mod:`ship_sim.vessel.environment`).

Only called when the vessel mode is on, so the thesis' arithmetic is untouched otherwise.
"""
from __future__ import annotations

import math

from numba import njit

from ship_sim.dynamics.kernel.rigid import world_inverse_inertia_apply
from ship_sim.dynamics.layout import (M_ROTATION, P_CURRENT, P_CURVE_COUNT, P_CURVE_FORCE,
                                      P_CURVE_SPEED, P_HULL_ARM, P_HULL_LINEAR,
                                      P_HULL_LINEAR_ON, P_MODEL_AXES, P_ROLL_DAMPING,
                                      P_STRIP_COEF, P_STRIP_X,
                                      P_STRIP_Z, P_SURGE_COEF, P_SURGE_LENGTH_NU, P_SURGE_Z,
                                      P_THRUST_FORCE, P_THRUST_TORQUE, P_WIND, P_WIND_ARM,
                                      P_WIND_COEF, ROTATION_THESIS, S_MOMENTUM, S_OMEGA, S_VEL,
                                      VESSEL_STRIPS)
from ship_sim.geometry.rotation import rotate, rotate_back

MIN_REYNOLDS = 1.0e5     # ship_sim/vessel/resistance.py MIN_REYNOLDS


@njit(cache=True, inline='always')
def _to_model(params, x, y, z):
    """Principal-frame vector -> model frame (model = A principal, A row-major in params)."""
    a = P_MODEL_AXES
    return (params[a] * x + params[a + 1] * y + params[a + 2] * z,
            params[a + 3] * x + params[a + 4] * y + params[a + 5] * z,
            params[a + 6] * x + params[a + 7] * y + params[a + 8] * z)


@njit(cache=True, inline='always')
def _to_principal(params, x, y, z):
    """Model-frame vector -> principal frame (A^T)."""
    a = P_MODEL_AXES
    return (params[a] * x + params[a + 3] * y + params[a + 6] * z,
            params[a + 1] * x + params[a + 4] * y + params[a + 7] * z,
            params[a + 2] * x + params[a + 5] * y + params[a + 8] * z)


@njit(cache=True, inline='always')
def surge_force(params, u):
    """Surge resistance X(u), N, opposing u (ITTC-57 + form factor, or the user curve)."""
    speed = abs(u)
    count = int(params[P_CURVE_COUNT])
    if count > 0:
        last = params[P_CURVE_SPEED + count - 1]
        if speed >= last:
            ratio = speed / last
            resistance = params[P_CURVE_FORCE + count - 1] * ratio * ratio
        else:
            resistance = 0.0
            for k in range(count - 1):
                s0 = params[P_CURVE_SPEED + k]
                s1 = params[P_CURVE_SPEED + k + 1]
                if speed <= s1:
                    f0 = params[P_CURVE_FORCE + k]
                    f1 = params[P_CURVE_FORCE + k + 1]
                    resistance = f0 + (f1 - f0) * (speed - s0) / (s1 - s0)
                    break
    else:
        reynolds = max(speed * params[P_SURGE_LENGTH_NU], MIN_REYNOLDS)
        log_term = math.log10(reynolds) - 2.0
        resistance = params[P_SURGE_COEF] * 0.075 / (log_term * log_term) * speed * speed
    return -resistance if u > 0.0 else resistance


@njit(cache=True, inline='always')
def vessel_load(state, params, modes, rot):
    """World force and torque about the COM of thrust, resistance and wind (6 numbers)."""
    # velocity relative to the water, and the angular velocity, in the model frame
    rx = state[S_VEL] - params[P_CURRENT]
    ry = state[S_VEL + 1] - params[P_CURRENT + 1]
    rz = state[S_VEL + 2] - params[P_CURRENT + 2]
    px, py, pz = rotate_back(rot, rx, ry, rz)
    u, v, _ = _to_model(params, px, py, pz)
    if modes[M_ROTATION] == ROTATION_THESIS:
        wx, wy, wz = state[S_OMEGA], state[S_OMEGA + 1], state[S_OMEGA + 2]
    else:
        wx, wy, wz = world_inverse_inertia_apply(rot, params, state[S_MOMENTUM],
                                                 state[S_MOMENTUM + 1],
                                                 state[S_MOMENTUM + 2])
    ox, oy, oz = rotate_back(rot, wx, wy, wz)
    p, _, r = _to_model(params, ox, oy, oz)
    # actuators (held for the frame)
    fx = params[P_THRUST_FORCE]
    fy = params[P_THRUST_FORCE + 1]
    fz = params[P_THRUST_FORCE + 2]
    mx = params[P_THRUST_TORQUE]
    my = params[P_THRUST_TORQUE + 1]
    mz = params[P_THRUST_TORQUE + 2]
    # surge resistance, acting at the wetted surface's mean depth
    x_res = surge_force(params, u)
    fx += x_res
    my += params[P_SURGE_Z] * x_res
    # cross-flow drag, strip by strip (Faltinsen 2005 §10.7)
    for i in range(VESSEL_STRIPS):
        x_i = params[P_STRIP_X + i]
        w = v + x_i * r
        y_i = -params[P_STRIP_COEF + i] * abs(w) * w
        fy += y_i
        mz += x_i * y_i
        mx -= params[P_STRIP_Z + i] * y_i
    # linear hull lift from drift and yaw rate (Clarke et al. 1983; Fossen 2021 ch. 6)
    if params[P_HULL_LINEAR_ON] != 0.0:
        speed_water = abs(u)       # forward speed: lift vanishes in pure sway
        arm = params[P_HULL_ARM]
        v_mid = v + arm * r
        y_lin = speed_water * (params[P_HULL_LINEAR] * v_mid + params[P_HULL_LINEAR + 1] * r)
        n_lin = speed_water * (params[P_HULL_LINEAR + 2] * v_mid
                               + params[P_HULL_LINEAR + 3] * r) + arm * y_lin
        fy += y_lin
        mz += n_lin
        mx -= params[P_SURGE_Z] * y_lin
    # viscous roll damping -(b1 + b2 |p|) p (Ikeda 1978; zero when the linear model has its own)
    b1 = params[P_ROLL_DAMPING]
    b2 = params[P_ROLL_DAMPING + 1]
    if b1 != 0.0 or b2 != 0.0:
        mx -= (b1 + b2 * abs(p)) * p
    # wind on the above-water areas: air velocity relative to the ship, model frame
    ax, ay, az = rotate_back(rot, params[P_WIND] - state[S_VEL],
                             params[P_WIND + 1] - state[S_VEL + 1], 0.0 - state[S_VEL + 2])
    aw, bw, _ = _to_model(params, ax, ay, az)
    speed2 = aw * aw + bw * bw
    if speed2 > 0.0:
        speed = math.sqrt(speed2)
        x_wind = params[P_WIND_COEF] * speed * aw          # q c_x A_F cos(gamma)
        y_wind = params[P_WIND_COEF + 1] * speed * bw      # q c_y A_L sin(gamma)
        fx += x_wind
        fy += y_wind
        mz += params[P_WIND_ARM] * y_wind                  # at the lateral area's centroid
        mx -= params[P_WIND_ARM + 1] * y_wind
        my += params[P_WIND_ARM + 1] * x_wind
    # model -> principal -> world
    gx, gy, gz = _to_principal(params, fx, fy, fz)
    hx, hy, hz = _to_principal(params, mx, my, mz)
    fx, fy, fz = rotate(rot, gx, gy, gz)
    tx, ty, tz = rotate(rot, hx, hy, hz)
    return fx, fy, fz, tx, ty, tz
