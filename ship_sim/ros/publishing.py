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
from geometry_msgs.msg import (Point, PoseStamped, TransformStamped, Twist, TwistStamped,
                               WrenchStamped)
from nav_msgs.msg import MapMetaData, Odometry
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Image
from visualization_msgs.msg import Marker

from ship_sim.ros import telemetry
from ship_sim.ros.interfaces import message_class, qos_profile
from ship_sim.ros.pacing import due_topics
from ship_sim.ros.status import ERROR, OK, StatusReport, WARN
from ship_sim.ros.topics import PUBLISHED, SENSOR_TOPICS
from ship_sim.sensors.suite import SensorSuite

# Topics whose message package may be missing (a real ROS install has tf2_msgs; the
# ros-jazzy-* wheels do not): without it the node skips the topic and says why.
OPTIONAL_TOPICS = {'/tf': 'odom carries the same transform'}
_LEVELS = {OK: DiagnosticStatus.OK, WARN: DiagnosticStatus.WARN, ERROR: DiagnosticStatus.ERROR}


def stamp(seconds: float) -> Time:
    """``builtin_interfaces/Time`` of a simulation time (s)."""
    nanoseconds = int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


class Publishing:
    """Publishers of ``node`` for the topics of ``PUBLISHED``, fed from ``simulation``."""

    def __init__(self, node: Node, simulation: Any, config: Mapping[str, Any]) -> None:
        self._node = node
        self._simulation = simulation
        self._period = 1.0 / config['solver.frame_rate']   # read-only: fixed for the node
        self._out: dict[str, Any] = {}
        self._hull_marker: Optional[Marker] = None
        for topic in PUBLISHED:
            if topic.name == '/clock' and not config['publish_clock']:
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
        header_stamp = stamp(now)
        clock = self._out.get('/clock')
        if clock is not None:
            clock.publish(Clock(clock=header_stamp))
        due = due_topics(previous, now, config, force)
        if due.state:
            self.state(state, header_stamp, config)
        if due.wave_height:
            self.wave_height(now, header_stamp, config)
        if due.hull:
            self.hull(header_stamp, config)
        if self._sensors is not None:
            self.sensors(state, header_stamp, config)

    def state(self, state: Any, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """pose, twist and twist_stamped (body frame), odom, wrench and /tf of ``state``."""
        frame_id, child = config['frame_id'], config['child_frame_id']
        pose = PoseStamped()
        pose.header.stamp = header_stamp
        pose.header.frame_id = frame_id
        _fill_pose(pose.pose, state.position, state.orientation)
        self._out['pose'].publish(pose)

        body_v, body_w = telemetry.body_twist(state.orientation, state.velocity,
                                              state.angular_velocity)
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
        wrench.header = pose.header
        _fill_vector(wrench.wrench.force, state.force)
        _fill_vector(wrench.wrench.torque, state.torque)
        self._out['wrench'].publish(wrench)

        tf = self._out.get('/tf')
        if tf is not None:
            transform = TransformStamped()
            transform.header = pose.header
            transform.child_frame_id = child
            _fill_vector(transform.transform.translation, state.position)
            _fill_quaternion(transform.transform.rotation, state.orientation)
            tf.publish(tf.msg_type(transforms=[transform]))

    def wave_info(self) -> None:
        """The latched ``wave_height/info``: where the grid lies in the world."""
        ocean = self._simulation.ocean
        geometry = telemetry.grid_geometry(ocean.grid_size, ocean.patch_size, ocean.sea_level)
        info = MapMetaData(resolution=geometry.resolution, width=geometry.width,
                           height=geometry.height)
        info.map_load_time = stamp(self._simulation.state.time)
        _fill_vector(info.origin.position, geometry.origin)
        info.origin.orientation.w = 1.0
        self._out['wave_height/info'].publish(info)

    def wave_height(self, now: float, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """The ``32FC1`` height grid at simulation time ``now``."""
        image = telemetry.grid_image(self._simulation.wave_height_grid(now))
        msg = Image(height=image.height, width=image.width, encoding=image.encoding,
                    is_bigendian=image.is_bigendian, step=image.step)
        msg.header.stamp = header_stamp
        msg.header.frame_id = config['frame_id']
        msg.data = image.data  # bytes: no per-element Python list
        self._out['wave_height'].publish(msg)

    def hull(self, header_stamp: Time, config: Mapping[str, Any]) -> None:
        """The render mesh as a TRIANGLE_LIST in the body frame, placed by ``marker.pose``.

        The points (model frame relative to the centre of mass) never change, so the message
        is built once and only its stamp and pose are updated: the world vertices are
        ``pose * points`` = :meth:`Simulation.render_vertices` (thesis 2.6).
        """
        marker = self._hull_marker
        if marker is None:
            hull = self._simulation.hull
            body = telemetry.hull_triangles(
                hull.render_vertices - hull.center_of_mass, hull.render_faces)
            marker = Marker(ns=self._node.get_name(), id=0, type=Marker.TRIANGLE_LIST,
                            action=Marker.ADD)
            marker.scale.x = marker.scale.y = marker.scale.z = 1.0
            marker.color.r, marker.color.g, marker.color.b, marker.color.a = \
                telemetry.HULL_COLOR
            marker.points = [Point(x=x, y=y, z=z) for x, y, z in body.tolist()]
            self._hull_marker = marker
        state = self._simulation.state
        marker.header.stamp = header_stamp
        marker.header.frame_id = config['frame_id']
        _fill_pose(marker.pose, state.position, state.orientation)
        self._out['hull'].publish(marker)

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

    def diagnostics(self, report: StatusReport, sim_time: float) -> None:
        """``/diagnostics``: one status ``<node>: simulation`` carrying ``report``."""
        name = self._node.get_fully_qualified_name()
        status = DiagnosticStatus(level=_LEVELS[report.level], name=f'{name}: simulation',
                                  hardware_id=name, message=report.message)
        status.values = [KeyValue(key=key, value=value) for key, value in report.values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp(sim_time)
        self._out['/diagnostics'].publish(array)


def _fill_vector(target: Any, values: Sequence[float]) -> None:
    target.x, target.y, target.z = float(values[0]), float(values[1]), float(values[2])


def _fill_quaternion(target: Any, values: Sequence[float]) -> None:
    target.x, target.y = float(values[0]), float(values[1])
    target.z, target.w = float(values[2]), float(values[3])


def _fill_pose(pose: Any, position: Sequence[float], orientation: Sequence[float]) -> None:
    _fill_vector(pose.position, position)
    _fill_quaternion(pose.orientation, orientation)
