"""The IMU and the GNSS receiver of one ship, configured and scheduled (no ROS here).

:class:`SensorSuite` is fed every frame in order (:meth:`SensorSuite.update`) and returns the
readings due at that frame: a sensor of rate r samples the frame whose time is the first at or
past an instant k / r, i.e. when k / r lies in (previous frame time, frame time].  A reading
describes a step from the previous frame to this one, so a frame that does not follow the
previous one (the first frame, a reset, a jump to the equilibrium) yields none; a frame number
that goes back (a reset) restarts the noise (zero biases, the seed's first draws), so a reset
run repeats its readings.  The node and ``ship-sim run`` feed the same frames and so carry the
same readings.  Settings are re-read from the configuration passed to each update (live
parameters); the seed and which sensors exist are fixed at construction.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Mapping, Optional, Sequence

from ship_sim.sensors.gnss import Gnss, GnssSample, GnssSettings
from ship_sim.sensors.imu import Imu, ImuSample, ImuSettings
from ship_sim.sensors.noise import seed_streams


def crossed(previous: float, current: float, rate: float) -> bool:
    """Whether an instant k / rate (s) lies in (previous, current]."""
    return math.floor(current * rate + 1e-9) > math.floor(previous * rate + 1e-9)


@dataclass(frozen=True)
class Readings:
    """What one frame yields: an IMU reading and a GNSS sample, each possibly None."""

    imu: Optional[ImuSample] = None
    gnss: Optional[GnssSample] = None


class SensorSuite:
    """The sensors ``config`` enables (``imu.enabled``, ``gps.enabled``) on a hull whose centre
    of mass is ``center_of_mass`` (model frame, m); noise seeded by ``sensors.seed``."""

    def __init__(self, config: Mapping[str, Any], center_of_mass: Sequence[float]) -> None:
        imu_seed, gnss_seed = seed_streams(config['sensors.seed'], 2)
        self.imu = (Imu(ImuSettings.from_config(config), center_of_mass, config['gravity'],
                        imu_seed) if config['imu.enabled'] else None)
        self.gnss = (Gnss(GnssSettings.from_config(config), center_of_mass, gnss_seed)
                     if config['gps.enabled'] else None)
        self._config = config
        self._previous: Any = None

    @property
    def enabled(self) -> bool:
        return self.imu is not None or self.gnss is not None

    def _configure(self, config: Mapping[str, Any]) -> None:
        if config is self._config:
            return
        self._config = config
        if self.imu is not None:
            self.imu.settings = ImuSettings.from_config(config)
            self.imu.gravity = float(config['gravity'])
        if self.gnss is not None:
            self.gnss.settings = GnssSettings.from_config(config)

    def update(self, state: Any, config: Optional[Mapping[str, Any]] = None) -> Readings:
        """The readings due at ``state`` (fed every frame, in order; see the module)."""
        if config is not None:
            self._configure(config)
        previous, self._previous = self._previous, state
        if previous is not None and state.frame < previous.frame:
            for sensor in (self.imu, self.gnss):
                if sensor is not None:
                    sensor.reset()
        if previous is None or state.frame != previous.frame + 1:
            return Readings()
        imu = gnss = None
        if self.imu is not None and crossed(previous.time, state.time, self.imu.settings.rate):
            imu = self.imu.sample(previous, state)
        if self.gnss is not None and crossed(previous.time, state.time,
                                             self.gnss.settings.rate):
            gnss = self.gnss.sample(state)
        return Readings(imu=imu, gnss=gnss)
