"""A live topic recorder writing the same MCAP rosbag2 bags as ``ship-sim run`` (no rosbag2).

For installs without ``ros2 bag`` (this module imports rclpy): an rclpy node discovers the
topics (all, or the ones named), subscribes with ``raw=True`` (serialized CDR, never decoded
and re-encoded) and writes every message through :class:`ship_sim.io.bag.BagFile` (MCAP,
metadata version 9) until Ctrl-C or the duration ends.  As rosbag2 does, the subscription
QoS adapts to the publishers found in the graph (``get_publishers_info_by_topic``): reliable
only if every publisher is reliable, transient local only if every publisher is, so latched
topics (``wave_height/info``, ``hull``) arrive and a best-effort publisher still connects;
the publishers' offered QoS profiles are stored in the bag.  Type names come from the graph.

Log times are the recorder's receive times: system time, or simulation time (``/clock``)
with ``use_sim_time``.  Without topics named, everything is recorded except hidden topics
and the ROS infrastructure topics ``/rosout`` and ``/parameter_events``.
"""
from __future__ import annotations

import signal
import time
from typing import Any, Callable, Optional, Sequence

import rclpy
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)
from rclpy.signals import SignalHandlerOptions
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                QosReliability, QosTime)

from ship_sim.errors import ShipSimError
from ship_sim.io.bag import BagFile, TYPESTORE
from ship_sim.ros.interfaces import message_class

INFRASTRUCTURE = ('/rosout', '/parameter_events')
DISCOVERY_PERIOD = 0.25  # s between graph queries for new topics or publishers


def _qos_time(duration: Any) -> QosTime:
    nanoseconds = int(duration.nanoseconds)
    return QosTime(sec=nanoseconds // 1_000_000_000, nsec=nanoseconds % 1_000_000_000)


def offered_profile(profile: Any) -> Qos:
    """A publisher endpoint's rclpy QoSProfile as rosbag2 stores it (history unknown, depth 0)."""
    reliability = {ReliabilityPolicy.RELIABLE: QosReliability.RELIABLE,
                   ReliabilityPolicy.BEST_EFFORT: QosReliability.BEST_EFFORT}.get(
        profile.reliability, QosReliability.UNKNOWN)
    durability = {DurabilityPolicy.VOLATILE: QosDurability.VOLATILE,
                  DurabilityPolicy.TRANSIENT_LOCAL: QosDurability.TRANSIENT_LOCAL}.get(
        profile.durability, QosDurability.UNKNOWN)
    liveliness = {LivelinessPolicy.AUTOMATIC: QosLiveliness.AUTOMATIC,
                  LivelinessPolicy.MANUAL_BY_TOPIC: QosLiveliness.MANUAL_BY_TOPIC}.get(
        profile.liveliness, QosLiveliness.UNKNOWN)
    return Qos(history=QosHistory.UNKNOWN, depth=0, reliability=reliability,
               durability=durability, deadline=_qos_time(profile.deadline),
               lifespan=_qos_time(profile.lifespan), liveliness=liveliness,
               liveliness_lease_duration=_qos_time(profile.liveliness_lease_duration),
               avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions))


def adapted_qos(publishers: Sequence[Any], depth: int = 100) -> QoSProfile:
    """Subscription QoS matching every publisher (rosbag2's adaptive rule)."""
    profiles = [p.qos_profile for p in publishers]
    reliable = bool(profiles) and all(
        p.reliability == ReliabilityPolicy.RELIABLE for p in profiles)
    latched = bool(profiles) and all(
        p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in profiles)
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth,
        reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)


class Recorder:
    """Subscribes to live topics on ``node`` and writes them into ``bag``."""

    def __init__(self, node: Any, bag: BagFile, topics: Sequence[str] = (),
                 log: Optional[Callable[[str], None]] = None) -> None:
        self.node = node
        self.bag = bag
        self.wanted = [self._absolute(t) for t in topics]
        self.log = log or (lambda text: None)
        self.counts: dict[str, int] = {}
        self._subscriptions: dict[str, Any] = {}
        self._skipped: set[str] = set()
        self._timer = node.create_timer(DISCOVERY_PERIOD, self.discover)

    def _absolute(self, topic: str) -> str:
        if topic.startswith('/'):
            return topic
        namespace = self.node.get_namespace().rstrip('/')
        return f'{namespace}/{topic}'

    def _selected(self, topic: str) -> bool:
        if self.wanted:
            return topic in self.wanted
        hidden = any(part.startswith('_') for part in topic.split('/') if part)
        return not hidden and topic not in INFRASTRUCTURE

    def discover(self) -> None:
        """Subscribe to every selected topic that now has a publisher."""
        for topic, types in self.node.get_topic_names_and_types():
            if topic in self._subscriptions or topic in self._skipped or not self._selected(
                    topic):
                continue
            publishers = self.node.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            type_name = types[0]
            if type_name not in TYPESTORE.types:
                self._skip(topic, f"type '{type_name}' is unknown to the Jazzy type store")
                continue
            try:
                cls = message_class(type_name)
            except (ImportError, AttributeError, ValueError):
                self._skip(topic, f"type '{type_name}' is not installed for rclpy")
                continue
            self.bag.add_topic(topic, type_name, [offered_profile(p.qos_profile)
                                                  for p in publishers])
            self.counts[topic] = 0
            self._subscriptions[topic] = self.node.create_subscription(
                cls, topic, self._callback(topic), adapted_qos(publishers), raw=True)
            self.log(f'recording {topic} [{type_name}]')

    def _skip(self, topic: str, why: str) -> None:
        self._skipped.add(topic)
        self.log(f'not recording {topic}: {why}')

    def _callback(self, topic: str) -> Callable[[bytes], None]:
        clock = self.node.get_clock()

        def received(data: bytes) -> None:
            self.bag.write_raw(topic, data, clock.now().nanoseconds)
            self.counts[topic] += 1
        return received


def record(path: str, topics: Sequence[str] = (), duration: float = 0.0,
           use_sim_time: bool = False, node_name: str = 'ship_sim_recorder',
           args: Optional[list[str]] = None,
           log: Optional[Callable[[str], None]] = None) -> dict[str, int]:
    """Record until Ctrl-C (or ``duration`` s of wall time > 0); return messages per topic."""
    if duration < 0:
        raise ShipSimError(f'--duration expects seconds >= 0, got {duration:g}.')
    bag = BagFile(path)
    context = Context()
    # Our own SIGINT/SIGTERM handling: stop spinning, then close the bag (metadata.yaml is
    # written on close).  Explicit handlers also work where a shell started us with SIGINT
    # ignored (a background job).
    stop = []
    previous = {sig: signal.signal(sig, lambda *_: stop.append(True))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    rclpy.init(args=args, context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    try:
        node = rclpy.create_node(node_name, context=context, parameter_overrides=[
            Parameter('use_sim_time', Parameter.Type.BOOL, bool(use_sim_time))])
        recorder = Recorder(node, bag, topics, log)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        recorder.discover()
        end = time.monotonic() + duration if duration > 0 else None
        try:
            while not stop and context.ok() and (end is None or time.monotonic() < end):
                executor.spin_once(timeout_sec=0.05)
        except (KeyboardInterrupt, ExternalShutdownException):
            pass
        return dict(recorder.counts)
    finally:
        bag.close()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(context=context)
        for sig, handler in previous.items():
            signal.signal(sig, handler)
