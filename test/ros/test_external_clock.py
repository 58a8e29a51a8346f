"""Following an external ``/clock`` (``use_sim_time`` true, ``publish_clock`` false).

The clock follower's arithmetic against a brute-force count of the frames whose stamps a
clock reading has reached (exact rational stamps); then the node as a process, a client here
publishing ``/clock`` at a controlled pace: nothing before the first reading, frame 0 stamped
with it, exactly the frames the clock's advance allows (stamps never ahead of it, none
extra), a backward jump held (one warning, no frame, no stamp going back) until the clock
passes the last stamp again, and a clean stop.  In-process: ``~/step`` waits for the clock and
``~/reset`` during a hold restarts the run at the clock's time.
"""
from fractions import Fraction
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

pytest.importorskip('rclpy')

from builtin_interfaces.msg import Time  # noqa: E402, I100
from geometry_msgs.msg import PoseStamped  # noqa: E402
from rcl_interfaces.msg import Log  # noqa: E402
import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402
from ship_sim.ros.node import ShipSimNode  # noqa: E402
from ship_sim.ros.pacing import ClockFollower  # noqa: E402
from ship_sim.ros.parameters import parameter_overrides  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
# the thesis' hydrodynamics: no seakeeping fit at start-up (these tests are about time)
CHEAP = {'ship.mesh': 'builtin:torus', 'hydrodynamics.model': 'thesis',
         'ocean.grid_size': 32, 'solver.substeps': 10,
         'status_period': 0.0, 'hull_rate': 0.0, 'wave_height_rate': 0.0,
         'diagnostics_period': 0.0, 'publish_clock': False}
SECOND = 1_000_000_000
ROSOUT_QOS = QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def reached(offset_ns, frame_rate, frame, clock_ns):
    """Brute force: frames after ``frame`` whose exact stamp offset + k / rate <= clock."""
    count = 0
    while offset_ns + round(Fraction(frame + count + 1) / Fraction(frame_rate) * SECOND) \
            <= clock_ns:
        count += 1
    return count


# ------------------------------------------------------------------------------ arithmetic
@pytest.mark.parametrize('frame_rate', [20.0, 30.0, 24.0])
def test_the_frames_due_are_exactly_those_whose_stamps_the_clock_reached(frame_rate):
    follower = ClockFollower(frame_rate)
    assert follower.due(0.0, 0) == 0                       # no reading: nothing due
    start = 1_700_000_000 * SECOND + 123_456_789           # a bag's clock: no catching up
    event = follower.observe(start, 0)
    assert event.publish and follower.stamp_ns(0) == start
    frame = 0
    for step in (1, SECOND // 30, SECOND // 30 + 1, 49_999_999, 50_000_000, 7, 333_333_334):
        clock = follower.clock_ns + step
        assert follower.observe(clock, frame) is None
        due = follower.due(0.0, frame)
        assert due == reached(start, frame_rate, frame, clock), (step, frame)
        frame += due
        assert follower.stamp_ns(frame) <= clock < follower.stamp_ns(frame + 1)


def test_a_backward_jump_holds_until_the_clock_passes_the_last_stamp_again():
    follower = ClockFollower(20.0)
    follower.observe(10 * SECOND, 0)
    follower.observe(12 * SECOND, 0)
    frame = follower.due(0.0, 0)
    assert frame == 40
    event = follower.observe(11 * SECOND, frame)
    assert event.level == 'warning' and 'went back from 12.000 s to 11.000 s' in event.sentence
    assert 'holds at its last stamp 12.000 s' in event.sentence
    follower.restart(0.0, frame)                           # un-pause while holding: no stamp back
    assert follower.stamp_ns(frame) == 12 * SECOND
    assert follower.observe(11 * SECOND + SECOND // 2, frame) is None
    assert follower.due(0.0, frame) == 0
    event = follower.observe(12 * SECOND + SECOND // 10, frame)
    assert event.level == 'info' and 'passed 12.000 s again' in event.sentence
    assert follower.due(0.0, frame) == 2                   # 12.05 s and 12.10 s
    assert follower.step_refusal(frame + 2) is not None    # ~/step never ahead of the clock
    assert follower.step_refusal(frame) is None
    follower.observe(5 * SECOND, frame + 2)                # back again, then a reset:
    follower.restart(0.0, 0, rewind=True)                  # frame 0 at the clock as it is
    assert follower.stamp_ns(0) == 5 * SECOND and follower.backward_jumps == 2


# ------------------------------------------------------------------------------ over DDS
def clock_message(time_ns):
    return Clock(clock=Time(sec=time_ns // SECOND, nanosec=time_ns % SECOND))


def stamp_ns(stamp):
    return stamp.sec * SECOND + stamp.nanosec


def spin_until(executor, predicate, timeout):
    end = time.monotonic() + timeout
    while time.monotonic() < end and not predicate():
        executor.spin_once(timeout_sec=0.02)
    return bool(predicate())


def spin_for(executor, duration):
    spin_until(executor, lambda: False, duration)


class ClockDriver:
    """A client node publishing /clock and recording each pose with the clock at receipt."""

    def __init__(self, context):
        self.node = rclpy.create_node('clock_driver', context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.clock_ns = None
        self.poses = []        # (stamp ns, latest clock ns published before it arrived)
        self._publisher = self.node.create_publisher(Clock, '/clock', 10)
        self.node.create_subscription(PoseStamped, '/pose', self._on_pose, STATE_QOS)
        self.log = []          # the node's /rosout lines (its start-up is over at 'started in')
        self.node.create_subscription(Log, '/rosout', lambda m: self.log.append(m.msg),
                                      ROSOUT_QOS)

    def _on_pose(self, msg):
        self.poses.append((stamp_ns(msg.header.stamp), self.clock_ns))

    def publish(self, time_ns):
        self.clock_ns = time_ns
        self._publisher.publish(clock_message(time_ns))

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.executor.shutdown()


@pytest.fixture
def driver(ros_context):
    driver = ClockDriver(ros_context)
    try:
        yield driver
    finally:
        driver.close()


def start_node(domain):
    command = [sys.executable, '-m', 'ship_sim.ros.node', '--ros-args',
               '-p', 'use_sim_time:=true']
    for key, value in CHEAP.items():
        command += ['-p', f'{key}:={value}']
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    return subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


def test_the_node_steps_as_an_external_clock_advances_and_holds_when_it_goes_back(
        ros_domain, driver):
    process = start_node(ros_domain)
    try:
        executor, client = driver.executor, driver.node
        # up (a cold numba compile on a busy machine takes minutes), its own /clock
        # subscription (besides rclpy's time source) and pose publisher discovered
        assert spin_until(executor, lambda: any(
            line.startswith('started in') for line in driver.log) and len([
                info for info in client.get_subscriptions_info_by_topic('/clock')
                if info.node_name == 'ship_sim']) >= 2 and client.count_publishers('/pose') >= 1,
            600.0), 'the node did not come up'
        spin_for(executor, 1.0)
        assert driver.poses == []                  # no frame before the clock has a time
        start = 100 * SECOND
        # the first reading (repeated until matched: a best-effort reader misses nothing
        # afterwards on localhost, but may be matched a moment after discovery)
        assert spin_until(executor, lambda: driver.poses or driver.publish(start), 30.0)
        assert driver.poses == [(start, start)]    # frame 0 stamped with the first reading
        frame_ns = SECOND // 20
        step_ns = SECOND // 8                      # 2.5 frames of 20 fps per step
        for step in range(1, 21):
            clock = start + step * step_ns
            driver.publish(clock)
            expected = 1 + (step * step_ns) // frame_ns
            assert spin_until(executor, lambda: len(driver.poses) >= expected, 30.0), step
            assert len(driver.poses) == expected, step      # never faster than the clock
        spin_for(executor, 1.0)
        assert len(driver.poses) == 51             # frames 0..50 for 2.5 s of clock, no more
        for frame, (stamp, clock) in enumerate(driver.poses):
            assert stamp == start + frame * frame_ns     # frame k at the clock's k / 20 s
            assert stamp <= clock                        # never ahead of the clock
        last = driver.poses[-1][0]
        # backward jump: hold (no frame) until the clock passes the last stamp again
        for clock in (start + SECOND // 2, start + SECOND, last):
            driver.publish(clock)
            spin_for(executor, 0.7)
            assert len(driver.poses) == 51, clock
        driver.publish(last + 2 * frame_ns)
        assert spin_until(executor, lambda: len(driver.poses) >= 53, 30.0)
        spin_for(executor, 0.5)
        assert [stamp for stamp, _ in driver.poses[51:]] == [last + frame_ns,
                                                             last + 2 * frame_ns]
    finally:
        process.send_signal(signal.SIGINT)
        try:
            _, errors = process.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            process.kill()
            _, errors = process.communicate()
        print(errors)          # shown when a step above failed
    assert process.returncode == 0 and 'Traceback' not in errors, errors
    assert 'following the external /clock from 100.000 s' in errors
    jumps = [line for line in errors.splitlines() if 'went back' in line]
    assert jumps and 'went back from 102.500 s to 100.500 s' in jumps[0], errors
    assert 'holds at its last stamp 102.500 s' in jumps[0]
    assert 'passed 102.500 s again: stepping resumes' in errors


# ------------------------------------------------------------------------------ in process
@pytest.fixture
def follower_node(ros_context, driver):
    config = Config(CHEAP)
    node = ShipSimNode(context=ros_context, parameter_overrides=parameter_overrides(config)
                       + [Parameter('use_sim_time', value=True)])
    driver.executor.add_node(node)
    try:
        yield node
    finally:
        driver.executor.remove_node(node)
        node.destroy_node()


def call(executor, client, request):
    assert client.wait_for_service(timeout_sec=30.0), client.srv_name
    future = client.call_async(request)
    assert spin_until(executor, future.done, 30.0), client.srv_name
    return future.result()


def test_step_waits_for_the_clock_and_reset_restarts_at_the_clocks_time(
        driver, follower_node):
    executor, client, node = driver.executor, driver.node, follower_node
    start = 50 * SECOND
    assert spin_until(executor, lambda: driver.poses or driver.publish(start), 30.0)
    paused = call(executor, client.create_client(SetBool, '/ship_sim/set_paused'),
                  SetBool.Request(data=True))
    assert paused.success
    step = client.create_client(Trigger, '/ship_sim/step')
    refused = call(executor, step, Trigger.Request())
    assert not refused.success and 'waits for the clock' in refused.message
    assert 'next frame is stamped 50.050 s' in refused.message
    driver.publish(start + SECOND // 20)
    assert spin_until(executor, lambda: node._pacer.clock_ns == start + SECOND // 20, 30.0)
    assert call(executor, step, Trigger.Request()).success
    assert spin_until(executor, lambda: len(driver.poses) >= 2, 30.0)
    assert driver.poses[-1][0] == start + SECOND // 20
    driver.publish(start - 10 * SECOND)                     # back 10 s: hold ...
    assert spin_until(executor, lambda: node._pacer.clock_ns == start - 10 * SECOND, 30.0)
    reset = call(executor, client.create_client(Trigger, '/ship_sim/reset'), Trigger.Request())
    assert reset.success                                    # ... or restart at the clock
    assert spin_until(executor, lambda: driver.poses[-1][0] == start - 10 * SECOND, 30.0)
    assert node.simulation.state.frame == 0
