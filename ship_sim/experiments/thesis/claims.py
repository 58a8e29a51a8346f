"""The thesis' qualitative chapter 3 claims as a table, and the one evaluator of it.

Each :class:`Claim` row names the thesis section and the sentence it checks, the numbers it
reads (``metrics``: name -> ``'RUN.COLUMN'`` of ``results.csv``, a sum of such, or a
:class:`Derived` value of other metrics; a claim needing custom logic gives a function of the
runs instead), the conditions that make it hold (``holds``, all of them: ``'NAME OP TERM'``,
``'NAME OP TERM * TERM'`` or ``'NAME OP TERM + TERM'``, OP one of ``< <= > >= ==``, a TERM a
metric, a number or a quoted string: the predicate and its threshold), and the ``measured``
text, a :meth:`str.format` template over the metrics that states the numbers and the rule.
A claim whose runs or columns are missing is "not measured".
"""
from __future__ import annotations

from dataclasses import dataclass
import operator
from typing import Any, Callable, Mapping, Optional, Union

OPERATORS: dict[str, Callable[[Any, Any], bool]] = {
    '<': operator.lt, '<=': operator.le, '>': operator.gt, '>=': operator.ge, '==': operator.eq}


@dataclass(frozen=True)
class Derived:
    """A metric computed from other metrics of the same claim: ``function(*of)``."""

    function: Callable[..., Any]
    of: tuple[str, ...]


Runs = Mapping[str, Mapping[str, Any]]   # run name -> results row
Metrics = Union[Mapping[str, Union[str, Derived]], Callable[[Runs], dict[str, Any]]]


@dataclass(frozen=True)
class Claim:
    """One row of the claims table (see the module docstring)."""

    section: str                 # thesis section, e.g. '3.2.1'
    text: str                    # the thesis' sentence, as the report shows it
    metrics: Metrics             # name -> source, or a function of the runs for custom logic
    holds: tuple[str, ...]       # conditions over the metrics, all must be true
    measured: str                # template: the numbers and the rule in words


def column(runs: Runs, name: str, key: str) -> float:
    """Run ``name``'s ``key`` as a float; KeyError when the run or the value is missing."""
    value = runs.get(name, {}).get(key)
    if value is None or value == '':
        raise KeyError(f'{name}.{key}')
    return float(value)


def _source(runs: Runs, source: str) -> float:
    """``'RUN.COLUMN'`` or ``'RUN.COLUMN + RUN.COLUMN + ...'`` (summed left to right)."""
    total = None
    for term in source.split(' + '):
        name, _, key = term.partition('.')
        value = column(runs, name, key)
        total = value if total is None else total + value
    return total


def rocking(run: str) -> str:
    """Roll + pitch rms (deg) of a run: how much it rocks."""
    return f'{run}.roll_rms + {run}.pitch_rms'


def difference(value: float, reference: float) -> float:
    return abs(value - reference)


def relative_change(value: float, reference: float) -> float:
    return abs(value - reference) / max(reference, 1e-9)


def percent(fraction: float) -> float:
    return 100 * fraction


def centimetres(metres: float) -> float:
    return 100 * metres


def fastest_torus_run(runs: Runs) -> dict[str, Any]:
    """The torus run with the largest horizontal speed (thesis §3.2.3)."""
    speeds = {n: column(runs, n, 'max_horizontal_speed') for n in runs
              if n.startswith('torus-')}
    fastest = max(speeds, key=speeds.get)
    return {'fastest': fastest, 'fastest_speed': speeds[fastest],
            'storm_none_speed': speeds.get('torus-storm-none', float('nan'))}


CLAIMS: tuple[Claim, ...] = (
    Claim('2.6', 'Render-optimised geometry gives a much less smooth hydrostatic force and '
          'torque than the even proxy mesh (figs 2.2, 2.3).',
          {'render_f': 'geometry-render.force_roughness',
           'proxy_f': 'geometry-proxy.force_roughness',
           'render_t': 'geometry-render.torque_roughness',
           'proxy_t': 'geometry-proxy.torque_roughness'},
          ('render_f > 2 * proxy_f', 'render_t > 2 * proxy_t'),
          'frame-to-frame roughness of the vertical force: render mesh {render_f:.4f}, proxy '
          '{proxy_f:.4f}; of the torque: {render_t:.4f} vs {proxy_t:.4f} (holds if both are '
          '> 2x rougher on the render mesh)'),
    Claim('3.2.1', 'The undamped torus on flat water bounces indefinitely ...',
          {'early': 'torus-flat-none.quarters_heave_amplitude_early',
           'late': 'torus-flat-none.quarters_heave_amplitude_late'},
          ('late > 0.5 * early', 'early > 0.01'),
          'heave amplitude first quarter {early:.3f} m, last quarter {late:.3f} m '
          '(holds if the last is > 50 % of the first)'),
    Claim('3.2.1', '... and eventually rocks side to side / turns towards its side.',
          {'early': 'torus-flat-none.quarters_max_tilt_early',
           'late': 'torus-flat-none.quarters_max_tilt_late'},
          ('late > 5.0', 'late > 2 * early'),
          'max tilt first quarter {early:.2f} deg, last quarter {late:.2f} deg '
          '(holds if the last exceeds 5 deg and twice the first)'),
    Claim('3.2.1', 'PID velocity damping (kd = 10) does not bring the torus to rest within 500 '
          'frames.',
          {'early': 'torus-flat-pid.quarters_heave_amplitude_early',
           'late': 'torus-flat-pid.quarters_heave_amplitude_late'},
          ('late > 0.1 * early',),
          'torus-flat-pid heave amplitude first quarter {early:.3f} m, last {late:.3f} m '
          '(holds if the last is > 10 % of the first: no rest within the run)'),
    Claim('3.2.1', 'With angular damping the torus bounces with little to no change in '
          'rotation.',
          {'tilt': 'torus-flat-angular.max_tilt',
           'late': 'torus-flat-angular.quarters_heave_amplitude_late'},
          ('tilt < 2.0', 'late > 0.01'),
          'torus-flat-angular max tilt {tilt:.3f} deg, last-quarter heave amplitude '
          '{late:.3f} m (holds if tilt < 2 deg while it still bounces > 1 cm)'),
    Claim('3.2.1', 'PID + angular damping keeps the torus off its side and lowers the bounces.',
          {'tilt': 'torus-flat-both.max_tilt',
           'both': 'torus-flat-both.quarters_heave_amplitude_late',
           'angular': 'torus-flat-angular.quarters_heave_amplitude_late'},
          ('tilt < 5.0', 'both < angular'),
          'torus-flat-both max tilt {tilt:.3f} deg, last-quarter heave {both:.4f} m vs '
          '{angular:.4f} m with angular damping alone (holds if tilt < 5 deg and the bounce '
          'is lower)'),
    Claim('3.2.2', 'On mild waves the torus travels horizontally (unlike on flat water).',
          {'mild': 'torus-mild-none.drift', 'flat': 'torus-flat-none.drift'},
          ('mild > 0.05', 'mild > 3 * flat'),
          'drift {mild:.3f} m on mild waves vs {flat:.4f} m on flat water (holds if the mild '
          'drift exceeds 5 cm and 3x the flat one)'),
    Claim('3.2.2', 'Undamped on mild waves the torus turns onto its side (spins like a coin).',
          {'tilt': 'torus-mild-none.max_tilt'},
          ('tilt > 45.0',),
          'torus-mild-none max tilt {tilt:.1f} deg (holds if > 45 deg: it turns onto its '
          'side)'),
    Claim('3.2.2', "The PID reduces the torus' horizontal movement on mild waves.",
          {'pid': 'torus-mild-pid.drift', 'none': 'torus-mild-none.drift'},
          ('pid < none',),
          'drift with PID {pid:.3f} m vs {none:.3f} m without (holds if less)'),
    Claim('3.2.3', 'On storm waves the undamped torus moves faster than in any other run.',
          fastest_torus_run,
          ("fastest == 'torus-storm-none'",),
          'fastest torus run: {fastest} ({fastest_speed:.2f} m/s); torus-storm-none '
          '{storm_none_speed:.2f} m/s'),
    Claim('3.2.3', "The PID slows the torus' movement on storm waves.",
          {'pid': 'torus-storm-pid.drift', 'none': 'torus-storm-none.drift'},
          ('pid < none',),
          'drift with PID {pid:.2f} m vs {none:.2f} m without (holds if less)'),
    Claim('3.2.3', 'Angular damping keeps the torus from flipping on storm waves.',
          {'angular': 'torus-storm-angular.max_tilt', 'pid': 'torus-storm-pid.max_tilt'},
          ('angular < 90.0', 'pid > angular'),
          'max tilt with angular damping {angular:.1f} deg, with PID only {pid:.1f} deg '
          '(holds if the angular run never passes 90 deg and tilts less)'),
    Claim('3.2.3', 'With angular damping the torus moves along the storm sea much less.',
          {'angular': 'torus-storm-angular.drift', 'none': 'torus-storm-none.drift'},
          ('angular < none',),
          'torus drift on storm waves {angular:.2f} m with angular damping vs {none:.2f} m '
          'without (holds if less)'),
    Claim('3.3.1', 'The undamped cargo ship on flat water rocks while it bobs, never leaving '
          'the water.',
          {'heave': 'cargo-flat-none.heave_amplitude',
           'pitch': 'cargo-flat-none.pitch_amplitude',
           'roll': 'cargo-flat-none.roll_amplitude',
           'draft': 'cargo-flat-none.min_draft',
           'rock': Derived(max, ('pitch', 'roll'))},
          ('heave > 0.1', 'rock > 0.05', 'draft > 0'),
          'heave amplitude {heave:.3f} m, pitch {pitch:.3f} deg, roll {roll:.3f} deg, '
          'minimum keel depth {draft:.2f} m (holds if it bobs > 10 cm, rocks > 0.05 deg and '
          'the keel stays wet)'),
    Claim('3.3.1-2', 'PID kd = 10 makes no noticeable difference to a 12,000 t ship.',
          {'flat_pid': 'cargo-flat-pid.heave_amplitude',
           'flat_none': 'cargo-flat-none.heave_amplitude',
           'mild_pid': 'cargo-mild-pid.heave_amplitude',
           'mild_none': 'cargo-mild-none.heave_amplitude',
           'flat_change': Derived(relative_change, ('flat_pid', 'flat_none')),
           'mild_change': Derived(relative_change, ('mild_pid', 'mild_none')),
           'flat_percent': Derived(percent, ('flat_change',)),
           'mild_percent': Derived(percent, ('mild_change',))},
          ('flat_change < 0.05', 'mild_change < 0.05'),
          'flat: heave {flat_pid:.4f} vs {flat_none:.4f} m ({flat_percent:.2f} %); '
          'mild: heave {mild_pid:.4f} vs {mild_none:.4f} m ({mild_percent:.2f} %) '
          '(holds if < 5 % change)'),
    Claim('3.3.1', "Angular damping prevents the cargo ship's rocking almost entirely while "
          'it still bobs.',
          {'angular': 'cargo-flat-angular.pitch_rms + cargo-flat-angular.roll_rms',
           'none': 'cargo-flat-none.pitch_rms + cargo-flat-none.roll_rms',
           'heave_a': 'cargo-flat-angular.heave_amplitude',
           'heave_n': 'cargo-flat-none.heave_amplitude'},
          ('angular < 0.1 * none', 'heave_a > 0.5 * heave_n'),
          'roll + pitch rms {angular:.4f} deg with angular damping vs {none:.4f} deg without; '
          'heave {heave_a:.3f} vs {heave_n:.3f} m (holds if rocking < 10 % while the heave '
          'stays > 50 %)'),
    Claim('3.3.2', 'On mild waves the undamped cargo ship moves as on flat water, plus a '
          'small side-to-side roll.',
          {'heave_m': 'cargo-mild-none.heave_amplitude',
           'heave_f': 'cargo-flat-none.heave_amplitude',
           'roll_m': 'cargo-mild-none.roll_rms',
           'roll_f': 'cargo-flat-none.roll_rms',
           'heave_difference': Derived(difference, ('heave_m', 'heave_f'))},
          ('heave_difference < 0.1 * heave_f', 'roll_m > 0.01', 'roll_m > 2 * roll_f'),
          'heave amplitude {heave_m:.3f} m mild vs {heave_f:.3f} m flat; roll rms {roll_m:.3f} '
          'vs {roll_f:.4f} deg (holds if the heave is within 10 % and the roll appears: > 0.01 '
          'deg and 2x flat)'),
    Claim('3.3.3', 'On storm waves the undamped cargo ship lists at moments but stays upright.',
          {'tilt': 'cargo-storm-none.max_tilt', 'capsizes': 'cargo-storm-none.capsizes'},
          ('tilt < 30.0', 'capsizes == 0'),
          'cargo-storm-none max tilt {tilt:.2f} deg, capsizes {capsizes:.0f} (holds if it '
          'stays upright: tilt < 30 deg)'),
    Claim('3.3.3', 'With the PID the cargo ship bobs less but rocks more on storm waves.',
          {'heave_p': 'cargo-storm-pid.heave_rms', 'heave_n': 'cargo-storm-none.heave_rms',
           'roll_p': 'cargo-storm-pid.roll_rms', 'roll_n': 'cargo-storm-none.roll_rms'},
          ('heave_p < 0.98 * heave_n', 'roll_p > 1.02 * roll_n'),
          'heave rms {heave_p:.4f} vs {heave_n:.4f} m, roll rms {roll_p:.4f} vs {roll_n:.4f} '
          'deg (holds if PID bobs > 2 % less and rocks > 2 % more)'),
    Claim('3.3.3', 'Angular damping makes the cargo ship barely rock on storm waves; PID + '
          'angular even less.',
          {'none': rocking('cargo-storm-none'), 'angular': rocking('cargo-storm-angular'),
           'both': rocking('cargo-storm-both')},
          ('angular < 0.5 * none', 'both <= 1.01 * angular'),
          'roll + pitch rms: none {none:.3f}, angular {angular:.3f}, both {both:.3f} deg '
          '(holds if angular < 50 % of none and both <= angular)'),
    Claim('3.4', 'The PID animation lags behind the moving target ...',
          {'lag': 'pid-animation.tracking_max_lag'},
          ('lag > 5.0',),
          'largest distance behind the target {lag:.1f} m (holds if > 5 m)'),
    Claim('3.4', '... then overshoots it.',
          {'over': 'pid-animation.tracking_max_overshoot',
           'lag_frame': 'pid-animation.tracking_lag_frame',
           'over_frame': 'pid-animation.tracking_overshoot_frame'},
          ('over > 1.0', 'over_frame > lag_frame'),
          'largest distance ahead of the target {over:.2f} m at frame {over_frame:.0f} '
          '(largest lag at frame {lag_frame:.0f}); holds if > 1 m after the lag'),
    Claim('3.4', '... then overshoots it, given longer than the 500 frames (120 s run).',
          {'over': 'pid-animation-long.tracking_max_overshoot',
           'lag': 'pid-animation-long.tracking_max_lag',
           'lag_frame': 'pid-animation-long.tracking_lag_frame',
           'over_frame': 'pid-animation-long.tracking_overshoot_frame',
           'duration': 'pid-animation-long.duration'},
          ('over > 1.0', 'over_frame > lag_frame'),
          'over {duration:.0f} s: largest lag {lag:.1f} m at frame {lag_frame:.0f}, largest '
          'overshoot {over:.1f} m at frame {over_frame:.0f} (holds if > 1 m after the lag)'),
    Claim('3.7', 'The art-directed storm (rho 900, kd 1000, angular 0.0001) is calmer but '
          'still rotates.',
          {'art_h': 'art-storm.heave_rms', 'none_h': 'cargo-storm-none.heave_rms',
           'art_v': 'art-storm.max_speed', 'none_v': 'cargo-storm-none.max_speed',
           'art_r': rocking('art-storm'), 'none_r': rocking('cargo-storm-none')},
          ('art_h < none_h', 'art_v < none_v', 'art_r > 0.1 * none_r', 'art_r < none_r'),
          'heave rms {art_h:.3f} vs {none_h:.3f} m, max speed {art_v:.2f} vs {none_v:.2f} m/s, '
          'roll + pitch rms {art_r:.3f} vs {none_r:.3f} deg (holds if calmer in all three but '
          'still rotating: > 10 %)'),
    Claim('3.6', 'A nose-heavy painting makes the ship trim by the head.',
          {'nose': 'cargo-mild-nose-heavy.pitch_mean',
           'default': 'cargo-mild-default-painting.pitch_mean'},
          ('nose > default + 0.5',),
          'mean pitch {nose:.2f} deg nose-heavy vs {default:.2f} deg default (pitch > 0 = bow '
          'down; holds if > 0.5 deg more)'),
    Claim('3.5', 'A ship started at equilibrium (either method) bobs far less.',
          {'offset': 'equilibrium-offset.heave_amplitude',
           'half_period': 'equilibrium-half-period.heave_amplitude',
           'damping': 'equilibrium-damping.heave_amplitude'},
          ('half_period < 0.2 * offset', 'damping < 0.2 * offset'),
          'heave amplitude: offset start {offset:.3f} m, half-period start {half_period:.4f} m, '
          'damping start {damping:.4f} m (holds if both < 20 % of the offset)'),
    Claim('3.5', 'Both equilibrium methods find the calm-water rest height.',
          {'half_period': 'equilibrium-half-period.found_error',
           'damping': 'equilibrium-damping.found_error',
           'half_period_size': Derived(abs, ('half_period',)),
           'damping_size': Derived(abs, ('damping',)),
           'half_period_cm': Derived(centimetres, ('half_period',)),
           'damping_cm': Derived(centimetres, ('damping',))},
          ('half_period_size < 0.05', 'damping_size < 0.05'),
          'start height minus the direct calm-water solve: half-period: {half_period_cm:+.2f} '
          'cm, damping: {damping_cm:+.2f} cm (holds if within 5 cm)'),
    Claim('3.5', 'Started at rest on mild waves the ship still rolls, pitches and slides '
          '(fig 3.12), unlike at rest on flat water.',
          {'rock_w': rocking('cargo-mild-default-painting'),
           'rock_f': rocking('equilibrium-damping'),
           'drift_w': 'cargo-mild-default-painting.drift',
           'drift_f': 'equilibrium-damping.drift'},
          ('rock_w > 3 * rock_f', 'drift_w > 3 * drift_f'),
          'started at rest: roll + pitch rms {rock_w:.3f} deg on mild waves vs {rock_f:.4f} deg '
          'on flat water, drift {drift_w:.3f} vs {drift_f:.4f} m (holds if both > 3x)'),
)


def measure(claim: Claim, runs: Runs) -> dict[str, Any]:
    """The claim's metric values (KeyError: a run or a column is missing)."""
    if callable(claim.metrics):
        return claim.metrics(runs)
    values: dict[str, Any] = {}
    for name, source in claim.metrics.items():
        if isinstance(source, Derived):
            values[name] = source.function(*(values[of] for of in source.of))
        else:
            values[name] = _source(runs, source)
    return values


def _operand(token: str, values: Mapping[str, Any]) -> Any:
    if token in values:
        return values[token]
    if token[:1] == token[-1:] == "'":
        return token[1:-1]
    return float(token)


def condition_holds(condition: str, values: Mapping[str, Any]) -> bool:
    """``'NAME OP TERM'`` or ``'NAME OP TERM * TERM'`` / ``'NAME OP TERM + TERM'`` over
    ``values``; a TERM is a metric name, a number or a quoted string."""
    left, op, *right = condition.split()
    value = _operand(right[0], values)
    if len(right) == 3:
        other = _operand(right[2], values)
        value = {'*': operator.mul, '+': operator.add}[right[1]](value, other)
    return bool(OPERATORS[op](values[left], value))


def evaluate_claims(rows: list[dict[str, Any]]) -> list[tuple[Claim, Optional[bool], str]]:
    """Each claim with its verdict (True holds, False does not, None: runs missing/failed)."""
    runs = {r['name']: r for r in rows if not r.get('error')}
    results = []
    for claim in CLAIMS:
        try:
            values = measure(claim, runs)
        except (KeyError, ValueError) as missing:
            results.append((claim, None, f'not measured (missing {missing})'))
            continue
        verdict = all([condition_holds(c, values) for c in claim.holds])
        results.append((claim, verdict, claim.measured.format(**values)))
    return results
