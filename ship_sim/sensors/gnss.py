"""A simulated GNSS receiver at a mount point on the hull (no ROS here).

The antenna at ``mount`` (model frame, m) is at ``p = p_cm + R (mount - centre of mass)`` in
the world and moves with ``v = v_cm + omega x R (mount - centre of mass)``.  The world is
local ENU (x east, y north, z up) with its origin at the datum (latitude, longitude in
degrees, altitude in m above the WGS-84 ellipsoid); the fix is
``pymap3d.enu2geodetic(p + noise)`` from that datum.

Noise (white, per sample, one seeded generator): east and north ``N(0, horizontal_noise^2)``,
up ``N(0, vertical_noise^2)``, each velocity axis ``N(0, velocity_noise^2)``.  The fix carries
the diagonal ENU position covariance ``(h^2, h^2, v^2)`` (REP 145's order,
COVARIANCE_TYPE_DIAGONAL_KNOWN) and the velocity its diagonal covariance; the angular part of
the velocity is not measured (zero rates, variance :data:`UNMEASURED_VARIANCE`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np
import pymap3d

from ship_sim.geometry import rotation
from ship_sim.sensors.imu import lever_arm

#: Variance given to the velocity's angular part, which a receiver does not measure.
UNMEASURED_VARIANCE = 1.0e6


@dataclass(frozen=True)
class GnssSettings:
    """Where the antenna sits, where the world is on Earth, how often and how noisy (SI)."""

    rate: float = 5.0                               # Hz
    mount_point: Sequence[float] = (0.0, 0.0, 0.0)  # m, model frame (mesh coordinates)
    datum: Sequence[float] = (0.0, 0.0, 0.0)        # latitude deg, longitude deg, altitude m
    horizontal_noise: float = 0.0                   # m, per horizontal axis
    vertical_noise: float = 0.0                     # m
    velocity_noise: float = 0.0                     # m/s, per axis

    @classmethod
    def from_config(cls, config: Mapping[str, Any]) -> 'GnssSettings':
        return cls(rate=config['gps.rate'], mount_point=tuple(config['gps.mount_point']),
                   datum=tuple(config['gps.datum']),
                   horizontal_noise=config['gps.horizontal_noise'],
                   vertical_noise=config['gps.vertical_noise'],
                   velocity_noise=config['gps.velocity_noise'])


@dataclass(frozen=True)
class GnssSample:
    """One fix and velocity (sensor_msgs/NavSatFix and TwistWithCovariance's fields)."""

    time: float                             # s, simulation time of the frame described
    latitude: float                         # deg
    longitude: float                        # deg
    altitude: float                         # m above the WGS-84 ellipsoid
    position: np.ndarray                    # (3,) the noisy ENU position the fix encodes, m
    velocity: np.ndarray                    # (3,) noisy ENU velocity, m/s
    position_covariance: tuple[float, ...]  # 3 x 3 row-major, ENU, m^2
    velocity_covariance: tuple[float, ...]  # 6 x 6 row-major (linear ENU, then angular)


def antenna_motion(state: Any, arm_body: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Noise-free world position (m) and velocity (m/s) of the point ``arm_body`` (body axes,
    relative to the centre of mass)."""
    arm = rotation.rotation_matrix(state.orientation) @ arm_body
    position = np.asarray(state.position, float) + arm
    velocity = np.asarray(state.velocity, float) + np.cross(
        np.asarray(state.angular_velocity, float), arm)
    return position, velocity


def enu_to_geodetic(position: Sequence[float], datum: Sequence[float]
                    ) -> tuple[float, float, float]:
    """World ENU (m) -> WGS-84 latitude (deg), longitude (deg), altitude (m) from ``datum``."""
    lat, lon, alt = pymap3d.enu2geodetic(float(position[0]), float(position[1]),
                                         float(position[2]), float(datum[0]),
                                         float(datum[1]), float(datum[2]))
    return float(lat), float(lon), float(alt)


class Gnss:
    """A noisy GNSS receiver: :meth:`sample` turns one frame into a fix and a velocity.

    ``settings`` may be replaced between samples; :meth:`reset` restarts the generator.
    """

    def __init__(self, settings: GnssSettings, center_of_mass: Sequence[float],
                 seed: Any = 0) -> None:
        self.settings = settings
        self.center_of_mass = np.asarray(center_of_mass, float).copy()
        self._seed = seed           # an int or a numpy SeedSequence
        self.reset()

    def reset(self) -> None:
        self._rng = np.random.default_rng(self._seed)

    def sample(self, state: Any) -> GnssSample:
        s = self.settings
        position, velocity = antenna_motion(state, lever_arm(s.mount_point,
                                                             self.center_of_mass))
        rng = self._rng
        sigma = np.array([s.horizontal_noise, s.horizontal_noise, s.vertical_noise])
        position = position + sigma * rng.standard_normal(3)
        velocity = velocity + s.velocity_noise * rng.standard_normal(3)
        lat, lon, alt = enu_to_geodetic(position, s.datum)
        variance = sigma ** 2
        twist = np.zeros((6, 6))
        twist[[0, 1, 2], [0, 1, 2]] = s.velocity_noise ** 2
        twist[[3, 4, 5], [3, 4, 5]] = UNMEASURED_VARIANCE
        return GnssSample(
            time=float(state.time), latitude=lat, longitude=lon, altitude=alt,
            position=position, velocity=velocity,
            position_covariance=tuple(float(v) for v in np.diag(variance).reshape(-1)),
            velocity_covariance=tuple(float(v) for v in twist.reshape(-1)))
