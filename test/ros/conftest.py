"""The one rig of the ROS tests: a client node, and ship_sim nodes in this process or as processes.

``rig`` (a factory fixture) gives each test a client node and an executor in the test's own
rclpy Context and DDS domain (``ros_context``, ``ros_domain`` of test/conftest.py), and starts
for it

- ``rig.node(FAST, values)``: a :class:`~ship_sim.ros.node.ShipSimNode` in this process, spun
  by the rig's executor (``rig.add(node)`` for one the test built itself);
- ``rig.process(values, args)``: the node (or another ``module``, or a console ``script``) as
  a real process on the same isolated domain, its stdout and stderr in a log file (no pipe
  that could fill up and stall it).

Every wait is a bounded loop (``rig.spin_until``, ``rig.spin_for``, ``rig.call``): generous
timeouts, no wall-clock asserts.  After the test the rig stops what is still running (a
process: SIGTERM, then SIGKILL after 30 s; its log is printed, shown when the test failed)
and destroys its nodes.
"""
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def ros_value(value):
    """A parameter value as ``-p name:=value`` text (YAML: ``true``, ``1.0``, ``[1.0, 2.0]``)."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    return repr(value) if isinstance(value, float) else str(value)


def ros_arguments(values):
    """``-p name:=value`` for each of ``values`` (a dict), in order."""
    arguments = []
    for name, value in (values or {}).items():
        arguments += ['-p', f'{name}:={ros_value(value)}']
    return arguments


def environment(domain):
    """The environment of a process on ``domain``: DDS on this machine only, unbuffered."""
    return dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
                PYTHONUNBUFFERED='1')


class NodeProcess:
    """A process started by the rig; everything it writes goes to ``log_path``."""

    def __init__(self, command, env, log_path):
        self.log_path = log_path
        self._log = open(log_path, 'w')
        self.popen = subprocess.Popen(command, cwd=ROOT, env=env, stdout=self._log,
                                      stderr=subprocess.STDOUT)

    @property
    def returncode(self):
        return self.popen.returncode

    def running(self):
        return self.popen.poll() is None

    def send_signal(self, sig):
        self.popen.send_signal(sig)

    def output(self):
        """What the process wrote so far (stdout and stderr)."""
        self._log.flush()
        return self.log_path.read_text()

    def stop(self, sig=signal.SIGTERM, timeout=60.0):
        """Send ``sig`` (None: none, it is ending by itself) if still running, wait up to
        ``timeout`` s (then SIGKILL); return (exit status, output)."""
        if sig is not None and self.running():
            self.popen.send_signal(sig)
        try:
            self.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.popen.kill()
            self.popen.wait()
        self._log.close()
        return self.popen.returncode, self.log_path.read_text()


class Rig:
    """A test's client node and executor, and the ship_sim nodes and processes it started."""

    def __init__(self, context, domain, directory):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        self.context, self.domain, self._directory = context, domain, directory
        self.env = environment(domain)
        self.executor = SingleThreadedExecutor(context=context)
        self.client = rclpy.create_node('test_client', context=context)
        self.executor.add_node(self.client)
        self._nodes, self._processes = [], []

    def node(self, *layers, **node_arguments):
        """A ShipSimNode in this process, spun by the rig: of one Config, or of the values of
        the dicts ``layers`` (a later one wins), e.g. ``rig.node(FAST, {'density': 900.0})``."""
        from ship_sim.config import Config
        from ship_sim.ros.node import ShipSimNode
        from ship_sim.ros.parameters import parameter_overrides
        if len(layers) == 1 and isinstance(layers[0], Config):
            config = layers[0]
        else:
            values = {}
            for layer in layers:
                values.update(layer or {})
            config = Config(values)
        overrides = parameter_overrides(config) + list(
            node_arguments.pop('parameter_overrides', []))
        return self.add(ShipSimNode(context=self.context, parameter_overrides=overrides,
                                    **node_arguments))

    def add(self, node):
        """Spin ``node`` with the rig's executor and destroy it after the test."""
        self.executor.add_node(node)
        self._nodes.append(node)
        return node

    def destroy(self, node):
        """Stop spinning ``node`` and destroy it now (e.g. to close what it writes)."""
        self._nodes.remove(node)
        self.executor.remove_node(node)
        node.destroy_node()

    def process(self, values=None, args=(), module='ship_sim.ros.node', script=None):
        """``python -m module --ros-args args -p name:=value ...`` (of ``values``) as a process
        on the test's domain; with ``script``, that console script of the venv instead (when it
        is installed)."""
        program = [sys.executable, '-m', module]
        if script is not None and (pathlib.Path(sys.executable).parent / script).exists():
            program = [str(pathlib.Path(sys.executable).parent / script)]
        return self.run(program + ['--ros-args'] + list(args) + ros_arguments(values))

    def run(self, command):
        """``command`` (a list) as a process on the test's domain, stopped after the test."""
        log_path = self._directory / f'process{len(self._processes)}.log'
        process = NodeProcess(command, self.env, log_path)
        self._processes.append(process)
        return process

    def spin_until(self, predicate, timeout=60.0, every=None):
        """Spin until ``predicate()`` is true or ``timeout`` wall seconds passed; return it.
        ``every`` is called before each check (a message to repeat until it is matched)."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if every is not None:
                every()
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.02)
        return bool(predicate())

    def spin_for(self, duration):
        """Spin for ``duration`` wall seconds (let what is in flight arrive)."""
        self.spin_until(lambda: False, duration)

    def call(self, client, request, timeout=30.0):
        """Call a service and wait for its answer."""
        assert client.wait_for_service(timeout_sec=timeout), client.srv_name
        future = client.call_async(request)
        assert self.spin_until(future.done, timeout), client.srv_name
        return future.result()

    def close(self):
        for process in self._processes:
            _, output = process.stop(timeout=30.0)
            print(f'--- {process.log_path.name}\n{output}')
        for node in self._nodes + [self.client]:
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()


@pytest.fixture
def rig(ros_context, ros_domain, tmp_path):
    """The test's :class:`Rig` (its client, its nodes and processes; all stopped afterwards)."""
    rig = Rig(ros_context, ros_domain, tmp_path)
    try:
        yield rig
    finally:
        rig.close()


@pytest.fixture
def ros_env(ros_domain):
    """The environment for a process of this test's own (``subprocess.run``) on its domain."""
    return environment(ros_domain)
