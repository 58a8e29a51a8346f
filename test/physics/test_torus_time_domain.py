"""The builtin torus (the default hull) in the time domain against its shipped database.

``hydrodynamics.model: linear`` on the default configuration with the shipped database
(ship_sim/seakeeping/data/torus.nc, Capytaine on the torus' BEM mesh): the torus released
1 cm above its calm-water equilibrium must heave as linear theory from that database says.

The truth is linear theory's whole free decay, x(t) = (2 / pi) int B C / |Z|^2 cos(w t) dw
with Z = C - w^2 (M + A(w)) + i w B(w) (ship_sim/seakeeping/frequency.py, ``free_decay``):
the ring's interior free surface (a moonpool) has its own piston mode at 4.4 rad/s, just below
the heave resonance, so the decay holds two damped oscillations and no one complex root of
det Z describes it.  The same least-squares damped cosine is
fitted to theory and time domain: its period within 3 % and decay ratio per cycle within 15 %;
and the two curves agree within 10 % of the release height over the first four periods.
"""
import math

import numpy as np
import pytest
from scipy.optimize import curve_fit

from ship_sim import Config, Simulation
from ship_sim.seakeeping import database, frequency

pytest.importorskip('xarray')

LINEAR = {'hydrodynamics.model': 'linear', 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
          'solver.substeps': 10, 'control.mode': 'force', 'pid.enabled': False,
          'pid.heading.enabled': False}
RELEASE = 0.01   # m above the calm-water equilibrium


@pytest.fixture(scope='module')
def torus():
    config = Config.load([], []).replace(LINEAR)
    assert config['ship.mesh'] == 'builtin:torus'
    db, sentence = database.find(config)
    if db is None:
        pytest.fail(sentence)
    rest = Simulation(config.replace({'ship.start_at_equilibrium': True,
                                      'hydrodynamics.model': 'thesis'})).state
    return config, db, float(rest.position[2])


def period_and_decay(t, signal, period_guess):
    """Period and decay ratio per cycle of a least-squares damped cosine
    c + e^{-s t} (a cos(w t) + b sin(w t)) from the first half period on."""
    keep = t >= 0.5 * period_guess

    def model(tt, c, s, w, a, b):
        return c + np.exp(-s * tt) * (a * np.cos(w * tt) + b * np.sin(w * tt))

    guess = (0.0, 0.5, 2.0 * math.pi / period_guess, signal[0], 0.0)
    (c, s, w, a, b), _ = curve_fit(model, t[keep], signal[keep], p0=guess, maxfev=20000)
    return 2.0 * math.pi / w, math.exp(-s * 2.0 * math.pi / w)


def test_free_heave_decay_matches_linear_theory_of_its_database(torus):
    config, db, rest_z = torus
    period_n = frequency.natural_periods(db)['heave']
    sim = Simulation(config.replace({'ship.initial_position': [0.0, 0.0, rest_z + RELEASE]}))
    assert sim.hydrodynamics_note == ''
    rows = []
    for _ in range(int(6.0 * period_n * sim.frame_rate)):
        state = sim.step()
        rows.append((state.time, state.position[2] - rest_z))
    rows = np.array(rows)
    times, heave = rows[:, 0], rows[:, 1]
    theory = frequency.free_decay(db, 2, times, RELEASE)
    period, decay = period_and_decay(times, heave, period_n)
    period_theory, decay_theory = period_and_decay(times, theory, period_n)
    early = times <= 4.0 * period_n
    gap = float(np.max(np.abs(heave - theory)[early]))
    print(f'torus heave: period {period:.4f} s vs {period_theory:.4f}, decay per cycle '
          f'{decay:.4f} vs {decay_theory:.4f}, largest gap {gap / RELEASE:.3f} of the release')
    assert period == pytest.approx(period_theory, rel=0.03)
    assert decay == pytest.approx(decay_theory, rel=0.15)
    assert gap <= 0.10 * RELEASE
