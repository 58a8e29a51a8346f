"""The topic table's plain terms as rclpy objects (imports rclpy).

:func:`message_class` turns an interface name of :mod:`ship_sim.ros.topics` (or of the ROS
graph) into its Python message class, :func:`qos_profile` a :class:`ship_sim.ros.topics.Qos`
into an rclpy ``QoSProfile``; :data:`STATE_QOS`, :data:`LATCHED_QOS`, :data:`TARGET_QOS`
and :data:`TF_QOS` are the table's profiles for clients of the node.
"""
from __future__ import annotations

import importlib
from typing import Any

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ship_sim.ros import topics


def message_class(type_name: str) -> Any:
    """The Python class of ``pkg/msg/Name`` (ImportError when the package is not installed)."""
    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def qos_profile(qos: topics.Qos) -> QoSProfile:
    """The keep-last rclpy profile of ``qos``."""
    return QoSProfile(
        depth=qos.depth,
        reliability=ReliabilityPolicy.RELIABLE if qos.reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if qos.transient_local
                    else DurabilityPolicy.VOLATILE),
        history=HistoryPolicy.KEEP_LAST)


STATE_QOS = qos_profile(topics.STATE)
LATCHED_QOS = qos_profile(topics.LATCHED)
TARGET_QOS = qos_profile(topics.TARGET)
TF_QOS = qos_profile(topics.TF)
