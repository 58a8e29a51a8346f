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
import signal

import pytest

pytest.importorskip('rclpy')

from builtin_interfaces.msg import Time  # noqa: E402, I100
from geometry_msgs.msg import PoseStamped  # noqa: E402
from rcl_interfaces.msg import Log  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.qos import DurabilityPolicy, QoSProfile  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402
from ship_sim.ros.pacing import ClockFollower  # noqa: E402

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


class ClockDriver:
    """A client node publishing /clock and recording each pose with the clock at receipt."""

    def __init__(self, rig):
        self.node, self.executor = rig.client, rig.executor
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


@pytest.fixture
def driver(rig):
    return ClockDriver(rig)


def test_the_node_steps_as_an_external_clock_advances_and_holds_when_it_goes_back(
        rig, driver):
    process = rig.process(dict({'use_sim_time': True}, **CHEAP))
    client = rig.client
    # up (a cold numba compile on a busy machine takes minutes), its own /clock
    # subscription (besides rclpy's time source) and pose publisher discovered
    assert rig.spin_until(lambda: any(
        line.startswith('started in') for line in driver.log) and len([
            info for info in client.get_subscriptions_info_by_topic('/clock')
            if info.node_name == 'ship_sim']) >= 2 and client.count_publishers('/pose') >= 1,
        600.0), 'the node did not come up'
    rig.spin_for(1.0)
    assert driver.poses == []                  # no frame before the clock has a time
    start = 100 * SECOND
    # the first reading (repeated until matched: a best-effort reader misses nothing
    # afterwards on localhost, but may be matched a moment after discovery)
    assert rig.spin_until(lambda: driver.poses or driver.publish(start), 30.0)
    assert driver.poses == [(start, start)]    # frame 0 stamped with the first reading
    frame_ns = SECOND // 20
    step_ns = SECOND // 8                      # 2.5 frames of 20 fps per step
    for step in range(1, 21):
        clock = start + step * step_ns
        driver.publish(clock)
        expected = 1 + (step * step_ns) // frame_ns
        assert rig.spin_until(lambda: len(driver.poses) >= expected, 30.0), step
        assert len(driver.poses) == expected, step      # never faster than the clock
    rig.spin_for(1.0)
    assert len(driver.poses) == 51             # frames 0..50 for 2.5 s of clock, no more
    for frame, (stamp, clock) in enumerate(driver.poses):
        assert stamp == start + frame * frame_ns     # frame k at the clock's k / 20 s
        assert stamp <= clock                        # never ahead of the clock
    last = driver.poses[-1][0]
    # backward jump: hold (no frame) until the clock passes the last stamp again
    for clock in (start + SECOND // 2, start + SECOND, last):
        driver.publish(clock)
        rig.spin_for(0.7)
        assert len(driver.poses) == 51, clock
    driver.publish(last + 2 * frame_ns)
    assert rig.spin_until(lambda: len(driver.poses) >= 53, 30.0)
    rig.spin_for(0.5)
    assert [stamp for stamp, _ in driver.poses[51:]] == [last + frame_ns,
                                                         last + 2 * frame_ns]
    returncode, errors = process.stop(signal.SIGINT, timeout=60.0)
    assert returncode == 0 and 'Traceback' not in errors, errors
    assert 'following the external /clock from 100.000 s' in errors
    jumps = [line for line in errors.splitlines() if 'went back' in line]
    assert jumps and 'went back from 102.500 s to 100.500 s' in jumps[0], errors
    assert 'holds at its last stamp 102.500 s' in jumps[0]
    assert 'passed 102.500 s again: stepping resumes' in errors


# ------------------------------------------------------------------------------ in process
@pytest.fixture
def follower_node(rig, driver):
    return rig.node(CHEAP, parameter_overrides=[Parameter('use_sim_time', value=True)])


def test_step_waits_for_the_clock_and_reset_restarts_at_the_clocks_time(
        rig, driver, follower_node):
    node = follower_node
    start = 50 * SECOND
    assert rig.spin_until(lambda: driver.poses or driver.publish(start), 30.0)
    paused = rig.call(rig.client.create_client(SetBool, '/ship_sim/set_paused'),
                      SetBool.Request(data=True))
    assert paused.success
    step = rig.client.create_client(Trigger, '/ship_sim/step')
    refused = rig.call(step, Trigger.Request())
    assert not refused.success and 'waits for the clock' in refused.message
    assert 'next frame is stamped 50.050 s' in refused.message
    driver.publish(start + SECOND // 20)
    assert rig.spin_until(lambda: node._pacer.clock_ns == start + SECOND // 20, 30.0)
    assert rig.call(step, Trigger.Request()).success
    assert rig.spin_until(lambda: len(driver.poses) >= 2, 30.0)
    assert driver.poses[-1][0] == start + SECOND // 20
    driver.publish(start - 10 * SECOND)                     # back 10 s: hold ...
    assert rig.spin_until(lambda: node._pacer.clock_ns == start - 10 * SECOND, 30.0)
    reset = rig.call(rig.client.create_client(Trigger, '/ship_sim/reset'), Trigger.Request())
    assert reset.success                                    # ... or restart at the clock
    assert rig.spin_until(lambda: driver.poses[-1][0] == start - 10 * SECOND, 30.0)
    assert node.simulation.state.frame == 0
