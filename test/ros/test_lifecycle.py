"""The managed node ``ship_sim_lifecycle_node`` driven over its lifecycle services.

The node runs as a process; a client here calls ``~/change_state`` and ``~/get_state`` as a
lifecycle manager does and watches ``pose``: nothing while unconfigured or inactive (and no
pose publisher at all while unconfigured), poses while active, a deactivation pausing the
ship where it is, a cleanup freeing it (configure again starts from frame 0); transitions
requested out of order are refused with one sentence and the node goes on; ``shutdown`` ends
the process with exit status 0, and so does SIGTERM while active.  A configuration that
cannot be built fails ``configure`` and leaves the node unconfigured.
"""
import signal

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
from lifecycle_msgs.msg import Transition  # noqa: E402
from lifecycle_msgs.srv import ChangeState, GetState  # noqa: E402

from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402

# the thesis' hydrodynamics: no seakeeping fit at start-up (these tests are about time)
CHEAP = {'ship.mesh': 'builtin:torus', 'hydrodynamics.model': 'thesis',
         'ocean.grid_size': 32, 'solver.substeps': 10,
         'status_period': 0.0, 'hull_rate': 0.0, 'wave_height_rate': 0.0,
         'diagnostics_period': 0.0, 'real_time_factor': 1.0}
START_UP = 600.0    # s: a cold numba compile on a loaded machine can take minutes


class Manager:
    """What a lifecycle manager does: change and query the state; here it also counts poses."""

    def __init__(self, rig):
        self.rig, self.node = rig, rig.client
        self.poses = []
        self.node.create_subscription(PoseStamped, '/pose', self.poses.append, STATE_QOS)
        self._change = self.node.create_client(ChangeState, '/ship_sim/change_state')
        self._get = self.node.create_client(GetState, '/ship_sim/get_state')

    def _call(self, client, request, timeout):
        return self.rig.call(client, request, timeout)

    def state(self, timeout=30.0):
        return self._call(self._get, GetState.Request(), timeout).current_state.label

    def change(self, transition_id=0, label='', timeout=START_UP):
        request = ChangeState.Request(transition=Transition(id=transition_id, label=label))
        return self._call(self._change, request, timeout).success

    def pose_publishers(self):
        return self.node.count_publishers('/pose')

    def quiet_for(self, duration):
        """No pose arrives during ``duration`` (after draining what was in flight)."""
        self.rig.spin_for(0.3)
        count = len(self.poses)
        self.rig.spin_for(duration)
        return len(self.poses) == count


@pytest.fixture
def manager(rig):
    return Manager(rig)


def seconds(pose):
    return pose.header.stamp.sec + 1e-9 * pose.header.stamp.nanosec


def test_poses_flow_only_while_active_and_shutdown_ends_the_process(rig, manager):
    process = rig.process(CHEAP, module='ship_sim.ros.lifecycle')
    assert manager.state(START_UP) == 'unconfigured'
    assert manager.pose_publishers() == 0 and manager.quiet_for(0.5)
    # out of order: refused with a sentence, the node goes on
    assert not manager.change(Transition.TRANSITION_ACTIVATE)
    assert not manager.change(label='deactivate')
    assert manager.state() == 'unconfigured'

    assert manager.change(Transition.TRANSITION_CONFIGURE)
    assert manager.state() == 'inactive'
    assert rig.spin_until(lambda: manager.pose_publishers() >= 1, 30.0)
    assert manager.quiet_for(1.0)                     # configured, not active: silent
    assert not manager.change(Transition.TRANSITION_CONFIGURE)   # already configured

    assert manager.change(Transition.TRANSITION_ACTIVATE)
    assert manager.state() == 'active'
    assert rig.spin_until(lambda: len(manager.poses) >= 10, 60.0)
    assert manager.change(Transition.TRANSITION_DEACTIVATE)
    assert manager.state() == 'inactive' and manager.quiet_for(1.0)
    paused_at = seconds(manager.poses[-1])

    assert manager.change(label='activate')          # goes on from where it paused
    count = len(manager.poses)
    assert rig.spin_until(lambda: len(manager.poses) >= count + 20, 60.0)
    resumed = [seconds(pose) for pose in manager.poses[count:]]
    assert resumed[0] >= paused_at and resumed == sorted(resumed)
    assert resumed[0] < paused_at + 0.5               # paused: not wall time ahead

    assert manager.change(Transition.TRANSITION_DEACTIVATE)
    before_cleanup = seconds(manager.poses[-1])       # >= 1 s: 20 frames after a pause
    assert manager.change(Transition.TRANSITION_CLEANUP)
    assert manager.state() == 'unconfigured'
    assert rig.spin_until(lambda: manager.pose_publishers() == 0, 30.0)
    assert manager.quiet_for(0.5)

    assert manager.change(Transition.TRANSITION_CONFIGURE)   # rebuilt from scratch:
    assert rig.spin_until(lambda: manager.pose_publishers() >= 1, 30.0)
    rig.spin_for(0.5)               # (the new publisher matched)
    assert manager.change(Transition.TRANSITION_ACTIVATE)
    count = len(manager.poses)
    assert rig.spin_until(lambda: len(manager.poses) > count + 3, 60.0)
    fresh = [seconds(pose) for pose in manager.poses[count:]]
    assert fresh[0] < before_cleanup and fresh == sorted(fresh)   # time started again

    assert manager.change(Transition.TRANSITION_ACTIVE_SHUTDOWN)
    returncode, errors = process.stop(None)
    assert returncode == 0 and 'Traceback' not in errors, errors
    refusals = [line for line in errors.splitlines() if 'refused' in line]
    assert "lifecycle transition 'activate' refused: the node is unconfigured, which offers " \
        'configure, shutdown; nothing changed.' in refusals[0], errors
    assert "'deactivate' refused: the node is unconfigured" in refusals[1]
    assert "'configure' refused: the node is inactive, which offers activate, cleanup, " \
        'shutdown' in refusals[2]
    assert 'shut down from active' in errors


def test_a_configuration_that_cannot_be_built_fails_configure_and_the_node_goes_on(
        rig, manager, tmp_path):
    missing = tmp_path / 'no_such_hull.obj'
    process = rig.process(dict(CHEAP, **{'ship.mesh': str(missing)}),
                          module='ship_sim.ros.lifecycle')
    assert manager.state(START_UP) == 'unconfigured'
    assert not manager.change(Transition.TRANSITION_CONFIGURE)
    assert manager.state() == 'unconfigured'
    assert manager.pose_publishers() == 0
    assert manager.change(Transition.TRANSITION_UNCONFIGURED_SHUTDOWN)
    returncode, errors = process.stop(None)
    assert returncode == 0 and 'Traceback' not in errors, errors
    failed = [line for line in errors.splitlines() if 'configure failed' in line]
    assert len(failed) == 1 and 'no_such_hull.obj' in failed[0], errors
    assert failed[0].endswith('the node stays unconfigured (change the parameters and '
                              'configure again).')


def test_a_stop_signal_while_active_exits_cleanly(rig, manager):
    process = rig.process(CHEAP, module='ship_sim.ros.lifecycle')
    assert manager.state(START_UP) == 'unconfigured'
    assert manager.change(Transition.TRANSITION_CONFIGURE)
    assert manager.change(Transition.TRANSITION_ACTIVATE)
    assert rig.spin_until(lambda: len(manager.poses) >= 3, 60.0)
    returncode, errors = process.stop(signal.SIGTERM)
    assert returncode == 0 and 'Traceback' not in errors, errors
