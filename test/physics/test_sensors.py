"""The simulated IMU and GNSS receiver against independent truth.

At rest on calm water an accelerometer reads +g up and a gyro nothing; a torque-free spin
about a principal axis in free fall (far above a flat sea) reads the spin rate on the gyro and,
at a mount point r off the axis, only the centripetal omega^2 |r| toward the axis on the
accelerometer (free fall cancels gravity); a fix converted back with ``pymap3d.geodetic2enu``
is the antenna's ENU position.  The noise has the standard deviation of its density, the same
seed gives the same samples, and bad sensor parameters are refused in one sentence.
"""
import math

import numpy as np
import pymap3d
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import ParameterError
from ship_sim.geometry import rotation
from ship_sim.io.bag import BagWriter
from ship_sim.sensors.noise import white_sigma
from ship_sim.sensors.suite import SensorSuite

FLAT = {'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat',
        'ocean.significant_wave_height': 0.0, 'solver.substeps': 20}
QUIET = {'imu.gyro_noise_density': 0.0, 'imu.gyro_bias_random_walk': 0.0,
         'imu.accel_noise_density': 0.0, 'imu.accel_bias_random_walk': 0.0,
         'gps.horizontal_noise': 0.0, 'gps.vertical_noise': 0.0, 'gps.velocity_noise': 0.0}
SPIN = 0.7   # rad/s about body (and world) z, the box's largest principal moment


def _run(values, frames):
    """(simulation, readings of every frame) with the sensors fed every frame in order."""
    config = Config(dict(FLAT, **values))
    sim = Simulation(config)
    suite = SensorSuite(config, sim.hull.center_of_mass)
    readings = [suite.update(sim.state, config)]
    for _ in range(frames):
        readings.append(suite.update(sim.step(), config))
    return sim, readings


def _imu(readings):
    return [r.imu for r in readings if r.imu is not None]


def _gnss(readings):
    return [r.gnss for r in readings if r.gnss is not None]


def test_at_rest_on_calm_water_the_imu_reads_plus_g_up_and_no_rate():
    values = {'ship.start_at_equilibrium': True, 'imu.enabled': True,
              'imu.gyro_bias_random_walk': 0.0, 'imu.accel_bias_random_walk': 0.0,
              'imu.gyro_noise_density': 1e-3, 'imu.accel_noise_density': 1e-2}
    _, readings = _run(values, 300)
    samples = _imu(readings)
    assert len(samples) == 300          # imu.rate 20 Hz = the frame rate; frame 0 has no step
    force = np.array([s.linear_acceleration for s in samples])
    gyro = np.array([s.angular_velocity for s in samples])
    accel_sigma, gyro_sigma = white_sigma(1e-2, 20.0), white_sigma(1e-3, 20.0)
    n = len(samples)
    expected = np.array([0.0, 0.0, 9.8])
    assert np.all(np.abs(force.mean(axis=0) - expected) < 4.0 * accel_sigma / math.sqrt(n))
    assert np.all(np.abs(gyro.mean(axis=0)) < 4.0 * gyro_sigma / math.sqrt(n))
    # the white noise has the standard deviation of its density, sigma = density sqrt(rate)
    assert np.allclose(force.std(axis=0), accel_sigma, rtol=0.2)
    assert np.allclose(gyro.std(axis=0), gyro_sigma, rtol=0.2)
    assert samples[0].linear_acceleration_covariance[0] == pytest.approx(accel_sigma ** 2)
    assert samples[0].angular_velocity_covariance[8] == pytest.approx(gyro_sigma ** 2)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_at_rest_without_noise_the_specific_force_is_g_exactly():
    _, readings = _run(dict(QUIET, **{'ship.start_at_equilibrium': True,
                                      'imu.enabled': True}), 40)
    for sample in _imu(readings):
        assert np.allclose(sample.linear_acceleration, [0.0, 0.0, 9.8], atol=1e-6)
        assert np.allclose(sample.angular_velocity, 0.0, atol=1e-9)


def _spinning(mount_point, extra=None):
    values = dict(QUIET, **{'ship.initial_position': [0.0, 0.0, 1000.0],
                            'ship.initial_angular_velocity': [0.0, 0.0, SPIN],
                            'imu.enabled': True, 'imu.mount_point': mount_point})
    values.update(extra or {})
    return _run(values, 40)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_a_torque_free_spin_reads_its_rate_and_free_fall_cancels_gravity():
    sim, _ = _spinning([0.0, 0.0, 0.0])
    sim, readings = _spinning(list(sim.hull.center_of_mass))
    samples = _imu(readings)
    assert len(samples) == 40
    for sample in samples:
        # the spin axis wanders by ~1e-6 rad over 2 s (the solver's, not the sensor's)
        assert np.allclose(sample.angular_velocity, [0.0, 0.0, SPIN], atol=1e-5)
        assert np.allclose(sample.linear_acceleration, 0.0, atol=1e-6)   # at the COM


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_the_lever_arm_reads_the_centripetal_acceleration_toward_the_axis():
    sim, _ = _spinning([0.0, 0.0, 0.0])
    arm = np.array([3.0, -1.5, 0.4])                 # body axes, from the centre of mass
    sim, readings = _spinning(list(sim.hull.center_of_mass + arm))
    samples = _imu(readings)
    radial = np.array([arm[0], arm[1], 0.0])          # off the spin axis (body z)
    for sample in samples:
        force = sample.linear_acceleration
        assert np.allclose(force, -SPIN ** 2 * radial, atol=1e-5)
        assert np.linalg.norm(force) == pytest.approx(SPIN ** 2 * np.linalg.norm(radial),
                                                      rel=1e-6)


def test_a_fix_converted_back_is_the_antenna_position():
    datum = (47.3769, 8.5417, 408.0)
    mount = [2.0, 1.0, 0.5]
    values = dict(QUIET, **{'gps.enabled': True, 'gps.datum': list(datum),
                            'gps.mount_point': mount, 'gps.rate': 5.0,
                            'ship.initial_position': [1200.0, -800.0, 5.0],
                            'ship.initial_velocity': [3.0, 1.0, 0.0],
                            'ship.initial_orientation': [0.1, -0.05, 0.8],
                            'ship.initial_angular_velocity': [0.0, 0.0, 0.2]})
    config = Config(dict(FLAT, **values))
    sim = Simulation(config)
    suite = SensorSuite(config, sim.hull.center_of_mass)
    suite.update(sim.state, config)
    count = 0
    for _ in range(20):
        state = sim.step()
        sample = suite.update(state, config).gnss
        if sample is None:
            continue
        count += 1
        rot = rotation.rotation_matrix(state.orientation)
        arm = rot @ (np.asarray(mount) - sim.hull.center_of_mass)
        truth = state.position + arm
        back = np.array(pymap3d.geodetic2enu(sample.latitude, sample.longitude,
                                             sample.altitude, *datum))
        assert np.allclose(back, truth, atol=1e-6)
        assert np.allclose(sample.velocity, state.velocity + np.cross(state.angular_velocity,
                                                                      arm), atol=1e-12)
    assert count == 5                                  # 5 Hz over (0, 1] s


def test_the_fix_is_noisy_within_its_covariance():
    datum = (-33.86, 151.21, 0.0)
    values = {'gps.enabled': True, 'gps.datum': list(datum), 'gps.rate': 20.0,
              'gps.horizontal_noise': 1.5, 'gps.vertical_noise': 3.0,
              'gps.velocity_noise': 0.1, 'ship.start_at_equilibrium': True}
    sim, readings = _run(values, 300)
    samples = _gnss(readings)
    errors = []
    for sample in samples:
        back = pymap3d.geodetic2enu(sample.latitude, sample.longitude, sample.altitude, *datum)
        errors.append(np.array(back) - sim.state.position)   # at rest: the antenna at the COM
    errors = np.array(errors)
    assert np.all(np.abs(errors) < 5.0 * np.array([1.5, 1.5, 3.0]))
    assert np.allclose(errors.std(axis=0), [1.5, 1.5, 3.0], rtol=0.2)
    assert np.all(np.abs(errors.mean(axis=0)) < 4.0 * np.array([1.5, 1.5, 3.0]) /
                  math.sqrt(len(samples)))
    velocities = np.array([s.velocity for s in samples])
    assert np.allclose(velocities.std(axis=0), 0.1, rtol=0.2)
    covariance = np.array(samples[0].position_covariance).reshape(3, 3)
    assert np.allclose(covariance, np.diag([1.5 ** 2, 1.5 ** 2, 3.0 ** 2]))


def test_the_same_seed_gives_the_same_samples_and_another_seed_others():
    values = {'imu.enabled': True, 'gps.enabled': True, 'ship.start_at_equilibrium': True}

    def samples(seed):
        _, readings = _run(dict(values, **{'sensors.seed': seed}), 20)
        return (np.array([s.linear_acceleration for s in _imu(readings)]),
                np.array([s.latitude for s in _gnss(readings)]))
    first, again, other = samples(3), samples(3), samples(4)
    assert all(np.array_equal(a, b) for a, b in zip(first, again))
    assert not any(np.array_equal(a, b) for a, b in zip(first, other))


def test_a_reset_replays_the_same_noise():
    config = Config(dict(FLAT, **{'imu.enabled': True, 'ship.start_at_equilibrium': True}))
    sim = Simulation(config)
    suite = SensorSuite(config, sim.hull.center_of_mass)
    runs = []
    for _ in range(2):
        suite.update(sim.state, config)
        runs.append([suite.update(sim.step(), config).imu.linear_acceleration
                     for _ in range(10)])
        sim.reset()
    assert np.array_equal(runs[0], runs[1])


def test_a_slower_sensor_samples_every_other_frame():
    _, readings = _run({'imu.enabled': True, 'imu.rate': 10.0,
                        'ship.start_at_equilibrium': True}, 20)
    assert [r.imu is not None for r in readings][1:] == [False, True] * 10


@pytest.mark.parametrize('values, name', [
    ({'gps.datum': [91.0, 0.0, 0.0]}, 'gps.datum'),
    ({'gps.datum': [0.0, 180.5, 0.0]}, 'gps.datum'),
    ({'imu.mount_point': [1.0, 2.0]}, 'imu.mount_point'),
    ({'gps.mount_point': [1.0, 2.0, 3.0, 4.0]}, 'gps.mount_point'),
    ({'imu.gyro_noise_density': -1e-3}, 'imu.gyro_noise_density'),
    ({'imu.accel_bias_random_walk': -1.0}, 'imu.accel_bias_random_walk'),
    ({'gps.horizontal_noise': float('nan')}, 'gps.horizontal_noise'),
    ({'imu.mount_point': [0.0, float('nan'), 0.0]}, 'imu.mount_point'),
    ({'gps.datum': [0.0, float('inf'), 0.0]}, 'gps.datum'),
    ({'imu.enabled': True, 'imu.rate': 50.0}, 'imu.rate'),
])
def test_bad_sensor_parameters_are_refused_in_one_sentence(values, name):
    with pytest.raises(ParameterError) as error:
        Config(values)
    message = str(error.value)
    assert f"'{name}'" in message and 'expects' in message
    assert message.endswith('.') and '. ' not in message


def test_the_bag_records_the_sensor_readings(tmp_path):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore, Stores
    config = Config(dict(FLAT, **{'imu.enabled': True, 'gps.enabled': True,
                                  'ship.start_at_equilibrium': True, 'publish_clock': False,
                                  'hull_rate': 0.0, 'wave_height_rate': 0.0}))
    sim = Simulation(config)
    writer = BagWriter()
    writer.open(str(tmp_path), sim)
    writer.write(sim.state)
    for _ in range(20):
        writer.write(sim.step())
    writer.close()
    _, expected = _run({'imu.enabled': True, 'gps.enabled': True,
                        'ship.start_at_equilibrium': True}, 20)
    got = {'/imu': [], '/gps/fix': [], '/gps/vel': [], '/pose': []}
    with AnyReader([tmp_path / 'bag'], default_typestore=get_typestore(Stores.ROS2_JAZZY)) \
            as reader:
        for connection, time_ns, raw in reader.messages():
            if connection.topic in got:
                got[connection.topic].append(reader.deserialize(raw, connection.msgtype))
    pose_stamps = {(m.header.stamp.sec, m.header.stamp.nanosec) for m in got['/pose']}
    assert len(got['/imu']) == 20 and len(got['/gps/fix']) == len(got['/gps/vel']) == 5
    for msg, sample in zip(got['/imu'], _imu(expected)):
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) in pose_stamps
        assert msg.header.frame_id == 'imu_link'
        assert msg.linear_acceleration.z == sample.linear_acceleration[2]
    for msg, sample in zip(got['/gps/fix'], _gnss(expected)):
        assert msg.header.frame_id == 'gps_link'
        assert msg.latitude == sample.latitude
        assert msg.position_covariance_type == 2          # COVARIANCE_TYPE_DIAGONAL_KNOWN
