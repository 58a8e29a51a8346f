"""The solver's ocean sampler: cubic Hermite in time between two grids, bilinear and periodic
in space (the grids of :meth:`ship_sim.ocean.surface.OceanSurface.height_and_rate`).

Grid layout: row i along y, column j along x, node (i, j) at ``x = j cell``, ``y = i cell``;
N x N with N a power of two (the periodic wrap is a bit mask).  Heights exclude the sea level.

The building blocks are compiled with ``inline='always'``, so the kernel
(:mod:`ship_sim.dynamics.kernel`) inlines them into its triangle loops, computing the Hermite
weights once per force evaluation (:func:`hermite_weights`) and reusing them for every
sample (:func:`sample_height`); :func:`interpolated_height(s) <interpolated_heights>` and
:func:`bilinear` are the same arithmetic for callers with points.

Time (cubic Hermite through heights and rates at t0 and t1, ``s = (t - t0) / (t1 - t0)``)::

    eta(t) = h00(s) eta0 + (t1 - t0) h10(s) rate0 + h01(s) eta1 + (t1 - t0) h11(s) rate1

Space (bilinear in the cell of (x, y), fractions ax along x, ay along y)::

    eta(x, y) = (1 - ay) ((1 - ax) c00 + ax c01) + ay ((1 - ax) c10 + ax c11)
"""
from __future__ import annotations

import math
from typing import Any

from numba import njit
import numpy as np


@njit(cache=True, inline='always')
def hermite_weights(t0, t1, t):
    """Cubic Hermite weights (h00, dt h10, h01, dt h11) at time t between grids at t0, t1."""
    span = t1 - t0
    s = (t - t0) / span if span != 0.0 else 0.0
    s1 = 1.0 - s
    return ((1.0 + 2.0 * s) * s1 * s1, s * s1 * s1 * span, s * s * (3.0 - 2.0 * s),
            -s * s * s1 * span)


@njit(cache=True, inline='always')
def periodic_cell(mask, inv_cell, x, y):
    """Cell of world (x, y) on the periodic grid: (i0, j0, i1, j1, ax, ay).

    ``mask`` = N - 1 (uint64); the indices are unsigned (no wrap-around checks), ax and ay
    the fractions along x and y.
    """
    u = x * inv_cell
    v = y * inv_cell
    fu = math.floor(u)
    fv = math.floor(v)
    ax = u - fu
    ay = v - fv
    j0 = np.uint64(np.int64(fu)) & mask
    i0 = np.uint64(np.int64(fv)) & mask
    j1 = (j0 + np.uint64(1)) & mask
    i1 = (i0 + np.uint64(1)) & mask
    return i0, j0, i1, j1, ax, ay


@njit(cache=True, inline='always')
def hermite_node(eta0, rate0, eta1, rate1, b00, b10, b01, b11, i, j):
    """Height of node (i, j) at the time of the Hermite weights b00 .. b11."""
    return b00 * eta0[i, j] + b10 * rate0[i, j] + b01 * eta1[i, j] + b11 * rate1[i, j]


@njit(cache=True, inline='always')
def bilinear_mix(ax, ay, c00, c01, c10, c11):
    """Bilinear blend of a cell's corners c_ij (i along y, j along x) at fractions ax, ay."""
    return (1.0 - ay) * ((1.0 - ax) * c00 + ax * c01) + ay * ((1.0 - ax) * c10 + ax * c11)


@njit(cache=True, inline='always')
def sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x, y):
    """Height (m, excluding sea level) at world (x, y) at the time of the weights b00 .. b11."""
    mask = np.uint64(eta0.shape[0] - 1)
    i0, j0, i1, j1, ax, ay = periodic_cell(mask, inv_cell, x, y)
    c00 = hermite_node(eta0, rate0, eta1, rate1, b00, b10, b01, b11, i0, j0)
    c01 = hermite_node(eta0, rate0, eta1, rate1, b00, b10, b01, b11, i0, j1)
    c10 = hermite_node(eta0, rate0, eta1, rate1, b00, b10, b01, b11, i1, j0)
    c11 = hermite_node(eta0, rate0, eta1, rate1, b00, b10, b01, b11, i1, j1)
    return bilinear_mix(ax, ay, c00, c01, c10, c11)


@njit(cache=True, inline='always')
def grid_height(grid, inv_cell, x, y):
    """Height at world (x, y) on one periodic grid (bilinear)."""
    mask = np.uint64(grid.shape[0] - 1)
    i0, j0, i1, j1, ax, ay = periodic_cell(mask, inv_cell, x, y)
    return bilinear_mix(ax, ay, grid[i0, j0], grid[i0, j1], grid[i1, j0], grid[i1, j1])


@njit(cache=True, nogil=True)
def interpolated_height(eta0: np.ndarray, rate0: np.ndarray, eta1: np.ndarray,
                        rate1: np.ndarray, t0: float, t1: float, cell: float, x: float,
                        y: float, t: float) -> float:
    """Surface height (m, excluding sea_level) at world (x, y) and time t in [t0, t1].

    Cubic Hermite in time through (eta0, rate0) at t0 and (eta1, rate1) at t1, bilinear in
    space on the periodic grid of cell size ``cell`` (m).
    """
    b00, b10, b01, b11 = hermite_weights(t0, t1, t)
    return sample_height(eta0, rate0, eta1, rate1, 1.0 / cell, b00, b10, b01, b11, x, y)


@njit(cache=True, nogil=True)
def interpolated_heights(eta0: np.ndarray, rate0: np.ndarray, eta1: np.ndarray,
                         rate1: np.ndarray, t0: float, t1: float, cell: float, x: np.ndarray,
                         y: np.ndarray, t: float, out: np.ndarray) -> np.ndarray:
    """:func:`interpolated_height` at many points, written into ``out`` (no allocation)."""
    b00, b10, b01, b11 = hermite_weights(t0, t1, t)
    inv_cell = 1.0 / cell
    for p in range(x.shape[0]):
        out[p] = sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x[p],
                               y[p])
    return out


@njit(cache=True, nogil=True)
def _grid_heights(grid, inv_cell, x, y, out):
    for p in range(x.shape[0]):
        out[p] = grid_height(grid, inv_cell, x[p], y[p])


def bilinear(grid: np.ndarray, cell: float, x: Any, y: Any) -> Any:
    """Bilinear interpolation of a periodic (N, N) grid (row along y) at ``x``, ``y`` (m).

    ``x`` and ``y`` broadcast against each other; the result has their shape (a float for
    scalars).  N must be a power of two.
    """
    grid = np.ascontiguousarray(grid, dtype=np.float64)
    n = grid.shape[0] if grid.ndim == 2 else 0
    if n == 0 or grid.shape[1] != n or n & (n - 1):
        raise ValueError(f'bilinear expects an N x N grid with N a power of two, got shape '
                         f'{grid.shape}.')
    xb, yb = np.broadcast_arrays(np.asarray(x, dtype=np.float64),
                                 np.asarray(y, dtype=np.float64))
    out = np.empty(xb.shape)
    _grid_heights(grid, 1.0 / float(cell), np.ascontiguousarray(xb).reshape(-1),
                  np.ascontiguousarray(yb).reshape(-1), out.reshape(-1))
    return out if out.ndim else out[()]
