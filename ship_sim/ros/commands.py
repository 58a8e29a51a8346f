"""The vessel's command topics: ``cmd_vel``, per-thruster thrust, azimuth and rudder angles.

Only in ``control.mode`` actuators (``Simulation.vessel`` is a
:class:`ship_sim.vessel.model.Vessel`).  :class:`VesselTopics` subscribes, for the node:

- ``cmd_vel``: ``geometry_msgs/TwistStamped`` in ``child_frame_id`` (``base_link``; an empty
  frame id is taken as it) -- or plain ``geometry_msgs/Twist`` with ``cmd_vel_stamped``
  false, the switch teleop_twist_keyboard and Nav2 offer -- sets the body surge (linear.x),
  sway (linear.y) and yaw-rate (angular.z) targets of the vessel's velocity controller;
- ``thrusters/<name>/thrust`` (``std_msgs/Float64``, N, the gz-sim Thruster / VRX
  convention) for every thruster and azimuth thruster, ``thrusters/<name>/angle`` (rad) for
  every azimuth, ``rudders/<name>/angle`` (rad) for every rudder: direct commands that
  override the thrust allocation for that actuator.

Each message is validated (NaN and Inf cross DDS untouched: finite, a body frame, speeds
below :data:`MAX_SPEED` / :data:`MAX_YAW_RATE`; thrust and angle inside the actuator's
limits, checked by the vessel) and applied at once -- storing a command costs no simulation
work.  A refused one changes nothing and is counted (``rejected_commands``).  Commands that
go quiet for ``command_timeout`` s of **simulation time** time out: the direct commands are
cleared and the velocity target dropped, then ``pid.on_timeout`` decides: ``'hold'`` holds
station where the ship is, ``'stop'`` sets every actuator to zero.

Published: ``actuators/state`` (``sensor_msgs/JointState``: per actuator, ``position`` the
azimuth or rudder angle in rad, ``effort`` the thrust in N -- the actual, lagged values) and
a ``<node>: actuators`` status on ``/diagnostics`` (WARN while the allocation saturates).
"""
from __future__ import annotations

import math
from typing import Any, Callable, Optional, Sequence

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Twist, TwistStamped
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from ship_sim.errors import ShipSimError
from ship_sim.ros.interfaces import qos_profile
from ship_sim.ros.topics import VESSEL_TOPICS_BY_NAME

# Sanity bounds for cmd_vel (a ship beyond them is a unit mistake or garbage).
MAX_SPEED = 50.0       # m/s surge or sway (~100 knots)
MAX_YAW_RATE = 5.0     # rad/s


class CommandRejected(ShipSimError):
    """An incoming command message was refused (one sentence says why)."""


def check_cmd_vel(linear: Sequence[float], angular: Sequence[float], frame_id: Optional[str],
                  body_frame: str) -> tuple[float, float, float]:
    """Validate a ``cmd_vel``; return (surge m/s, sway m/s, yaw rate rad/s) or raise."""
    if frame_id is not None and frame_id not in ('', body_frame):
        raise CommandRejected(f"cmd_vel is in frame '{frame_id}'; the body frame "
                              f"'{body_frame}' (or an empty frame id) was expected.")
    values = [float(v) for v in (*linear, *angular)]
    if not all(math.isfinite(v) for v in values):
        raise CommandRejected(f'cmd_vel must be finite, got linear {list(linear)} and angular '
                              f'{list(angular)}.')
    surge, sway, yaw_rate = values[0], values[1], values[5]
    if max(abs(surge), abs(sway)) > MAX_SPEED:
        raise CommandRejected(f'cmd_vel speed must be at most {MAX_SPEED:g} m/s, got surge '
                              f'{surge:g} and sway {sway:g} m/s.')
    if abs(yaw_rate) > MAX_YAW_RATE:
        raise CommandRejected(f'cmd_vel yaw rate must be at most {MAX_YAW_RATE:g} rad/s, got '
                              f'{yaw_rate:g} rad/s.')
    return surge, sway, yaw_rate


def actuator_topics(actuators: Sequence[Any]) -> list[tuple[str, str, str]]:
    """(topic, actuator name, quantity 'thrust' | 'angle') for every commandable quantity."""
    topics = []
    for actuator in actuators:
        if actuator.kind in ('thruster', 'azimuth'):
            topics.append((f'thrusters/{actuator.name}/thrust', actuator.name, 'thrust'))
        if actuator.kind == 'azimuth':
            topics.append((f'thrusters/{actuator.name}/angle', actuator.name, 'angle'))
        if actuator.kind == 'rudder':
            topics.append((f'rudders/{actuator.name}/angle', actuator.name, 'angle'))
    return topics


class CommandBoard:
    """The commands in force, when each last arrived (sim time), and the refusals.

    No rclpy: the node's callbacks hand it plain numbers.  Keys are ``'cmd_vel'`` and
    ``(actuator name, quantity)``.
    """

    def __init__(self, vessel: Any) -> None:
        self.vessel = vessel
        self.received: dict[Any, float] = {}
        self.rejected = 0

    def offer_cmd_vel(self, linear: Sequence[float], angular: Sequence[float],
                      frame_id: Optional[str], body_frame: str, sim_time: float) -> None:
        """Set the body velocity target; raises CommandRejected / ShipSimError (counted)."""
        try:
            surge, sway, yaw_rate = check_cmd_vel(linear, angular, frame_id, body_frame)
            self.vessel.set_body_velocity_target(surge, sway, yaw_rate)
        except ShipSimError:
            self.rejected += 1
            raise
        self.received['cmd_vel'] = float(sim_time)

    def offer_actuator(self, name: str, quantity: str, value: float, sim_time: float) -> None:
        """A direct thrust (N) or angle (rad) command; raises ShipSimError (counted)."""
        kind = next(a.kind for a in self.vessel.actuators if a.name == name)
        command: Callable[[str, float], None] = (
            self.vessel.command_thrust if quantity == 'thrust' else
            self.vessel.command_rudder if kind == 'rudder' else self.vessel.command_azimuth)
        try:
            if not math.isfinite(float(value)):
                raise CommandRejected(f"{'thrust' if quantity == 'thrust' else 'angle'} "
                                      f"command for '{name}' must be finite, got {value}.")
            command(name, float(value))
        except ShipSimError:
            self.rejected += 1
            raise
        self.received[(name, quantity)] = float(sim_time)

    def expire(self, sim_time: float, timeout: float) -> list[Any]:
        """Drop the commands older than ``timeout`` s of sim time (0 = never); their keys."""
        if timeout <= 0.0:
            return []
        stale = [key for key, at in self.received.items() if sim_time - at > timeout]
        for key in stale:
            del self.received[key]
            if key == 'cmd_vel':
                self.vessel.clear_velocity_target()
            else:
                self.vessel.clear_commands(key[0])
                self.received.pop((key[0], 'angle' if key[1] == 'thrust' else 'thrust'), None)
        return stale

    def clear(self) -> None:
        """Forget every command (``~/reset``, a new topic target)."""
        self.received.clear()


class VesselTopics:
    """Subscriptions and publishers of the vessel topics for ``node`` (see the module doc)."""

    def __init__(self, node: Node, simulation: Any, config: Any,
                 warn: Callable[[str], None]) -> None:
        self._node = node
        self._simulation = simulation
        self._warn = warn
        vessel = simulation.vessel
        self.board = CommandBoard(vessel)
        stamped = bool(config['cmd_vel_stamped'])
        cmd_vel = VESSEL_TOPICS_BY_NAME['cmd_vel']
        node.create_subscription(TwistStamped if stamped else Twist, 'cmd_vel',
                                 self._on_cmd_vel_stamped if stamped else self._on_cmd_vel,
                                 qos_profile(cmd_vel.qos))
        command_qos = qos_profile(VESSEL_TOPICS_BY_NAME['thrusters/<name>/thrust'].qos)
        for topic, name, quantity in actuator_topics(vessel.actuators):
            node.create_subscription(
                Float64, topic,
                lambda msg, name=name, quantity=quantity: self._on_actuator(name, quantity, msg),
                command_qos)
        state_qos = qos_profile(VESSEL_TOPICS_BY_NAME['actuators/state'].qos)
        self._state = node.create_publisher(JointState, 'actuators/state', state_qos)
        self._diagnostics = node.create_publisher(DiagnosticArray, '/diagnostics', state_qos)

    # --- incoming ---------------------------------------------------------------------------
    def _on_cmd_vel(self, msg: Twist) -> None:
        self._cmd_vel(msg, None)

    def _on_cmd_vel_stamped(self, msg: TwistStamped) -> None:
        self._cmd_vel(msg.twist, msg.header.frame_id)

    def _cmd_vel(self, twist: Twist, frame_id: Optional[str]) -> None:
        v, w = twist.linear, twist.angular
        self._offer(self.board.offer_cmd_vel, (v.x, v.y, v.z), (w.x, w.y, w.z), frame_id,
                    self._node.config['child_frame_id'], self._simulation.state.time)

    def _on_actuator(self, name: str, quantity: str, msg: Float64) -> None:
        self._offer(self.board.offer_actuator, name, quantity, msg.data,
                    self._simulation.state.time)

    def _offer(self, offer: Callable[..., None], *fields: Any) -> None:
        try:
            offer(*fields)
        except ShipSimError as error:
            self._warn(f'{error} (ignored; {self.board.rejected} rejected commands so far)')

    # --- each frame -------------------------------------------------------------------------
    def expire(self, timeout: float, on_timeout: str) -> Optional[str]:
        """Time out quiet commands; a sentence for the log when some did, else None."""
        stale = self.board.expire(self._simulation.state.time, timeout)
        if not stale:
            return None
        vessel = self._simulation.vessel
        if on_timeout == 'hold':
            vessel.hold_station(self._simulation)
        else:
            vessel.stop()
        names = ', '.join('cmd_vel' if key == 'cmd_vel' else f'{key[0]} {key[1]}'
                          for key in stale)
        return (f'commands not refreshed within command_timeout = {timeout:g} s of sim time '
                f"({names}; pid.on_timeout = '{on_timeout}'): "
                + ('holding station where the ship is.' if on_timeout == 'hold' else
                   'actuators to zero.'))

    def publish_state(self, stamp: Any) -> None:
        """``actuators/state``: the actual thrust and angle of every actuator."""
        state = self._simulation.vessel.actuator_state()
        msg = JointState()
        msg.header.stamp = stamp
        msg.header.frame_id = self._node.config['child_frame_id']
        msg.name = list(state)
        msg.position = [float(state[name]['angle']) for name in state]
        msg.effort = [float(state[name]['thrust']) for name in state]
        self._state.publish(msg)

    def publish_diagnostics(self, stamp: Any) -> None:
        """``/diagnostics`` status ``<node>: actuators``: saturation, demand and achieved."""
        vessel = self._simulation.vessel
        report = vessel.last_saturation
        saturated = bool(getattr(report, 'saturated', False))
        name = self._node.get_fully_qualified_name()
        at_limit = ', '.join(getattr(report, 'actuators', ()) or ())
        status = DiagnosticStatus(
            level=DiagnosticStatus.WARN if saturated else DiagnosticStatus.OK,
            name=f'{name}: actuators', hardware_id=name,
            message=(f'saturated ({at_limit})' if saturated else 'within limits'))
        values = {'saturated': str(saturated).lower(), 'saturated_actuators': at_limit,
                  'rejected_commands': str(self.board.rejected)}
        for key in ('demand', 'achieved'):
            vector = getattr(report, key, None)
            if vector is not None:
                values[key] = ' '.join(f'{float(x):.6g}' for x in vector)
        for actuator, entry in vessel.actuator_state().items():
            values[f'{actuator}.thrust'] = f"{float(entry['thrust']):.6g}"
            values[f'{actuator}.angle'] = f"{float(entry['angle']):.6g}"
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp
        self._diagnostics.publish(array)
