"""The node process stops cleanly at any moment: SIGINT or SIGTERM give exit status 0 and no
traceback -- immediately, during the imports and the start-up, while the node is being built,
running, paused, right after ``~/step`` and during a service call.

Processes run a few at a time on a small ocean with few sub-steps.  They are started with
SIGINT and SIGTERM blocked (the mask is inherited through ``exec``), so a signal sent
"immediately" waits until the node has its handlers in place and unblocks them
(``ship_sim.ros.stopping``): before the interpreter runs any code no program can honour it.
"""
from contextlib import contextmanager
import pathlib
import signal
import sys
import time

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402

CHEAP = {'ocean.grid_size': 32, 'solver.substeps': 5, 'wave_height_rate': 0.0,
         'hull_rate': 0.0, 'status_period': 0.0, 'real_time_factor': 1.0}
STOPS = (signal.SIGINT, signal.SIGTERM)


@contextmanager
def stop_signals_blocked():
    """SIGINT and SIGTERM blocked in this thread (and in the processes it starts)."""
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, STOPS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


CONSOLE_SCRIPT = pathlib.Path(sys.executable).parent / 'ship_sim_node'


def start(rig, namespace='/', extra=(), script=None):
    """A node process of the rig in ``namespace``, started with the stop signals blocked."""
    with stop_signals_blocked():
        return rig.process(CHEAP, args=['-r', f'__ns:={namespace}'] + list(extra), script=script)


def assert_clean(case, outcome):
    returncode, errors = outcome
    assert returncode == 0 and 'Traceback' not in errors, (case, returncode, errors)


@pytest.mark.parametrize('signals', [STOPS, STOPS[::-1]], ids=['int_first', 'term_first'])
def test_a_stop_during_the_start_up_exits_cleanly(rig, signals):
    """Immediately, during the imports and rclpy.init (0.1, 0.5, 1.5 s), and while the node
    is built (right after its first log line, the unknown-parameter warning of the declare).
    """
    delays = (0.0, 0.1, 0.5, 1.5)
    started = time.monotonic()
    processes = [(delay, signals[i % 2], start(rig, f'/early{i}'))
                 for i, delay in enumerate(delays)]
    building = start(rig, '/building', ['-p', 'no_such.parameter:=1'])
    if CONSOLE_SCRIPT.exists():   # the console script: its handlers, too, precede the imports
        processes.append((0.5, signals[1], start(rig, '/script', script=CONSOLE_SCRIPT.name)))
    processes.sort(key=lambda case: case[0])
    for delay, number, process in processes:
        time.sleep(max(0.0, started + delay - time.monotonic()))
        process.send_signal(number)
    # the first line, logged while the parameters are declared
    assert rig.spin_until(lambda: '\n' in building.output() or not building.running(), 600.0)
    first_line = building.output().split('\n')[0]
    building.send_signal(signals[0])
    for delay, number, process in processes:
        assert_clean((delay, number.name), process.stop(None, timeout=30.0))
    assert 'no_such.parameter' in first_line, first_line
    assert_clean(('building', signals[0].name), building.stop(None, timeout=30.0))


def test_a_stop_while_running_paused_stepping_or_serving_exits_cleanly(rig):
    cases = ('running', 'paused', 'stepped', 'serving')
    processes = {case: start(rig, f'/{case}') for case in cases}
    client = rig.client
    poses = set()
    for case in cases:
        client.create_subscription(PoseStamped, f'/{case}/pose',
                                   lambda msg, case=case: poses.add(case), STATE_QOS)
    stopped = set()

    def stop(case, number):
        processes[case].send_signal(number)
        stopped.add(case)

    def none_died():
        died = [c for c, p in processes.items() if c not in stopped and not p.running()]
        assert not died, died

    def call(case, service, kind, request, wait=True):
        service_client = client.create_client(kind, f'/{case}/ship_sim/{service}')
        assert service_client.wait_for_service(timeout_sec=30.0), (case, service)
        future = service_client.call_async(request)
        if wait:
            assert rig.spin_until(future.done, 30.0, every=none_died), (case, service)
            return future.result()

    # generous: start-up compiles the kernel when its cache is stale (minutes when loaded)
    assert rig.spin_until(lambda: poses == set(cases), 600.0, every=none_died), poses
    stop('running', signal.SIGINT)
    assert call('paused', 'set_paused', SetBool, SetBool.Request(data=True)).success
    stop('paused', signal.SIGTERM)
    assert call('stepped', 'set_paused', SetBool, SetBool.Request(data=True)).success
    assert call('stepped', 'step', Trigger, Trigger.Request()).success
    stop('stepped', signal.SIGINT)
    call('serving', 'find_equilibrium', Trigger, Trigger.Request(), wait=False)
    rig.executor.spin_once(timeout_sec=0.01)   # the request is on its way
    stop('serving', signal.SIGTERM)
    for case in cases:
        assert_clean(case, processes[case].stop(None, timeout=30.0))
