"""The ocean's grids frame by frame: what the solver reads, computed once per frame.

:class:`FrameGrids` gives the heights and rates (thesis 2.17, 2.18) at frame ``k`` of a fixed
frame rate, ``t = k / frame_rate``, for every simulation that shares one
:class:`~ship_sim.ocean.surface.OceanSurface` (:meth:`OceanSurface.frame_grids
<ship_sim.ocean.surface.OceanSurface.frame_grids>`): the last few frames are kept, so ships
in lock step compute the ocean once per frame between them.

``ocean.precision`` chooses the arithmetic:

- ``float64``: :meth:`~ship_sim.ocean.surface.OceanSurface.height_and_rate` at ``t``, exact
  phases ``e^{-i w t}`` and a complex128 transform (bit for bit the thesis' grids);
- ``float32``: each mode's phasor is advanced by recurrence, ``e_k = e_{k-1} r`` with the
  fixed per-frame rotation ``r = e^{-i w / frame_rate}`` (complex128, no sine or cosine per
  frame), re-anchored from the exact phase at every frame index divisible by
  :data:`ANCHOR_FRAMES`, and the spectrum goes through a complex64 transform.  The phasor of
  frame k depends on k alone (the chain from its anchor), never on which frames were asked
  before, so the sea is bit-identical across processes and after a restore.

A choppy surface (``ocean.choppiness`` > 0) always takes the float64 path.
"""
from __future__ import annotations

import math
import threading
from typing import Any

from numba import njit
import numpy as np
from scipy import fft

#: The phasors are recomputed from the exact phase at frames k with k % ANCHOR_FRAMES == 0.
ANCHOR_FRAMES = 64
#: Frames kept for the simulations sharing the ocean (ships may be a frame or two apart).
KEPT_FRAMES = 4


@njit(cache=True)
def exact_phasors(omega: np.ndarray, t: float, real: np.ndarray, imag: np.ndarray) -> None:
    """Phasors ``e^{-i omega t}`` from the exact phase (the anchor): real and imaginary part."""
    rows, cols = omega.shape
    for i in range(rows):
        for j in range(cols):
            phase = omega[i, j] * t
            real[i, j] = math.cos(phase)
            imag[i, j] = -math.sin(phase)


@njit(cache=True)
def advance_spectrum(real, imag, rot_real, rot_imag, frames, mix, out):
    """Advance each phasor ``frames`` times by its rotation (e_k = e_{k-1} r), then write
    ``H + i dH/dt`` of thesis (2.17) into ``out`` (N, N complex64).

    With ``plus`` = h0(k) (1 + w) and ``minus`` = conj(h0(-k)) (1 - w)
    (``_height_plus_i_rate`` in :mod:`ship_sim.ocean.surface`), ``H + i dH/dt = plus e +
    minus conj(e)``; ``mix`` holds its real coefficients (4, N, N): Re = mix0 Re e + mix1
    Im e, Im = mix2 Re e + mix3 Im e.  Real arithmetic, one pass over the modes.
    """
    rows, cols = real.shape
    for i in range(rows):
        for j in range(cols):
            er = real[i, j]
            ei = imag[i, j]
            rr = rot_real[i, j]
            ri = rot_imag[i, j]
            for _ in range(frames):
                er, ei = er * rr - ei * ri, er * ri + ei * rr
            real[i, j] = er
            imag[i, j] = ei
            out[i, j] = complex(mix[0, i, j] * er + mix[1, i, j] * ei,
                                mix[2, i, j] * er + mix[3, i, j] * ei)


@njit(cache=True)
def split_complex(z, eta, rate):
    """Real part into eta, imaginary part into rate (float64), in one pass."""
    rows, cols = z.shape
    for i in range(rows):
        for j in range(cols):
            v = z[i, j]
            eta[i, j] = v.real
            rate[i, j] = v.imag


class FrameGrids:
    """Grids (eta, d eta/dt), float64 (N, N), excluding sea level, at frame k of one ocean.

    Attributes
    ----------
    frame_rate : float
        Frames per second; frame k is at ``k / frame_rate`` s.
    precision : str
        ``ocean.precision`` of the surface: 'float32' (recurrence) or 'float64' (exact).
    computed : int
        Frames computed so far (a frame asked again while kept is not recomputed).
    """

    def __init__(self, ocean: Any, frame_rate: float) -> None:
        self.ocean = ocean
        self.frame_rate = float(frame_rate)
        self.precision = str(ocean.config['ocean.precision'])
        self.computed = 0
        self._kept: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._lock = threading.Lock()
        self._recurrence = (self.precision == 'float32' and not ocean.is_flat
                            and ocean.choppiness == 0.0)
        if self._recurrence:
            w = ocean.omega
            self._omega = np.ascontiguousarray(w)
            rotation = np.exp(-1j * self._omega / self.frame_rate)
            self._rot_real = np.ascontiguousarray(rotation.real)
            self._rot_imag = np.ascontiguousarray(rotation.imag)
            plus = ocean._a * (1.0 + w)
            minus = ocean._b * (1.0 - w)
            self._mix = np.ascontiguousarray(np.stack([
                plus.real + minus.real, minus.imag - plus.imag,
                plus.imag + minus.imag, plus.real - minus.real]))
            self._real = np.empty(self._omega.shape)
            self._imag = np.empty(self._omega.shape)
            self._spectrum = np.empty(w.shape, dtype=np.complex64)
            self._phasor_frame = -1            # frame the phasors hold (-1: none)

    def grids(self, frame: int) -> tuple[np.ndarray, np.ndarray]:
        """(eta, rate) at frame ``frame`` (an integer >= 0), computed at most once while kept.

        The arrays are shared between the callers: read them, never write them.
        """
        frame = int(frame)
        with self._lock:
            kept = self._kept.get(frame)
            if kept is None:
                kept = self._compute(frame)
                self.computed += 1
                self._kept[frame] = kept
                while len(self._kept) > KEPT_FRAMES:
                    del self._kept[_farthest(self._kept, frame)]
            return kept

    def _compute(self, frame: int) -> tuple[np.ndarray, np.ndarray]:
        ocean = self.ocean
        if ocean.is_flat:
            zero = np.zeros((1, 1))
            return zero, zero
        if not self._recurrence:
            eta, rate = ocean.height_and_rate(frame / self.frame_rate)
            return (np.ascontiguousarray(eta, dtype=np.float64),
                    np.ascontiguousarray(rate, dtype=np.float64))
        steps = self._phasors_from(frame)
        advance_spectrum(self._real, self._imag, self._rot_real, self._rot_imag, steps,
                         self._mix, self._spectrum)
        n = ocean.grid_size
        z = fft.ifft2(self._spectrum, norm='forward', overwrite_x=True)      # complex64 (2.18)
        eta = np.empty((n, n))
        rate = np.empty((n, n))
        split_complex(z, eta, rate)
        return eta, rate

    def _phasors_from(self, frame: int) -> int:
        """Frames to advance the held phasors to reach ``frame``: from the frame they hold when
        it lies between the anchor and ``frame``, else from the anchor, set exactly here."""
        anchor = frame - frame % ANCHOR_FRAMES
        held = self._phasor_frame
        self._phasor_frame = frame
        if anchor <= held <= frame:
            return frame - held
        exact_phasors(self._omega, anchor / self.frame_rate, self._real, self._imag)
        return frame - anchor


def _farthest(kept: dict, frame: int) -> int:
    """The kept frame farthest from ``frame`` (dropped first)."""
    return max(kept, key=lambda k: abs(k - frame))
