"""The float32 ocean (``ocean.precision: float32``): recurrence phasors and a complex64 FFT.

- after 2 h of simulated time (frame 144,000 at 20 fps, at both ends of an anchor span) the
  heights are within 1e-6 m of the exact-phase float64 grid (thesis 2.17, 2.18);
- the phasor recurrence alone, never re-anchored, stays within 1e-9 of e^{-i w t} over those
  144,000 frames on the fastest modes of the grid (rounding does not drift);
- a frame's grid is the same bits whatever was asked before (order, jumps, going back) and in
  another process; a simulation on it is bit-identical across processes;
- the float32 path is really taken (its grid differs from the float64 one in the last bits)
  and the float64 path is bit for bit ``height_and_rate`` at ``k / frame_rate``.
"""
import hashlib
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.ocean import frames
from ship_sim.ocean.surface import OceanSurface

ROOT = pathlib.Path(__file__).resolve().parents[2]
FPS = 20.0
TWO_HOURS = int(2 * 3600 * FPS)
SEAS = {'mild': {}, 'storm': {'ocean.significant_wave_height': 4.0, 'ocean.grid_size': 128}}


def _surface(precision: str, **changes) -> OceanSurface:
    return OceanSurface(Config({'ocean.precision': precision, **changes}))


@pytest.mark.parametrize('sea', sorted(SEAS))
def test_two_hours_of_recurrence_stay_within_a_micrometre_of_the_exact_phase(sea):
    fast = _surface('float32', **SEAS[sea]).frame_grids(FPS)
    exact = _surface('float64', **SEAS[sea])
    span = frames.ANCHOR_FRAMES
    last = TWO_HOURS + span - 1                   # the farthest frame from its anchor
    for frame in (TWO_HOURS, TWO_HOURS + 1, last):
        eta, rate = fast.grids(frame)
        eta_exact, rate_exact = exact.height_and_rate(frame / FPS)
        assert np.max(np.abs(eta - eta_exact)) < 1e-6
        assert np.max(np.abs(rate - rate_exact)) < 1e-5 * max(1.0, np.abs(rate_exact).max())
        assert np.std(eta_exact) > 0.1             # a real sea


def test_unanchored_recurrence_does_not_drift_over_two_hours():
    ocean = _surface('float32')
    omega = np.sort(ocean.omega.reshape(-1))[-2000:].reshape(1, -1).copy()   # fastest modes
    rotation = np.exp(-1j * omega / FPS)
    real, imag = np.ones_like(omega), np.zeros_like(omega)
    out = np.empty(omega.shape, dtype=np.complex64)
    mix = np.zeros((4,) + omega.shape)
    frames.advance_spectrum(real, imag, rotation.real.copy(), rotation.imag.copy(), TWO_HOURS,
                            mix, out)
    exact = np.exp(-1j * omega * (TWO_HOURS / FPS))
    assert np.max(np.abs(real + 1j * imag - exact)) < 1e-9
    assert np.max(omega) * TWO_HOURS / FPS > 1e4       # many turns: a test of substance


def test_a_frame_is_the_same_bits_whatever_was_asked_before():
    orders = ([5, 6, 7, 70, 71, 3], [71, 70, 3, 7, 6, 5], [3, 70, 5, 71, 7, 6])
    results = []
    for order in orders:
        grids = _surface('float32', **{'ocean.grid_size': 64}).frame_grids(FPS)
        results.append({k: grids.grids(k) for k in order})
    for other in results[1:]:
        for frame, (eta, rate) in results[0].items():
            assert np.array_equal(other[frame][0], eta) and np.array_equal(other[frame][1], rate)


def test_float32_is_really_taken_and_float64_is_the_exact_path():
    fast = _surface('float32').frame_grids(FPS)
    exact_surface = _surface('float64')
    exact = exact_surface.frame_grids(FPS)
    eta32, _ = fast.grids(33)
    eta64, rate64 = exact.grids(33)
    reference = exact_surface.height_and_rate(33 / FPS)
    assert np.array_equal(eta64, reference[0]) and np.array_equal(rate64, reference[1])
    assert not np.array_equal(eta32, eta64)        # not silently the float64 path
    assert np.max(np.abs(eta32 - eta64)) < 1e-6
    assert fast.precision == 'float32' and exact.precision == 'float64'


PROCESS = (
    'import hashlib, sys\n'
    'from ship_sim.config import Config\n'
    'from ship_sim.dynamics.simulation import Simulation\n'
    'from ship_sim.ocean.surface import OceanSurface\n'
    "grids = OceanSurface(Config({'ocean.seed': 11})).frame_grids(20.0)\n"
    'h = hashlib.sha256()\n'
    'for k in (0, 1, 2, 64, 65, 1000):\n'
    '    eta, rate = grids.grids(k)\n'
    '    h.update(eta.tobytes()); h.update(rate.tobytes())\n'
    "sim = Simulation(Config({'ocean.seed': 11, 'ocean.grid_size': 64,\n"
    "                         'solver.substeps': 10}))\n"
    'for _ in range(12):\n'
    '    s = sim.step(1)\n'
    '    h.update(s.position.tobytes()); h.update(s.orientation.tobytes())\n'
    'sys.stdout.write(h.hexdigest())\n')


def test_float32_sea_and_trajectory_are_bit_identical_across_processes():
    digests = [subprocess.run([sys.executable, '-c', PROCESS], cwd=ROOT, capture_output=True,
                              text=True, timeout=900, check=True).stdout.strip()
               for _ in range(2)]
    here = hashlib.sha256()
    grids = OceanSurface(Config({'ocean.seed': 11})).frame_grids(20.0)
    asked = {k: grids.grids(k) for k in (1000, 65, 0, 64, 2, 1)}   # another order here
    for k in (0, 1, 2, 64, 65, 1000):
        here.update(asked[k][0].tobytes())
        here.update(asked[k][1].tobytes())
    sim = Simulation(Config({'ocean.seed': 11, 'ocean.grid_size': 64, 'solver.substeps': 10}))
    for _ in range(12):
        state = sim.step(1)
        here.update(state.position.tobytes())
        here.update(state.orientation.tobytes())
    assert digests[0] == digests[1] == here.hexdigest()
