"""Ships on one sea in one process share one ocean, computed once per frame.

Several :class:`~ship_sim.dynamics.simulation.Simulation` objects (a fleet composed in one
process: each ``ShipSimNode`` builds one) with the same ocean parameters get the same
:class:`~ship_sim.ocean.surface.OceanSurface` (:mod:`ship_sim.ocean.shared`) and read its
grids through one :class:`~ship_sim.ocean.frames.FrameGrids`: the inverse FFTs are counted
here (a wrapper around the transform the frames call), not timed.
"""
import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.ocean import frames

SEA = {'ocean.grid_size': 64, 'solver.substeps': 5}


class _CountingFFT:
    """scipy.fft as ship_sim.ocean.frames sees it, counting inverse transforms."""

    def __init__(self, fft) -> None:
        self._fft = fft
        self.calls = 0

    def ifft2(self, *args, **kwargs):
        self.calls += 1
        return self._fft.ifft2(*args, **kwargs)


@pytest.fixture
def counting(monkeypatch):
    counter = _CountingFFT(frames.fft)
    monkeypatch.setattr(frames, 'fft', counter)
    return counter


def _fleet(count: int, seed: int, **changes) -> list:
    """``count`` ships on the sea of ``seed`` (each test its own seed: no surface left over)."""
    return [Simulation(Config({**SEA, 'ocean.seed': seed, **changes,
                               'ship.initial_position': [8.0 * k, 0.0, 0.0]}))
            for k in range(count)]


def test_three_ships_compute_the_ocean_once_per_frame(counting):
    ships = _fleet(3, 21)
    assert ships[0].ocean is ships[1].ocean is ships[2].ocean
    assert counting.calls == 1                     # frame 0, for all three
    for _ in range(10):
        for ship in ships:
            ship.step(1)
    assert counting.calls == 11                    # frames 0 .. 10, once each
    assert len({round(float(s.state.position[0]), 6) for s in ships}) == 3   # three ships


def test_ships_on_one_sea_see_the_same_sea(counting):
    first, second = _fleet(2, 22)
    for _ in range(4):
        first.step(1)
        second.step(1)
        assert first._grid[0] is second._grid[0]   # the very same arrays
    alone = Simulation(Config({**SEA, 'ocean.seed': 22}))
    assert alone.ocean is first.ocean
    # a ship that starts later reads the same sea at the same frame
    alone.step(4)
    assert np.array_equal(alone._grid[0], first._grid[0])


def test_another_sea_is_another_ocean(counting):
    first, = _fleet(1, 23)
    other, = _fleet(1, 24)
    precise, = _fleet(1, 23, **{'ocean.precision': 'float64'})
    assert other.ocean is not first.ocean and precise.ocean is not first.ocean
    first.step(1)
    other.step(1)
    assert not np.array_equal(first._grid[0], other._grid[0])


def test_a_ship_paused_behind_the_fleet_gets_its_own_frames_right(counting):
    leader, laggard = _fleet(2, 25)
    leader.step(30)
    laggard.step(3)                                # far behind: frames recomputed for it
    reference = frames.FrameGrids(type(leader.ocean)(leader.ocean.config), 20.0)
    for frame in (3, 30):
        sim = laggard if frame == 3 else leader
        assert np.array_equal(sim._grid[0], reference.grids(frame)[0])
