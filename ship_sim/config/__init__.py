"""Parameters: the one source of truth for names, types, defaults, units and ranges.

The library, the ``ship-sim`` command line, the YAML files in ``config/`` and the ROS 2 node all
read this table.  Names are dotted (``ocean.wind_speed``), exactly as they appear as ROS 2
parameters; a ROS 2 parameters file nests them (``ocean: {wind_speed: 10.0}``).

A :class:`Config` is an immutable, validated mapping from every parameter name to its value.
Build one with :meth:`Config.load` (params files + ``KEY=VALUE`` overrides) or
``Config(values)``; change one with :meth:`Config.replace`, which validates the result as a
whole and returns a new object.  Any refusal raises :class:`~ship_sim.errors.ParameterError`
with one sentence naming the parameter and what was expected.
"""
from __future__ import annotations

from dataclasses import dataclass
import fnmatch
import math
import re
from typing import Any, Callable, Iterable, Iterator, Mapping, Optional, Sequence

import yaml

from ship_sim.errors import ParameterError

# Parameter kinds (mirroring ROS 2 parameter types).
DOUBLE = 'double'
INTEGER = 'integer'
BOOL = 'bool'
STRING = 'string'
DOUBLE_ARRAY = 'double_array'


@dataclass(frozen=True)
class Parameter:
    """Declaration of one parameter.

    ``length`` fixes the size of a ``double_array`` (``None``: any length); with
    ``broadcast`` a scalar is accepted and repeated ``length`` times (per-axis gains).
    ``minimum``/``maximum`` bound a number or every array element; ``exclusive_minimum``
    makes the lower bound strict.  ``read_only`` parameters need a rebuild of the ocean or the
    hull; the node refuses to change them while running.
    """

    name: str
    kind: str
    default: Any
    description: str
    unit: str = ''
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    exclusive_minimum: bool = False
    choices: tuple = ()
    length: Optional[int] = None
    broadcast: bool = False
    read_only: bool = False

    def describe_range(self) -> str:
        low = ''
        if self.minimum is not None:
            low = ('> ' if self.exclusive_minimum else '>= ') + _fmt(self.minimum)
        high = '' if self.maximum is None else '<= ' + _fmt(self.maximum)
        return ' and '.join(part for part in (low, high) if part)

    def coerce(self, value: Any) -> Any:
        """Return ``value`` normalised to this parameter's type, or raise ParameterError."""
        where = f"parameter '{self.name}'"
        if self.kind == DOUBLE:
            return self._number(value, where)
        if self.kind == INTEGER:
            if isinstance(value, bool) or not isinstance(value, int):
                if isinstance(value, float) and value.is_integer():
                    value = int(value)
                else:
                    raise ParameterError(f'{where} expects an integer, got {value!r}.')
            self._check_range(value, where)
            return int(value)
        if self.kind == BOOL:
            if not isinstance(value, bool):
                raise ParameterError(f'{where} expects true or false, got {value!r}.')
            return value
        if self.kind == STRING:
            if not isinstance(value, str):
                raise ParameterError(f'{where} expects a string, got {value!r}.')
            if self.choices and value not in self.choices:
                raise ParameterError(
                    f"{where} expects one of {', '.join(self.choices)}, got {value!r}.")
            return value
        if self.kind == DOUBLE_ARRAY:
            if self.broadcast and _is_number(value):
                value = [value] * (self.length or 1)
            if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
                if hasattr(value, 'tolist'):
                    value = value.tolist()
                else:
                    shape = f'a list of {self.length} numbers' if self.length else 'a list'
                    raise ParameterError(f'{where} expects {shape}, got {value!r}.')
            if self.length is not None and len(value) != self.length:
                extra = ' (or one number for all axes)' if self.broadcast else ''
                raise ParameterError(
                    f'{where} expects {self.length} numbers{extra}, got {len(value)}.')
            return tuple(self._number(item, where) for item in value)
        raise AssertionError(f'unknown parameter kind {self.kind}')

    def _number(self, value: Any, where: str) -> float:
        if not _is_number(value):
            raise ParameterError(f'{where} expects a number, got {value!r}.')
        number = float(value)
        if not math.isfinite(number):
            raise ParameterError(f'{where} expects a finite number, got {value!r}.')
        self._check_range(number, where)
        return number

    def _check_range(self, number: float, where: str) -> None:
        too_low = self.minimum is not None and (
            number <= self.minimum if self.exclusive_minimum else number < self.minimum)
        too_high = self.maximum is not None and number > self.maximum
        if too_low or too_high:
            unit = f' {self.unit}' if self.unit else ''
            raise ParameterError(
                f'{where} expects a value {self.describe_range()}{unit}, got {_fmt(number)}.')


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _fmt(number: float) -> str:
    return f'{number:g}'


def _p(name, kind, default, description, unit='', **kw) -> Parameter:
    return Parameter(name, kind, default, description, unit, **kw)


SPECTRA = ('flat', 'phillips', 'pierson_moskowitz', 'jonswap', 'tma', 'ochi')
SPREADINGS = ('none', 'cos2s', 'mitsuyasu', 'donelan_banner', 'cos2')
SOLVER_METHODS = ('leapfrog', 'composition4', 'sixth', 'composition6')

# The table.  Group by thesis section; keep descriptions one line, units SI.
PARAMETERS: tuple[Parameter, ...] = (
    # --- environment ---------------------------------------------------------------------------
    _p('gravity', DOUBLE, 9.8, 'Gravitational acceleration (the thesis uses 9.8).', 'm/s^2',
       minimum=0.0, maximum=100.0, exclusive_minimum=True),
    _p('density', DOUBLE, 1020.0, 'Fluid density rho in the hydrostatic force (thesis 2.19).',
       'kg/m^3', minimum=0.0, maximum=30000.0, exclusive_minimum=True),

    # --- ocean (thesis 2.2, Tessendorf) --------------------------------------------------------
    _p('ocean.spectrum', STRING, 'ochi', 'Wave spectrum of the FFT ocean.',
       choices=SPECTRA, read_only=True),
    _p('ocean.significant_wave_height', DOUBLE, 0.54,
       'Rescale the spectrum so 4*sqrt(m0) equals this; 0 = from the physical law.', 'm',
       minimum=0.0, maximum=30.0, read_only=True),
    _p('ocean.peak_period', DOUBLE, 0.0,
       'Peak period for PM/JONSWAP/TMA; 0 = from wind speed and fetch.', 's',
       minimum=0.0, maximum=60.0, read_only=True),
    _p('ocean.wind_speed', DOUBLE, 10.0, 'Wind speed (10 m above the sea).', 'm/s',
       minimum=0.0, maximum=80.0, read_only=True),
    _p('ocean.wind_direction', DOUBLE, 0.0,
       'Direction the wind (and the waves) travel to, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi, read_only=True),
    _p('ocean.fetch', DOUBLE, 100000.0, 'Fetch for JONSWAP/TMA.', 'm',
       minimum=0.0, maximum=1.0e7, exclusive_minimum=True, read_only=True),
    _p('ocean.depth', DOUBLE, 0.0, 'Water depth; 0 = deep water.', 'm',
       minimum=0.0, maximum=20000.0, read_only=True),
    _p('ocean.spreading', STRING, 'mitsuyasu', 'Directional spreading function.',
       choices=SPREADINGS, read_only=True),
    _p('ocean.spreading_exponent', DOUBLE, 10.0, "Exponent s of the 'cos2s' spreading.", '',
       minimum=0.0, maximum=1000.0, read_only=True),
    _p('ocean.jonswap_gamma', DOUBLE, 3.3, 'JONSWAP/TMA peak enhancement factor gamma.', '',
       minimum=1.0, maximum=20.0, read_only=True),
    _p('ocean.phillips_alpha', DOUBLE, 8.1e-3,
       'Phillips constant alpha (thesis 2.15 amplitude A = alpha*pi/L^2).', '',
       minimum=0.0, maximum=1.0, read_only=True),
    _p('ocean.ochi_parameters', DOUBLE_ARRAY, (),
       'Ochi-Hubble [Hs1, Hs2, wm1, wm2, lambda1, lambda2] (m, m, rad/s, rad/s, -, -); '
       'empty = the most-probable family from significant_wave_height.', '',
       minimum=0.0, read_only=True),
    _p('ocean.grid_size', INTEGER, 256, 'FFT grid cells per side N (a power of two).', '',
       minimum=4, maximum=4096, read_only=True),
    _p('ocean.patch_size', DOUBLE, 400.0, 'Side L of the periodic ocean patch.', 'm',
       minimum=0.0, maximum=1.0e6, exclusive_minimum=True, read_only=True),
    _p('ocean.seed', INTEGER, 1, 'Random seed: with the other ocean parameters it fixes the sea.',
       '', minimum=0, maximum=2**63 - 1, read_only=True),
    _p('ocean.sea_level', DOUBLE, 0.0, 'Height of the mean sea surface in the world frame.', 'm',
       minimum=-1.0e4, maximum=1.0e4, read_only=True),
    _p('ocean.choppiness', DOUBLE, 0.0,
       'Choppy-wave horizontal displacement scale lambda (0 = plain height field).', '',
       minimum=0.0, maximum=2.0, read_only=True),

    # --- hull (thesis 2.1, 2.4, 2.6) -----------------------------------------------------------
    _p('ship.mesh', STRING, 'builtin:torus',
       'Simulation mesh: a file trimesh reads, or builtin:torus, builtin:box, builtin:cargo.',
       read_only=True),
    _p('ship.render_mesh', STRING, '',
       "Display mesh moved with the simulated rigid transform; '' = the built-in's own or "
       'ship.mesh.', read_only=True),
    _p('ship.scale', DOUBLE, 1.0, 'Scale applied to mesh coordinates (e.g. 0.01 for cm).', '',
       minimum=0.0, maximum=1.0e6, exclusive_minimum=True, read_only=True),
    _p('ship.box_size', DOUBLE_ARRAY, (10.0, 4.0, 2.0),
       'builtin:box length (x), beam (y) and height (z).', 'm', length=3,
       minimum=0.0, exclusive_minimum=True, read_only=True),
    _p('ship.mass', DOUBLE, 0.0,
       "Total mass; 0 = the built-in's nominal mass (torus 500 kg, cargo 1.2e7 kg, box half "
       'its volume of water).', 'kg', minimum=0.0, read_only=True),
    _p('ship.weights', STRING, '',
       "Painted per-vertex weights (thesis 2.21-2.23): '' = the built-in's default painting "
       "(uniform for files), 'uniform', 'nose_heavy' (builtin:cargo), 'vertex_colors', or a "
       '.txt/.csv/.npy file with one weight in [0, 1] per vertex.', read_only=True),
    _p('ship.initial_position', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial centre-of-mass position (world).', 'm', length=3, minimum=-1.0e7,
       maximum=1.0e7, read_only=True),
    _p('ship.initial_orientation', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial roll, pitch, yaw (fixed-axis x-y-z, REP 103).', 'rad', length=3,
       read_only=True),
    _p('ship.initial_velocity', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial centre-of-mass velocity (world).', 'm/s', length=3, minimum=-1.0e6,
       maximum=1.0e6, read_only=True),
    _p('ship.initial_angular_velocity', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial angular velocity (world).', 'rad/s', length=3, minimum=-1.0e6,
       maximum=1.0e6, read_only=True),
    _p('ship.start_at_equilibrium', BOOL, False,
       'Place the ship at its calm-water equilibrium (x, y and yaw kept) before starting.',
       read_only=True),

    # --- hydrostatic force (thesis 2.3) --------------------------------------------------------
    _p('hydrostatics.method', STRING, 'centroid',
       "'centroid': -rho g d n A at each submerged centroid (thesis 2.19); 'clipped': "
       'triangles cut at the waterline with exact per-piece moments.',
       choices=('centroid', 'clipped')),

    # --- solver (thesis 2.1) -------------------------------------------------------------------
    _p('solver.method', STRING, 'composition4',
       "'leapfrog' (2.13, order 2), 'composition4' (2.14, order 4; 'sixth' is the thesis' "
       "name for it), 'composition6' (order 6).", choices=SOLVER_METHODS),
    _p('solver.frame_rate', DOUBLE, 20.0, 'Frames per simulated second.', 'Hz',
       minimum=0.0, maximum=10000.0, exclusive_minimum=True, read_only=True),
    _p('solver.substeps', INTEGER, 100, 'Solver steps per frame.', '',
       minimum=1, maximum=100000),
    _p('solver.rotation', STRING, 'momentum',
       "'momentum': L += tau dt, omega = I^-1 L (keeps the gyroscopic term); 'thesis': "
       'omega += I^-1 tau dt (2.5).', choices=('momentum', 'thesis')),

    # --- PID controller (thesis 2.5, 3.4, 4.3) -------------------------------------------------
    _p('pid.enabled', BOOL, False, 'Apply the PID force (2.24) to the centre of mass.'),
    _p('pid.kp', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Proportional gains per world axis (one number = all axes).', 'N/m (N/m/kg normalised)',
       length=3, broadcast=True, minimum=0.0),
    _p('pid.ki', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Integral gains per world axis (one number = all axes).', 'N/(m s)', length=3,
       broadcast=True, minimum=0.0),
    _p('pid.kd', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Derivative gains per world axis (one number = all axes).', 'N s/m', length=3,
       broadcast=True, minimum=0.0),
    _p('pid.mass_normalized', BOOL, False,
       'Multiply the gains by the ship mass (gains become accelerations per error).'),
    _p('pid.target_position', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Target centre-of-mass position (world).', 'm', length=3),
    _p('pid.target_velocity', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Target centre-of-mass velocity (world).', 'm/s', length=3),
    _p('pid.integral_limit', DOUBLE, 0.0,
       'Anti-windup: clamp each axis of the error integral to +-this; 0 = no limit.', 'm s',
       minimum=0.0),
    _p('pid.trajectory_times', DOUBLE_ARRAY, (),
       'Keyframe times of a target trajectory (increasing); empty = fixed target.', 's',
       minimum=0.0),
    _p('pid.trajectory_positions', DOUBLE_ARRAY, (),
       'Keyframe target positions, x y z per keyframe (linear in between).', 'm'),
    _p('pid.target_timeout', DOUBLE, 0.0,
       'Node: drop a topic target not refreshed within this time; 0 = never.', 's',
       minimum=0.0),
    _p('pid.heading.enabled', BOOL, False, 'Apply a yaw torque steering the heading.'),
    _p('pid.heading.kp', DOUBLE, 0.0, 'Heading proportional gain.', 'N m/rad', minimum=0.0),
    _p('pid.heading.ki', DOUBLE, 0.0, 'Heading integral gain.', 'N m/(rad s)', minimum=0.0),
    _p('pid.heading.kd', DOUBLE, 0.0, 'Heading derivative gain.', 'N m s/rad', minimum=0.0),
    _p('pid.heading.target', DOUBLE, 0.0, 'Target yaw, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi),

    # --- damping (thesis 2.5) ------------------------------------------------------------------
    _p('damping.angular', DOUBLE, 0.0,
       'Fraction of omega removed each solver step (thesis: 0.001 is already strong).', '',
       minimum=0.0, maximum=1.0, exclusive_minimum=False),
    _p('damping.linear', DOUBLE, 0.0,
       'Linear velocity damping rate c (v decays as exp(-c t)).', '1/s',
       minimum=0.0, maximum=1.0e4),

    # --- node and outputs (ROS 2) --------------------------------------------------------------
    _p('frame_id', STRING, 'world', 'World frame (ENU, REP 103/105).'),
    _p('child_frame_id', STRING, 'base_link', 'Body frame of the ship (x bow, y port, z up).'),
    _p('real_time_factor', DOUBLE, 1.0,
       'Simulated seconds per wall second; 0 = as fast as possible.', '',
       minimum=0.0, maximum=1000.0),
    _p('publish_clock', BOOL, True, 'Publish /clock (simulation time).', read_only=True),
    _p('publish_rate', DOUBLE, 0.0,
       'Rate of pose/twist/odom/wrench; 0 = every frame.', 'Hz', minimum=0.0, maximum=10000.0),
    _p('wave_height_rate', DOUBLE, 2.0, 'Rate of the wave_height grid; 0 = never.', 'Hz',
       minimum=0.0, maximum=1000.0),
    _p('hull_rate', DOUBLE, 1.0, 'Rate of the hull marker; 0 = never.', 'Hz',
       minimum=0.0, maximum=1000.0),
    _p('status_period', DOUBLE, 1.0, 'Seconds between status log lines; 0 = none.', 's',
       minimum=0.0, maximum=3600.0),
    _p('on_instability', STRING, 'pause',
       "What to do when the state becomes non-finite or absurd: 'hold' the last good state, "
       "'reset', or 'pause'.", choices=('hold', 'reset', 'pause')),
)

PARAMETERS_BY_NAME: dict[str, Parameter] = {p.name: p for p in PARAMETERS}
DEFAULTS: dict[str, Any] = {p.name: p.coerce(p.default) for p in PARAMETERS}

# Whole-config consistency checks: each takes the full values dict and returns None or one
# sentence.  Modules that own a constraint append to this list via ``consistency_check``.
_CHECKS: list[Callable[[Mapping[str, Any]], Optional[str]]] = []


def consistency_check(func: Callable[[Mapping[str, Any]], Optional[str]]):
    """Register ``func(values) -> None | sentence`` as a whole-config check (decorator)."""
    _CHECKS.append(func)
    return func


@consistency_check
def _check_trajectory(values: Mapping[str, Any]) -> Optional[str]:
    times = values['pid.trajectory_times']
    positions = values['pid.trajectory_positions']
    if len(positions) != 3 * len(times):
        return ("parameter 'pid.trajectory_positions' expects 3 numbers (x y z) per entry of "
                f"'pid.trajectory_times' ({3 * len(times)}), got {len(positions)}.")
    if any(b <= a for a, b in zip(times, times[1:])):
        return "parameter 'pid.trajectory_times' expects strictly increasing times."
    return None


@consistency_check
def _check_grid(values: Mapping[str, Any]) -> Optional[str]:
    n = values['ocean.grid_size']
    if n & (n - 1):
        return f"parameter 'ocean.grid_size' expects a power of two, got {n}."
    return None


@consistency_check
def _check_box(values: Mapping[str, Any]) -> Optional[str]:
    # a needle or a sheet has no 3-D hull to float, and its even triangulation would need
    # billions of triangles (a 1e20 x 1 x 1 box asked for 1.4 TiB)
    if values['ship.mesh'] != 'builtin:box':
        return None
    sides = values['ship.box_size']
    if max(sides) > 1.0e5 or max(sides) > 1.0e3 * min(sides):
        return ("parameter 'ship.box_size' expects sides of at most 1e5 m within a factor "
                f"1000 of each other, got [{', '.join(_fmt(s) for s in sides)}].")
    return None


@consistency_check
def _check_ochi(values: Mapping[str, Any]) -> Optional[str]:
    ochi = values['ocean.ochi_parameters']
    if len(ochi) not in (0, 6):
        return ("parameter 'ocean.ochi_parameters' expects 6 numbers "
                f'[Hs1, Hs2, wm1, wm2, lambda1, lambda2] or none, got {len(ochi)}.')
    return None


def flatten(tree: Mapping[str, Any], prefix: str = '') -> dict[str, Any]:
    """Flatten nested dicts to dotted names (``{'ocean': {'seed': 1}}`` -> ``ocean.seed``)."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def _node_pattern_matches(pattern: str, node_fqn: str) -> bool:
    """ROS 2 params-file node key matching: '/**', 'name', '/ns/name', '*' and '**' wildcards."""
    pattern = pattern.strip()
    if not pattern.startswith('/'):
        pattern = '/' + pattern
    if pattern == '/**':
        return True
    if pattern == node_fqn:
        return True
    # '**' matches any number of tokens, '*' exactly one.
    pat_tokens = pattern.strip('/').split('/')
    name_tokens = node_fqn.strip('/').split('/')
    return _match_tokens(pat_tokens, name_tokens)


def _match_tokens(pattern: Sequence[str], tokens: Sequence[str]) -> bool:
    if not pattern:
        return not tokens
    head, rest = pattern[0], pattern[1:]
    if head == '**':
        return any(_match_tokens(rest, tokens[i:]) for i in range(len(tokens) + 1))
    if not tokens:
        return False
    return fnmatch.fnmatchcase(tokens[0], head) and _match_tokens(rest, tokens[1:])


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, reading exponent floats without a dot or sign as numbers.

    PyYAML follows YAML 1.1, where ``1e5`` and ``1.0e7`` are strings; YAML 1.2 and the ROS 2
    parameter parser read them as doubles, so ``fetch: 1e5`` means the same here as in ROS.
    """


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$'), list('-+0123456789'))


def read_params_file(path: str, node_fqn: str = '/ship_sim') -> dict[str, Any]:
    """Read a ROS 2 parameters YAML file and return the dotted values meant for ``node_fqn``.

    Sections apply in file order, like ``--ros-args --params-file``; a later file overrides
    an earlier one.  Keys that are not parameters are left for :class:`Config` to refuse.
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.load(stream, Loader=_Loader)
    except FileNotFoundError:
        raise ParameterError(f"params file '{path}' does not exist.") from None
    except OSError as error:
        raise ParameterError(f"params file '{path}' cannot be read ({error.strerror}).") from None
    except UnicodeDecodeError:
        raise ParameterError(f"params file '{path}' is not UTF-8 text (expected a ROS 2 "
                             'parameters YAML file).') from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f' at line {mark.line + 1}' if mark is not None else ''
        raise ParameterError(f"params file '{path}' is not valid YAML{where}.") from None
    if document is None:
        return {}
    if not isinstance(document, Mapping):
        raise ParameterError(
            f"params file '{path}' expects 'node_name: ros__parameters: ...' sections.")
    values: dict[str, Any] = {}
    for node_key, section in document.items():
        if not isinstance(section, Mapping) or 'ros__parameters' not in section:
            raise ParameterError(
                f"params file '{path}' section '{node_key}' expects a 'ros__parameters' key.")
        if not _node_pattern_matches(str(node_key), node_fqn):
            continue
        params = section['ros__parameters'] or {}
        if not isinstance(params, Mapping):
            raise ParameterError(
                f"params file '{path}' section '{node_key}' expects parameters under "
                "'ros__parameters'.")
        values.update(flatten(params))
    return values


def parse_assignment(text: str) -> tuple[str, Any]:
    """Parse one ``KEY=VALUE`` override; VALUE is YAML (``[0.0, 0.0, 1.0]``, ``true``, ``3``)."""
    key, sep, raw = text.partition('=')
    key = key.strip()
    if not sep or not key:
        raise ParameterError(f"--set expects KEY=VALUE, got '{text}'.")
    try:
        value = yaml.load(raw, Loader=_Loader) if raw.strip() else ''
    except yaml.YAMLError:
        raise ParameterError(f"--set {key}: value '{raw}' is not valid YAML.") from None
    return key, value


class Config(Mapping[str, Any]):
    """Immutable, validated values of every parameter (defaults filled in)."""

    __slots__ = ('_values',)

    def __init__(self, values: Optional[Mapping[str, Any]] = None) -> None:
        merged = dict(DEFAULTS)
        for name, value in (values or {}).items():
            parameter = PARAMETERS_BY_NAME.get(name)
            if parameter is None:
                raise ParameterError(_unknown(name))
            merged[name] = parameter.coerce(value)
        for check in _CHECKS:
            sentence = check(merged)
            if sentence:
                raise ParameterError(sentence)
        object.__setattr__(self, '_values', merged)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError('Config is immutable; use replace().')

    @classmethod
    def load(cls, params_files: Iterable[str] = (), assignments: Iterable[str] = (),
             overrides: Optional[Mapping[str, Any]] = None,
             node_fqn: str = '/ship_sim') -> 'Config':
        """Layer params files (in order), then ``KEY=VALUE`` assignments, then ``overrides``."""
        values: dict[str, Any] = {}
        for path in params_files:
            values.update(read_params_file(path, node_fqn))
        for text in assignments:
            key, value = parse_assignment(text)
            values[key] = value
        values.update(overrides or {})
        return cls(values)

    def replace(self, changes: Mapping[str, Any]) -> 'Config':
        """Return a new Config with ``changes`` applied (validated as a whole)."""
        values = dict(self._values)
        values.update(changes)
        return Config(values)

    def changed(self, other: 'Config') -> set[str]:
        """Names whose values differ between ``self`` and ``other``."""
        return {name for name in self._values if self._values[name] != other[name]}

    def section(self, prefix: str) -> dict[str, Any]:
        """Values under ``prefix.`` with the prefix removed (``section('ocean')['seed']``)."""
        start = prefix + '.'
        return {k[len(start):]: v for k, v in self._values.items() if k.startswith(start)}

    def to_params_yaml(self, node_key: str = '/**', only_changed: bool = False) -> str:
        """Render as a ROS 2 parameters file (nested), e.g. to store beside a run."""
        tree: dict[str, Any] = {}
        for name, value in self._values.items():
            if only_changed and value == DEFAULTS[name]:
                continue
            node = tree
            *parents, leaf = name.split('.')
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = list(value) if isinstance(value, tuple) else value
        return yaml.safe_dump({node_key: {'ros__parameters': tree}}, sort_keys=False)

    def __getitem__(self, name: str) -> Any:
        try:
            return self._values[name]
        except KeyError:
            raise ParameterError(_unknown(name)) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        changed = {k: v for k, v in self._values.items() if v != DEFAULTS[k]}
        return f'Config({changed!r})'

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Config) and self._values == other._values

    def __hash__(self) -> int:
        return hash(tuple(sorted(self._values.items())))


def _unknown(name: str) -> str:
    close = [n for n in PARAMETERS_BY_NAME if n.split('.')[-1] == name.split('.')[-1]]
    hint = f" (did you mean '{close[0]}'?)" if close else ''
    return f"unknown parameter '{name}'{hint}."
