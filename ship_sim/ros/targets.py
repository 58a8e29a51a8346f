"""Target arbitration between topic targets and parameter targets, on sim time (no rclpy here).

The PID follows its parameter targets (``pid.target_position``, ``pid.target_velocity``,
``pid.heading.target``, the keyframed trajectory) until a valid message arrives on
``target_pose`` / ``target_velocity`` / ``target_velocity_stamped``.  A topic target then
overrides them until ``~/reset``, until a target parameter is set (the newer one wins), or --
with ``pid.target_timeout`` > 0 -- until it has not been refreshed for that many seconds of
**simulation time** (a paused node never times out; a stepped one times out after the stepped
time).

Semantics, the ones a stack relies on:

- a new target **replaces** the one before it, never adds to it: a ``target_pose`` sets the
  position and yaw and a velocity of zero (come to rest there); a ``target_velocity`` sets the
  velocity and drops any position target -- in ``control.mode`` actuators the velocity loop
  tracks it alone; in force mode (the thesis' PID, whose position term always acts) the
  position target is the ship's own position at each message, so nothing pulls it back
  towards a stale pose;
- a target that timed out is never followed by a return to the parameter targets (the
  origin, typically): :data:`ON_TIMEOUT` ``'hold'`` holds station where the ship is (position
  and heading targets := the current pose, velocity target zero), ``'stop'`` switches the
  PID off (force mode: no force; actuators: thrust to zero) until the next topic target.

Messages are validated by :func:`ship_sim.ros.telemetry.check_pose_target` /
:func:`~ship_sim.ros.telemetry.check_velocity_target` (NaN and Inf cross DDS untouched); a
refused one raises :class:`~ship_sim.ros.telemetry.TargetRejected` and changes nothing.
Accepted ones are only stored: the node's timer hands the latest to the simulation
(:meth:`TargetArbiter.take`), so a flood of messages costs no simulation work.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np

from ship_sim.geometry.rotation import yaw_from_quaternion
from ship_sim.ros import telemetry

# Parameters that set a PID target: changing one replaces a target that came on a topic.
TARGET_PARAMETERS = frozenset({'pid.target_position', 'pid.target_velocity',
                               'pid.heading.target', 'pid.trajectory_times',
                               'pid.trajectory_positions'})

#: What a topic target or command that timed out leaves behind (``pid.on_timeout``).
ON_TIMEOUT = ('hold', 'stop')


class TargetArbiter:
    """The latest valid topic target, and whether it still overrides the parameter targets."""

    def __init__(self) -> None:
        self.pending: Optional[dict[str, Any]] = None  # accepted, not yet given to the PID
        self.received_at: Optional[float] = None       # sim time (s) of the last accepted one

    @property
    def active(self) -> bool:
        """Whether a topic target overrides the parameter targets."""
        return self.received_at is not None

    def offer_pose(self, position: Sequence[float], orientation: Sequence[float],
                   frame_id: str, world_frame: str, sim_time: float) -> None:
        """A ``target_pose``: position and yaw, at rest there; raises TargetRejected."""
        target = telemetry.check_pose_target(position, orientation, frame_id, world_frame)
        self._store({'position': target.position, 'yaw': target.yaw,
                     'velocity': (0.0, 0.0, 0.0)}, sim_time)

    def offer_velocity(self, linear: Sequence[float], angular: Sequence[float],
                       frame_id: Optional[str], world_frame: str, sim_time: float) -> None:
        """A ``target_velocity`` (``frame_id`` None: unstamped); raises TargetRejected."""
        velocity = telemetry.check_velocity_target(linear, angular, frame_id, world_frame)
        self._store({'velocity': velocity, 'position': 'here'}, sim_time)

    def _store(self, pending: dict[str, Any], sim_time: float) -> None:
        self.pending = pending
        self.received_at = float(sim_time)

    def take(self, heading_enabled: bool, state: Any,
             velocity_loop: bool = False) -> Optional[dict[str, Any]]:
        """The target received since the last call, as ``Simulation.set_target`` keywords.

        ``None`` when nothing new arrived; the yaw is dropped unless the heading PID is on.
        A velocity target has ``'clear': True`` (drop the old targets first) with
        ``velocity_loop`` (the vessel's velocity controller tracks it alone), else ``state``
        (the ship now) gives its position target.
        """
        pending, self.pending = self.pending, None
        if not pending:
            return None
        position = pending.get('position')
        target = {'velocity': pending.get('velocity'),
                  'yaw': pending.get('yaw') if heading_enabled else None}
        if isinstance(position, str) and velocity_loop:
            target['clear'] = True
            position = None
        elif isinstance(position, str):   # 'here': the PID's position term stays quiet
            position = tuple(float(x) for x in state.position)
        target['position'] = position
        return target

    def expired(self, sim_time: float, timeout: float) -> bool:
        """Whether the topic target is older than ``timeout`` s of sim time (0 = never)."""
        return (timeout > 0.0 and self.received_at is not None
                and sim_time - self.received_at > timeout)

    def replaced_by(self, changed_parameters: set[str]) -> bool:
        """Whether a parameter change takes over from an active topic target."""
        return bool(set(changed_parameters) & TARGET_PARAMETERS) and self.active

    def clear(self) -> None:
        """No topic target any more (``~/reset``, a target parameter set, a timeout)."""
        self.pending = None
        self.received_at = None


def hold_station_target(state: Any, heading_enabled: bool) -> dict[str, Any]:
    """``Simulation.set_target`` keywords that hold the ship where it is, at rest.

    Position target := the centre of mass now, velocity target zero, yaw target := the
    heading now (when the heading PID is on) -- never the parameter targets.
    """
    yaw = yaw_from_quaternion(np.asarray(state.orientation, float)) if heading_enabled else None
    return {'position': tuple(float(x) for x in state.position), 'velocity': (0.0, 0.0, 0.0),
            'yaw': yaw}
