"""Frame stepping for the node's timer: paced, within a time budget, never a bad state out.

No rclpy here: :class:`Stepper` drives a :class:`~ship_sim.dynamics.simulation.Simulation`
and hands each good frame to a ``publish(state, previous_time)`` callable.  A frame whose
state is unusable (``Simulation.step`` raised :class:`~ship_sim.errors.InstabilityError`, or a
field is non-finite) is undone -- the simulation is restored to the snapshot taken before it
-- and reported as one sentence instead of being published.
"""
from __future__ import annotations

from dataclasses import dataclass
import time
from typing import Any, Callable, Optional, Union

import numpy as np

from ship_sim.errors import InstabilityError
from ship_sim.ros.pacing import ClockFollower, Pacer, STEP_BUDGET
from ship_sim.ros.status import Statistics

STATE_FIELDS = ('position', 'orientation', 'velocity', 'angular_velocity', 'force', 'torque')


def unusable(state: Any) -> Optional[str]:
    """A sentence when a state must not be published, else None.

    ``Simulation.step`` already refuses absurd states (``ship_sim.dynamics.guard``,
    Froude-scaled limits) with InstabilityError; this is the node's last check before
    publishing.
    """
    for name in STATE_FIELDS:
        if not np.all(np.isfinite(getattr(state, name))):
            return f"the {name.replace('_', ' ')} became non-finite"
    return None


@dataclass(frozen=True)
class Tick:
    """What one timer tick of stepping ran into (both None: nothing to report)."""

    problem: Optional[str] = None    # the frame that was refused, one sentence
    lag: Optional[float] = None      # fell behind: real-time factor achieved over the schedule


class Stepper:
    """Steps ``simulation`` one frame at a time and publishes each good frame."""

    def __init__(self, simulation: Any, statistics: Statistics,
                 publish: Callable[[Any, float], None], now: Callable[[], float],
                 period: float) -> None:
        self.simulation = simulation
        self.statistics = statistics
        self.period = period                  # s of wall time per timer tick
        self.last_good = simulation.state     # the latest state that was published
        self._publish = publish
        self._now = now

    def step(self) -> Optional[str]:
        """Advance one frame and publish it; the problem (state restored) when unusable."""
        simulation = self.simulation
        previous = simulation.state
        snapshot = simulation.snapshot()
        started, started_cpu = time.perf_counter(), time.thread_time()
        try:
            state = simulation.step(1)
            problem = unusable(state)
        except InstabilityError as error:
            state, problem = None, str(error)
        elapsed = time.perf_counter() - started
        self.statistics.add_step(elapsed, time.thread_time() - started_cpu)
        if problem:
            simulation.restore(snapshot)  # the last good state, never the bad one
            return problem
        self.last_good = state
        started = time.perf_counter()
        self._publish(state, previous.time)
        self.statistics.add_publish(time.perf_counter() - started)
        return None

    def advance(self, pacer: Union[Pacer, ClockFollower], wall: float) -> Tick:
        """Step the frames ``pacer`` says are due, for at most STEP_BUDGET of a period.

        More than ``pacer.max_lag_frames`` behind afterwards (MAX_LAG_FRAMES on wall time, one
        second of clock time when following a clock): the schedule restarts from now
        (simulated time falls behind, it never jumps), a lag event is counted and reported.
        """
        simulation = self.simulation
        due = pacer.due(wall, simulation.state.frame)
        if due <= 0:
            return Tick()
        budget_end = time.perf_counter() + STEP_BUDGET * self.period
        stepped = 0
        while stepped < due:
            problem = self.step()
            if problem:
                return Tick(problem=problem)
            stepped += 1
            if time.perf_counter() >= budget_end:
                break
        if not pacer.paced:
            return Tick()
        behind = pacer.due(self._now(), simulation.state.frame)
        if behind <= pacer.max_lag_frames:
            return Tick()
        self.statistics.lag_events += 1
        # measured over the schedule that just failed (the status line's figure may be
        # stale, or never computed with status_period 0)
        achieved = pacer.achieved(self._now(), simulation.state.frame)
        pacer.restart(self._now(), simulation.state.frame)
        return Tick(lag=achieved)
