"""Spectra and spreading against literature formulas, published values and wavespectra."""
import math

import numpy as np
import pytest
from scipy import integrate, optimize, special
from scipy.constants import g as G_WAVESPECTRA
from wavespectra.construct import frequency as ws

from ship_sim.config import Config
from ship_sim.errors import ParameterError
from ship_sim.ocean import dispersion, spectra, spreading


def quad_m0(spectrum, n=0):
    """m_n by adaptive quadrature (independent of the library's Simpson rule)."""
    wp = spectrum.peak_frequency
    f = lambda w: w ** n * float(spectrum.density(w))  # noqa: E731
    pieces = [(0.0, 0.8 * wp), (0.8 * wp, 1.2 * wp), (1.2 * wp, 5 * wp), (5 * wp, math.inf)]
    return sum(integrate.quad(f, a, b, limit=400, epsrel=1e-12, epsabs=0.0)[0]
               for a, b in pieces)


# --- published values ---------------------------------------------------------------------
def test_jonswap_fetch_law_published_values():
    # U10 = 10 m/s, F = 100 km, g = 9.81 (physics.md reference values)
    s = spectra.Jonswap.from_fetch(10.0, 100e3, 9.81)
    assert s.alpha == pytest.approx(0.01006, abs=5e-5)
    assert s.omega_p == pytest.approx(1.008, abs=1e-3)
    assert 4 * math.sqrt(quad_m0(s)) == pytest.approx(2.14, abs=0.01)
    assert s.peak_frequency == pytest.approx(1.008, abs=1e-3)


def test_jonswap_formula():
    # Hasselmann et al. (1973) written out independently
    a, wp, gam, g = 0.012, 0.9, 2.5, 9.81
    s = spectra.Jonswap(a, wp, gam, g)
    for w in (0.5, 0.85, 0.9, 0.95, 1.7):
        sigma = 0.07 if w <= wp else 0.09
        ref = (a * g ** 2 / w ** 5 * math.exp(-1.25 * (wp / w) ** 4)
               * gam ** math.exp(-(w - wp) ** 2 / (2 * sigma ** 2 * wp ** 2)))
        assert float(s.density(w)) == pytest.approx(ref, rel=1e-12)


def test_pierson_moskowitz_wind_form_and_hs():
    u, g = 15.0, 9.81
    s = spectra.PiersonMoskowitz.from_wind(u, g)
    for w in (0.3, 0.6, 1.0, 2.0):
        ref = 8.1e-3 * g ** 2 / w ** 5 * math.exp(-0.74 * (g / (u * w)) ** 4)
        assert float(s.density(w)) == pytest.approx(ref, rel=1e-12)
    # Hs ~ 0.21 U19.5^2 / g (Pierson & Moskowitz 1964)
    assert 4 * math.sqrt(quad_m0(s)) == pytest.approx(0.21 * u ** 2 / g, rel=0.01)
    assert s.m0 == pytest.approx(quad_m0(s), rel=1e-9)


def test_pierson_moskowitz_hs_tp_form():
    s = spectra.PiersonMoskowitz.from_hs_tp(3.0, 9.0, 9.81)
    wp = 2 * math.pi / 9.0
    for w in (0.4, wp, 1.3):
        ref = 5 / 16 * 3.0 ** 2 * wp ** 4 / w ** 5 * math.exp(-1.25 * (wp / w) ** 4)
        assert float(s.density(w)) == pytest.approx(ref, rel=1e-12)
    assert 4 * math.sqrt(quad_m0(s)) == pytest.approx(3.0, rel=1e-9)
    peak = optimize.minimize_scalar(lambda w: -float(s.density(w)), bounds=(0.3, 1.5),
                                    method='bounded', options={'xatol': 1e-10}).x
    assert peak == pytest.approx(wp, rel=1e-6)


def test_jonswap_hs_tp_form():
    s = spectra.Jonswap.from_hs_tp(2.5, 8.0, 9.81, gamma=3.3)
    assert 4 * math.sqrt(quad_m0(s)) == pytest.approx(2.5, rel=1e-8)
    assert s.peak_period == pytest.approx(8.0, rel=1e-12)


def test_ochi_terms_integrate_and_lambda_one_is_pm():
    o = spectra.OchiHubble(2.0, 1.2, 0.6, 1.1, 2.7, 1.4)
    for hs, wm, lam in ((2.0, 0.6, 2.7), (1.2, 1.1, 1.4)):
        m0 = integrate.quad(lambda w: float(spectra.OchiHubble.term(np.array(w), hs, wm, lam)),
                            1e-3, 40.0, points=[wm], limit=400, epsrel=1e-12)[0]
        assert m0 == pytest.approx(hs ** 2 / 16, rel=1e-8)
    assert quad_m0(o) == pytest.approx((2.0 ** 2 + 1.2 ** 2) / 16, rel=1e-8)
    # lambda = 1 (one term) is the PM Hs-Tp form with omega_p = omega_m
    single = spectra.OchiHubble(1.7, 0.0, 0.8, 1.0, 1.0, 1.0)
    pm = spectra.PiersonMoskowitz.from_hs_tp(1.7, 2 * math.pi / 0.8, 9.81)
    w = np.linspace(0.2, 3.0, 50)
    np.testing.assert_allclose(single.density(w), pm.density(w), rtol=1e-12)


def test_ochi_formula_and_most_probable_family():
    hs = 0.54
    o = spectra.OchiHubble.from_hs(hs)
    # Ochi & Hubble (1976) most-probable family
    assert (o.hs1, o.hs2) == pytest.approx((0.84 * hs, 0.54 * hs))
    assert o.wm1 == pytest.approx(0.70 * math.exp(-0.046 * hs))
    assert o.wm2 == pytest.approx(1.15 * math.exp(-0.039 * hs))
    assert (o.lambda1, o.lambda2) == pytest.approx((3.0, 1.54 * math.exp(-0.062 * hs)))
    w = 0.9
    ref = 0.0
    for h, wm, lam in ((o.hs1, o.wm1, o.lambda1), (o.hs2, o.wm2, o.lambda2)):
        c = (4 * lam + 1) / 4
        ref += 0.25 * (c * wm ** 4) ** lam / special.gamma(lam) * h ** 2 / w ** (4 * lam + 1) \
            * math.exp(-c * (wm / w) ** 4)
    assert float(o.density(w)) == pytest.approx(ref, rel=1e-12)


def test_phillips_amplitude_ties_thesis_2_15_to_alpha():
    alpha, v, g, size = 8.1e-3, 12.0, 9.8, 3000.0
    ph = spectra.Phillips(alpha, v, g)
    assert quad_m0(ph) == pytest.approx(alpha * v ** 4 / (4 * g ** 2), rel=1e-9)
    # Tessendorf's sum: Var(eta) = sum_k (P_h(k) + P_h(-k)) over the modes 2 pi (n, m)/L
    amp = spectra.phillips_amplitude(alpha, size)
    n = 1024
    k1 = 2 * math.pi * np.fft.fftfreq(n, d=size / n)
    kx, ky = np.meshgrid(k1, k1)
    var = 2.0 * spectra.phillips_k_spectrum(kx, ky, amp, v, 0.3, g).sum()
    assert var == pytest.approx(ph.m0, rel=0.01)


def test_tma_depth_factor_and_limits():
    j = spectra.Jonswap.from_fetch(8.33, 100e3, 9.8)
    w = np.linspace(0.3, 3.0, 40)
    deep = spectra.TMA(j, depth=5000.0)
    np.testing.assert_allclose(deep.density(w), j.density(w), rtol=1e-9)
    assert spectra.TMA(j, depth=0.0).density(0.8) == pytest.approx(float(j.density(0.8)))
    h = 12.0
    tma = spectra.TMA(j, depth=h)
    for wi in (0.4, 0.9, 1.5):
        k = optimize.brentq(lambda k: 9.8 * k * math.tanh(k * h) - wi ** 2, 1e-9, 100.0,
                            xtol=1e-15)
        phi = math.tanh(k * h) ** 2 / (1 + 2 * k * h / math.sinh(2 * k * h))
        assert float(tma.density(wi)) == pytest.approx(float(j.density(wi)) * phi, rel=1e-10)
    # shallow limit of Kitaigorodskii's factor: Phi -> omega^2 h / (2 g)
    wi, h = 0.05, 2.0
    assert float(spectra.kitaigorodskii_factor(wi, h, 9.8)) == pytest.approx(
        wi ** 2 * h / (2 * 9.8), rel=1e-3)
    # TMA tends to JONSWAP as the depth grows
    errors = [np.max(np.abs(spectra.TMA(j, d).density(w) / j.density(w) - 1))
              for d in (10.0, 30.0, 100.0)]
    assert errors[0] > errors[1] > errors[2]


def test_dispersion_relation_solved():
    w = np.geomspace(0.01, 20.0, 200)
    for h in (0.5, 10.0, 200.0):
        k = dispersion.wavenumber(w, h, 9.81)
        np.testing.assert_allclose(9.81 * k * np.tanh(k * h), w ** 2, rtol=1e-12)
    np.testing.assert_allclose(dispersion.wavenumber(w, 0.0, 9.81), w ** 2 / 9.81)
    np.testing.assert_allclose(dispersion.angular_frequency(dispersion.wavenumber(w, 7.0), 7.0), w,
                               rtol=1e-12)


# --- cross-check against wavespectra (E(f) in m^2/Hz; S(omega) = E(f) / 2 pi) --------------
F_HZ = np.linspace(0.04, 0.6, 57)


def test_pm_matches_wavespectra():
    s = spectra.PiersonMoskowitz(8.1e-3, 2 * math.pi * 0.1, G_WAVESPECTRA)
    ef = ws.pierson_moskowitz(F_HZ, fp=0.1, alpha=8.1e-3).values
    np.testing.assert_allclose(s.density(2 * math.pi * F_HZ), ef / (2 * math.pi), rtol=1e-10)


def test_jonswap_matches_wavespectra():
    s = spectra.Jonswap(0.01, 2 * math.pi * 0.12, 3.3, G_WAVESPECTRA)
    ef = ws.jonswap(F_HZ, fp=0.12, alpha=0.01, gamma=3.3).values
    np.testing.assert_allclose(s.density(2 * math.pi * F_HZ), ef / (2 * math.pi), rtol=1e-10)


def test_tma_matches_wavespectra():
    # wavespectra uses the Chen & Thomson approximate wavenumber: agreement to ~0.5 %
    j = spectra.Jonswap(0.01, 2 * math.pi * 0.12, 3.3, G_WAVESPECTRA)
    s = spectra.TMA(j, depth=15.0)
    ef = ws.tma(F_HZ, fp=0.12, dep=15.0, alpha=0.01, gamma=3.3).values
    np.testing.assert_allclose(s.density(2 * math.pi * F_HZ), ef / (2 * math.pi), rtol=5e-3)


# --- configuration, rescaling -------------------------------------------------------------
@pytest.mark.parametrize('name', ['phillips', 'pierson_moskowitz', 'jonswap', 'tma', 'ochi'])
def test_rescale_to_hs_exact(name):
    cfg = Config({'ocean.spectrum': name, 'ocean.significant_wave_height': 1.7,
                  'ocean.depth': 25.0, 'ocean.patch_size': 1000.0})
    s = spectra.spectrum_from_config(cfg)
    assert 4 * math.sqrt(quad_m0(s)) == pytest.approx(1.7, rel=1e-8)
    assert s.significant_wave_height == pytest.approx(1.7, rel=1e-12)


def test_physical_law_when_hs_zero():
    cfg = Config({'ocean.spectrum': 'jonswap', 'ocean.significant_wave_height': 0.0,
                  'gravity': 9.81, 'ocean.patch_size': 1000.0})
    assert spectra.spectrum_from_config(cfg).significant_wave_height == pytest.approx(
        2.14, abs=0.01)
    tp = Config({'ocean.spectrum': 'pierson_moskowitz', 'ocean.peak_period': 7.0,
                 'ocean.significant_wave_height': 0.0})
    assert spectra.spectrum_from_config(tp).peak_period == pytest.approx(7.0)
    flat = Config({'ocean.spectrum': 'flat'})
    s = spectra.spectrum_from_config(flat)
    assert s.m0 == 0.0 and not np.any(s.density(np.linspace(0, 5, 11)))


def test_bad_inputs_refused():
    with pytest.raises(ParameterError, match='alpha'):
        spectra.Jonswap(alpha=-1.0)
    with pytest.raises(ParameterError, match='omega'):
        spectra.Phillips().density([1.0, math.nan])
    with pytest.raises(ParameterError, match='lambda1'):
        spectra.OchiHubble(1, 1, 1, 1, 0, 1)
    with pytest.raises(ParameterError, match='wind_speed'):
        Config({'ocean.spectrum': 'pierson_moskowitz', 'ocean.wind_speed': 0.0,
                'ocean.spreading': 'cos2s'})
    with pytest.raises(ParameterError, match="'ocean.patch_size'"):
        Config({'ocean.patch_size': 150.0})
    with pytest.raises(ParameterError, match="'ocean.grid_size'"):
        Config({'ocean.grid_size': 8})


# --- spreading ------------------------------------------------------------------------------
def _integral(function, w, resolution=None):
    f = lambda th: float(function.density(th, w, resolution))  # noqa: E731
    return integrate.quad(f, -math.pi, math.pi, points=[0.0], limit=400, epsabs=1e-12)[0]


@pytest.mark.parametrize('function', [
    spreading.Cos2s(1.0), spreading.Cos2s(10.0), spreading.Cos2s(80.0),
    spreading.Mitsuyasu(0.9, 10.0, 9.81), spreading.DonelanBanner(0.9),
    spreading.TessendorfCos2()])
def test_spreading_integrates_to_one(function):
    for w in (0.3, 0.9, 1.3, 4.0):
        assert _integral(function, w) == pytest.approx(1.0, abs=1e-8)


def test_unidirectional_integrates_to_one_and_is_narrow():
    u = spreading.Unidirectional()
    assert _integral(u, 1.0, 0.05) == pytest.approx(1.0, abs=1e-9)
    assert float(u.density(0.1, 1.0, 0.05)) == 0.0


def test_spreading_formulas():
    # cos-2s normalisation Q(s) = Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2))
    assert float(spreading.cos2s_normalisation(2.0)) == pytest.approx(
        math.gamma(3) / (2 * math.sqrt(math.pi) * math.gamma(2.5)))
    m = spreading.Mitsuyasu(0.9, 10.0, 9.81)
    sp = 11.5 * (10.0 * 0.9 / 9.81) ** -2.5
    assert float(m.exponent(0.9)) == pytest.approx(sp)
    assert float(m.exponent(0.45)) == pytest.approx(sp * 0.5 ** 5)
    assert float(m.exponent(1.8)) == pytest.approx(sp * 2.0 ** -2.5)
    db = spreading.DonelanBanner(1.0)
    assert float(db.beta(1.0)) == pytest.approx(2.28)
    assert float(db.beta(0.8)) == pytest.approx(2.61 * 0.8 ** 1.3)
    assert float(db.beta(2.0)) == pytest.approx(10 ** (-0.4 + 0.8393 * math.exp(
        -0.567 * math.log(4.0))))
    assert float(spreading.TessendorfCos2().density(2.0, 1.0)) == 0.0   # upwind removed


def test_default_spreading_is_directional_downwind():
    cfg = Config()
    s = spreading.spreading_from_config(cfg)
    assert cfg['ocean.spreading'] == 'mitsuyasu'
    wp = spectra.spectrum_from_config(cfg).peak_frequency
    assert float(s.density(0.0, wp)) > 10 * float(s.density(math.pi - 0.1, wp))
