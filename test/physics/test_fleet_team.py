"""Ships of one process stepped together (:mod:`ship_sim.dynamics.fleet`): in parallel on the
team's threads, each ship's trajectory is bit for bit the one it has alone, and the team only
runs where a frame pays for it.

Truth: the same ships stepped one by one with :meth:`Simulation.step` (each frame is one
compiled call with no shared state but the ocean's grids, so threads must not change a bit).
"""
import os

import pytest

from ship_sim.config import Config
from ship_sim.dynamics.fleet import Fleet, frame_evaluations, PAYING_EVALUATIONS
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import ParameterError

SEA = {'ocean.spectrum': 'ochi', 'ocean.significant_wave_height': 0.54, 'ocean.grid_size': 64,
       'ocean.patch_size': 300.0, 'solver.substeps': 40}


def _ships(mesh='builtin:torus', count=3, **values):
    return [Simulation(Config({**SEA, 'ship.mesh': mesh, **values,
                               'ship.initial_position': [7.0 * k, -3.0 * k, 0.0],
                               'ship.initial_angular_velocity': [0.02 * k, 0.01, 0.0]}))
            for k in range(count)]


def _states(simulations):
    return [s.kernel_inputs()['state'].tobytes() for s in simulations]


@pytest.mark.parametrize('threads', [2, 3])
def test_ships_on_the_team_follow_their_own_trajectories_bit_for_bit(threads):
    alone = _ships()
    for simulation in alone:
        simulation.step(6)
    with Fleet(_ships(), threads=threads) as fleet:
        assert fleet.parallel and fleet.threads == threads
        states = fleet.step(6)
        assert fleet.last_threads == threads          # every thread of the team took a ship
        assert _states(fleet.simulations) == _states(alone)
        assert [s.frame for s in states] == [6, 6, 6]
        assert len({s.position.tobytes() for s in states}) == 3   # three different ships


def test_the_team_runs_only_where_a_frame_pays_for_it():
    small = _ships('builtin:box', 2, **{'solver.substeps': 1, 'solver.method': 'leapfrog'})
    assert frame_evaluations(small[0]) < PAYING_EVALUATIONS
    with Fleet(small, threads=2) as fleet:
        assert not fleet.parallel
        fleet.step(2)
        assert fleet.last_threads == 1
    large = _ships(count=2)
    assert frame_evaluations(large[0]) == 800 * 40 * 5 >= PAYING_EVALUATIONS
    with Fleet(large, threads=1) as fleet:              # solver.threads 1: one after the other
        assert not fleet.parallel
    with Fleet(large) as fleet:                         # solver.threads 0: one per core
        assert fleet.threads == min(os.cpu_count() or 1, len(large))


def test_bad_thread_counts_are_refused_in_one_sentence():
    for value in (-1, 1.5):
        with pytest.raises(ParameterError) as error:
            Fleet(_ships(count=1), threads=value)
        assert 'threads' in str(error.value) and '\n' not in str(error.value)
    with pytest.raises(ParameterError) as error:
        Config({'solver.threads': -2})
    assert 'solver.threads' in str(error.value)
    with pytest.raises(ParameterError):
        Fleet([])
