"""Pacing and cadence of the node (no rclpy here).

* :class:`Pacer` -- how many frames are due so that simulated time follows wall time x
  ``real_time_factor``;
* :class:`ClockFollower` -- the same for an external ``/clock`` (``use_sim_time`` true,
  ``publish_clock`` false): frames are stepped as the clock advances, never ahead of it, and
  stamped with the clock's time; a clock that goes back holds the ship;
* :data:`STEP_BUDGET` / :data:`MAX_LAG_FRAMES` -- how long one timer tick may step, and when
  the node counts as not keeping pace (following a clock: one second of clock time);
* :func:`crossed` / :func:`due_topics` -- which topics a frame publishes: a topic of rate r
  when an instant k / r (s of simulation time) lies in (previous frame time, frame time].
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import sys
from typing import Any, Mapping, Optional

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

    follows_clock = False
    stamp_offset_ns = 0     # stamps are simulation time
    max_lag_frames = MAX_LAG_FRAMES

    def __init__(self, frame_rate: float, real_time_factor: float) -> None:
        self.frame_rate = float(frame_rate)
        self.real_time_factor = float(real_time_factor)
        self._wall = 0.0
        self._frame = 0

    @property
    def paced(self) -> bool:
        """Whether frames follow a schedule (False: as fast as possible, never behind)."""
        return self.real_time_factor != 0.0

    def restart(self, wall: float, frame: int, rewind: bool = False) -> None:
        """Anchor the schedule at (``wall``, ``frame``); ``rewind``: after a reset (no effect
        here: stamps are simulation time)."""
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

    def lag_sentence(self, frame_cost: float, period: float, achieved: float) -> str:
        """The warning when a tick ended more than MAX_LAG_FRAMES behind (costs in s)."""
        return (f'cannot keep pace with real_time_factor {self.real_time_factor:g}: one frame '
                f'costs {1e3 * frame_cost:.1f} ms of compute, '
                f'{1e3 * period / self.real_time_factor:.1f} ms of wall time allowed; '
                f'simulated time falls behind (achieved real-time factor {achieved:.2f}).')

    def step_refusal(self, frame: int) -> Optional[str]:
        """Why ``~/step`` may not advance ``frame`` now (never, on wall time)."""
        return None


def nanoseconds(seconds: float) -> int:
    """Integer ns of a time in s, rounded as every stamp is (``publishing.stamp``)."""
    return int(round(seconds * 1e9))


def format_ns(time_ns: int) -> str:
    return f'{time_ns * 1e-9:.3f} s'


@dataclass(frozen=True)
class ClockEvent:
    """What one external ``/clock`` reading changed, for the node to log (and publish)."""

    level: str            # 'info' or 'warning'
    sentence: str
    publish: bool = False  # the first reading: the current frame now has a stamp; publish it


class ClockFollower:
    """Frames due so that simulated time follows an external ``/clock`` (never ahead of it).

    Frame k is stamped ``stamp_offset_ns + nanoseconds(k / frame_rate)`` and is due once the
    latest clock reading has reached that stamp.  Nothing is due before the first reading,
    which anchors the current frame at that clock time (a clock that starts at 1.7e9 s, as a
    bag's does, costs no catching up).  :meth:`restart` (on un-pause, activation, reset, or
    when the node is more than :attr:`max_lag_frames` behind) re-anchors the current frame at
    the latest reading: the stamps stay with the clock, simulated time falls behind, it never
    jumps.  A reading earlier than the previous one is a backward jump: the ship **holds**
    (no frame is due) until the clock passes the last stamp again, then goes on from there --
    stamps never go back and the running simulation is kept; ``~/reset`` restarts it at the
    clock's time instead.  The ``wall`` arguments of the :class:`Pacer` interface are unused:
    the clock is the time base.
    """

    follows_clock = True
    paced = True
    real_time_factor = 0.0   # no wall-time target: the clock sets the pace

    def __init__(self, frame_rate: float) -> None:
        self.frame_rate = float(frame_rate)
        self.clock_ns: Optional[int] = None   # the latest reading
        self.stamp_offset_ns = 0
        self.backward_jumps = 0
        self._hold_ns: Optional[int] = None   # last stamp while holding after a jump back
        self._anchor: tuple[int, int] = (0, 0)  # (clock ns, frame) of the last restart

    @property
    def max_lag_frames(self) -> int:
        """Up to one second of clock time behind, the node catches up (a clock published
        in coarse steps, a forward jump); more, and it re-anchors."""
        return max(MAX_LAG_FRAMES, math.ceil(self.frame_rate))

    def stamp_ns(self, frame: int) -> int:
        """The stamp (ns) of ``frame``: the clock time at which it is due."""
        return self.stamp_offset_ns + nanoseconds(frame / self.frame_rate)

    def observe(self, clock_ns: int, frame: int) -> Optional[ClockEvent]:
        """Take a clock reading while the current frame is ``frame``; what to log, if any."""
        previous, self.clock_ns = self.clock_ns, int(clock_ns)
        if previous is None:
            self.restart(0.0, frame)
            return ClockEvent('info', f'following the external /clock from '
                              f'{format_ns(clock_ns)}: frame {frame} is stamped with it and '
                              'every later frame once the clock reaches its time.', True)
        last = self.stamp_ns(frame)
        if clock_ns < previous:
            self.backward_jumps += 1
            if clock_ns < last:
                self._hold_ns = last
                action = (f'the ship holds at its last stamp {format_ns(last)} until the clock '
                          "passes it again (~/reset restarts it at the clock's time)")
            else:
                action = f'the last stamp {format_ns(last)} is not ahead of it: stepping goes on'
            return ClockEvent('warning', f'the external /clock went back from '
                              f'{format_ns(previous)} to {format_ns(clock_ns)}; {action} '
                              f'({self.backward_jumps} backward jumps so far).')
        if self._hold_ns is not None and clock_ns >= self._hold_ns:
            self._hold_ns = None
            return ClockEvent('info', f'the external /clock passed {format_ns(last)} again: '
                              'stepping resumes.')
        return None

    def restart(self, wall: float, frame: int, rewind: bool = False) -> None:
        """Anchor ``frame`` at the latest reading (nothing to do before the first one).

        Stamps never move back (a restart while holding keeps the hold), except with
        ``rewind`` (a reset): the run starts again at the clock's time as it is.
        """
        if self.clock_ns is None:
            return
        offset = self.clock_ns - nanoseconds(frame / self.frame_rate)
        if not rewind:
            offset = max(offset, self.stamp_offset_ns)
        if offset == self.clock_ns - nanoseconds(frame / self.frame_rate):
            self._hold_ns = None
        self.stamp_offset_ns = offset
        self._anchor = (self.clock_ns, int(frame))

    def due(self, wall: float, frame: int) -> int:
        """Frames whose stamps the latest reading has reached beyond ``frame`` (0 before one)."""
        if self.clock_ns is None or self.clock_ns < self.stamp_ns(frame + 1):
            return 0
        last = frame + math.floor(
            (self.clock_ns - self.stamp_ns(frame)) * 1e-9 * self.frame_rate + 1e-9)
        while self.stamp_ns(last + 1) <= self.clock_ns:   # exact in integer ns
            last += 1
        while last > frame and self.stamp_ns(last) > self.clock_ns:
            last -= 1
        return max(0, last - frame)

    def achieved(self, wall: float, frame: int) -> float:
        """Simulated seconds per clock second since the last :meth:`restart`."""
        clock_ns, anchor_frame = self._anchor
        elapsed = ((self.clock_ns or 0) - clock_ns) * 1e-9
        return (frame - anchor_frame) / self.frame_rate / elapsed if elapsed > 0.0 else 0.0

    def lag_sentence(self, frame_cost: float, period: float, achieved: float) -> str:
        return (f'cannot keep pace with the external /clock: one frame costs '
                f'{1e3 * frame_cost:.1f} ms of compute for {1e3 * period:.1f} ms of clock '
                'time; simulated time falls behind, stamps move on with the clock (achieved '
                f'{achieved:.2f} simulated s per clock s).')

    def step_refusal(self, frame: int) -> Optional[str]:
        """``~/step`` never stamps a frame ahead of the clock."""
        if self.due(0.0, frame) > 0:
            return None
        waiting = ('no /clock reading yet' if self.clock_ns is None else
                   f'the external /clock is at {format_ns(self.clock_ns)}')
        return (f'~/step waits for the clock: {waiting}, the next frame is stamped '
                f'{format_ns(self.stamp_ns(frame + 1))}.')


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
