"""PID (2.24), heading controller, keyframe targets, anti-windup and damping.

Truth: closed-form responses (a velocity target reached as 1 - exp(-kd t); the thesis'
angular damping removes the fraction c of omega per solver step, exactly (1 - c)^n),
numpy's interp for keyframes, and settled positions/headings equal to their targets.
"""
import math

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics import control
from ship_sim.dynamics.simulation import Simulation
from ship_sim.geometry.rotation import yaw_from_quaternion
from ship_sim.hull.loading import load_hull

# Every test here is of the thesis' PID force at the centre of mass (control.mode force).
pytestmark = pytest.mark.thesis_model

CALM = {'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
        'solver.frame_rate': 10.0, 'solver.substeps': 4}
AIR = {**CALM, 'ocean.sea_level': -1.0e4}        # far above the water: no hydrostatics


@pytest.fixture(scope='module')
def box():
    return load_hull(Config(CALM))


def _sim(hull, **values) -> Simulation:
    return Simulation(Config({**CALM, **values}), hull=hull)


def test_keyframe_target_is_linear_interpolation():
    times = [1.0, 3.0, 4.0, 9.0]
    positions = np.array([[0.0, 0.0, 0.0], [4.0, -2.0, 1.0], [4.0, 3.0, 1.0], [-1.0, 0.0, 2.0]])
    for t in np.linspace(-1.0, 11.0, 97):
        position, velocity = control.trajectory_target(times, positions.ravel(), t)
        expected = [np.interp(t, times, positions[:, i]) for i in range(3)]
        np.testing.assert_allclose(position, expected, atol=1e-14)
        eps = 1e-7
        if all(abs(t - k) > eps for k in times):
            ahead = [np.interp(t + eps, times, positions[:, i]) for i in range(3)]
            np.testing.assert_allclose(velocity, (np.array(ahead) - expected) / eps, atol=1e-6)


def test_pid_helpers():
    force = control.pid_force([1.0, 2.0, 3.0], [0.5, 0.0, 0.0], [2.0, 2.0, 2.0],
                              [1.0, 1.0, -1.0], [2.0, 5.0, 0.0], [0.0, -1.0, 0.5])
    np.testing.assert_allclose(force, [2.0, 0.0, -2.0])
    np.testing.assert_allclose(control.clamp_integral([3.0, -4.0, 0.5], 1.0), [1.0, -1.0, 0.5])
    # heading error is wrapped: target -170 deg, yaw +170 deg -> +20 deg error
    torque = control.heading_torque(1.0, 0.0, 0.0, math.radians(-170), math.radians(170),
                                    0.0, 0.0)
    assert torque == pytest.approx(math.radians(20.0))
    assert yaw_from_quaternion([0.0, 0.0, math.sin(0.4), math.cos(0.4)]) == pytest.approx(0.8)
    assert control.angular_damping_factor(0.1, 3) == pytest.approx(0.729)


def test_mass_normalized_gains_scale_with_mass():
    config = Config({'pid.enabled': True, 'pid.kp': 2.0, 'pid.mass_normalized': True,
                     'pid.heading.enabled': True, 'pid.heading.kp': 3.0})
    settings = control.control_settings(config, mass=500.0, yaw_inertia=40.0)
    np.testing.assert_allclose(settings.kp, [1000.0] * 3)
    assert settings.heading_kp == pytest.approx(120.0)
    off = control.control_settings(config.replace({'pid.enabled': False}), 500.0, 40.0)
    np.testing.assert_allclose(off.kp, 0.0)


def test_velocity_target_alone_is_exact_exponential(box):
    """kd only, target velocity 2 m/s along x: v = 2 (1 - exp(-kd t)) (no x force in water)."""
    kd = 0.7
    sim = _sim(box, **{'pid.enabled': True, 'pid.mass_normalized': True,
                       'pid.kd': [kd, 0.0, 0.0], 'pid.target_velocity': [2.0, 0.0, 0.0]})
    for _ in range(5):
        state = sim.step(6)
        assert state.velocity[0] == pytest.approx(2.0 * (1.0 - math.exp(-kd * state.time)),
                                                  rel=1e-9)


def test_pid_reaches_target(box):
    target = [5.0, -3.0, 0.0]
    sim = _sim(box, **{'pid.enabled': True, 'pid.mass_normalized': True,
                       'pid.kp': [3.0, 3.0, 0.0], 'pid.ki': [1.0, 1.0, 0.0],  # (s + 1)^3
                       'pid.kd': [3.0, 3.0, 0.0], 'pid.target_position': target})
    state = sim.step(250)                                    # 25 s
    assert np.hypot(*(state.position[:2] - target[:2])) < 0.02
    assert np.linalg.norm(state.velocity[:2]) < 0.01
    assert abs(state.position[2]) < 1e-6                    # z free: stays at its rest height


def test_set_target_overrides_until_reset(box):
    sim = _sim(box, **{'pid.enabled': True, 'pid.mass_normalized': True,
                       'pid.kp': [1.0, 1.0, 0.0], 'pid.kd': [2.0, 2.0, 0.0]})
    sim.set_target(position=[0.0, 4.0, 0.0])
    state = sim.step(200)
    assert state.position[1] == pytest.approx(4.0, abs=0.02)
    sim.reset()
    state = sim.step(200)
    assert abs(state.position[1]) < 1e-9                    # config target (0, 0, 0) again
    with pytest.raises(Exception, match='target position'):
        sim.set_target(position=[0.0, float('nan'), 0.0])


def test_keyframe_trajectory_is_followed(box):
    times = [0.0, 10.0, 20.0]
    sim = _sim(box, **{'pid.enabled': True, 'pid.mass_normalized': True,
                       'pid.kp': [1.0, 1.0, 0.0], 'pid.kd': [2.0, 2.0, 0.0],
                       'pid.trajectory_times': times,
                       'pid.trajectory_positions': [0, 0, 0, 10, 0, 0, 10, 5, 0]})
    lags = []
    for _ in range(30):
        state = sim.step(10)
        target, _ = control.trajectory_target(times, [0, 0, 0, 10, 0, 0, 10, 5, 0], state.time)
        lags.append(np.linalg.norm(state.position[:2] - target[:2]))
    # critically damped with the slope as velocity target: small lag, converges after 20 s
    assert max(lags) < 0.6
    assert lags[-1] < 0.05


def test_integral_anti_windup(box):
    limit = 2.0
    sim = _sim(box, **{'pid.enabled': True, 'pid.ki': [50.0, 0.0, 0.0],
                       'pid.target_position': [100.0, 0.0, 0.0], 'pid.integral_limit': limit})
    seen = []
    for _ in range(20):
        seen.append(sim.step(5).pid_integral[0])
    assert max(seen) <= limit + 1e-12
    assert seen[-1] == pytest.approx(limit)


# (kp, ki, kd) per unit yaw inertia: (s + 1)^2 without, (s + 1)^3 with the integral term
@pytest.mark.parametrize('rotation, gains', [('momentum', (1.0, 0.0, 2.0)),
                                             ('thesis', (1.0, 0.0, 2.0)),
                                             ('momentum', (3.0, 1.0, 3.0)),
                                             ('thesis', (3.0, 1.0, 3.0))])
def test_heading_pid_turns_the_ship(box, rotation, gains):
    kp, ki, kd = gains
    sim = _sim(box, **{'solver.rotation': rotation, 'pid.heading.enabled': True,
                       'pid.mass_normalized': True, 'pid.heading.kp': kp,
                       'pid.heading.ki': ki, 'pid.heading.kd': kd,
                       'pid.heading.target': 1.0})
    state = sim.step(150)                                    # 15 s
    assert yaw_from_quaternion(state.orientation) == pytest.approx(1.0, abs=2e-3)
    roll, pitch = state.rotation_matrix()[2, 1], state.rotation_matrix()[2, 0]
    assert abs(roll) < 1e-6 and abs(pitch) < 1e-6


@pytest.mark.parametrize('rotation', ['momentum', 'thesis'])
def test_angular_damping_is_the_thesis_fraction_per_step(box, rotation):
    """Free spin about a principal axis: |omega| after n solver steps = (1 - c)^n |omega0|."""
    c = 0.003
    axis = np.linalg.eigh(box.inertia)[1][:, 2]
    sim = Simulation(Config({**AIR, 'solver.rotation': rotation, 'damping.angular': c,
                             'ship.initial_angular_velocity': list(2.0 * axis)}), hull=box)
    state = sim.step(25)                                     # 25 frames x 4 steps
    assert np.linalg.norm(state.angular_velocity) == pytest.approx(2.0 * (1 - c) ** 100,
                                                                   rel=1e-12)


def test_damping_removes_energy(box):
    """Heave with linear damping and roll with angular damping decay; undamped they do not."""
    def heave_energy(sim):
        state = sim.state
        k = sim.config['density'] * sim.config['gravity'] * 40.0
        return 0.5 * box.total_mass * state.velocity[2] ** 2 + 0.5 * k * state.position[2] ** 2

    free = _sim(box, **{'ship.initial_position': [0.0, 0.0, 0.2]})
    damped = _sim(box, **{'ship.initial_position': [0.0, 0.0, 0.2], 'damping.linear': 0.3})
    e0 = heave_energy(free)
    energies = []
    for _ in range(20):
        free.step(5)
        damped.step(5)
        energies.append(heave_energy(damped))
        assert heave_energy(free) == pytest.approx(e0, rel=1e-3)
    assert all(b < a for a, b in zip(energies, energies[1:]))
    assert energies[-1] < 0.1 * e0

    def roll_amplitude(sim, frames):
        return max(abs(sim.step(1).rotation_matrix()[2, 1]) for _ in range(frames))

    rolled = {'ship.initial_orientation': [0.15, 0.0, 0.0], 'hydrostatics.method': 'clipped'}
    free = _sim(box, **rolled)
    damped = _sim(box, **rolled, **{'damping.angular': 0.01})
    late_free = (roll_amplitude(free, 100), roll_amplitude(free, 40))
    late_damped = (roll_amplitude(damped, 100), roll_amplitude(damped, 40))
    assert late_free[1] == pytest.approx(math.sin(0.15), rel=0.05)
    assert late_damped[1] < 0.5 * late_free[1]
