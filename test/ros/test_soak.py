"""Short soak: bounds that are physics or memory, never timing.

The long version with its figures is ``ship-sim bench --suite soak`` (README "Robustness,
determinism and fleets").  Here: 12,000 frames (600 simulated seconds, ~200 heave periods) of
the undamped torus on calm water keep the solver's rotation orthonormal to 1e-9 and the
mechanical energy within 1e-3 of the energy of the motion (the reference potential is the
numpy clipping of :mod:`ship_sim.hull.hydrostatics`, independent of the kernel); the Python heap
does not grow over the frames; a node stepping and publishing 6000 frames keeps its resident
memory flat.
"""
import time
import tracemalloc

import numpy as np
import pytest

pytest.importorskip('rclpy')

from rclpy.executors import SingleThreadedExecutor  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.dynamics.simulation import Simulation  # noqa: E402
from ship_sim.ros.benchmarks.soak import (  # noqa: E402
    equilibrium_energy, mechanical_energy, orthonormality_error, rss_mb, SOAK)
from ship_sim.ros.node import ShipSimNode  # noqa: E402
from ship_sim.ros.parameters import parameter_overrides  # noqa: E402

SIM_ONLY = {key: value for key, value in SOAK.items()
            if key.startswith(('ship.', 'ocean.', 'solver.', 'hydrostatics.', 'damping.',
                               'pid.'))}


def test_long_undamped_run_stays_orthonormal_with_bounded_energy_and_flat_heap():
    sim = Simulation(Config(SIM_ONLY))
    e0 = mechanical_energy(sim)
    motion = e0 - equilibrium_energy(sim)
    assert motion > 100.0                     # J: the torus really oscillates
    heights = []
    sim.step(2000)
    tracemalloc.start()
    try:
        heap0 = tracemalloc.get_traced_memory()[0]
        drifts, errors = [], []
        for _ in range(10):
            sim.step(1000)
            drifts.append(abs(mechanical_energy(sim) - e0) / motion)
            errors.append(orthonormality_error(sim))
            heights.append(sim.state.position[2])
        heap = tracemalloc.get_traced_memory()[0] - heap0
    finally:
        tracemalloc.stop()
    assert sim.state.frame == 12000
    assert max(errors) < 1e-9, errors
    assert max(drifts) < 1e-3, drifts
    assert np.ptp(heights) > 0.01             # still oscillating: no hidden damping
    assert heap < 1_000_000, f'{heap} bytes of Python heap growth over 10,000 frames'


def test_node_memory_is_flat_over_thousands_of_published_frames(ros_context):
    config = Config(dict(SOAK, **{'ocean.grid_size': 16, 'solver.substeps': 5}))
    node = ShipSimNode(context=ros_context, parameter_overrides=parameter_overrides(config))
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    try:
        def run_to(frame: int, timeout: float = 90.0) -> None:
            end = time.monotonic() + timeout
            while node.simulation.state.frame < frame and time.monotonic() < end:
                executor.spin_once(timeout_sec=0.01)
            assert node.simulation.state.frame >= frame
        run_to(1000)
        rss0 = rss_mb()
        run_to(7000)
        growth = rss_mb() - rss0
        assert node.statistics.frames >= 7000      # every frame was published
        assert growth < 16.0, f'resident memory grew {growth:.1f} MB over 6000 frames'
        assert orthonormality_error(node.simulation) < 1e-9
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
