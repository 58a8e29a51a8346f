"""Topic targets time out in simulation time, and then hold station where the ship is.

Over real DDS with the node paused and stepped (``~/set_paused``, ``~/step``): wall time
spent paused never times a target out; the stepped sim time does, after exactly
``pid.target_timeout``; the target left behind is the ship's own position at that frame
(hold), never the parameter target at the origin; ``pid.on_timeout: stop`` switches the PID
off and the next target switches it back on; a new target replaces an old one (a pose
target comes to rest, it does not keep an earlier velocity target).

The PID force mode (``control.mode: force``): the target the kernel steers to is read from
the simulation's kernel inputs, the independent record of what the PID acts on.
"""
import math

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped, Twist  # noqa: E402, I100
import numpy as np  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.config import PARAMETERS_BY_NAME  # noqa: E402
from ship_sim.dynamics.layout import PARAMS  # noqa: E402
from ship_sim.ros.interfaces import TARGET_QOS  # noqa: E402

FRAME = 0.05      # s, solver.frame_rate 20
TIMEOUT = 0.2     # s of sim time: 4 frames
NODE = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 16, 'solver.substeps': 10,
        'status_period': 0.0, 'hull_rate': 0.0, 'wave_height_rate': 0.0,
        'real_time_factor': 1.0, 'ocean.spectrum': 'flat', 'ocean.significant_wave_height': 0.0,
        'pid.enabled': True, 'pid.mass_normalized': True, 'pid.kp': [4.0, 4.0, 0.0],
        'pid.kd': [4.0, 4.0, 0.0], 'pid.target_timeout': TIMEOUT}
if 'control.mode' in PARAMETERS_BY_NAME:      # the PID force at the centre of mass
    NODE['control.mode'] = 'force'


class Driver:
    """Pause, step and publish over DDS (the rig's client), for one node."""

    def __init__(self, node, rig):
        self.node, self.rig = node, rig
        self.pause_client = rig.client.create_client(SetBool, '/ship_sim/set_paused')
        self.step_client = rig.client.create_client(Trigger, '/ship_sim/step')
        self.pose = rig.client.create_publisher(PoseStamped, 'target_pose', TARGET_QOS)
        self.twist = rig.client.create_publisher(Twist, 'target_velocity', TARGET_QOS)
        assert rig.spin_until(lambda: (self.pose.get_subscription_count() > 0
                                       and self.twist.get_subscription_count() > 0))

    def call(self, client, request):
        return self.rig.call(client, request, timeout=60.0)

    def pause(self):
        assert self.call(self.pause_client, SetBool.Request(data=True)).success

    def step(self):
        assert self.call(self.step_client, Trigger.Request()).success

    def send_pose(self, x, y):
        msg = PoseStamped()
        msg.header.frame_id = self.node.config['frame_id']
        msg.pose.position.x, msg.pose.position.y = float(x), float(y)
        msg.pose.orientation.w = 1.0
        self._send(self.pose, msg)

    def send_velocity(self, vx, vy):
        msg = Twist()
        msg.linear.x, msg.linear.y = float(vx), float(vy)
        self._send(self.twist, msg)

    def _send(self, publisher, msg):
        """Publish until the node has stored it (best effort: a message may be lost)."""
        targets = self.node.targets
        targets.pending = None
        assert self.rig.spin_until(lambda: (publisher.publish(msg),
                                            targets.pending is not None)[1])
        self.wait_wall(0.5)   # copies still in flight arrive now, at the same sim time

    def wait_wall(self, seconds):
        self.rig.spin_for(seconds)

    def kernel_target(self):
        params = self.node.simulation.kernel_inputs()['params']
        return (params[PARAMS.span('target_pos')].copy(),
                params[PARAMS.span('target_vel')].copy())


def test_a_paused_node_never_times_out_a_stepped_one_does_after_the_sim_time(rig):
    node = rig.node(NODE)
    drive = Driver(node, rig)
    drive.pause()
    start = node.simulation.state.time
    drive.send_pose(30.0, -20.0)
    received = node.targets.received_at
    assert received == pytest.approx(start)       # stamped with the sim time, not the wall
    drive.wait_wall(4 * TIMEOUT)                  # paused: wall time passes, sim time does not
    assert node.simulation.state.time == start and node.targets.active
    drive.step()                                  # the target reaches the PID
    assert drive.kernel_target()[0][:2] == pytest.approx([30.0, -20.0])
    drive.wait_wall(4 * TIMEOUT)
    steps, positions = 1, {}
    while node.targets.active:
        positions[node.simulation.state.frame] = node.simulation.state.position.copy()
        before = node.simulation.state.time
        drive.step()
        steps += 1
        assert steps < 20, 'the target never timed out'
    # it timed out at the first step that began more than TIMEOUT after its arrival
    assert before - received > TIMEOUT
    assert before - received <= TIMEOUT + FRAME + 1e-9
    held, velocity = drive.kernel_target()
    ship = positions[int(round(before / FRAME))]
    assert held[:2] == pytest.approx(ship[:2], abs=1e-12)   # where the ship was, not the
    assert np.linalg.norm(ship[:2]) > 0.01                  # origin (it had moved) nor the pose
    assert np.linalg.norm(held[:2] - [30.0, -20.0]) > 20.0
    assert velocity == pytest.approx([0.0, 0.0, 0.0])


def test_on_timeout_stop_switches_the_pid_off_until_the_next_target(rig):
    node = rig.node(NODE, {'pid.on_timeout': 'stop'})
    drive = Driver(node, rig)
    drive.pause()
    drive.send_pose(10.0, 0.0)
    for _ in range(int(math.ceil(TIMEOUT / FRAME)) + 2):   # the timeout and one frame more
        drive.step()
    assert not node.targets.active and node.config['pid.enabled'] is False
    force = node.simulation.state.force    # hydrostatic only: nothing pulls horizontally
    drive.step()
    assert node.simulation.kernel_inputs()['params'][PARAMS.span('kp')][0] == 0.0
    drive.send_pose(-5.0, 0.0)             # a new target: the PID is back, steering to it
    assert node.config['pid.enabled'] is True
    drive.step()
    assert drive.kernel_target()[0][0] == pytest.approx(-5.0)
    assert node.simulation.kernel_inputs()['params'][PARAMS.span('kp')][0] > 0.0
    assert np.all(np.isfinite(force))


def test_a_new_target_replaces_the_old_one(rig):
    node = rig.node(NODE, {'pid.target_timeout': 0.0})
    drive = Driver(node, rig)
    drive.pause()
    drive.send_velocity(2.0, 0.0)
    drive.step()
    position, velocity = drive.kernel_target()
    assert velocity == pytest.approx([2.0, 0.0, 0.0])
    # the velocity target steers from where the ship is, not towards the origin's target
    assert position == pytest.approx(node.simulation.state.position, abs=0.2)
    drive.send_pose(40.0, 5.0)
    drive.step()
    position, velocity = drive.kernel_target()
    assert position[:2] == pytest.approx([40.0, 5.0])
    assert velocity == pytest.approx([0.0, 0.0, 0.0])       # at rest there: replaced
    drive.wait_wall(1.0)
    drive.step()
    assert node.targets.active                             # 0: never times out
