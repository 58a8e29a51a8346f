"""The ocean under the hull: the frame's window of grid nodes and the surface height there.

Per frame (:func:`setup_window`) the kernel picks the grid nodes under the hull's rotated
bounding box plus a margin for the frame's motion, and bounds the surface there over the
frame.  Per force evaluation (:func:`fill_window`) those nodes are time-interpolated once
(Hermite, :mod:`ship_sim.ocean.sampler`), so a sample inside the window is one bilinear blend
of four window values; a sample outside falls back to the periodic grid directly (the window
only has to be right most of the time, never for correctness).  The window's bookkeeping is
the :data:`ship_sim.dynamics.layout.WINDOW` vector ``winfo``.
"""
from __future__ import annotations

import math

from numba import njit
import numpy as np

from ship_sim.dynamics.kernel.rigid import state_matrix
from ship_sim.dynamics.layout import (M_FLAT, P_BOX_CENTER, P_BOX_HALF, P_CELL, P_GRID_T0,
                                      P_GRID_T1, P_SEA_LEVEL, P_ZMAX, S_POS, S_VEL, W_I0, W_J0,
                                      W_NX, W_NY, W_USE, W_ZMAX, W_ZMAX_FRAME, W_ZMIN)
from ship_sim.ocean.sampler import bilinear_mix, hermite_node, hermite_weights, sample_height

#: Use the window when its nodes are fewer than this many times the samples per evaluation.
WINDOW_NODES_PER_SAMPLE = 2.0


@njit(cache=True, inline='always')
def hermite_basis(params, t):
    """Cubic Hermite weights (h00, dt h10, h01, dt h11) at time t between the frame's grids."""
    return hermite_weights(params[P_GRID_T0], params[P_GRID_T1], t)


@njit(cache=True, inline='always')
def box_extent(rot, params, k, centre):
    """World axis k (0: x, 1: y) of the hull's rotated bounding box: (centre, half width).

    ``centre`` is the COM coordinate; the box is stored in the principal frame.
    """
    half = 0.0
    for m in range(3):
        centre += rot[k, m] * params[P_BOX_CENTER + m]
        half += abs(rot[k, m]) * params[P_BOX_HALF + m]
    return centre, half


@njit(cache=True, inline='always')
def _window_top(winfo, eta0, rate0, eta1, rate1, span):
    """Surface bound inside the window over the frame: max(eta0, eta1) + 4/27 dt (|rate0| +
    |rate1|) (the Hermite basis h10, h11 is bounded by 4/27 on [0, 1])."""
    mask = eta0.shape[0] - 1
    j0 = np.int64(winfo[W_J0])
    i0 = np.int64(winfo[W_I0])
    top = -np.inf
    hb = 4.0 / 27.0 * abs(span)
    for i in range(np.int64(winfo[W_NY])):
        gi = (i0 + i) & mask
        for j in range(np.int64(winfo[W_NX])):
            gj = (j0 + j) & mask
            value = max(eta0[gi, gj], eta1[gi, gj]) + hb * (abs(rate0[gi, gj])
                                                            + abs(rate1[gi, gj]))
            top = max(top, value)
    return top


@njit(cache=True)
def setup_window(state, params, modes, n_samples, eta0, rate0, eta1, rate1, rot, winfo):
    """Choose the frame's window around the hull; return its node count (0 when flat).

    The hull's principal-frame bounding box, rotated, plus a margin for the frame's motion.
    Also bounds the surface height inside the window over the frame (:func:`_window_top`).
    Returns -1 when the window would not pay (more nodes than WINDOW_NODES_PER_SAMPLE x the
    samples of an evaluation).
    """
    winfo[W_USE] = 0.0
    if modes[M_FLAT] != 0:
        winfo[W_NX] = 0.0
        winfo[W_NY] = 0.0
        winfo[W_ZMAX_FRAME] = params[P_SEA_LEVEL]
        winfo[W_ZMAX] = params[P_SEA_LEVEL]
        winfo[W_ZMIN] = params[P_SEA_LEVEL]          # flat: the surface is the sea level
        return 0
    state_matrix(state, rot)
    cell = params[P_CELL]
    span = params[P_GRID_T1] - params[P_GRID_T0]
    speed = math.sqrt(state[S_VEL] ** 2 + state[S_VEL + 1] ** 2 + state[S_VEL + 2] ** 2)
    margin = 2.0 * cell + 1.5 * speed * abs(span)
    lo = np.empty(2)
    hi = np.empty(2)
    for k in range(2):
        centre, half = box_extent(rot, params, k, state[S_POS + k])
        lo[k] = math.floor((centre - half - margin) / cell)
        hi[k] = math.floor((centre + half + margin) / cell) + 1.0
    n = eta0.shape[0]
    if not (math.isfinite(lo[0]) and math.isfinite(lo[1]) and math.isfinite(hi[0])
            and math.isfinite(hi[1]) and abs(lo[0]) < 1e15 and abs(lo[1]) < 1e15):
        lo[0] = 0.0                                         # a blown-up state: no window
        lo[1] = 0.0
        hi[0] = -1.0
        hi[1] = -1.0
    nx = max(min(hi[0] - lo[0] + 1.0, 4.0 * n), 0.0)
    ny = max(min(hi[1] - lo[1] + 1.0, 4.0 * n), 0.0)
    winfo[W_J0] = lo[0]
    winfo[W_I0] = lo[1]
    winfo[W_NX] = nx
    winfo[W_NY] = ny
    top = _window_top(winfo, eta0, rate0, eta1, rate1, span)
    nodes = nx * ny
    if nodes > 0:
        winfo[W_ZMAX_FRAME] = params[P_SEA_LEVEL] + top + 1e-9 * (1.0 + abs(top))
    else:
        winfo[W_ZMAX_FRAME] = params[P_ZMAX]
    winfo[W_ZMAX] = winfo[W_ZMAX_FRAME]
    winfo[W_ZMIN] = -np.inf                           # until a fill
    return np.int64(nodes) if 0 < nodes <= WINDOW_NODES_PER_SAMPLE * n_samples else -1


@njit(cache=True)
def fill_window(win, winfo, params, eta0, rate0, eta1, rate1, t):
    """Time-interpolate the window's nodes at t (Hermite) and bound the surface inside it."""
    b00, b10, b01, b11 = hermite_basis(params, t)
    mask = eta0.shape[0] - 1
    j0 = np.int64(winfo[W_J0])
    i0 = np.int64(winfo[W_I0])
    top = -np.inf
    bottom = np.inf
    for i in range(np.int64(winfo[W_NY])):
        gi = (i0 + i) & mask
        for j in range(np.int64(winfo[W_NX])):
            gj = (j0 + j) & mask
            value = hermite_node(eta0, rate0, eta1, rate1, b00, b10, b01, b11, gi, gj)
            win[i, j] = value
            top = max(top, value)
            bottom = min(bottom, value)
    winfo[W_USE] = 1.0
    winfo[W_ZMAX] = params[P_SEA_LEVEL] + top + 1e-9 * (1.0 + abs(top))
    winfo[W_ZMIN] = params[P_SEA_LEVEL] + bottom - 1e-9 * (1.0 + abs(bottom))


@njit(cache=True, inline='always')
def window_height(win, u, v):
    """Bilinear height in the filled window at window coordinates u, v >= 0 (cells)."""
    j = np.uint64(np.int64(u))        # u >= 0 here: plain truncation
    i = np.uint64(np.int64(v))
    ax = u - np.float64(j)
    ay = v - np.float64(i)
    one = np.uint64(1)
    return bilinear_mix(ax, ay, win[i, j], win[i, j + one], win[i + one, j],
                        win[i + one, j + one])


@njit(cache=True, inline='always')
def surface_height(win, view, eta0, rate0, eta1, rate1, basis, x, y):
    """Height (excluding sea level) at (x, y): from the window when inside, else the grid.

    ``view`` = (use the window, its first column j0 and row i0, its columns - 1 and rows - 1,
    1 / cell); ``basis``: the Hermite weights at the evaluation's time.
    """
    use, j0, i0, nxm1, nym1, inv_cell = view
    b00, b10, b01, b11 = basis
    u = x * inv_cell - j0
    v = y * inv_cell - i0
    if use & (u >= 0.0) & (v >= 0.0) & (u < nxm1) & (v < nym1):
        return window_height(win, u, v)
    return sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x, y)


@njit(cache=True, inline='always')
def hull_in_window(rot, px, py, params, winfo):
    """True when the hull's rotated bounding box lies inside the window (all samples too)."""
    inv_cell = 1.0 / params[P_CELL]
    for k in range(2):
        centre, half = box_extent(rot, params, k, px if k == 0 else py)
        origin = winfo[W_J0] if k == 0 else winfo[W_I0]
        last = (winfo[W_NX] if k == 0 else winfo[W_NY]) - 1.0
        # written so that a non-finite pose answers False (never index the window with NaN)
        if not ((centre - half) * inv_cell - origin >= 0.0
                and (centre + half) * inv_cell - origin < last):
            return False
    return True


@njit(cache=True)
def grid_bound(eta, rate):
    """(max eta, max |rate|) of an ocean grid pair: for the dry-triangle bound."""
    top = -np.inf
    fastest = 0.0
    n0, n1 = eta.shape
    for i in range(n0):
        for j in range(n1):
            if eta[i, j] > top:
                top = eta[i, j]
            r = abs(rate[i, j])
            if r > fastest:
                fastest = r
    return top, fastest
