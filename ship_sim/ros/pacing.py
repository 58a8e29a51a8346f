"""Pacing and cadence of the node (no rclpy here).

* :class:`Pacer` -- how many frames are due so that simulated time follows wall time x
  ``real_time_factor``;
* :data:`STEP_BUDGET` / :data:`MAX_LAG_FRAMES` -- how long one timer tick may step, and when
  the node counts as not keeping pace;
* :func:`crossed` / :func:`due_topics` -- which topics a frame publishes: a topic of rate r
  when an instant k / r (s of simulation time) lies in (previous frame time, frame time].
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import sys
from typing import Any, Mapping

# Share of one timer period the stepping loop may use before it returns to the executor
# (services, parameter sets and subscriptions run in between).
STEP_BUDGET = 0.8
# More than this many frames behind schedule at the end of a tick = cannot keep pace: the
# schedule is restarted (simulated time falls behind, it never jumps) and a warning is logged.
MAX_LAG_FRAMES = 2


class Pacer:
    """Frames due so that simulated time follows wall time x real-time factor.

    The schedule is anchored at (wall time, frame); :meth:`restart` re-anchors it (on start,
    un-pause, reset, a new real-time factor, or when the simulation cannot keep pace), so
    simulated time never jumps and a lag is never paid back in a burst.
    """

    def __init__(self, frame_rate: float, real_time_factor: float) -> None:
        self.frame_rate = float(frame_rate)
        self.real_time_factor = float(real_time_factor)
        self._wall = 0.0
        self._frame = 0

    def restart(self, wall: float, frame: int) -> None:
        self._wall, self._frame = float(wall), int(frame)

    def due(self, wall: float, frame: int) -> int:
        """Frames to step now (0 when ahead); unbounded when real_time_factor is 0."""
        if self.real_time_factor == 0.0:
            return sys.maxsize
        scheduled = self._frame + math.floor(
            (wall - self._wall) * self.real_time_factor * self.frame_rate + 1e-9)
        return max(0, scheduled - frame)

    def achieved(self, wall: float, frame: int) -> float:
        """Simulated seconds per wall second since the last :meth:`restart` (0 at that instant)."""
        elapsed = wall - self._wall
        return (frame - self._frame) / self.frame_rate / elapsed if elapsed > 0.0 else 0.0


def crossed(previous: float, current: float, rate: float) -> bool:
    """Whether a publishing instant k / rate (s) lies in (previous, current]."""
    return math.floor(current * rate + 1e-9) > math.floor(previous * rate + 1e-9)


@dataclass(frozen=True)
class DueTopics:
    """Which rate-scheduled topic groups one frame publishes."""

    state: bool          # pose, twist, odom, wrench (and /tf): ``publish_rate``, 0 = every frame
    wave_height: bool    # ``wave_height_rate``, 0 = never
    hull: bool           # ``hull_rate``, 0 = never


def due_topics(previous: float, now: float, config: Mapping[str, Any],
               force: bool = False) -> DueTopics:
    """The groups a frame at simulation time ``now`` publishes (``force``: every enabled one)."""
    state_rate = config['publish_rate']
    grid_rate = config['wave_height_rate']
    hull_rate = config['hull_rate']
    return DueTopics(
        state=force or state_rate == 0.0 or crossed(previous, now, state_rate),
        wave_height=grid_rate > 0.0 and (force or crossed(previous, now, grid_rate)),
        hull=hull_rate > 0.0 and (force or crossed(previous, now, hull_rate)))
