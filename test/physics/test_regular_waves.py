"""Regular waves on the FFT ocean: eta = a cos(k.x - omega t + phase), finite depth honoured.

Truth: the closed-form Airy wave with its wavenumber from the finite-depth dispersion relation
omega^2 = g k tanh(k h), solved here by scipy's brentq (not ship_sim's dispersion module).
"""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ship_sim.config import Config
from ship_sim.ocean.surface import OceanSurface

G = 9.8


def airy_wavenumber(period, depth):
    omega = 2.0 * math.pi / period
    if depth <= 0.0:
        return omega ** 2 / G
    return brentq(lambda k: G * k * math.tanh(k * depth) - omega ** 2, 1e-9, 100.0,
                  xtol=1e-15, rtol=1e-15)


def regular_config(period, depth, patch, grid=64, **extra):
    items = ['ocean.spectrum=regular', f'ocean.wave_period={period!r}',
             f'ocean.depth={depth!r}', f'ocean.patch_size={patch!r}',
             f'ocean.grid_size={grid}', 'gravity=9.8']
    items += [f'ocean.{key}={value!r}' for key, value in extra.items()]
    return Config.load([], items)


def grid_points(surface):
    n = surface.grid_size
    j, i = np.meshgrid(np.arange(n), np.arange(n))
    return j * surface.cell_size, i * surface.cell_size   # x along columns, y along rows


@pytest.mark.parametrize('period, depth', [(6.0, 0.0), (6.0, 12.0), (9.0, 5.0)])
def test_height_is_the_airy_wave_with_finite_depth_dispersion(period, depth):
    k = airy_wavenumber(period, depth)
    patch = 6 * 2.0 * math.pi / k
    amplitude, phase = 0.4, 0.7
    surface = OceanSurface(regular_config(period, depth, patch, wave_amplitude=amplitude,
                                          wave_phase=phase))
    x, y = grid_points(surface)
    omega = 2.0 * math.pi / period
    for t in (0.0, 1.7, 23.45):
        eta, rate = surface.height_and_rate(t)
        expected = amplitude * np.cos(k * x - omega * t + phase)
        np.testing.assert_allclose(eta, expected, atol=1e-12)
        np.testing.assert_allclose(rate, amplitude * omega * np.sin(k * x - omega * t + phase),
                                   atol=1e-12)
        np.testing.assert_allclose(surface.height_grid(t), expected, atol=1e-12)


def test_oblique_wave_and_a_sum_of_components():
    period = 5.0
    k = airy_wavenumber(period, 0.0)
    lam = 2.0 * math.pi / k
    direction = math.atan2(1.0, 2.0)   # 4 wavelengths across the patch along x, 2 along y
    patch = 4.0 * lam / math.cos(direction)
    surface = OceanSurface(regular_config(period, 0.0, patch, grid=128, wave_amplitude=0.3,
                                          wave_direction=direction))
    x, y = grid_points(surface)
    omega = 2.0 * math.pi / period
    expected = 0.3 * np.cos(k * (x * math.cos(direction) + y * math.sin(direction))
                            - omega * 4.2)
    np.testing.assert_allclose(surface.height_grid(4.2), expected, atol=1e-12)
    # a sum: the first wave along x, a second one (period chosen to fit the patch) travelling
    # to -x; heights add
    patch = 10 * lam
    k2 = 14 * 2.0 * math.pi / patch
    period2 = 2.0 * math.pi / math.sqrt(G * k2)
    second = [0.1, period2, math.pi, 0.25]
    surface = OceanSurface(regular_config(period, 0.0, patch, grid=128, wave_amplitude=0.3,
                                          wave_components=second))
    x, _ = grid_points(surface)
    t = 2.9
    expected = (0.3 * np.cos(k * x - omega * t)
                + 0.1 * np.cos(-k2 * x - 2.0 * math.pi / period2 * t + 0.25))
    np.testing.assert_allclose(surface.height_grid(t), expected, atol=1e-12)


def test_ramp_in_scales_the_wave_and_its_rate():
    period, ramp = 6.0, 10.0
    k = airy_wavenumber(period, 0.0)
    surface = OceanSurface(regular_config(period, 0.0, 4 * 2.0 * math.pi / k,
                                          wave_amplitude=0.5, wave_ramp_time=ramp))
    x, _ = grid_points(surface)
    omega = 2.0 * math.pi / period
    for t in (0.0, 2.5, 5.0, 9.0, 10.0, 30.0):
        r = 0.5 * (1.0 - math.cos(math.pi * min(t / ramp, 1.0)))
        eta, rate = surface.height_and_rate(t)
        np.testing.assert_allclose(eta, r * 0.5 * np.cos(k * x - omega * t), atol=1e-12)
        h = 1e-5   # the rate is the time derivative of the ramped height
        numeric = (surface.height_grid(t + h) - surface.height_grid(t - h)) / (2 * h)
        if 0.0 < t < ramp or t > ramp:
            np.testing.assert_allclose(rate, numeric, atol=1e-6)
