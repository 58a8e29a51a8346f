"""Node benchmark (imports rclpy): the ROS 2 node at the thesis' settings, paced at real time.

For ``builtin:torus`` and ``builtin:cargo`` (20 fps x 100 sub-steps, composition4, mild Ochi
sea, default publishing: state topics every frame, wave grid 2 Hz, hull 1 Hz; the thesis' model,
and the cargo once more with the defaults for the model and its control) the node runs
at ``real_time_factor`` 1.0 in its own executor for a few wall seconds, with a subscriber on
each state topic so publishing really serialises.  Printed: achieved real-time factor, CPU use
(process CPU time / wall time, 1.0 = one core), the mean step cost per frame and the mean
publishing cost per frame (state topics, /clock, and the amortised grid and hull), plus the
cost of one wave-grid and one hull-marker message alone.  Nothing is asserted.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from ship_sim.config import Config
from ship_sim.ros.benchmarks.soak import allocate_domain
from ship_sim.ros.interfaces import message_class, qos_profile
from ship_sim.ros.node import ShipSimNode
from ship_sim.ros.parameters import parameter_overrides
from ship_sim.ros.publishing import stamp
from ship_sim.ros.topics import PUBLISHED_BY_NAME

THESIS = {
    'solver.frame_rate': 20.0, 'solver.substeps': 100, 'solver.method': 'composition4',
    'ocean.spectrum': 'ochi', 'ocean.significant_wave_height': 0.54,
    'real_time_factor': 1.0, 'publish_rate': 0.0, 'wave_height_rate': 2.0, 'hull_rate': 1.0,
    'status_period': 0.0, 'ship.mass': 0.0, 'ship.start_at_equilibrium': True,
    'control.mode': 'force',                 # the thesis' model: the PID force, no actuators,
    'hydrodynamics.model': 'thesis',         # no radiation
}

#: (label, settings) per row: both hulls in the thesis' model, and the cargo with the defaults
#: the product ships for everything the thesis does not fix (its issue 10 target: <= 0.4 core)
ROWS = (('builtin:torus', dict(THESIS, **{'ship.mesh': 'builtin:torus'})),
        ('builtin:cargo', dict(THESIS, **{'ship.mesh': 'builtin:cargo'})),
        ('defaults', {key: value for key, value in THESIS.items()
                      if key not in ('control.mode', 'hydrodynamics.model')}
         | {'ship.mesh': 'builtin:cargo'}))


def _measure(config: Config, seconds: float, domain: int) -> dict:
    context = Context()
    rclpy.init(context=context, domain_id=domain)
    node = listener = None
    try:
        node = ShipSimNode(context=context, parameter_overrides=parameter_overrides(config))
        listener = rclpy.create_node('bench_listener', context=context)
        received = {'n': 0}

        def count(msg) -> None:
            received['n'] += 1
        for name in ('pose', 'twist', 'odom', 'wrench', 'wave_height'):
            topic = PUBLISHED_BY_NAME[name]
            listener.create_subscription(message_class(topic.type), name, count,
                                         qos_profile(topic.qos))
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        executor.add_node(listener)
        end = time.monotonic() + 1.0  # warm-up: discovery, first frames
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        totals0 = dataclasses.replace(node.statistics)
        sim0, wall0, cpu0 = node.simulation.state.time, time.monotonic(), time.process_time()
        end = wall0 + seconds
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.05)
        wall = time.monotonic() - wall0
        cpu = time.process_time() - cpu0
        totals = node.statistics
        frames = totals.frames - totals0.frames
        result = {
            'rtf': (node.simulation.state.time - sim0) / wall,
            'cpu': cpu / wall,
            'step_ms': 1e3 * (totals.step_seconds - totals0.step_seconds) / max(frames, 1),
            'step_cpu_ms': 1e3 * (totals.step_cpu_seconds - totals0.step_cpu_seconds)
            / max(frames, 1),
            'publish_ms': 1e3 * (totals.publish_seconds - totals0.publish_seconds)
            / max(frames, 1),
            'frames': frames, 'received': received['n'],
        }
        now = node.simulation.state.time
        publishing = node.publishing
        started = time.perf_counter()
        for _ in range(5):
            publishing.wave_height(now, stamp(now), node.config)
        result['grid_ms'] = 1e3 * (time.perf_counter() - started) / 5
        started = time.perf_counter()
        for _ in range(5):
            publishing.hull(stamp(now), node.config)
        result['hull_ms'] = 1e3 * (time.perf_counter() - started) / 5
        started = time.perf_counter()
        for _ in range(100):
            publishing.state(node.simulation.state, stamp(now), node.config)
        result['state_ms'] = 1e3 * (time.perf_counter() - started) / 100
        result['triangles'] = len(node.simulation.hull.faces)
        return result
    finally:
        for item in (listener, node):
            if item is not None:
                item.destroy_node()
        rclpy.try_shutdown(context=context)


def run(config: Config, args: argparse.Namespace) -> None:
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    seconds = 3.0 if getattr(args, 'quick', False) else 10.0
    allocation, domain = allocate_domain()
    try:
        print(f'node at real_time_factor 1.0, {seconds:g} s wall each (20 fps x 100 substeps, '
              'composition4, mild Ochi sea, default publishing):')
        print(f"{'hull':<15}{'triangles':>10}{'RTF':>7}{'CPU':>7}{'CPU/sim':>8}{'step ms':>9}"
              f"{'step CPU':>9}{'pub ms':>8}{'state ms':>9}{'grid ms':>9}{'hull ms':>9}")
        for mesh, values in ROWS:
            result = _measure(config.replace(values), seconds, domain)
            print(f"{mesh:<15}{result['triangles']:>10}{result['rtf']:>7.2f}"
                  f"{result['cpu']:>7.2f}{result['cpu'] / max(result['rtf'], 1e-9):>8.2f}"
                  f"{result['step_ms']:>9.2f}{result['step_cpu_ms']:>9.2f}"
                  f"{result['publish_ms']:>8.3f}"
                  f"{result['state_ms']:>9.3f}{result['grid_ms']:>9.2f}"
                  f"{result['hull_ms']:>9.2f}", flush=True)
        print("'defaults': the cargo with the product's defaults for the model and its "
              'control (hydrodynamics.model linear, control.mode auto), the rest as above; '
              'RTF = simulated s per wall s; CPU = process CPU s per wall s (1.0 = one core); '
              'CPU/sim = CPU s per simulated s (> 1: one idle core cannot hold real time); '
              'step = one compiled frame (wall, and CPU of this thread); pub = all publishing '
              'per frame (amortised); '
              'state = pose+twist+odom+wrench once; grid = one 32FC1 wave_height; hull = one '
              'marker.')
    finally:
        if allocation is not None:
            allocation.__exit__(None, None, None)
