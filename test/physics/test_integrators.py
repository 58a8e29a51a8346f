"""Measured convergence orders of the solver methods against exact solutions.

Heave: a box in calm water is an exact harmonic oscillator while its bottom stays wet and its
deck dry (walls add no vertical force), omega0^2 = rho g A_wp / M; with linear damping or a
PID on z (kp, ki, kd, mass-normalised) it is still a linear ODE, solved exactly by a matrix
exponential.  Rotation: the torque-free asymmetric body in 'momentum' mode against scipy's
DOP853 at 1e-13.  Fix the end time, halve h, order = log2 of successive error ratios.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.dynamics import integrators
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import ParameterError
from ship_sim.hull.loading import load_hull

# Convergence orders of the thesis' free-floating hull (control.mode force: no per-frame actuator
# hold; hydrodynamics.model thesis: no radiation states, whose Strang splitting is 2nd order).
pytestmark = pytest.mark.thesis_model

FRAME_RATE = 5.0      # Hz: frames of 0.2 s
FRAMES = 20           # 4 s, about two heave periods
AMPLITUDE = 0.3       # m, initial heave offset (draft 1 m, freeboard 1 m)

HEAVE = Config({'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
                'solver.frame_rate': FRAME_RATE, 'solver.rotation': 'thesis',
                'ship.initial_position': [0.0, 0.0, AMPLITUDE],
                'control.mode': 'force',    # built at import: the thesis_model mark comes later
                'hydrodynamics.model': 'thesis'})

PID_Z = {'pid.enabled': True, 'pid.mass_normalized': True, 'pid.kp': [0.0, 0.0, 2.0],
         'pid.ki': [0.0, 0.0, 1.0], 'pid.kd': [0.0, 0.0, 0.8]}

# substeps per frame for each method (h = 0.2 s / substeps), kept above round-off
SUBSTEPS = {'leapfrog': [4, 8, 16, 32], 'composition4': [1, 2, 4, 8],
            'composition6': [1, 2, 4]}


@pytest.fixture(scope='module')
def box():
    return load_hull(HEAVE)


def test_coefficients():
    assert integrators.A4 == pytest.approx(0.4144907717943757, abs=1e-15)
    assert integrators.B4 == pytest.approx(-0.6579630871775028, abs=1e-15)
    for name, count in (('leapfrog', 1), ('composition4', 5), ('sixth', 5),
                        ('composition6', 25)):
        fractions = integrators.leapfrog_fractions(name)
        assert len(fractions) == count == integrators.force_evaluations_per_step(name)
        assert fractions.sum() == pytest.approx(1.0, abs=1e-14)
        for merge in (True, False):
            drift, kick = integrators.stage_coefficients(name, merge)
            assert drift.sum() == pytest.approx(1.0, abs=1e-14)
            assert kick.sum() == pytest.approx(1.0, abs=1e-14)
            np.testing.assert_allclose(drift, drift[::-1] if merge else drift, atol=0)
    # the p6 = 1/(4 - 4^(1/5)), applied to composition4 (2.14): the 25 leapfrog
    # fractions are the products of the outer and the inner 5-stage coefficients
    a4, a6 = 1.0 / (4.0 - 4.0 ** (1.0 / 3.0)), 1.0 / (4.0 - 4.0 ** 0.2)
    assert a6 == pytest.approx(0.3730658277332728, abs=1e-15)
    inner = np.array([a4, a4, 1.0 - 4.0 * a4, a4, a4])
    outer = np.array([a6, a6, 1.0 - 4.0 * a6, a6, a6])
    np.testing.assert_allclose(integrators.leapfrog_fractions('composition4'), inner,
                               rtol=0, atol=1e-15)
    np.testing.assert_allclose(integrators.leapfrog_fractions('composition6'),
                               np.outer(outer, inner).ravel(), rtol=0, atol=1e-15)
    assert integrators.canonical_method('sixth') == 'composition4'
    assert integrators.order('sixth') == 4
    with pytest.raises(ParameterError, match='solver.method'):
        integrators.canonical_method('rk4')


def _exact_heave(w2: float, extra: dict) -> list[np.ndarray]:
    """(zeta, zeta_dot, int e) at each frame: exp(A t) x0 of the linear heave ODE."""
    c = extra.get('damping.linear', 0.0)
    kp = ki = kd = 0.0
    if extra.get('pid.enabled'):
        kp, ki, kd = extra['pid.kp'][2], extra['pid.ki'][2], extra['pid.kd'][2]
    # zeta'' = -(w2 + kp) zeta - (c + kd) zeta' + ki I,  I' = e = -zeta (target z = 0)
    a = np.array([[0.0, 1.0, 0.0], [-w2 - kp, -c - kd, ki], [-1.0, 0.0, 0.0]])
    x0 = np.array([AMPLITUDE, 0.0, 0.0])
    return [expm(a * k / FRAME_RATE) @ x0 for k in range(1, FRAMES + 1)]


def _heave_error(hull, method: str, substeps: int, extra: dict) -> float:
    config = HEAVE.replace({'solver.method': method, 'solver.substeps': substeps, **extra})
    w2 = config['density'] * config['gravity'] * 40.0 / hull.total_mass   # A_wp = 10 x 4
    exact = _exact_heave(w2, extra)
    sim = Simulation(config, hull=hull)
    error = 0.0
    for k in range(FRAMES):
        state = sim.step(1)
        error = max(error, abs(state.position[2] - exact[k][0])
                    + abs(state.velocity[2] - exact[k][1]) / math.sqrt(w2))
    return error


def _orders(errors: list[float]) -> np.ndarray:
    return np.log2(np.array(errors[:-1]) / np.array(errors[1:]))


@pytest.mark.parametrize('extra', [{}, {'damping.linear': 0.5}, PID_Z],
                         ids=['undamped', 'linear_damping', 'pid'])
@pytest.mark.parametrize('method, order', [('leapfrog', 2), ('composition4', 4),
                                           ('composition6', 6)])
def test_heave_convergence_order(box, method, order, extra):
    errors = [_heave_error(box, method, n, extra) for n in SUBSTEPS[method]]
    measured = _orders(errors)
    assert errors[-1] > 1e-12                     # above round-off
    assert np.all(np.abs(measured - order) < 0.15), (errors, measured)


def test_sixth_is_the_fourth_order_composition(box):
    assert _heave_error(box, 'sixth', 2, {}) == _heave_error(box, 'composition4', 2, {})


def test_free_body_rotation_order_momentum_mode():
    """Torque-free asymmetric box, world L fixed: orientation error against DOP853."""
    config = Config({'ship.mesh': 'builtin:box', 'ship.box_size': [3.0, 2.0, 1.0],
                     'ocean.spectrum': 'flat', 'ocean.grid_size': 4, 'ocean.sea_level': -1e4,
                     'solver.frame_rate': 2.0, 'solver.rotation': 'momentum',
                     'ship.initial_angular_velocity': [0.4, 2.0, 0.3],
                     'ship.initial_orientation': [0.2, -0.1, 0.5]})
    hull = load_hull(config)
    inertia = np.asarray(hull.inertia)
    inv = np.linalg.inv(inertia)
    r0 = Rotation.from_euler('xyz', config['ship.initial_orientation']).as_matrix()
    momentum = r0 @ inertia @ r0.T @ np.array(config['ship.initial_angular_velocity'])

    def rhs(t, y):
        rot = y.reshape(3, 3)
        w = rot @ inv @ rot.T @ momentum
        cross = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
        return (cross @ rot).ravel()

    frames = 5
    ref = solve_ivp(rhs, (0.0, frames / 2.0), r0.ravel(), method='DOP853',
                    rtol=1e-13, atol=1e-13, dense_output=True)
    for method, order, counts in (('leapfrog', 2, [16, 32, 64]),
                                  ('composition4', 4, [4, 8, 16]),
                                  ('composition6', 6, [2, 4])):
        errors = []
        for n in counts:
            sim = Simulation(config.replace({'solver.method': method, 'solver.substeps': n}),
                             hull=hull)
            error = 0.0
            for k in range(frames):
                state = sim.step(1)
                error = max(error, np.abs(state.rotation_matrix()
                                          - ref.sol((k + 1) / 2.0).reshape(3, 3)).max())
                np.testing.assert_allclose(state.angular_momentum, momentum,
                                           rtol=0, atol=1e-12 * np.linalg.norm(momentum))
            errors.append(error)
        assert errors[-1] > 1e-11
        measured = _orders(errors)
        assert np.all(np.abs(measured - order) < 0.25), (method, errors, measured)


def test_merging_the_approximate_momentum_drift_would_lose_the_order():
    """Why 'momentum' mode never fuses half drifts: fused, composition4 measures order 2."""
    config = Config({'ship.mesh': 'builtin:box', 'ship.box_size': [3.0, 2.0, 1.0],
                     'ocean.spectrum': 'flat', 'ocean.grid_size': 4, 'ocean.sea_level': -1e4,
                     'solver.frame_rate': 2.0, 'solver.rotation': 'momentum',
                     'solver.method': 'composition4',
                     'ship.initial_angular_velocity': [0.4, 2.0, 0.3]})
    hull = load_hull(config)
    finals = {}
    for n in (4, 8, 16, 64):
        sim = Simulation(config.replace({'solver.substeps': n}), hull=hull)
        sim._drift_coef, sim._kick_coef = integrators.stage_coefficients('composition4', True)
        finals[n] = sim.step(5).rotation_matrix()
    errors = [np.abs(finals[n] - finals[64]).max() for n in (4, 8)]
    assert abs(math.log2(errors[0] / errors[1]) - 2.0) < 0.2


def test_orders_hold_in_a_moving_sea():
    """The wave time advances with every drift (also backwards in the negative sub-step).

    A submerged box inside one ocean cell (the bilinear surface is smooth there; crossing
    cell lines would add kinks) driven by a JONSWAP sea for 0.8 s: leapfrog 2, composition4
    4 against composition6 with small steps.  Freezing the wave time during a step would
    measure 1.
    """
    config = Config({'ship.mesh': 'builtin:box', 'ship.box_size': [4.0, 2.0, 1.0],
                     'ship.mass': 1020.0 * 8.0 * 0.999, 'ocean.spectrum': 'jonswap',
                     'ocean.significant_wave_height': 1.5, 'ocean.peak_period': 8.0,
                     'ocean.grid_size': 16, 'ocean.patch_size': 200.0,
                     'ship.initial_position': [6.25, 6.25, -4.0],
                     'ship.initial_orientation': [0.1, 0.05, 0.3], 'solver.frame_rate': 5.0,
                     'solver.precision': 'float64'})   # float32 sums: a 1e-7 floor
    hull = load_hull(config)

    def final(method: str, substeps: int) -> np.ndarray:
        sim = Simulation(config.replace({'solver.method': method, 'solver.substeps': substeps}),
                         hull=hull)
        state = sim.step(4)
        return np.concatenate([state.position, state.velocity, state.rotation_matrix().ravel()])

    reference = final('composition6', 16)
    for method, order, counts in (('leapfrog', 2, [4, 8, 16]), ('composition4', 4, [1, 2, 4])):
        errors = [np.abs(final(method, n) - reference).max() for n in counts]
        assert errors[-1] > 1e-12
        measured = _orders(errors)
        assert np.all(np.abs(measured - order) < 0.15), (method, errors, measured)
