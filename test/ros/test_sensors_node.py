"""The simulated sensors over DDS: the node with ``imu.enabled`` and ``gps.enabled``.

``imu``, ``gps/fix`` and ``gps/vel`` are offered with the table's types, carry the frames of
their parameters and are stamped with the simulation time of the frame they describe: every
stamp is also a ``pose`` stamp.  A disabled sensor offers no topic.
"""
import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped, TwistWithCovarianceStamped  # noqa: E402, I100
from sensor_msgs.msg import Imu, NavSatFix  # noqa: E402

from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402
from ship_sim.ros.topics import SENSOR_TOPICS  # noqa: E402

FAST = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64, 'solver.substeps': 20,
        'status_period': 0.0, 'real_time_factor': 0.0, 'hull_rate': 0.0,
        'wave_height_rate': 0.0}
# real time (not as fast as possible): no message of the depth-10 queues is dropped
SENSORS = {'real_time_factor': 1.0, 'imu.enabled': True, 'gps.enabled': True, 'gps.rate': 10.0,
           'gps.datum': [47.0, 8.0, 400.0], 'ocean.spectrum': 'flat',
           'ocean.significant_wave_height': 0.0, 'ship.start_at_equilibrium': True}


def _stamp(msg):
    return (msg.header.stamp.sec, msg.header.stamp.nanosec)


def test_the_sensors_publish_stamped_with_a_pose_stamp(rig):
    got = {'pose': [], 'imu': [], 'gps/fix': [], 'gps/vel': []}
    for name, kind in (('pose', PoseStamped), ('imu', Imu), ('gps/fix', NavSatFix),
                       ('gps/vel', TwistWithCovarianceStamped)):
        rig.client.create_subscription(kind, name, got[name].append, STATE_QOS)
    node = rig.node(FAST, SENSORS)
    assert rig.spin_until(lambda: len(got['imu']) >= 10 and len(got['gps/fix']) >= 3
                          and len(got['gps/vel']) >= 3, 60.0)
    rig.spin_for(0.3)        # the poses of those frames arrive too
    poses = {_stamp(m) for m in got['pose']}
    for name in ('imu', 'gps/fix', 'gps/vel'):
        stamps = [_stamp(m) for m in got[name]]
        assert stamps and set(stamps) <= poses, name
    imu = got['imu'][-1]
    assert imu.header.frame_id == 'imu_link'
    assert abs(imu.linear_acceleration.z - 9.8) < 0.05     # at rest on calm water: +g up
    assert imu.angular_velocity_covariance[0] > 0.0
    fix = got['gps/fix'][-1]
    assert fix.header.frame_id == 'gps_link'
    assert fix.position_covariance_type == NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    assert abs(fix.latitude - 47.0) < 1e-3 and abs(fix.longitude - 8.0) < 1e-3
    assert got['gps/vel'][-1].header.frame_id == node.config['frame_id']


def test_disabled_sensors_offer_no_topic(rig):
    node = rig.node(FAST, {'imu.enabled': True})
    rig.spin_for(0.5)
    names = {name for name, _ in node.get_publisher_names_and_types_by_node(
        node.get_name(), node.get_namespace())}
    assert '/imu' in names
    assert not {'/' + t.name for t in SENSOR_TOPICS if t.requires == 'gps.enabled'} & names
