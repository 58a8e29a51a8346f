"""The node's topic contract, written once (no rclpy here).

:data:`PUBLISHED` lists every topic :class:`ship_sim.ros.node.ShipSimNode` publishes -- name,
message type, QoS and the parameter that schedules it -- and :data:`SUBSCRIBED` the target
topics it listens to.  The node creates its publishers and subscriptions from these tables;
the offline bag writer (:mod:`ship_sim.io.bag`, ``ship-sim run``) records the ``recorded``
topics under the same names, types and offered QoS; the topic tables of ``docs/ros.md``
describe them.

Names without a leading ``/`` are relative: a namespace (``/ship1``) or a remap places them.
Types are ROS 2 interface names (``pkg/msg/Name``), the keys of the rosbags type store.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

# The node's default name; also the namespace of its hull marker (live and in bags).
NODE_NAME = 'ship_sim'


@dataclass(frozen=True)
class Qos:
    """A QoS profile in plain terms: keep-last ``depth``, reliability and durability."""

    depth: int
    reliable: bool = True
    transient_local: bool = False

    def describe(self) -> str:
        """The wording of ``docs/ros.md``, e.g. ``reliable, volatile, 10``."""
        return ', '.join((
            'reliable' if self.reliable else 'best effort',
            'transient local' if self.transient_local else 'volatile', str(self.depth)))


# State topics: reliable + volatile, depth 10 -- a default subscriber, RViz and
# `ros2 bag record` all connect.  Geometry that changes rarely (grid info, hull) is latched:
# transient local, so a late subscriber gets the last message.  Target subscriptions are best
# effort: they accept reliable and best-effort publishers.  /tf keeps 100 (many frames).
STATE = Qos(depth=10)
LATCHED = Qos(depth=1, transient_local=True)
TARGET = Qos(depth=10, reliable=False)
TF = Qos(depth=100)
# An external /clock the node follows (use_sim_time, publish_clock false): best effort, the
# latest reading only, as rclpy's own time source subscribes.
CLOCK_IN = Qos(depth=1, reliable=False)


@dataclass(frozen=True)
class Topic:
    """One topic of the contract.

    ``rate`` names the parameter that schedules it (a rate in Hz; for ``/diagnostics`` the
    period ``diagnostics_period`` in s; ``None``: every frame, or once for
    ``wave_height/info``).  ``requires`` names a parameter that must be non-zero (true) for
    the topic to carry anything, so a bag leaves it out otherwise.  ``recorded`` says whether
    ``ship-sim run`` writes it into its bag (``/diagnostics`` is wall-clock status, it has no
    offline counterpart).
    """

    name: str
    type: str
    qos: Qos
    rate: Optional[str] = None
    requires: Optional[str] = None
    recorded: bool = True


PUBLISHED: tuple[Topic, ...] = (
    Topic('/clock', 'rosgraph_msgs/msg/Clock', STATE, requires='publish_clock'),
    Topic('pose', 'geometry_msgs/msg/PoseStamped', STATE, rate='publish_rate'),
    Topic('twist', 'geometry_msgs/msg/Twist', STATE, rate='publish_rate'),
    Topic('twist_stamped', 'geometry_msgs/msg/TwistStamped', STATE, rate='publish_rate'),
    Topic('odom', 'nav_msgs/msg/Odometry', STATE, rate='publish_rate'),
    Topic('wrench', 'geometry_msgs/msg/WrenchStamped', STATE, rate='publish_rate'),
    Topic('wave_height', 'sensor_msgs/msg/Image', STATE, rate='wave_height_rate',
          requires='wave_height_rate'),
    Topic('wave_height/info', 'nav_msgs/msg/MapMetaData', LATCHED,
          requires='wave_height_rate'),
    Topic('hull', 'visualization_msgs/msg/Marker', LATCHED, rate='hull_rate',
          requires='hull_rate'),
    # the sea around the ship for RViz/Foxglove (ship_sim/ros/markers.py); bags carry the
    # whole grid (wave_height) instead, and `ship-sim run --rerun` the same sea mesh
    Topic('sea', 'visualization_msgs/msg/Marker', STATE, rate='sea_view.rate',
          requires='sea_view.rate', recorded=False),
    # REP 105 transforms (ship_sim/ros/frames.py): odom -> base_link at the pose rate, and
    # base_link -> center_of_mass / imu_link / gps_link latched (re-sent when they change)
    Topic('/tf', 'tf2_msgs/msg/TFMessage', TF, rate='publish_rate', requires='publish_tf'),
    Topic('/tf_static', 'tf2_msgs/msg/TFMessage', LATCHED, requires='publish_tf'),
    Topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', STATE,
          rate='diagnostics_period',
          recorded=False),
)

# The simulated sensors (ship_sim/sensors/): published and recorded only when enabled (their
# ``requires``), so a default node offers exactly PUBLISHED.  Sensor data: reliable, volatile.
SENSOR_TOPICS: tuple[Topic, ...] = (
    Topic('imu', 'sensor_msgs/msg/Imu', STATE, rate='imu.rate', requires='imu.enabled'),
    Topic('gps/fix', 'sensor_msgs/msg/NavSatFix', STATE, rate='gps.rate',
          requires='gps.enabled'),
    Topic('gps/vel', 'geometry_msgs/msg/TwistWithCovarianceStamped', STATE, rate='gps.rate',
          requires='gps.enabled'),
)

SUBSCRIBED: tuple[Topic, ...] = (
    Topic('target_pose', 'geometry_msgs/msg/PoseStamped', TARGET),
    Topic('target_velocity', 'geometry_msgs/msg/Twist', TARGET),
    Topic('target_velocity_stamped', 'geometry_msgs/msg/TwistStamped', TARGET),
)

# The vessel's topics (ship_sim/ros/commands.py): only in control.mode actuators.  The
# per-actuator topics exist once per actuator of that kind (<name> its name); cmd_vel is plain
# geometry_msgs/Twist with cmd_vel_stamped false.  /diagnostics gains a status '<node>:
# actuators'.  Commands are best effort like the targets (they accept either publisher).
VESSEL_TOPICS: tuple[Topic, ...] = (
    Topic('cmd_vel', 'geometry_msgs/msg/TwistStamped', TARGET, recorded=False),
    Topic('thrusters/<name>/thrust', 'std_msgs/msg/Float64', TARGET, recorded=False),
    Topic('thrusters/<name>/angle', 'std_msgs/msg/Float64', TARGET, recorded=False),
    Topic('rudders/<name>/angle', 'std_msgs/msg/Float64', TARGET, recorded=False),
    Topic('actuators/state', 'sensor_msgs/msg/JointState', STATE, recorded=False),
    Topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray', STATE,
          rate='diagnostics_period', recorded=False),
)

PUBLISHED_BY_NAME: dict[str, Topic] = {topic.name: topic for topic in PUBLISHED}
VESSEL_TOPICS_BY_NAME: dict[str, Topic] = {topic.name: topic for topic in VESSEL_TOPICS}
SUBSCRIBED_BY_NAME: dict[str, Topic] = {topic.name: topic for topic in SUBSCRIBED}
SENSOR_TOPICS_BY_NAME: dict[str, Topic] = {topic.name: topic for topic in SENSOR_TOPICS}
