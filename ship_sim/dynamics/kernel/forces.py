"""Hydrostatic pressure load over the triangle table, in the principal body frame.

Methods: ``centroid`` (thesis 2.19: ``F_a = -rho g d A n`` on a wet centroid, torque
``r x F_a``) and ``clipped`` (waterline clipping, exact per-piece moments
``int x d dA = A/12 (sum x_i d_i + 9 x_c d_c)``), both accumulated in the body frame and
rotated once per evaluation.  ``clipped`` has two waterlines (``hydrostatics.waterline``):
``corners`` samples the surface at every corner of every triangle that may be wet and clips
each; ``level`` samples it once per triangle, level across it, and clips only the triangles
that plane crosses (the fully wet ones have closed forms), at about the centroid rule's cost.

Speed: the ocean is sampled with the per-evaluation Hermite basis; the grid nodes under the
hull (the frame's window, :mod:`ship_sim.dynamics.kernel.window`) are time-interpolated once
per evaluation and bound the surface there; the triangle table is sorted by height along the
model z axis, so a binary search (:func:`active_rows`, tilt-safe) drops the rows that cannot
be wet, and the remaining dry ones are skipped before sampling.

The triangle sums are compiled with reassociation and fused multiply-add allowed
(``_SUM_FASTMATH``); the per-triangle steps are ``inline='always'`` functions, so they are
compiled as part of :func:`hydrostatic_body` with its flags.

``solver.precision: float32``: the same load summed in float32, two phases per block of
triangles (:func:`single_body`, :func:`evaluate_at_precision`; the section at the end).
"""
from __future__ import annotations

import math

from numba import njit
import numpy as np

from ship_sim.dynamics.kernel.rigid import state_matrix
from ship_sim.dynamics.kernel.window import (fill_window, hermite_basis, hull_in_window,
                                             setup_window, surface_height, window_height)
from ship_sim.dynamics.layout import (B_AM, B_AN, B_AREA, B_EDGE, B_N, B_R, BAND_ROWS, F_AM, F_AN,
                                      F_AREA, F_EDGE, F_N, F_R, HYDRO_CENTROID, HYDRO_CLIPPED,
                                      HYDRO_LEVEL, L_FORCE, L_TORQUE, L_WET_AREA, LOAD_SIZE,
                                      M_FLAT, M_HYDRO, M_PRECISION, O_FORCE, O_TORQUE, O_WET_AREA,
                                      P_CELL, P_DENSITY, P_GRAVITY, P_REACH, P_SEA_LEVEL, P_UP,
                                      P_ZMAX, PRECISION_FLOAT32, S_POS, S_TIME, SINGLE_ROWS, T_AM,
                                      T_AN, T_AREA, T_KEY_CENTROID, T_KEY_LOWEST, T_N, T_R,
                                      T_RADIUS, V_AM_R_SUM, V_AM_SUM, V_AN_R_SUM, V_AN_SUM,
                                      V_AREA_SUM, V_CORNER0, V_CORNER1, V_CORNER2, V_LEVEL_MOMENT,
                                      V_LEVEL_MOMENT_SUM, V_RADIUS_PREFIX, W_I0, W_J0, W_NX, W_NY,
                                      W_USE, W_ZMAX, W_ZMIN, WIN_INFO_SIZE)
from ship_sim.geometry.rotation import rotate

#: LLVM flags for the triangle sums: reassociation and fused multiply-add only (no
#: 'no-NaN/no-inf' assumptions, so a blown-up state is still handled safely).
_SUM_FASTMATH = {'reassoc', 'contract'}


@njit(cache=True, inline='always')
def active_rows(tri, rot, pz, zmax, params, column):
    """Rows [0, n) that can be wet; every later row is certainly above ``zmax``.

    The table is sorted by height along the model z axis (``column`` holds a non-decreasing
    lower bound of each row's lowest point).  A point at height ``z_m`` along that axis and
    horizontal distance ``rho <= P_REACH`` from it is at world height ``>= p_z + z_m cos(tilt)
    - rho sin(tilt)``; a binary search finds the first row above the cut.
    """
    n = tri.shape[0]
    up = (rot[2, 0] * params[P_UP] + rot[2, 1] * params[P_UP + 1]
          + rot[2, 2] * params[P_UP + 2])                   # cos(tilt)
    if up <= 1e-3:
        return n                                            # capsized: no cut
    tilt = math.sqrt(max(0.0, 1.0 - up * up))
    cut = (zmax - pz + tilt * params[P_REACH]) / up
    cut += 1e-9 * (1.0 + abs(cut))
    lo = 0
    hi = n
    while lo < hi:
        mid = (lo + hi) // 2
        if tri[mid, column] > cut:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True, inline='always')
def _to_world(pose, rx, ry, rz):
    """World position p + R r of body offset r; pose = (R row by row, p)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = pose
    return (px + r00 * rx + r01 * ry + r02 * rz,
            py + r10 * rx + r11 * ry + r12 * rz,
            pz + r20 * rx + r21 * ry + r22 * rz)


@njit(cache=True, inline='always')
def _corners(verts, a):
    """Row a's three corners (principal frame, relative to the COM): 9 coordinates."""
    return (verts[a, V_CORNER0], verts[a, V_CORNER0 + 1], verts[a, V_CORNER0 + 2],
            verts[a, V_CORNER1], verts[a, V_CORNER1 + 1], verts[a, V_CORNER1 + 2],
            verts[a, V_CORNER2], verts[a, V_CORNER2 + 1], verts[a, V_CORNER2 + 2])


# --- centroid rule (thesis 2.19) ------------------------------------------------------------

@njit(cache=True, inline='always')
def _add_centroid(tri, a, d, fx, fy, fz, mx, my, mz, wet):
    """Add row a at centroid depth d: wet area, d A n and d A (r x n) when d > 0.

    Branch-free: a mispredicted branch on d would wait for the ocean sample; max(d, 0) lets
    the samples of several triangles overlap.
    """
    wet += tri[a, T_AREA] if d > 0.0 else 0.0
    d = max(d, 0.0)
    return (fx + d * tri[a, T_AN], fy + d * tri[a, T_AN + 1], fz + d * tri[a, T_AN + 2],
            mx + d * tri[a, T_AM], my + d * tri[a, T_AM + 1], mz + d * tri[a, T_AM + 2], wet)


@njit(cache=True, inline='always')
def _centroid_sums(acc, tri, n_tri, pose, sea, zmax_in, zmax_out, flat, whole_in_window, win,
                   view, eta0, rate0, eta1, rate1, basis):
    """The centroid rule over rows [0, n_tri) into acc (body frame, before -rho g).

    ``whole_in_window`` (a constant at each call): the hull lies inside the filled window, so
    every centroid is sampled there and the window's bound holds for all of them.
    """
    _, j0, i0, nxm1, nym1, inv_cell = view
    fx = 0.0
    fy = 0.0
    fz = 0.0
    mx = 0.0
    my = 0.0
    mz = 0.0
    wet = 0.0
    for a in range(n_tri):
        x, y, z = _to_world(pose, tri[a, T_R], tri[a, T_R + 1], tri[a, T_R + 2])
        if whole_in_window:
            if z >= zmax_in:
                continue
            d = sea - z + window_height(win, x * inv_cell - j0, y * inv_cell - i0)
        else:
            u = x * inv_cell - j0
            v = y * inv_cell - i0
            inside = (u >= 0.0) & (v >= 0.0) & (u < nxm1) & (v < nym1)
            if z >= (zmax_in if inside else zmax_out):
                continue            # certainly dry: above every wave it can meet
            d = sea - z
            if not flat:
                d += surface_height(win, view, eta0, rate0, eta1, rate1, basis, x, y)
        fx, fy, fz, mx, my, mz, wet = _add_centroid(tri, a, d, fx, fy, fz, mx, my, mz, wet)
    acc[L_FORCE] = fx
    acc[L_FORCE + 1] = fy
    acc[L_FORCE + 2] = fz
    acc[L_TORQUE] = mx
    acc[L_TORQUE + 1] = my
    acc[L_TORQUE + 2] = mz
    acc[L_WET_AREA] = wet


# --- waterline clipping ---------------------------------------------------------------------

@njit(cache=True)
def _piece(acc, area, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z, d0, d1, d2, nx, ny, nz):
    """Add one wet piece: int d n dA and (int u d dA) x n, body frame (rho g applied later)."""
    dc = (d0 + d1 + d2) / 3.0
    w = area * dc
    acc[L_FORCE] += w * nx
    acc[L_FORCE + 1] += w * ny
    acc[L_FORCE + 2] += w * nz
    # int_T u d dA = A/12 (sum u_i d_i + 9 u_c d_c), u, d linear on the piece
    s = area / 12.0
    mx = s * (u0x * d0 + u1x * d1 + u2x * d2 + 3.0 * (u0x + u1x + u2x) * dc)
    my = s * (u0y * d0 + u1y * d1 + u2y * d2 + 3.0 * (u0y + u1y + u2y) * dc)
    mz = s * (u0z * d0 + u1z * d1 + u2z * d2 + 3.0 * (u0z + u1z + u2z) * dc)
    acc[L_TORQUE] += my * nz - mz * ny
    acc[L_TORQUE + 1] += mz * nx - mx * nz
    acc[L_TORQUE + 2] += mx * ny - my * nx
    acc[L_WET_AREA] += area


@njit(cache=True, inline='always')
def _add_cut(acc, area, nx, ny, nz, count, w0, w1, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y,
             u2z, d0, d1, d2):
    """Add the wet part of a triangle the waterline cuts (count = 1 or 2 wet corners u_i at
    depths d_i, area A, unit normal n) as one or two pieces."""
    # roll the odd vertex (the wet one of one, the dry one of two) to slot 0, keeping the
    # cyclic order and so the winding (Kerner 2015)
    odd = 0
    if count == 1:
        odd = 0 if w0 else (1 if w1 else 2)
    else:
        odd = 0 if not w0 else (1 if not w1 else 2)
    if odd == 1:
        u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z = (
            u1x, u1y, u1z, u2x, u2y, u2z, u0x, u0y, u0z)
        d0, d1, d2 = d1, d2, d0
    elif odd == 2:
        u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z = (
            u2x, u2y, u2z, u0x, u0y, u0z, u1x, u1y, u1z)
        d0, d1, d2 = d2, d0, d1
    t1 = d0 / (d0 - d1)
    t2 = d0 / (d0 - d2)
    p1x = u0x + t1 * (u1x - u0x)
    p1y = u0y + t1 * (u1y - u0y)
    p1z = u0z + t1 * (u1z - u0z)
    p2x = u0x + t2 * (u2x - u0x)
    p2y = u0y + t2 * (u2y - u0y)
    p2z = u0z + t2 * (u2z - u0z)
    if count == 1:
        _piece(acc, t1 * t2 * area, u0x, u0y, u0z, p1x, p1y, p1z, p2x, p2y, p2z,
               d0, 0.0, 0.0, nx, ny, nz)
    else:
        # quad p1, v1, v2, p2 -> (p1, v1, v2) + (p1, v2, p2)
        _piece(acc, (1.0 - t1) * area, p1x, p1y, p1z, u1x, u1y, u1z, u2x, u2y, u2z,
               0.0, d1, d2, nx, ny, nz)
        _piece(acc, t1 * (1.0 - t2) * area, p1x, p1y, p1z, u2x, u2y, u2z,
               p2x, p2y, p2z, 0.0, d2, 0.0, nx, ny, nz)


@njit(cache=True, inline='always')
def _clipped_sums(acc, tri, verts, n_tri, pose, sea, zmax_in, zmax_out, flat, win, view,
                  eta0, rate0, eta1, rate1, basis):
    """Waterline clipping over rows [0, n_tri) into acc (body frame, before -rho g)."""
    _, j0, i0, nxm1, nym1, inv_cell = view
    for a in range(n_tri):
        x, y, z = _to_world(pose, tri[a, T_R], tri[a, T_R + 1], tri[a, T_R + 2])
        radius = tri[a, T_RADIUS]
        u = x * inv_cell - j0
        v = y * inv_cell - i0
        reach = radius * inv_cell
        inside = (u >= reach and v >= reach and u < nxm1 - reach and v < nym1 - reach)
        if z - radius >= (zmax_in if inside else zmax_out):
            continue                # certainly dry: its lowest point is above every wave
        u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z = _corners(verts, a)
        x0, y0, z0 = _to_world(pose, u0x, u0y, u0z)
        x1, y1, z1 = _to_world(pose, u1x, u1y, u1z)
        x2, y2, z2 = _to_world(pose, u2x, u2y, u2z)
        d0 = sea - z0                   # corner depths below the surface (negative: dry)
        d1 = sea - z1
        d2 = sea - z2
        if not flat:
            d0 += surface_height(win, view, eta0, rate0, eta1, rate1, basis, x0, y0)
            d1 += surface_height(win, view, eta0, rate0, eta1, rate1, basis, x1, y1)
            d2 += surface_height(win, view, eta0, rate0, eta1, rate1, basis, x2, y2)
        w0 = d0 > 0.0
        w1 = d1 > 0.0
        w2 = d2 > 0.0
        count = int(w0) + int(w1) + int(w2)
        if count == 0:
            continue
        area = tri[a, T_AREA]
        nx = tri[a, T_N]
        ny = tri[a, T_N + 1]
        nz = tri[a, T_N + 2]
        if count == 3:
            _piece(acc, area, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z, d0, d1, d2,
                   nx, ny, nz)
        else:
            _add_cut(acc, area, nx, ny, nz, count, w0, w1, u0x, u0y, u0z, u1x, u1y, u1z,
                     u2x, u2y, u2z, d0, d1, d2)


# --- waterline clipping at the centroid's price ('level' waterline) -------------------------
#
# Each triangle meets the sea as the level plane at the surface height sampled at its centroid:
# its depth is linear, d(r) = d_c - up . (r - r_c) (up = the world vertical in the body frame),
# so the triangle is fully wet when d_c >= radius, dry when d_c <= -radius, and only the rest
# (the few the waterline crosses) are clipped.  For a fully wet one the exact integrals of the
# linear pressure are closed forms: int d n dA = d_c A n (the centroid rule's force) and
# int r d dA = d_c A r_c - M up with M = int (r - r_c)(r - r_c)^T dA, whose torque
# -(M up) x n = [n]x M up is summed as the matrix sum of [n]x M (V_LEVEL_MOMENT) and applied
# to up once.  Exact in still water (Archimedes, to rounding); on waves the surface is level
# across each triangle at its centroid's height.  The rows certainly below the lowest surface
# under the hull (:func:`wet_rows`) are summed without tests, their [n]x M read from the running
# sum V_LEVEL_MOMENT_SUM.

@njit(cache=True, inline='always')
def corner_piece(tri, verts, a, dc, upx, upy, upz):
    """The corner piece of row a cut by the level plane at centroid depth dc.

    The corner whose side of the plane differs from the other two ("odd") and the two edge
    points where the plane cuts its edges bound a triangle of area t1 t2 A with depths
    (d_odd, 0, 0): its int d dA = a d_odd / 3 and int r d dA = a d_odd / 12 (2 v_odd + p1 +
    p2).  Returns (sign, int d dA, int r d dA, a): sign +1 when the piece is the wet part (one
    wet corner), -1 when it is the dry part (two wet corners: wet = whole - piece), 0 when no
    corner or every corner is wet.
    """
    hc = upx * tri[a, T_R] + upy * tri[a, T_R + 1] + upz * tri[a, T_R + 2]
    v0x, v0y, v0z, v1x, v1y, v1z, v2x, v2y, v2z = _corners(verts, a)
    d0 = dc - (upx * v0x + upy * v0y + upz * v0z - hc)     # corner depths on the plane
    d1 = dc - (upx * v1x + upy * v1y + upz * v1z - hc)
    d2 = dc - (upx * v2x + upy * v2y + upz * v2z - hc)
    w0 = d0 > 0.0
    w1 = d1 > 0.0
    w2 = d2 > 0.0
    count = int(w0) + int(w1) + int(w2)
    if count == 0 or count == 3:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, float(count)
    # the odd corner to slot 0: the wet one of one, the dry one of two
    if count == 1:
        odd = 0 if w0 else (1 if w1 else 2)
    else:
        odd = 0 if not w0 else (1 if not w1 else 2)
    if odd == 1:
        v0x, v0y, v0z, v1x, v1y, v1z = v1x, v1y, v1z, v0x, v0y, v0z
        d0, d1 = d1, d0
    elif odd == 2:
        v0x, v0y, v0z, v2x, v2y, v2z = v2x, v2y, v2z, v0x, v0y, v0z
        d0, d2 = d2, d0
    t1 = d0 / (d0 - d1)
    t2 = d0 / (d0 - d2)
    piece = t1 * t2 * tri[a, T_AREA]
    s = piece * d0 / 12.0
    return (1.0 if count == 1 else -1.0, piece * d0 / 3.0,
            s * (4.0 * v0x + t1 * (v1x - v0x) + t2 * (v2x - v0x)),
            s * (4.0 * v0y + t1 * (v1y - v0y) + t2 * (v2y - v0y)),
            s * (4.0 * v0z + t1 * (v1z - v0z) + t2 * (v2z - v0z)), piece, float(count))


@njit(cache=True, inline='always')
def add_whole(tri, a, d, fx, fy, fz, mx, my, mz, wet):
    """Add fully wet row a at centroid depth d: d A n, d A (r x n) and its area A."""
    return (fx + d * tri[a, T_AN], fy + d * tri[a, T_AN + 1], fz + d * tri[a, T_AN + 2],
            mx + d * tri[a, T_AM], my + d * tri[a, T_AM + 1], mz + d * tri[a, T_AM + 2],
            wet + tri[a, T_AREA])


@njit(cache=True, inline='always')
def add_level_moment(verts, a, k0, k1, k2, k3, k4, k5, k6, k7, k8):
    """Add row a's [n]x M (the fully wet triangle's torque term, applied to up later)."""
    m = V_LEVEL_MOMENT
    return (k0 + verts[a, m], k1 + verts[a, m + 1], k2 + verts[a, m + 2],
            k3 + verts[a, m + 3], k4 + verts[a, m + 4], k5 + verts[a, m + 5],
            k6 + verts[a, m + 6], k7 + verts[a, m + 7], k8 + verts[a, m + 8])


@njit(cache=True, inline='always')
def add_corner_piece(tri, a, sign, pf, pmx, pmy, pmz, piece, fx, fy, fz, mx, my, mz, wet):
    """Add (sign +1) or take away (-1) row a's corner piece (:func:`corner_piece`): its
    int d n dA and (int r d dA) x n."""
    nx = tri[a, T_N]
    ny = tri[a, T_N + 1]
    nz = tri[a, T_N + 2]
    return (fx + sign * pf * nx, fy + sign * pf * ny, fz + sign * pf * nz,
            mx + sign * (pmy * nz - pmz * ny), my + sign * (pmz * nx - pmx * nz),
            mz + sign * (pmx * ny - pmy * nx), wet + sign * piece)


@njit(cache=True, inline='always')
def wet_rows(tri, verts, rot, pz, zmin, params, n_tri):
    """Rows [0, n) that are certainly fully wet (every corner below ``zmin``, the lowest the
    surface is under the hull), by binary search like :func:`active_rows`.

    A centroid at height ``z_m`` along the model z axis lies at world height ``<= p_z + z_m
    cos(tilt) + reach sin(tilt)``, and its corners within its radius of it; the rows are sorted
    by ``z_m`` and ``V_RADIUS_PREFIX`` is the largest radius so far, so ``cos(tilt) z_m +
    radius_prefix`` does not decrease along the table.
    """
    if not zmin > -np.inf:
        return 0
    up = (rot[2, 0] * params[P_UP] + rot[2, 1] * params[P_UP + 1]
          + rot[2, 2] * params[P_UP + 2])                   # cos(tilt)
    if up <= 1e-3:
        return 0
    tilt = math.sqrt(max(0.0, 1.0 - up * up))
    cut = zmin - pz - tilt * params[P_REACH]
    cut -= 1e-9 * (1.0 + abs(cut))
    lo = 0
    hi = n_tri
    while lo < hi:
        mid = (lo + hi) // 2
        if up * tri[mid, T_KEY_CENTROID] + verts[mid, V_RADIUS_PREFIX] > cut:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True, inline='always')
def _level_sums(acc, tri, verts, n_wet, n_tri, pose, sea, zmax_in, zmax_out, flat,
                whole_in_window, win, view, eta0, rate0, eta1, rate1, basis):
    """The 'level' waterline over rows [0, n_tri) into acc (body frame, before -rho g); rows
    [0, n_wet) are certainly fully wet (:func:`wet_rows`: summed without tests)."""
    _, j0, i0, nxm1, nym1, inv_cell = view
    upx = pose[6]                                 # row 2 of R: the world vertical, body frame
    upy = pose[7]
    upz = pose[8]
    fx = 0.0
    fy = 0.0
    fz = 0.0
    mx = 0.0
    my = 0.0
    mz = 0.0
    wet = 0.0
    k0 = 0.0
    k1 = 0.0
    k2 = 0.0
    k3 = 0.0
    k4 = 0.0
    k5 = 0.0
    k6 = 0.0
    k7 = 0.0
    k8 = 0.0
    for a in range(n_wet):          # fully wet: the closed forms, no test
        x, y, z = _to_world(pose, tri[a, T_R], tri[a, T_R + 1], tri[a, T_R + 2])
        d = sea - z
        if whole_in_window:
            d += window_height(win, x * inv_cell - j0, y * inv_cell - i0)
        elif not flat:
            d += surface_height(win, view, eta0, rate0, eta1, rate1, basis, x, y)
        fx, fy, fz, mx, my, mz, wet = add_whole(tri, a, d, fx, fy, fz, mx, my, mz, wet)
    if n_wet > 0:                   # their [n]x M, summed in advance
        last = n_wet - 1
        k0 = verts[last, V_LEVEL_MOMENT_SUM]
        k1 = verts[last, V_LEVEL_MOMENT_SUM + 1]
        k2 = verts[last, V_LEVEL_MOMENT_SUM + 2]
        k3 = verts[last, V_LEVEL_MOMENT_SUM + 3]
        k4 = verts[last, V_LEVEL_MOMENT_SUM + 4]
        k5 = verts[last, V_LEVEL_MOMENT_SUM + 5]
        k6 = verts[last, V_LEVEL_MOMENT_SUM + 6]
        k7 = verts[last, V_LEVEL_MOMENT_SUM + 7]
        k8 = verts[last, V_LEVEL_MOMENT_SUM + 8]
    for a in range(n_wet, n_tri):
        x, y, z = _to_world(pose, tri[a, T_R], tri[a, T_R + 1], tri[a, T_R + 2])
        radius = tri[a, T_RADIUS]
        if whole_in_window:
            if z - radius >= zmax_in:
                continue            # certainly dry: its lowest point is above every wave
            d = sea - z + window_height(win, x * inv_cell - j0, y * inv_cell - i0)
        else:
            u = x * inv_cell - j0
            v = y * inv_cell - i0
            inside = (u >= 0.0) & (v >= 0.0) & (u < nxm1) & (v < nym1)
            if z - radius >= (zmax_in if inside else zmax_out):
                continue
            d = sea - z
            if not flat:
                d += surface_height(win, view, eta0, rate0, eta1, rate1, basis, x, y)
        whole = d >= radius         # fully wet: the closed forms above
        sign = 0.0
        if not whole:
            if d <= -radius:
                continue            # dry
            # the plane crosses the triangle (or nearly): the corner piece
            sign, pf, pmx, pmy, pmz, piece, count = corner_piece(tri, verts, a, d, upx, upy,
                                                                 upz)
            whole = count >= 2.0    # two or three wet corners: the whole triangle, minus
            if sign != 0.0:         # the dry corner piece for two
                fx, fy, fz, mx, my, mz, wet = add_corner_piece(
                    tri, a, sign, pf, pmx, pmy, pmz, piece, fx, fy, fz, mx, my, mz, wet)
        if whole:
            fx, fy, fz, mx, my, mz, wet = add_whole(tri, a, d, fx, fy, fz, mx, my, mz, wet)
            k0, k1, k2, k3, k4, k5, k6, k7, k8 = add_level_moment(verts, a, k0, k1, k2, k3,
                                                                  k4, k5, k6, k7, k8)
    acc[L_FORCE] += fx
    acc[L_FORCE + 1] += fy
    acc[L_FORCE + 2] += fz
    acc[L_TORQUE] += mx + k0 * upx + k1 * upy + k2 * upz
    acc[L_TORQUE + 1] += my + k3 * upx + k4 * upy + k5 * upz
    acc[L_TORQUE + 2] += mz + k6 * upx + k7 * upy + k8 * upz
    acc[L_WET_AREA] += wet


# --- one evaluation -------------------------------------------------------------------------

@njit(cache=True, fastmath=_SUM_FASTMATH)
def hydrostatic_body(tri, verts, rot, px, py, pz, t, params, modes,
                     eta0, rate0, eta1, rate1, win, winfo, acc):
    """Pressure load at pose (rot, p) and time t, in the principal body frame.

    Writes ``acc`` (:data:`ship_sim.dynamics.layout.LOAD`): the force (N), the torque about
    the COM (N m), both body frame, and the wetted area (m^2).  ``win``/``winfo``: the ocean
    window (:func:`~ship_sim.dynamics.kernel.window.setup_window`,
    :func:`~ship_sim.dynamics.kernel.window.fill_window`); triangles above the surface bound
    are skipped unsampled.
    """
    for i in range(LOAD_SIZE):
        acc[i] = 0.0
    sea = params[P_SEA_LEVEL]
    zmax_out = params[P_ZMAX]
    zmax_in = winfo[W_ZMAX]
    flat = modes[M_FLAT] != 0
    use = winfo[W_USE] != 0.0
    j0 = winfo[W_J0]
    i0 = winfo[W_I0]
    nxm1 = winfo[W_NX] - 1.0
    nym1 = winfo[W_NY] - 1.0
    basis = hermite_basis(params, t)
    inv_cell = 1.0 / params[P_CELL]
    pose = (rot[0, 0], rot[0, 1], rot[0, 2], rot[1, 0], rot[1, 1], rot[1, 2],
            rot[2, 0], rot[2, 1], rot[2, 2], px, py, pz)
    view = (use, j0, i0, nxm1, nym1, inv_cell)
    # the whole hull inside the filled window: its bound holds everywhere, no per-row checks
    all_in = use and hull_in_window(rot, px, py, params, winfo)
    zcut = zmax_in if all_in else max(zmax_in, zmax_out)
    if modes[M_HYDRO] == HYDRO_CENTROID and all_in:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_CENTROID)
        _centroid_sums(acc, tri, n_tri, pose, sea, zmax_in, zmax_out, flat, True, win, view,
                       eta0, rate0, eta1, rate1, basis)
    elif modes[M_HYDRO] == HYDRO_CENTROID:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_CENTROID)
        _centroid_sums(acc, tri, n_tri, pose, sea, zmax_in, zmax_out, flat, False, win, view,
                       eta0, rate0, eta1, rate1, basis)
    elif modes[M_HYDRO] == HYDRO_LEVEL and all_in:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_LOWEST)
        n_wet = wet_rows(tri, verts, rot, pz, winfo[W_ZMIN], params, n_tri)
        _level_sums(acc, tri, verts, n_wet, n_tri, pose, sea, zmax_in, zmax_out, flat, True,
                    win, view, eta0, rate0, eta1, rate1, basis)
    elif modes[M_HYDRO] == HYDRO_LEVEL:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_LOWEST)
        n_wet = wet_rows(tri, verts, rot, pz, sea, params, n_tri) if flat else 0
        _level_sums(acc, tri, verts, n_wet, n_tri, pose, sea, zmax_in, zmax_out, flat, False,
                    win, view, eta0, rate0, eta1, rate1, basis)
    else:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_LOWEST)
        _clipped_sums(acc, tri, verts, n_tri, pose, sea, zmax_in, zmax_out, flat, win, view,
                      eta0, rate0, eta1, rate1, basis)
    rho_g = params[P_DENSITY] * params[P_GRAVITY]
    for i in range(3):
        acc[L_FORCE + i] *= -rho_g
        acc[L_TORQUE + i] *= -rho_g


@njit(cache=True, inline='always')
def evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot,
             acc):
    """Pressure load (body frame, into acc) at the state's pose and time; fills rot."""
    state_matrix(state, rot)
    if win.shape[0] > 0:
        fill_window(win, winfo, params, eta0, rate0, eta1, rate1, state[S_TIME])
    hydrostatic_body(tri, verts, rot, state[S_POS], state[S_POS + 1], state[S_POS + 2],
                     state[S_TIME], params, modes, eta0, rate0, eta1, rate1, win, winfo, acc)


@njit(cache=True)
def make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo):
    """Set up the frame's ocean window; the (rows, columns) array to fill (maybe 0 x 0)."""
    samples = tri.shape[0] * (3 if modes[M_HYDRO] == HYDRO_CLIPPED else 1)
    nodes = setup_window(state, params, modes, samples, eta0, rate0, eta1, rate1, rot, winfo)
    if nodes > 0:
        return np.empty((np.int64(winfo[W_NY]), np.int64(winfo[W_NX])))
    return np.empty((0, 0))


@njit(cache=True, inline='always')
def report_load(rot, acc, out):
    """The body-frame load in acc, rotated to the world, into out (force, torque, area)."""
    fx, fy, fz = rotate(rot, acc[L_FORCE], acc[L_FORCE + 1], acc[L_FORCE + 2])
    tx, ty, tz = rotate(rot, acc[L_TORQUE], acc[L_TORQUE + 1], acc[L_TORQUE + 2])
    out[O_FORCE] = fx
    out[O_FORCE + 1] = fy
    out[O_FORCE + 2] = fz
    out[O_TORQUE] = tx
    out[O_TORQUE + 1] = ty
    out[O_TORQUE + 2] = tz
    out[O_WET_AREA] = acc[L_WET_AREA]


@njit(cache=True, nogil=True)
def hydrostatic_world(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, out):
    """Pressure force and torque about the COM (world) at the state's pose and time."""
    rot = np.empty((3, 3))
    acc = np.empty(LOAD_SIZE)
    winfo = np.zeros(WIN_INFO_SIZE)
    win = make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo)
    evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot, acc)
    report_load(rot, acc, out)

# --- the float32 two-phase sums (solver.precision: float32) -------------------------------
#
# The same load (the centroid rule and the 'level' waterline) over a float32 structure-of-
# arrays copy of the triangle table (ship_sim/dynamics/layout.py: SINGLE), block by block of
# BLOCK triangles: (1) a branch-free, SIMD-friendly pass computes each centroid's offset R r
# from the COM, its cell and bilinear fractions in the frame's ocean window and its depth
# below the still surface, into small local arrays; (2) a second pass gathers the four window
# heights of each cell, blends them and accumulates d A n, d A (r x n) and the wetted area
# (the level waterline: the rows certainly under the lowest surface so; the band of rows the
# waterline may cross is clipped by a branch-free pass over contiguous rows, _band_block: on
# waves in float32 at their float32 depth, SUB_BLOCK rows at a time, only where their corner
# depths say some row of them is cut (_wavy_band); in still water in float64 at their float64
# depth, with the wet rows in closed form, _still_wet_sums).  float32:
# the offsets from the COM (never world coordinates, so the rounding does not grow with the
# distance from the origin), the window's heights and each block's sums; float64: the pose,
# the sums over the blocks, rho g and the rigid state.  They need the whole hull inside the
# frame's filled window (or a flat sea); else, and for the 'corners' waterline, the float64
# sums run (evaluate_at_precision).


#: Triangles per block.  512 from throw-away interleaved timings of one force evaluation
#: (torus and cargo, centroid rule and level waterline): 128 was 15-20 % slower (each block's
#: loops have a fixed cost), 1024 and 2048 at most 5 % faster on the cargo only, and the float32
#: block sums' rounding grows with the block; phase 1's local arrays (8 KB) stay in L1.
BLOCK = 512
#: The level waterline's fields (centroid, edges, normal, A n, A r x n, A) in the BAND and
#: SINGLE tables, for :func:`_band_block`.
BAND_FIELDS = (B_R, B_EDGE, B_N, B_AN, B_AM, B_AREA)
SINGLE_FIELDS = (F_R, F_EDGE, F_N, F_AN, F_AM, F_AREA)
#: Band rows classified together on waves (all dry: skipped; all wet: whole triangles; else
#: clipped).  64 from throw-away interleaved timings of one force evaluation (cargo, torus and
#: box in a mild sea): 32 was 3-10 % slower (the per-call overhead), 128 the same on the cargo
#: and torus and 5 % slower on the box.
SUB_BLOCK = 64
#: Rows of the float32 scratch of a block: fractions ax, ay, depth.
_AX, _AY, _DEPTH = 0, 1, 2
#: Rows of the int32 scratch of a block: window cell.
_CELL = 0


@njit(cache=True)
def precision_tables(tri, verts):
    """The hull's tables for ``solver.precision: float32``, built once per hull: (SINGLE, the
    float32 rows of the triangle table; BAND, the float64 rows the level waterline's band
    pass reads in still water).  Both are :mod:`ship_sim.dynamics.layout` layouts, one row per
    field column, one column per triangle (structure of arrays)."""
    n = tri.shape[0]
    table = np.empty((SINGLE_ROWS, n), dtype=np.float32)
    band = np.empty((BAND_ROWS, n))
    for a in range(n):
        for k in range(3):
            table[F_R + k, a] = tri[a, T_R + k]
            table[F_AN + k, a] = tri[a, T_AN + k]
            table[F_AM + k, a] = tri[a, T_AM + k]
            band[B_R + k, a] = tri[a, T_R + k]
            band[B_N + k, a] = tri[a, T_N + k]
            band[B_AN + k, a] = tri[a, T_AN + k]
            band[B_AM + k, a] = tri[a, T_AM + k]
            band[B_EDGE + k, a] = verts[a, V_CORNER0 + k] - tri[a, T_R + k]
            band[B_EDGE + 3 + k, a] = verts[a, V_CORNER1 + k] - tri[a, T_R + k]
            band[B_EDGE + 6 + k, a] = verts[a, V_CORNER2 + k] - tri[a, T_R + k]
            table[F_N + k, a] = band[B_N + k, a]
            for c in range(3):
                table[F_EDGE + 3 * c + k, a] = band[B_EDGE + 3 * c + k, a]
        table[F_AREA, a] = tri[a, T_AREA]
        band[B_AREA, a] = tri[a, T_AREA]
    return table, band


@njit(cache=True)
def single_workspace(tables, modes, win):
    """The float32 work arrays of a frame: (table, window, float32 scratch, int32 scratch,
    band), the table and band from the hull's :func:`precision_tables`.

    Table and band empty (0 rows) when the frame runs the float64 sums (``solver.precision``
    float64 or the 'corners' waterline); the band unless the level waterline is in still
    water (on waves its band pass reads the float32 table).
    """
    empty32 = np.empty((0, 0), dtype=np.float32)
    empty64 = np.empty((0, 0))
    if modes[M_PRECISION] != PRECISION_FLOAT32 or modes[M_HYDRO] == HYDRO_CLIPPED:
        return (empty32, np.empty(0, dtype=np.float32), empty32,
                np.empty((0, 0), dtype=np.int32), empty64)
    table, band = tables
    still = modes[M_HYDRO] == HYDRO_LEVEL and modes[M_FLAT] != 0
    return (table, np.zeros(win.size, dtype=np.float32),
            np.zeros((3, BLOCK), dtype=np.float32), np.zeros((1, BLOCK), dtype=np.int32),
            band if still else empty64)


@njit(cache=True, inline='always')
def _place(table, start, stop, rot32, u0, v0, base, inv_cell, nx, last_j, last_i, sampled,
           scratch, cells):
    """Phase 1, branch-free: depth below the still surface and window cell of rows
    [start, stop) (``sampled``, a constant at each call: a wavy sea).

    Every array is a 1-D view (a row of the table for the block): numba's 2-D indexing
    keeps LLVM from vectorising these loops.
    """
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = rot32
    zero = np.int32(0)
    rx = table[F_R, start:stop]
    ry = table[F_R + 1, start:stop]
    rz = table[F_R + 2, start:stop]
    depth = scratch[_DEPTH]
    for k in range(stop - start):
        depth[k] = base - (r20 * rx[k] + r21 * ry[k] + r22 * rz[k])
    if sampled:
        ax = scratch[_AX]
        ay = scratch[_AY]
        cell = cells[_CELL]
        for k in range(stop - start):
            u = u0 + (r00 * rx[k] + r01 * ry[k] + r02 * rz[k]) * inv_cell
            v = v0 + (r10 * rx[k] + r11 * ry[k] + r12 * rz[k]) * inv_cell
            # clamped: a centroid on the window's last edge after float32 rounding
            j = min(max(np.int32(u), zero), last_j)
            i = min(max(np.int32(v), zero), last_i)
            ax[k] = u - np.float32(j)
            ay[k] = v - np.float32(i)
            cell[k] = i * nx + j


@njit(cache=True, inline='always')
def _heights(win32, start, stop, nx, sampled, scratch, cells):
    """Phase 2a: add the bilinear window height (gathered) to the block's depths."""
    if not sampled:
        return
    one = np.float32(1.0)
    depth = scratch[_DEPTH]
    ax = scratch[_AX]
    ay = scratch[_AY]
    cell = cells[_CELL]
    right = np.uint64(1)                          # unsigned: no negative-index wrap-around
    down = np.uint64(nx)
    for k in range(stop - start):
        c = np.uint64(cell[k])
        bx = ax[k]
        by = ay[k]
        depth[k] += ((one - by) * ((one - bx) * win32[c] + bx * win32[c + right])
                     + by * ((one - bx) * win32[c + down] + bx * win32[c + down + right]))


@njit(cache=True, inline='always')
def _block_depths(table, win32, start, stop, rot32, u0, v0, base, inv_cell, nx, last_j, last_i,
                  flat, scratch, cells):
    """Phases 1 and 2a: the depths of rows [start, stop) (with the window heights on waves)."""
    if flat:
        _place(table, start, stop, rot32, u0, v0, base, inv_cell, nx, last_j, last_i, False,
               scratch, cells)
    else:
        _place(table, start, stop, rot32, u0, v0, base, inv_cell, nx, last_j, last_i, True,
               scratch, cells)
        _heights(win32, start, stop, nx, True, scratch, cells)


@njit(cache=True, inline='always')
def _centroid_block(table, start, stop, clamp, depth):
    """Phase 2b of the centroid rule (2.19) over rows [start, stop) at their depths ``depth``
    (from index 0): float32 block sums of max(d, 0) A n, max(d, 0) A (r x n) and the wet area
    (``clamp`` False, a constant at each call: rows certainly wet, d A n, d A (r x n) and
    A)."""
    zero = np.float32(0.0)
    fx = fy = fz = mx = my = mz = wet = zero
    area = table[F_AREA, start:stop]
    anx = table[F_AN, start:stop]
    any_ = table[F_AN + 1, start:stop]
    anz = table[F_AN + 2, start:stop]
    amx = table[F_AM, start:stop]
    amy = table[F_AM + 1, start:stop]
    amz = table[F_AM + 2, start:stop]
    for k in range(stop - start):
        d = depth[k]
        if clamp:
            wet += area[k] if d > zero else zero
            d = d if d > zero else zero
        else:
            wet += area[k]
        fx += d * anx[k]
        fy += d * any_[k]
        fz += d * anz[k]
        mx += d * amx[k]
        my += d * amy[k]
        mz += d * amz[k]
    return fx, fy, fz, mx, my, mz, wet


@njit(cache=True, inline='always')
def _edge_rows(table, f_edge, start, stop):
    """The 9 edge rows (corner k - centroid, k = 0, 1, 2; x, y, z) of a band or SINGLE table
    over columns [start, stop): 1-D views, which LLVM vectorises (2-D indexing it does not)."""
    return (table[f_edge, start:stop], table[f_edge + 1, start:stop],
            table[f_edge + 2, start:stop], table[f_edge + 3, start:stop],
            table[f_edge + 4, start:stop], table[f_edge + 5, start:stop],
            table[f_edge + 6, start:stop], table[f_edge + 7, start:stop],
            table[f_edge + 8, start:stop])


@njit(cache=True, inline='always')
def _band_block(band, fields, start, stop, depth32, still, base, upx, upy, upz, one):
    """The level waterline over rows [start, stop) of the band, branch-free: each
    row's corner depths d_k = d_c - up . e_k (e_k = corner_k - centroid) on the plane level
    at its centroid depth d_c (``still``, a constant at each call: d_c = base - up . r in
    float64; else the float32 depth of phase 2a, ``depth32[k]``), then what
    :func:`corner_piece` does with branches: the whole triangle when two or three corners are
    wet, plus (one wet) or minus (two wet) the odd corner's piece.  Returns the 7 sums of
    :func:`_centroid_block` (fx, fy, fz, mx, my, mz, wet); a whole triangle's level moment
    [n]x M up is formed from its edges and their heights up . e_k (no stored moments), so
    every integral of the row is one weighted sum of its three edges crossed with n.

    ``band`` is the BAND table (float64, ``fields`` = :data:`BAND_FIELDS`) or the SINGLE one
    (float32, :data:`SINGLE_FIELDS`; waves only), and the pass runs in the arithmetic of
    ``one`` (and of ``base`` and ``up``): 1.0 or ``np.float32(1)``.  Every constant derives
    from ``one``, so float32 arithmetic stays float32.  Seven accumulators, 19 fields read
    and per-corner weights (not selected corners) keep the vectorised loop lean."""
    f_r, f_edge, f_n, f_an, f_am, f_area = fields
    zero = one - one
    two = one + one
    three = two + one
    four = two + two
    half = one / two
    twelve = four * (two + one)
    fx = fy = fz = mx = my = mz = wet = zero
    rx = band[f_r, start:stop]
    ry = band[f_r + 1, start:stop]
    rz = band[f_r + 2, start:stop]
    e0x, e0y, e0z, e1x, e1y, e1z, e2x, e2y, e2z = _edge_rows(band, f_edge, start, stop)
    nx_ = band[f_n, start:stop]
    ny_ = band[f_n + 1, start:stop]
    nz_ = band[f_n + 2, start:stop]
    anx = band[f_an, start:stop]
    any_ = band[f_an + 1, start:stop]
    anz = band[f_an + 2, start:stop]
    amx = band[f_am, start:stop]
    amy = band[f_am + 1, start:stop]
    amz = band[f_am + 2, start:stop]
    area = band[f_area, start:stop]
    for k in range(stop - start):
        if still:
            dc = base - (upx * rx[k] + upy * ry[k] + upz * rz[k])
        else:
            dc = one * depth32[k]
        u0 = upx * e0x[k] + upy * e0y[k] + upz * e0z[k]     # up . e_k
        u1 = upx * e1x[k] + upy * e1y[k] + upz * e1z[k]
        u2 = upx * e2x[k] + upy * e2y[k] + upz * e2z[k]
        d0 = dc - u0
        d1 = dc - u1
        d2 = dc - u2
        c0 = one if d0 > zero else zero
        c1 = one if d1 > zero else zero
        c2 = one if d2 > zero else zero
        count = c0 + c1 + c2
        whole = one if count > one + half else zero  # two or three wet corners
        # the odd corner o (the wet one of one, the dry one of two), the others p, q in order
        o0 = c0 != whole
        o1 = (c1 != whole) & (c0 == whole)
        do = d0 if o0 else (d1 if o1 else d2)
        dp = d1 if o0 else d0
        dq = d2 if (o0 | o1) else d1
        cut = (count > half) & (count < two + half)
        sign = (one - two * whole) if cut else zero  # +1: one wet corner, -1: two
        t1 = do / ((do - dp) if cut else one)
        t2 = do / ((do - dq) if cut else one)
        # the corner piece: signed fraction of the area, int d dA = A frac d_o / 3 and
        # int r d dA = A frac d_o / 12 (4 v_o + t1 (v_p - v_o) + t2 (v_q - v_o)), v = r + e;
        # its r-part 4 r, crossed with n, is (4 / A) A (r x n): the piece loads g A n and
        # g A (r x n) + (A g / 4) q x n, g = frac d_o / 3, q = sum_k w_k e_k with the corner
        # weights w_o = 4 - t1 - t2, w_p = t1, w_q = t2
        frac = sign * t1 * t2
        g = frac * do / three
        wo = four - t1 - t2
        w0 = wo if o0 else t1
        w1 = t1 if o0 else (wo if o1 else t2)
        w2 = t2 if (o0 | o1) else wo
        # a whole triangle's slope term: int r d dA = d_c A r_c - M up with M up = A / 12
        # sum_k e_k (up . e_k), torque -(M up) x n; with the piece's: z x n, z = A (g / 4 q -
        # whole / 12 sum_k u_k e_k) = A sum_k c_k e_k
        a0 = g * w0 / four - whole * u0 / twelve
        a1 = g * w1 / four - whole * u1 / twelve
        a2 = g * w2 / four - whole * u2 / twelve
        zx = area[k] * (a0 * e0x[k] + a1 * e1x[k] + a2 * e2x[k])
        zy = area[k] * (a0 * e0y[k] + a1 * e1y[k] + a2 * e2y[k])
        zz = area[k] * (a0 * e0z[k] + a1 * e1z[k] + a2 * e2z[k])
        f = whole * dc + g                            # int d dA / A: whole + piece
        fx += f * anx[k]
        fy += f * any_[k]
        fz += f * anz[k]
        mx += f * amx[k] + (zy * nz_[k] - zz * ny_[k])
        my += f * amy[k] + (zz * nx_[k] - zx * nz_[k])
        mz += f * amz[k] + (zx * ny_[k] - zy * nx_[k])
        wet += (whole + frac) * area[k]
    return fx, fy, fz, mx, my, mz, wet


@njit(cache=True, inline='always')
def _plus7(a, b):
    """The 7 sums of :func:`_band_block`, added element by element (in float64)."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5],
            a[6] + b[6])


@njit(cache=True, inline='always')
def _level_torque(verts, start, stop, upx, upy, upz):
    """The level moments' torque [n]x M up summed over whole triangles [start, stop): a
    difference of the prefix sums ``V_LEVEL_MOMENT_SUM`` applied to ``up`` (float64)."""
    m = V_LEVEL_MOMENT_SUM
    last = verts[stop - 1]
    first = verts[max(start - 1, 0)]
    w = 1.0 if start > 0 else 0.0                   # rows from 0: the prefix sum itself
    return ((last[m] - w * first[m]) * upx + (last[m + 1] - w * first[m + 1]) * upy
            + (last[m + 2] - w * first[m + 2]) * upz,
            (last[m + 3] - w * first[m + 3]) * upx + (last[m + 4] - w * first[m + 4]) * upy
            + (last[m + 5] - w * first[m + 5]) * upz,
            (last[m + 6] - w * first[m + 6]) * upx + (last[m + 7] - w * first[m + 7]) * upy
            + (last[m + 8] - w * first[m + 8]) * upz)


@njit(cache=True, inline='always')
def _corner_counts(table, depth, start, count, upx, upy, upz):
    """(rows all wet, rows all dry) among ``count`` rows from ``start`` at their centroid
    depths ``depth`` (from index 0): the corner depths d_k = d_c - up . e_k on each row's
    plane level at d_c, in the arithmetic of :func:`_band_block`.  Counted, not min/max
    reduced: LLVM vectorises the sums (a min/max reduction needs 'no NaN' fast-math)."""
    zero = np.float32(0.0)
    one = np.float32(1.0)
    wet = zero
    dry = zero
    stop = start + count
    e0x, e0y, e0z, e1x, e1y, e1z, e2x, e2y, e2z = _edge_rows(table, F_EDGE, start, stop)
    for k in range(count):
        dc = depth[k]
        d0 = dc - (upx * e0x[k] + upy * e0y[k] + upz * e0z[k])
        d1 = dc - (upx * e1x[k] + upy * e1y[k] + upz * e1z[k])
        d2 = dc - (upx * e2x[k] + upy * e2y[k] + upz * e2z[k])
        wet += one if (d0 > zero) & (d1 > zero) & (d2 > zero) else zero
        dry += one if (d0 <= zero) & (d1 <= zero) & (d2 <= zero) else zero
    return wet, dry


@njit(cache=True, inline='always')
def _wavy_band(table, verts, start, stop, depth, up, up32, one):
    """The level waterline over band rows [start, stop) on waves at their float32 depths
    ``depth`` (from index 0), :data:`SUB_BLOCK` rows at a time, classified by their corner depths
    (:func:`_corner_counts`): a sub-block whose corners are all dry adds nothing, one whose
    corners are all wet adds whole triangles (the centroid sums, and its level moments'
    torque from the prefix sums at the float64 ``up``), the others are clipped
    (:func:`_band_block`, float32 ``up32``).  Returns the 7 sums of :func:`_band_block`."""
    total = (0.0,) * 7
    upx, upy, upz = up32
    for sub in range(start, stop, SUB_BLOCK):
        end = min(sub + SUB_BLOCK, stop)
        rows = depth[sub - start:end - start]
        all_wet, all_dry = _corner_counts(table, rows, sub, end - sub, upx, upy, upz)
        if all_dry == end - sub:
            continue
        if all_wet == end - sub:
            fx, fy, fz, mx, my, mz, wet = _centroid_block(table, sub, end, False, rows)
            tx, ty, tz = _level_torque(verts, sub, end, up[0], up[1], up[2])
            total = _plus7(total, (fx, fy, fz, mx + tx, my + ty, mz + tz, wet))
            continue
        total = _plus7(total, _band_block(table, SINGLE_FIELDS, sub, end, rows, False, one,
                                          upx, upy, upz, one))
    return total


@njit(cache=True, inline='always')
def _still_wet_sums(verts, last, base, upx, upy, upz):
    """Closed forms over the fully wet rows [0, last] in still water (float64): the depth
    d = base - up . r is linear in the centroid offset, so sum d A n = base S_an - P_an up and
    sum d A (r x n) = base S_am - P_am up (prefix sums of the vertex table), and the wet area
    is the prefix sum of A."""
    f = V_AN_SUM
    p = V_AN_R_SUM
    fx = base * verts[last, f] - (verts[last, p] * upx + verts[last, p + 1] * upy
                                  + verts[last, p + 2] * upz)
    fy = base * verts[last, f + 1] - (verts[last, p + 3] * upx + verts[last, p + 4] * upy
                                      + verts[last, p + 5] * upz)
    fz = base * verts[last, f + 2] - (verts[last, p + 6] * upx + verts[last, p + 7] * upy
                                      + verts[last, p + 8] * upz)
    f = V_AM_SUM
    p = V_AM_R_SUM
    mx = base * verts[last, f] - (verts[last, p] * upx + verts[last, p + 1] * upy
                                  + verts[last, p + 2] * upz)
    my = base * verts[last, f + 1] - (verts[last, p + 3] * upx + verts[last, p + 4] * upy
                                      + verts[last, p + 5] * upz)
    mz = base * verts[last, f + 2] - (verts[last, p + 6] * upx + verts[last, p + 7] * upy
                                      + verts[last, p + 8] * upz)
    return fx, fy, fz, mx, my, mz, verts[last, V_AREA_SUM]


@njit(cache=True, fastmath=_SUM_FASTMATH, error_model='numpy')
def single_body(table, win32, scratch, cells, band, tri, verts, rot, px, py, pz, params, modes,
                winfo, acc):
    """The pressure load at pose (rot, p) in float32 (body frame, into acc as
    :func:`hydrostatic_body` writes it).

    The window must be filled for the evaluation's time and copied to ``win32``.  Returns
    False, acc untouched, when the float32 sums do not apply (a wavy sea and a hull not inside
    the window): the caller runs the float64 sums.
    """
    flat = modes[M_FLAT] != 0
    if not flat and not (winfo[W_USE] != 0.0 and hull_in_window(rot, px, py, params, winfo)):
        return False
    for i in range(LOAD_SIZE):
        acc[i] = 0.0
    sea = params[P_SEA_LEVEL]
    level = modes[M_HYDRO] == HYDRO_LEVEL
    # the rows that can be wet, and (level) the certainly wet ones, as the float64 sums do
    zcut = sea if flat else winfo[W_ZMAX]
    n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_LOWEST if level else T_KEY_CENTROID)
    n_wet = 0
    if level:
        n_wet = wet_rows(tri, verts, rot, pz, sea if flat else winfo[W_ZMIN], params, n_tri)
    rot32 = (np.float32(rot[0, 0]), np.float32(rot[0, 1]), np.float32(rot[0, 2]),
             np.float32(rot[1, 0]), np.float32(rot[1, 1]), np.float32(rot[1, 2]),
             np.float32(rot[2, 0]), np.float32(rot[2, 1]), np.float32(rot[2, 2]))
    inv_cell = 1.0 / params[P_CELL]
    # window coordinates of the COM (float64, then float32 offsets from it)
    u0 = np.float32(px * inv_cell - winfo[W_J0])
    v0 = np.float32(py * inv_cell - winfo[W_I0])
    base = np.float32(sea - pz)
    inv_cell32 = np.float32(inv_cell)
    nx = np.int32(0 if flat else winfo[W_NX])
    last_j = np.int32(0 if flat else winfo[W_NX] - 2.0)
    last_i = np.int32(0 if flat else winfo[W_NY] - 2.0)
    upx = rot[2, 0]                               # row 2 of R: the world vertical, body frame
    upy = rot[2, 1]
    upz = rot[2, 2]
    fx = fy = fz = mx = my = mz = wet = 0.0
    # the centroid rule over rows [0, n_tri); the level waterline: its closed forms over the
    # certainly wet rows [0, n_wet) (their [n]x M summed in advance), then rows [n_wet, n_tri)
    first = n_tri if not level else n_wet
    summed = first                    # rows [0, summed) summed block by block
    if level and flat and n_wet > 0:  # still water: the fully wet rows in closed form
        fx, fy, fz, mx, my, mz, wet = _still_wet_sums(verts, n_wet - 1, sea - pz, upx, upy,
                                                      upz)
        summed = 0
    for start in range(0, summed, BLOCK):
        stop = min(start + BLOCK, summed)
        _block_depths(table, win32, start, stop, rot32, u0, v0, base, inv_cell32, nx, last_j,
                      last_i, flat, scratch, cells)
        if level:
            b = _centroid_block(table, start, stop, False, scratch[_DEPTH])
        else:
            b = _centroid_block(table, start, stop, True, scratch[_DEPTH])
        fx += b[0]
        fy += b[1]
        fz += b[2]
        mx += b[3]
        my += b[4]
        mz += b[5]
        wet += b[6]
    if level and n_wet > 0:         # their [n]x M, summed in advance, times up
        tx, ty, tz = _level_torque(verts, 0, n_wet, upx, upy, upz)
        mx += tx
        my += ty
        mz += tz
    still = sea - pz
    up = (upx, upy, upz)
    up32 = (np.float32(upx), np.float32(upy), np.float32(upz))
    one32 = np.float32(1.0)
    total = (fx, fy, fz, mx, my, mz, wet)
    for start in range(first, n_tri, BLOCK):
        stop = min(start + BLOCK, n_tri)
        if flat:                        # still water: the depths in float64 in the pass
            c = _band_block(band, BAND_FIELDS, start, stop, scratch[_DEPTH], True, still, upx,
                            upy, upz, 1.0)
        else:
            _block_depths(table, win32, start, stop, rot32, u0, v0, base, inv_cell32, nx,
                          last_j, last_i, flat, scratch, cells)
            c = _wavy_band(table, verts, start, stop, scratch[_DEPTH], up, up32, one32)
        total = _plus7(total, c)
    fx, fy, fz, mx, my, mz, wet = total
    rho_g = params[P_DENSITY] * params[P_GRAVITY]
    acc[L_FORCE] = -rho_g * fx
    acc[L_FORCE + 1] = -rho_g * fy
    acc[L_FORCE + 2] = -rho_g * fz
    acc[L_TORQUE] = -rho_g * mx
    acc[L_TORQUE + 1] = -rho_g * my
    acc[L_TORQUE + 2] = -rho_g * mz
    acc[L_WET_AREA] = wet
    return True


@njit(cache=True, inline='always')
def evaluate_at_precision(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win,
                          winfo, rot, acc, work):
    """Pressure load (body frame, into acc) at the state's pose and time; fills rot.

    ``work`` (:func:`single_workspace`) empty: exactly :func:`evaluate` (the float64 sums);
    else the float32 sums of :func:`single_body` where they apply, the float64 ones
    elsewhere.
    """
    table, win32, scratch, cells, band = work
    if table.shape[0] == 0:
        evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot,
                 acc)
        return
    state_matrix(state, rot)
    if win.shape[0] > 0:
        fill_window(win, winfo, params, eta0, rate0, eta1, rate1, state[S_TIME])
        nxw = win.shape[1]
        for i in range(win.shape[0]):
            for j in range(nxw):
                win32[i * nxw + j] = win[i, j]
    if not single_body(table, win32, scratch, cells, band, tri, verts, rot, state[S_POS],
                       state[S_POS + 1], state[S_POS + 2], params, modes, winfo, acc):
        hydrostatic_body(tri, verts, rot, state[S_POS], state[S_POS + 1], state[S_POS + 2],
                         state[S_TIME], params, modes, eta0, rate0, eta1, rate1, win, winfo,
                         acc)
