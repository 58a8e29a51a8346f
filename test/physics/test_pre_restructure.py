"""The float64 trajectories stay bit-identical across refactors of the code.

``test/data/pre_restructure/`` holds five ``trajectory.csv`` files written by
``ship-sim run`` with the code as it was before the package was split into subpackages
(commit 682b8dc), and ``cases.json`` the settings that made them: the thesis' cargo ship
with the PID animation, the nose-heavy painting in a storm with both dampings, the torus on a
rough sea with clipped forces and composition6, the box with leapfrog, choppy JONSWAP waves,
the heading controller and a start at equilibrium, and the torus on a finite-depth TMA sea
with a mass-normalised velocity PID.  ``config/thesis_model.yaml`` is layered first: it pins
every setting whose default moved on since to the value of that time.  Each is re-run here
in-process and must reproduce every float64 of every frame exactly (the files store ``repr`` of
each float, which round-trips).
"""
import json
import pathlib

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.io.trajectory import CSV_HEADER, state_row

DATA = pathlib.Path(__file__).resolve().parents[1] / 'data' / 'pre_restructure'
ROOT = pathlib.Path(__file__).resolve().parents[2]
CASES = json.loads((DATA / 'cases.json').read_text())


@pytest.mark.parametrize('name', sorted(CASES))
def test_trajectory_is_bit_identical_to_the_pre_restructure_code(name):
    case = CASES[name]
    files = ['config/thesis_model.yaml'] + case['params_files']   # the thesis' model, pinned
    config = Config.load([str(ROOT / f) for f in files],
                         [f'{k}={json.dumps(v)}' for k, v in case['set'].items()])
    lines = (DATA / f'{name}.csv').read_text().splitlines()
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
    assert differ.size == 0, f'first differing (frame, column): {differ[:3].tolist()}'
