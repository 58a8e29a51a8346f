"""Ships of one process advanced together, frame by frame, on a persistent team of threads.

A :class:`Fleet` steps several :class:`~ship_sim.dynamics.simulation.Simulation` objects in
lock step: frame k of every ship, then frame k + 1. Ships on the same sea share one ocean
surface (:mod:`ship_sim.ocean.shared`), which computes each frame's grids once for all of them.
A ship's frame is one compiled call that releases the GIL
(:func:`ship_sim.dynamics.kernel.advance_frame`), so ships run in parallel on the threads of a
team that lives as long as the fleet (started once, not per frame): ``solver.threads`` threads,
0 = one per core. Threads pay only when a frame has enough work to hide the hand-over and the
frame's Python part (which holds the GIL): the team runs only when every ship's frame has at
least :data:`PAYING_EVALUATIONS` triangle evaluations (``ship-sim bench --suite dynamics``
prints the fleet side by side, one thread and the team). Each ship's trajectory is the one it
has alone, bit for bit, whatever the number of threads: ships only share the ocean's grids,
which do not depend on which ship asked for them first.

A single ship is not split across threads: its force evaluations (hundreds per frame, tens of
microseconds each) are too short for a hand-over between threads each time.
"""
from __future__ import annotations

import os
from queue import SimpleQueue
import threading
from typing import Any, Callable, Optional, Sequence

from ship_sim.dynamics import integrators
from ship_sim.dynamics.simulation import ShipState, Simulation
from ship_sim.errors import ParameterError

#: Triangle evaluations (triangles x force evaluations per frame) a ship's frame must have for
#: the team to run: below it one thread is as fast.  Measured by ``ship-sim bench --suite
#: dynamics`` on a 2-vCPU EPYC (docs/benchmarks.md, "Fleets in one process"), two ships on
#: two threads against one: 3,200 evaluations 0.76-0.85x, 30,040 0.95-0.99x, 100,000
#: 0.98-1.16x, the torus at the thesis' settings (400,000) 1.19-1.42x, the cargo (6.7
#: million) 1.33-1.81x.
PAYING_EVALUATIONS = 100_000


def frame_evaluations(simulation: Simulation) -> int:
    """Triangle evaluations in one frame of ``simulation``: triangles x sub-steps x force
    evaluations per sub-step."""
    config = simulation.config
    return (len(simulation.hull.faces) * config['solver.substeps']
            * integrators.force_evaluations_per_step(config['solver.method']))


class _Team:
    """``workers`` threads, each with its own inbox: job i of :meth:`start` goes to thread i, so
    a ship always runs on the same thread.  Daemon threads: a fleet never closed does not hold
    the interpreter at exit."""

    def __init__(self, workers: int) -> None:
        self._inboxes: list[SimpleQueue] = [SimpleQueue() for _ in range(workers)]
        self._done: SimpleQueue = SimpleQueue()
        self._pending = 0
        self._threads = [threading.Thread(target=self._work, args=(inbox,), daemon=True,
                                          name=f'ship_sim-fleet-{k + 1}')
                         for k, inbox in enumerate(self._inboxes)]
        for thread in self._threads:
            thread.start()

    def _work(self, inbox: SimpleQueue) -> None:
        while True:
            job = inbox.get()
            if job is None:
                return
            self._done.put(job())

    def start(self, jobs: Sequence[Callable[[], Any]]) -> None:
        """Start job i on thread i (one job per thread at most); :meth:`wait` collects them."""
        if len(jobs) > len(self._inboxes):
            raise ValueError(f'{len(jobs)} jobs for a team of {len(self._inboxes)} threads.')
        for inbox, job in zip(self._inboxes, jobs):
            inbox.put(job)
        self._pending = len(jobs)

    def wait(self) -> list:
        """The results of the jobs :meth:`start` started, in the order they finished."""
        results = [self._done.get() for _ in range(self._pending)]
        self._pending = 0
        return results

    def close(self) -> None:
        for inbox in self._inboxes:
            inbox.put(None)
        for thread in self._threads:
            thread.join()


class Fleet:
    """``simulations`` stepped in lock step, in parallel on a team of ``threads`` threads.

    ``threads`` None: the first simulation's ``solver.threads`` (0 = one per core); the team
    never has more threads than ships.  ``paying``: the triangle evaluations per frame from
    which the team runs (the benchmark sets 0 to time it below the threshold too).
    """

    def __init__(self, simulations: Sequence[Simulation], threads: Optional[int] = None,
                 paying: int = PAYING_EVALUATIONS) -> None:
        self.simulations = list(simulations)
        if not self.simulations:
            raise ParameterError('a fleet needs at least one simulation; got none.')
        if threads is None:
            threads = self.simulations[0].config['solver.threads']
        if int(threads) != threads or threads < 0:
            raise ParameterError(f'fleet threads must be a whole number >= 0 (0 = one per '
                                 f'core); got {threads!r}.')
        wanted = int(threads) or (os.cpu_count() or 1)
        self.threads = max(1, min(wanted, len(self.simulations)))
        # the team: the calling thread and threads - 1 workers, alive until close()
        self._team = _Team(self.threads - 1) if self.threads > 1 else None
        self._paying = int(paying)
        #: distinct threads that stepped ships in the last frame (1: one after the other)
        self.last_threads = 0

    @property
    def parallel(self) -> bool:
        """True when frames run on the team: more than one thread, every frame paying."""
        return self._team is not None and all(
            frame_evaluations(s) >= self._paying for s in self.simulations)

    def step(self, frames: int = 1) -> list[ShipState]:
        """Advance every ship by ``frames`` frames, frame by frame; the new states.

        A ship's :class:`~ship_sim.errors.InstabilityError` is raised once the other ships have
        finished that frame (the failed ship is back at its last good frame, as
        :meth:`Simulation.step` leaves it; the others are one frame further).
        """
        for _ in range(int(frames)):
            if self.parallel:
                self._parallel_frame()
            else:
                for simulation in self.simulations:
                    simulation.step(1)
                self.last_threads = 1
        return [simulation.state for simulation in self.simulations]

    def _parallel_frame(self) -> None:
        idents = set()

        def advance(share: list) -> Optional[Exception]:
            """Step each ship of ``share`` one frame; the first error (every ship is tried)."""
            idents.add(threading.get_ident())
            error = None
            for simulation in share:
                try:
                    simulation.step(1)
                except Exception as caught:
                    error = error or caught
            return error
        # ship i on thread i % threads: the calling thread takes its share too
        shares = [self.simulations[i::self.threads] for i in range(self.threads)]
        self._team.start([lambda share=share: advance(share) for share in shares[1:]])
        errors = [advance(shares[0])] + self._team.wait()
        self.last_threads = len(idents)
        error = next((e for e in errors if e is not None), None)
        if error is not None:
            raise error

    def close(self) -> None:
        """Stop the team's threads (the simulations stay usable)."""
        if self._team is not None:
            self._team.close()
            self._team = None

    def __enter__(self) -> 'Fleet':
        return self

    def __exit__(self, *exc) -> None:
        self.close()
