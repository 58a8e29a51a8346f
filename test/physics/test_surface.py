"""OceanSurface: statistics, reproducibility, dispersion, drift direction and sampling."""
import hashlib
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from scipy import optimize

from ship_sim.config import Config
from ship_sim.ocean.surface import (bilinear, interpolated_height, interpolated_heights,
                                    OceanSurface)

ROOT = pathlib.Path(__file__).resolve().parents[2]
SMALL = {'ocean.grid_size': 64, 'ocean.patch_size': 400.0}


def make(**changes):
    values = dict(SMALL)
    values.update({f'ocean.{k}' if k != 'gravity' else k: v for k, v in changes.items()})
    return OceanSurface(Config(values))


def direct_sum(ocean, x, y, t):
    """Tessendorf's sum (thesis 2.18) evaluated mode by mode, waves travelling along +k."""
    n = ocean.grid_size
    h0 = ocean.h0
    h0_minus = h0[(-np.arange(n)) % n][:, (-np.arange(n)) % n]
    ht = h0 * np.exp(-1j * ocean.omega * t) + np.conj(h0_minus) * np.exp(1j * ocean.omega * t)
    phase = np.exp(1j * (ocean.kx[None] * np.asarray(x)[:, None, None]
                         + ocean.ky[None] * np.asarray(y)[:, None, None]))
    return np.sum(ht[None] * phase, axis=(1, 2))


def test_grid_is_tessendorfs_sum_real_and_periodic():
    ocean = make()
    t = 7.3
    grid = ocean.height_grid(t)
    assert grid.shape == (64, 64) and grid.dtype == np.float64
    rng = np.random.default_rng(3)
    i, j = rng.integers(0, 64, 6), rng.integers(0, 64, 6)
    exact = direct_sum(ocean, j * ocean.cell_size, i * ocean.cell_size, t)
    assert np.max(np.abs(exact.imag)) < 1e-12                       # real by construction
    np.testing.assert_allclose(grid[i, j], exact.real, atol=1e-12)  # row = y, column = x
    # periodic: the sum repeats with period L in x and y
    again = direct_sum(ocean, j * ocean.cell_size + 400.0, i * ocean.cell_size - 800.0, t)
    np.testing.assert_allclose(again.real, exact.real, atol=1e-11)
    x, y = rng.uniform(0, 400, 20), rng.uniform(0, 400, 20)
    np.testing.assert_allclose(ocean.sample(x + 400.0, y - 1200.0, t), ocean.sample(x, y, t),
                               atol=1e-12)


def test_rate_is_time_derivative():
    ocean = make()
    eta, rate = ocean.height_and_rate(4.0)
    np.testing.assert_allclose(eta, ocean.height_grid(4.0), atol=1e-14)
    dt = 1e-4
    fd = (ocean.height_grid(4.0 + dt) - ocean.height_grid(4.0 - dt)) / (2 * dt)
    np.testing.assert_allclose(rate, fd, atol=1e-7)


def test_variance_matches_discrete_spectrum_over_seeds():
    # Each |h(k)|^2 is exponential with mean mu_k = P(k) + P(-k), so the realised
    # variance V = sum_k |h(k)|^2 has mean sum mu_k and variance 2 sum_k mu_k^2 (h(-k) =
    # conj h(k)).  The mean over seeds must agree within 4 standard errors.
    cfg = Config(dict(SMALL, **{'ocean.spreading': 'cos2s', 'ocean.spreading_exponent': 4.0}))
    base = OceanSurface(cfg)
    p = base.mode_variance
    n = base.grid_size
    mu = p + p[(-np.arange(n)) % n][:, (-np.arange(n)) % n]
    expected, std = mu.sum(), math.sqrt(2.0 * np.sum(mu ** 2))
    seeds = range(1, 41)
    v = [np.mean(OceanSurface(cfg.replace({'ocean.seed': s})).height_grid(2.5) ** 2)
         for s in seeds]
    assert abs(np.mean(v) - expected) < 4 * std / math.sqrt(len(v))
    assert 4 * math.sqrt(expected) == pytest.approx(base.hs_grid, rel=1e-12)
    # the grid holds almost all of the continuous spectrum at these settings
    assert base.hs_grid == pytest.approx(base.hs_spectral, rel=0.02)


def test_default_grid_resolves_spectrum():
    ocean = OceanSurface(Config())
    assert ocean.hs_spectral == pytest.approx(0.54, rel=1e-12)
    assert ocean.hs_grid == pytest.approx(0.54, rel=0.01)


def test_same_seed_bit_identical_across_processes():
    code = ('import hashlib, sys\n'
            'from ship_sim.config import Config\n'
            'from ship_sim.ocean.surface import OceanSurface\n'
            'o = OceanSurface(Config({"ocean.grid_size": 64, "ocean.seed": 7}))\n'
            'sys.stdout.write(hashlib.sha256(o.height_grid(12.25).tobytes()).hexdigest())\n')
    out = [subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                          text=True, check=True).stdout for _ in range(2)]
    here = hashlib.sha256(make(seed=7).height_grid(12.25).tobytes()).hexdigest()
    assert out[0] == out[1] == here
    other = make(seed=8).height_grid(12.25)
    assert not np.array_equal(other, make(seed=7).height_grid(12.25))


def _mode_frequencies(ocean, t0, dt):
    """omega of each energetic mode from the phase advance of the grid's own FFT."""
    f0 = np.fft.fft2(ocean.height_grid(t0))
    f1 = np.fft.fft2(ocean.height_grid(t0 + dt))
    strong = np.abs(f0) > 1e-3 * np.abs(f0).max()
    # with the downwind-only 'cos2' spreading each mode is a single travelling wave:
    # eta_hat(k, t) = h0 e^{-i w t} for downwind k (and the conjugate for upwind k)
    # (modes within 60 degrees of the wind: the cell next to the cross-wind line also holds
    # a little upwind energy from its cell average)
    with np.errstate(invalid='ignore', divide='ignore'):
        along = (ocean.kx * math.cos(ocean.wind_direction)
                 + ocean.ky * math.sin(ocean.wind_direction)) / ocean.k
    down = strong & (along > 0.5)
    phase = -np.angle(f1[down] / f0[down])
    return ocean.k[down], phase / dt


@pytest.mark.parametrize('depth', [0.0, 15.0])
def test_modes_follow_dispersion_relation(depth):
    g = 9.8
    ocean = make(spectrum='jonswap', spreading='cos2', depth=depth, wind_direction=0.4,
                 patch_size=400.0, grid_size=64)
    k, omega = _mode_frequencies(ocean, 3.0, 0.2)
    assert k.size > 20
    expected = np.sqrt(g * k) if depth == 0 else np.sqrt(g * k * np.tanh(k * depth))
    np.testing.assert_allclose(omega, expected, rtol=1e-9)
    if depth > 0:   # really finite depth: the deep-water law would be off
        assert np.max(np.abs(omega / np.sqrt(g * k) - 1)) > 0.01


def _crest(row, cell, near):
    """Crest position (m) closest to ``near``: the node maximum refined by a parabola."""
    n = row.size
    centre = int(round(near / cell)) % n
    window = [(centre + d) % n for d in range(-6, 7)]
    j = window[int(np.argmax(row[window]))]
    left, mid, right = row[(j - 1) % n], row[j], row[(j + 1) % n]
    offset = 0.5 * (left - right) / (left - 2 * mid + right)
    x = (j + offset) * cell
    return x + n * cell * round((near - x) / (n * cell))


@pytest.mark.parametrize('depth', [0.0, 10.0])
def test_single_crest_moves_at_phase_speed(depth):
    # one mode (wavelength L/4 = 100 m along +x): track its crest in the grids at two times
    ocean = make(spectrum='jonswap', spreading='cos2', depth=depth, grid_size=128)
    n = ocean.grid_size
    h0 = np.zeros((n, n), complex)
    h0[0, 4] = 0.5
    single = ocean.with_amplitudes(h0)
    k = 2 * math.pi / 100.0
    dt = 2.0
    x0 = _crest(single.height_grid(0.0)[0], single.cell_size, 0.0)
    x1 = _crest(single.height_grid(dt)[0], single.cell_size, x0 + 10.0)
    speed = (x1 - x0) / dt
    expected = math.sqrt(9.8 / k * (math.tanh(k * depth) if depth else 1.0))
    assert speed == pytest.approx(expected, rel=0.005)
    if depth:
        assert abs(speed - math.sqrt(9.8 / k)) > 0.2 * expected


@pytest.mark.parametrize('direction', [0.0, 1.0, -2.5])
def test_sea_drifts_downwind(direction):
    ocean = make(spectrum='jonswap', spreading='cos2s', spreading_exponent=20.0,
                 wind_direction=direction, grid_size=128)
    dt = 1.0
    a, b = ocean.height_grid(10.0), ocean.height_grid(10.0 + dt)
    corr = np.real(np.fft.ifft2(np.fft.fft2(b) * np.conj(np.fft.fft2(a))))
    i, j = np.unravel_index(np.argmax(corr), corr.shape)
    n = ocean.grid_size
    dy = ((i + n // 2) % n - n // 2) * ocean.cell_size
    dx = ((j + n // 2) % n - n // 2) * ocean.cell_size
    wind = np.array([math.cos(direction), math.sin(direction)])
    shift = np.array([dx, dy])
    assert shift @ wind > 0.5 * np.linalg.norm(shift) > 0    # within 60 degrees of the wind
    c_peak = 9.8 / ocean.spectrum.peak_frequency              # deep-water phase speed, m/s
    assert 0.3 * c_peak * dt < shift @ wind < 1.5 * c_peak * dt


def test_sampling_exact_at_nodes_and_continuous():
    ocean = make(sea_level=2.5, patch_size=333.0)
    t = 1.5
    grid = ocean.height_grid(t)
    i, j = np.meshgrid(np.arange(64), np.arange(64), indexing='ij')
    nodes = ocean.sample(j * ocean.cell_size, i * ocean.cell_size, t)
    np.testing.assert_allclose(nodes, grid + 2.5, atol=1e-12, rtol=0)
    # continuous across cell edges (x and y), linear along a cell edge
    eps = 1e-9
    edge = 5 * ocean.cell_size
    for dx, dy in ((1, 0), (0, 1)):
        left = ocean.sample(edge - eps * dx + 0.3 * dy, 0.3 * dx + edge - eps * dy, t)
        right = ocean.sample(edge + eps * dx + 0.3 * dy, 0.3 * dx + edge + eps * dy, t)
        assert abs(left - right) < 1e-7
    xs = 2 * ocean.cell_size + np.linspace(0.1, 0.9, 5) * ocean.cell_size
    line = ocean.sample(xs, np.full(5, 3 * ocean.cell_size), t)
    np.testing.assert_allclose(np.diff(line, 2), 0.0, atol=1e-12)


def test_flat_sea_exactly_zero():
    for values in ({'ocean.spectrum': 'flat'},
                   {'ocean.spectrum': 'phillips', 'ocean.wind_speed': 0.0,
                    'ocean.significant_wave_height': 0.0, 'ocean.spreading': 'cos2'}):
        ocean = OceanSurface(Config(dict(SMALL, **values, **{'ocean.sea_level': -1.25})))
        assert ocean.is_flat
        assert not np.any(ocean.height_grid(3.0))
        eta, rate = ocean.height_and_rate(3.0)
        assert not np.any(eta) and not np.any(rate)
        assert np.all(ocean.sample([0.0, 17.3], [5.0, -2.0], 3.0) == -1.25)
        assert ocean.hs_grid == 0.0


def test_numba_sampler_matches_numpy_and_time_interpolation():
    ocean = make(grid_size=128)
    t0, t1 = 2.0, 2.05                 # one frame at 20 fps
    e0, r0 = ocean.height_and_rate(t0)
    e1, r1 = ocean.height_and_rate(t1)
    rng = np.random.default_rng(5)
    x, y = rng.uniform(-900, 900, 500), rng.uniform(-900, 900, 500)
    out = np.empty(500)
    # one sampler (ship_sim.ocean.sampler): at the grid times the Hermite weights are 1 and 0
    at0 = interpolated_heights(e0, r0, e1, r1, t0, t1, ocean.cell_size, x, y, t0, out).copy()
    assert np.array_equal(at0, bilinear(e0, ocean.cell_size, x, y))
    at1 = interpolated_heights(e0, r0, e1, r1, t0, t1, ocean.cell_size, x, y, t1, out).copy()
    np.testing.assert_allclose(at1, ocean.sample(x, y, t1) - ocean.sea_level, atol=1e-13)
    assert np.array_equal(at1, bilinear(e1, ocean.cell_size, x, y))
    assert all(interpolated_height(e0, r0, e1, r1, t0, t1, ocean.cell_size, xi, yi, 2.013)
               == value for xi, yi, value in zip(x[:20], y[:20], interpolated_heights(
                   e0, r0, e1, r1, t0, t1, ocean.cell_size, x, y, 2.013, out)[:20]))
    worst = 0.0
    for t in np.linspace(t0, t1, 6)[1:-1]:
        mid = interpolated_heights(e0, r0, e1, r1, t0, t1, ocean.cell_size, x, y, t, out)
        exact = bilinear(ocean.height_grid(t), ocean.cell_size, x, y)
        worst = max(worst, np.max(np.abs(mid - exact)))
    assert worst < 1e-5                 # cubic Hermite in time: O(dt^4 omega^4 a)
    # linear interpolation in time would be far worse (control: the test can fail)
    lin = 0.5 * (bilinear(e0, ocean.cell_size, x, y) + bilinear(e1, ocean.cell_size, x, y))
    exact = bilinear(ocean.height_grid(0.5 * (t0 + t1)), ocean.cell_size, x, y)
    assert np.max(np.abs(lin - exact)) > 10 * worst
    one = interpolated_height(e0, r0, e1, r1, t0, t1, ocean.cell_size, x[0], y[0], 2.02)
    assert one == pytest.approx(float(bilinear(ocean.height_grid(2.02), ocean.cell_size,
                                               x[0], y[0])), abs=1e-5)


def test_bilinear_broadcasts_and_refuses_a_grid_it_cannot_wrap():
    grid = np.arange(16.0).reshape(4, 4)      # node (i, j) = 4 i + j: inside, 4 v + u exactly
    assert bilinear(grid, 2.0, 1.0, 3.0) == 4.0 * 1.5 + 0.5
    assert isinstance(bilinear(grid, 2.0, 1.0, 3.0), float)
    assert bilinear(grid, 2.0, np.zeros((2, 3)), [0.0, 2.0, 4.0]).shape == (2, 3)
    np.testing.assert_array_equal(bilinear(grid, 2.0, [8.0, -8.0], [0.0, 16.0]), [0.0, 0.0])
    with pytest.raises(ValueError, match='power of two'):
        bilinear(np.zeros((6, 6)), 1.0, 0.0, 0.0)


def _trochoid(a, k, w, lam, big_x, t):
    """Gerstner/trochoid wave: x - lam a sin(kx - wt) = X, eta = a cos(kx - wt); and its rate."""
    heights, rates = [], []
    for xe in big_x:
        x = optimize.brentq(lambda x: x - lam * a * math.sin(k * x - w * t) - xe,
                            xe - lam * a - 1.0, xe + lam * a + 1.0, xtol=1e-14)
        phase = k * x - w * t
        xdot = -lam * a * w * math.cos(phase) / (1.0 - lam * a * k * math.cos(phase))
        heights.append(a * math.cos(phase))
        rates.append(-a * math.sin(phase) * (k * xdot - w))
    return np.array(heights), np.array(rates)


def test_choppy_single_mode_is_a_trochoid():
    ocean = make(choppiness=1.0)
    n = ocean.grid_size
    h0 = np.zeros((n, n), complex)
    a = 1.0
    h0[0, 4] = a / 2                        # eta = a cos(k x - w t), k along +x
    single = ocean.with_amplitudes(h0)
    k, w = single.k[0, 4], single.omega[0, 4]
    single.choppiness = 0.6 / (a * k)       # steepness lambda a k = 0.6
    t = 1.3
    eta, rate = single.height_and_rate(t)
    x_nodes = np.arange(n) * single.cell_size
    exact, exact_rate = _trochoid(a, k, w, single.choppiness, x_nodes, t)
    np.testing.assert_allclose(eta[0], exact, atol=0.03 * a)     # bilinear, 16 cells/wave
    np.testing.assert_allclose(eta[17], eta[0], atol=1e-12)       # long-crested along y
    assert np.max(np.abs(a * np.cos(k * x_nodes - w * t) - exact)) > 0.4 * a   # really choppy
    np.testing.assert_allclose(rate[0], exact_rate, atol=0.05 * a * w)
    # Eulerian statistics of a trochoid of steepness c = lambda a k (weight 1 - c cos phi):
    # mean level -c a / 2, and sharp crests / flat troughs give a positive centred third
    # moment a^3 (3c/8 - c^3/4)
    c = 0.6
    assert np.mean(eta[0]) == pytest.approx(-c * a / 2, abs=0.01 * a)
    centred = np.mean((eta[0] - np.mean(eta[0])) ** 3)
    assert centred == pytest.approx(a ** 3 * (3 * c / 8 - c ** 3 / 4), abs=0.02 * a ** 3)


def test_choppy_sea_rate_and_zero_choppiness():
    plain = make()
    np.testing.assert_array_equal(plain.height_grid(2.0), make(choppiness=0.0).height_grid(2.0))
    choppy = make(choppiness=1.0)
    eta, rate = choppy.height_and_rate(2.0)
    assert np.max(np.abs(eta - plain.height_grid(2.0))) > 0.01
    dt = 1e-4
    fd = (choppy.height_grid(2.0 + dt) - choppy.height_grid(2.0 - dt)) / (2 * dt)
    assert np.sqrt(np.mean((fd - rate) ** 2)) < 0.03 * np.sqrt(np.mean(rate ** 2))


class _CountingFFT:
    """scipy.fft, counting every transform called through it (the real one does the work)."""

    def __init__(self, real):
        self.real, self.calls = real, []

    def __getattr__(self, name):
        func = getattr(self.real, name)

        def counted(*args, **kwargs):
            self.calls.append(name)
            return func(*args, **kwargs)
        return counted


@pytest.mark.parametrize('choppiness', [0.0, 1.0])
def test_one_inverse_fft_per_evaluation_time(monkeypatch, choppiness):
    import ship_sim.ocean.surface as surface_module
    ocean = make(choppiness=choppiness)
    spy = _CountingFFT(surface_module.fft)
    monkeypatch.setattr(surface_module, 'fft', spy)
    for t in (0.0, 1.7, 3.05):
        before = len(spy.calls)
        ocean.height_grid(t)
        ocean.height_and_rate(t + 0.5)
        assert len(spy.calls) - before == 2
    assert all(name.startswith('irfft') or name.startswith('ifft') for name in spy.calls)
