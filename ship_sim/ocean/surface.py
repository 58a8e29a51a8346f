"""The FFT ocean surface (thesis §2.2, eqs. 2.16-2.18; Tessendorf, "Simulating Ocean Water").

:class:`OceanSurface` holds Tessendorf's random amplitudes ``h0(k)`` on an N x N periodic
patch of side L and evaluates the height field ``eta(x, y, t)`` with one inverse FFT per
time.  Grid layout (the ``ship-sim ocean --save`` layout): row i along y, column j along x,
cell (i, j) at ``x = j L/N``, ``y = i L/N``; world (0, 0) is node (0, 0).  Grids exclude
``ocean.sea_level``; :meth:`OceanSurface.sample` includes it.

:func:`interpolated_height` is the solver's sampler: cubic Hermite in time between two grid
times (heights and their time derivatives), bilinear and periodic in space.

With ``ocean.choppiness`` lambda > 0 the surface is Tessendorf's horizontally displaced one;
the grids then hold the Eulerian heights at the nodes (the displacement inverted per node,
one batched inverse FFT of the 11 fields it needs), so every sampler stays valid.
"""
from __future__ import annotations

import copy
import math
from typing import Any, Optional

from numba import njit
import numpy as np
from scipy import fft

from ship_sim.config import Config
from ship_sim.config.checks import check_patch_size
from ship_sim.errors import ParameterError
from ship_sim.ocean import dispersion, frames, sampler, spectra, spreading

#: Each k-cell's variance is the mean of Psi over OVERSAMPLE x OVERSAMPLE points of the cell
#: (the midpoint rule Psi(k) dk^2 misjudges the few cells under a narrow, directional peak).
OVERSAMPLE = 4
#: ... for the cells within this many cell widths of k = 0 (where a peak can sit few cells out).
REFINE_RADIUS = 16


class OceanSurface:
    """Tessendorf height field of the configured spectrum (``gravity``, ``ocean.*``).

    Attributes
    ----------
    grid_size : int
        N, cells per side.
    patch_size : float
        L, side of the periodic patch (m).
    cell_size : float
        L/N (m).
    sea_level : float
        Mean surface height in the world frame (m).
    is_flat : bool
        The spectrum is 'flat' or holds no energy: every grid is exactly zero.
    spectrum : spectra.Spectrum
        Omnidirectional S(omega).
    spreading : spreading.Spreading
        D(theta, omega), rotated by ``ocean.wind_direction``.
    mode_variance : np.ndarray
        (N, N) ``P(k) = <Psi>_cell dk^2 / 2`` in m^2, fftfreq order; the height variance is
        ``2 sum(P)`` (:attr:`hs_grid`).
    h0 : np.ndarray
        (N, N) complex amplitudes h0(k) of thesis (2.16), fftfreq order [ky index, kx index].
    kx, ky, k, omega : np.ndarray
        (N, N) wave vector components, magnitude (rad/m) and omega(k) (rad/s), same order.
    choppiness : float
        lambda of the choppy displacement (0: plain height field).
    """

    def __init__(self, config: Config, oversample: int = OVERSAMPLE) -> None:
        sentence = check_patch_size(config)
        if sentence:
            raise ParameterError(sentence)
        self.config = config
        self.gravity = float(config['gravity'])
        self.depth = float(config['ocean.depth'])
        self.grid_size = n = int(config['ocean.grid_size'])
        self.patch_size = float(config['ocean.patch_size'])
        self.cell_size = self.patch_size / n
        self.sea_level = float(config['ocean.sea_level'])
        self.seed = int(config['ocean.seed'])
        self.wind_direction = float(config['ocean.wind_direction'])
        self.choppiness = float(config['ocean.choppiness'])
        self.spectrum = spectra.spectrum_from_config(config)
        self.spreading = spreading.spreading_from_config(config, self.spectrum)
        self.is_flat = self.spectrum.m0 <= 0.0

        dk = 2.0 * math.pi / self.patch_size
        k1 = 2.0 * math.pi * np.fft.fftfreq(n, d=self.cell_size)     # rad/m, fftfreq order
        self.kx, self.ky = np.meshgrid(k1, k1)                       # [i, j] = (k1[j], k1[i])
        self.k = np.hypot(self.kx, self.ky)
        self.omega = dispersion.angular_frequency(self.k, self.depth, self.gravity)

        if self.is_flat or self.spectrum.name == 'regular':   # regular: its lines set below
            variance = np.zeros((n, n))
        else:
            variance = self._cell_mean_psi(dk, max(int(oversample), 1)) * dk * dk / 2.0
            variance[0, 0] = 0.0              # mean level is sea_level
            variance[n // 2, :] = 0.0         # Nyquist row/column: no travelling partner
            variance[:, n // 2] = 0.0
        self.mode_variance = variance

        # thesis (2.16): h0 = (xi_r + i xi_i)/sqrt(2) sqrt(P), xi ~ N(0, 1), seeded.
        # (the thesis' "(xi_r + xi_i)" is the complex number xi_r + i xi_i.)
        rng = np.random.default_rng(self.seed)
        xi = rng.standard_normal((2, n, n))
        self._set_amplitudes((xi[0] + 1j * xi[1]) * np.sqrt(variance / 2.0))
        # Regular waves (spectra.Regular): each component exactly on its grid mode, with its
        # own omega = 2 pi / T there; r(t) ramps them in (height_grid, height_and_rate).
        self.ramp_time = float(getattr(self.spectrum, 'ramp_time', 0.0))
        if self.spectrum.name == 'regular' and self.spectrum.m0 > 0.0:
            h0, self.omega = self.spectrum.grid_amplitudes(self.kx, self.ky, self.omega,
                                                           self.patch_size)
            self.mode_variance = np.abs(h0) ** 2          # 2 sum P = sum a^2 / 2
            self._set_amplitudes(h0)

    def _set_amplitudes(self, h0: np.ndarray) -> None:
        n = self.grid_size
        h0 = np.array(h0, dtype=np.complex128)
        if h0.shape != (n, n):
            raise ParameterError(f'amplitudes h0 expect shape ({n}, {n}), got {h0.shape}.')
        self.h0 = h0
        h0_minus = np.roll(np.flip(h0, (0, 1)), 1, (0, 1))           # h0(-k)
        # thesis (2.17) with the sign flipped so that waves run along +k (downwind):
        # h(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{+i w t}.
        self._a = h0
        self._b = np.conj(h0_minus)
        half = n // 2 + 1
        self._a_half = np.ascontiguousarray(self._a[:, :half])
        self._b_half = np.ascontiguousarray(self._b[:, :half])
        self._omega_half = np.ascontiguousarray(self.omega[:, :half])
        self.is_flat = not np.any(h0)
        self._cache_t: Optional[float] = None
        self._cache_grid: Optional[np.ndarray] = None
        self._frame_grids: dict[float, frames.FrameGrids] = {}

    def with_amplitudes(self, h0: np.ndarray) -> 'OceanSurface':
        """A copy of this surface with Tessendorf amplitudes ``h0`` ((N, N) complex, fftfreq
        order), e.g. a single mode; the spectrum attributes still describe the original."""
        other = copy.copy(self)
        other._set_amplitudes(h0)
        return other

    def frame_grids(self, frame_rate: float) -> frames.FrameGrids:
        """The solver's grids frame by frame at ``frame_rate`` (:mod:`ship_sim.ocean.frames`),
        one object per rate, shared by every simulation on this surface."""
        rate = float(frame_rate)
        if rate not in self._frame_grids:
            self._frame_grids[rate] = frames.FrameGrids(self, rate)
        return self._frame_grids[rate]

    # --- spectrum on the grid --------------------------------------------------------------
    def variance_spectrum(self, kx: Any, ky: Any, resolution: Any = None) -> np.ndarray:
        """Continuous 2-D variance spectrum Psi(kx, ky) in m^4 (``integral Psi d^2k = m0``).

        ``Psi = S(omega) D(theta - wind_direction, omega) (d omega/dk) / k`` with the
        finite-depth dispersion relation when ``ocean.depth`` > 0; 0 at k = 0.
        """
        kx = np.asarray(kx, dtype=np.float64)
        ky = np.asarray(ky, dtype=np.float64)
        k = np.hypot(kx, ky)
        w = dispersion.angular_frequency(k, self.depth, self.gravity)
        theta = np.arctan2(ky, kx) - self.wind_direction
        cg = dispersion.group_velocity(k, self.depth, self.gravity)
        d = self.spreading.density(theta, w, resolution)
        with np.errstate(divide='ignore', invalid='ignore'):
            psi = self.spectrum.density(w) * d * cg / k
        return np.where(k > 0.0, psi, 0.0)

    def _cell_mean_psi(self, dk: float, q: int) -> np.ndarray:
        """Psi averaged over each k-cell: q x q points within REFINE_RADIUS cells of k = 0.

        Farther out a cell spans a small angle and a small fraction of k, and the midpoint
        value is already the cell mean to O((dk/k)^2).
        """
        with np.errstate(divide='ignore'):
            resolution = np.where(self.k > 0.0, dk / self.k, 0.0)
        total = self.variance_spectrum(self.kx, self.ky, resolution)
        near = self.k < REFINE_RADIUS * dk
        if q > 1 and np.any(near):
            kx0, ky0 = self.kx[near], self.ky[near]
            acc = np.zeros(kx0.shape)
            offsets = ((np.arange(q) + 0.5) / q - 0.5) * dk
            for oy in offsets:
                for ox in offsets:
                    kx, ky = kx0 + ox, ky0 + oy
                    k = np.hypot(kx, ky)
                    with np.errstate(divide='ignore'):
                        res = np.where(k > 0.0, dk / (q * k), 0.0)
                    acc += self.variance_spectrum(kx, ky, res)
            total[near] = acc / (q * q)
        return total

    @property
    def hs_spectral(self) -> float:
        """4 sqrt(m0) of the continuous spectrum (m)."""
        return self.spectrum.significant_wave_height

    @property
    def hs_grid(self) -> float:
        """4 sqrt(2 sum P): H_s of the discrete spectrum the grid holds (m)."""
        return 4.0 * math.sqrt(2.0 * float(np.sum(self.mode_variance)))

    # --- evaluation ------------------------------------------------------------------------
    def _check_time(self, t: float) -> float:
        t = float(t)
        if not math.isfinite(t):
            raise ParameterError(f'ocean time expects a finite number of seconds, got {t}.')
        return t

    def height_grid(self, t: float) -> np.ndarray:
        """(N, N) float64 heights at time ``t`` (s), excluding sea_level; one inverse FFT."""
        t = self._check_time(t)
        n = self.grid_size
        if self.is_flat:
            return np.zeros((n, n))
        if self.choppiness != 0.0:
            return self._choppy(t)[0]
        e = np.exp(-1j * self._omega_half * t)
        spec = self._a_half * e + self._b_half * np.conj(e)        # thesis (2.17)
        eta = fft.irfft2(spec, s=(n, n), norm='forward')           # thesis (2.18)
        return eta * spectra.ramp(t, self.ramp_time)[0] if self.ramp_time > 0.0 else eta

    def height_and_rate(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Heights (m) and their time derivative (m/s) at ``t``: one complex inverse FFT.

        Both spectra are Hermitian, so ``ifft(H + i dH/dt)`` holds eta in its real part and
        d eta/dt in its imaginary part.
        """
        t = self._check_time(t)
        n = self.grid_size
        if self.is_flat:
            return np.zeros((n, n)), np.zeros((n, n))
        if self.choppiness != 0.0:
            return self._choppy(t)
        both = _height_plus_i_rate(self._a, self._b, self.omega, t)
        z = fft.ifft2(both, norm='forward', overwrite_x=True)
        if self.ramp_time > 0.0:                   # ramped regular waves: r eta, r eta_t + r' eta
            r, dr = spectra.ramp(t, self.ramp_time)
            return np.ascontiguousarray(r * z.real), np.ascontiguousarray(r * z.imag + dr * z.real)
        return np.ascontiguousarray(z.real), np.ascontiguousarray(z.imag)

    def lagrangian_fields(self, t: float, with_rate: bool = True) -> dict[str, np.ndarray]:
        """Fields on the undisplaced (Lagrangian) grid: ``eta``, displacement ``dx``, ``dy``
        (m), with ``with_rate`` also ``eta_t``, ``dx_t``, ``dy_t``, the slopes ``eta_x``,
        ``eta_y`` and the displacement gradient ``jxx``, ``jxy``, ``jyy``; one batched inverse
        FFT (two real fields per complex transform).

        The choppy displacement is ``D = sum i (k/|k|) h(k, t) e^{i k.x}`` (Tessendorf 2001,
        eq. 44, with the sign chosen so that ``x + lambda D`` sharpens the crests as in a
        Gerstner wave: for ``eta = a cos(kx)`` it is ``D = -a sin(kx)``).
        """
        t = self._check_time(t)
        e = np.exp(-1j * self.omega * t)
        a, b = self._a * e, self._b * np.conj(e)
        h = a + b
        with np.errstate(divide='ignore', invalid='ignore'):
            ux = np.where(self.k > 0.0, self.kx / self.k, 0.0)
            uy = np.where(self.k > 0.0, self.ky / self.k, 0.0)
        dx, dy = 1j * ux * h, 1j * uy * h
        if not with_rate:
            z = fft.ifft2(np.stack([h + 1j * dx, dy]), norm='forward')
            return {'eta': z[0].real, 'dx': z[0].imag, 'dy': z[1].real}
        ht = -1j * self.omega * (a - b)
        specs = np.stack([h + 1j * ht,
                          dx + 1j * dy,
                          1j * ux * ht + 1j * (1j * uy * ht),
                          1j * self.kx * h + 1j * (1j * self.ky * h),
                          1j * self.kx * dx + 1j * (1j * self.ky * dy),
                          1j * self.ky * dx])
        z = fft.ifft2(specs, norm='forward')
        return {'eta': z[0].real, 'eta_t': z[0].imag, 'dx': z[1].real, 'dy': z[1].imag,
                'dx_t': z[2].real, 'dy_t': z[2].imag, 'eta_x': z[3].real, 'eta_y': z[3].imag,
                'jxx': z[4].real, 'jyy': z[4].imag, 'jxy': z[5].real}

    def _choppy(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Eulerian heights (and rates) at the grid nodes of the displaced surface.

        Each node X solves ``x + lambda D(x) = X`` by Newton's method (bilinear D, the
        spectral gradient as Jacobian); the height there is ``eta(x)`` and its rate at fixed
        X is ``eta_t + grad eta . dx/dt`` with ``(I + lambda J) dx/dt = -lambda D_t``.
        """
        f = self.lagrangian_fields(t, with_rate=True)
        n = self.grid_size
        fields = np.stack([f[name] for name in _CHOPPY_FIELDS], axis=-1)   # (N, N, 11)
        eta = np.empty((n, n))
        rate = np.empty((n, n))
        _invert_displacement(fields, self.choppiness, self.cell_size, CHOPPY_ITERATIONS,
                             eta, rate)
        return eta, rate

    def sample(self, x: Any, y: Any, t: float) -> np.ndarray:
        """World heights (m, including sea_level) at world ``x``, ``y`` (m) and time ``t``.

        Bilinear on the periodic grid; the grid of the last ``t`` is cached.
        """
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        t = self._check_time(t)
        if self._cache_t != t:
            self._cache_grid = self.height_grid(t)
            self._cache_t = t
        return bilinear(self._cache_grid, self.cell_size, x, y) + self.sea_level


#: Newton iterations inverting the choppy displacement at each grid node.
CHOPPY_ITERATIONS = 6
_CHOPPY_FIELDS = ('eta', 'eta_t', 'dx', 'dy', 'dx_t', 'dy_t', 'eta_x', 'eta_y', 'jxx', 'jxy',
                  'jyy')


@njit(cache=True, nogil=True)
def _invert_displacement(fields: np.ndarray, lam: float, cell: float, iterations: int,
                         eta_out: np.ndarray, rate_out: np.ndarray) -> None:
    n = fields.shape[0]
    mask = n - 1
    val = np.empty(11)
    for i in range(n):
        for j in range(n):
            big_x = j * cell
            big_y = i * cell
            x = big_x
            y = big_y
            for it in range(iterations + 1):
                u = x / cell
                v = y / cell
                fu = math.floor(u)
                fv = math.floor(v)
                ax = u - fu
                ay = v - fv
                j0 = np.int64(fu) & mask
                i0 = np.int64(fv) & mask
                j1 = (j0 + 1) & mask
                i1 = (i0 + 1) & mask
                w00 = (1.0 - ax) * (1.0 - ay)
                w01 = ax * (1.0 - ay)
                w10 = (1.0 - ax) * ay
                w11 = ax * ay
                last = it == iterations
                for f in range(11):
                    if last or f == 2 or f == 3 or f >= 8:   # Newton needs D and J only
                        val[f] = (w00 * fields[i0, j0, f] + w01 * fields[i0, j1, f]
                                  + w10 * fields[i1, j0, f] + w11 * fields[i1, j1, f])
                a11 = 1.0 + lam * val[8]
                a12 = lam * val[9]
                a22 = 1.0 + lam * val[10]
                det = max(a11 * a22 - a12 * a12, 1e-3)   # folding: keep the step bounded
                if last:
                    vx = -lam * val[4]
                    vy = -lam * val[5]
                    xdot = (a22 * vx - a12 * vy) / det
                    ydot = (a11 * vy - a12 * vx) / det
                    eta_out[i, j] = val[0]
                    rate_out[i, j] = val[1] + val[6] * xdot + val[7] * ydot
                else:
                    rx = x + lam * val[2] - big_x
                    ry = y + lam * val[3] - big_y
                    x -= (a22 * rx - a12 * ry) / det
                    y -= (a11 * ry - a12 * rx) / det


@njit(cache=True)
def _height_plus_i_rate(a: np.ndarray, b: np.ndarray, omega: np.ndarray,
                        t: float) -> np.ndarray:
    """``H + i dH/dt`` of thesis (2.17) in one fused pass (no complex temporaries).

    With ``a = h0(k) e^{-i w t}`` and ``b = conj(h0(-k)) e^{+i w t}``: ``H = a + b`` and
    ``dH/dt = -i w (a - b)``, so ``H + i dH/dt = a (1 + w) + b (1 - w)``.
    """
    rows, cols = a.shape
    out = np.empty((rows, cols), dtype=np.complex128)
    for i in range(rows):
        mi = (rows - i) % rows
        for j in range(cols):
            mj = (cols - j) % cols
            if mi * cols + mj < i * cols + j:
                continue                    # done with its partner -k (omega(-k) = omega(k))
            w = omega[i, j]
            phase = w * t
            ea = complex(math.cos(phase), -math.sin(phase))
            eb = ea.conjugate()
            out[i, j] = a[i, j] * ea * (1.0 + w) + b[i, j] * eb * (1.0 - w)
            out[mi, mj] = a[mi, mj] * ea * (1.0 + w) + b[mi, mj] * eb * (1.0 - w)
    return out


# The solver's sampler (ship_sim/ocean/sampler.py: the kernel's arithmetic), under the names
# this module has always offered.
bilinear = sampler.bilinear
interpolated_height = sampler.interpolated_height
interpolated_heights = sampler.interpolated_heights
