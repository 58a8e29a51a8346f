"""``ship-sim run``: the trajectory.csv / params.yaml contract, as a real subprocess."""
import csv
import fcntl
import os
import pathlib
import pty
import struct
import subprocess
import sys
import termios

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import yaml

from ship_sim.io.trajectory import CSV_HEADER

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _run(*args, env=None):
    return subprocess.run([sys.executable, '-m', 'ship_sim.cli', 'run', *args], cwd=ROOT,
                          capture_output=True, text=True, env=env, timeout=300)


def test_run_writes_the_csv_contract(tmp_path):
    out = tmp_path / 'run'
    result = _run('--frames', '6', '--out', str(out), '--quiet',
                  '--set', 'ship.mesh=builtin:box', '--set', 'ocean.spectrum=flat',
                  '--set', 'ocean.grid_size=4', '--set', 'solver.substeps=3',
                  '--set', 'ship.initial_position=[1.0, -2.0, 0.25]',
                  '--set', 'ship.initial_orientation=[0.0, 0.0, 0.4]',
                  '--set', 'ship.initial_velocity=[0.5, 0.0, 0.0]',
                  '--set', 'control.mode=force',      # the free-floating ship: nothing along x
                  '--set', 'hydrodynamics.model=thesis')   # (no surge added mass or damping)
    assert result.returncode == 0, result.stderr
    assert result.stdout == '' and result.stderr == ''          # --quiet
    with open(out / 'trajectory.csv', newline='') as stream:
        rows = list(csv.reader(stream))
    assert ','.join(rows[0]) == CSV_HEADER
    assert rows[0] == ['t', 'x', 'y', 'z', 'qx', 'qy', 'qz', 'qw', 'vx', 'vy', 'vz',
                       'wx', 'wy', 'wz', 'fx', 'fy', 'fz', 'tx', 'ty', 'tz']
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (7, 20)                                 # N + 1 rows, frame 0 first
    np.testing.assert_allclose(data[:, 0], np.arange(7) / 20.0, atol=1e-12)
    np.testing.assert_allclose(data[0, 1:4], [1.0, -2.0, 0.25])
    np.testing.assert_allclose(data[0, 4:8], Rotation.from_euler('xyz', [0, 0, 0.4]).as_quat(),
                               atol=1e-15)
    np.testing.assert_allclose(data[0, 8:11], [0.5, 0.0, 0.0])
    # frame 0's force: the box 0.25 m above its rest draft of 1 m (mass = half its volume)
    assert data[0, 16] == pytest.approx(1020.0 * 9.8 * 40.0 * 0.75, rel=1e-9)
    # moving at 0.5 m/s along x with nothing acting along x
    np.testing.assert_allclose(data[:, 1], 1.0 + 0.5 * data[:, 0], atol=1e-9)
    params = yaml.safe_load((out / 'params.yaml').read_text())['/**']['ros__parameters']
    assert params['ship']['mesh'] == 'builtin:box'
    assert params['solver']['substeps'] == 3


def test_run_overwrites_and_says_so(tmp_path):
    out = tmp_path / 'again'
    args = ('--frames', '1', '--out', str(out), '--set', 'ocean.spectrum=flat',
            '--set', 'ocean.grid_size=4', '--set', 'solver.substeps=2')
    env = {**os.environ, 'CI': '1'}
    first = _run(*args, env=env)
    assert first.returncode == 0, first.stderr
    assert 'overwriting' not in first.stderr
    second = _run(*args, env=env)
    assert second.returncode == 0
    assert 'overwriting trajectory.csv, params.yaml' in second.stderr
    assert '\r' not in second.stderr                             # no progress bar under CI
    assert len((out / 'trajectory.csv').read_text().splitlines()) == 3


def test_run_refuses_bad_input(tmp_path):
    result = _run('--frames', '-3', '--out', str(tmp_path / 'x'))
    assert result.returncode == 2
    assert '--frames' in result.stderr and 'Traceback' not in result.stderr
    blocker = tmp_path / 'file'
    blocker.write_text('x')
    result = _run('--frames', '1', '--out', str(blocker))
    assert result.returncode == 2 and 'not a directory' in result.stderr


def test_progress_bar_on_a_terminal(tmp_path):
    """stderr on a pseudo-terminal (80 columns, CI unset): tqdm draws the bar to 100 %."""
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack('HHHH', 24, 80, 0, 0))
    env = {k: v for k, v in os.environ.items() if k != 'CI'}
    try:
        result = subprocess.run(
            [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', '3',
             '--out', str(tmp_path / 'tty'), '--set', 'ocean.spectrum=flat',
             '--set', 'ocean.grid_size=4', '--set', 'solver.substeps=2'],
            cwd=ROOT, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=slave, env=env,
            timeout=300)
    finally:
        os.close(slave)
    shown = b''
    while True:
        try:
            chunk = os.read(master, 4096)
        except OSError:                     # EIO once the child's end is closed (Linux)
            break
        if not chunk:
            break
        shown += chunk
    os.close(master)
    assert result.returncode == 0
    assert b'3/3' in shown and b'100%' in shown and b'frame/s' in shown
