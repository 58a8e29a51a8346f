"""End to end: the ``ship_sim_node`` console script as a process, a client here over DDS.

The node runs in its own process on an isolated domain (ROS_DOMAIN_ID from domain_coordinator,
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST), configured with params files and ``-p`` overrides;
the client receives every state topic, the wave grid and /clock, drives the ship 10 m with a
target, is refused a bad parameter, pauses, resets, and finally stops the node with Ctrl-C.
"""
import math
import pathlib
import signal

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped, Twist, WrenchStamped  # noqa: E402, I100
from nav_msgs.msg import MapMetaData, Odometry  # noqa: E402
import numpy as np  # noqa: E402
from rcl_interfaces.msg import (  # noqa: E402
    Parameter as ParameterMsg, ParameterType, ParameterValue)
from rcl_interfaces.srv import GetParameters, SetParameters  # noqa: E402
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.ros.interfaces import LATCHED_QOS, STATE_QOS, TARGET_QOS  # noqa: E402


ROOT = pathlib.Path(__file__).resolve().parents[2]


def seconds(stamp):
    return stamp.sec + 1e-9 * stamp.nanosec


def double(name, value):
    return ParameterMsg(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_DOUBLE, double_value=value))


def integer(name, value):
    return ParameterMsg(name=name, value=ParameterValue(
        type=ParameterType.PARAMETER_INTEGER, integer_value=value))


@pytest.fixture
def node_process(rig):
    return rig.process(script='ship_sim_node', args=[
        '--params-file', str(ROOT / 'config' / 'torus.yaml'),
        '--params-file', str(ROOT / 'config' / 'sea_mild.yaml'),
        '-p', 'ocean.grid_size:=64', '-p', 'solver.substeps:=20',
        '-p', 'density:=1020',                     # an integer for a double: accepted
        '-p', 'pid.enabled:=true', '-p', 'pid.mass_normalized:=true',
        '-p', 'pid.kp:=[4.0, 4.0, 0.0]', '-p', 'pid.kd:=[4.0, 4.0, 0.0]',
        '-p', 'real_time_factor:=3.0', '-p', 'wave_height_rate:=5.0',
        '-p', 'status_period:=1.0'])


def test_console_script_over_dds(rig, node_process):
    process, client = node_process, rig.client
    latest = {}

    lift = [0.0]                    # the largest |wrench force z| received

    def keep(name):
        def callback(msg):
            latest[name] = msg
            if name == 'wrench':
                lift[0] = max(lift[0], abs(msg.wrench.force.z))
        return callback
    for msg_type, topic in ((PoseStamped, 'pose'), (Twist, 'twist'), (Odometry, 'odom'),
                            (WrenchStamped, 'wrench'), (Image, 'wave_height')):
        client.create_subscription(msg_type, topic, keep(topic), STATE_QOS)
    client.create_subscription(MapMetaData, 'wave_height/info', keep('info'), LATCHED_QOS)
    # /clock as rclpy's own TimeSource subscribes to it (best effort, depth 1).
    client.create_subscription(Clock, '/clock', keep('clock'),
                               QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT))
    target_pub = client.create_publisher(PoseStamped, 'target_pose', TARGET_QOS)
    set_parameters = client.create_client(SetParameters, '/ship_sim/set_parameters')
    get_parameters = client.create_client(GetParameters, '/ship_sim/get_parameters')
    set_paused = client.create_client(SetBool, '/ship_sim/set_paused')
    reset = client.create_client(Trigger, '/ship_sim/reset')
    wanted = {'pose', 'twist', 'odom', 'wrench', 'wave_height', 'info', 'clock'}
    # generous: start-up compiles the kernel when its cache is stale (minutes when loaded)
    assert rig.spin_until(lambda: wanted <= set(latest) or not process.running(),
                          600.0), f'missing {wanted - set(latest)}:\n{process.output()}'
    assert process.running(), process.output()

    # --- what arrives --------------------------------------------------------------------
    pose, odom, grid, info = latest['pose'], latest['odom'], latest['wave_height'], \
        latest['info']
    assert pose.header.frame_id == 'odom' and odom.header.frame_id == 'odom'
    assert odom.child_frame_id == 'base_link'
    assert (grid.width, grid.height, grid.encoding) == (64, 64, '32FC1')
    assert len(grid.data) == 64 * 64 * 4 and (info.width, info.height) == (64, 64)
    assert info.resolution == pytest.approx(400.0 / 64)
    assert all(math.isfinite(v) for v in (pose.pose.position.x, pose.pose.position.z))
    # the hydrostatic lift (not the latest message: the light torus, released half submerged,
    # jumps clear of the water now and then, and a dry hull has no wrench)
    assert rig.spin_until(lambda: lift[0] > 0.0, 60.0)
    assert rig.spin_until(lambda: seconds(latest['clock'].clock) > 0.2, 240.0)

    # --- a refused parameter, then an accepted one --------------------------------------
    refused = rig.call(set_parameters, SetParameters.Request(parameters=[
        double('density', -5.0), integer('ocean.seed', 9)]))
    assert [r.successful for r in refused.results] == [False, False]
    assert all(r.reason for r in refused.results)
    accepted = rig.call(set_parameters, SetParameters.Request(
        parameters=[double('damping.angular', 0.001)]))
    assert accepted.results[0].successful
    values = rig.call(get_parameters, GetParameters.Request(
        names=['density', 'damping.angular', 'ocean.seed'])).values
    assert [values[0].double_value, values[1].double_value, values[2].integer_value] == \
        [1020.0, 0.001, 1]

    # --- a target 10 m away: the ship gets there -----------------------------------------
    start = latest['pose'].pose.position
    goal = np.array([start.x + 10.0, start.y, start.z])
    target = PoseStamped()
    target.header.frame_id = 'odom'
    target.pose.position.x, target.pose.position.y, target.pose.position.z = goal
    target.pose.orientation.w = 1.0

    def arrived():
        target_pub.publish(target)
        p = latest['pose'].pose.position
        return math.hypot(p.x - goal[0], p.y - goal[1]) < 0.5
    assert rig.spin_until(arrived, 240.0), process.output()

    # --- pause stops simulated time --------------------------------------------------------
    assert rig.call(set_paused, SetBool.Request(data=True)).success
    rig.spin_for(0.5)
    paused_at = seconds(latest['clock'].clock)
    pose_at = seconds(latest['pose'].header.stamp)
    rig.spin_for(1.5)
    assert seconds(latest['clock'].clock) == paused_at
    assert seconds(latest['pose'].header.stamp) == pose_at

    # --- reset returns the ship (and time) to the start ------------------------------------
    assert rig.call(reset, Trigger.Request()).success
    assert rig.spin_until(lambda: seconds(latest['pose'].header.stamp) == 0.0, 240.0)
    p = latest['pose'].pose.position
    # torus.yaml's initial centre of mass; base_link (the mesh origin) is the torus' centre
    # of mass to rounding (its computed centre of mass is ~1e-17 m off the origin)
    assert np.allclose((p.x, p.y, p.z), (0.0, 0.0, 0.0), rtol=0.0, atol=1e-12)
    assert rig.call(set_paused, SetBool.Request(data=False)).success
    assert rig.spin_until(lambda: seconds(latest['clock'].clock) > 0.5, 240.0)

    # --- Ctrl-C: a clean exit -----------------------------------------------------------------
    returncode, text = process.stop(signal.SIGINT, timeout=30.0)
    assert returncode == 0, text
    assert 'rtf = ' in text and 'Traceback' not in text, text


def test_console_script_refuses_a_bad_configuration(rig):
    process = rig.process(script='ship_sim_node',
                          args=['-p', 'ocean.grid_size:=100', '-p', 'densty:=1000.0'])
    returncode, output = process.stop(None, timeout=120.0)
    assert returncode == 2, output
    assert "'densty'" in output                        # a typo is named
    errors = [line for line in output.splitlines() if 'error:' in line]
    assert errors == ["ship_sim_node: error: parameter 'ocean.grid_size' expects a power of "
                      'two, got 100.'], output
    assert 'Traceback' not in output


def test_console_script_exits_cleanly_on_external_shutdown(rig):
    """SIGTERM (what a launch system or ``kill`` sends) shuts rclpy down: exit 0, no traceback."""
    process = rig.process(script='ship_sim_node', args=[
        '-p', 'ocean.grid_size:=64', '-p', 'solver.substeps:=20', '-p', 'status_period:=0.5'])
    assert rig.spin_until(lambda: 'rtf = ' in process.output() or not process.running(),
                          600.0)
    assert process.running(), process.output()
    assert 'rtf = ' in process.output()   # running: it printed a status line
    returncode, output = process.stop(signal.SIGTERM, timeout=30.0)
    assert returncode == 0, output
    assert 'Traceback' not in output, output
