"""Determinism: same parameters + seed -> bit-identical trajectories.

Two ``ship-sim run`` processes write byte-identical ``trajectory.csv`` files (floats are
written with ``repr``, which round-trips float64 exactly), and another seed gives another
trajectory (so the comparison can fail).  The node's side -- a ``ship_sim_node`` process
stepped by service publishes the same float64 poses -- is ``test/ros/test_node_determinism.py``;
the run itself is ``test/rough_sea.py``.
"""
import numpy as np

from rough_sea import FRAMES, run_trajectory as _run


def test_two_processes_write_identical_trajectories(tmp_path):
    first = _run(tmp_path / 'a')
    second = _run(tmp_path / 'b')
    assert first == second
    rows = np.loadtxt(tmp_path / 'a' / 'trajectory.csv', delimiter=',', skiprows=1)
    assert len(rows) == FRAMES + 1 and np.ptp(rows[:, 3]) > 0.05   # the hull really moved
    other = _run(tmp_path / 'c', **{'ocean.seed': 8})
    assert other != first
