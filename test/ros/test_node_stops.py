"""The node process stops cleanly at any moment: SIGINT or SIGTERM give exit status 0 and no
traceback -- immediately, during the imports and the start-up, while the node is being built,
running, paused, right after ``~/step`` and during a service call.

Processes run a few at a time on a small ocean with few sub-steps.  They are started with
SIGINT and SIGTERM blocked (the mask is inherited through ``exec``), so a signal sent
"immediately" waits until the node has its handlers in place and unblocks them
(``ship_sim.ros.stopping``): before the interpreter runs any code no program can honour it.
"""
from contextlib import contextmanager
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
import rclpy  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from std_srvs.srv import SetBool, Trigger  # noqa: E402

from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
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


def start(domain, namespace='/', extra=(), program=(sys.executable, '-m', 'ship_sim.ros.node')):
    command = list(program) + ['--ros-args', '-r', f'__ns:={namespace}']
    for key, value in CHEAP.items():
        command += ['-p', f'{key}:={value}']
    command += list(extra)
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    with stop_signals_blocked():
        return subprocess.Popen(command, env=env, cwd=ROOT, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)


def finish(process, errors=''):
    """Exit status and stderr of ``process`` (killed after 30 s)."""
    try:
        _, rest = process.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()
        _, rest = process.communicate()
    return process.returncode, errors + rest


def assert_clean(case, outcome):
    returncode, errors = outcome
    assert returncode == 0 and 'Traceback' not in errors, (case, returncode, errors)


@pytest.mark.parametrize('signals', [STOPS, STOPS[::-1]], ids=['int_first', 'term_first'])
def test_a_stop_during_the_start_up_exits_cleanly(ros_domain, signals):
    """Immediately, during the imports and rclpy.init (0.1, 0.5, 1.5 s), and while the node
    is built (right after its first log line, the unknown-parameter warning of the declare).
    """
    delays = (0.0, 0.1, 0.5, 1.5)
    started = time.monotonic()
    processes = [(delay, signals[i % 2], start(ros_domain, f'/early{i}'))
                 for i, delay in enumerate(delays)]
    building = start(ros_domain, '/building', ['-p', 'no_such.parameter:=1'])
    if CONSOLE_SCRIPT.exists():   # the console script: its handlers, too, precede the imports
        processes.append((0.5, signals[1], start(ros_domain, '/script',
                                                 program=[str(CONSOLE_SCRIPT)])))
    processes.sort(key=lambda case: case[0])
    for delay, number, process in processes:
        time.sleep(max(0.0, started + delay - time.monotonic()))
        process.send_signal(number)
    first_line = building.stderr.readline()   # logged while the parameters are declared
    building.send_signal(signals[0])
    for delay, number, process in processes:
        assert_clean((delay, number.name), finish(process))
    assert 'no_such.parameter' in first_line, first_line
    assert_clean(('building', signals[0].name), finish(building, first_line))


def test_a_stop_while_running_paused_stepping_or_serving_exits_cleanly(
        ros_context, ros_domain):
    cases = ('running', 'paused', 'stepped', 'serving')
    processes = {case: start(ros_domain, f'/{case}') for case in cases}
    client = rclpy.create_node('stopper', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(client)
    poses = set()
    for case in cases:
        client.create_subscription(PoseStamped, f'/{case}/pose',
                                   lambda msg, case=case: poses.add(case), STATE_QOS)
    outcomes, stopped = {}, set()

    def stop(case, number):
        processes[case].send_signal(number)
        stopped.add(case)

    def spin_until(predicate, timeout=60.0):
        end = time.monotonic() + timeout
        while not predicate() and time.monotonic() < end:
            executor.spin_once(timeout_sec=0.02)
            died = [c for c, p in processes.items() if c not in stopped and p.poll() is not None]
            assert not died, died
        return predicate()

    def call(case, service, kind, request, wait=True):
        service_client = client.create_client(kind, f'/{case}/ship_sim/{service}')
        assert service_client.wait_for_service(timeout_sec=30.0), (case, service)
        future = service_client.call_async(request)
        if wait:
            assert spin_until(future.done, 30.0), (case, service)
            return future.result()

    try:
        assert spin_until(lambda: poses == set(cases)), poses
        stop('running', signal.SIGINT)
        assert call('paused', 'set_paused', SetBool, SetBool.Request(data=True)).success
        stop('paused', signal.SIGTERM)
        assert call('stepped', 'set_paused', SetBool, SetBool.Request(data=True)).success
        assert call('stepped', 'step', Trigger, Trigger.Request()).success
        stop('stepped', signal.SIGINT)
        call('serving', 'find_equilibrium', Trigger, Trigger.Request(), wait=False)
        executor.spin_once(timeout_sec=0.01)   # the request is on its way
        stop('serving', signal.SIGTERM)
    finally:
        client.destroy_node()
        executor.shutdown()
        for case, process in processes.items():
            if case not in stopped:
                process.send_signal(signal.SIGTERM)
            outcomes[case] = finish(process)
    for case in cases:
        assert_clean(case, outcomes[case])
