"""Time-domain RAOs of the box in regular head waves against Capytaine's frequency domain.

Capytaine is solved here on a coarse panel mesh of the builtin box (radiation and head-sea
diffraction); its RAO is the frequency-domain solution of
``[-w^2 (M + A(w)) - i w B(w) + C] xi = X(w, pi)``.  The time domain (``hydrodynamics.model:
linear``, the same dataset fitted to a state-space radiation model) runs the box in one
regular wave travelling to -x (a single mode of the FFT ocean, holding one wavelength per
patch), and the steady heave and pitch amplitudes per metre of wave amplitude are read by a
least-squares fit at the wave frequency over the last periods.  They must lie within 10 % of
Capytaine's at every run period from 0.5x to 3x the heave natural period -- also where its RAO
is below 10 % of its peak (the peak over 0.5x-3x), which the issue exempts -- and the heave
RAO tends to 1 in long waves.

The short waves need their own solve, not the decay test's (test/physics/coarse_box.py: a
lid 1 cm below the waterline on a parallelepiped mesh, solved to 3.6 rad/s; above 3.8 rad/s its
B(omega) turns negative, irregular frequencies the submerged lid does not remove): ship_sim's
own Capytaine set-up (ship_sim/seakeeping/database.py, the lid on the waterplane) on a coarse
box mesh of :data:`TRIANGLES`, whose largest panel radius is at most an eighth of the shortest
run wavelength (Capytaine's resolution rule, checked), at :data:`OMEGAS` up to 4.4 rad/s, past
the shortest wave (0.5 x 3.07 s: 4.09 rad/s, 3.7 m, 0.37 L), so that every run wave lies inside
the band (the excitation is zero above it).
"""
import math

import numpy as np
import pytest
from regular_waves import capytaine_rao, head_sea, steady_heave_and_pitch  # test/physics/

from ship_sim import Config, Simulation
from ship_sim.hull.builtin import box_mesh
from ship_sim.ocean import dispersion
from ship_sim.seakeeping import database, timedomain

RHO = 1020.0
G = 9.8

# Capytaine's RAOs are of the free-floating hull (control.mode force: no thrust or resistance).
pytestmark = pytest.mark.thesis_model

cpt = pytest.importorskip('capytaine')

BOX = {'ship.mesh': 'builtin:box', 'density': RHO, 'gravity': G, 'solver.substeps': 4,
       'hydrostatics.method': 'clipped', 'solver.frame_rate': 20.0}
AMPLITUDE = 0.05
HEAVE_PERIOD = 3.07       # about the box's heave natural period (../shared/docs/seakeeping.md)
#: Radiation and diffraction frequencies (rad/s) and triangles of the whole box mesh of this
#: module's Capytaine solve: 520 wet panels and a 168-panel lid, resolving waves to 4.45 rad/s.
OMEGAS = np.linspace(0.2, 4.4, 22)
TRIANGLES = 1000
#: Wave periods of the time-domain runs (0.5x to 3x the heave natural period) and the long
#: wave of the RAO -> 1 check.
PERIODS = (1.54, 1.8, 2.1, 2.6, 3.1, 3.6, 4.5, 6.5, 9.0)
CASES = [(period, mode) for period in PERIODS for mode in ('heave', 'pitch')]
LONG_PERIOD = 14.0


def coarse_problem():
    """The builtin box at its equilibrium on the coarse BEM mesh (ship_sim's mass properties)."""
    config = Config({**BOX, 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
                     'hydrodynamics.model': 'thesis'})
    return database.hull_problem(config, mesh=box_mesh((10.0, 4.0, 2.0), TRIANGLES))


@pytest.fixture(scope='module')
def box():
    dataset = database.solve(coarse_problem(), OMEGAS, [math.pi])
    return dataset, timedomain.LinearModel.from_dataset(dataset)


def test_the_solve_resolves_the_shortest_wave_run():
    body = database._floating_body(cpt, coarse_problem())
    assert body.lid_mesh is not None and body.lid_mesh.nb_faces > 0   # irregular frequencies
    shortest = min(PERIODS)
    assert shortest <= 0.5 * HEAVE_PERIOD * 1.01
    wavelength = 2.0 * math.pi / float(dispersion.wavenumber(2.0 * math.pi / shortest, 0.0, G))
    assert body.minimal_computable_wavelength <= wavelength       # 8 panel radii per wave
    assert 2.0 * math.pi / shortest < OMEGAS[-1]


def time_domain_rao(model, period):
    """Steady heave (m/m) and pitch (rad/m) amplitudes in the regular head sea."""
    ocean, _, _ = head_sea(period, AMPLITUDE, gravity=G)
    sim = Simulation(Config({**BOX, 'hydrodynamics.model': 'linear'}), ocean=ocean,
                     hydrodynamics=model)
    assert sim.hydrodynamics_note == ''
    ramp = 2.0 * period               # the regular wave's ramp-in: no surge drift from a jump
    sim.hydrodynamics.excitation.ramp_time = ramp
    # pitch's transient (zeta 0.055) dies out within 45 s
    return steady_heave_and_pitch(sim, period, AMPLITUDE, ramp + 45.0)


@pytest.fixture(scope='module')
def peaks(box):
    dataset, _ = box
    assert 2.0 * math.pi / OMEGAS[-1] < 0.5 * HEAVE_PERIOD             # inside the band
    dense = 2.0 * math.pi / np.linspace(0.5 * HEAVE_PERIOD, 3.0 * HEAVE_PERIOD, 200)
    return np.array([capytaine_rao(dataset, w) for w in dense]).max(axis=0)


_RUNS = {}


def _run(model, period):
    """time_domain_rao, once per period for both modes."""
    if period not in _RUNS:
        _RUNS[period] = time_domain_rao(model, period)
    return _RUNS[period]


@pytest.mark.parametrize('period, mode', CASES)
def test_heave_and_pitch_raos_match_capytaine(box, peaks, period, mode):
    dataset, model = box
    column = ('heave', 'pitch').index(mode)
    expected = capytaine_rao(dataset, 2.0 * math.pi / period)[column]
    measured = _run(model, period)[column]
    # 10 % of Capytaine's own RAO even where it is below 10 % of its peak (stricter than the
    # issue, which exempts those; measured within 2.8 % everywhere, docs/seakeeping.md)
    below = '' if expected > 0.1 * peaks[column] else ' (below 10 % of its peak)'
    assert measured == pytest.approx(expected, rel=0.10), f'{mode} at {period} s{below}'


def test_heave_rao_tends_to_one_in_long_waves(box):
    _, model = box
    heave, _ = time_domain_rao(model, LONG_PERIOD)
    assert heave == pytest.approx(1.0, abs=0.05)
