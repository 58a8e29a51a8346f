"""Soak and flood: hours of simulated time through the node, and a 1 kHz flood of targets.

``ship-sim bench --suite soak`` (``--quick``: 10 simulated minutes instead of 2 hours, 5 s
flood phases instead of 15 s).

Soak
    ``builtin:torus`` on calm water (so the mechanical energy is a constant of the motion),
    undamped, started with its centre of mass at the sea level (far below its equilibrium)
    and rolled 0.2 rad, pitched 0.1 rad, clipped waterline forces,
    composition4 with 10 sub-steps per frame (h = 5 ms: 144,000 frames of 2 h simulated
    time take ~2-3 minutes here), driven through a :class:`~ship_sim.ros.node.ShipSimNode` at
    ``real_time_factor`` 0 (as fast as possible) with a listener on ``pose`` and ``/clock``
    in the same executor.  Printed every 10 %: simulated time, frames per wall second, poses and
    clocks the listener received per wall second (it shares the executor with the node and
    its depth-10 queue, so it sees a steady fraction of the frames), resident memory (VmRSS)
    and its growth since the first checkpoint, the orthonormality error, the energy drift;
    the orthonormality error is ``max |R^T R - I|`` of the solver's own quaternion and the
    relative energy drift is ``|E(t) - E(0)| / (E(0) - E_eq)`` (E_eq: the calm-water
    equilibrium, so the ratio is the drift over the energy of the motion).

Flood
    The thesis torus (20 fps x 100 sub-steps, mild Ochi sea, PID on), at full speed and at
    ``real_time_factor`` 1: achieved real-time factor for 15 s without, then with a second
    process publishing ``target_pose`` at 1 kHz (every other message NaN, so both the
    rejection and the acceptance paths run).  Printed: RTF with/without, messages sent,
    rejected, and the node's CPU share.

The measures (:func:`rss_mb`, :func:`orthonormality_error`, :func:`mechanical_energy`,
:func:`equilibrium_energy`) and :func:`allocate_domain` need no ROS: rclpy, the message
packages and the node are imported by the functions that start nodes, so this module imports
where ROS is not installed (the short soak in ``test/ros/test_soak.py`` uses the measures on a
bare Simulation).
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import subprocess
import sys
import time
from typing import Any, Optional

import numpy as np

from ship_sim.config import Config
from ship_sim.dynamics import kernel
from ship_sim.dynamics.equilibrium import find_equilibrium
from ship_sim.geometry import rotation
from ship_sim.hull.hydrostatics import hull_hydrostatics

SOAK = {'ship.mesh': 'builtin:torus', 'ocean.spectrum': 'flat',
        'ocean.significant_wave_height': 0.0, 'hydrostatics.method': 'clipped',
        'solver.method': 'composition4', 'solver.substeps': 10, 'damping.angular': 0.0,
        'damping.linear': 0.0, 'pid.enabled': False, 'control.mode': 'force',
        'hydrodynamics.model': 'thesis',
        'ship.initial_position': [0.0, 0.0, 0.0],
        'ship.initial_orientation': [0.2, 0.1, 0.0], 'real_time_factor': 0.0,
        'publish_rate': 0.0, 'wave_height_rate': 0.0, 'hull_rate': 0.0, 'status_period': 0.0}
FLOOD = {'ship.mesh': 'builtin:torus', 'solver.frame_rate': 20.0, 'solver.substeps': 100,
         'solver.method': 'composition4', 'ocean.spectrum': 'ochi',
         'ocean.significant_wave_height': 0.54, 'pid.enabled': True,
         'pid.mass_normalized': True, 'pid.kp': [0.5, 0.5, 0.0], 'pid.kd': [1.0, 1.0, 0.0],
         'status_period': 0.0, 'wave_height_rate': 2.0, 'hull_rate': 1.0}
FLOOD_RATE = 1000.0  # Hz


# ------------------------------------------------------------------------------ measures
def rss_mb() -> float:
    """Resident set size of this process now (VmRSS), MB."""
    with open('/proc/self/status', encoding='ascii') as status:
        for line in status:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    return math.nan


def orthonormality_error(sim: Any) -> float:
    """``max |R^T R - I|`` of the rotation built from the solver's raw (kernel) quaternion."""
    raw = sim.kernel_inputs()['state'][kernel.S_QUAT:kernel.S_QUAT + 4]
    rot = rotation.rotation_matrix(raw)
    return float(np.max(np.abs(rot.T @ rot - np.eye(3))))


def mechanical_energy(sim: Any, position: Optional[np.ndarray] = None,
                      orientation: Optional[np.ndarray] = None, at_rest: bool = False) -> float:
    """Kinetic + gravity + hydrostatic potential energy on calm water, J.

    ``E = m v^2 / 2 + omega . L / 2 + m g z_G + rho g V_sub (sea_level - z_B)``: the last term
    is the potential of the pressure force (its derivative along a heave is ``-rho g V_sub``,
    the buoyancy); ``V_sub`` and the centre of buoyancy ``z_B`` come from the numpy reference
    :func:`ship_sim.hull.hydrostatics.hull_hydrostatics` (waterline clipping, exact in calm water).
    """
    state, hull, cfg = sim.state, sim.hull, sim.config
    position = state.position if position is None else np.asarray(position, float)
    orientation = state.orientation if orientation is None else orientation
    rho, g, sea = cfg['density'], cfg['gravity'], cfg['ocean.sea_level']
    result = hull_hydrostatics(hull, position, orientation, sea, rho, g, 'clipped')
    potential = hull.total_mass * g * position[2]
    if result.submerged_volume > 0.0:
        potential += rho * g * result.submerged_volume * (sea - result.center_of_buoyancy[2])
    if at_rest:
        return float(potential)
    kinetic = 0.5 * hull.total_mass * float(state.velocity @ state.velocity) + 0.5 * float(
        state.angular_velocity @ state.angular_momentum)
    return float(kinetic + potential)


def equilibrium_energy(sim: Any) -> float:
    """:func:`mechanical_energy` of the hull at its calm-water equilibrium, J."""
    report = find_equilibrium(sim.config, sim.hull, method='direct')
    return mechanical_energy(sim, report.position, report.orientation, at_rest=True)


# ------------------------------------------------------------------------------ ROS helpers
def allocate_domain() -> tuple[Any, int]:
    """(allocation to release with ``__exit__``, or None; a ROS_DOMAIN_ID to use).

    ``domain_coordinator`` hands out a domain no other process on this machine uses; a ROS
    install without it (imported when asked) falls back to the environment's domain.
    """
    try:
        import domain_coordinator
    except ImportError:
        return None, int(os.environ.get('ROS_DOMAIN_ID', '0'))
    allocation = domain_coordinator.domain_id()
    return allocation, allocation.__enter__()


def _soak(config: Config, frames: int, domain: int) -> None:
    # ROS loads here, when the suite runs (the measures above import without it).
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from ship_sim.ros.interfaces import message_class, qos_profile
    from ship_sim.ros.node import ShipSimNode
    from ship_sim.ros.parameters import parameter_overrides
    from ship_sim.ros.topics import PUBLISHED_BY_NAME

    context = Context()
    rclpy.init(context=context, domain_id=domain)
    node = listener = None
    try:
        node = ShipSimNode(context=context, parameter_overrides=parameter_overrides(config))
        sim = node.simulation
        e0 = mechanical_energy(sim)
        e_eq = equilibrium_energy(sim)
        listener = rclpy.create_node('soak_listener', context=context)
        counts = {'pose': 0, 'clock': 0}

        def on_pose(msg) -> None:
            counts['pose'] += 1

        def on_clock(msg) -> None:
            counts['clock'] += 1
        for name, callback in (('pose', on_pose), ('/clock', on_clock)):
            topic = PUBLISHED_BY_NAME[name]
            listener.create_subscription(message_class(topic.type), name, callback,
                                         qos_profile(topic.qos))
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        executor.add_node(listener)
        frame_rate = config['solver.frame_rate']
        print(f"soak: builtin:torus, calm water, undamped, {config['solver.method']} x "
              f"{config['solver.substeps']} sub-steps (h = "
              f"{1e3 / frame_rate / config['solver.substeps']:g} ms), clipped forces, "
              f'{frames} frames = {frames / frame_rate / 3600:g} h simulated, node at full '
              'speed + a pose//clock listener in the same executor')
        print(f"{'sim time':>10}{'frames/s':>10}{'poses/s':>10}{'clocks/s':>10}"
              f"{'RSS MB':>9}{'growth MB':>11}{'orth err':>11}{'dE/E_motion':>13}")
        wall0 = time.monotonic()
        rss0 = None
        last = (wall0, sim.state.frame, 0, 0)
        checkpoints = [int(frames * k / 10) for k in range(1, 11)]
        while sim.state.frame < frames:
            executor.spin_once(timeout_sec=0.01)
            if sim.state.frame >= checkpoints[0]:
                checkpoints.pop(0)
                now = time.monotonic()
                dframes = sim.state.frame - last[1]
                rss = rss_mb()
                rss0 = rss if rss0 is None else rss0
                drift = abs(mechanical_energy(sim) - e0) / (e0 - e_eq)
                print(f'{sim.state.time / 3600:>8.3f} h{dframes / (now - last[0]):>10.0f}'
                      f"{(counts['pose'] - last[2]) / (now - last[0]):>10.0f}"
                      f"{(counts['clock'] - last[3]) / (now - last[0]):>10.0f}{rss:>9.1f}"
                      f'{rss - rss0:>11.2f}{orthonormality_error(sim):>11.2e}{drift:>13.2e}',
                      flush=True)
                last = (now, sim.state.frame, counts['pose'], counts['clock'])
                if not checkpoints:
                    break
        wall = time.monotonic() - wall0
        print(f'soak: {sim.state.frame} frames in {wall:.0f} s wall ({sim.state.frame / wall:.0f} '
              f'frames/s, real-time factor {sim.state.time / wall:.0f}); energy of the motion '
              f'E(0) - E_eq = {e0 - e_eq:.1f} J; RSS growth after the first 10 % '
              f'{rss_mb() - rss0:.2f} MB; instabilities: '
              f"{'none' if node.instability is None and not node.paused else 'yes'}.")
    finally:
        for item in (listener, node):
            if item is not None:
                item.destroy_node()
        rclpy.try_shutdown(context=context)


def _flood_process(domain: int, seconds: float, rate: float) -> subprocess.Popen:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    env.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return subprocess.Popen([sys.executable, '-m', 'ship_sim.ros.benchmarks.soak', 'flood',
                             str(domain), str(seconds), str(rate)], env=env,
                            stdout=subprocess.PIPE, text=True)


def flood(domain: int, seconds: float, rate: float) -> int:
    """Publish ``target_pose`` at ``rate`` Hz for ``seconds`` (every other one NaN)."""
    # ROS loads here, when the flooder process runs.
    import rclpy
    from rclpy.context import Context
    from geometry_msgs.msg import PoseStamped

    from ship_sim.ros.interfaces import qos_profile
    from ship_sim.ros.topics import SUBSCRIBED_BY_NAME

    context = Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node('target_flood', context=context)
    try:
        publisher = node.create_publisher(
            PoseStamped, 'target_pose', qos_profile(SUBSCRIBED_BY_NAME['target_pose'].qos))
        end = time.monotonic() + 10.0
        while publisher.get_subscription_count() == 0 and time.monotonic() < end:
            time.sleep(0.01)
        sent = 0
        start = time.monotonic()
        period = 1.0 / rate

        def report(*_: Any) -> None:
            print(f'{sent} {time.monotonic() - start:.3f}', flush=True)
            os._exit(0)
        signal.signal(signal.SIGTERM, report)
        while time.monotonic() - start < seconds:
            msg = PoseStamped()
            msg.header.frame_id = 'world'
            msg.pose.position.x = math.nan if sent % 2 else 5.0 * math.sin(0.01 * sent)
            msg.pose.orientation.w = 1.0
            publisher.publish(msg)
            sent += 1
            delay = start + sent * period - time.monotonic()
            if delay > 0.0:
                time.sleep(delay)
        report()
        return sent
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def _flood(config: Config, seconds: float, domain: int) -> None:
    # ROS loads here, when the suite runs.
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from ship_sim.ros.node import ShipSimNode
    from ship_sim.ros.parameters import parameter_overrides

    print(f'flood: thesis torus (20 fps x 100 sub-steps, mild Ochi sea, PID on), {seconds:g} s '
          f'per phase; a second process publishes target_pose at {FLOOD_RATE:g} Hz (every '
          'other one NaN)')
    print(f"{'target RTF':>11}{'RTF quiet':>11}{'RTF flood':>11}{'CPU quiet':>11}"
          f"{'CPU flood':>11}{'sent Hz':>9}{'handled Hz':>11}{'rejected':>10}")
    for target in (0.0, 1.0):
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        node = None
        try:
            values = dict(FLOOD, real_time_factor=target)
            node = ShipSimNode(context=context,
                               parameter_overrides=parameter_overrides(config.replace(values)))
            executor = SingleThreadedExecutor(context=context)
            executor.add_node(node)

            def phase(process: Optional[subprocess.Popen]) -> tuple[float, float]:
                if process is not None:  # wait until it is connected and sending
                    end = time.monotonic() + 15.0
                    while node.statistics.rejected_targets == 0 and time.monotonic() < end:
                        executor.spin_once(timeout_sec=0.01)
                sim0, wall0, cpu0 = node.simulation.state.time, time.monotonic(), \
                    time.process_time()
                end = wall0 + seconds
                while time.monotonic() < end:
                    executor.spin_once(timeout_sec=0.01)
                wall = time.monotonic() - wall0
                return ((node.simulation.state.time - sim0) / wall,
                        (time.process_time() - cpu0) / wall)
            end = time.monotonic() + 1.0
            while time.monotonic() < end:  # warm-up
                executor.spin_once(timeout_sec=0.01)
            quiet, cpu_quiet = phase(None)
            process = _flood_process(domain, seconds + 20.0, FLOOD_RATE)
            try:
                rejected0 = node.statistics.rejected_targets
                loud, cpu_loud = phase(process)
                rejected = node.statistics.rejected_targets - rejected0
            finally:
                process.terminate()
                out, _ = process.communicate(timeout=30)
            sent, elapsed = (float(v) for v in (out.split() or ['nan', 'nan'])[:2])
            label = 'max' if target == 0.0 else f'{target:g}'
            print(f'{label:>11}{quiet:>11.2f}{loud:>11.2f}{cpu_quiet:>11.2f}{cpu_loud:>11.2f}'
                  f'{sent / elapsed:>9.0f}{2.0 * rejected / seconds:>11.0f}{rejected:>10}',
                  flush=True)
        finally:
            if node is not None:
                node.destroy_node()
            rclpy.try_shutdown(context=context)
    print('RTF = simulated s per wall s; CPU = this process (node + executor) CPU s per wall s; '
          'sent = the publish rate of the flooder; handled = messages the node took from DDS per '
          'second (2 x rejected: every other one is NaN; best-effort depth 10, so a node busy '
          'stepping drops the excess, it never queues it).')


def run(config: Config, args: argparse.Namespace) -> None:
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    quick = getattr(args, 'quick', False)
    hours = 10.0 / 60.0 if quick else 2.0
    allocation, domain = allocate_domain()
    try:
        soak_config = config.replace(SOAK)
        _soak(soak_config, int(round(hours * 3600 * soak_config['solver.frame_rate'])), domain)
        _flood(config, 5.0 if quick else 15.0, domain)
    finally:
        if allocation is not None:
            allocation.__exit__(None, None, None)


if __name__ == '__main__':
    if len(sys.argv) == 5 and sys.argv[1] == 'flood':
        flood(int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]))
    else:
        sys.exit('usage: python -m ship_sim.ros.benchmarks.soak flood DOMAIN SECONDS RATE_HZ')
