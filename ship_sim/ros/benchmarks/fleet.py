"""Fleet benchmark (imports rclpy): how many ship nodes one machine holds at real time.

``ship-sim bench --suite fleet`` starts ``k`` ``ship_sim_node`` processes (namespaces
``/ship1`` .. ``/shipk``, one shared sea: same ocean parameters and seed, different initial
positions), each at ``real_time_factor`` 1 with the thesis settings (20 fps x 100 sub-steps,
composition4, the mild Ochi sea on the 256 x 256 grid, default publishing: state topics every
frame, wave grid 2 Hz, hull 1 Hz), and reads the real-time factor each node achieves from its
``/diagnostics`` status (``real_time_factor``, measured by the node over each 1 s status
period).  ``k`` grows (torus: 1, 2, 4, 8, 12, 16, 20, 24, 32; cargo: 1 .. 6, 8) until the slowest
ship falls below 0.95; printed per ``k``: slowest and mean achieved RTF, and the machine's
load.  A ship "holds" real time when its RTF stays >= 0.95.  ``--quick``: fewer ``k`` and
shorter measurements.  Other processes on a shared machine lower the figures.  Each process
here computes the ocean for itself; ships composed in one process share one surface and
compute it once per frame (``ship_sim/ocean/shared.py``), which this suite does not measure.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from ship_sim.config import Config
from ship_sim.ros.benchmarks.soak import allocate_domain

THESIS = {'solver.frame_rate': 20.0, 'solver.substeps': 100, 'solver.method': 'composition4',
          'ocean.spectrum': 'ochi', 'ocean.significant_wave_height': 0.54,
          'real_time_factor': 1.0, 'status_period': 1.0,
          'control.mode': 'force',             # the thesis' model: no actuators,
          'hydrodynamics.model': 'thesis'}     # no radiation
COUNTS = {'builtin:torus': (1, 2, 4, 8, 12, 16, 20, 24, 32),
          'builtin:cargo': (1, 2, 3, 4, 5, 6, 8)}
HOLDS = 0.95


def node_command(namespace: str, values: dict) -> list:
    """``ship_sim_node`` as a process in ``namespace`` with ``values`` as ``-p`` overrides."""
    command = [sys.executable, '-m', 'ship_sim.ros.node', '--ros-args', '-r', f'__ns:={namespace}',
               '-r', '__node:=ship_sim']
    for key, value in values.items():
        if isinstance(value, (list, tuple)):
            value = '[' + ', '.join(repr(float(v)) for v in value) + ']'
        command += ['-p', f'{key}:={value}']
    return command


def _measure(mesh: str, count: int, seconds: float, domain: int) -> dict:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    processes = []
    context = Context()
    rclpy.init(context=context, domain_id=domain)
    listener = None
    try:
        reports: dict[str, list] = {}
        listener = rclpy.create_node('fleet_bench', context=context)

        def on_diagnostics(msg: DiagnosticArray) -> None:
            wall = time.monotonic()
            for status in msg.status:
                values = {kv.key: kv.value for kv in status.values}
                if 'real_time_factor' in values:
                    reports.setdefault(status.hardware_id, []).append(
                        (wall, float(values['real_time_factor'])))
        listener.create_subscription(DiagnosticArray, '/diagnostics', on_diagnostics, 100)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(listener)
        for index in range(1, count + 1):
            values = dict(THESIS, **{'ship.mesh': mesh,
                                     'ship.initial_position': [60.0 * index, 0.0, 0.0],
                                     'ship.start_at_equilibrium': True})
            processes.append(subprocess.Popen(
                node_command(f'/ship{index}', values), env=env, stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL))
        # start-up: every ship reported twice (the first period includes its start)
        end = time.monotonic() + 60.0 + 10.0 * count
        while time.monotonic() < end and (
                len(reports) < count or min(len(r) for r in reports.values()) < 3):
            executor.spin_once(timeout_sec=0.05)
        start = time.monotonic()
        load0 = os.getloadavg()[0]
        while time.monotonic() < start + seconds:
            executor.spin_once(timeout_sec=0.05)
        per_ship = []
        for hardware_id, values in reports.items():
            window = [rtf for wall, rtf in values if wall >= start + 1.0]
            if window:
                per_ship.append(sum(window) / len(window))
        return {'ships': len(per_ship), 'slowest': min(per_ship) if per_ship else 0.0,
                'mean': sum(per_ship) / len(per_ship) if per_ship else 0.0,
                'load': max(load0, os.getloadavg()[0]),
                'alive': sum(p.poll() is None for p in processes)}
    finally:
        if listener is not None:
            listener.destroy_node()
        rclpy.try_shutdown(context=context)
        for process in processes:
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def run(config: Config, args: argparse.Namespace) -> None:
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    quick = getattr(args, 'quick', False)
    seconds = 5.0 if quick else 12.0
    allocation, domain = allocate_domain()
    try:
        print(f'fleet: k ship_sim_node processes at real_time_factor 1 on {os.cpu_count()} '
              f'cores (20 fps x 100 sub-steps, mild Ochi sea 256 x 256, default publishing), '
              f'{seconds:g} s measured after start-up; a ship holds real time at RTF >= '
              f'{HOLDS:g}')
        print(f"{'hull':<15}{'ships':>6}{'reporting':>10}{'slowest RTF':>13}{'mean RTF':>10}"
              f"{'load':>7}")
        for mesh, counts in COUNTS.items():
            held = 0
            for count in counts[:3] if quick else counts:
                result = _measure(mesh, count, seconds, domain)
                print(f"{mesh:<15}{count:>6}{result['ships']:>10}{result['slowest']:>13.2f}"
                      f"{result['mean']:>10.2f}{result['load']:>7.1f}", flush=True)
                if result['ships'] == count and result['slowest'] >= HOLDS:
                    held = count
                else:
                    break
            print(f'{mesh}: {held} ship(s) held real time on this machine.', flush=True)
    finally:
        if allocation is not None:
            allocation.__exit__(None, None, None)
