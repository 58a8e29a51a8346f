"""Instability guard: limits scaled by hull size and gravity, the Simulation stops at the last good
frame, and ``ship-sim run`` keeps what it wrote (the node's side, never publishing a blown-up
state: ``test/ros/test_node_guard.py``).

The blow-up is provoked the way users provoke it: a hull far too light for its volume (1 kg for
the 4.5 m^3 torus: buoyancy 4500 x its weight) integrated with too few leapfrog sub-steps
(2 per frame: the heave stiffness sqrt(rho g A_wp / m) ~ 220 rad/s times h = 25 ms is far
beyond leapfrog's stability limit 2), so the energy pumps up until the torus is thrown
kilometres high.  A second blow-up is a NaN injected through ``restore`` of a poisoned snapshot.
"""
from dataclasses import replace
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics import guard
from ship_sim.dynamics import kernel
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import InstabilityError

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHEAP = {'ocean.grid_size': 64, 'solver.substeps': 20}
# A 1 kg torus, 2 leapfrog steps per frame: the hydrostatics blow up after a few frames (the
# thesis' free-floating hull, control.mode force: its 240 N of thrusters and the wind would
# sooner; hydrodynamics.model thesis: a 1 kg torus has no seakeeping database anyway).
BLOW_UP = {'ocean.grid_size': 64, 'ship.mass': 1.0, 'solver.substeps': 2,
           'solver.method': 'leapfrog', 'control.mode': 'force', 'hydrodynamics.model': 'thesis'}
G = 9.8


def _state(**fields):
    zero = np.zeros(3)
    values = dict(time=1.0, frame=20, position=zero, orientation=np.array([0.0, 0.0, 0.0, 1.0]),
                  velocity=zero, angular_velocity=zero, force=zero, torque=zero,
                  angular_momentum=zero)
    values.update(fields)
    return type('S', (), values)()


# ------------------------------------------------------------------------------ pure function
def test_limits_scale_with_froude_speed_and_frequency():
    """A state at 0.9 x and 1.1 x sqrt(g L) / sqrt(g / L) multiples, for L = 1 m .. 160 m."""
    for size in (1.0, 4.36, 160.0):
        for gravity in (1.62, G, 24.8):            # Moon, Earth, Jupiter
            bounds = guard.limits(size, gravity)
            speed = guard.SPEED_FACTOR * math.sqrt(gravity * size)
            spin = guard.SPIN_FACTOR * math.sqrt(gravity / size)
            assert guard.check(_state(velocity=np.array([0.9 * speed, 0, 0])), bounds) is None
            cause = guard.check(_state(velocity=np.array([0, 1.1 * speed, 0])), bounds)
            assert cause.startswith('the speed reached') and 'frame 20' in cause
            assert guard.check(_state(angular_velocity=np.array([0, 0, 0.9 * spin])),
                               bounds) is None
            assert 'spin' in guard.check(
                _state(angular_velocity=np.array([0, 0, 1.1 * spin])), bounds)
    # a free fall from the highest allowed point is not a blow-up: sqrt(2 g 1000 L) < limit
    bounds = guard.limits(4.36, G)
    fall = math.sqrt(2.0 * G * bounds.height)
    assert guard.check(_state(velocity=np.array([0, 0, -fall])), bounds) is None


def test_heights_reach_quaternion_and_non_finite_fields_are_named():
    bounds = guard.limits(10.0, G, sea_level=-3.0, start=(0.0, 0.0, -3.0))
    assert guard.check(_state(position=np.array([0, 0, 9990.0 - 3.0])), bounds) is None
    assert 'rose to' in guard.check(_state(position=np.array([0, 0, 10000.0])), bounds)
    assert 'sank to' in guard.check(_state(position=np.array([0, 0, -1.1e5])), bounds)
    far = 1.1 * (bounds.reach + bounds.speed * 1.0)
    assert 'from its start' in guard.check(_state(position=np.array([far, 0, 0])), bounds)
    assert 'norm' in guard.check(_state(orientation=np.array([0, 0, 0, 1.001])), bounds)
    for name in guard._FINITE_FIELDS:
        for bad in (math.nan, math.inf, -math.inf):
            values = np.array([0.0, 0.0, 0.0, 1.0] if name == 'orientation' else [0, 0, 0.0])
            values[1] = bad
            cause = guard.check(_state(**{name: values}), bounds)
            assert cause == (f"the {name.replace('_', ' ')} became non-finite at t = 1.000 s "
                             '(frame 20)')
    # finite values whose sum overflows are not mistaken for non-finite ones
    huge = np.array([1.7e308, 1.7e308, 0.0])
    assert 'non-finite' not in guard.check(_state(force=huge, velocity=huge), bounds)


def test_a_violent_start_the_user_asked_for_is_not_refused():
    config = Config({'ship.initial_velocity': [0.0, 0.0, 2.0e4],
                     'ship.initial_angular_velocity': [0.0, 5.0e3, 0.0],
                     'ship.initial_position': [0.0, 0.0, 2.0e4]})
    hull = type('H', (), {'vertices': np.array([[0, 0, 0], [3, 3, 1.0]])})()
    bounds = guard.limits_for(config, hull)
    assert bounds.size == pytest.approx(math.sqrt(19.0))
    start = _state(time=0.0, frame=0, position=np.array(config['ship.initial_position']),
                   velocity=np.array(config['ship.initial_velocity']),
                   angular_velocity=np.array(config['ship.initial_angular_velocity']))
    assert guard.check(start, bounds) is None
    assert guard.check(start, guard.limits(bounds.size, G)) is not None


def test_healthy_runs_never_trip_the_guard():
    torus = Simulation(Config(dict(CHEAP, **{'ocean.significant_wave_height': 3.0})))
    torus.step(400)                        # 20 s on a rough sea, no InstabilityError
    assert guard.instability(torus.state, torus.hull, G) is None
    cargo = Simulation(Config({'ship.mesh': 'builtin:cargo', 'ship.start_at_equilibrium': True,
                               'ocean.grid_size': 64, 'solver.substeps': 5}))
    cargo.step(20)
    assert guard.check(cargo.state, cargo._limits) is None


# ------------------------------------------------------------------------------ Simulation
def test_simulation_stops_at_the_last_good_frame():
    sim = Simulation(Config(BLOW_UP))
    with pytest.raises(InstabilityError) as caught:
        sim.step(5000)
    cause = str(caught.value)
    assert 'rose to' in cause or 'speed' in cause, cause
    bad_frame = int(cause.split('(frame ')[1].split(')')[0])
    assert sim.state.frame == bad_frame - 1          # back at the last good frame
    again = Simulation(Config(BLOW_UP))
    again.step(bad_frame - 1)                        # the same frames, no error
    assert np.array_equal(again.state.position, sim.state.position)
    assert np.array_equal(again.kernel_inputs()['state'], sim.kernel_inputs()['state'])
    with pytest.raises(InstabilityError):            # stepping on fails the same way
        sim.step(1)
    assert sim.state.frame == bad_frame - 1


def test_a_poisoned_snapshot_is_refused_and_the_state_stays_finite():
    sim = Simulation(Config(CHEAP))
    sim.step(3)
    snapshot = sim.snapshot()
    poisoned = replace(snapshot, state=snapshot.state.copy())
    poisoned.state[kernel.S_VEL + 2] = math.nan
    sim.restore(poisoned)
    with pytest.raises(InstabilityError, match='non-finite'):
        sim.step(1)
    assert sim.state.frame == 3
    assert np.all(np.isfinite(sim.state.position))
    sim.restore(snapshot)                            # a good snapshot works again
    sim.step(2)
    assert sim.state.frame == 5


# ------------------------------------------------------------------------------ ship-sim run
def test_ship_sim_run_stops_with_the_cause_and_keeps_the_rows(tmp_path):
    args = [f'{key}={value}' for key, value in BLOW_UP.items()]
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', '5000', '--quiet',
               '--out', str(tmp_path)]
    for assignment in args:
        command += ['--set', assignment]
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, cwd=ROOT)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and 'Traceback' not in result.stderr, result.stderr
    assert lines[0].startswith('ship-sim run: error: simulation unstable: ')
    last_good = int(lines[0].split('keep frames 0 to ')[1].split(' ')[0])
    rows = np.loadtxt(tmp_path / 'trajectory.csv', delimiter=',', skiprows=1)
    assert len(rows) == last_good + 1                # frames 0 .. last good, all kept
    assert np.all(np.isfinite(rows))
    assert rows[-1, 0] == pytest.approx(last_good / 20.0)
    assert (tmp_path / 'params.yaml').exists()
