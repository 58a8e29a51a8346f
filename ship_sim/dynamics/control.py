"""PID controller, heading controller, damping and keyframe targets (thesis §2.5, §3.4, §4.3).

Plain functions of numbers, shared by the compiled kernel (``keyframe_target`` and
``wrap_angle`` are numba functions, callable from Python too), the node and the tests.

- PID (2.24): ``F = kp e + ki int e dt + kd de/dt`` with ``e = p_target - p_cm`` and
  ``de/dt = v_target - v_cm``, per world axis, on the centre of mass only (no torque).
  ``pid.mass_normalized`` multiplies the gains by the mass (gains become accelerations per
  error).  Anti-windup clamps each axis of the integral to ``+-pid.integral_limit``.
- Heading: a yaw torque ``kp e_psi + ki int e_psi dt - kd omega_z`` about world z, ``e_psi`` the
  wrapped yaw error.  With ``pid.mass_normalized`` its gains are multiplied by the body's yaw
  moment of inertia (angular accelerations per error).
- Keyframe trajectory (thesis §3.4): target position linear between keyframes, held before the
  first and after the last; its target velocity is the segment slope (the derivative of the
  target, so ``de/dt`` is the derivative of the error as 2.24 asks).
- Damping: ``damping.linear`` c (1/s) adds ``-c M v`` (v decays as exp(-c t)); the thesis'
  angular damping removes the fraction ``damping.angular`` of omega per solver step.  The
  kernel applies both (and the velocity part of the PID) as exact exponential flows split
  symmetrically around each kick, which keeps the composed solver's order.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence

from numba import njit
import numpy as np

from ship_sim.config import Config


@njit(cache=True)
def wrap_angle(angle: float) -> float:
    """Angle wrapped to [-pi, pi), rad."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def keyframe_target(times: np.ndarray, positions: np.ndarray, t: float,
                    out_position: np.ndarray, out_velocity: np.ndarray) -> None:
    """Write the keyframe target position (m) and its slope (m/s) at time ``t`` (s).

    ``times`` (K,) strictly increasing, ``positions`` (K, 3).  Linear in between, held (zero
    slope) before the first and after the last keyframe.
    """
    k = times.shape[0]
    if t <= times[0]:
        for i in range(3):
            out_position[i] = positions[0, i]
            out_velocity[i] = 0.0
        return
    if t >= times[k - 1]:
        for i in range(3):
            out_position[i] = positions[k - 1, i]
            out_velocity[i] = 0.0
        return
    lo = 0
    hi = k - 1
    while hi - lo > 1:          # bisection: times[lo] <= t < times[hi]
        mid = (lo + hi) // 2
        if times[mid] <= t:
            lo = mid
        else:
            hi = mid
    span = times[hi] - times[lo]
    s = (t - times[lo]) / span
    for i in range(3):
        slope = (positions[hi, i] - positions[lo, i]) / span
        out_position[i] = positions[lo, i] + s * (positions[hi, i] - positions[lo, i])
        out_velocity[i] = slope


def trajectory_target(times: Sequence[float], positions: Sequence[float], t: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Target position (m) and velocity (m/s) of a keyframe trajectory at ``t`` (s).

    ``positions`` flat (x y z per keyframe, as ``pid.trajectory_positions``) or (K, 3).
    """
    times_arr = np.ascontiguousarray(times, dtype=np.float64)
    pos_arr = np.ascontiguousarray(positions, dtype=np.float64).reshape(-1, 3)
    position = np.empty(3)
    velocity = np.empty(3)
    keyframe_target(times_arr, pos_arr, float(t), position, velocity)
    return position, velocity


def pid_force(kp, ki, kd, error, integral, error_rate) -> np.ndarray:
    """PID force (2.24), N: ``kp e + ki int e + kd de/dt`` per axis (all (3,) arrays)."""
    return (np.asarray(kp, float) * np.asarray(error, float)
            + np.asarray(ki, float) * np.asarray(integral, float)
            + np.asarray(kd, float) * np.asarray(error_rate, float))


def clamp_integral(integral, limit: float) -> np.ndarray:
    """Anti-windup: each axis of the error integral clamped to +-limit (0 = no limit), m s."""
    integral = np.asarray(integral, float)
    return integral if limit <= 0.0 else np.clip(integral, -limit, limit)


def heading_torque(kp: float, ki: float, kd: float, target_yaw: float, yaw: float,
                   integral: float, yaw_rate: float) -> float:
    """Yaw torque about world z, N m: ``kp e + ki int e - kd yaw_rate``, e wrapped."""
    return kp * wrap_angle(target_yaw - yaw) + ki * integral - kd * yaw_rate


def angular_damping_factor(fraction: float, steps: float) -> float:
    """Factor on omega after ``steps`` solver steps removing ``fraction`` each: (1 - c)^steps."""
    if fraction >= 1.0:
        return 0.0 if steps > 0 else math.inf
    return (1.0 - fraction) ** steps


@dataclass(frozen=True)
class Targets:
    """Live overrides of the configured PID targets (``None`` = use the configuration)."""

    position: Optional[tuple] = None
    velocity: Optional[tuple] = None
    yaw: Optional[float] = None


@dataclass(frozen=True)
class ControlSettings:
    """Everything the kernel needs from ``pid.*`` and ``damping.*``, gains already scaled."""

    kp: np.ndarray                 # (3,) N/m
    ki: np.ndarray                 # (3,) N/(m s)
    kd: np.ndarray                 # (3,) N s/m
    target_position: np.ndarray    # (3,) m (fixed target)
    target_velocity: np.ndarray    # (3,) m/s
    integral_limit: float          # m s, 0 = none
    trajectory_times: np.ndarray   # (K,) s, K = 0: no trajectory
    trajectory_positions: np.ndarray  # (K, 3) m
    heading_kp: float              # N m/rad
    heading_ki: float              # N m/(rad s)
    heading_kd: float              # N m s/rad
    heading_target: float          # rad
    angular_damping: float         # fraction of omega per solver step
    linear_damping: float          # 1/s
    use_trajectory: bool
    fixed_velocity: bool           # the target velocity was set explicitly (set_target)


def control_settings(config: Config, mass: float, yaw_inertia: float,
                     targets: Targets = Targets()) -> ControlSettings:
    """Gains and targets from the configuration (+ live overrides), as the kernel uses them.

    ``mass`` kg and ``yaw_inertia`` kg m^2 scale the gains when ``pid.mass_normalized``.
    A disabled PID / heading controller has zero gains.
    """
    scale = mass if config['pid.mass_normalized'] else 1.0
    on = 1.0 if config['pid.enabled'] else 0.0
    heading_scale = (yaw_inertia if config['pid.mass_normalized'] else 1.0) * (
        1.0 if config['pid.heading.enabled'] else 0.0)
    times = np.array(config['pid.trajectory_times'], dtype=np.float64)
    positions = np.array(config['pid.trajectory_positions'], dtype=np.float64).reshape(-1, 3)
    use_trajectory = times.size > 0 and targets.position is None
    if not use_trajectory:
        times = np.zeros(1)
        positions = np.zeros((1, 3))
    position = config['pid.target_position'] if targets.position is None else targets.position
    velocity = config['pid.target_velocity'] if targets.velocity is None else targets.velocity
    yaw = config['pid.heading.target'] if targets.yaw is None else targets.yaw
    return ControlSettings(
        kp=np.array(config['pid.kp']) * scale * on,
        ki=np.array(config['pid.ki']) * scale * on,
        kd=np.array(config['pid.kd']) * scale * on,
        target_position=np.array(position, dtype=float),
        target_velocity=np.array(velocity, dtype=float),
        integral_limit=float(config['pid.integral_limit']),
        trajectory_times=np.ascontiguousarray(times),
        trajectory_positions=np.ascontiguousarray(positions),
        heading_kp=config['pid.heading.kp'] * heading_scale,
        heading_ki=config['pid.heading.ki'] * heading_scale,
        heading_kd=config['pid.heading.kd'] * heading_scale,
        heading_target=float(yaw),
        angular_damping=float(config['damping.angular']),
        linear_damping=float(config['damping.linear']),
        use_trajectory=bool(use_trajectory),
        fixed_velocity=targets.velocity is not None,
    )
