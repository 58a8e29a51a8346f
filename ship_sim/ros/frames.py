"""The ship's coordinate frames after REP 105 and the transforms between them (no rclpy here).

::

    odom  (frame_id: ENU, fixed to the sea, z up; REP 103)
     `-- base_link  (child_frame_id: the hull's mesh origin, x bow, y port, z up)   /tf
          |-- center_of_mass  (the painted mass' centre, model coordinates)          /tf_static
          |-- imu_link        (imu.mount_point, body axes; when imu.enabled)         /tf_static
          `-- gps_link        (gps.mount_point, body axes; when gps.enabled)         /tf_static

``base_link`` is a point fixed to the hull (the origin of the mesh after ``ship.scale``), so
it does not move when ``ship.weights`` repaints the mass; the simulation's state is that of
the centre of mass ``c`` (thesis 2.6: a model point ``x`` is at ``p + R (x - c)``), so
``base_link`` is at ``p - R c`` with the same rotation ``R``.  Every name is a parameter, so
the ships of a fleet never share a frame (``config/fleet.yaml``: ``ship1/odom``, ...).

The node (:mod:`ship_sim.ros.publishing`) and the offline bag writer (:mod:`ship_sim.io.bag`)
build pose, odometry, wrench and TF from these functions, so both carry the same numbers.
"""
from __future__ import annotations

from dataclasses import dataclass
import re
from typing import Any, Mapping, Optional, Sequence

import numpy as np

from ship_sim.geometry.rotation import rotation_matrix

# The parameters that name a frame, and the frame each names.
FRAME_PARAMETERS: tuple[tuple[str, str], ...] = (
    ('frame_id', 'odom'), ('child_frame_id', 'base_link'),
    ('center_of_mass_frame_id', 'center_of_mass'), ('imu.frame_id', 'imu'),
    ('gps.frame_id', 'gps'))

# A ROS name without a leading '/': tokens of letters, digits and '_' (not starting with a
# digit) joined by single '/' (design.ros2.org "Topic and Service name mapping").  tf2 refuses
# frame ids that start with '/'.
_TOKEN = r'[A-Za-z_][A-Za-z0-9_]*'
_NAME = re.compile(rf'{_TOKEN}(?:/{_TOKEN})*')


@dataclass(frozen=True)
class FrameNames:
    """The node's frame ids, each field named after its REP 105 default."""

    odom: str
    base_link: str
    center_of_mass: str
    imu: str
    gps: str


@dataclass(frozen=True)
class StaticTransform:
    """A fixed transform ``parent`` -> ``child``: a translation (m), no rotation."""

    parent: str
    child: str
    translation: tuple[float, float, float]


def frame_names(config: Mapping[str, Any]) -> FrameNames:
    """The frame ids of ``config``."""
    return FrameNames(**{field: config[name] for name, field in FRAME_PARAMETERS})


def frame_name_problem(values: Mapping[str, Any]) -> Optional[str]:
    """One sentence when a frame name is not a valid ROS frame id, or two are the same."""
    for name, _ in FRAME_PARAMETERS:
        value = values[name]
        if not _NAME.fullmatch(value):
            return (f"parameter '{name}' expects a ROS frame name such as 'base_link' or "
                    "'ship1/base_link' (letters, digits and '_', tokens separated by '/', none "
                    f"starting with a digit, no leading '/'), got {value!r}.")
    names = [values[name] for name, _ in FRAME_PARAMETERS]
    if len(set(names)) != len(names):
        return ('parameters frame_id, child_frame_id, center_of_mass_frame_id, imu.frame_id '
                f'and gps.frame_id expect five different frame names, got {names}.')
    return None


def base_link_pose(position: Sequence[float], orientation: Sequence[float],
                   center_of_mass: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """Pose of ``base_link`` in ``odom`` from the centre of mass' pose: ``(p - R c, q)``."""
    rotation = rotation_matrix(orientation)
    origin = np.asarray(position, float) - rotation @ np.asarray(center_of_mass, float)
    return origin, np.asarray(orientation, float)


def base_link_twist(orientation: Sequence[float], velocity: Sequence[float],
                    angular_velocity: Sequence[float], center_of_mass: Sequence[float]
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Twist of ``base_link`` in its own axes (REP 105: odometry twist in the child frame).

    The rigid-body velocity of the point ``-R c`` from the centre of mass,
    ``v_o = v + omega x (-R c)``; then ``R^T v_o`` and ``R^T omega`` (world -> body).
    """
    rotation = rotation_matrix(orientation)
    omega = np.asarray(angular_velocity, float)
    lever = -(rotation @ np.asarray(center_of_mass, float))
    velocity_origin = np.asarray(velocity, float) + np.cross(omega, lever)
    return rotation.T @ velocity_origin, rotation.T @ omega


def center_of_mass_wrench(orientation: Sequence[float], force: Sequence[float],
                          torque: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The total force and its torque about the centre of mass, in ``center_of_mass`` axes.

    The simulation sums them in world axes (thesis 2.5); ``R^T`` expresses them in the
    frame whose origin the torque is about (body axes, origin at the centre of mass).
    """
    rotation = rotation_matrix(orientation)
    return rotation.T @ np.asarray(force, float), rotation.T @ np.asarray(torque, float)


def static_transforms(config: Mapping[str, Any], center_of_mass: Sequence[float]
                      ) -> tuple[StaticTransform, ...]:
    """``base_link`` -> ``center_of_mass`` and the enabled sensors' mounts (model frame)."""
    names = frame_names(config)
    transforms = [StaticTransform(names.base_link, names.center_of_mass,
                                  _triple(center_of_mass))]
    for sensor, child in (('imu', names.imu), ('gps', names.gps)):
        if config[f'{sensor}.enabled']:
            transforms.append(StaticTransform(names.base_link, child,
                                              _triple(config[f'{sensor}.mount_point'])))
    return tuple(transforms)


def _triple(values: Sequence[float]) -> tuple[float, float, float]:
    x, y, z = (float(v) for v in values)
    return x, y, z
