"""The incident wave's dynamic pressure head on a few depth levels (``hydrodynamics.
froude_krylov: nonlinear``; the kernel side is ship_sim/dynamics/kernel/froude_krylov.py).

Linear wave theory's incident pressure is ``p = rho g (-z + q)`` with the dynamic head

    q(x, y, z, t) = sum_k h(k, t) Z_k(z) e^{i k.x},   Z_k = cosh k (z + h) / cosh k h

(deep water ``Z_k = e^{k z}``; h(k, t) the surface's spectrum, thesis 2.17), so on a level
z_j it is one inverse FFT of ``h(k, t) Z_k(z_j)``, the transform the ocean does for eta
(:meth:`ship_sim.ocean.surface.OceanSurface.height_and_rate`); q and dq/dz are packed into one
complex transform (both real fields).  :class:`PressureLevels` computes the levels frame by
frame; the kernel interpolates them linearly in time between the frame's ends, bilinearly in
x, y and by cubic Hermite in z between two levels (q and dq/dz at both).

The levels (:func:`level_depths`): z_0 = 0 (the eta grid itself), then geometric,
``z_j = -z_0' ((1 + c)^j - 1)`` with ``z_0' = 1 / k_hi`` and c = :data:`LEVEL_RATIO`, down to
the deepest a hull point can be below the surface.  Why: at depth |z| only the modes with
k |z| of order 1 or less are left, and for them linear interpolation over a spacing
c |z| errs by at most e^{-k|z|} (k c |z|)^2 / 8 <= 4 e^{-2} c^2 / 8 = 0.068 c^2 of their
surface amplitude (the worst mode, k = 2 / |z|); near the surface the spacing c / k_hi keeps
k_hi dz <= c for the shortest waves that carry energy (k_hi: the largest k among the modes
holding :data:`ENERGY_FRACTION` of the variance).  Why Hermite: q is a sum of decaying
exponentials, and for one mode the cubic Hermite error over a spacing dz is at most
(k dz)^4 / 384 of its local value (linear interpolation: (k dz)^2 / 8, 7 % at k dz = 0.75,
which is the spacing at z = -1 / k with c = 0.5); with c = 0.5, k dz <= 1.5 wherever the mode
is above e^{-2} of its surface value, so the error stays below 1.3 % there and a few levels
suffice.  test/physics/test_froude_krylov.py measures it against the exact mode sum.
"""
from __future__ import annotations

import threading

import numpy as np
from scipy import fft

from ship_sim.ocean import spectra

#: Spacing of the levels as a fraction of their depth (and of 1 / k_hi at the surface).
LEVEL_RATIO = 0.5
#: k_hi: the largest wavenumber among the modes holding this fraction of the variance.
ENERGY_FRACTION = 0.999
#: At most this many levels below the surface.
MAX_LEVELS = 24
#: Frames kept (the frame's two ends and a restore's neighbours).
KEPT_FRAMES = 4


def energetic_wavenumber(ocean) -> float:
    """k_hi (rad/m): the largest |k| among the modes holding ENERGY_FRACTION of the variance."""
    energy = np.abs(np.asarray(ocean.h0)) ** 2
    total = float(energy.sum())
    if not total > 0.0:
        return 0.0
    flat = energy.ravel()
    order = np.argsort(flat)[::-1]
    count = int(np.searchsorted(np.cumsum(flat[order]) / total, ENERGY_FRACTION)) + 1
    return float(np.max(np.asarray(ocean.k).ravel()[order[:count]]))


def level_depths(k_hi: float, reach: float, depth: float = 0.0) -> np.ndarray:
    """Stretched depths (L + 1,) from 0 down to ``reach`` (m, capped at the water depth)."""
    if depth > 0.0:
        reach = min(reach, depth)
    if not (k_hi > 0.0 and reach > 0.0):
        return np.zeros(1)
    z0 = 1.0 / k_hi
    levels = [0.0]
    j = 1
    while len(levels) <= MAX_LEVELS:
        z = -z0 * ((1.0 + LEVEL_RATIO) ** j - 1.0)
        if z <= -reach:
            levels.append(-reach)
            break
        levels.append(z)
        j += 1
    return np.array(levels)


def decay(k: np.ndarray, z: float, depth: float) -> np.ndarray:
    """Z_k(z) = cosh k (z + h) / cosh k h (deep water e^{k z}), overflow-free."""
    k = np.asarray(k, float)
    if depth > 0.0:
        z = max(z, -depth)
        return (np.exp(k * z) * (1.0 + np.exp(-2.0 * k * (z + depth)))
                / (1.0 + np.exp(-2.0 * k * depth)))
    return np.exp(k * z)


class PressureLevels:
    """Dynamic heads q (m) and their depth derivatives dq/dz at the depth levels, frame by
    frame: ``levels(frame)`` is a (2, L + 1, N, N) array [q, dq/dz] at the stretched depths
    ``level_z`` (L + 1,) from 0 down (the kernel takes q at z = 0 from the eta grid itself,
    so p = 0 on the surface exactly).

    ``reach``: the deepest a hull point can be below the surface (m).  With ocean.choppiness
    the levels are those of the undisplaced linear field.
    """

    def __init__(self, ocean, frame_rate: float, reach: float) -> None:
        self.ocean = ocean
        self.frame_rate = float(frame_rate)
        self.depth = float(ocean.depth)
        self.k_hi = energetic_wavenumber(ocean)
        self.level_z = np.ascontiguousarray(level_depths(self.k_hi, float(reach), self.depth))
        count = len(self.level_z)
        self._flat = ocean.is_flat or count < 2
        if self._flat:
            self._zero = np.zeros((2, count, 1, 1))
        else:
            # q + i dq/dz of each level in one complex transform: Z_k H + i Z_k' H (both
            # Hermitian, Z depends on |k| only)
            self._kernel = np.stack([decay(ocean.k, z, self.depth)
                                     + 1j * decay_slope(ocean.k, z, self.depth)
                                     for z in self.level_z])
        self._kept: dict = {}
        self._lock = threading.Lock()
        self.computed = 0

    @property
    def count(self) -> int:
        """Levels below the surface (L)."""
        return len(self.level_z) - 1

    def levels(self, frame: int) -> np.ndarray:
        """(2, L + 1, N, N) [q, dq/dz] at frame ``frame`` (t = frame / frame_rate); shared,
        read only."""
        if self._flat:
            return self._zero
        frame = int(frame)
        with self._lock:
            kept = self._kept.get(frame)
            if kept is None:
                kept = self.at_time(frame / self.frame_rate)
                self.computed += 1
                self._kept[frame] = kept
                while len(self._kept) > KEPT_FRAMES:
                    del self._kept[max(self._kept, key=lambda k: abs(k - frame))]
            return kept

    def at_time(self, t: float) -> np.ndarray:
        """(2, L + 1, N, N) [q, dq/dz] at time t: one batched complex inverse FFT of
        (Z_k(z_j) + i Z_k'(z_j)) h(k, t), thesis (2.17) and (2.18)."""
        if self._flat:
            return self._zero
        ocean = self.ocean
        phasor = np.exp(-1j * ocean.omega * float(t))
        spectrum = ocean._a * phasor + ocean._b * np.conj(phasor)        # thesis (2.17)
        z = fft.ifft2(self._kernel * spectrum[None], axes=(1, 2), norm='forward',
                      overwrite_x=True)
        ramp = spectra.ramp(float(t), ocean.ramp_time)[0] if ocean.ramp_time > 0.0 else 1.0
        out = np.empty((2,) + z.shape)
        out[0] = z.real
        out[1] = z.imag
        if ramp != 1.0:                     # ramped regular waves: r(t) q
            out *= ramp
        return out

    def exact_head(self, x, y, z, t: float) -> np.ndarray:
        """The exact mode sum q(x, y, z, t) at points (for tests): sum over every mode."""
        ocean = self.ocean
        x = np.atleast_1d(np.asarray(x, float))
        y = np.atleast_1d(np.asarray(y, float))
        z = np.atleast_1d(np.asarray(z, float))
        w = ocean.omega.ravel()
        spectrum = ocean._a.ravel() * np.exp(-1j * w * t) + ocean._b.ravel() * np.exp(1j * w * t)
        keep = spectrum != 0.0
        spectrum, kx, ky = spectrum[keep], ocean.kx.ravel()[keep], ocean.ky.ravel()[keep]
        k = np.hypot(kx, ky)
        out = np.empty(len(x))
        for p in range(len(x)):
            phase = np.exp(1j * (kx * x[p] + ky * y[p]))
            out[p] = float(np.real(np.sum(spectrum * decay(k, z[p], self.depth) * phase)))
        if ocean.ramp_time > 0.0:
            out *= spectra.ramp(float(t), ocean.ramp_time)[0]
        return out


def decay_slope(k: np.ndarray, z: float, depth: float) -> np.ndarray:
    """dZ_k/dz = k sinh k (z + h) / cosh k h (deep water k e^{k z}), overflow-free."""
    k = np.asarray(k, float)
    if depth > 0.0:
        z = max(z, -depth)
        return (k * np.exp(k * z) * (1.0 - np.exp(-2.0 * k * (z + depth)))
                / (1.0 + np.exp(-2.0 * k * depth)))
    return k * np.exp(k * z)


def hull_reach(vertices: np.ndarray, center_of_mass: np.ndarray) -> float:
    """The deepest a hull point can be below the surface while the hull is wet: twice the
    largest distance of a vertex from the centre of mass (m)."""
    d = np.linalg.norm(np.asarray(vertices, float) - np.asarray(center_of_mass, float), axis=1)
    return 2.0 * float(d.max()) if d.size else 0.0


def describe(levels: PressureLevels) -> str:
    """One line: the levels (for logs and the benchmark)."""
    z = levels.level_z
    return (f'{levels.count} levels, k_hi {levels.k_hi:.3g} rad/m, '
            f'z {", ".join(f"{v:.3g}" for v in z)} m' if len(z) > 1 else 'no levels')


__all__ = ['PressureLevels', 'level_depths', 'decay', 'decay_slope', 'energetic_wavenumber',
           'hull_reach', 'describe', 'LEVEL_RATIO']
