"""Simulated navigation sensors (no ROS here): an IMU and a GNSS receiver on the hull.

- :mod:`ship_sim.sensors.imu` -- orientation, body angular rate and specific force at a mount
  point, with white noise and bias random walks;
- :mod:`ship_sim.sensors.gnss` -- WGS-84 latitude, longitude, altitude and ENU velocity of an
  antenna from a datum, with white position and velocity noise;
- :mod:`ship_sim.sensors.suite` -- both, configured from a :class:`~ship_sim.config.Config`,
  sampled at their rates from consecutive frames (what the node and ``ship-sim run`` use).
"""
