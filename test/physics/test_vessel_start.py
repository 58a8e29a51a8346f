"""A ship on its actuators that has had no input yet holds its start pose.

docs/vessel.md ("Autopilot and allocation", 5): in ``control.mode`` auto (the default) a
builtin hull that has had no target, velocity target, direct command or ``stop()`` keeps its
start position and heading against the wind (``ocean.wind_speed`` 10 m/s by default, towards
+x); the first input ends that until the next reset, so a ship never heads back to where it
started.  Truth: the start pose itself, and the same ship with its actuators idle, which the
wind carries off.
"""
import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.geometry.rotation import yaw_from_quaternion

CALM = {'ocean.spectrum': 'flat', 'solver.substeps': 10}     # the default 10 m/s wind blows
MINUTE = 1200                                                # frames at 20 fps


def _offset(sim, start):
    return float(np.hypot(*(sim.state.position[:2] - start[:2])))


# Measured over 2 minutes (10 s apart): the 500 kg torus strays 7.7 m (its four 60 N azimuths
# against the wind), back within 0.1 m; idle 275 m.  The cargo ship within 0.35 m;
# idle 11.9 m.
@pytest.mark.parametrize('mesh, stray, final, idle_drift',
                         [('builtin:torus', 10.0, 0.5, 100.0), ('builtin:cargo', 1.0, 1.0, 5.0)])
def test_the_default_ship_holds_its_start_pose_and_idle_it_drifts(mesh, stray, final,
                                                                  idle_drift):
    config = Config({**CALM, 'ship.mesh': mesh, 'ship.start_at_equilibrium': True})
    held, idle = Simulation(config), Simulation(config)
    assert held.config['control.mode'] == 'auto' and held.vessel is not None
    assert held.config['ocean.wind_speed'] == 10.0
    start = held.state.position.copy()
    heading = yaw_from_quaternion(held.state.orientation)
    idle.vessel.stop()                                       # actuators idle from the start
    offsets = []
    for _ in range(12):
        held.step(MINUTE // 6)
        offsets.append(_offset(held, start))
    idle.step(2 * MINUTE)
    # the figures of docs/vessel.md (`pytest -s` shows them)
    print(f'{mesh}: strays up to {max(offsets):.2f} m, {offsets[-1]:.2f} m after 2 min; idle '
          f'{_offset(idle, start):.1f} m')
    assert max(offsets) < stray and offsets[-1] < final, offsets
    assert abs(yaw_from_quaternion(held.state.orientation) - heading) < 0.05
    assert _offset(idle, start) > idle_drift                 # the wind it held against
    held.reset()                                             # a reset holds the start again
    held.step(MINUTE // 6)
    assert _offset(held, start) == pytest.approx(offsets[0], abs=1e-9)


def test_the_first_input_ends_the_hold_and_the_ship_never_heads_back():
    sim = Simulation(Config({**CALM, 'ship.start_at_equilibrium': True}))
    start = sim.state.position.copy()
    sim.vessel.set_body_velocity_target(0.5, 0.0, 0.0)      # 0.5 m/s ahead (+x), 20 s
    sim.step(400)
    sim.vessel.clear_velocity_target()
    away = [_offset(sim, start)]
    for _ in range(8):
        sim.step(100)
        away.append(_offset(sim, start))
    assert away[0] > 5.0
    assert all(b >= a for a, b in zip(away, away[1:]))      # idle: wind and momentum carry on
