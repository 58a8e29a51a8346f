"""The node's counters and its periodic status report (no rclpy here).

:class:`Statistics` holds every counter and cost the node keeps (``/diagnostics`` carries
them, benchmarks read them).  :func:`status_report` turns them and the current state into
the status line the node logs every ``status_period`` and the fields of the
``diagnostic_msgs/DiagnosticStatus`` ``<node>: simulation`` it publishes every
``diagnostics_period`` (each with its own :class:`RateMeter`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional, Sequence

OK, WARN, ERROR = 'ok', 'warn', 'error'
# Below this share of the target real-time factor the status says "cannot keep pace".
SLOW_SHARE = 0.9


def running_average(average: float, sample: float) -> float:
    """Exponential average (weight 0.1) of a cost; the first sample starts it."""
    return sample if average == 0.0 else 0.9 * average + 0.1 * sample


@dataclass
class Statistics:
    """Counters and costs of one node since it started."""

    rejected_targets: int = 0       # invalid target messages
    rejected_parameters: int = 0    # refused parameter sets
    lag_events: int = 0             # ticks that ended more than MAX_LAG_FRAMES behind
    instabilities: int = 0          # frames refused as non-finite or absurd
    frames: int = 0                 # frames stepped and published
    step_seconds: float = 0.0       # wall time spent in Simulation.step
    step_cpu_seconds: float = 0.0   # CPU time of the stepping thread in Simulation.step
    publish_seconds: float = 0.0    # wall time spent publishing frames
    frame_cost: float = 0.0         # s, running average of one Simulation.step(1)
    publish_cost: float = 0.0       # s, running average of one frame's publishing

    def add_step(self, seconds: float, cpu_seconds: float) -> None:
        self.step_seconds += seconds
        self.step_cpu_seconds += cpu_seconds
        self.frame_cost = running_average(self.frame_cost, seconds)

    def add_publish(self, seconds: float) -> None:
        self.frames += 1
        self.publish_seconds += seconds
        self.publish_cost = running_average(self.publish_cost, seconds)


class RateMeter:
    """Achieved real-time factor between two status reports."""

    def __init__(self, wall: float, sim_time: float) -> None:
        self.wall = wall
        self.sim_time = sim_time

    def due(self, wall: float, period: float) -> bool:
        return period > 0.0 and wall - self.wall >= period

    def measure(self, wall: float, sim_time: float) -> float:
        """Simulated s per wall s since the last measurement; starts the next interval."""
        elapsed = wall - self.wall
        achieved = (sim_time - self.sim_time) / elapsed if elapsed > 0 else 0.0
        self.wall, self.sim_time = wall, sim_time
        return achieved


@dataclass(frozen=True)
class StatusReport:
    """What one status report says: the log line and the diagnostic status fields."""

    line: str
    level: str                # OK, WARN or ERROR
    message: str
    values: dict[str, str]    # the status' key/value pairs, in order


def format_vector(values: Sequence[float]) -> str:
    return '(' + ', '.join(f'{float(v):.2f}' for v in values) + ')'


def status_report(state: Any, draft: float, achieved: float, target: float, paused: bool,
                  instability: Optional[str], statistics: Statistics) -> StatusReport:
    """The report at ``state``: ``achieved`` / ``target`` real-time factors, ``draft`` in m."""
    slow = (not paused and instability is None and target > 0.0
            and achieved < SLOW_SHARE * target)
    mode = 'paused' if paused else ('unstable' if instability else 'running')
    line = (f't = {state.time:.2f} s  rtf = {achieved:.2f}  position = '
            f'{format_vector(state.position)} m  draft = {draft:.3f} m'
            + ('' if mode == 'running' else f'  [{mode}]'))
    values = {
        'sim_time': f'{state.time:.6f}', 'frame': str(state.frame),
        'real_time_factor': f'{achieved:.4f}',
        'real_time_factor_target': f'{target:g}', 'paused': str(paused).lower(),
        'frame_cost_ms': f'{1e3 * statistics.frame_cost:.3f}',
        'publish_cost_ms': f'{1e3 * statistics.publish_cost:.3f}',
        'lag_events': str(statistics.lag_events),
        'rejected_targets': str(statistics.rejected_targets),
        'rejected_parameters': str(statistics.rejected_parameters),
        'draft': f'{draft:.4f}', 'position': format_vector(state.position)}
    return StatusReport(
        line=line, level=ERROR if instability else (WARN if slow else OK),
        message=instability or ('cannot keep pace' if slow else mode), values=values)
