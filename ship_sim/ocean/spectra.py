"""Omnidirectional wave spectra for the FFT ocean (thesis §2.2, eq. 2.15).

Conventions: ``S(omega)`` is the one-sided omnidirectional variance density in m^2 s/rad at
the angular frequency ``omega`` (rad/s), ``m0 = integral S d omega`` is the variance of the
surface elevation and ``Hs = 4 sqrt(m0)``; ``S(f) = 2 pi S(omega)`` in m^2/Hz.  A
directional spreading ``D(theta, omega)`` (1/rad, :mod:`ship_sim.ocean.spreading`)
integrates to 1 over ``theta`` in [-pi, pi), ``theta`` measured from the direction the wind
blows *to*.  With ``omega(k)`` from :mod:`ship_sim.ocean.dispersion`, the 2-D wavenumber
spectrum the height field needs is ``Psi(k) = S(omega) D(theta) (d omega/dk) / k`` (m^4; its
integral over the wavenumber plane is m0).

Each spectrum class validates its parameters on construction and holds one formula;
:func:`spectrum_from_config` builds the one the parameter table asks for (``gravity``,
``ocean.*``).
"""
from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from typing import Any, Mapping, Optional

import numpy as np
from scipy import integrate, optimize, special

from ship_sim.errors import ParameterError
from ship_sim.ocean.dispersion import finite_frequencies, wavenumber

#: Pierson-Moskowitz / Phillips constant alpha (Phillips 1958).
PHILLIPS_ALPHA = 8.1e-3
#: Pierson-Moskowitz beta (Pierson & Moskowitz 1964).
PM_BETA = 0.74
#: U_19.5 / U_10 for a neutral logarithmic wind profile (Stewart, Introduction to Physical
#: Oceanography, §16.3: U_19.5 ~ 1.026 U_10).
U195_PER_U10 = 1.026


def positive_parameter(name: str, value: float, allow_zero: bool = False) -> float:
    """``value`` as a float if finite and > 0 (>= 0 with ``allow_zero``), else ParameterError."""
    value = float(value)
    if not math.isfinite(value) or value < 0.0 or (value == 0.0 and not allow_zero):
        bound = '>= 0' if allow_zero else '> 0'
        raise ParameterError(f'{name} expects a finite value {bound}, got {value:g}.')
    return value


def kitaigorodskii_factor(omega: Any, depth: float, gravity: float = 9.8) -> np.ndarray:
    """Exact Kitaigorodskii depth factor of the TMA spectrum (Bouws et al. 1985).

    ``Phi(omega, h) = tanh^2(k h) / (1 + 2 k h / sinh(2 k h))`` with ``k`` from the
    finite-depth dispersion relation; 1 in deep water (``depth`` 0).
    """
    w = finite_frequencies(omega)
    if depth <= 0.0:
        return np.ones_like(w)
    kh = wavenumber(w, depth, gravity) * depth
    x = np.minimum(2.0 * kh, 700.0)
    with np.errstate(divide='ignore', invalid='ignore'):
        ratio = np.where(x > 0.0, x / np.sinh(np.where(x > 0.0, x, 1.0)), 1.0)
    return np.tanh(kh) ** 2 / (1.0 + ratio)


# --- spectra ------------------------------------------------------------------------------------
class Spectrum:
    """One-sided omnidirectional wave spectrum S(omega) in m^2 s/rad."""

    name = 'spectrum'

    def _density(self, w: np.ndarray) -> np.ndarray:   # w > 0 only
        raise NotImplementedError

    def density(self, omega: Any) -> np.ndarray:
        """S(omega) in m^2 s/rad at angular frequencies ``omega`` (rad/s); 0 for omega <= 0."""
        w = finite_frequencies(omega)
        out = np.zeros(w.shape)
        pos = w > 0.0
        if np.any(pos):
            with np.errstate(over='ignore', under='ignore', divide='ignore'):
                out[pos] = self._density(w[pos])
        return out

    def __call__(self, omega: Any) -> np.ndarray:
        return self.density(omega)

    @functools.cached_property
    def peak_frequency(self) -> float:
        """Angular frequency of the maximum of S (rad/s); NaN for a flat sea."""
        w = np.geomspace(1e-3, 1e2, 4001)
        s = self.density(w)
        i = int(np.argmax(s))
        if s[i] <= 0.0:
            return math.nan
        lo, hi = w[max(i - 1, 0)], w[min(i + 1, w.size - 1)]
        res = optimize.minimize_scalar(lambda x: -float(self.density(x)), bounds=(lo, hi),
                                       method='bounded', options={'xatol': 1e-10})
        return float(res.x)

    @property
    def peak_period(self) -> float:
        """2 pi / peak_frequency (s); NaN for a flat sea."""
        return 2.0 * math.pi / self.peak_frequency

    def moment(self, n: int = 0) -> float:
        """Spectral moment m_n = integral omega^n S(omega) d omega.

        Simpson's rule in ln(omega) on 2^15 + 1 points from omega_p/50 to 200 omega_p
        (relative error below 1e-9 for the spectra here; the tail beyond is < 1e-9 of m0).
        """
        wp = self.peak_frequency
        if not math.isfinite(wp):
            return 0.0
        u = np.linspace(math.log(wp / 50.0), math.log(200.0 * wp), 2 ** 15 + 1)
        w = np.exp(u)
        return float(integrate.simpson(w ** (n + 1) * self.density(w), x=u))

    @functools.cached_property
    def m0(self) -> float:
        """Zeroth moment (variance of the surface elevation), m^2."""
        return self.moment(0)

    @property
    def significant_wave_height(self) -> float:
        """H_s = 4 sqrt(m0) in m."""
        return 4.0 * math.sqrt(max(self.m0, 0.0))

    def rescaled(self, hs: float) -> 'Spectrum':
        """This spectrum times a constant so that 4 sqrt(m0) equals ``hs`` (m) exactly."""
        hs = positive_parameter('ocean.significant_wave_height', hs, allow_zero=True)
        if not math.isfinite(self.peak_frequency):
            if hs == 0.0:
                return self
            raise ParameterError(
                f'the {self.name} spectrum has no energy to rescale to Hs = {hs:g} m '
                '(check ocean.wind_speed and ocean.peak_period).')
        return ScaledSpectrum(self, hs)


@dataclass(frozen=True, eq=False)
class ScaledSpectrum(Spectrum):
    """``base(omega)`` times the constant making 4 sqrt(m0) equal ``hs`` (m)."""

    base: Spectrum
    hs: float

    @property
    def name(self) -> str:   # type: ignore[override]
        return self.base.name

    def __post_init__(self) -> None:
        positive_parameter('ocean.significant_wave_height', self.hs)

    @functools.cached_property
    def factor(self) -> float:
        """(H_s/4)^2 / m0(base)."""
        return (self.hs / 4.0) ** 2 / self.base.m0

    def _density(self, w: np.ndarray) -> np.ndarray:
        return self.factor * self.base._density(w)

    @functools.cached_property
    def peak_frequency(self) -> float:
        return self.base.peak_frequency

    @functools.cached_property
    def m0(self) -> float:
        return (self.hs / 4.0) ** 2


@dataclass(frozen=True, eq=False)
class Flat(Spectrum):
    """The flat sea: S(omega) = 0."""

    name = 'flat'

    def _density(self, w: np.ndarray) -> np.ndarray:
        return np.zeros_like(w)

    @functools.cached_property
    def peak_frequency(self) -> float:
        return math.nan

    @functools.cached_property
    def m0(self) -> float:
        return 0.0


@dataclass(frozen=True, eq=False)
class Phillips(Spectrum):
    r"""Phillips spectrum (thesis 2.15; Tessendorf 2001, eq. 40) in omnidirectional form.

    The thesis' 2-D spectrum ``P_h(k) = A exp(-1/(k L_w)^2) / k^4 |k^ . w^|^2`` with
    ``L_w = V^2/g`` and ``A = alpha pi / L^2`` (:func:`phillips_amplitude`) is, as a
    continuous variance spectrum, ``Psi(k) = alpha/(2 pi) exp(-1/(k L_w)^2) k^-4 cos^2 theta``.
    Integrating over direction and changing variable with deep-water ``omega^2 = g k`` gives

    .. math:: S(\omega) = \alpha g^2 \omega^{-5} \exp(-(g / (V \omega))^4),

    Pierson-Moskowitz with beta = 1 and ``omega_0 = g/V``; ``m0 = alpha V^4 / (4 g^2)``
    (= ``A L_w^2 L^2 / (4 pi)``).  The direction factor is the ``cos2`` spreading.

    Parameters
    ----------
    alpha : float
        Phillips constant (ocean.phillips_alpha).
    wind_speed : float
        V in m/s (0 gives a flat sea).
    gravity : float
        g in m/s^2.
    """

    alpha: float = PHILLIPS_ALPHA
    wind_speed: float = 10.0
    gravity: float = 9.8
    name = 'phillips'

    def __post_init__(self) -> None:
        positive_parameter('ocean.phillips_alpha', self.alpha, allow_zero=True)
        positive_parameter('ocean.wind_speed', self.wind_speed, allow_zero=True)
        positive_parameter('gravity', self.gravity)

    def _density(self, w: np.ndarray) -> np.ndarray:
        if self.wind_speed == 0.0:
            return np.zeros_like(w)
        w0 = self.gravity / self.wind_speed
        return self.alpha * self.gravity ** 2 * w ** -5 * np.exp(-(w0 / w) ** 4)

    @functools.cached_property
    def peak_frequency(self) -> float:
        if self.wind_speed == 0.0 or self.alpha == 0.0:
            return math.nan
        return 0.8 ** 0.25 * self.gravity / self.wind_speed   # dS/domega = 0

    @functools.cached_property
    def m0(self) -> float:
        return self.alpha * self.wind_speed ** 4 / (4.0 * self.gravity ** 2)


def phillips_amplitude(alpha: float, patch_size: float) -> float:
    """Tessendorf's amplitude A of thesis (2.15) matching Phillips' alpha: A = alpha pi/L^2."""
    return alpha * math.pi / patch_size ** 2


def phillips_k_spectrum(kx: Any, ky: Any, amplitude: float, wind_speed: float,
                        wind_direction: float = 0.0, gravity: float = 9.8) -> np.ndarray:
    """Thesis (2.15) verbatim: ``A exp(-1/(k L_w)^2) / k^4 |k^ . w^|^2`` (0 at k = 0), m^2."""
    kx = np.asarray(kx, dtype=np.float64)
    ky = np.asarray(ky, dtype=np.float64)
    k2 = kx * kx + ky * ky
    lw = wind_speed ** 2 / gravity
    with np.errstate(divide='ignore', invalid='ignore'):
        kdotw2 = (kx * math.cos(wind_direction) + ky * math.sin(wind_direction)) ** 2 / k2
        p = amplitude * np.exp(-1.0 / (k2 * lw * lw)) / (k2 * k2) * kdotw2   # thesis (2.15)
    return np.where(k2 > 0.0, p, 0.0)


@dataclass(frozen=True, eq=False)
class PiersonMoskowitz(Spectrum):
    r"""Pierson-Moskowitz spectrum in peak form (Pierson & Moskowitz 1964).

    .. math:: S(\omega) = \alpha g^2 \omega^{-5} \exp(-\tfrac54 (\omega_p/\omega)^4)

    The wind form ``alpha g^2 omega^-5 exp(-beta (g/(U_19.5 omega))^4)`` (alpha = 8.1e-3,
    beta = 0.74) is :meth:`from_wind` (``omega_p = (4 beta/5)^(1/4) g/U_19.5``, H_s ~
    0.21 U_19.5^2/g); the H_s-T_p form ``(5/16) H_s^2 omega_p^4 omega^-5 exp(...)`` is
    :meth:`from_hs_tp`.  ``m0 = alpha g^2 / (5 omega_p^4)``.
    """

    alpha: float = PHILLIPS_ALPHA
    omega_p: float = 0.8
    gravity: float = 9.8
    name = 'pierson_moskowitz'

    def __post_init__(self) -> None:
        positive_parameter('Pierson-Moskowitz alpha', self.alpha, allow_zero=True)
        positive_parameter('Pierson-Moskowitz peak frequency', self.omega_p)
        positive_parameter('gravity', self.gravity)

    @classmethod
    def from_wind(cls, wind_speed_19_5: float, gravity: float = 9.8,
                  alpha: float = PHILLIPS_ALPHA, beta: float = PM_BETA) -> 'PiersonMoskowitz':
        """Fully developed sea for the wind speed 19.5 m above the sea (m/s)."""
        u = positive_parameter('ocean.wind_speed', wind_speed_19_5)
        return cls(alpha, (0.8 * beta) ** 0.25 * gravity / u, gravity)

    @classmethod
    def from_hs_tp(cls, hs: float, tp: float, gravity: float = 9.8) -> 'PiersonMoskowitz':
        """H_s (m) and peak period T_p (s): ``alpha g^2 = (5/16) H_s^2 omega_p^4``."""
        hs = positive_parameter('ocean.significant_wave_height', hs, allow_zero=True)
        wp = 2.0 * math.pi / positive_parameter('ocean.peak_period', tp)
        return cls(5.0 / 16.0 * hs * hs * wp ** 4 / gravity ** 2, wp, gravity)

    def _density(self, w: np.ndarray) -> np.ndarray:
        return self.alpha * self.gravity ** 2 * w ** -5 * np.exp(-1.25 * (self.omega_p / w) ** 4)

    @functools.cached_property
    def peak_frequency(self) -> float:
        return self.omega_p if self.alpha > 0.0 else math.nan

    @functools.cached_property
    def m0(self) -> float:
        return self.alpha * self.gravity ** 2 / (5.0 * self.omega_p ** 4)


@dataclass(frozen=True, eq=False)
class Jonswap(Spectrum):
    r"""JONSWAP spectrum (Hasselmann et al. 1973).

    .. math:: S(\omega) = \alpha g^2 \omega^{-5} \exp(-\tfrac54 (\omega_p/\omega)^4)
              \gamma^{\exp(-(\omega-\omega_p)^2 / (2 \sigma^2 \omega_p^2))}

    sigma = 0.07 below the peak, 0.09 above.  :meth:`from_fetch` applies the fetch laws
    ``alpha = 0.076 chi^-0.22``, ``omega_p = 22 (g^2/(U_10 F))^(1/3)``, ``chi = g F/U_10^2``;
    :meth:`from_hs_tp` chooses alpha so that 4 sqrt(m0) = H_s.
    """

    alpha: float = 0.0081
    omega_p: float = 1.0
    gamma: float = 3.3
    gravity: float = 9.8
    sigma_a: float = 0.07
    sigma_b: float = 0.09
    name = 'jonswap'

    def __post_init__(self) -> None:
        positive_parameter('JONSWAP alpha', self.alpha, allow_zero=True)
        positive_parameter('JONSWAP peak frequency', self.omega_p)
        if not 1.0 <= self.gamma <= 20.0:
            raise ParameterError(f'ocean.jonswap_gamma expects 1 to 20, got {self.gamma:g}.')
        positive_parameter('gravity', self.gravity)
        positive_parameter('JONSWAP sigma_a', self.sigma_a)
        positive_parameter('JONSWAP sigma_b', self.sigma_b)

    @staticmethod
    def fetch_law(wind_speed: float, fetch: float, gravity: float = 9.8) -> tuple[float, float]:
        """(alpha, omega_p in rad/s) of a fetch-limited sea: U_10 in m/s, fetch in m."""
        u = positive_parameter('ocean.wind_speed', wind_speed)
        f = positive_parameter('ocean.fetch', fetch)
        chi = gravity * f / u ** 2
        return 0.076 * chi ** -0.22, 22.0 * (gravity ** 2 / (u * f)) ** (1.0 / 3.0)

    @classmethod
    def from_fetch(cls, wind_speed: float, fetch: float, gravity: float = 9.8,
                   gamma: float = 3.3) -> 'Jonswap':
        """Fetch-limited sea for wind speed U_10 (m/s) and fetch (m)."""
        alpha, wp = cls.fetch_law(wind_speed, fetch, gravity)
        return cls(alpha, wp, gamma, gravity)

    @classmethod
    def from_hs_tp(cls, hs: float, tp: float, gravity: float = 9.8,
                   gamma: float = 3.3) -> 'Jonswap':
        """H_s (m) and peak period (s); alpha from the numerical m0 of the shape."""
        hs = positive_parameter('ocean.significant_wave_height', hs, allow_zero=True)
        wp = 2.0 * math.pi / positive_parameter('ocean.peak_period', tp)
        unit = cls(1.0, wp, gamma, gravity)
        return cls((hs / 4.0) ** 2 / unit.m0, wp, gamma, gravity)

    def _density(self, w: np.ndarray) -> np.ndarray:
        wp = self.omega_p
        sigma = np.where(w <= wp, self.sigma_a, self.sigma_b)
        r = np.exp(-(w - wp) ** 2 / (2.0 * sigma ** 2 * wp ** 2))
        return (self.alpha * self.gravity ** 2 * w ** -5 * np.exp(-1.25 * (wp / w) ** 4)
                * self.gamma ** r)

    @functools.cached_property
    def peak_frequency(self) -> float:
        return self.omega_p if self.alpha > 0.0 else math.nan


@dataclass(frozen=True, eq=False)
class TMA(Spectrum):
    """TMA spectrum (Bouws et al. 1985): ``S_JONSWAP(omega) * Phi(omega, h)``.

    ``Phi`` is the exact Kitaigorodskii factor (:func:`kitaigorodskii_factor`); ``depth`` 0 is
    deep water (Phi = 1, the JONSWAP spectrum).
    """

    jonswap: Jonswap
    depth: float = 0.0
    name = 'tma'

    def __post_init__(self) -> None:
        positive_parameter('ocean.depth', self.depth, allow_zero=True)

    def _density(self, w: np.ndarray) -> np.ndarray:
        phi = kitaigorodskii_factor(w, self.depth, self.jonswap.gravity)
        return self.jonswap._density(w) * phi


@dataclass(frozen=True, eq=False)
class OchiHubble(Spectrum):
    r"""Ochi-Hubble six-parameter two-peak spectrum (Ochi & Hubble 1976).

    .. math:: S(\omega) = \frac14 \sum_{j=1}^2 \frac{((4\lambda_j+1)\omega_{mj}^4/4)^{\lambda_j}}
              {\Gamma(\lambda_j)} \frac{H_{sj}^2}{\omega^{4\lambda_j+1}}
              \exp(-\tfrac{4\lambda_j+1}{4} (\omega_{mj}/\omega)^4)

    Each term integrates to ``H_sj^2/16``; ``lambda = 1`` is Pierson-Moskowitz.
    :meth:`from_hs` is the most-probable family (Ochi & Hubble 1976, table 2).
    """

    hs1: float = 0.84
    hs2: float = 0.54
    wm1: float = 0.70
    wm2: float = 1.15
    lambda1: float = 3.0
    lambda2: float = 1.54
    name = 'ochi'

    def __post_init__(self) -> None:
        for label, value, zero in (('Hs1', self.hs1, True), ('Hs2', self.hs2, True),
                                   ('wm1', self.wm1, False), ('wm2', self.wm2, False),
                                   ('lambda1', self.lambda1, False),
                                   ('lambda2', self.lambda2, False)):
            positive_parameter(f'ocean.ochi_parameters {label}', value, allow_zero=zero)

    @classmethod
    def from_hs(cls, hs: float) -> 'OchiHubble':
        """Most-probable spectrum for significant wave height ``hs`` (m)."""
        hs = positive_parameter('ocean.significant_wave_height', hs, allow_zero=True)
        return cls(0.84 * hs, 0.54 * hs, 0.70 * math.exp(-0.046 * hs),
                   1.15 * math.exp(-0.039 * hs), 3.00, 1.54 * math.exp(-0.062 * hs))

    @staticmethod
    def term(w: np.ndarray, hs: float, wm: float, lam: float) -> np.ndarray:
        """One Ochi-Hubble component (m^2 s/rad)."""
        c = (4.0 * lam + 1.0) / 4.0
        log_norm = lam * math.log(c * wm ** 4) - special.gammaln(lam)
        return 0.25 * hs * hs * np.exp(log_norm - (4.0 * lam + 1.0) * np.log(w)
                                       - c * (wm / w) ** 4)

    def _density(self, w: np.ndarray) -> np.ndarray:
        return (self.term(w, self.hs1, self.wm1, self.lambda1)
                + self.term(w, self.hs2, self.wm2, self.lambda2))

    @functools.cached_property
    def m0(self) -> float:
        return (self.hs1 ** 2 + self.hs2 ** 2) / 16.0


# --- regular waves ---------------------------------------------------------------------------
#: Steepest regular wave accepted: height / wavelength (Michell 1893, the breaking limit ~1/7).
MAX_STEEPNESS = 1.0 / 7.0
#: A component's wave vector must lie this close (in cycles over the patch) to a grid mode.
WHOLE_WAVELENGTH_TOLERANCE = 1e-3
#: Shortest and longest regular-wave period accepted (s).
REGULAR_PERIOD_RANGE = (0.5, 60.0)


@dataclass(frozen=True)
class WaveComponent:
    """One regular wave: eta = amplitude cos(k (x cos d + y sin d) - omega t + phase)."""

    amplitude: float  # m
    period: float  # s
    direction: float  # rad, direction of travel, counter-clockwise from +x
    phase: float  # rad
    omega: float  # rad/s
    wavenumber: float  # rad/m, finite-depth dispersion


def ramp(t: Any, ramp_time: float) -> tuple[np.ndarray, np.ndarray]:
    """Ramp-in factor r(t) = (1 - cos(pi t / T)) / 2 for t < T (1 after, 0 before 0) and dr/dt."""
    t = np.asarray(t, dtype=np.float64)
    if ramp_time <= 0.0:
        return np.ones_like(t), np.zeros_like(t)
    u = np.clip(t / ramp_time, 0.0, 1.0)
    inside = (t > 0.0) & (t < ramp_time)
    r = 0.5 * (1.0 - np.cos(math.pi * u))
    dr = np.where(inside, 0.5 * math.pi / ramp_time * np.sin(math.pi * u), 0.0)
    return r, dr


def regular_components(values: Mapping[str, Any]) -> list[WaveComponent]:
    """The regular sea's components: ``ocean.wave_amplitude``, ``wave_period``,
    ``wave_direction``, ``wave_phase`` and the quadruples of ``ocean.wave_components``;
    ParameterError (one sentence) for a value out of range or a wave steeper than breaking."""
    g, depth = values['gravity'], values['ocean.depth']
    first = (values['ocean.wave_amplitude'], values['ocean.wave_period'],
             values['ocean.wave_direction'], values['ocean.wave_phase'])
    extra = tuple(values['ocean.wave_components'])
    if len(extra) % 4:
        raise ParameterError(f"parameter 'ocean.wave_components' expects [amplitude, period, "
                             f'direction, phase] quadruples, got {len(extra)} numbers.')
    quads = [first] + [extra[i:i + 4] for i in range(0, len(extra), 4)]
    out = []
    for n, (a, period, direction, phase) in enumerate(quads):
        label = ('ocean.wave_amplitude/ocean.wave_period' if n == 0
                 else f'ocean.wave_components entry {n}')
        if not all(math.isfinite(float(v)) for v in (a, period, direction, phase)):
            raise ParameterError(f'{label} expects finite numbers.')
        if not 0.0 <= a <= 30.0:
            raise ParameterError(f'{label} expects an amplitude from 0 to 30 m, got {a:g} m.')
        lo, hi = REGULAR_PERIOD_RANGE
        if not lo <= period <= hi:
            raise ParameterError(f'{label} expects a period from {lo:g} to {hi:g} s, '
                                 f'got {period:g} s.')
        omega = 2.0 * math.pi / period
        k = float(wavenumber(omega, depth, g))
        steepness = 2.0 * a * k / (2.0 * math.pi)
        if steepness > MAX_STEEPNESS:
            raise ParameterError(
                f'{label}: a {a:g} m amplitude at {period:g} s is steeper than a wave can be '
                f'(height/wavelength {steepness:.3g} > 1/7, the breaking limit); lower the '
                f'amplitude below {MAX_STEEPNESS * math.pi / k:.3g} m.')
        out.append(WaveComponent(float(a), float(period), float(direction), float(phase),
                                 omega, k))
    return out


def regular_grid_check(values: Mapping[str, Any]) -> Optional[str]:
    """The sentence refusing a regular sea the periodic patch cannot hold, or None: each
    component must fit a whole number of wavelengths along x and y and have at least 4 grid
    cells per wavelength."""
    try:
        components = regular_components(values)
    except ParameterError as error:
        return str(error)
    size, n = values['ocean.patch_size'], values['ocean.grid_size']
    for c in components:
        if c.amplitude == 0.0:
            continue
        lam = 2.0 * math.pi / c.wavenumber
        cycles = np.array([math.cos(c.direction), math.sin(c.direction)]) * size / lam
        whole = np.round(cycles)
        if np.any(np.abs(cycles - whole) > WHOLE_WAVELENGTH_TOLERANCE):
            axis = int(np.argmax(np.abs(cycles)))
            per = lam / abs(math.cos(c.direction) if axis == 0 else math.sin(c.direction))
            lower = max(1, math.floor(size / per))
            hint = (f'use ocean.patch_size {lower * per:.6g} m or {(lower + 1) * per:.6g} m'
                    if abs(cycles[1 - axis]) < WHOLE_WAVELENGTH_TOLERANCE
                    or np.allclose(np.abs(np.sin(2 * c.direction)), 0.0, atol=1e-12)
                    else 'use a direction along an axis (0, pi/2, ...) or atan2(m, n) for '
                    'integers m, n, and a patch size of whole wavelengths')
            return (f"parameter 'ocean.patch_size' {size:g} m does not hold a whole number of "
                    f'{lam:.6g} m wavelengths of the {c.period:g} s wave along direction '
                    f'{c.direction:g} rad ({cycles[0]:.4g} along x, {cycles[1]:.4g} along y); '
                    f'{hint}.')
        if np.max(np.abs(whole)) >= n / 2 or size / n > lam / 4.0:
            need = int(2 ** math.ceil(math.log2(max(8.0, 4.0 * size / lam))))
            return (f"parameter 'ocean.grid_size' expects at least {need} cells over "
                    f"'ocean.patch_size' {size:g} m for the {lam:.4g} m wavelength of the "
                    f'{c.period:g} s wave (4 cells per wavelength), got {n}.')
    return None


@dataclass(frozen=True, eq=False)
class Regular(Spectrum):
    """A sum of regular waves (a line spectrum): S is zero between the lines; ``m0`` is
    sum a^2 / 2 and the peak is the component of largest amplitude."""

    components: tuple = ()
    ramp_time: float = 0.0
    name = 'regular'

    def _density(self, w: np.ndarray) -> np.ndarray:
        return np.zeros_like(w)

    @functools.cached_property
    def peak_frequency(self) -> float:
        live = [c for c in self.components if c.amplitude > 0.0]
        return max(live, key=lambda c: c.amplitude).omega if live else math.nan

    @functools.cached_property
    def m0(self) -> float:
        return float(sum(c.amplitude ** 2 for c in self.components) / 2.0)

    def grid_amplitudes(self, kx: np.ndarray, ky: np.ndarray, omega: np.ndarray,
                        patch_size: float) -> tuple[np.ndarray, np.ndarray]:
        """Tessendorf amplitudes h0 (fftfreq order) holding the components exactly, and omega
        with each component's own 2 pi / T at its mode (and the mirror mode): with
        h(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{i w t}, h0(k_c) = a e^{i phase} / 2 gives
        a cos(k_c . x - w t + phase)."""
        n = kx.shape[0]
        h0 = np.zeros(kx.shape, dtype=np.complex128)
        omega = np.array(omega, dtype=np.float64, copy=True)
        for c in self.components:
            if c.amplitude == 0.0:
                continue
            cycles = np.round(np.array([math.cos(c.direction), math.sin(c.direction)])
                              * c.wavenumber * patch_size / (2.0 * math.pi)).astype(int)
            j, i = int(cycles[0]) % n, int(cycles[1]) % n  # [ky index, kx index]
            h0[i, j] += 0.5 * c.amplitude * complex(math.cos(c.phase), math.sin(c.phase))
            omega[i, j] = omega[(-i) % n, (-j) % n] = c.omega
        return h0, omega


# --- from the parameter table ---------------------------------------------------------------
def _base_jonswap(values: Mapping[str, Any]) -> Jonswap:
    g = values['gravity']
    u, fetch, tp = values['ocean.wind_speed'], values['ocean.fetch'], values['ocean.peak_period']
    gamma = values['ocean.jonswap_gamma']
    if tp > 0.0:
        alpha = Jonswap.fetch_law(u, fetch, g)[0] if u > 0.0 else PHILLIPS_ALPHA
        return Jonswap(alpha, 2.0 * math.pi / tp, gamma, g)
    if u <= 0.0:
        raise ParameterError(f"ocean.spectrum '{values['ocean.spectrum']}' needs "
                             'ocean.wind_speed > 0 or ocean.peak_period > 0.')
    return Jonswap.from_fetch(u, fetch, g, gamma)


def spectrum_from_config(values: Mapping[str, Any]) -> Spectrum:
    """The omnidirectional spectrum the parameters ask for (a Config or any mapping).

    ``ocean.significant_wave_height`` > 0 rescales it so 4 sqrt(m0) equals that value
    exactly; 0 keeps the physical law (wind/fetch laws, Phillips' alpha).  Ochi without
    ``ocean.ochi_parameters`` and Hs 0 uses the fully developed Pierson-Moskowitz H_s of the
    wind.  Pierson-Moskowitz takes the wind at 19.5 m as ``1.026 ocean.wind_speed``.
    """
    name = values['ocean.spectrum']
    g = values['gravity']
    hs = values['ocean.significant_wave_height']
    u = values['ocean.wind_speed']
    tp = values['ocean.peak_period']
    if name == 'flat':
        return Flat()
    if name == 'regular':  # no rescaling: the amplitudes are given
        return Regular(tuple(regular_components(values)), values['ocean.wave_ramp_time'])
    if name == 'phillips':
        spectrum: Spectrum = Phillips(values['ocean.phillips_alpha'], u, g)
    elif name == 'pierson_moskowitz':
        if tp > 0.0:
            spectrum = PiersonMoskowitz(PHILLIPS_ALPHA, 2.0 * math.pi / tp, g)
        elif u > 0.0:
            spectrum = PiersonMoskowitz.from_wind(U195_PER_U10 * u, g)
        else:
            raise ParameterError("ocean.spectrum 'pierson_moskowitz' needs ocean.wind_speed > 0 "
                                 'or ocean.peak_period > 0.')
    elif name == 'jonswap':
        spectrum = _base_jonswap(values)
    elif name == 'tma':
        spectrum = TMA(_base_jonswap(values), values['ocean.depth'])
    elif name == 'ochi':
        params = values['ocean.ochi_parameters']
        if params:
            spectrum = OchiHubble(*params)
        else:
            law = hs
            if law == 0.0:
                if u <= 0.0:
                    raise ParameterError("ocean.spectrum 'ochi' needs "
                                         'ocean.significant_wave_height > 0, '
                                         'ocean.ochi_parameters or ocean.wind_speed > 0.')
                law = PiersonMoskowitz.from_wind(U195_PER_U10 * u, g).significant_wave_height
            spectrum = OchiHubble.from_hs(law)
    else:
        raise ParameterError(f'ocean.spectrum expects one of flat, phillips, pierson_moskowitz, '
                             f'jonswap, tma, ochi, regular, got {name!r}.')
    if hs > 0.0:
        spectrum = spectrum.rescaled(hs)
    return spectrum


def peak_wavelength(values: Mapping[str, Any], spectrum: Optional[Spectrum] = None) -> float:
    """Wavelength (m) of the spectral peak with the configured depth; NaN for a flat sea."""
    spectrum = spectrum if spectrum is not None else spectrum_from_config(values)
    wp = spectrum.peak_frequency
    if not math.isfinite(wp) or spectrum.m0 <= 0.0:
        return math.nan
    kp = float(wavenumber(wp, values['ocean.depth'], values['gravity']))
    return 2.0 * math.pi / kp
