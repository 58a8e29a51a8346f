"""The REP 105 transforms of ``ship_sim/ros/frames.py`` against independent kinematics: the
mesh origin placed by a rotation matrix built by scipy, the twist of that point against a
central difference of its rigid motion, the wrench axes by hand, and the frame-name checks.
"""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.errors import ParameterError
from ship_sim.ros import frames

CENTER = np.array([-1.4, 0.2, 0.7])          # a centre of mass off the mesh origin (model)


def test_base_link_is_where_the_rigid_motion_puts_the_mesh_origin():
    orientation = Rotation.from_euler('xyz', [0.1, -0.2, 2.0]).as_quat()   # x y z w
    position = np.array([3.0, -4.0, 0.5])
    origin, quaternion = frames.base_link_pose(position, orientation, CENTER)
    # model point x goes to p + R (x - c) (thesis 2.6); the mesh origin is x = 0
    expected = position + Rotation.from_quat(orientation).apply(-CENTER)
    assert np.allclose(origin, expected, atol=1e-14)
    assert np.array_equal(quaternion, orientation)


def test_base_link_twist_is_the_time_derivative_of_its_rigid_motion():
    rotation0 = Rotation.from_euler('xyz', [0.3, 0.1, -1.0])
    velocity = np.array([2.0, -0.5, 0.1])                # of the centre of mass, world
    omega = np.array([0.2, -0.4, 0.9])                   # world axes, rad/s

    def origin(t):              # p(t) - R(t) c with R(t) = exp([omega] t) R0 (world omega)
        rotation = Rotation.from_rotvec(omega * t) * rotation0
        return velocity * t - rotation.apply(CENTER)
    h = 1e-5
    world_rate = (origin(h) - origin(-h)) / (2 * h)
    linear, angular = frames.base_link_twist(rotation0.as_quat(), velocity, omega, CENTER)
    assert np.allclose(linear, rotation0.inv().apply(world_rate), atol=1e-8)
    assert np.allclose(angular, rotation0.inv().apply(omega), atol=1e-14)
    # a ship spinning about its centre of mass: its mesh origin moves, the centre does not
    assert np.linalg.norm(linear - rotation0.inv().apply(velocity)) > 0.1


def test_the_wrench_is_expressed_in_the_centre_of_mass_axes():
    yawed = Rotation.from_euler('z', 90, degrees=True).as_quat()   # bow points north (+y)
    force, torque = frames.center_of_mass_wrench(yawed, [1.0, 0.0, -9.8], [0.0, 0.0, 2.0])
    # a push towards east is, for a ship heading north, a push to starboard (-y body)
    assert np.allclose(force, [0.0, -1.0, -9.8], atol=1e-15)
    assert np.allclose(torque, [0.0, 0.0, 2.0], atol=1e-15)


def test_static_transforms_name_the_enabled_sensors_only():
    config = Config.load([], ['imu.enabled=true', 'imu.mount_point=[1.0, 2.0, 3.0]'])
    fixed = frames.static_transforms(config, CENTER)
    assert fixed == (frames.StaticTransform('base_link', 'center_of_mass', tuple(CENTER)),
                     frames.StaticTransform('base_link', 'imu_link', (1.0, 2.0, 3.0)))


def test_defaults_are_rep_105():
    names = frames.frame_names(Config.load([], []))
    assert names == frames.FrameNames('odom', 'base_link', 'center_of_mass', 'imu_link',
                                      'gps_link')
    ship = frames.frame_names(Config.load([], ['frame_id=ship1/odom']))
    assert ship.odom == 'ship1/odom'


@pytest.mark.parametrize('setting, expected', [
    ('frame_id=/odom', "parameter 'frame_id' expects a ROS frame name"),
    ('child_frame_id=base link', "got 'base link'."),
    ('child_frame_id=ship1//base_link', "got 'ship1//base_link'."),
    ('child_frame_id=ship1/', "got 'ship1/'."),
    ('center_of_mass_frame_id=3d', "parameter 'center_of_mass_frame_id'"),
    ("gps.frame_id=''", "parameter 'gps.frame_id'"),
    ('gps.frame_id=odom', 'five different frame names'),
    ('imu.frame_id=gps-link', "parameter 'imu.frame_id'"),
])
def test_bad_frame_names_are_refused_in_one_sentence(setting, expected):
    with pytest.raises(ParameterError) as caught:
        Config.load([], [setting])
    message = str(caught.value)
    assert expected in message and '\n' not in message and message.endswith('.')
