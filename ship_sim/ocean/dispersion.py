"""Linear dispersion of surface gravity waves: ``omega^2 = g k tanh(k h)`` (thesis §2.2).

``omega`` is the angular frequency (rad/s), ``k`` the wavenumber (rad/m), ``h`` the water
depth (m; 0 means deep water, ``omega^2 = g k``) and ``g`` the gravitational acceleration.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from ship_sim.errors import ParameterError


def finite_frequencies(omega: Any) -> np.ndarray:
    """``omega`` as a float64 array, or ParameterError if any angular frequency is not finite."""
    w = np.asarray(omega, dtype=np.float64)
    if not np.all(np.isfinite(w)):
        raise ParameterError('omega expects finite angular frequencies in rad/s.')
    return w


def wavenumber(omega: Any, depth: float = 0.0, gravity: float = 9.8) -> np.ndarray:
    """Wavenumber k (rad/m) of angular frequency ``omega`` (rad/s).

    Solves ``omega^2 = g k tanh(k h)`` (linear dispersion); ``depth`` 0 means deep water,
    ``k = omega^2 / g``.  Guo (2002) explicit start, then Newton to machine precision.
    """
    w = np.abs(finite_frequencies(omega))
    k_deep = w * w / gravity
    if depth <= 0.0:
        return k_deep
    x = w * math.sqrt(depth / gravity)
    with np.errstate(divide='ignore', invalid='ignore'):
        kh = x * x * (1.0 - np.exp(-x ** 2.5)) ** -0.4   # Guo (2002), eq. 13
        kh = np.where(x > 0.0, kh, 0.0)
        for _ in range(8):
            t = np.tanh(kh)
            f = kh * t - x * x
            fp = t + kh * (1.0 - t * t)
            kh = np.where(fp > 0.0, kh - f / np.where(fp > 0.0, fp, 1.0), kh)
    return kh / depth


def angular_frequency(k: Any, depth: float = 0.0, gravity: float = 9.8) -> np.ndarray:
    """Angular frequency omega (rad/s) of wavenumber ``k`` (rad/m): ``omega^2 = g k tanh(k h)``."""
    k = np.abs(np.asarray(k, dtype=np.float64))
    if depth <= 0.0:
        return np.sqrt(gravity * k)
    return np.sqrt(gravity * k * np.tanh(k * depth))


def group_velocity(k: Any, depth: float = 0.0, gravity: float = 9.8) -> np.ndarray:
    """d omega / d k (m/s): ``(omega / 2k) (1 + 2kh / sinh 2kh)``; deep water ``g / (2 omega)``."""
    k = np.abs(np.asarray(k, dtype=np.float64))
    w = angular_frequency(k, depth, gravity)
    with np.errstate(divide='ignore', invalid='ignore'):
        if depth <= 0.0:
            cg = 0.5 * w / k
        else:
            x = np.minimum(2.0 * k * depth, 700.0)
            ratio = np.where(x > 0.0, x / np.sinh(np.where(x > 0.0, x, 1.0)), 1.0)
            cg = 0.5 * w / k * (1.0 + ratio)
    return np.where(k > 0.0, cg, 0.0)
