"""The node's publishers and the messages they carry (imports rclpy and message packages).

:class:`Publishing` creates one publisher per entry of :data:`ship_sim.ros.topics.PUBLISHED`
(name, type and QoS from that table) and fills the messages from the simulation with the
numbers of :mod:`ship_sim.ros.telemetry`, so the live topics carry what ``ship-sim run``
records (:mod:`ship_sim.io.bag`).  Which topics a frame publishes is decided by
:func:`ship_sim.ros.pacing.due_topics`.
"""
from __future__ import annotations

from typing import Any, Mapping, Optional, Sequence

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import (PoseStamped, TransformStamped, Twist, TwistStamped,
                               WrenchStamped)
from nav_msgs.msg import MapMetaData, Odometry
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image

from ship_sim.io.rerun_log import RerunLog
from ship_sim.ros import frames, markers, telemetry
from ship_sim.ros.interfaces import message_class, qos_profile
from ship_sim.ros.pacing import crossed, due_topics
from ship_sim.ros.status import ERROR, OK, StatusReport, WARN
from ship_sim.ros.topics import PUBLISHED, SENSOR_TOPICS
from ship_sim.sensors.suite import SensorSuite

# Topics whose message package may be missing (a real ROS install has tf2_msgs; the
# ros-jazzy-* wheels do not unless tools/build_tf2_msgs.py built it): without it the node
# skips the topic and says why.
OPTIONAL_TOPICS = {'/tf': 'odom carries the same transform; in a venv, '
                          'tools/build_tf2_msgs.py builds tf2_msgs',
                   '/tf_static': 'docs/ros.md, "Frames and TF", gives the fixed transforms'}
# Read-only switches: without them the topic has no publisher at all.
_SWITCHES = ('publish_clock', 'publish_tf')
_LEVELS = {OK: DiagnosticStatus.OK, WARN: DiagnosticStatus.WARN, ERROR: DiagnosticStatus.ERROR}


class _SimulationTime:
    stamp_offset_ns = 0


_SIMULATION_TIME = _SimulationTime()


def stamp(seconds: float, offset_ns: int = 0) -> Time:
    """``builtin_interfaces/Time`` of a simulation time (s), plus ``offset_ns`` (integer ns)."""
    nanoseconds = offset_ns + int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


class Publishing:
    """Publishers of ``node`` for the topics of ``PUBLISHED``, fed from ``simulation``."""

    def __init__(self, node: Node, simulation: Any, config: Mapping[str, Any]) -> None:
        self._node = node
        self._simulation = simulation
        self._period = 1.0 / config['solver.frame_rate']   # read-only: fixed for the node
        # where stamps lie: ``time_base.stamp_offset_ns`` + simulation time (0 unless the node
        # follows an external /clock: ship_sim.ros.pacing.ClockFollower)
        self.time_base: Any = _SIMULATION_TIME
        self._out: dict[str, Any] = {}
        # the hull and sea markers as serialised bytes ((layout key, SerializedMessage), or
        # (key, None) when that layout could not be serialised: then message objects)
        self._marker_bytes: dict[str, tuple] = {}
        self._static: Optional[tuple] = None   # the fixed transforms last sent on /tf_static
        self._grid_cache: Optional[tuple[float, Any]] = None   # (time, grid) of this frame
        self._rerun = (RerunLog(config['rerun_path'], simulation,
                                recording_name=node.get_fully_qualified_name())
                       if config['rerun_path'] else None)        # a Rerun recording (.rrd)
        for topic in PUBLISHED:
            if topic.requires in _SWITCHES and not config[topic.requires]:
                continue
            try:
                message = message_class(topic.type)
            except ImportError:
                if topic.name not in OPTIONAL_TOPICS:
                    raise
                package = topic.type.split('/')[0]
                node.get_logger().info(f'{package} is not installed: not publishing '
                                       f'{topic.name} ({OPTIONAL_TOPICS[topic.name]}).')
                continue
            self._out[topic.name] = node.create_publisher(message, topic.name,
                                                          qos_profile(topic.qos))
        self._sensors = (SensorSuite(config, simulation.hull.center_of_mass)
                         if config['imu.enabled'] or config['gps.enabled'] else None)
        for topic in SENSOR_TOPICS:     # only the enabled sensors' topics exist
            if config[topic.requires]:
                self._out[topic.name] = node.create_publisher(
                    message_class(topic.type), topic.name, qos_profile(topic.qos))

    def frame(self, state: Any, config: Mapping[str, Any],
              previous_time: Optional[float] = None, force: bool = False) -> None:
        """``/clock`` and the topics due at ``state`` (``force``: all that are enabled)."""
        now = state.time
        previous = now - self._period if previous_time is None else previous_time
        header_stamp = stamp(now, self.time_base.stamp_offset_ns)
        clock = self._out.get('/clock')
        if clock is not None:
            clock.publish(Clock(clock=header_stamp))
        due = due_topics(previous, now, config, force)
        if due.state:
            self.state(state, header_stamp, config)
        self.static_frames(header_stamp, config)
        if due.wave_height:
            self.wave_height(now, header_stamp, config)
        if due.hull:
            self.hull(header_stamp, config)
        sea_rate = config['sea_view.rate']
        if sea_rate > 0.0 and (force or crossed(previous, now, sea_rate)):
            self.sea(state, header_stamp, config)
        if self._sensors is not None:
            self.sensors(state, header_stamp, config)
        if self._rerun is not None:
            self._rerun.frame(state)

    def state(self, state: Any, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """pose, twist and twist_stamped, odom, wrench and /tf of ``state`` (REP 105).

        Pose, odometry and /tf are those of ``base_link`` (the mesh origin) in ``odom``; the
        twists are ``base_link``'s in its own axes; the wrench (torque about the centre of
        mass) is in ``center_of_mass`` (:mod:`ship_sim.ros.frames`).
        """
        names = frames.frame_names(config)
        frame_id, child = names.odom, names.base_link
        center_of_mass = self._simulation.hull.center_of_mass
        origin, orientation = frames.base_link_pose(state.position, state.orientation,
                                                    center_of_mass)
        pose = PoseStamped()
        pose.header.stamp = header_stamp
        pose.header.frame_id = frame_id
        _fill_pose(pose.pose, origin, orientation)
        self._out['pose'].publish(pose)

        body_v, body_w = frames.base_link_twist(state.orientation, state.velocity,
                                                state.angular_velocity, center_of_mass)
        twist = Twist()
        _fill_vector(twist.linear, body_v)
        _fill_vector(twist.angular, body_w)
        self._out['twist'].publish(twist)

        twist_stamped = TwistStamped(twist=twist)   # the same body-frame twist, stamped
        twist_stamped.header.stamp = header_stamp
        twist_stamped.header.frame_id = child
        self._out['twist_stamped'].publish(twist_stamped)

        odom = Odometry()
        odom.header = pose.header
        odom.child_frame_id = child
        odom.pose.pose = pose.pose
        odom.pose.covariance = telemetry.ODOM_POSE_COVARIANCE
        odom.twist.twist = twist
        odom.twist.covariance = telemetry.ODOM_TWIST_COVARIANCE
        self._out['odom'].publish(odom)

        wrench = WrenchStamped()
        wrench.header.stamp = header_stamp
        wrench.header.frame_id = names.center_of_mass
        force, torque = frames.center_of_mass_wrench(state.orientation, state.force,
                                                     state.torque)
        _fill_vector(wrench.wrench.force, force)
        _fill_vector(wrench.wrench.torque, torque)
        self._out['wrench'].publish(wrench)

        tf = self._out.get('/tf')
        if tf is not None:
            transform = TransformStamped()
            transform.header = pose.header
            transform.child_frame_id = child
            _fill_vector(transform.transform.translation, origin)
            _fill_quaternion(transform.transform.rotation, orientation)
            tf.publish(tf.msg_type(transforms=[transform]))

    def static_frames(self, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """The latched ``/tf_static`` (base_link -> center_of_mass and the sensor mounts),
        sent first and again whenever it changes (a repainted mass, a renamed frame)."""
        tf_static = self._out.get('/tf_static')
        if tf_static is None:
            return
        fixed = frames.static_transforms(config, self._simulation.hull.center_of_mass)
        if fixed == self._static:
            return
        transforms = []
        for entry in fixed:
            transform = TransformStamped(child_frame_id=entry.child)
            transform.header.stamp = header_stamp
            transform.header.frame_id = entry.parent
            _fill_vector(transform.transform.translation, entry.translation)
            transform.transform.rotation.w = 1.0
            transforms.append(transform)
        tf_static.publish(tf_static.msg_type(transforms=transforms))
        self._static = fixed

    def wave_info(self) -> None:
        """The latched ``wave_height/info``: where the grid lies in the world."""
        ocean = self._simulation.ocean
        geometry = telemetry.grid_geometry(ocean.grid_size, ocean.patch_size, ocean.sea_level)
        info = MapMetaData(resolution=geometry.resolution, width=geometry.width,
                           height=geometry.height)
        info.map_load_time = stamp(self._simulation.state.time, self.time_base.stamp_offset_ns)
        _fill_vector(info.origin.position, geometry.origin)
        info.origin.orientation.w = 1.0
        self._out['wave_height/info'].publish(info)

    def wave_height(self, now: float, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """The ``32FC1`` height grid at simulation time ``now``."""
        image = telemetry.grid_image(self._grid(now))
        msg = Image(height=image.height, width=image.width, encoding=image.encoding,
                    is_bigendian=image.is_bigendian, step=image.step)
        msg.header.stamp = header_stamp
        msg.header.frame_id = config['frame_id']
        msg.data = image.data  # bytes: no per-element Python list
        self._out['wave_height'].publish(msg)

    def _grid(self, now: float) -> Any:
        """The height grid at ``now``, computed once per frame for wave_height and sea."""
        if self._grid_cache is None or self._grid_cache[0] != now:
            self._grid_cache = (now, self._simulation.wave_height_grid(now))
        return self._grid_cache[1]

    def hull(self, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """The latched, frame-locked hull marker in ``child_frame_id`` (:mod:`.markers`).

        Its points (mesh coordinates) never change, so the message is serialised once (again
        when ``child_frame_id`` changes) and only its stamp is rewritten; RViz places it by
        ``/tf``.
        """
        ns = self._node.get_name()
        serialized = self._serialized('hull', config['child_frame_id'], lambda: (
            markers.serialized_hull(self._simulation.hull, config, ns)))
        if serialized is None:
            marker = markers.hull_marker(self._simulation.hull, config, ns)
            marker.header.stamp = header_stamp
            self._out['hull'].publish(marker)
            return
        serialized.write('stamp', (header_stamp.sec, header_stamp.nanosec))
        self._out['hull'].publish(serialized.data())

    def sea(self, state: Any, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """The ``sea`` marker: the sea around the ship at ``state``, in ``frame_id``; its bytes
        are made once per window size and frame, then stamp, points and colours rewritten."""
        ns = self._node.get_name()
        points, colors = markers.sea_corners(self._grid(state.time), self._simulation.ocean,
                                             state.position, config)
        serialized = self._serialized('sea', (len(points), config['frame_id']), lambda: (
            markers.serialized_sea(len(points), config, ns)))
        if serialized is None:
            marker = markers.sea_message(points, colors, config, ns)
            marker.header.stamp = header_stamp
            self._out['sea'].publish(marker)
            return
        serialized.write('stamp', (header_stamp.sec, header_stamp.nanosec))
        serialized.write('points', points)
        serialized.write('colors', colors)
        self._out['sea'].publish(serialized.data())

    def _serialized(self, name: str, key: Any, make: Any) -> Optional[Any]:
        """The marker ``name``'s serialised bytes for layout ``key`` (made by ``make``), or
        None when they cannot be made (said once; the marker is then sent as a message)."""
        cached = self._marker_bytes.get(name)
        if cached is not None and cached[0] == key:
            return cached[1]
        try:
            serialized = make()
        except ValueError as error:
            self._node.get_logger().warning(f'publishing the {name} marker as a message '
                                            f'object (slower): {error}')
            serialized = None
        self._marker_bytes[name] = (key, serialized)
        return serialized

    def sensors(self, state: Any, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """``imu``, ``gps/fix`` and ``gps/vel`` when due (:mod:`ship_sim.sensors.suite`), stamped
        with the time of the frame they describe (``header_stamp``, the frame's pose stamp)."""
        readings = self._sensors.update(state, config)
        if readings.imu is not None:
            imu, sample = self._out['imu'], readings.imu
            msg = imu.msg_type()
            msg.header.stamp = header_stamp
            msg.header.frame_id = config['imu.frame_id']
            _fill_quaternion(msg.orientation, sample.orientation)
            _fill_vector(msg.angular_velocity, sample.angular_velocity)
            _fill_vector(msg.linear_acceleration, sample.linear_acceleration)
            msg.orientation_covariance = sample.orientation_covariance
            msg.angular_velocity_covariance = sample.angular_velocity_covariance
            msg.linear_acceleration_covariance = sample.linear_acceleration_covariance
            imu.publish(msg)
        if readings.gnss is not None:
            fix_out, sample = self._out['gps/fix'], readings.gnss
            fix = fix_out.msg_type(latitude=sample.latitude, longitude=sample.longitude,
                                   altitude=sample.altitude)
            fix.header.stamp = header_stamp
            fix.header.frame_id = config['gps.frame_id']
            fix.status.status = type(fix.status).STATUS_FIX
            fix.status.service = type(fix.status).SERVICE_GPS
            fix.position_covariance = sample.position_covariance
            fix.position_covariance_type = fix_out.msg_type.COVARIANCE_TYPE_DIAGONAL_KNOWN
            fix_out.publish(fix)
            vel_out = self._out['gps/vel']
            vel = vel_out.msg_type()
            vel.header.stamp = header_stamp
            vel.header.frame_id = config['frame_id']     # ENU world axes
            _fill_vector(vel.twist.twist.linear, sample.velocity)
            vel.twist.covariance = sample.velocity_covariance
            vel_out.publish(vel)

    def close(self) -> None:
        """Close the Rerun recording, if any (the node's ``destroy_node``)."""
        if self._rerun is not None:
            self._rerun.close()
            self._rerun = None

    def diagnostics(self, report: StatusReport, sim_time: float) -> None:
        """``/diagnostics``: one status ``<node>: simulation`` carrying ``report``."""
        name = self._node.get_fully_qualified_name()
        status = DiagnosticStatus(level=_LEVELS[report.level], name=f'{name}: simulation',
                                  hardware_id=name, message=report.message)
        status.values = [KeyValue(key=key, value=value) for key, value in report.values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp(sim_time, self.time_base.stamp_offset_ns)
        self._out['/diagnostics'].publish(array)


def _fill_vector(target: Any, values: Sequence[float]) -> None:
    target.x, target.y, target.z = float(values[0]), float(values[1]), float(values[2])


def _fill_quaternion(target: Any, values: Sequence[float]) -> None:
    target.x, target.y = float(values[0]), float(values[1])
    target.z, target.w = float(values[2]), float(values[3])


def _fill_pose(pose: Any, position: Sequence[float], orientation: Sequence[float]) -> None:
    _fill_vector(pose.position, position)
    _fill_quaternion(pose.orientation, orientation)
