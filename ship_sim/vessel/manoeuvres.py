"""IMO MSC.137(76) standard manoeuvres: the rudder schedule and the figures of a trajectory.

Two manoeuvres of the IMO Standards for Ship Manoeuvrability (resolution MSC.137(76), with
their definitions from MSC/Circ.1053), run as ``ship-sim run`` scenarios
(``config/turning_circle.yaml``, ``config/zigzag.yaml``):

- **turning circle**: from a straight approach, the rudder is put to ``manoeuvre.rudder_angle``
  (35 degrees) at ``manoeuvre.start_time`` and held.  Figures, measured from the centre of
  mass at the execute: *advance* (distance along the original course when the heading has
  changed by 90 degrees), *transfer* (distance across the original course at 90 degrees),
  *tactical diameter* (distance across the original course at 180 degrees) and the *steady
  turning diameter* (the diameter of the circle fitted to the track once the heading has
  changed by 270 degrees or more).  IMO: advance <= 4.5 L, tactical diameter <= 5 L.
- **zig-zag** (10/10): the rudder is put to 10 degrees; when the heading has changed by 10
  degrees it is reversed, and so on.  Figures: *initial turning time* (execute to the first
  10-degree heading change) and the distance run by then, the *first* and *second overshoot
  angles* (how far the heading swings beyond 10 degrees after the first and second rudder
  reversals).  IMO limits depend on L/V (:func:`imo_criteria`).

The figure functions are pure functions of time, position and heading arrays (no
simulation): ``test/unit/test_manoeuvre_figures.py`` checks them on analytic trajectories.
:class:`RudderSchedule` is the manoeuvre's rudder law, a function of time and heading only.
"""
from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

from ship_sim.errors import ShipSimError
from ship_sim.geometry.rotation import yaw_from_quaternion

MANOEUVRES = ('none', 'turning_circle', 'zigzag')


# --- helpers --------------------------------------------------------------------------------

def _crossing_time(time: np.ndarray, signal: np.ndarray, level: float,
                   start: int = 0) -> Optional[tuple[int, float]]:
    """First index i >= start with signal[i] >= level, and the linearly interpolated time."""
    above = np.nonzero(signal[start:] >= level)[0]
    if len(above) == 0:
        return None
    i = start + int(above[0])
    if i == 0 or signal[i - 1] >= level:
        return i, float(time[i])
    fraction = (level - signal[i - 1]) / (signal[i] - signal[i - 1])
    return i, float(time[i - 1] + fraction * (time[i] - time[i - 1]))


def _interpolate(time: np.ndarray, values: np.ndarray, at: float) -> np.ndarray:
    """Values (n, k) interpolated linearly at time ``at``."""
    return np.array([np.interp(at, time, values[:, k]) for k in range(values.shape[1])])


def fit_circle(points: np.ndarray) -> tuple[np.ndarray, float]:
    """Least-squares circle through (n, 2) points (Kasa's algebraic fit): centre, radius."""
    x, y = points[:, 0], points[:, 1]
    design = np.column_stack([x, y, np.ones_like(x)])
    solution = np.linalg.lstsq(design, x * x + y * y, rcond=None)[0]
    centre = 0.5 * solution[:2]
    radius = math.sqrt(max(solution[2] + centre @ centre, 0.0))
    return centre, radius


def heading_change(time: np.ndarray, heading: np.ndarray, execute_time: float) -> np.ndarray:
    """Unwrapped heading (rad) minus its value at the execute."""
    unwrapped = np.unwrap(np.asarray(heading, float))
    return unwrapped - float(np.interp(execute_time, time, unwrapped))


# --- turning circle -------------------------------------------------------------------------

def turning_circle_figures(time: np.ndarray, position: np.ndarray, heading: np.ndarray,
                           execute_time: float) -> dict[str, Optional[float]]:
    """Advance, transfer, tactical and steady turning diameters (m) of a turning circle.

    ``time`` (n,) s, ``position`` (n, 2 or 3) m (world, centre of mass), ``heading`` (n,) rad
    (yaw); the rudder was put over at ``execute_time``.  The original course is the heading
    at the execute.  A figure the run did not reach (the heading never changed by 90, 180,
    270 degrees) is ``None``.  Also ``time_to_90`` / ``time_to_180`` (s after the execute) and
    ``turn`` (+1 counter-clockwise, i.e. to port; -1 to starboard).
    """
    time = np.asarray(time, float)
    xy = np.asarray(position, float)[:, :2]
    change = heading_change(time, heading, execute_time)
    after = time >= execute_time
    figures: dict[str, Optional[float]] = {
        'advance': None, 'transfer': None, 'tactical_diameter': None,
        'steady_turning_diameter': None, 'time_to_90': None, 'time_to_180': None,
        'turn': None}
    if not np.any(after) or np.max(np.abs(change[after])) == 0.0:
        return figures
    first = int(np.argmax(after))
    turn = 1.0 if change[after][np.argmax(np.abs(change[after]))] > 0 else -1.0
    figures['turn'] = turn
    course = float(np.interp(execute_time, time, np.unwrap(np.asarray(heading, float))))
    along = np.array([math.cos(course), math.sin(course)])
    across = turn * np.array([-math.sin(course), math.cos(course)])  # towards the turn
    origin = _interpolate(time, xy, execute_time)
    turned = turn * change
    at_90 = _crossing_time(time, turned, 0.5 * math.pi, first)
    if at_90 is not None:
        point = _interpolate(time, xy, at_90[1]) - origin
        figures['advance'] = float(point @ along)
        figures['transfer'] = float(point @ across)
        figures['time_to_90'] = at_90[1] - execute_time
    at_180 = _crossing_time(time, turned, math.pi, first)
    if at_180 is not None:
        point = _interpolate(time, xy, at_180[1]) - origin
        figures['tactical_diameter'] = float(point @ across)
        figures['time_to_180'] = at_180[1] - execute_time
    steady = after & (turned >= 1.5 * math.pi)
    if np.count_nonzero(steady) >= 3 and np.ptp(turned[steady]) >= 0.5 * math.pi:
        figures['steady_turning_diameter'] = 2.0 * fit_circle(xy[steady])[1]
    return figures


# --- zig-zag --------------------------------------------------------------------------------

def zigzag_figures(time: np.ndarray, position: np.ndarray, heading: np.ndarray,
                   execute_time: float, check_angle: float) -> dict[str, Optional[float]]:
    """Initial turning time (s), distance (m) and the first and second overshoot angles (rad).

    The rudder was first put over at ``execute_time``; ``check_angle`` (rad, 10 degrees for
    the 10/10 test) is the heading change at which it is reversed.  From the heading alone:
    the first reversal is when the heading change first reaches ``check_angle`` in the
    direction of the turn; the first overshoot is how far it swings beyond that before it
    turns back (up to the second reversal, when it reaches ``check_angle`` on the other
    side); the second overshoot likewise after the second reversal (up to the third).
    """
    time = np.asarray(time, float)
    xy = np.asarray(position, float)[:, :2]
    change = heading_change(time, heading, execute_time)
    figures: dict[str, Optional[float]] = {
        'initial_turning_time': None, 'initial_turning_distance': None,
        'first_overshoot': None, 'second_overshoot': None}
    after = time >= execute_time
    if not np.any(after):
        return figures
    first = int(np.argmax(after))
    big = np.nonzero(after & (np.abs(change) >= check_angle))[0]
    if len(big) == 0:
        return figures
    sign = 1.0 if change[big[0]] > 0 else -1.0
    signed = sign * change
    reversal = _crossing_time(time, signed, check_angle, first)
    figures['initial_turning_time'] = reversal[1] - execute_time
    track = np.concatenate([np.zeros(1), np.cumsum(np.linalg.norm(np.diff(xy, axis=0), axis=1))])
    figures['initial_turning_distance'] = float(
        np.interp(reversal[1], time, track) - np.interp(execute_time, time, track))
    second = _crossing_time(time, -signed, check_angle, reversal[0])
    if second is None:
        return figures
    figures['first_overshoot'] = float(np.max(signed[reversal[0]:second[0] + 1]) - check_angle)
    third = _crossing_time(time, signed, check_angle, second[0])
    if third is None:
        return figures
    figures['second_overshoot'] = float(np.max(-signed[second[0]:third[0] + 1]) - check_angle)
    return figures


def imo_criteria(manoeuvre: str, length: float, speed: float) -> dict[str, float]:
    """The IMO MSC.137(76) limits for a ship of ``length`` m at approach ``speed`` m/s.

    Turning circle: advance 4.5 L, tactical diameter 5 L (m).  10/10 zig-zag: first overshoot
    10 deg if L/V < 10 s, 20 deg if L/V >= 30 s, 5 + (L/V)/2 deg in between; second overshoot
    25 deg, 40 deg, 17.5 + 0.75 L/V deg; initial turning distance 2.5 L (10-degree rudder).
    Angles in rad.
    """
    if manoeuvre == 'turning_circle':
        return {'advance': 4.5 * length, 'tactical_diameter': 5.0 * length}
    ratio = length / speed if speed > 0 else math.inf
    first = 10.0 if ratio < 10.0 else 20.0 if ratio >= 30.0 else 5.0 + 0.5 * ratio
    second = 25.0 if ratio < 10.0 else 40.0 if ratio >= 30.0 else 17.5 + 0.75 * ratio
    return {'first_overshoot': math.radians(first), 'second_overshoot': math.radians(second),
            'initial_turning_distance': 2.5 * length}


# --- the rudder law -------------------------------------------------------------------------

class RudderSchedule:
    """The manoeuvre's rudder angle (rad) as a function of time and heading.

    ``kind`` 'turning_circle': 0 before ``start_time``, ``angle`` from then on.  'zigzag':
    ``angle`` from ``start_time`` until the heading has changed by ``check_angle`` (in
    whichever direction the ship turns), then ``-angle`` until it has changed by
    ``check_angle`` the other way, and so on.
    """

    def __init__(self, kind: str, angle: float, start_time: float,
                 check_angle: float = math.radians(10.0)) -> None:
        self.kind = kind
        self.angle = float(angle)
        self.start_time = float(start_time)
        self.check_angle = float(check_angle)
        self._initial_heading: Optional[float] = None
        self._last_heading: Optional[float] = None
        self._change = 0.0            # unwrapped heading change since the execute
        self._direction = 0.0         # sign of the first turn, 0 until known
        self._reversals = 0

    def rudder(self, time: float, heading: float) -> float:
        """The rudder angle to command now (rad)."""
        if self.kind == 'none' or time < self.start_time:
            return 0.0
        if self.kind == 'turning_circle':
            return self.angle
        if self._last_heading is None:
            self._initial_heading = self._last_heading = float(heading)
        self._change += math.remainder(float(heading) - self._last_heading, 2.0 * math.pi)
        self._last_heading = float(heading)
        if self._direction == 0.0 and abs(self._change) >= self.check_angle:
            self._direction = math.copysign(1.0, self._change)
        if self._direction != 0.0:
            # reversal k (1, 2, ...) happens when the heading reaches the check angle on
            # the side the turn before it was heading for
            side = self._direction if self._reversals % 2 == 0 else -self._direction
            if side * self._change >= self.check_angle:
                self._reversals += 1
        return self.angle if self._reversals % 2 == 0 else -self.angle


class ManoeuvreDriver:
    """Drives ``sim.vessel`` through the manoeuvre of ``manoeuvre.*``, one call per frame.

    The main propellers (thrusters pointing along the bow axis) at ``manoeuvre.thrust`` of
    their maximum, every rudder at the :class:`RudderSchedule`'s angle (clipped to its
    range); direct commands, so the autopilot and allocation stay out of it.
    """

    def __init__(self, sim: Any) -> None:
        config = sim.config
        kind = config['manoeuvre.kind']
        vessel = getattr(sim, 'vessel', None)
        if vessel is None:
            raise ShipSimError(f"manoeuvre.kind '{kind}' needs a ship with actuators "
                               "(control.mode 'actuators'); this one has none.")
        self.rudders = [a for a in vessel.actuators if a.kind == 'rudder']
        if not self.rudders:
            raise ShipSimError(f"manoeuvre.kind '{kind}' needs a rudder in vessel.actuators; "
                               'this ship has none.')
        self.propellers = [a for a in vessel.actuators if a.kind == 'thruster'
                           and abs(a.direction[0]) >= 0.9 * float(np.linalg.norm(a.direction))]
        self.sim = sim
        self.thrust = float(config['manoeuvre.thrust'])
        self.schedule = RudderSchedule(kind, config['manoeuvre.rudder_angle'],
                                       config['manoeuvre.start_time'],
                                       config['manoeuvre.check_angle'])

    def before_frame(self) -> None:
        """Command thrust and rudder for the next frame from the state now."""
        sim, vessel = self.sim, self.sim.vessel
        for propeller in self.propellers:
            ahead = 1.0 if propeller.direction[0] > 0 else -1.0
            limit = propeller.max_forward if ahead > 0 else propeller.max_reverse
            vessel.command_thrust(propeller.name, ahead * self.thrust * limit)
        heading = yaw_from_quaternion(sim.state.orientation)
        angle = self.schedule.rudder(sim.time, heading)
        for rudder in self.rudders:
            low, high = rudder.angle_range
            vessel.command_rudder(rudder.name, min(max(angle, low), high))


def manoeuvre_driver(sim: Any) -> Optional[ManoeuvreDriver]:
    """The driver of ``sim``'s configured manoeuvre, or None for ``manoeuvre.kind`` none."""
    if sim.config['manoeuvre.kind'] == 'none':
        return None
    return ManoeuvreDriver(sim)


def ship_length(hull: Any) -> float:
    """Length (m) of a hull along its model x axis (bow), from its vertices."""
    x = np.asarray(hull.vertices, float)[:, 0]
    return float(np.ptp(x))


def figures_of(kind: str, time: np.ndarray, position: np.ndarray, heading: np.ndarray,
               execute_time: float, check_angle: float, length: float) -> dict[str, Any]:
    """The figures of manoeuvre ``kind``, each also in ship lengths, with IMO's limits."""
    if kind == 'turning_circle':
        figures = turning_circle_figures(time, position, heading, execute_time)
        lengths = ('advance', 'transfer', 'tactical_diameter', 'steady_turning_diameter')
    else:
        figures = zigzag_figures(time, position, heading, execute_time, check_angle)
        lengths = ('initial_turning_distance',)
    result: dict[str, Any] = {'manoeuvre': kind, 'ship_length': length}
    velocity = np.gradient(np.asarray(position, float)[:, :2], time, axis=0)
    speed = float(np.interp(execute_time, time, np.linalg.norm(velocity, axis=1)))
    result['approach_speed'] = speed
    for name, value in figures.items():
        if name in ('first_overshoot', 'second_overshoot'):
            result[name + '_deg'] = None if value is None else math.degrees(value)
        else:
            result[name] = value
        if name in lengths:
            result[name + '_lengths'] = None if value is None else value / length
    limits = imo_criteria(kind, length, speed)
    result['imo_limits'] = {(k + '_deg' if 'overshoot' in k else k):
                            (math.degrees(v) if 'overshoot' in k else v)
                            for k, v in limits.items()}
    result['imo_pass'] = all(figures.get(k) is not None and figures[k] <= v
                             for k, v in limits.items())
    return result
