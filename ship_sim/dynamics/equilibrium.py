"""Calm-water equilibrium by any of the thesis' methods (thesis §3.5), simulated ones included.

Entry point (``ship-sim hydrostatics --method`` and the thesis' experiments use it)::

    find_equilibrium(config_or_hull, hull=None, *, method='direct', force_method=None,
                     density=None, gravity=None, sea_level=None, position=None, yaw=None,
                     **method_options) -> EquilibriumReport

The arguments are those of :func:`ship_sim.hull.equilibrium.solve_equilibrium`, plus
``method``:

``'direct'``
    :func:`~ship_sim.hull.equilibrium.solve_equilibrium`: root-find heave, roll and pitch so
    that the pressure force balances gravity and its moment about the centre of mass vanishes.
``'half_period'`` (thesis §3.5, method 1)
    Run the undamped :class:`~ship_sim.dynamics.simulation.Simulation` in calm water from the
    configured initial state and average the COM height over the frames from the start (a
    turning point: it starts at rest) to the next turning point.
``'damping'`` (thesis §3.5, method 2)
    PID with kp = ki = 0, target velocity 0 and a large kd, plus angular damping, until the
    body rests; the final pose.

The report quantities are always evaluated with the exact clipped integrals at the pose
(:func:`~ship_sim.hull.equilibrium.hydrostatic_report`).
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.hull.equilibrium import (environment, EquilibriumReport, hydrostatic_report,
                                       solve_equilibrium)

METHODS = ('direct', 'half_period', 'damping')


def find_equilibrium(config_or_hull, hull=None, *, method: str = 'direct',
                     force_method: Optional[str] = None, density: Optional[float] = None,
                     gravity: Optional[float] = None, sea_level: Optional[float] = None,
                     position=None, yaw: Optional[float] = None,
                     **method_options) -> EquilibriumReport:
    """Calm-water equilibrium of a hull (see the module docstring for the arguments)."""
    if method not in METHODS:
        raise ParameterError(f"equilibrium method expects one of {', '.join(METHODS)}, got "
                             f'{method!r}.')
    if method == 'direct':
        if method_options:
            raise ParameterError(f'the direct equilibrium takes no options, got '
                                 f"{', '.join(sorted(method_options))}.")
        return solve_equilibrium(config_or_hull, hull, force_method=force_method,
                                 density=density, gravity=gravity, sea_level=sea_level,
                                 position=position, yaw=yaw)
    config, hull, density, gravity, sea_level, _, _, force_method = environment(
        config_or_hull, hull, density, gravity, sea_level, position, yaw, force_method)
    if config is None:
        config = Config()
    return _simulated(method, config, hull, density, gravity, sea_level, force_method,
                      **method_options)


def _calm_config(config: Config, density, gravity, sea_level, force_method) -> Config:
    return config.replace({
        'ocean.spectrum': 'flat', 'ocean.significant_wave_height': 0.0,
        'density': density, 'gravity': gravity, 'ocean.sea_level': sea_level,
        'hydrostatics.method': force_method, 'ship.start_at_equilibrium': False,
        'control.mode': 'force',       # the free hull: no thrust, resistance or wind,
        'hydrodynamics.model': 'thesis'})   # and no radiation memory left to settle


def _simulated(method, config, hull, density, gravity, sea_level, force_method,
               max_time: float = 120.0, **options) -> EquilibriumReport:
    if method == 'half_period':
        if options:
            raise ParameterError(f'the half_period equilibrium takes only max_time, got '
                                 f"{', '.join(sorted(options))}.")
        sim = Simulation(_calm_config(config, density, gravity, sea_level, force_method),
                         hull=hull)
        return _half_period(sim, hull, density, gravity, sea_level, force_method, max_time)
    return _damped(config, hull, density, gravity, sea_level, force_method, max_time,
                   **options)


def _half_period(sim, hull, density, gravity, sea_level, force_method, max_time):
    """Thesis §3.5 method 1: mean COM height between two turning points of the free bob.

    The frames are joined by a cubic Hermite curve through (z, v_z); the turning points are
    the zeros of v_z on it and the mean is its integral over them divided by the duration
    (the thesis' plain mean of the frames, both ends included, is kept in
    ``details['frame_mean']``: it carries an end-sample bias of order amplitude / frames).
    """
    state = sim.state
    times = [float(state.time)]
    heights = [float(state.position[2])]
    speeds = [float(state.velocity[2])]
    position = np.asarray(state.position, float)
    orientation = np.asarray(state.orientation, float)
    limit = int(math.ceil(max_time * sim.config['solver.frame_rate']))
    turns = [0] if speeds[0] == 0.0 else []     # frame indices just after a turning point
    direction = 0.0
    while len(turns) < 2:
        if len(times) > limit:
            raise ShipSimError(f'the half-period equilibrium saw no two turning points within '
                               f'{max_time:g} s of simulated time.')
        state = sim.step(1)
        if not np.any(state.force):     # no wet triangle: a jump or a fall, not a bob
            raise ShipSimError(
                f'the half-period equilibrium needs the hull in the water for its whole bob, '
                f"but from 'ship.initial_position' z = {position[2]:g} m it was out of the "
                f'water at t = {float(state.time):g} s; start nearer rest or use the direct '
                f'or damping method.')
        times.append(float(state.time))
        heights.append(float(state.position[2]))
        speeds.append(float(state.velocity[2]))
        if speeds[-1] == 0.0:
            continue
        sign = math.copysign(1.0, speeds[-1])
        if direction != 0.0 and sign != direction:
            turns.append(len(times) - 1)
        direction = sign
    t = np.array(times)
    curve = CubicHermiteSpline(t, np.array(heights), np.array(speeds))
    slope = curve.derivative()
    ends = []
    for index in turns[:2]:
        if index == 0:
            ends.append(t[0])
            continue
        roots = slope.roots(extrapolate=False)
        inside = roots[(roots >= t[index - 1]) & (roots <= t[index])]
        ends.append(float(inside[0]) if inside.size else 0.5 * (t[index - 1] + t[index]))
    start, stop = ends
    z_mean = float(curve.integrate(start, stop) / (stop - start))
    first, last = turns[0], turns[1]
    frame_mean = float(np.mean(heights[max(first - 1, 0):last + 1]))
    details = {'frames': len(times) - 1, 'turning_times': (start, stop),
               'frame_mean': frame_mean,
               'amplitude': 0.5 * (max(heights[first:last + 1]) - min(heights[first:last + 1]))}
    return hydrostatic_report(hull, [position[0], position[1], z_mean], orientation, density,
                              gravity, sea_level, 'half_period', force_method, details)


def _damped(config, hull, density, gravity, sea_level, force_method, max_time,
            kd: Optional[float] = None, angular: Optional[float] = None,
            tolerance: float = 1e-7) -> EquilibriumReport:
    """Thesis §3.5 method 2: kp = ki = 0, target velocity 0, large kd, angular damping."""
    estimate = solve_equilibrium(hull, density=density, gravity=gravity, sea_level=sea_level,
                                 force_method='clipped')
    omega3 = 2 * math.pi / estimate.heave_period
    steps = config['solver.frame_rate'] * config['solver.substeps']   # solver steps per s
    if kd is None:
        kd = 2.0 * omega3                        # critical heave damping, per kg (1/s)
    if angular is None:
        # omega decays at rate angular * steps (1/s): critical for the slowest of roll and
        # pitch, so both settle at that rate.
        periods = [p for p in (estimate.roll_period, estimate.pitch_period) if p > 0]
        omega = 2 * math.pi / max(periods) if periods else omega3
        angular = min(0.5, 2.0 * omega / steps)
    calm = _calm_config(config, density, gravity, sea_level, force_method).replace({
        'pid.enabled': True, 'pid.kp': 0.0, 'pid.ki': 0.0, 'pid.kd': kd,
        'pid.mass_normalized': True, 'pid.target_velocity': (0.0, 0.0, 0.0),
        'pid.trajectory_times': (), 'pid.trajectory_positions': (),
        'damping.angular': angular})
    sim = Simulation(calm, hull=hull)
    rate = sim.config['solver.frame_rate']
    limit = int(math.ceil(max_time * rate))
    chunk = max(1, int(rate))
    frames = 0
    while True:
        state = sim.step(chunk)
        frames += chunk
        speed = float(np.linalg.norm(state.velocity))
        spin = float(np.linalg.norm(state.angular_velocity))
        if speed < tolerance and spin < tolerance:
            break
        if frames >= limit:
            raise ShipSimError(f'the damped equilibrium did not come to rest within '
                               f'{max_time:g} s (speed {speed:.3g} m/s, spin '
                               f'{spin:.3g} rad/s).')
    details = {'frames': frames, 'kd': kd, 'angular': angular}
    return hydrostatic_report(hull, state.position, state.orientation, density, gravity,
                              sea_level, 'damping', force_method, details)
