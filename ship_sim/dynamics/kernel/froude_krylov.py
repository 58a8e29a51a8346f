"""Nonlinear Froude-Krylov: the incident wave pressure on the instantaneous wetted surface.

``hydrodynamics.froude_krylov: nonlinear`` (with ``hydrodynamics.model: linear``) replaces the
still-water mesh integral by the integral of the undisturbed (incident) pressure of linear wave
theory over the hull below the incident surface eta (WEC-Sim's "nonlinear buoyancy and
Froude-Krylov excitation"; Lawson et al., OMAE 2014)::

    p = rho g (-z + q(x, y, z_s)),   q = sum_k a_k Z_k(z_s) cos(phase_k),
    Z_k = cosh k (z_s + h) / cosh k h   (deep water: e^{k z_s}),

z measured from ``ocean.sea_level``.  Wheeler stretching (Wheeler 1970) evaluates the decay at
``z_s = (z - eta) h / (h + eta)`` (deep water ``z - eta``): the wet column ``-h <= z <= eta``
maps onto ``-h <= z_s <= 0``, so nothing is evaluated above the mean level and p = 0 on the
incident surface itself, in crests and troughs alike (the dynamic free-surface condition).
The wave excitation then holds only the diffraction part of X (the linear FK part is this
integral).

The sea holds thousands of modes, so q is never summed per triangle: q and dq/dz on a few
depth levels z_j (:mod:`ship_sim.ocean.pressure`, one inverse FFT each, as for eta) are
sampled bilinearly in x, y, linearly in time between the frame's two ends, and q is
interpolated by cubic Hermite in z_s between two levels; at z_s = 0 q is the kernel's own eta
sample.  Each triangle is clipped at the
incident waterline (its corners' heights above the surface, as ``hydrostatics.waterline:
corners``), the pressure head taken linear between the wet corners and zero where the
waterline cuts the edges (p = 0 on the surface), and integrated exactly over the pieces
(:func:`ship_sim.dynamics.kernel.forces._piece`).  In still water it is exactly the clipped
hydrostatic load.
"""
from __future__ import annotations

from numba import njit
import numpy as np

from ship_sim.dynamics.kernel.forces import (_corners, _piece, _to_world, active_rows,
                                             report_load)
from ship_sim.dynamics.kernel.rigid import state_matrix
from ship_sim.dynamics.kernel.window import grid_bound, hermite_basis
from ship_sim.dynamics.layout import (L_FORCE, L_TORQUE, LOAD_SIZE, P_CELL, P_DENSITY,
                                      P_GRAVITY, P_GRID_T0, P_GRID_T1, P_SEA_LEVEL,
                                      P_WAVE_DEPTH, S_POS, S_TIME, T_AREA, T_KEY_LOWEST, T_N,
                                      T_R, T_RADIUS)
from ship_sim.ocean.sampler import (bilinear_mix, hermite_weights, periodic_cell,
                                    sample_height)

#: The triangle sum's LLVM flags (as the hydrostatic sums: reassociation and contraction).
_SUM_FASTMATH = {'reassoc', 'contract'}


@njit(cache=True, inline='always')
def stretched_depth(zr, eta, depth):
    """Wheeler's stretched depth z_s = (z - eta) h / (h + eta); deep water (h = 0): z - eta."""
    if depth > 0.0:
        return (zr - eta) * depth / (depth + eta)
    return zr - eta


@njit(cache=True, inline='always')
def _level_sample(levels0, levels1, field, m, s, inv_cell, x, y):
    """Field (0: q, 1: dq/dz) of level m at (x, y): bilinear, linear in time (s in [0, 1])."""
    mask = np.uint64(levels0.shape[2] - 1)
    i0, j0, i1, j1, ax, ay = periodic_cell(mask, inv_cell, x, y)
    a = levels0[field, m]
    b = levels1[field, m]
    r = 1.0 - s
    return bilinear_mix(ax, ay, r * a[i0, j0] + s * b[i0, j0], r * a[i0, j1] + s * b[i0, j1],
                        r * a[i1, j0] + s * b[i1, j0], r * a[i1, j1] + s * b[i1, j1])


@njit(cache=True, inline='always')
def dynamic_head(levels0, levels1, level_z, s, inv_cell, x, y, zs, surface):
    """q(x, y, z_s) (m): cubic Hermite in z_s between two depth levels (q and dq/dz at both),
    ``surface`` (eta, the kernel's own sample) as q at z_s = 0.

    ``level_z`` (L + 1,) descending from level_z[0] = 0; ``levels0``/``levels1`` (2, L + 1,
    N, N) [q, dq/dz] at the frame's start and end, blended linearly at s.  Below the deepest
    level its q is held.
    """
    n = level_z.shape[0]
    if zs >= 0.0 or n < 2:
        return surface
    j = 1
    while j < n - 1 and zs < level_z[j]:
        j += 1
    lower = _level_sample(levels0, levels1, 0, j, s, inv_cell, x, y)
    if zs <= level_z[j]:
        return lower                                    # below the deepest level
    upper = surface if j == 1 else _level_sample(levels0, levels1, 0, j - 1, s, inv_cell, x,
                                                 y)
    slope_lower = _level_sample(levels0, levels1, 1, j, s, inv_cell, x, y)
    slope_upper = _level_sample(levels0, levels1, 1, j - 1, s, inv_cell, x, y)
    # cubic Hermite in z between (z_j: lower) and (z_{j-1}: upper)
    h00, h10, h01, h11 = hermite_weights(level_z[j], level_z[j - 1], zs)
    return h00 * lower + h10 * slope_lower + h01 * upper + h11 * slope_upper


@njit(cache=True, inline='always')
def _cut(acc, area, nx, ny, nz, count, w0, w1, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z,
         g0, g1, g2, h0, h1, h2):
    """The wet part of a triangle the incident waterline cuts: corners u_i at heights g_i
    below the surface (the cut: g = 0 on the edges) and pressure heads h_i (0 at the cut)."""
    odd = 0
    if count == 1:
        odd = 0 if w0 else (1 if w1 else 2)
    else:
        odd = 0 if not w0 else (1 if not w1 else 2)
    if odd == 1:
        u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z = (
            u1x, u1y, u1z, u2x, u2y, u2z, u0x, u0y, u0z)
        g0, g1, g2 = g1, g2, g0
        h0, h1, h2 = h1, h2, h0
    elif odd == 2:
        u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z = (
            u2x, u2y, u2z, u0x, u0y, u0z, u1x, u1y, u1z)
        g0, g1, g2 = g2, g0, g1
        h0, h1, h2 = h2, h0, h1
    t1 = g0 / (g0 - g1)
    t2 = g0 / (g0 - g2)
    p1x = u0x + t1 * (u1x - u0x)
    p1y = u0y + t1 * (u1y - u0y)
    p1z = u0z + t1 * (u1z - u0z)
    p2x = u0x + t2 * (u2x - u0x)
    p2y = u0y + t2 * (u2y - u0y)
    p2z = u0z + t2 * (u2z - u0z)
    if count == 1:
        _piece(acc, t1 * t2 * area, u0x, u0y, u0z, p1x, p1y, p1z, p2x, p2y, p2z,
               h0, 0.0, 0.0, nx, ny, nz)
    else:
        _piece(acc, (1.0 - t1) * area, p1x, p1y, p1z, u1x, u1y, u1z, u2x, u2y, u2z,
               0.0, h1, h2, nx, ny, nz)
        _piece(acc, t1 * (1.0 - t2) * area, p1x, p1y, p1z, u2x, u2y, u2z,
               p2x, p2y, p2z, 0.0, h2, 0.0, nx, ny, nz)


@njit(cache=True, inline='always')
def _corner_head(levels0, levels1, level_z, sea, depth, s, inv_cell, x, y, z, eta):
    """Pressure head p / (rho g) = -z + q(x, y, z_s) at a wet corner (z from sea level)."""
    zr = z - sea
    zs = stretched_depth(zr, eta, depth)
    return -zr + dynamic_head(levels0, levels1, level_z, s, inv_cell, x, y, zs, eta)


@njit(cache=True, fastmath=_SUM_FASTMATH)
def froude_krylov_body(tri, verts, rot, px, py, pz, t, params, eta0, rate0, eta1, rate1,
                       levels0, levels1, level_z, zmax, acc):
    """Incident-pressure load at pose (rot, p) and time t, principal body frame, into acc
    (:data:`ship_sim.dynamics.layout.LOAD`, as :func:`~ship_sim.dynamics.kernel.forces.
    hydrostatic_body` writes it); ``zmax`` bounds the surface (incl. sea level)."""
    for i in range(LOAD_SIZE):
        acc[i] = 0.0
    sea = params[P_SEA_LEVEL]
    depth = params[P_WAVE_DEPTH]
    b00, b10, b01, b11 = hermite_basis(params, t)
    span = params[P_GRID_T1] - params[P_GRID_T0]
    s = (t - params[P_GRID_T0]) / span if span != 0.0 else 0.0     # the levels: linear in t
    inv_cell = 1.0 / params[P_CELL]
    pose = (rot[0, 0], rot[0, 1], rot[0, 2], rot[1, 0], rot[1, 1], rot[1, 2],
            rot[2, 0], rot[2, 1], rot[2, 2], px, py, pz)
    n_tri = active_rows(tri, rot, pz, zmax, params, T_KEY_LOWEST)
    for a in range(n_tri):
        x, y, z = _to_world(pose, tri[a, T_R], tri[a, T_R + 1], tri[a, T_R + 2])
        if z - tri[a, T_RADIUS] >= zmax:
            continue                # certainly dry: its lowest point is above every wave
        u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z = _corners(verts, a)
        x0, y0, z0 = _to_world(pose, u0x, u0y, u0z)
        x1, y1, z1 = _to_world(pose, u1x, u1y, u1z)
        x2, y2, z2 = _to_world(pose, u2x, u2y, u2z)
        e0 = sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x0, y0)
        e1 = sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x1, y1)
        e2 = sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x2, y2)
        g0 = sea + e0 - z0          # depth below the incident surface (negative: dry)
        g1 = sea + e1 - z1
        g2 = sea + e2 - z2
        w0 = g0 > 0.0
        w1 = g1 > 0.0
        w2 = g2 > 0.0
        count = int(w0) + int(w1) + int(w2)
        if count == 0:
            continue
        h0 = _corner_head(levels0, levels1, level_z, sea, depth, s, inv_cell, x0, y0, z0,
                          e0) if w0 else 0.0
        h1 = _corner_head(levels0, levels1, level_z, sea, depth, s, inv_cell, x1, y1, z1,
                          e1) if w1 else 0.0
        h2 = _corner_head(levels0, levels1, level_z, sea, depth, s, inv_cell, x2, y2, z2,
                          e2) if w2 else 0.0
        area = tri[a, T_AREA]
        nx = tri[a, T_N]
        ny = tri[a, T_N + 1]
        nz = tri[a, T_N + 2]
        if count == 3:
            _piece(acc, area, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z, h0, h1, h2,
                   nx, ny, nz)
        else:
            _cut(acc, area, nx, ny, nz, count, w0, w1, u0x, u0y, u0z, u1x, u1y, u1z,
                 u2x, u2y, u2z, g0, g1, g2, h0, h1, h2)
    rho_g = params[P_DENSITY] * params[P_GRAVITY]
    for i in range(3):
        acc[L_FORCE + i] *= -rho_g
        acc[L_TORQUE + i] *= -rho_g


@njit(cache=True)
def frame_top(params, eta0, rate0, eta1, rate1):
    """Bound on the incident surface (incl. sea level) over the frame: max eta + 4/27 dt
    (max |rate0| + max |rate1|) (the Hermite basis h10, h11 is bounded by 4/27 on [0, 1])."""
    top0, fast0 = grid_bound(eta0, rate0)
    top1, fast1 = grid_bound(eta1, rate1)
    span = abs(params[P_GRID_T1] - params[P_GRID_T0])
    top = max(top0, top1) + 4.0 / 27.0 * span * (fast0 + fast1)
    return params[P_SEA_LEVEL] + top + 1e-9 * (1.0 + abs(top))


@njit(cache=True, inline='always')
def evaluate(state, tri, verts, params, eta0, rate0, eta1, rate1, levels0, levels1, level_z,
             zmax, rot, acc):
    """Incident-pressure load (body frame, into acc) at the state's pose and time; fills rot."""
    state_matrix(state, rot)
    froude_krylov_body(tri, verts, rot, state[S_POS], state[S_POS + 1], state[S_POS + 2],
                       state[S_TIME], params, eta0, rate0, eta1, rate1, levels0, levels1,
                       level_z, zmax, acc)


@njit(cache=True, nogil=True)
def froude_krylov_world(state, tri, verts, params, eta0, rate0, eta1, rate1, levels0, levels1,
                        level_z, out):
    """Force and torque about the COM (world) and wetted area at the state's pose and time."""
    rot = np.empty((3, 3))
    acc = np.empty(LOAD_SIZE)
    zmax = frame_top(params, eta0, rate0, eta1, rate1)
    evaluate(state, tri, verts, params, eta0, rate0, eta1, rate1, levels0, levels1, level_z,
             zmax, rot, acc)
    report_load(rot, acc, out)
