"""Target arbitration between topic targets and parameter targets (no rclpy here).

The PID follows its parameter targets (``pid.target_position``, ``pid.target_velocity``,
``pid.heading.target``, the keyframed trajectory) until a valid message arrives on
``target_pose`` / ``target_velocity`` / ``target_velocity_stamped``.  A topic target then
overrides them until ``~/reset``, until a target parameter is set (the newer one wins), or --
with ``pid.target_timeout`` > 0 -- until it has not been refreshed for that many wall seconds.

Messages are validated by :func:`ship_sim.ros.telemetry.check_pose_target` /
:func:`~ship_sim.ros.telemetry.check_velocity_target` (NaN and Inf cross DDS untouched); a
refused one raises :class:`~ship_sim.ros.telemetry.TargetRejected` and changes nothing.
Accepted ones are only stored: the node's timer hands the latest to the simulation
(:meth:`TargetArbiter.take`), so a flood of messages costs no simulation work.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence

from ship_sim.ros import telemetry

# Parameters that set a PID target: changing one replaces a target that came on a topic.
TARGET_PARAMETERS = frozenset({'pid.target_position', 'pid.target_velocity',
                               'pid.heading.target', 'pid.trajectory_times',
                               'pid.trajectory_positions'})


class TargetArbiter:
    """The latest valid topic target, and whether it still overrides the parameter targets."""

    def __init__(self) -> None:
        self.pending: Optional[dict[str, Any]] = None  # accepted, not yet given to the PID
        self.received_at: Optional[float] = None       # wall time (s) of the last accepted one

    @property
    def active(self) -> bool:
        """Whether a topic target overrides the parameter targets."""
        return self.received_at is not None

    def offer_pose(self, position: Sequence[float], orientation: Sequence[float],
                   frame_id: str, world_frame: str, wall: float) -> None:
        """A ``target_pose``: position and yaw; raises TargetRejected if invalid."""
        target = telemetry.check_pose_target(position, orientation, frame_id, world_frame)
        pending = dict(self.pending or {})
        pending['position'] = target.position
        pending['yaw'] = target.yaw
        self._store(pending, wall)

    def offer_velocity(self, linear: Sequence[float], angular: Sequence[float],
                       frame_id: Optional[str], world_frame: str, wall: float) -> None:
        """A ``target_velocity`` (``frame_id`` None: unstamped); raises TargetRejected."""
        velocity = telemetry.check_velocity_target(linear, angular, frame_id, world_frame)
        pending = dict(self.pending or {})
        pending['velocity'] = velocity
        self._store(pending, wall)

    def _store(self, pending: dict[str, Any], wall: float) -> None:
        self.pending = pending
        self.received_at = wall

    def take(self, heading_enabled: bool) -> Optional[dict[str, Any]]:
        """The target received since the last call, as ``Simulation.set_target`` keywords.

        ``None`` when nothing new arrived; the yaw is dropped unless the heading PID is on.
        """
        pending, self.pending = self.pending, None
        if not pending:
            return None
        return {'position': pending.get('position'), 'velocity': pending.get('velocity'),
                'yaw': pending.get('yaw') if heading_enabled else None}

    def expired(self, wall: float, timeout: float) -> bool:
        """Whether the topic target was not refreshed within ``timeout`` s (0 = never)."""
        return (timeout > 0.0 and self.received_at is not None
                and wall - self.received_at > timeout)

    def replaced_by(self, changed_parameters: set[str]) -> bool:
        """Whether a parameter change takes over from an active topic target."""
        return bool(set(changed_parameters) & TARGET_PARAMETERS) and self.active

    def clear(self) -> None:
        """Back to the parameter targets."""
        self.pending = None
        self.received_at = None
