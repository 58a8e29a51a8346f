"""Actuators of a vessel: fixed and azimuthing thrusters, rudders behind a propeller.

A ship's actuators are a YAML (or JSON) list, the parameter ``vessel.actuators`` (format and a
worked example: docs/vessel.md).  Each entry becomes a frozen :class:`Actuator`; every field is
checked here, and bad input is refused with one sentence naming the actuator and the field.

Conventions: positions and directions in the hull's model frame (x bow, y port, z up, metres
after ``ship.scale``); thrust in N along ``direction`` (fixed thrusters) or along the azimuth
angle (counter-clockwise from the model x axis, azimuths); rudder angles counter-clockwise seen
from above.  Rudder lift follows a flat-plate lift slope for a low-aspect-ratio foil
(Helmbold's formula, dC_L/dalpha = 2 pi Lambda / (2 + sqrt(Lambda^2 + 4))), linear up to the
stall angle and dropping to 60 % of the stall lift beyond it; drag is the induced drag
C_L^2 / (pi Lambda) plus a profile drag of 0.01 (Molland & Turnock, *Marine Rudders and Control
Surfaces*, 2007, ch. 3).

A propeller with an open-water curve (``open_water: [K_T0, J_0]``, ``wake_fraction`` w, and a
``diameter`` D) delivers a thrust that falls with the advance ratio J = V_a / (n D),
V_a = (1 - w) u: the linear fit K_T(J) = K_T0 (1 - J / J_0) of a fixed-pitch propeller's
open-water curve (Fossen 2021, *Handbook of Marine Craft Hydrodynamics and Motion Control*,
2nd ed., ch. 9: K_T ~ alpha_1 + alpha_2 J, fitted to the Wageningen B-series).  The thrust
``max_forward`` is then the bollard pull (J = 0), and a thrust setting T_b (the thrust that
shaft speed gives at J = 0, T_b = rho D^4 K_T0 n^2) delivers
T = rho D^4 n^2 K_T(J) = T_b - (D sqrt(rho K_T0) / J_0) sqrt(T_b) V_a, never below 0 (beyond
J_0 the propeller only windmills; astern thrust and V_a < 0 keep the bollard value, so no
propeller ever exceeds its bollard pull).
"""
from __future__ import annotations

from dataclasses import dataclass
import json
import math
from typing import Optional

import numpy as np
import yaml

from ship_sim.errors import ParameterError

KINDS = ('thruster', 'azimuth', 'rudder')
PARAMETER = 'vessel.actuators'
#: Largest thrust limit accepted (N): far above any ship's bollard pull.
MAX_THRUST = 1.0e8
#: Post-stall lift as a fraction of the lift at the stall angle.
POST_STALL_FRACTION = 0.6
#: Profile drag coefficient of a rudder.
RUDDER_PROFILE_DRAG = 0.01

_COMMON = {'name', 'type', 'position'}
_FIELDS = {
    'thruster': {'required': _COMMON | {'direction', 'max_forward'},
                 'optional': {'max_reverse', 'time_constant', 'diameter', 'open_water',
                              'wake_fraction'}},
    'azimuth': {'required': _COMMON | {'max_forward'},
                'optional': {'max_reverse', 'time_constant', 'diameter', 'angle_range',
                             'rate_limit', 'initial_angle', 'open_water', 'wake_fraction'}},
    'rudder': {'required': _COMMON | {'area'},
               'optional': {'aspect_ratio', 'stall_angle', 'max_angle', 'rate_limit',
                            'propeller'}},
}


@dataclass(frozen=True)
class Actuator:
    """One actuator (SI units, model frame; see the module docstring)."""

    name: str
    kind: str                          # 'thruster' | 'azimuth' | 'rudder'
    position: tuple                    # (3,) m, model frame
    direction: tuple = (1.0, 0.0, 0.0)  # unit thrust direction (thruster), model frame
    max_forward: float = 0.0           # N (thrusters, azimuths)
    max_reverse: float = 0.0           # N, >= 0
    time_constant: float = 1.0         # s, first-order thrust response
    diameter: float = 0.0              # m, propeller (slipstream on a rudder behind it)
    angle_range: tuple = (-math.pi, math.pi)   # rad (azimuth angle or rudder angle)
    rate_limit: float = 0.0            # rad/s, 0 = instantaneous
    initial_angle: float = 0.0         # rad (azimuths)
    area: float = 0.0                  # m^2 (rudder)
    aspect_ratio: float = 1.5          # span^2 / area (rudder)
    stall_angle: float = math.radians(35.0)   # rad (rudder)
    propeller: str = ''                # name of the thruster driving the rudder's inflow
    open_water: tuple = ()             # (K_T0, J_0) of K_T(J) = K_T0 (1 - J/J_0); () = none
    wake_fraction: float = 0.0         # w, V_a = (1 - w) u

    @property
    def full_circle(self) -> bool:
        """An azimuth that turns all the way round."""
        return self.angle_range[1] - self.angle_range[0] >= 2.0 * math.pi - 1e-9

    def advance_speed(self, along: float) -> float:
        """V_a = (1 - w) ``along`` (the ship's speed through the water along the thrust
        direction), m/s, at least 0."""
        return max((1.0 - self.wake_fraction) * along, 0.0)

    def _speed_slope(self, density: float) -> float:
        """D sqrt(rho K_T0) / J_0: the thrust lost per sqrt(N) of setting and m/s of V_a."""
        kt0, j0 = self.open_water
        return self.diameter * math.sqrt(density * kt0) / j0

    def delivered_thrust(self, setting: float, advance_speed: float, density: float) -> float:
        """Thrust (N) a setting T_b (N at J = 0) delivers at V_a (module docstring)."""
        if not self.open_water or setting <= 0.0 or advance_speed <= 0.0:
            return setting
        return max(setting - self._speed_slope(density) * math.sqrt(setting) * advance_speed,
                   0.0)

    def setting_for(self, thrust: float, advance_speed: float, density: float) -> float:
        """The setting T_b that delivers ``thrust`` at V_a (inverse of delivered_thrust)."""
        if not self.open_water or thrust <= 0.0 or advance_speed <= 0.0:
            return thrust
        a = self._speed_slope(density) * advance_speed
        root = 0.5 * (a + math.sqrt(a * a + 4.0 * thrust))
        return root * root

    def lift_slope(self) -> float:
        """Helmbold's lift slope dC_L/dalpha of the rudder, 1/rad."""
        lam = self.aspect_ratio
        return 2.0 * math.pi * lam / (2.0 + math.sqrt(lam * lam + 4.0))

    def lift_coefficient(self, alpha: float) -> float:
        """C_L at angle of attack alpha (rad): linear to the stall angle, then 60 % of it."""
        slope = self.lift_slope()
        if abs(alpha) <= self.stall_angle:
            return slope * alpha
        return math.copysign(POST_STALL_FRACTION * slope * self.stall_angle, alpha)

    def drag_coefficient(self, alpha: float) -> float:
        """C_D = profile drag + induced drag C_L^2 / (pi Lambda)."""
        lift = self.lift_coefficient(alpha)
        return RUDDER_PROFILE_DRAG + lift * lift / (math.pi * self.aspect_ratio)


def _where(index: int, entry) -> str:
    name = entry.get('name') if isinstance(entry, dict) else None
    return f"actuator '{name}'" if isinstance(name, str) and name else f'actuator {index + 1}'


def _number(value, what: str, low: float = -math.inf, high: float = math.inf,
            positive: bool = False) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"parameter '{PARAMETER}': {what} expects a number, got "
                             f'{value!r}.') from None
    if not math.isfinite(number) or number < low or number > high or (
            positive and number <= 0.0):
        bounds = ('a positive finite number' if positive and high == math.inf else
                  f'a finite number in [{low:g}, {high:g}]')
        raise ParameterError(f"parameter '{PARAMETER}': {what} expects {bounds}, got "
                             f'{value!r}.')
    return number


def _vector3(value, what: str) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ParameterError(f"parameter '{PARAMETER}': {what} expects 3 numbers [x, y, z], "
                             f'got {value!r}.')
    return tuple(_number(v, what) for v in value)


def _parse_list(text: str) -> list:
    try:
        data = yaml.safe_load(text)       # YAML is a superset of JSON
    except yaml.YAMLError as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else 'syntax error'
        raise ParameterError(f"parameter '{PARAMETER}' expects a YAML or JSON list of "
                             f'actuators, could not read it ({first}).') from None
    if data is None:
        return []
    if not isinstance(data, list):
        raise ParameterError(f"parameter '{PARAMETER}' expects a YAML or JSON list of "
                             f'actuators, got a {type(data).__name__}.')
    return data


def _one(index: int, entry, box: Optional[tuple]) -> Actuator:
    where = _where(index, entry)
    if not isinstance(entry, dict):
        raise ParameterError(f"parameter '{PARAMETER}': {where} expects a mapping of fields, "
                             f'got {entry!r}.')
    kind = entry.get('type')
    if kind not in KINDS:
        raise ParameterError(f"parameter '{PARAMETER}': {where} field 'type' expects one of "
                             f"{', '.join(KINDS)}, got {kind!r}.")
    fields = _FIELDS[kind]
    missing = sorted(fields['required'] - set(entry))
    if missing:
        raise ParameterError(f"parameter '{PARAMETER}': {where} ({kind}) is missing the "
                             f"field '{missing[0]}'.")
    unknown = sorted(set(entry) - fields['required'] - fields['optional'])
    if unknown:
        allowed = ', '.join(sorted(fields['required'] | fields['optional']))
        raise ParameterError(f"parameter '{PARAMETER}': {where} ({kind}) has the unknown "
                             f"field '{unknown[0]}' (expected: {allowed}).")
    name = entry['name']
    if not isinstance(name, str) or not name.strip() or not all(
            c.isalnum() or c == '_' for c in name):
        raise ParameterError(f"parameter '{PARAMETER}': {where} field 'name' expects a name "
                             f'of letters, digits and underscores, got {name!r}.')
    position = _vector3(entry['position'], f"{where} field 'position'")
    if box is not None:
        low, high = box
        slack = 1e-6 * max(1.0, float(np.max(np.asarray(high) - np.asarray(low))))
        if any(p < lo - slack or p > hi + slack for p, lo, hi in zip(position, low, high)):
            raise ParameterError(
                f"parameter '{PARAMETER}': {where} field 'position' expects a point inside "
                f"the hull's bounding box from [{', '.join(f'{v:.4g}' for v in low)}] to "
                f"[{', '.join(f'{v:.4g}' for v in high)}] m, got "
                f"[{', '.join(f'{v:g}' for v in position)}].")
    values = {'name': name, 'kind': kind, 'position': position}

    def get(field, what_low=0.0, what_high=math.inf, positive=False):
        return _number(entry[field], f"{where} field '{field}'", what_low, what_high, positive)

    if kind in ('thruster', 'azimuth'):
        values['max_forward'] = get('max_forward', 0.0, MAX_THRUST)
        if 'max_reverse' in entry:
            values['max_reverse'] = get('max_reverse', 0.0, MAX_THRUST)
        if 'time_constant' in entry:
            values['time_constant'] = get('time_constant', 0.0, 1.0e4)
        if 'diameter' in entry:
            values['diameter'] = get('diameter', 0.0, 100.0)
        if 'wake_fraction' in entry:
            values['wake_fraction'] = get('wake_fraction', 0.0, 0.9)
        if 'open_water' in entry:
            curve = entry['open_water']
            what = f"{where} field 'open_water'"
            if not isinstance(curve, (list, tuple)) or len(curve) != 2:
                raise ParameterError(f"parameter '{PARAMETER}': {what} expects [K_T0, J_0] "
                                     f'(thrust coefficient at J = 0, advance ratio of zero '
                                     f'thrust), got {curve!r}.')
            values['open_water'] = (_number(curve[0], what, 0.0, 2.0, positive=True),
                                    _number(curve[1], what, 0.0, 3.0, positive=True))
            if not values.get('diameter', 0.0) > 0.0:
                raise ParameterError(f"parameter '{PARAMETER}': {where} field 'open_water' "
                                     "needs a propeller 'diameter' > 0.")
    if kind == 'thruster':
        direction = np.array(_vector3(entry['direction'], f"{where} field 'direction'"))
        norm = float(np.linalg.norm(direction))
        if not norm > 0.0:
            raise ParameterError(f"parameter '{PARAMETER}': {where} field 'direction' expects "
                                 'a non-zero vector.')
        values['direction'] = tuple(direction / norm)
    if kind == 'azimuth':
        if 'angle_range' in entry:
            values['angle_range'] = _range(entry['angle_range'], where, 'angle_range',
                                           math.pi)
        if 'rate_limit' in entry:
            values['rate_limit'] = get('rate_limit', 0.0, 100.0)
        if 'initial_angle' in entry:
            low, high = values.get('angle_range', (-math.pi, math.pi))
            values['initial_angle'] = get('initial_angle', low, high)
    if kind == 'rudder':
        values['area'] = get('area', 0.0, 1.0e4, positive=True)
        if 'aspect_ratio' in entry:
            values['aspect_ratio'] = get('aspect_ratio', 0.0, 20.0, positive=True)
        if 'stall_angle' in entry:
            values['stall_angle'] = get('stall_angle', 0.0, 0.5 * math.pi, positive=True)
        limit = math.radians(35.0)
        if 'max_angle' in entry:
            limit = get('max_angle', 0.0, 0.5 * math.pi, positive=True)
        values['angle_range'] = (-limit, limit)
        if 'rate_limit' in entry:
            values['rate_limit'] = get('rate_limit', 0.0, 100.0)
        if 'propeller' in entry:
            values['propeller'] = str(entry['propeller'])
    return Actuator(**values)


def _range(value, where: str, field: str, limit: float) -> tuple:
    what = f"{where} field '{field}'"
    if not isinstance(value, (list, tuple)) or len(value) != 2:
        raise ParameterError(f"parameter '{PARAMETER}': {what} expects [min, max] in rad, "
                             f'got {value!r}.')
    low = _number(value[0], what, -limit, limit)
    high = _number(value[1], what, -limit, limit)
    if not low < high:
        raise ParameterError(f"parameter '{PARAMETER}': {what} expects min < max, got "
                             f'{value!r}.')
    return (low, high)


def parse_actuators(text, box: Optional[tuple] = None) -> tuple[Actuator, ...]:
    """The actuators of a YAML/JSON list (a string, or an already parsed list).

    ``box`` = (low (3,), high (3,)) is the hull's model-frame bounding box: a mount point
    outside it is refused.  Names must be unique and a rudder's ``propeller`` must name a
    thruster of the list.
    """
    entries = _parse_list(text) if isinstance(text, str) else list(text)
    actuators = tuple(_one(i, entry, box) for i, entry in enumerate(entries))
    names = [a.name for a in actuators]
    for name in names:
        if names.count(name) > 1:
            raise ParameterError(f"parameter '{PARAMETER}': actuator name '{name}' is used "
                                 'twice; names must be unique.')
    by_name = {a.name: a for a in actuators}
    for a in actuators:
        if a.kind == 'rudder' and a.propeller:
            prop = by_name.get(a.propeller)
            if prop is None or prop.kind == 'rudder':
                raise ParameterError(f"parameter '{PARAMETER}': actuator '{a.name}' field "
                                     "'propeller' expects the name of a thruster in the list, "
                                     f'got {a.propeller!r}.')
    return actuators


def dump_actuators(actuators) -> str:
    """The JSON list of ``actuators`` (a valid ``vessel.actuators`` value)."""
    out = []
    for a in actuators:
        entry = {'name': a.name, 'type': a.kind, 'position': list(a.position)}
        if a.kind == 'thruster':
            entry['direction'] = list(a.direction)
        if a.kind in ('thruster', 'azimuth'):
            entry.update(max_forward=a.max_forward, max_reverse=a.max_reverse,
                         time_constant=a.time_constant)
            if a.diameter:
                entry['diameter'] = a.diameter
            if a.open_water:
                entry.update(open_water=list(a.open_water), wake_fraction=a.wake_fraction)
        if a.kind == 'azimuth':
            entry.update(angle_range=list(a.angle_range), rate_limit=a.rate_limit)
        if a.kind == 'rudder':
            entry.update(area=a.area, aspect_ratio=a.aspect_ratio, stall_angle=a.stall_angle,
                         max_angle=a.angle_range[1], rate_limit=a.rate_limit)
            if a.propeller:
                entry['propeller'] = a.propeller
        out.append(entry)
    return json.dumps(out)
