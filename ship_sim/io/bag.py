"""rosbag2 bags (MCAP storage, metadata version 9, as Jazzy's ``ros2 bag record`` writes).

:class:`BagFile` wraps the ``rosbags`` writer with the Jazzy type store (serialisation is the
library's, never hand-written CDR) and records offered QoS profiles in ``metadata.yaml`` and
in the MCAP channel metadata, as rosbag2 does.  :class:`BagWriter` is a ``ship-sim run``
output writer (``open(out_dir, sim)``, ``write(state)``, ``close()``) producing ``DIR/bag``
with the topics, types and offered QoS the node publishes -- the recorded entries of the one
topic table, :data:`ship_sim.ros.topics.PUBLISHED` (``/clock``, pose, twist, twist_stamped,
odom, wrench, wave_height, wave_height/info, hull, ``/tf``, ``/tf_static``; ``docs/ros.md``
describes each) -- built from the same :mod:`ship_sim.ros.telemetry` and
:mod:`ship_sim.ros.frames` numbers in the same REP 105 frames (pose, odometry and ``/tf`` of
``base_link``, the mesh origin, in ``odom``; the wrench in ``center_of_mass``; ``/tf_static``
once, at the first frame), every stamp and log time = simulation time.  Topics that would
carry nothing are left out (``wave_height_rate`` or ``hull_rate`` 0, ``publish_clock`` or
``publish_tf`` false: the table's ``requires``).  The simulated sensors'
``imu``, ``gps/fix`` and ``gps/vel`` (:data:`ship_sim.ros.topics.SENSOR_TOPICS`) are recorded
when ``imu.enabled`` / ``gps.enabled``, with the node's readings
(:mod:`ship_sim.sensors.suite`).

The hull marker is the node's: the render mesh in mesh coordinates in ``base_link``,
identity pose, ``frame_locked`` (a viewer places it by ``/tf``).
Schedules follow the node: the first frame publishes everything, later frames publish a
topic of rate r when an instant k / r lies in (previous time, time].  The node's
``/diagnostics`` (wall-clock status) has no offline counterpart and is not recorded.
This module imports no rclpy: messages are the type store's classes.
"""
from __future__ import annotations

import argparse
import math
import os
import shutil
from typing import Any, Optional, Sequence

import numpy as np
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                QosReliability, QosTime)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

from ship_sim.errors import ShipSimError
from ship_sim.ros import frames, telemetry
from ship_sim.ros.topics import NODE_NAME, PUBLISHED, Qos as TopicQos, SENSOR_TOPICS, Topic
from ship_sim.sensors.suite import SensorSuite

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
BAG_VERSION = 9  # rosbag2 metadata version written by Jazzy

# rmw's "infinite" duration as ros2 bag record stores it (INT64_MAX nanoseconds).
INFINITE = QosTime(sec=9223372036, nsec=854775807)


def offered_qos(qos: TopicQos) -> Qos:
    """The offered QoS profile of a publisher of ``qos``, as Jazzy's recorder stores it.

    Endpoint info carries no history or depth, so rosbag2 writes ``unknown`` / 0 for them.
    """
    return Qos(
        history=QosHistory.UNKNOWN, depth=0,
        reliability=QosReliability.RELIABLE if qos.reliable else QosReliability.BEST_EFFORT,
        durability=(QosDurability.TRANSIENT_LOCAL if qos.transient_local
                    else QosDurability.VOLATILE),
        deadline=INFINITE, lifespan=INFINITE, liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=INFINITE, avoid_ros_namespace_conventions=False)


def recorded_topics(config: Any) -> list[Topic]:
    """The node's topics a run with ``config`` records (those that carry anything)."""
    return [topic for topic in PUBLISHED + SENSOR_TOPICS
            if topic.recorded and (topic.requires is None or config[topic.requires])]


# The node's hull marker: namespace = the node's default name.
HULL_NAMESPACE = NODE_NAME


def nanoseconds(seconds: float) -> int:
    """Simulation time (s) -> integer nanoseconds (the bag's log time)."""
    return int(round(float(seconds) * 1e9))


class BagFile:
    """A rosbag2 bag being written: MCAP, metadata version 9, Jazzy types."""

    def __init__(self, path: str, overwrite: bool = False) -> None:
        if os.path.exists(path):
            if not overwrite:
                raise ShipSimError(f"bag '{path}' exists already; choose another directory.")
            shutil.rmtree(path)
        self.path = path
        self._writer = Writer(path, version=BAG_VERSION, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections: dict[str, Any] = {}
        self._last: dict[str, int] = {}

    def add_topic(self, topic: str, msgtype: str, qos: Sequence[Qos] = ()) -> None:
        """Register ``topic`` of ``msgtype`` with its offered QoS profiles."""
        if topic in self._connections:
            return
        if msgtype not in TYPESTORE.types:
            raise ShipSimError(f"topic '{topic}' has type '{msgtype}', unknown to Jazzy.")
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=TYPESTORE, offered_qos_profiles=list(qos))

    def write(self, topic: str, message: Any, time_ns: int) -> None:
        """Serialise ``message`` (a typestore object) and write it at log time ``time_ns``."""
        connection = self._connections[topic]
        self.write_raw(topic, TYPESTORE.serialize_cdr(message, connection.msgtype), time_ns)

    def write_raw(self, topic: str, data: bytes, time_ns: int) -> None:
        """Write already CDR-serialised bytes (as received from DDS)."""
        self._writer.write(self._connections[topic], int(time_ns), data)
        self._last[topic] = int(time_ns)

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
            self._writer = None


# --- message construction (numbers from ship_sim.ros.telemetry) ---------------------------------

_T = TYPESTORE.types


def _time(time_ns: int) -> Any:
    return _T['builtin_interfaces/msg/Time'](sec=time_ns // 1_000_000_000,
                                             nanosec=time_ns % 1_000_000_000)


def _header(time_ns: int, frame_id: str) -> Any:
    return _T['std_msgs/msg/Header'](stamp=_time(time_ns), frame_id=frame_id)


def _vector(values: Sequence[float]) -> Any:
    x, y, z = (float(v) for v in values)
    return _T['geometry_msgs/msg/Vector3'](x=x, y=y, z=z)


def _point(values: Sequence[float]) -> Any:
    x, y, z = (float(v) for v in values)
    return _T['geometry_msgs/msg/Point'](x=x, y=y, z=z)


def _pose(position: Sequence[float], orientation: Sequence[float]) -> Any:
    x, y, z, w = (float(v) for v in orientation)
    return _T['geometry_msgs/msg/Pose'](
        position=_point(position), orientation=_T['geometry_msgs/msg/Quaternion'](
            x=x, y=y, z=z, w=w))


def clock_message(time_ns: int) -> Any:
    return _T['rosgraph_msgs/msg/Clock'](clock=_time(time_ns))


def _base_link_pose(state: Any, center_of_mass: Sequence[float]) -> Any:
    return _pose(*frames.base_link_pose(state.position, state.orientation, center_of_mass))


def pose_message(state: Any, time_ns: int, frame_id: str,
                 center_of_mass: Sequence[float]) -> Any:
    """The pose of ``base_link`` (the mesh origin) in ``frame_id``, as the node's."""
    return _T['geometry_msgs/msg/PoseStamped'](
        header=_header(time_ns, frame_id), pose=_base_link_pose(state, center_of_mass))


def twist_message(state: Any, center_of_mass: Sequence[float]) -> Any:
    """The twist of ``base_link`` in its own axes (REP 105)."""
    linear, angular = frames.base_link_twist(state.orientation, state.velocity,
                                             state.angular_velocity, center_of_mass)
    return _T['geometry_msgs/msg/Twist'](linear=_vector(linear), angular=_vector(angular))


def twist_stamped_message(state: Any, time_ns: int, child_frame_id: str,
                          center_of_mass: Sequence[float]) -> Any:
    """The body-frame twist of :func:`twist_message`, stamped, in ``child_frame_id``."""
    return _T['geometry_msgs/msg/TwistStamped'](
        header=_header(time_ns, child_frame_id), twist=twist_message(state, center_of_mass))


def odometry_message(state: Any, time_ns: int, frame_id: str, child_frame_id: str,
                     center_of_mass: Sequence[float]) -> Any:
    covariance = np.asarray(telemetry.ODOM_POSE_COVARIANCE, dtype=np.float64)
    return _T['nav_msgs/msg/Odometry'](
        header=_header(time_ns, frame_id), child_frame_id=child_frame_id,
        pose=_T['geometry_msgs/msg/PoseWithCovariance'](
            pose=_base_link_pose(state, center_of_mass), covariance=covariance),
        twist=_T['geometry_msgs/msg/TwistWithCovariance'](
            twist=twist_message(state, center_of_mass),
            covariance=np.asarray(telemetry.ODOM_TWIST_COVARIANCE, dtype=np.float64)))


def wrench_message(state: Any, time_ns: int, center_of_mass_frame_id: str) -> Any:
    """Force and torque about the centre of mass, in ``center_of_mass`` axes."""
    force, torque = frames.center_of_mass_wrench(state.orientation, state.force, state.torque)
    return _T['geometry_msgs/msg/WrenchStamped'](
        header=_header(time_ns, center_of_mass_frame_id),
        wrench=_T['geometry_msgs/msg/Wrench'](force=_vector(force), torque=_vector(torque)))


def grid_message(grid: np.ndarray, time_ns: int, frame_id: str) -> Any:
    image = telemetry.grid_image(grid)
    return _T['sensor_msgs/msg/Image'](
        header=_header(time_ns, frame_id), height=image.height, width=image.width,
        encoding=image.encoding, is_bigendian=image.is_bigendian, step=image.step,
        data=np.frombuffer(image.data, dtype=np.uint8))


def grid_info_message(grid_size: int, patch_size: float, sea_level: float,
                      time_ns: int) -> Any:
    geometry = telemetry.grid_geometry(grid_size, patch_size, sea_level)
    return _T['nav_msgs/msg/MapMetaData'](
        map_load_time=_time(time_ns), resolution=geometry.resolution, width=geometry.width,
        height=geometry.height, origin=_pose(geometry.origin, (0.0, 0.0, 0.0, 1.0)))


def _transform(time_ns: int, parent: str, child: str, translation: Sequence[float],
               orientation: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> Any:
    x, y, z, w = (float(v) for v in orientation)
    return _T['geometry_msgs/msg/TransformStamped'](
        header=_header(time_ns, parent), child_frame_id=child,
        transform=_T['geometry_msgs/msg/Transform'](
            translation=_vector(translation),
            rotation=_T['geometry_msgs/msg/Quaternion'](x=x, y=y, z=z, w=w)))


def tf_message(state: Any, time_ns: int, frame_id: str, child_frame_id: str,
               center_of_mass: Sequence[float]) -> Any:
    """``/tf``: ``frame_id`` -> ``child_frame_id`` (base_link), the pose's transform."""
    origin, orientation = frames.base_link_pose(state.position, state.orientation,
                                                center_of_mass)
    return _T['tf2_msgs/msg/TFMessage'](transforms=[
        _transform(time_ns, frame_id, child_frame_id, origin, orientation)])


def tf_static_message(config: Any, center_of_mass: Sequence[float], time_ns: int) -> Any:
    """``/tf_static``: base_link -> center_of_mass and the enabled sensors' mounts."""
    return _T['tf2_msgs/msg/TFMessage'](transforms=[
        _transform(time_ns, entry.parent, entry.child, entry.translation)
        for entry in frames.static_transforms(config, center_of_mass)])


def hull_message(points: Sequence[Any], time_ns: int, child_frame_id: str,
                 namespace: str = HULL_NAMESPACE) -> Any:
    """The node's hull marker: TRIANGLE_LIST of the render mesh's corner points (3 per face,
    mesh coordinates) in ``child_frame_id`` (base_link, the mesh origin) with identity pose,
    ``frame_locked`` so a viewer moves it with ``/tf``.  ``points``: Point objects from
    :func:`hull_points` (built once)."""
    marker = _T['visualization_msgs/msg/Marker']
    r, g, b, a = telemetry.HULL_COLOR
    return marker(
        header=_header(time_ns, child_frame_id), ns=namespace, id=0,
        type=marker.TRIANGLE_LIST, action=marker.ADD,
        pose=_pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), scale=_vector((1.0, 1.0, 1.0)),
        color=_T['std_msgs/msg/ColorRGBA'](r=r, g=g, b=b, a=a),
        lifetime=_T['builtin_interfaces/msg/Duration'](sec=0, nanosec=0), frame_locked=True,
        points=list(points), colors=[], texture_resource='',
        texture=_T['sensor_msgs/msg/CompressedImage'](
            header=_header(0, ''), format='', data=np.zeros(0, dtype=np.uint8)),
        uv_coordinates=[], text='', mesh_resource='',
        mesh_file=_T['visualization_msgs/msg/MeshFile'](
            filename='', data=np.zeros(0, dtype=np.uint8)),
        mesh_use_embedded_materials=False)


def _covariance(values: Sequence[float]) -> np.ndarray:
    return np.asarray(values, dtype=np.float64)


def imu_message(sample: Any, time_ns: int, frame_id: str) -> Any:
    """sensor_msgs/Imu of an :class:`ship_sim.sensors.imu.ImuSample` (as the node's)."""
    x, y, z, w = (float(v) for v in sample.orientation)
    return _T['sensor_msgs/msg/Imu'](
        header=_header(time_ns, frame_id),
        orientation=_T['geometry_msgs/msg/Quaternion'](x=x, y=y, z=z, w=w),
        orientation_covariance=_covariance(sample.orientation_covariance),
        angular_velocity=_vector(sample.angular_velocity),
        angular_velocity_covariance=_covariance(sample.angular_velocity_covariance),
        linear_acceleration=_vector(sample.linear_acceleration),
        linear_acceleration_covariance=_covariance(sample.linear_acceleration_covariance))


def navsat_fix_message(sample: Any, time_ns: int, frame_id: str) -> Any:
    """sensor_msgs/NavSatFix of a :class:`ship_sim.sensors.gnss.GnssSample` (REP 145: ENU
    diagonal covariance, COVARIANCE_TYPE_DIAGONAL_KNOWN)."""
    fix, status = _T['sensor_msgs/msg/NavSatFix'], _T['sensor_msgs/msg/NavSatStatus']
    return fix(
        header=_header(time_ns, frame_id),
        status=status(status=status.STATUS_FIX, service=status.SERVICE_GPS),
        latitude=float(sample.latitude), longitude=float(sample.longitude),
        altitude=float(sample.altitude),
        position_covariance=_covariance(sample.position_covariance),
        position_covariance_type=fix.COVARIANCE_TYPE_DIAGONAL_KNOWN)


def gps_velocity_message(sample: Any, time_ns: int, frame_id: str) -> Any:
    """geometry_msgs/TwistWithCovarianceStamped: the antenna's ENU velocity in ``frame_id``."""
    return _T['geometry_msgs/msg/TwistWithCovarianceStamped'](
        header=_header(time_ns, frame_id),
        twist=_T['geometry_msgs/msg/TwistWithCovariance'](
            twist=_T['geometry_msgs/msg/Twist'](linear=_vector(sample.velocity),
                                                angular=_vector((0.0, 0.0, 0.0))),
            covariance=_covariance(sample.velocity_covariance)))


def hull_points(hull: Any) -> list[Any]:
    """Corner Points of the render mesh in mesh coordinates (``telemetry.hull_triangles``)."""
    corners = telemetry.hull_triangles(np.asarray(hull.render_vertices), hull.render_faces)
    return [_point(p) for p in corners]


class RateGate:
    """Decides which frames publish a topic of rate ``rate`` (Hz; 0 = never, None = always).

    Like a timer on simulation time started at t = 0: a frame publishes when it is the first
    one at or past the next multiple of ``1/rate`` (the first frame always publishes).
    """

    def __init__(self, rate: Optional[float]) -> None:
        self.rate = rate
        self._last: Optional[int] = None

    def due(self, time: float) -> bool:
        if self.rate is None:
            return True
        if self.rate <= 0:
            return False
        tick = math.floor(float(time) * self.rate + 1e-9)
        if self._last is None or tick > self._last:
            self._last = tick
            return True
        return False


class BagWriter:
    """``ship-sim run`` writer: the live node's topics, recorded into ``DIR/bag``.

    ``DIR/bag`` is replaced if it exists (a bag folder cannot be appended to).
    """

    filename = 'bag'

    def __init__(self, args: Optional[argparse.Namespace] = None, name: str = 'bag',
                 namespace: str = '/') -> None:
        self.name = name
        self.namespace = '/' + namespace.strip('/') if namespace.strip('/') else ''
        self.bag: Optional[BagFile] = None

    @classmethod
    def add_arguments(cls, parser: argparse.ArgumentParser) -> None:
        parser.add_argument('--no-bag', action='store_true',
                            help='Do not write the rosbag2 bag DIR/bag.')

    @classmethod
    def enabled(cls, args: argparse.Namespace) -> bool:
        return not getattr(args, 'no_bag', False)

    def topic(self, name: str) -> str:
        """The recorded name of a node topic: relative names go under the namespace."""
        return name if name.startswith('/') else f'{self.namespace}/{name}'

    def open(self, out_dir: str, sim: Any) -> None:
        config = sim.config
        self.sim = sim
        self.bag = BagFile(os.path.join(out_dir, self.name), overwrite=True)
        self.frames = frames.frame_names(config)
        self.frame_id = self.frames.odom
        self.child_frame_id = self.frames.base_link
        self.tf = bool(config['publish_tf'])
        self._static_written = False
        publish_rate = config['publish_rate']
        self.state_gate = RateGate(publish_rate if publish_rate > 0 else None)
        self.grid_gate = RateGate(config['wave_height_rate'])
        self.hull_gate = RateGate(config['hull_rate'])
        self.clock = bool(config['publish_clock'])
        for topic in recorded_topics(config):
            self.bag.add_topic(self.topic(topic.name), topic.type, [offered_qos(topic.qos)])
        self._info_written = False
        self._hull_points: Optional[list] = None
        self.sensors = (SensorSuite(config, sim.hull.center_of_mass)
                        if config['imu.enabled'] or config['gps.enabled'] else None)

    def write(self, state: Any) -> None:
        bag = self.bag
        time_ns = nanoseconds(state.time)
        if self.clock:
            bag.write('/clock', clock_message(time_ns), time_ns)
        center_of_mass = self.sim.hull.center_of_mass
        if self.tf and not self._static_written:
            bag.write('/tf_static', tf_static_message(self.sim.config, center_of_mass,
                                                      time_ns), time_ns)
            self._static_written = True
        if self.state_gate.due(state.time):
            bag.write(self.topic('pose'), pose_message(state, time_ns, self.frame_id,
                                                       center_of_mass), time_ns)
            bag.write(self.topic('twist'), twist_message(state, center_of_mass), time_ns)
            bag.write(self.topic('twist_stamped'), twist_stamped_message(
                state, time_ns, self.child_frame_id, center_of_mass), time_ns)
            bag.write(self.topic('odom'), odometry_message(
                state, time_ns, self.frame_id, self.child_frame_id, center_of_mass), time_ns)
            bag.write(self.topic('wrench'), wrench_message(state, time_ns,
                                                           self.frames.center_of_mass),
                      time_ns)
            if self.tf:
                bag.write('/tf', tf_message(state, time_ns, self.frame_id,
                                            self.child_frame_id, center_of_mass), time_ns)
        if self.grid_gate.due(state.time):
            ocean = self.sim.ocean
            if not self._info_written:
                bag.write(self.topic('wave_height/info'), grid_info_message(
                    ocean.grid_size, ocean.patch_size, ocean.sea_level, time_ns), time_ns)
                self._info_written = True
            grid = self.sim.wave_height_grid(state.time)
            bag.write(self.topic('wave_height'), grid_message(grid, time_ns, self.frame_id),
                      time_ns)
        if self.hull_gate.due(state.time):
            if self._hull_points is None:
                self._hull_points = hull_points(self.sim.hull)
            bag.write(self.topic('hull'), hull_message(self._hull_points, time_ns,
                                                       self.child_frame_id), time_ns)
        if self.sensors is not None:
            self._write_sensors(state, time_ns)

    def _write_sensors(self, state: Any, time_ns: int) -> None:
        """The node's imu, gps/fix and gps/vel of this frame (ship_sim.sensors.suite)."""
        config, bag = self.sim.config, self.bag
        readings = self.sensors.update(state, config)
        if readings.imu is not None:
            bag.write(self.topic('imu'), imu_message(readings.imu, time_ns, self.frames.imu),
                      time_ns)
        if readings.gnss is not None:
            bag.write(self.topic('gps/fix'), navsat_fix_message(
                readings.gnss, time_ns, self.frames.gps), time_ns)
            bag.write(self.topic('gps/vel'), gps_velocity_message(
                readings.gnss, time_ns, self.frame_id), time_ns)

    def close(self) -> None:
        if self.bag is not None:
            self.bag.close()
            self.bag = None
