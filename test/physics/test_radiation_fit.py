"""The radiation state-space fit (Perez & Fossen 2008) against B(omega), A(omega), known systems.

Truth: a rational kernel K(s) given in closed form (its B and A are exact), B(omega) and A(omega)
of Capytaine solved in the test on a coarse box, and the retardation function
K(t) = (2/pi) int B(omega) cos(omega t) d omega (Ogilvie 1964) evaluated by quadrature.
"""
import math

import numpy as np
import pytest
from scipy import integrate, linalg

from ship_sim.seakeeping import fit

#: A known passive kernel: K(s) = 3 s (s + 1) / ((s^2 + 0.8 s + 4)(s + 2)).
KNOWN_NUMERATOR = np.array([3.0, 3.0, 0.0])
KNOWN_DENOMINATOR = np.polymul([1.0, 0.8, 4.0], [1.0, 2.0])


def known_kernel(omega):
    k = np.polyval(KNOWN_NUMERATOR, 1j * omega) / np.polyval(KNOWN_DENOMINATOR, 1j * omega)
    return k.real, k.imag / omega   # B(omega), A(omega) - A_inf


def test_a_known_rational_kernel_is_recovered():
    omega = np.linspace(0.1, 12.0, 60)
    damping, added = known_kernel(omega)
    pair = fit.fit_pair(omega, damping, added, (2, 2))
    assert pair.order == 3
    dense = np.linspace(0.05, 20.0, 500)
    b_true, a_true = known_kernel(dense)
    k_fit = np.polyval(pair.numerator, 1j * dense) / np.polyval(pair.denominator, 1j * dense)
    np.testing.assert_allclose(k_fit.real, b_true, atol=1e-6 * np.max(np.abs(b_true)))
    np.testing.assert_allclose(k_fit.imag / dense, a_true, atol=1e-6 * np.max(np.abs(a_true)))
    assert np.all(linalg.eigvals(pair.a).real < 0.0)


def test_state_space_impulse_response_is_the_retardation_function():
    omega = np.linspace(0.05, 30.0, 400)
    damping, added = known_kernel(omega)
    model = fit.fit_pair(omega, damping, added, (2, 2))
    fine = np.linspace(0.0, 400.0, 400001)   # K(t) = (2/pi) int_0^inf B cos(w t) dw
    b_fine = known_kernel(np.maximum(fine, 1e-9))[0]
    for t in (0.3, 1.0, 2.5, 6.0):
        ogilvie = 2.0 / math.pi * integrate.simpson(b_fine * np.cos(fine * t), x=fine)
        impulse = model.c @ linalg.expm(model.a * t) @ model.b
        assert impulse == pytest.approx(ogilvie, abs=2e-3 * 3.0), t


def test_an_unstable_model_is_refused():
    with pytest.raises(fit.FitError) as error:
        fit.realise([1.0, 0.0], [1.0, -0.5, 4.0])
    assert 'unstable' in str(error.value) and '\n' not in str(error.value)


def test_a_fit_that_cannot_match_b_is_refused_with_its_error():
    omega = np.linspace(0.2, 6.0, 40)
    rng = np.random.default_rng(3)
    damping = rng.normal(0.0, 1.0, omega.size)   # not a radiation damping (changes sign)
    with pytest.raises(fit.FitError) as error:
        fit.fit_pair(omega, damping, np.zeros_like(omega), (3, 3), orders=(2, 3))
    message = str(error.value)
    assert 'Roll-Roll' in message and 'misses B(omega) by' in message and '%' in message


#: The coarse box of test/physics/test_seakeeping_database.py (same mesh, frequencies, headings,
#: so one session solves it once).
COARSE_OMEGAS = np.array([0.3, 0.7, 1.1, 1.4, 1.6, 1.8, 2.0, 2.2, 2.6, 3.3, 4.3, 6.0])
HEADINGS = [0.0, 0.5 * math.pi, math.pi]


@pytest.fixture(scope='module')
def coarse_box_database(tmp_path_factory):
    pytest.importorskip('capytaine')
    from ship_sim.config import Config
    from ship_sim.hull.builtin import box_mesh
    from ship_sim.seakeeping import database

    config = Config.load([], ['ship.mesh=builtin:box'])
    problem = database.hull_problem(config, mesh=box_mesh((10.0, 4.0, 2.0), 500))
    path = tmp_path_factory.getbasetemp() / 'coarse_box_seakeeping.nc'
    if not path.is_file():
        database.write(database.solve(problem, COARSE_OMEGAS, HEADINGS, command='test'), path)
    return database.load(path, problem.key)


def test_fit_reproduces_capytaine_damping_within_5_percent(coarse_box_database):
    db = coarse_box_database
    model = fit.fit_radiation(db)
    assert (2, 2) in model.fits and (3, 3) in model.fits and (4, 4) in model.fits
    assert (1, 3) in model.fits and (0, 4) in model.fits   # sway-roll, surge-pitch couplings
    assert np.all(linalg.eigvals(model.a).real < 0.0)
    response = fit.kernel_response(model, db.omega)
    for (i, j) in model.pairs:
        b = db.radiation_damping[:, i, j]
        error = np.max(np.abs(response[:, i, j].real - b)) / np.max(np.abs(b))
        assert error <= 0.05, (i, j, error)
    for i in (2, 4):   # heave and pitch added mass from the same model (Ogilvie)
        a_fit = db.added_mass_inf[i, i] + response[:, i, i].imag / db.omega
        a = db.added_mass[:, i, i]
        assert np.max(np.abs(a_fit - a)) <= 0.1 * np.max(np.abs(a - db.added_mass_inf[i, i]))
