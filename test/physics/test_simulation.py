"""The Simulation contract and rigid-body invariants.

Truth: Archimedes (a box at its draft stays at rest under M g), the undamped harmonic heave
keeps its amplitude, torque-free motion in 'momentum' mode conserves |L| and the kinetic
energy and flips about the intermediate axis (Dzhanibekov), the thesis' omega-update does not
(it has no gyroscopic term), rigid transforms of the render mesh, the ocean's own grids.
"""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.dynamics.layout import PARAMS
from ship_sim.dynamics.simulation import ShipState, Simulation
from ship_sim.errors import ParameterError
from ship_sim.hull.loading import load_hull

CALM = {'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
        'solver.frame_rate': 10.0, 'solver.substeps': 4}
WAVY = {'ocean.spectrum': 'jonswap', 'ocean.significant_wave_height': 1.0,
        'ocean.peak_period': 3.0, 'ocean.grid_size': 32, 'ocean.patch_size': 40.0,
        'solver.substeps': 4}


@pytest.fixture(scope='module')
def box():
    return load_hull(Config(CALM))


def test_state_contract(box):
    sim = Simulation(Config({**CALM, 'ship.initial_position': [1.0, 2.0, 0.1],
                             'ship.initial_orientation': [0.0, 0.0, 0.5],
                             'ship.initial_velocity': [0.5, 0.0, 0.0]}), hull=box)
    state = sim.state
    assert isinstance(state, ShipState)
    assert state.frame == 0 and state.time == 0.0
    np.testing.assert_allclose(state.position, [1.0, 2.0, 0.1])
    np.testing.assert_allclose(state.velocity, [0.5, 0.0, 0.0])
    expected = Rotation.from_euler('xyz', [0.0, 0.0, 0.5]).as_quat()
    np.testing.assert_allclose(state.orientation, expected, atol=1e-15)
    assert state.force[2] > 0.0                                 # frame 0 has its load too
    state = sim.step(3)
    assert state.frame == 3 and state.time == pytest.approx(0.3)
    assert sim.state is state
    for name in ('position', 'velocity', 'angular_velocity', 'force', 'torque'):
        assert getattr(state, name).shape == (3,)
    assert np.linalg.norm(state.orientation) == pytest.approx(1.0, abs=1e-15)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_archimedes_box_rests_at_its_draft(box):
    """Mass = half the box's volume of water: at z = 0 the force balances M g exactly
    (float64 sums; float32 rounding leaves ~5e-10 m of the band's rows)."""
    sim = Simulation(Config({**CALM, 'solver.precision': 'float64'}), hull=box)
    weight = box.total_mass * sim.config['gravity']
    assert sim.state.force[2] == pytest.approx(weight, rel=1e-12)
    state = sim.step(50)
    assert np.abs(state.position).max() < 1e-12
    assert np.abs(state.angular_velocity).max() < 1e-12


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_undamped_heave_keeps_its_amplitude(box):
    """20 periods of free heave: the oscillator's amplitude sqrt(z^2 + (v/w0)^2) stays 0.3 m."""
    sim = Simulation(Config({**CALM, 'ship.initial_position': [0.0, 0.0, 0.3]}), hull=box)
    omega = math.sqrt(sim.config['gravity'] / 1.0)          # rho g A_wp / M = g / draft
    frames = int(20 * 2.0 * math.pi / omega * 10)
    amplitudes = []
    for _ in range(frames):
        state = sim.step(1)
        amplitudes.append(math.hypot(state.position[2], state.velocity[2] / omega))
    assert max(amplitudes) == pytest.approx(0.3, abs=1e-6)
    assert min(amplitudes) == pytest.approx(0.3, abs=1e-6)


def _free(rotation: str, substeps: int = 20) -> Simulation:
    """A 3 x 2 x 1 box far above the water spinning about its intermediate axis (y)."""
    config = Config({**CALM, 'ship.box_size': [3.0, 2.0, 1.0], 'ocean.sea_level': -1.0e4,
                     'solver.rotation': rotation, 'solver.substeps': substeps,
                     'ship.initial_angular_velocity': [0.01, 3.0, 0.01]})
    return Simulation(config)


def _kinetic(sim: Simulation) -> float:
    state = sim.state
    return 0.5 * float(state.angular_velocity @ state.angular_momentum)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_momentum_mode_invariants_and_dzhanibekov_flip():
    sim = _free('momentum')
    l0 = sim.state.angular_momentum.copy()
    e0 = _kinetic(sim)
    alignment = []
    for _ in range(150):                                       # 15 s
        state = sim.step(1)
        np.testing.assert_allclose(state.angular_momentum, l0, rtol=0,
                                   atol=1e-12 * np.linalg.norm(l0))
        assert _kinetic(sim) == pytest.approx(e0, rel=1e-5)
        alignment.append(state.rotation_matrix()[:, 1] @ np.array([0.0, 1.0, 0.0]))
    assert min(alignment[:5]) > 0.95                            # spinning about +y first
    assert min(alignment) < -0.95                               # then the y axis flips over


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_thesis_mode_has_no_gyroscopic_flip():
    """2.5 without -w x (I w): omega stays constant in free flight, so nothing flips."""
    sim = _free('thesis')
    w0 = sim.state.angular_velocity.copy()
    for _ in range(150):
        state = sim.step(1)
    np.testing.assert_allclose(state.angular_velocity, w0, atol=1e-12)
    assert state.rotation_matrix()[:, 1] @ np.array([0.0, 1.0, 0.0]) > 0.99


def test_read_only_change_is_refused_and_live_change_applies(box):
    sim = Simulation(Config(CALM), hull=box)
    with pytest.raises(ParameterError, match="'ship.mass'"):
        sim.apply_config(sim.config.replace({'ship.mass': 1000.0}))
    sim.apply_config(sim.config.replace({'density': 2040.0, 'solver.method': 'leapfrog'}))
    state = sim.step(1)
    assert state.force[2] == pytest.approx(2.0 * box.total_mass * 9.8, rel=0.05)
    assert state.velocity[2] > 0.0                              # denser water lifts the box


def test_reset_and_snapshot_restore_are_exact():
    sim = Simulation(Config({'ship.mesh': 'builtin:torus', **WAVY}))
    first = [sim.step(1).position.copy() for _ in range(5)]
    snap = sim.snapshot()
    after = [sim.step(1).position.copy() for _ in range(5)]
    sim.restore(snap)
    assert sim.state.frame == 5
    again = [sim.step(1).position.copy() for _ in range(5)]
    np.testing.assert_array_equal(after, again)
    sim.reset()
    assert sim.state.frame == 0
    np.testing.assert_array_equal([sim.step(1).position.copy() for _ in range(5)], first)
    with pytest.raises(ParameterError):
        sim.restore('not a snapshot')


PID = {'pid.enabled': True, 'pid.kp': [200.0, 200.0, 0.0], 'pid.ki': [20.0, 20.0, 0.0],
       'pid.kd': [400.0, 400.0, 0.0], 'pid.target_position': [1.0, -1.0, 0.0],
       'pid.heading.enabled': True, 'pid.heading.kp': 40.0, 'pid.heading.ki': 2.0,
       'pid.heading.kd': 30.0, 'pid.heading.target': 0.4}


def _run(sim, frames):
    return np.array([np.concatenate([s.position, s.orientation, s.velocity,
                                     s.angular_velocity, s.force, s.torque, s.pid_integral])
                     for s in (sim.step(1) for _ in range(frames))])


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
@pytest.mark.parametrize('keyframes', [False, True])
def test_clear_targets_is_reset_and_restore_keeping_the_motion(keyframes):
    """clear_targets() gives exactly what snapshot(); reset(); restore(snapshot) gives."""
    extra = {'pid.trajectory_times': [0.0, 0.5, 2.0],
             'pid.trajectory_positions': [0.0, 0.0, 0.0, 1.0, 0.5, 0.0, 2.0, -1.0, 0.0]
             } if keyframes else {}
    config = Config({'ship.mesh': 'builtin:torus', **WAVY, **PID, **extra})
    cleared, reference = Simulation(config), Simulation(config)
    untouched = Simulation(config)
    for sim in (cleared, reference, untouched):
        sim.step(3)
        sim.set_target(position=[4.0, 3.0, 0.0], velocity=[0.5, 0.0, 0.0], yaw=-1.0)
        sim.step(3)
    cleared.clear_targets()
    snapshot = reference.snapshot()
    reference.reset()
    reference.restore(snapshot)
    assert cleared.state.frame == reference.state.frame == 6
    for name, value in vars(cleared.state).items():
        assert np.array_equal(value, getattr(reference.state, name)), name
    for name, array in cleared.kernel_inputs().items():
        other = reference.kernel_inputs()[name]
        pairs = zip(array, other) if isinstance(array, tuple) else [(array, other)]  # tables
        assert all(np.array_equal(a, b) for a, b in pairs), name
    fresh = Simulation(config).kernel_inputs()        # the configured targets again
    assert np.array_equal(cleared.kernel_inputs()['modes'], fresh['modes'])
    for field in ('target_pos', 'target_vel', 'heading_target'):
        assert np.array_equal(cleared.kernel_inputs()['params'][PARAMS.span(field)],
                              fresh['params'][PARAMS.span(field)])
    got, expected = _run(cleared, 5), _run(reference, 5)
    assert np.array_equal(got.view(np.int64), expected.view(np.int64))
    assert not np.array_equal(got, _run(untouched, 5))   # the overrides did matter


def test_render_vertices_follow_the_rigid_transform():
    sim = Simulation(Config({'ship.mesh': 'builtin:torus', **WAVY,
                             'ship.initial_orientation': [0.3, 0.2, -1.0]}))
    state = sim.step(4)
    world = sim.render_vertices()
    rot = Rotation.from_quat(state.orientation)
    expected = state.position + rot.apply(sim.hull.render_vertices - sim.hull.center_of_mass)
    np.testing.assert_allclose(world, expected, atol=1e-12)


def test_wave_height_grid_is_the_ocean_grid():
    sim = Simulation(Config({'ship.mesh': 'builtin:torus', **WAVY, 'ocean.sea_level': 0.5}))
    sim.step(3)
    grid = sim.wave_height_grid()
    np.testing.assert_allclose(grid, sim.ocean.height_grid(sim.state.time) + 0.5, atol=1e-12)
    np.testing.assert_allclose(sim.wave_height_grid(1.234),
                               sim.ocean.height_grid(1.234) + 0.5, atol=1e-12)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_start_at_equilibrium_rests(box):
    config = Config({**CALM, 'ship.mesh': 'builtin:torus', 'ship.start_at_equilibrium': True,
                     'ship.initial_position': [2.0, -1.0, 5.0]})
    sim = Simulation(config)
    state = sim.state
    np.testing.assert_allclose(state.position[:2], [2.0, -1.0], atol=1e-12)
    weight = sim.hull.total_mass * config['gravity']
    assert state.force[2] == pytest.approx(weight, rel=2e-3)
    state = sim.step(20)
    assert np.abs(state.velocity).max() < 0.05
    report = sim.find_equilibrium()
    np.testing.assert_allclose(sim.state.position, report.position, atol=1e-12)
    np.testing.assert_allclose(sim.state.velocity, 0.0)
