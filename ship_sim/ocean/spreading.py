"""Directional spreading of the FFT ocean's waves (thesis §2.2, the direction factor of 2.15).

A spreading function ``D(theta, omega)`` (1/rad) integrates to 1 over ``theta`` in
[-pi, pi), ``theta`` measured from the direction the wind blows *to*; with the
omnidirectional spectrum ``S(omega)`` of :mod:`ship_sim.ocean.spectra` it gives the
directional spectrum ``S(omega) D(theta, omega)``.  :func:`spreading_from_config` builds the
one the parameter table asks for (``ocean.spreading`` and its companions).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Mapping, Optional

import numpy as np
from scipy import special

from ship_sim.errors import ParameterError
from ship_sim.ocean.spectra import positive_parameter, Spectrum, spectrum_from_config


def _wrap(theta: Any) -> np.ndarray:
    """Angle wrapped to [-pi, pi)."""
    t = np.asarray(theta, dtype=np.float64)
    return (t + math.pi) % (2.0 * math.pi) - math.pi


class Spreading:
    """Directional spreading D(theta, omega) in 1/rad, theta relative to the wind direction.

    ``resolution`` is the angular width (rad) a grid mode stands for; only the
    unidirectional spreading (a delta) uses it.
    """

    name = 'spreading'

    def density(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        raise NotImplementedError

    def __call__(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        return self.density(theta, omega, resolution)


def cos2s_normalisation(s: Any) -> np.ndarray:
    """Q(s) = Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2)) making ``Q |cos(theta/2)|^2s`` unit."""
    s = np.asarray(s, dtype=np.float64)
    return np.exp(special.gammaln(s + 1.0) - special.gammaln(s + 0.5)) / (2.0 * math.sqrt(math.pi))


def _cos2s(theta: np.ndarray, s: Any) -> np.ndarray:
    c = np.abs(np.cos(0.5 * _wrap(theta)))
    with np.errstate(divide='ignore'):
        return cos2s_normalisation(s) * np.exp(2.0 * s * np.log(c))


@dataclass(frozen=True, eq=False)
class Unidirectional(Spreading):
    """No spreading (long-crested sea): a delta at theta = 0.

    On a grid the delta becomes a hat ``max(0, 1 - |theta|/r) / r`` of half-width r =
    ``resolution`` (the angle between neighbouring modes): it integrates to 1, and its
    samples at any spacing r sum to exactly 1/r (a partition of unity), so a row of modes
    along the wind gets the whole energy wherever it falls.
    """

    name = 'none'

    def density(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        if resolution is None:
            raise ParameterError("ocean.spreading 'none' needs the grid's angular resolution.")
        theta = _wrap(theta) + 0.0 * np.asarray(omega, dtype=np.float64)
        res = np.asarray(resolution, dtype=np.float64)
        safe = np.where(res > 0.0, res, 1.0)
        return np.where(res > 0.0, np.maximum(0.0, 1.0 - np.abs(theta) / safe) / safe, 0.0)


@dataclass(frozen=True, eq=False)
class Cos2s(Spreading):
    """cos-2s spreading (Longuet-Higgins et al. 1963): ``Q(s) |cos(theta/2)|^(2s)``."""

    s: float = 10.0
    name = 'cos2s'

    def __post_init__(self) -> None:
        positive_parameter('ocean.spreading_exponent', self.s, allow_zero=True)

    def density(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        theta = np.asarray(theta, dtype=np.float64) + 0.0 * np.asarray(omega, dtype=np.float64)
        return _cos2s(theta, self.s)


@dataclass(frozen=True, eq=False)
class Mitsuyasu(Spreading):
    """Mitsuyasu et al. (1975) cos-2s spreading with frequency-dependent s.

    ``s = s_p (omega/omega_p)^5`` for omega <= omega_p, ``s_p (omega/omega_p)^-2.5`` above,
    ``s_p = 11.5 (U_10 omega_p / g)^-2.5``.
    """

    omega_p: float = 1.0
    wind_speed: float = 10.0
    gravity: float = 9.8
    name = 'mitsuyasu'

    def __post_init__(self) -> None:
        positive_parameter('spreading peak frequency', self.omega_p)
        positive_parameter('ocean.wind_speed', self.wind_speed)
        positive_parameter('gravity', self.gravity)

    @property
    def s_peak(self) -> float:
        return 11.5 * (self.wind_speed * self.omega_p / self.gravity) ** -2.5

    def exponent(self, omega: Any) -> np.ndarray:
        """s(omega) (dimensionless)."""
        r = np.abs(np.asarray(omega, dtype=np.float64)) / self.omega_p
        with np.errstate(divide='ignore'):
            return self.s_peak * np.where(r <= 1.0, r ** 5, r ** -2.5)

    def density(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        return _cos2s(np.asarray(theta, dtype=np.float64), self.exponent(omega))


@dataclass(frozen=True, eq=False)
class DonelanBanner(Spreading):
    """Donelan, Hamilton & Hui (1985) sech^2 spreading with Banner's (1990) high-frequency beta.

    ``D = beta sech^2(beta theta) / (2 tanh(beta pi))`` with ``beta = 2.61 r^1.3``
    (r = omega/omega_p < 0.95; r < 0.56 uses r = 0.56), ``2.28 r^-0.65`` (0.95 <= r < 1.6),
    ``10^(-0.4 + 0.8393 exp(-0.567 ln r^2))`` (r >= 1.6).  The tanh factor makes the
    integral over [-pi, pi) exactly 1 (the published form integrates to tanh(beta pi)).
    """

    omega_p: float = 1.0
    name = 'donelan_banner'

    def __post_init__(self) -> None:
        positive_parameter('spreading peak frequency', self.omega_p)

    def beta(self, omega: Any) -> np.ndarray:
        r = np.abs(np.asarray(omega, dtype=np.float64)) / self.omega_p
        low = 2.61 * np.maximum(r, 0.56) ** 1.3
        with np.errstate(divide='ignore'):
            mid = 2.28 * r ** -0.65
            high = 10.0 ** (-0.4 + 0.8393 * np.exp(-0.567 * np.log(np.maximum(r, 1.6) ** 2)))
        return np.where(r < 0.95, low, np.where(r < 1.6, mid, high))

    def density(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        b = self.beta(omega)
        theta = _wrap(theta)
        return b / (2.0 * np.tanh(b * math.pi) * np.cosh(b * theta) ** 2)


@dataclass(frozen=True, eq=False)
class TessendorfCos2(Spreading):
    """Tessendorf's ``|k^ . w^|^2`` factor of thesis (2.15), downwind half, normalised.

    ``D = (2/pi) cos^2 theta`` for ``|theta| < pi/2``, else 0.  Tessendorf's own factor also
    keeps the upwind half (integral pi, a standing sea); he suggests removing it, as here.
    """

    name = 'cos2'

    def density(self, theta: Any, omega: Any, resolution: Any = None) -> np.ndarray:
        theta = _wrap(theta) + 0.0 * np.asarray(omega, dtype=np.float64)
        return np.where(np.abs(theta) < 0.5 * math.pi, 2.0 / math.pi * np.cos(theta) ** 2, 0.0)


def spreading_from_config(values: Mapping[str, Any],
                          spectrum: Optional[Spectrum] = None) -> Spreading:
    """The spreading function the parameters ask for (``spectrum`` gives the peak)."""
    name = values['ocean.spreading']
    if name == 'none':
        return Unidirectional()
    if name == 'cos2s':
        return Cos2s(values['ocean.spreading_exponent'])
    if name == 'cos2':
        return TessendorfCos2()
    spectrum = spectrum if spectrum is not None else spectrum_from_config(values)
    wp = spectrum.peak_frequency
    if not math.isfinite(wp):
        wp = 1.0   # flat sea: any peak will do, nothing is spread
    if name == 'mitsuyasu':
        u = values['ocean.wind_speed']
        if u <= 0.0:
            raise ParameterError("ocean.spreading 'mitsuyasu' needs ocean.wind_speed > 0 "
                                 "(or choose 'cos2s').")
        return Mitsuyasu(wp, u, values['gravity'])
    if name == 'donelan_banner':
        return DonelanBanner(wp)
    raise ParameterError(f'ocean.spreading expects one of none, cos2s, mitsuyasu, '
                         f'donelan_banner, cos2, got {name!r}.')
