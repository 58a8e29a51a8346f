"""The float64 trajectories stay bit-identical across refactors of the code.

The reference is the code as it was before the package was split into subpackages (commit
682b8dc), run on this machine: its ``ship-sim run`` writes a ``trajectory.csv`` for each case of
``test/data/pre_restructure/cases.json`` (the thesis' cargo ship with the PID animation, the
nose-heavy painting in a storm with both dampings, the torus on a rough sea with clipped forces
and composition6, the box with leapfrog, choppy JONSWAP waves, the heading controller and a start
at equilibrium, and the torus on a finite-depth TMA sea with a mass-normalised velocity PID).
Each case is re-run here in-process with ``config/thesis_model.yaml`` layered first (it pins every
setting whose default moved on since to the value of that time) and must reproduce every float64
of every frame exactly (the files store ``repr`` of each float, which round-trips).

Why the old code is run here rather than only read from files: the last bits of a trajectory
depend on the CPU (numpy's and the C library's arithmetic).  The ``.csv`` files in
``test/data/pre_restructure/`` were written by 682b8dc on an AMD Zen 1 machine; on a Zen 3
machine the same commit writes other last bits (frame 0 of the box case already differs by 4e-24
in a quaternion component from the equilibrium solve), and today's code reproduces that
machine's run exactly.  The stored files are the reference only where the commit cannot be
checked out (a copy of the repository without its history), and then only on a CPU like theirs.
"""
import io
import json
import os
import pathlib
import subprocess
import sys
import tarfile

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.io.trajectory import CSV_HEADER, state_row

DATA = pathlib.Path(__file__).resolve().parents[1] / 'data' / 'pre_restructure'
ROOT = pathlib.Path(__file__).resolve().parents[2]
CASES = json.loads((DATA / 'cases.json').read_text())
#: The last commit before the restructuring: the code the trajectories must stay identical to.
PRE_RESTRUCTURE = '682b8dc'


def _old_code(into: pathlib.Path):
    """Extract ship_sim/ and config/ of :data:`PRE_RESTRUCTURE` into ``into``; False if this
    copy of the repository does not have that commit."""
    try:
        archive = subprocess.run(['git', '-C', str(ROOT), 'archive', '--format=tar',
                                  PRE_RESTRUCTURE, 'ship_sim', 'config'],
                                 capture_output=True, check=True, timeout=120).stdout
    except (OSError, subprocess.SubprocessError):
        return False
    with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
        tar.extractall(into, filter='data')
    return True


@pytest.fixture(scope='module')
def reference(tmp_path_factory):
    """name -> (where it came from, the reference trajectory.csv text)."""
    old = tmp_path_factory.mktemp('pre_restructure')
    if not _old_code(old):
        return {name: (f'{DATA / name}.csv, written by {PRE_RESTRUCTURE} on another machine '
                       '(this copy has no git history to run it here)',
                       (DATA / f'{name}.csv').read_text()) for name in CASES}
    found = {}
    for name, case in CASES.items():
        out = old / 'runs' / name
        command = [sys.executable, '-c', 'import sys; from ship_sim.cli import main; '
                   'sys.exit(main())', 'run', '--frames', str(case['frames']), '--out',
                   str(out), '--no-bag', '--no-plots', '--quiet']
        for path in case['params_files']:
            command += ['--params-file', path]
        for key, value in case['set'].items():
            command += ['--set', f'{key}={json.dumps(value)}']
        done = subprocess.run(command, cwd=old, env={**os.environ, 'PYTHONPATH': str(old)},
                              capture_output=True, text=True, timeout=900)
        assert done.returncode == 0, done.stderr[-2000:]
        found[name] = (f'{PRE_RESTRUCTURE} run on this machine',
                       (out / 'trajectory.csv').read_text())
    return found


@pytest.mark.parametrize('name', sorted(CASES))
def test_trajectory_is_bit_identical_to_the_pre_restructure_code(name, reference):
    case = CASES[name]
    files = ['config/thesis_model.yaml'] + case['params_files']   # the thesis' model, pinned
    config = Config.load([str(ROOT / f) for f in files],
                         [f'{k}={json.dumps(v)}' for k, v in case['set'].items()])
    source, text = reference[name]
    lines = text.splitlines()
    assert lines[0] == CSV_HEADER
    expected = np.array([[float(v) for v in line.split(',')] for line in lines[1:]])
    sim = Simulation(config)
    rows = [state_row(sim.state)]
    for _ in range(case['frames']):
        rows.append(state_row(sim.step(1)))
    got = np.array(rows)
    assert got.shape == expected.shape
    assert np.ptp(got[:, 3]) > 1e-3                    # the hull moved: a comparison of substance
    differ = np.argwhere(got.view(np.int64) != expected.view(np.int64))
    assert differ.size == 0, (f'first differing (frame, column) against {source}: '
                              f'{differ[:3].tolist()}')
