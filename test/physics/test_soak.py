"""Short soak of the solver alone: bounds that are physics or memory, never timing.

12,000 frames (600 simulated seconds, ~200 heave periods) of the undamped torus on calm water
keep the solver's rotation orthonormal to 1e-9 and the mechanical energy within 1e-3 of the
energy of the motion (the reference potential is the numpy clipping of
:mod:`ship_sim.hull.hydrostatics`, independent of the kernel); the Python heap does not grow
over the frames.  The node's soak is in ``test/ros/test_node_soak.py``; the long version with its
figures is ``ship-sim bench --suite soak`` (``docs/robustness.md``, "Long runs and load").
"""
import tracemalloc

import numpy as np

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.ros.benchmarks.soak import (equilibrium_energy, mechanical_energy,
                                          orthonormality_error, SOAK)

SIM_ONLY = {key: value for key, value in SOAK.items()
            if key.startswith(('ship.', 'ocean.', 'solver.', 'hydrostatics.', 'damping.',
                               'pid.', 'control.', 'hydrodynamics.'))}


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
