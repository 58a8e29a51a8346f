"""The rough-sea run of the determinism tests (test/e2e/test_determinism.py compares two
``ship-sim run`` processes, test/ros/test_node_determinism.py the node with one of them).

A rough sea (waves really move the hull), clipped forces and composition6: every code path
whose floating-point order could differ between processes is exercised.
"""
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
SETTINGS = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64,
            'ocean.significant_wave_height': 2.0, 'ocean.seed': 7, 'solver.substeps': 20,
            'solver.method': 'composition6', 'hydrostatics.method': 'clipped',
            'ship.initial_angular_velocity': [0.1, -0.2, 0.05]}
FRAMES = 60


def run_trajectory(out: pathlib.Path, **extra) -> bytes:
    """``ship-sim run`` of SETTINGS (updated by ``extra``) as a process: its trajectory.csv."""
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(FRAMES),
               '--quiet', '--out', str(out)]
    for key, value in dict(SETTINGS, **extra).items():
        command += ['--set', f'{key}={value}']
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    return (out / 'trajectory.csv').read_bytes()
