"""Instability guard: is a :class:`~ship_sim.dynamics.simulation.ShipState` non-finite or absurd?

A blown-up solver (a sub-step too long for the buoyancy stiffness, a poisoned state) shows as
NaN/Inf or as motion no floating hull can have.  What "absurd" means scales with the hull size
``L`` (diagonal of its bounding box, m) and the gravity ``g`` (m/s^2), the only scales of a
rigid hull on waves (Froude scaling):

* speed ``|v| > 1000 sqrt(g L)``: a hull driven by buoyancy and gravity moves at a few
  ``sqrt(g L)`` (a light hull released fully submerged reaches ~``14 sqrt(g L)``);
* spin ``|omega| > 1000 sqrt(g / L)``: its natural roll/pitch frequencies are ~``sqrt(g / L)``;
* height ``z - sea_level > 1000 L`` or depth ``sea_level - z > 10000 L``: it cannot be thrown
  a thousand hull lengths high; a sinking hull (no drag in this model) is stopped once it is
  ten thousand lengths deep;
* distance from the start larger than ``speed limit x t + 1000 L``;
* a quaternion norm off 1 by more than ``1e-6`` (the solver renormalises every sub-step).

Initial conditions the user asked for (speed, spin, height) widen the limits (twice their
size is added), so a deliberately violent start is not refused; gravity below
:data:`GRAVITY_FLOOR` is treated as that floor, so lowering ``gravity`` live does not turn a
moving ship into a "blow-up".  The functions are pure (no rclpy, no state): the Simulation
calls :func:`check` after every frame, and so can any other consumer of ShipStates.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Optional

import numpy as np

#: Multiples of the Froude scales beyond which a state is a blow-up, not a ship.
SPEED_FACTOR = 1.0e3      # x sqrt(g L)
SPIN_FACTOR = 1.0e3       # x sqrt(g / L)
HEIGHT_FACTOR = 1.0e3     # x L above the sea level
DEPTH_FACTOR = 1.0e4      # x L below the sea level
DISTANCE_FACTOR = 1.0e3   # x L, plus speed limit x t
QUATERNION_TOLERANCE = 1.0e-6
GRAVITY_FLOOR = 1.0       # m/s^2
INITIAL_FACTOR = 2.0      # initial speed / spin / height count twice


@dataclass(frozen=True)
class Limits:
    """Bounds of a physically possible state for one hull, gravity and start."""

    size: float           # m, hull bounding-box diagonal L
    gravity: float        # m/s^2, max(g, GRAVITY_FLOOR)
    speed: float          # m/s
    spin: float           # rad/s
    height: float         # m above sea_level
    depth: float          # m below sea_level
    sea_level: float      # m
    start: tuple          # (3,) m, initial centre-of-mass position
    reach: float          # m, distance allowed from the start at t = 0


def hull_size(vertices: np.ndarray) -> float:
    """Diagonal of the bounding box of ``vertices`` (V, 3), m."""
    points = np.asarray(vertices, dtype=float)
    return float(np.linalg.norm(points.max(axis=0) - points.min(axis=0)))


def limits(size: float, gravity: float, sea_level: float = 0.0,
           start: Any = (0.0, 0.0, 0.0), initial_speed: float = 0.0,
           initial_spin: float = 0.0) -> Limits:
    """The :class:`Limits` of a hull of size ``size`` (m) under ``gravity`` (m/s^2)."""
    size = float(size)
    if not size > 0.0 or not math.isfinite(size):
        raise ValueError(f'hull size must be a positive finite length, got {size!r}.')
    g = max(float(gravity), GRAVITY_FLOOR)
    start = tuple(float(v) for v in start)
    rise = max(start[2] - sea_level, 0.0)
    sink = max(sea_level - start[2], 0.0)
    return Limits(
        size=size, gravity=g,
        speed=SPEED_FACTOR * math.sqrt(g * size) + INITIAL_FACTOR * abs(initial_speed),
        spin=SPIN_FACTOR * math.sqrt(g / size) + INITIAL_FACTOR * abs(initial_spin),
        height=HEIGHT_FACTOR * size + INITIAL_FACTOR * rise,
        depth=DEPTH_FACTOR * size + INITIAL_FACTOR * sink,
        sea_level=float(sea_level), start=start, reach=DISTANCE_FACTOR * size)


def limits_for(config: Any, hull: Any, sea_level: Optional[float] = None) -> Limits:
    """:func:`limits` from a :class:`~ship_sim.config.Config` and a
    :class:`~ship_sim.hull.loading.Hull`.

    Uses ``gravity``, ``ocean.sea_level`` (unless ``sea_level`` is given) and the initial
    ``ship.*`` position, velocity and angular velocity.
    """
    level = float(config['ocean.sea_level'] if sea_level is None else sea_level)
    return limits(hull_size(hull.vertices), config['gravity'], level,
                  start=config['ship.initial_position'],
                  initial_speed=float(np.linalg.norm(config['ship.initial_velocity'])),
                  initial_spin=float(np.linalg.norm(config['ship.initial_angular_velocity'])))


def _norm(values: Any) -> float:
    return math.hypot(float(values[0]), float(values[1]), float(values[2]))


_FINITE_FIELDS = ('position', 'orientation', 'velocity', 'angular_velocity', 'force',
                  'torque', 'angular_momentum')


def _when(state: Any) -> str:
    return f'at t = {state.time:.3f} s (frame {state.frame})'


def _scale(bounds: Limits) -> str:
    return f'a hull of size {bounds.size:.3g} m under g = {bounds.gravity:.3g} m/s^2'


def check(state: Any, bounds: Limits) -> Optional[str]:
    """One sentence (no final period) naming why ``state`` is unusable, or ``None``.

    ``state`` is a :class:`~ship_sim.dynamics.simulation.ShipState` (any object with its fields).
    """
    fields = [name for name in _FINITE_FIELDS if getattr(state, name, None) is not None]
    if not np.isfinite(np.concatenate([np.ravel(getattr(state, name)) for name in fields])
                       ).all():
        for name in fields:
            if not np.isfinite(getattr(state, name)).all():
                return f'the {name.replace("_", " ")} became non-finite {_when(state)}'
    speed = _norm(state.velocity)
    if speed > bounds.speed:
        return (f'the speed reached {speed:.3g} m/s {_when(state)}, more than '
                f'{_scale(bounds)} can reach '
                f'(limit {bounds.speed:.3g} m/s = {SPEED_FACTOR:g} sqrt(g L))')
    spin = _norm(state.angular_velocity)
    if spin > bounds.spin:
        return (f'the spin reached {spin:.3g} rad/s {_when(state)}, more than '
                f'{_scale(bounds)} can reach '
                f'(limit {bounds.spin:.3g} rad/s = {SPIN_FACTOR:g} sqrt(g / L))')
    z = float(state.position[2])
    if z - bounds.sea_level > bounds.height:
        return (f'the centre of mass rose to {z - bounds.sea_level:.3g} m above the sea level '
                f'{_when(state)}, higher than {_scale(bounds)} can be thrown '
                f'(limit {bounds.height:.3g} m)')
    if bounds.sea_level - z > bounds.depth:
        return (f'the centre of mass sank to {bounds.sea_level - z:.3g} m below the sea level '
                f'{_when(state)} (limit {bounds.depth:.3g} m = {DEPTH_FACTOR:g} L)')
    start = bounds.start
    moved = math.hypot(*(float(state.position[i]) - start[i] for i in range(3)))
    reach = bounds.reach + bounds.speed * max(float(state.time), 0.0)
    if moved > reach:
        return (f'the centre of mass is {moved:.3g} m from its start {_when(state)}, farther than '
                f'{_scale(bounds)} can travel in that time (limit {reach:.3g} m)')
    q = state.orientation
    norm = math.hypot(float(q[0]), float(q[1]), float(q[2]), float(q[3]))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        return (f'the orientation quaternion has norm {norm:.9g} {_when(state)} '
                '(a unit quaternion expected)')
    return None


def instability(state: Any, hull: Any, gravity: float, sea_level: float = 0.0,
                start: Any = (0.0, 0.0, 0.0)) -> Optional[str]:
    """:func:`check` of ``state`` against the limits of ``hull`` under ``gravity`` (m/s^2)."""
    return check(state, limits(hull_size(hull.vertices), gravity, sea_level, start=start))
