"""Wind and current on the vessel: uniform, live-tunable, world frame (ENU).

- Current: a uniform horizontal water velocity ``vessel.current_speed`` towards
  ``vessel.current_direction``; every hydrodynamic resistance term acts on the ship's
  velocity relative to it (Fossen 2021 §10.3).
- Wind: the ocean's wind (``ocean.wind_speed`` towards ``ocean.wind_direction``) unless
  ``vessel.wind_from_ocean`` is false.  With the air velocity relative to the ship a (model
  frame) and q = 1/2 rho_air |a|^2 the load is X = q c_x A_F cos(gamma), Y = q c_y A_L
  sin(gamma), gamma the direction a travels to, i.e. X = 1/2 rho_air c_x A_F |a| a_x and
  Y = 1/2 rho_air c_y A_L |a| a_y — the leading terms of Isherwood's (1972) and
  Blendermann's (1994) coefficient fits, with c_x, c_y ~ 0.5-1.0 for merchant ships
  (Fossen 2021 §10.1).  Y acts at the centroid of the above-water lateral area (its yaw and
  roll moments), X at that height (pitch).  A_F, A_L and the centroid come from the mesh
  above the calm-water waterline (:mod:`ship_sim.vessel.resistance`).
"""
from __future__ import annotations

import math

import numpy as np


def current_velocity(config) -> np.ndarray:
    """World current velocity (3,), m/s."""
    speed = float(config['vessel.current_speed'])
    heading = float(config['vessel.current_direction'])
    return np.array([speed * math.cos(heading), speed * math.sin(heading), 0.0])


def wind_velocity(config) -> np.ndarray:
    """World true wind velocity (3,) at the ship, m/s."""
    if config['vessel.wind_from_ocean']:
        speed, heading = float(config['ocean.wind_speed']), float(config['ocean.wind_direction'])
    else:
        speed, heading = float(config['vessel.wind_speed']), float(config['vessel.wind_direction'])
    return np.array([speed * math.cos(heading), speed * math.sin(heading), 0.0])


def wind_load(air_velocity_model, air_density: float, coefficients, frontal_area: float,
              lateral_area: float) -> tuple[float, float]:
    """(X, Y) wind force, N, for the air velocity relative to the ship (model frame)."""
    ax, ay = float(air_velocity_model[0]), float(air_velocity_model[1])
    speed = math.hypot(ax, ay)
    return (0.5 * air_density * coefficients[0] * frontal_area * speed * ax,
            0.5 * air_density * coefficients[1] * lateral_area * speed * ay)
