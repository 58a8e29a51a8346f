"""A simulated IMU at a mount point on the hull (no ROS here).

The IMU's axes are the body axes (x bow, y port, z up; its frame ``imu.frame_id`` is the body
frame moved to the mount point).  Per sample it reports

- the orientation body -> world (the simulation's, exact);
- the angular velocity in body axes, ``R^T omega`` + bias + white noise;
- the specific force in body axes (what an accelerometer measures, gravity included):
  ``f = R^T (a_cm + alpha x r + omega x (omega x r) - g)`` + bias + white noise, with
  ``g = (0, 0, -gravity)`` (world, ENU) and ``r = R (mount - centre of mass)`` the lever arm.

``a_cm`` and ``alpha`` are the mean accelerations over the last frame, the change of the
simulated velocity and angular velocity between two consecutive frames divided by the frame
interval: exactly what the solver did over that frame.  ``omega`` is the frame-end angular
velocity.  At rest on calm water the IMU reads ``+gravity`` on body z.

Noise per axis (:mod:`ship_sim.sensors.noise`): white noise of standard deviation
``density * sqrt(rate)`` and a bias that walks by ``bias_random_walk * sqrt(1 / rate)`` each
sample, both from one seeded generator (same seed, same samples).  The reported covariances
are the white-noise variances (diagonal); the orientation is exact (covariance zero).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from ship_sim.geometry import rotation
from ship_sim.sensors.noise import random_walk_step, white_sigma


@dataclass(frozen=True)
class ImuSettings:
    """What an IMU is: where it sits, how fast it samples and how noisy it is (SI units)."""

    rate: float = 20.0                            # Hz
    mount_point: Sequence[float] = (0.0, 0.0, 0.0)  # m, model frame (mesh coordinates)
    gyro_noise_density: float = 0.0               # rad/s/sqrt(Hz)
    gyro_bias_random_walk: float = 0.0            # rad/s^2/sqrt(Hz)
    accel_noise_density: float = 0.0              # m/s^2/sqrt(Hz)
    accel_bias_random_walk: float = 0.0           # m/s^3/sqrt(Hz)

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> 'ImuSettings':
        return cls(rate=config['imu.rate'], mount_point=tuple(config['imu.mount_point']),
                   gyro_noise_density=config['imu.gyro_noise_density'],
                   gyro_bias_random_walk=config['imu.gyro_bias_random_walk'],
                   accel_noise_density=config['imu.accel_noise_density'],
                   accel_bias_random_walk=config['imu.accel_bias_random_walk'])

    @property
    def gyro_sigma(self) -> float:
        """Per-sample white-noise standard deviation of the gyro, rad/s."""
        return white_sigma(self.gyro_noise_density, self.rate)

    @property
    def accel_sigma(self) -> float:
        """Per-sample white-noise standard deviation of the accelerometer, m/s^2."""
        return white_sigma(self.accel_noise_density, self.rate)


@dataclass(frozen=True)
class ImuSample:
    """One IMU reading (sensor_msgs/Imu's fields; covariances row-major 3 x 3)."""

    time: float                                 # s, simulation time of the frame described
    orientation: np.ndarray                     # (4,) x y z w, body -> world
    angular_velocity: np.ndarray                # (3,) rad/s, body axes
    linear_acceleration: np.ndarray             # (3,) m/s^2, specific force, body axes
    orientation_covariance: tuple[float, ...]
    angular_velocity_covariance: tuple[float, ...]
    linear_acceleration_covariance: tuple[float, ...]


def _diagonal(variance: float) -> tuple[float, ...]:
    return (variance, 0.0, 0.0, 0.0, variance, 0.0, 0.0, 0.0, variance)


def lever_arm(mount_point: Sequence[float], center_of_mass: Sequence[float]) -> np.ndarray:
    """The mount point relative to the centre of mass in body axes (m)."""
    return np.asarray(mount_point, float) - np.asarray(center_of_mass, float)


def true_specific_force(previous: Any, state: Any, arm_body: np.ndarray,
                        gravity: float) -> np.ndarray:
    """Noise-free specific force at ``arm_body`` (body axes, m/s^2) over the frame that ends
    at ``state`` and starts at ``previous`` (see the module docstring for the formula)."""
    dt = float(state.time) - float(previous.time)
    a_cm = (np.asarray(state.velocity, float) - np.asarray(previous.velocity, float)) / dt
    omega = np.asarray(state.angular_velocity, float)
    alpha = (omega - np.asarray(previous.angular_velocity, float)) / dt
    rot = rotation.rotation_matrix(state.orientation)       # body -> world
    arm = rot @ arm_body
    g_vec = np.array([0.0, 0.0, -float(gravity)])
    world = a_cm + np.cross(alpha, arm) + np.cross(omega, np.cross(omega, arm)) - g_vec
    return rot.T @ world


def true_body_rate(state: Any) -> np.ndarray:
    """Noise-free angular velocity in body axes (rad/s)."""
    omega = np.asarray(state.angular_velocity, float)
    return rotation.rotation_matrix(state.orientation).T @ omega


class Imu:
    """A noisy IMU: :meth:`sample` turns two consecutive frames into one reading.

    ``settings`` may be replaced between samples (a live parameter change); the biases and the
    generator carry on.  :meth:`reset` restarts them (zero biases, the seed's first draw).
    """

    def __init__(self, settings: ImuSettings, center_of_mass: Sequence[float], gravity: float,
                 seed: Any = 0) -> None:
        self.settings = settings
        self.center_of_mass = np.asarray(center_of_mass, float).copy()
        self.gravity = float(gravity)
        self._seed = seed           # an int or a numpy SeedSequence
        self.reset()

    def reset(self) -> None:
        self._rng = np.random.default_rng(self._seed)
        self.gyro_bias = np.zeros(3)
        self.accel_bias = np.zeros(3)

    def sample(self, previous: Any, state: Any) -> ImuSample:
        """The reading describing the frame from ``previous`` to ``state`` (consecutive)."""
        s = self.settings
        arm = lever_arm(s.mount_point, self.center_of_mass)
        force = true_specific_force(previous, state, arm, self.gravity)
        rate = true_body_rate(state)
        rng = self._rng
        # bias random walks, then white noise: per axis, N(0, 1) draws in a fixed order
        self.gyro_bias = self.gyro_bias + random_walk_step(
            s.gyro_bias_random_walk, s.rate) * rng.standard_normal(3)
        self.accel_bias = self.accel_bias + random_walk_step(
            s.accel_bias_random_walk, s.rate) * rng.standard_normal(3)
        gyro_sigma, accel_sigma = s.gyro_sigma, s.accel_sigma
        rate = rate + self.gyro_bias + gyro_sigma * rng.standard_normal(3)
        force = force + self.accel_bias + accel_sigma * rng.standard_normal(3)
        return ImuSample(
            time=float(state.time), orientation=np.asarray(state.orientation, float).copy(),
            angular_velocity=rate, linear_acceleration=force,
            orientation_covariance=_diagonal(0.0),
            angular_velocity_covariance=_diagonal(gyro_sigma ** 2),
            linear_acceleration_covariance=_diagonal(accel_sigma ** 2))
