"""Determinism: same parameters + seed -> bit-identical trajectories.

Two ``ship-sim run`` processes write byte-identical ``trajectory.csv`` files (floats are
written with ``repr``, which round-trips float64 exactly), and another seed gives another
trajectory (so the comparison can fail).  The node's side -- a ``ship_sim_node`` process
stepped by service publishes the same float64 poses -- is ``test/ros/test_node_determinism.py``.
"""
import pathlib
import subprocess
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
# A rough sea (waves really move the hull), clipped forces and composition6: every code path
# whose floating-point order could differ between processes is exercised.
SETTINGS = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64,
            'ocean.significant_wave_height': 2.0, 'ocean.seed': 7, 'solver.substeps': 20,
            'solver.method': 'composition6', 'hydrostatics.method': 'clipped',
            'ship.initial_angular_velocity': [0.1, -0.2, 0.05]}
FRAMES = 60


def _run(out: pathlib.Path, **extra) -> bytes:
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(FRAMES),
               '--quiet', '--out', str(out)]
    for key, value in dict(SETTINGS, **extra).items():
        command += ['--set', f'{key}={value}']
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    return (out / 'trajectory.csv').read_bytes()


def test_two_processes_write_identical_trajectories(tmp_path):
    first = _run(tmp_path / 'a')
    second = _run(tmp_path / 'b')
    assert first == second
    rows = np.loadtxt(tmp_path / 'a' / 'trajectory.csv', delimiter=',', skiprows=1)
    assert len(rows) == FRAMES + 1 and np.ptp(rows[:, 3]) > 0.05   # the hull really moved
    other = _run(tmp_path / 'c', **{'ocean.seed': 8})
    assert other != first
