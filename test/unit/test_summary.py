"""summary.json statistics against synthetic signals with known answers."""
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.errors import ShipSimError
from ship_sim.geometry import rotation
from ship_sim.io import summary as analysis
from ship_sim.io import trajectory

FPS = 20.0


def _axis_quaternions(axis, angles):
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    half = np.asarray(angles, float)[:, None] / 2
    return np.hstack([np.sin(half) * axis, np.cos(half)])


def _trajectory(n=500, position=None, orientation=None, velocity=None, omega=None):
    t = np.arange(n) / FPS
    data = np.zeros((n, 20))
    data[:, 0] = t
    data[:, 7] = 1.0
    if position is not None:
        data[:, 1:4] = position(t)
    if orientation is not None:
        data[:, 4:8] = orientation(t)
    if velocity is not None:
        data[:, 8:11] = velocity(t)
    if omega is not None:
        data[:, 11:14] = omega(t)
    return trajectory.Trajectory.from_array(data)


def test_heave_of_a_sine_has_its_amplitude_rms_and_period():
    period, amp = 1.7, 0.3   # 25 s record: a non-integer number of cycles
    traj = _trajectory(position=lambda t: np.stack(
        [0 * t, 0 * t, 0.5 + amp * np.sin(2 * np.pi * t / period)], 1))
    heave = analysis.summarize(traj)['heave']
    assert heave['mean'] == pytest.approx(0.5, abs=0.01)
    assert heave['amplitude'] == pytest.approx(amp, rel=0.01)
    assert heave['rms'] == pytest.approx(amp / math.sqrt(2), rel=0.01)
    assert heave['period'] == pytest.approx(period, rel=0.01)


def test_dominant_period_picks_the_stronger_of_two_tones_and_ignores_drift():
    t = np.arange(600) / FPS
    x = 0.2 * np.sin(2 * np.pi * t / 0.9) + 1.0 * np.sin(2 * np.pi * t / 4.3 + 0.4) + 0.05 * t
    assert analysis.dominant_period(x, 1 / FPS) == pytest.approx(4.3, rel=0.02)
    assert analysis.dominant_period(np.full(100, 3.0), 1 / FPS) is None


def test_roll_and_pitch_oscillations_in_degrees():
    roll = np.radians(10.0)
    traj = _trajectory(orientation=lambda t: _axis_quaternions(
        [1, 0, 0], roll * np.sin(2 * np.pi * t / 3.1)))
    summary = analysis.summarize(traj)
    assert summary['roll']['amplitude'] == pytest.approx(10.0, rel=0.01)
    assert summary['roll']['period'] == pytest.approx(3.1, rel=0.01)
    assert summary['pitch']['amplitude'] < 1e-9
    assert summary['pitch']['period'] is None
    assert summary['max_tilt'] == pytest.approx(10.0, rel=0.01)

    traj = _trajectory(orientation=lambda t: _axis_quaternions(
        [0, 1, 0], np.radians(4.0) * np.cos(2 * np.pi * t / 2.2)))
    summary = analysis.summarize(traj)
    assert summary['pitch']['amplitude'] == pytest.approx(4.0, rel=0.01)
    assert summary['pitch']['period'] == pytest.approx(2.2, rel=0.01)
    assert summary['roll']['amplitude'] < 1e-9


def test_euler_angles_follow_fixed_axis_xyz():
    # R = Rz(yaw) Ry(pitch) Rx(roll): compose the three axis quaternions by hand.
    roll, pitch, yaw = 0.3, -0.2, 1.1
    rx = np.array([np.sin(roll / 2), 0, 0, np.cos(roll / 2)])
    ry = np.array([0, np.sin(pitch / 2), 0, np.cos(pitch / 2)])
    rz = np.array([0, 0, np.sin(yaw / 2), np.cos(yaw / 2)])
    m = (rotation.quaternion_matrices(rz)[0] @ rotation.quaternion_matrices(ry)[0]
         @ rotation.quaternion_matrices(rx)[0])
    # back to a quaternion (w large here)
    w = math.sqrt(1 + np.trace(m)) / 2
    q = np.array([(m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w),
                  (m[1, 0] - m[0, 1]) / (4 * w), w])
    assert rotation.euler_angles(q)[0] == pytest.approx([roll, pitch, yaw])


def test_capsizes_count_each_rise_through_ninety_degrees():
    traj = _trajectory(orientation=lambda t: _axis_quaternions(
        [1, 0, 0], np.radians(500.0) * t / t[-1]))
    summary = analysis.summarize(traj)
    # tilt: 0 -> 180 (at 180) -> 0 (at 360) -> 140: rises through 90 at 90 and at 450 deg
    assert summary['capsizes'] == 2
    assert summary['max_tilt'] == pytest.approx(180.0, abs=0.5)
    assert summary['final_tilt'] == pytest.approx(140.0, abs=1e-6)
    upright = analysis.summarize(_trajectory())
    assert upright['capsizes'] == 0 and upright['max_tilt'] == 0.0


def test_drift_is_horizontal_distance():
    traj = _trajectory(position=lambda t: np.stack(
        [3.0 * np.sin(np.pi * t / t[-1]), 0.1 * t, 2.0 + 0 * t], 1))
    summary = analysis.summarize(traj)
    end = 0.1 * 499 / FPS
    assert summary['drift'] == pytest.approx(end, abs=1e-9)
    fine = np.linspace(0, 499 / FPS, 200001)
    truth = np.hypot(3.0 * np.sin(np.pi * fine / fine[-1]), 0.1 * fine).max()
    assert summary['max_drift'] == pytest.approx(truth, rel=1e-4)


def _box_hull(mass=2.0):
    corners = np.array([[x, y, z] for x in (-2, 2) for y in (-1, 1) for z in (-0.5, 0.5)],
                       float) + [0.0, 0.0, 0.25]
    inertia = np.diag([1.0, 2.0, 3.0])
    return SimpleNamespace(vertices=corners, center_of_mass=np.array([0.0, 0.0, 0.25]),
                           total_mass=mass, inertia=inertia)


def test_draft_is_the_keel_depth_below_sea_level():
    config = Config({'ocean.sea_level': 0.1})
    traj = _trajectory(position=lambda t: np.stack([0 * t, 0 * t, 0.2 + 0 * t], 1))
    summary = analysis.summarize(traj, _box_hull(), config)
    assert summary['mean_draft'] == pytest.approx(0.1 - (0.2 - 0.5))
    # heeled by 90 degrees about x: the keel is now 1 m (half the beam) below the COM
    traj = _trajectory(position=lambda t: np.stack([0 * t, 0 * t, 0.2 + 0 * t], 1),
                       orientation=lambda t: _axis_quaternions([1, 0, 0], 0 * t + np.pi / 2))
    assert analysis.summarize(traj, _box_hull(), config)['mean_draft'] == pytest.approx(0.9)


def test_energy_of_free_fall_and_spin_is_conserved():
    g, mass = 9.8, 2.0
    config = Config({'gravity': g})
    omega = 0.7
    traj = _trajectory(
        position=lambda t: np.stack([0 * t, 0 * t, 5.0 + 1.5 * t - 0.5 * g * t ** 2], 1),
        velocity=lambda t: np.stack([0 * t, 0 * t, 1.5 - g * t], 1),
        orientation=lambda t: _axis_quaternions([0, 0, 1], omega * t),
        omega=lambda t: np.stack([0 * t, 0 * t, omega + 0 * t], 1))
    summary = analysis.summarize(traj, _box_hull(mass), config)
    start = 0.5 * mass * 1.5 ** 2 + 0.5 * 3.0 * omega ** 2
    assert summary['energy_start'] == pytest.approx(start)
    assert summary['energy_end'] == pytest.approx(start, rel=1e-9)


def test_rotational_energy_uses_the_rotated_inertia():
    # a body turned 90 degrees about z spinning about world x uses I_yy (2.0), not I_xx
    traj = _trajectory(orientation=lambda t: _axis_quaternions([0, 0, 1], 0 * t + np.pi / 2),
                       omega=lambda t: np.stack([1.0 + 0 * t, 0 * t, 0 * t], 1))
    summary = analysis.summarize(traj, _box_hull(), Config())
    assert summary['energy_start'] == pytest.approx(0.5 * 2.0 * 1.0)


def test_pid_tracking_reports_lag_and_overshoot():
    config = Config({'pid.enabled': True, 'pid.kp': 100.0, 'pid.trajectory_times': [0.0, 25.0],
                     'pid.trajectory_positions': [-200.0, 0.0, 3.0, 200.0, 0.0, 3.0]})

    # the ship starts at -200, trails 30 m behind the target, then overtakes it by 12 m
    def ship(t):
        target = -200 + 16 * t
        x = target - 30 * np.sin(np.pi * t / 12.5) * (t < 12.5) + 12 * np.sin(
            np.pi * (t - 12.5) / 12.5) * (t >= 12.5)
        return np.stack([x, 0 * t, 3.0 + 0 * t], 1)
    traj = _trajectory(n=501, position=ship)
    track = analysis.summarize(traj, None, config)['tracking']
    assert track['max_lag'] == pytest.approx(30.0, rel=1e-3)
    assert track['max_overshoot'] == pytest.approx(12.0, rel=1e-3)
    assert track['lag_frame'] < track['overshoot_frame']
    assert analysis.target_path(Config(), traj.time) is None


def test_trajectory_csv_round_trip_and_summary_json(tmp_path):
    traj = _trajectory(n=50, position=lambda t: np.stack([t, 0 * t, np.sin(t)], 1))
    rows = np.column_stack([traj.time, traj.position, traj.orientation, traj.velocity,
                            traj.angular_velocity, traj.force, traj.torque])
    path = tmp_path / 'trajectory.csv'
    np.savetxt(path, rows, delimiter=',', header=','.join(trajectory.COLUMNS), comments='')
    loaded = trajectory.load_trajectory(str(path))
    assert np.allclose(loaded.position, traj.position)
    summary = analysis.summarize(loaded)
    analysis.write_summary(summary, str(tmp_path / 'summary.json'))
    assert json.loads((tmp_path / 'summary.json').read_text())['frames'] == 50


def test_bad_trajectory_file_is_a_user_error(tmp_path):
    path = tmp_path / 'bad.csv'
    path.write_text('a,b\n1,2\n')
    with pytest.raises(ShipSimError, match='expects columns'):
        trajectory.load_trajectory(str(path))


def test_quarters_show_a_decaying_heave_and_a_growing_roll():
    traj = _trajectory(
        position=lambda t: np.stack([0 * t, 0 * t, np.exp(-t / 5) * np.cos(2 * np.pi * t)], 1),
        orientation=lambda t: _axis_quaternions([1, 0, 0], np.radians(t) * np.sin(3 * t)))
    quarters = analysis.summarize(traj)['quarters']
    first, last = quarters['heave_amplitude']
    # the envelope exp(-t/5) over 25 s: the last quarter starts near t = 18.75 s
    assert first == pytest.approx(0.5 * (1 + np.exp(-0.5 / 5)), rel=0.05)
    assert last < 0.05 * first
    assert quarters['roll_rms'][1] > 5 * quarters['roll_rms'][0]
    assert quarters['max_tilt'][1] > quarters['max_tilt'][0]


def test_roughness_of_a_sampled_sine_and_of_jitter():
    t = np.arange(2000) / FPS
    omega = 2 * np.pi / 3.0
    smooth = 5.0 + np.sin(omega * t)
    # the second difference of a sampled sine is exactly -4 sin^2(w dt / 2) times the sine
    assert analysis.roughness(smooth) == pytest.approx(4 * np.sin(omega / FPS / 2) ** 2,
                                                       rel=2e-3)
    jitter = smooth + 0.2 * (-1.0) ** np.arange(len(t))
    assert analysis.roughness(jitter) > 50 * analysis.roughness(smooth)
    assert analysis.roughness(np.full(10, 2.0)) is None
