"""The cargo ship driven over DDS by a client, the node a ``ship_sim_node`` process of its own.

The node runs the cargo ship (its builtin propeller, rudder and bow thruster; calm water,
few sub-steps, as fast as it can) on an isolated domain; this test is the client:

- ``cmd_vel`` (TwistStamped in base_link) asks for 2 m/s of surge: the ship accelerates to
  it; quiet for ``command_timeout`` of sim time, the ship holds station (it slows to a stop);
- ``thrusters/propeller/thrust`` (Float64, N) drives the propeller directly: the published
  ``actuators/state`` follows the command with the actuator's first-order lag; NaN, Inf and
  out-of-limit commands are refused and counted (``rejected_commands`` on /diagnostics);
- bad ``cmd_vel`` and actuator messages (through the node's callbacks, a torus node in this
  process): each refused with one sentence, counted, and the command in force unchanged;
- a ``target_pose`` 200 m ahead is reached without any published actuator state ever beyond
  its limits (thrust within [-max_reverse, max_forward], angles within range); the target
  publisher going quiet (``pid.target_timeout``) leaves the ship holding station within a
  few metres.

Limits come from the library's actuator list for the same configuration (an independent
record of what the node was built with).
"""
import math
import pathlib

import pytest

pytest.importorskip('rclpy')

from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402, I100
from geometry_msgs.msg import PoseStamped, Twist, TwistStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
import numpy as np  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.hull.loading import load_hull  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS, TARGET_QOS  # noqa: E402
from ship_sim.vessel.model import vessel_for  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
OVERRIDES = {'ocean.spectrum': 'flat', 'ocean.significant_wave_height': 0.0,
             'ocean.grid_size': 16, 'solver.substeps': 10, 'real_time_factor': 0.0,
             'control.mode': 'actuators', 'status_period': 0.0, 'hull_rate': 0.0,
             'wave_height_rate': 0.0, 'diagnostics_period': 0.5,
             # the client publishes on the wall clock while the node runs many times faster
             'command_timeout': 30.0, 'pid.target_timeout': 30.0}


def ros_value(value):
    if isinstance(value, bool):
        return 'true' if value else 'false'
    return repr(value) if isinstance(value, float) else str(value)


@pytest.fixture
def cargo_node(rig):
    return rig.process(OVERRIDES, script='ship_sim_node',
                       args=['--params-file', str(ROOT / 'config' / 'cargo.yaml')])


@pytest.fixture(scope='module')
def actuators():
    """The cargo ship's actuators for this configuration, from the library."""
    config = Config.load([str(ROOT / 'config' / 'cargo.yaml')], [
        f'{k}={ros_value(v)}' for k, v in OVERRIDES.items()])
    return {a.name: a for a in vessel_for(config, load_hull(config)).actuators}


class Client:
    """The rig's client: publishers, the latest odometry, every actuator state."""

    def __init__(self, rig, process):
        self.rig, self.process, self.node = rig, process, rig.client
        self.odom = None
        self.states = []
        self.diagnostics = {}
        self.node.create_subscription(Odometry, 'odom', self._on_odom, STATE_QOS)
        self.node.create_subscription(JointState, 'actuators/state', self.states.append,
                                      STATE_QOS)
        self.node.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics,
                                      STATE_QOS)
        self.cmd_vel = self.node.create_publisher(TwistStamped, 'cmd_vel', TARGET_QOS)
        self.target = self.node.create_publisher(PoseStamped, 'target_pose', TARGET_QOS)
        self.propeller = self.node.create_publisher(Float64, 'thrusters/propeller/thrust',
                                                    TARGET_QOS)

    def _on_odom(self, msg):
        self.odom = msg

    def _on_diagnostics(self, msg):
        for status in msg.status:
            if status.name.endswith(': actuators'):
                self.diagnostics = {kv.key: kv.value for kv in status.values}

    def spin_until(self, predicate, timeout=300.0, every=None):
        def check():
            assert self.process.running(), self.node_log()
            if every is not None:
                every()
        return self.rig.spin_until(predicate, timeout, every=check)

    def node_log(self):
        return self.process.output()

    def wait_for_node(self):
        assert self.spin_until(lambda: (self.odom is not None and self.states
                                        and self.cmd_vel.get_subscription_count() > 0
                                        and self.target.get_subscription_count() > 0
                                        and self.propeller.get_subscription_count() > 0),
                               1800.0), self.node_log()

    # the ship now
    def time(self):
        stamp = self.odom.header.stamp
        return stamp.sec + 1e-9 * stamp.nanosec

    def position(self):
        p = self.odom.pose.pose.position
        return np.array([p.x, p.y])

    def surge(self):
        return self.odom.twist.twist.linear.x        # body frame (child_frame_id)

    def speed(self):
        t = self.odom.twist.twist.linear
        return math.hypot(t.x, t.y)

    def thrust(self, name):
        state = self.states[-1]
        return state.effort[list(state.name).index(name)]


def assert_within_limits(states, actuators):
    assert states
    for state in states:
        for name, angle, thrust in zip(state.name, state.position, state.effort):
            actuator = actuators[name]
            if actuator.kind in ('thruster', 'azimuth'):
                assert -actuator.max_reverse - 1e-6 <= thrust <= actuator.max_forward + 1e-6, (
                    name, thrust)
            if actuator.kind in ('azimuth', 'rudder') and not actuator.full_circle:
                low, high = actuator.angle_range
                assert low - 1e-9 <= angle <= high + 1e-9, (name, angle)


def test_cmd_vel_then_thruster_commands_drive_the_cargo_ship(rig, cargo_node, actuators):
    client = Client(rig, cargo_node)
    client.wait_for_node()
    msg = TwistStamped()
    msg.header.frame_id = 'base_link'
    msg.twist.linear.x = 2.0
    # 2 m/s of surge: the velocity loop brings the ship there and keeps it
    assert client.spin_until(lambda: client.surge() > 1.9, every=lambda: (
        client.cmd_vel.publish(msg))), client.node_log()
    assert client.spin_until(lambda: abs(client.surge() - 2.0) < 0.1 and client.time() > 0,
                             every=lambda: client.cmd_vel.publish(msg))
    # quiet: after command_timeout (sim time) the ship holds station -- it stops
    quiet_since = client.time()
    assert client.spin_until(lambda: client.speed() < 0.2 and client.time() > quiet_since
                             + OVERRIDES['command_timeout']), client.node_log()
    assert 'holding station' in client.node_log()

    # the propeller commanded directly: its published thrust follows the command
    limit = actuators['propeller'].max_forward
    command = Float64(data=0.5 * limit)
    assert client.spin_until(lambda: abs(client.thrust('propeller') - 0.5 * limit)
                             < 0.02 * limit, every=lambda: client.propeller.publish(command))
    # garbage is refused and counted, and the command in force stays (each bad value sent
    # until it was counted: best effort keeps the last 10, a busy node may skip some)
    for count, bad in enumerate((math.nan, math.inf, -math.inf, 10.0 * limit), 1):
        def send(bad=bad):
            client.propeller.publish(Float64(data=bad))
            client.propeller.publish(command)
        assert client.spin_until(lambda count=count: int(
            client.diagnostics.get('rejected_commands', 0)) >= count, every=send)
    assert abs(client.thrust('propeller') - 0.5 * limit) < 0.02 * limit
    assert_within_limits(client.states, actuators)


def test_a_target_200_m_ahead_is_reached_within_limits_and_held(rig, cargo_node, actuators):
    client = Client(rig, cargo_node)
    client.wait_for_node()
    start = client.position()
    goal = start + [200.0, 0.0]
    msg = PoseStamped()
    msg.pose.position.x, msg.pose.position.y = float(goal[0]), float(goal[1])
    msg.pose.orientation.w = 1.0                      # heading along +x, as it starts

    def arrived():
        return np.linalg.norm(client.position() - goal) < 5.0 and client.speed() < 0.2
    assert client.spin_until(arrived, 900.0, every=lambda: client.target.publish(msg)), (
        client.position(), client.node_log())
    assert_within_limits(client.states, actuators)
    # the publisher goes quiet: after pid.target_timeout the ship holds where it is
    quiet, here = client.time(), client.position()
    assert client.spin_until(
        lambda: client.time() > quiet + OVERRIDES['pid.target_timeout'] + 60.0, 900.0)
    assert 'holding station' in client.node_log()
    assert np.linalg.norm(client.position() - here) < 5.0
    assert np.linalg.norm(client.position() - goal) < 10.0
    assert_within_limits(client.states, actuators)


def test_bad_commands_are_refused_and_counted(rig):
    node = rig.node({'ship.mesh': 'builtin:torus', 'ocean.grid_size': 16, 'solver.substeps': 5,
                     'status_period': 0.0, 'real_time_factor': 0.0, 'hull_rate': 0.0,
                     'wave_height_rate': 0.0, 'control.mode': 'actuators'})
    topics, vessel = node.vessel_topics, node.simulation.vessel
    board = topics.board
    good = Twist()
    good.linear.x, good.angular.z = 0.5, 0.1
    topics._cmd_vel(good, 'base_link')
    assert vessel.body_velocity_target == pytest.approx((0.5, 0.0, 0.1))
    bad = []
    for field, value in (('linear.x', math.nan), ('linear.y', math.inf),
                         ('angular.z', -math.inf), ('linear.x', 1e300),
                         ('linear.y', 60.0), ('angular.z', 6.0), ('angular.x', math.nan)):
        twist = Twist()
        part, axis = field.split('.')
        setattr(getattr(twist, part), axis, value)
        bad.append((twist, 'base_link'))
    bad.append((good, 'odom'))                     # a world frame: not a body command
    for twist, frame in bad:
        topics._cmd_vel(twist, frame)
    assert board.rejected == len(bad)
    assert vessel.body_velocity_target == pytest.approx((0.5, 0.0, 0.1))
    name = next(a.name for a in vessel.actuators if a.kind == 'azimuth')
    limit = next(a.max_forward for a in vessel.actuators if a.name == name)
    for value in (math.nan, math.inf, -math.inf, 2.0 * limit, 1e300):
        topics._on_actuator(name, 'thrust', Float64(data=value))
    for value in (math.nan, math.inf):
        topics._on_actuator(name, 'angle', Float64(data=value))
    assert board.rejected == len(bad) + 7
    topics._on_actuator(name, 'thrust', Float64(data=0.5 * limit))
    assert board.rejected == len(bad) + 7 and (name, 'thrust') in board.received
    for _ in range(3):
        node.simulation.step(1)                    # the ship is never lost
    assert np.all(np.isfinite(node.simulation.state.position))
