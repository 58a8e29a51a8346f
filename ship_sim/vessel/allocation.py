"""Thrust allocation: a body wrench demand (surge N, sway N, yaw N m) -> actuator commands.

Extended-thrust formulation (Johansen & Fossen 2013, "Control allocation — a survey",
Automatica 49): a fixed thruster is one variable (its thrust along its direction, bounds
[-max_reverse, max_forward]); an azimuth is two (its thrust components F_x, F_y in the model
frame, each within +-max_forward: the box around its disc); a rudder is one (its side force,
within +-the lift at its largest angle for the inflow of this frame).  With B the 3 x n
effectiveness matrix (rows X, Y, N = x F_y - y F_x about the centre of mass) the allocation is

    min ||W (B u - tau)||^2 + eps ||S^-1 u||^2   subject to the bounds,

W = diag(1, 1, 1/L) (yaw moments per length L of the hull), S the variables' limits, eps
small (1e-9): a feasible demand is met to round-off, an infeasible one is the least-squares
optimum within the bounds.  Solved by :func:`scipy.optimize.lsq_linear` (bounded-variable
least squares).  An azimuth whose box solution leaves its disc is re-solved once with its box
shrunk to the disc's inscribed box at that angle, so every result respects |F| <= max.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np
from scipy.optimize import lsq_linear

#: Regularisation of the allocation (relative to the variables' limits).
REGULARIZATION = 1.0e-9
#: Relative tolerance of "saturated": achieved differs from demand by more than this.
SATURATION_TOLERANCE = 1.0e-6


@dataclass(frozen=True)
class Variable:
    """One allocation variable: actuator, component ('thrust' | 'x' | 'y' | 'side'),
    its effectiveness column (3,) and bounds."""

    actuator: str
    component: str
    column: np.ndarray
    lower: float
    upper: float


@dataclass(frozen=True)
class Allocation:
    """The allocator's answer: per-variable values, the wrench they give, saturation."""

    values: dict                 # (actuator, component) -> value
    achieved: np.ndarray         # (3,) X N, Y N, N N m
    demand: np.ndarray           # (3,)
    saturated: bool
    at_limit: tuple = field(default_factory=tuple)   # actuator names at a bound


def column(position, force_direction) -> np.ndarray:
    """[F_x, F_y, x F_y - y F_x] per unit force along ``force_direction`` at ``position``."""
    x, y = float(position[0]), float(position[1])
    fx, fy = float(force_direction[0]), float(force_direction[1])
    return np.array([fx, fy, x * fy - y * fx])


def solve(variables, demand, length: float) -> Allocation:
    """Allocate ``demand`` (3,) over ``variables`` (the bounded least squares above)."""
    demand = np.asarray(demand, float)
    live = [v for v in variables if v.upper > v.lower]
    values = {(v.actuator, v.component): min(max(0.0, v.lower), v.upper) for v in variables}
    if not live:
        achieved = np.zeros(3)
        return Allocation(values, achieved, demand, bool(np.any(demand != 0.0)), ())
    weight = np.array([1.0, 1.0, 1.0 / max(length, 1e-9)])
    scale = np.array([max(abs(v.lower), abs(v.upper), 1e-12) for v in live])
    a = (weight[:, None] * np.stack([v.column for v in live], axis=1)) * scale[None, :]
    lower = np.array([v.lower for v in live]) / scale
    upper = np.array([v.upper for v in live]) / scale
    x = _bounded(a, weight * demand, lower, upper)
    # azimuths: keep each within its disc (re-solve once with the inscribed box at its angle)
    pairs = {}
    for i, v in enumerate(live):
        if v.component in ('x', 'y'):
            pairs.setdefault(v.actuator, {})[v.component] = i
    shrink = False
    for name, idx in pairs.items():
        if len(idx) == 2:
            ix, iy = idx['x'], idx['y']
            fx, fy = x[ix] * scale[ix], x[iy] * scale[iy]
            limit = live[ix].upper
            if math.hypot(fx, fy) > limit * (1.0 + 1e-12):
                angle = math.atan2(fy, fx)
                for i, c in ((ix, abs(math.cos(angle))), (iy, abs(math.sin(angle)))):
                    lower[i] = -limit * c / scale[i]
                    upper[i] = limit * c / scale[i]
                    if upper[i] - lower[i] < 1e-12:
                        upper[i] = lower[i] + 1e-12
                shrink = True
    if shrink:
        x = _bounded(a, weight * demand, lower, upper)
    u = x * scale
    for v, value in zip(live, u):
        values[(v.actuator, v.component)] = float(value)
    achieved = np.zeros(3)
    for v in variables:
        achieved += v.column * values[(v.actuator, v.component)]
    size = max(float(np.linalg.norm(weight * demand)), 1e-9)
    saturated = float(np.linalg.norm(weight * (achieved - demand))) > SATURATION_TOLERANCE * size
    at_limit = sorted({v.actuator for v, value in zip(live, u)
                       if saturated and (value <= v.lower + 1e-9 * abs(v.lower)
                                         or value >= v.upper - 1e-9 * abs(v.upper))})
    return Allocation(values, achieved, demand, saturated, tuple(at_limit))


def _bounded(a, b, lower, upper) -> np.ndarray:
    """min ||a x - b||^2 + eps ||x||^2 within the bounds (lsq_linear, bounded variables)."""
    n = a.shape[1]
    regular = math.sqrt(REGULARIZATION) * max(float(np.max(np.abs(a))), 1e-300)
    big_a = np.vstack([a, regular * np.eye(n)])
    big_b = np.concatenate([b, np.zeros(n)])
    result = lsq_linear(big_a, big_b, bounds=(lower, upper), method='bvls', tol=1e-14)
    return np.clip(result.x, lower, upper)
