"""The compiled frame step: all solver sub-steps x all triangles of one frame in ONE numba call.

:func:`advance_frame` advances the rigid body by ``substeps`` solver steps of size ``h``; each
solver step is the palindromic drift/kick sequence of :func:`ship_sim.dynamics.integrators.
stage_coefficients` (leapfrog 2.13, composition 2.14, composition6).

Flows (each exact or symmetric, so the composition keeps its order):

drift ``dt``
    ``p += v dt`` (2.8); the ocean time advances with it (``t += dt``); the PID error integral
    gains ``int (p_target(t) - p) dt`` (exact for a constant or piecewise-linear target,
    trapezoid for the heading error).  Rotation mode ``thesis``: ``R <- R(omega, dt) R``
    (2.6/2.7; computed as the unit-quaternion exponential, the same rotation as Rodrigues'
    formula), omega frozen.  Mode ``momentum``: the free rigid body with world angular
    momentum L frozen, integrated by the symmetric splitting of its kinetic energy over the
    principal axes (Dullweber, Leimkuhler, McLachlan 1997: rotations about body axes 1, 2, 3,
    2, 1), which conserves L exactly and the energy to O(dt^2) without drift.  The
    quaternion is renormalised after every drift, so R stays orthonormal.
kick ``dt``
    forces and torque at the frozen pose and time (2.19 + per-centroid gravity + PID position
    and integral terms + heading torque), ``v += F dt / M`` (2.9) and ``omega += I_w^-1 tau
    dt`` (2.5, ``thesis``) or ``L += tau dt`` (``momentum``), with ``I_w^-1 = R I_b^-1 R^T``.
velocity flow ``dt/2`` before and after each kick
    the linear, velocity-dependent terms solved in closed form: per axis
    ``v' = -(kd/M + c) v + kd/M v_target`` (PID derivative + linear damping), the thesis'
    angular damping as omega (or L) times ``(1 - c)^(kick fraction / 2)`` (so one whole
    solver step removes the fraction c, as in the thesis), and the heading derivative term
    ``-kd omega_z`` as the exact exponential of its rank-one matrix.

The body frame inside the kernel is the *principal* frame of the inertia tensor (COM origin);
the Simulation converts orientations to and from the model-axes body frame.

Hydrostatic methods: ``centroid`` (thesis 2.19) and ``clipped`` (waterline clipping, exact
per-piece moments ``int x d dA = A/12 (sum x_i d_i + 9 x_c d_c)``), both accumulated in the
body frame and rotated once per evaluation.

Speed: the ocean is sampled with the per-evaluation Hermite basis (:func:`hermite_basis`);
the grid nodes under the hull (the frame's *window*) are time-interpolated once per
evaluation and bound the surface there; the triangle table is sorted by height along the
model z axis, so a binary search (:func:`active_rows`, tilt-safe) drops the rows that cannot
be wet, and the remaining dry ones are skipped before sampling.  Controller and damping work
is switched by per-frame flags.  Nothing here allocates inside the sub-step loop.
"""
from __future__ import annotations

import math

from numba import njit
import numpy as np

from ship_sim.dynamics.control import keyframe_target, wrap_angle

#: LLVM flags for the triangle sums: reassociation and fused multiply-add only (no
#: 'no-NaN/no-inf' assumptions, so a blown-up state is still handled safely).
_SUM_FASTMATH = {'reassoc', 'contract'}

# --- integer codes (no string dispatch in the hot loop) -------------------------------------
ROTATION_THESIS = 0
ROTATION_MOMENTUM = 1
ROTATION_MODES = {'thesis': ROTATION_THESIS, 'momentum': ROTATION_MOMENTUM}
HYDRO_CENTROID = 0
HYDRO_CLIPPED = 1
HYDRO_METHODS = {'centroid': HYDRO_CENTROID, 'clipped': HYDRO_CLIPPED}

# --- state vector layout (float64) ----------------------------------------------------------
S_POS = 0            # (3,) COM, world, m
S_QUAT = 3           # (4,) principal-frame -> world unit quaternion x, y, z, w
S_VEL = 7            # (3,) COM velocity, world, m/s
S_OMEGA = 10         # (3,) angular velocity, world, rad/s
S_MOMENTUM = 13      # (3,) angular momentum about the COM, world, kg m^2/s
S_INTEGRAL = 16      # (3,) PID error integral, m s
S_HEADING = 19       # heading error integral, rad s
S_TIME = 20          # simulation (ocean) time, s
STATE_SIZE = 21

# --- triangle table columns (principal body frame, relative to the COM) ---------------------
T_R = 0              # (3,) centroid offset r_a,init, m
T_AN = 3             # (3,) A n, m^2
T_AM = 6             # (3,) A (r x n), m^3
T_AREA = 9           # A, m^2
T_RADIUS = 10        # max distance of a vertex from the centroid, m
T_N = 11             # (3,) unit normal
T_KEY_CENTROID = 14  # centroid height along the model z axis above the COM (rows sorted by it)
T_KEY_LOWEST = 15    # min over this and all later rows of (that height - radius)
TRI_COLS = 16

# --- parameter vector layout (float64) ------------------------------------------------------
P_DENSITY = 0        # kg/m^3
P_GRAVITY = 1        # m/s^2
P_SEA_LEVEL = 2      # m
P_STEP = 3           # solver step h, s
P_GRID_T0 = 4        # time of eta0/rate0, s
P_GRID_T1 = 5        # time of eta1/rate1, s
P_CELL = 6           # ocean cell size L/N, m
P_ZMAX = 7           # world height above which no triangle can be wet during the frame, m
P_MASS = 8           # kg
P_INV_INERTIA = 9    # (3,) principal moments^-1, 1/(kg m^2)
P_INERTIA = 12       # (3,) principal moments, kg m^2
P_FIRST_MOMENT = 15  # (3,) sum m_a r_a (principal frame), kg m (~0: gravity torque)
P_BOW = 18           # (3,) model x axis in the principal frame
P_KP = 21            # (3,) N/m
P_KI = 24            # (3,) N/(m s)
P_KD = 27            # (3,) N s/m
P_TARGET_POS = 30    # (3,) m
P_TARGET_VEL = 33    # (3,) m/s
P_INTEGRAL_LIMIT = 36  # m s (0 = none)
P_HEADING_KP = 37    # N m/rad
P_HEADING_KI = 38    # N m/(rad s)
P_HEADING_KD = 39    # N m s/rad
P_HEADING_TARGET = 40  # rad
P_ANGULAR_DAMPING = 41  # fraction per solver step
P_LINEAR_DAMPING = 42   # 1/s
P_BOX_CENTER = 43    # (3,) centre of the hull's bounding box, principal frame, m
P_BOX_HALF = 46      # (3,) its half extents, m
P_UP = 49            # (3,) the model z axis in the principal frame
P_REACH = 52         # max distance of a hull point from the model z axis through the COM, m
PARAM_SIZE = 53

# --- integer mode vector --------------------------------------------------------------------
M_SUBSTEPS = 0
M_ROTATION = 1
M_HYDRO = 2
M_FLAT = 3           # 1: calm water, the ocean is not sampled
M_TRAJECTORY = 4     # 1: keyframe target
M_FIXED_VELOCITY = 5  # 1: target velocity fixed even with a trajectory
MODE_SIZE = 6

# --- output vector --------------------------------------------------------------------------
O_FORCE = 0          # (3,) hydrostatic pressure force at the frame's end, world, N
O_TORQUE = 3         # (3,) its torque about the COM, world, N m
O_WET_AREA = 6       # wetted area, m^2
O_EVALUATIONS = 7    # triangle evaluations done (the frame's force passes x triangles)
OUT_SIZE = 8


# --- small rotation helpers (scalars in, tuples out: no allocation) -------------------------

@njit(cache=True, inline='always')
def quat_multiply(ax, ay, az, aw, bx, by, bz, bw):
    """Hamilton product a b of x, y, z, w quaternions."""
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


@njit(cache=True, inline='always')
def quat_exp(wx, wy, wz, dt):
    """Unit quaternion of the rotation by angle |w| dt about w (thesis 2.6: Rodrigues)."""
    norm = math.sqrt(wx * wx + wy * wy + wz * wz)
    half = 0.5 * norm * dt
    if abs(half) < 1e-6:
        s = 0.5 * dt * (1.0 - half * half / 6.0)   # sin(half)/|w|, series
    else:
        s = math.sin(half) / norm
    return s * wx, s * wy, s * wz, math.cos(half)


@njit(cache=True)
def quat_to_matrix(q, rot):
    """Fill rot (3, 3) with the rotation matrix of unit quaternion q (x, y, z, w)."""
    x = q[0]
    y = q[1]
    z = q[2]
    w = q[3]
    rot[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    rot[0, 1] = 2.0 * (x * y - z * w)
    rot[0, 2] = 2.0 * (x * z + y * w)
    rot[1, 0] = 2.0 * (x * y + z * w)
    rot[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    rot[1, 2] = 2.0 * (y * z - x * w)
    rot[2, 0] = 2.0 * (x * z - y * w)
    rot[2, 1] = 2.0 * (y * z + x * w)
    rot[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@njit(cache=True, inline='always')
def _state_matrix(state, rot):
    """Fill rot with the rotation matrix of the state's quaternion (no slicing)."""
    x = state[S_QUAT]
    y = state[S_QUAT + 1]
    z = state[S_QUAT + 2]
    w = state[S_QUAT + 3]
    rot[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    rot[0, 1] = 2.0 * (x * y - z * w)
    rot[0, 2] = 2.0 * (x * z + y * w)
    rot[1, 0] = 2.0 * (x * y + z * w)
    rot[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    rot[1, 2] = 2.0 * (y * z - x * w)
    rot[2, 0] = 2.0 * (x * z - y * w)
    rot[2, 1] = 2.0 * (y * z + x * w)
    rot[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@njit(cache=True, inline='always')
def _normalize_quat(state):
    q0 = state[S_QUAT]
    q1 = state[S_QUAT + 1]
    q2 = state[S_QUAT + 2]
    q3 = state[S_QUAT + 3]
    inv = 1.0 / math.sqrt(q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3)
    state[S_QUAT] = q0 * inv
    state[S_QUAT + 1] = q1 * inv
    state[S_QUAT + 2] = q2 * inv
    state[S_QUAT + 3] = q3 * inv


@njit(cache=True, inline='always')
def _rotate_world(state, wx, wy, wz, dt):
    """R <- R(w, dt) R (world-frame angular velocity), thesis (2.10)."""
    ex, ey, ez, ew = quat_exp(wx, wy, wz, dt)
    x, y, z, w = quat_multiply(ex, ey, ez, ew, state[S_QUAT], state[S_QUAT + 1],
                               state[S_QUAT + 2], state[S_QUAT + 3])
    state[S_QUAT] = x
    state[S_QUAT + 1] = y
    state[S_QUAT + 2] = z
    state[S_QUAT + 3] = w
    _normalize_quat(state)


@njit(cache=True, inline='always')
def world_inverse_inertia_apply(rot, params, vx, vy, vz):
    """I_w^-1 v = R diag(1/I) R^T v (thesis 2.4 rotated, not re-summed)."""
    bx = rot[0, 0] * vx + rot[1, 0] * vy + rot[2, 0] * vz
    by = rot[0, 1] * vx + rot[1, 1] * vy + rot[2, 1] * vz
    bz = rot[0, 2] * vx + rot[1, 2] * vy + rot[2, 2] * vz
    bx *= params[P_INV_INERTIA]
    by *= params[P_INV_INERTIA + 1]
    bz *= params[P_INV_INERTIA + 2]
    return (rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz,
            rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz,
            rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz)


@njit(cache=True, inline='always')
def world_inertia_apply(rot, params, vx, vy, vz):
    """I_w v = R diag(I) R^T v."""
    bx = (rot[0, 0] * vx + rot[1, 0] * vy + rot[2, 0] * vz) * params[P_INERTIA]
    by = (rot[0, 1] * vx + rot[1, 1] * vy + rot[2, 1] * vz) * params[P_INERTIA + 1]
    bz = (rot[0, 2] * vx + rot[1, 2] * vy + rot[2, 2] * vz) * params[P_INERTIA + 2]
    return (rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz,
            rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz,
            rot[2, 0] * bx + rot[2, 1] * by + rot[2, 2] * bz)


@njit(cache=True, inline='always')
def _yaw(rot, params):
    """Heading of the model x (bow) axis in the world, rad."""
    bx = params[P_BOW]
    by = params[P_BOW + 1]
    bz = params[P_BOW + 2]
    return math.atan2(rot[1, 0] * bx + rot[1, 1] * by + rot[1, 2] * bz,
                      rot[0, 0] * bx + rot[0, 1] * by + rot[0, 2] * bz)


@njit(cache=True, inline='always')
def _target(params, modes, key_times, key_pos, t, out_p, out_v):
    """PID target position and velocity at time t (fixed or keyframe trajectory)."""
    if modes[M_TRAJECTORY] != 0:
        keyframe_target(key_times, key_pos, t, out_p, out_v)
    else:
        for i in range(3):
            out_p[i] = params[P_TARGET_POS + i]
            out_v[i] = params[P_TARGET_VEL + i]
    if modes[M_FIXED_VELOCITY] != 0:
        for i in range(3):
            out_v[i] = params[P_TARGET_VEL + i]


# --- hydrostatic force ----------------------------------------------------------------------

@njit(cache=True, inline='always')
def hermite_basis(params, t):
    """Cubic Hermite weights (h00, dt h10, h01, dt h11) at time t between the frame's grids.

    The same interpolation as :func:`ship_sim.ocean.surface.interpolated_height`, with the basis
    computed once per force evaluation instead of once per sample.
    """
    t0 = params[P_GRID_T0]
    span = params[P_GRID_T1] - t0
    s = (t - t0) / span if span != 0.0 else 0.0
    s1 = 1.0 - s
    return ((1.0 + 2.0 * s) * s1 * s1, s * s1 * s1 * span, s * s * (3.0 - 2.0 * s),
            -s * s * s1 * span)


@njit(cache=True, inline='always')
def sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x, y):
    """Ocean height (m, excluding sea level) at world (x, y): bilinear, periodic (N = 2^k).

    Equal to :func:`ship_sim.ocean.surface.interpolated_height` (tested), written out here so the
    compiler inlines it into the triangle loop (unsigned indices: no wrap-around checks).
    """
    mask = np.uint64(eta0.shape[0] - 1)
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
    c00 = b00 * eta0[i0, j0] + b10 * rate0[i0, j0] + b01 * eta1[i0, j0] + b11 * rate1[i0, j0]
    c01 = b00 * eta0[i0, j1] + b10 * rate0[i0, j1] + b01 * eta1[i0, j1] + b11 * rate1[i0, j1]
    c10 = b00 * eta0[i1, j0] + b10 * rate0[i1, j0] + b01 * eta1[i1, j0] + b11 * rate1[i1, j0]
    c11 = b00 * eta0[i1, j1] + b10 * rate0[i1, j1] + b01 * eta1[i1, j1] + b11 * rate1[i1, j1]
    return (1.0 - ay) * ((1.0 - ax) * c00 + ax * c01) + ay * ((1.0 - ax) * c10 + ax * c11)


# --- the ocean window: the grid nodes under the hull, time-interpolated once per evaluation --

W_J0 = 0             # first window column (unwrapped grid index)
W_I0 = 1             # first window row
W_NX = 2             # window columns
W_NY = 3             # window rows
W_USE = 4            # 1: win holds the time-interpolated heights of the current evaluation
W_ZMAX_FRAME = 5     # bound on the surface (incl. sea level) inside the window for the frame
W_ZMAX = 6           # bound for the current evaluation inside the window
WIN_INFO_SIZE = 7
#: Use the window when its nodes are fewer than this many times the samples per evaluation.
WINDOW_NODES_PER_SAMPLE = 2.0


@njit(cache=True)
def setup_window(state, params, modes, n_samples, eta0, rate0, eta1, rate1, rot, winfo):
    """Choose the frame's window around the hull; return its node count (0 when flat).

    The hull's principal-frame bounding box, rotated, plus a margin for the frame's motion;
    samples that still fall outside use the periodic grid directly (so the window only has to
    be right most of the time, never for correctness).  Also bounds the surface height inside
    the window over the frame: max(eta0, eta1) + 4/27 dt (|rate0| + |rate1|) (the Hermite
    basis h10, h11 is bounded by 4/27 on [0, 1]).
    """
    winfo[W_USE] = 0.0
    if modes[M_FLAT] != 0:
        winfo[W_NX] = 0.0
        winfo[W_NY] = 0.0
        winfo[W_ZMAX_FRAME] = params[P_SEA_LEVEL]
        winfo[W_ZMAX] = params[P_SEA_LEVEL]
        return 0
    _state_matrix(state, rot)
    cell = params[P_CELL]
    span = params[P_GRID_T1] - params[P_GRID_T0]
    speed = math.sqrt(state[S_VEL] ** 2 + state[S_VEL + 1] ** 2 + state[S_VEL + 2] ** 2)
    margin = 2.0 * cell + 1.5 * speed * abs(span)
    lo = np.empty(2)
    hi = np.empty(2)
    for k in range(2):
        centre = state[S_POS + k]
        half = 0.0
        for m in range(3):
            centre += rot[k, m] * params[P_BOX_CENTER + m]
            half += abs(rot[k, m]) * params[P_BOX_HALF + m]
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
    mask = n - 1
    j0 = np.int64(lo[0])
    i0 = np.int64(lo[1])
    top = -np.inf
    hb = 4.0 / 27.0 * abs(span)
    for i in range(np.int64(ny)):
        gi = (i0 + i) & mask
        for j in range(np.int64(nx)):
            gj = (j0 + j) & mask
            value = max(eta0[gi, gj], eta1[gi, gj]) + hb * (abs(rate0[gi, gj])
                                                            + abs(rate1[gi, gj]))
            top = max(top, value)
    nodes = nx * ny
    if nodes > 0:
        winfo[W_ZMAX_FRAME] = params[P_SEA_LEVEL] + top + 1e-9 * (1.0 + abs(top))
    else:
        winfo[W_ZMAX_FRAME] = params[P_ZMAX]
    winfo[W_ZMAX] = winfo[W_ZMAX_FRAME]
    return np.int64(nodes) if 0 < nodes <= WINDOW_NODES_PER_SAMPLE * n_samples else -1


@njit(cache=True)
def fill_window(win, winfo, params, eta0, rate0, eta1, rate1, t):
    """Time-interpolate the window's nodes at t (Hermite) and bound the surface inside it."""
    b00, b10, b01, b11 = hermite_basis(params, t)
    mask = eta0.shape[0] - 1
    j0 = np.int64(winfo[W_J0])
    i0 = np.int64(winfo[W_I0])
    top = -np.inf
    for i in range(np.int64(winfo[W_NY])):
        gi = (i0 + i) & mask
        for j in range(np.int64(winfo[W_NX])):
            gj = (j0 + j) & mask
            value = (b00 * eta0[gi, gj] + b10 * rate0[gi, gj] + b01 * eta1[gi, gj]
                     + b11 * rate1[gi, gj])
            win[i, j] = value
            top = max(top, value)
    winfo[W_USE] = 1.0
    winfo[W_ZMAX] = params[P_SEA_LEVEL] + top + 1e-9 * (1.0 + abs(top))


@njit(cache=True, inline='always')
def _surface(win, use, j0, i0, nxm1, nym1, eta0, rate0, eta1, rate1, inv_cell,
             b00, b10, b01, b11, x, y):
    """Height (excluding sea level) at (x, y): from the window when inside, else the grid."""
    u = x * inv_cell - j0
    v = y * inv_cell - i0
    if use & (u >= 0.0) & (v >= 0.0) & (u < nxm1) & (v < nym1):
        j = np.uint64(np.int64(u))        # u >= 0 here: plain truncation
        i = np.uint64(np.int64(v))
        ax = u - np.float64(j)
        ay = v - np.float64(i)
        one = np.uint64(1)
        return ((1.0 - ay) * ((1.0 - ax) * win[i, j] + ax * win[i, j + one])
                + ay * ((1.0 - ax) * win[i + one, j] + ax * win[i + one, j + one]))
    return sample_height(eta0, rate0, eta1, rate1, inv_cell, b00, b10, b01, b11, x, y)


@njit(cache=True)
def _piece(acc, area, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z, d0, d1, d2, nx, ny, nz):
    """Add one wet piece: int d n dA and (int u d dA) x n, body frame (rho g applied later)."""
    dc = (d0 + d1 + d2) / 3.0
    w = area * dc
    acc[0] += w * nx
    acc[1] += w * ny
    acc[2] += w * nz
    # int_T u d dA = A/12 (sum u_i d_i + 9 u_c d_c), u, d linear on the piece
    s = area / 12.0
    mx = s * (u0x * d0 + u1x * d1 + u2x * d2 + 3.0 * (u0x + u1x + u2x) * dc)
    my = s * (u0y * d0 + u1y * d1 + u2y * d2 + 3.0 * (u0y + u1y + u2y) * dc)
    mz = s * (u0z * d0 + u1z * d1 + u2z * d2 + 3.0 * (u0z + u1z + u2z) * dc)
    acc[3] += my * nz - mz * ny
    acc[4] += mz * nx - mx * nz
    acc[5] += mx * ny - my * nx
    acc[6] += area


@njit(cache=True, inline='always')
def hull_in_window(rot, px, py, params, winfo):
    """True when the hull's rotated bounding box lies inside the window (all samples too)."""
    inv_cell = 1.0 / params[P_CELL]
    for k in range(2):
        centre = px if k == 0 else py
        half = 0.0
        for m in range(3):
            centre += rot[k, m] * params[P_BOX_CENTER + m]
            half += abs(rot[k, m]) * params[P_BOX_HALF + m]
        origin = winfo[W_J0] if k == 0 else winfo[W_I0]
        last = (winfo[W_NX] if k == 0 else winfo[W_NY]) - 1.0
        # written so that a non-finite pose answers False (never index the window with NaN)
        if not ((centre - half) * inv_cell - origin >= 0.0
                and (centre + half) * inv_cell - origin < last):
            return False
    return True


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


@njit(cache=True, fastmath=_SUM_FASTMATH)
def hydrostatic_body(tri, verts, rot, px, py, pz, t, params, modes,
                     eta0, rate0, eta1, rate1, win, winfo, acc):
    """Pressure load at pose (rot, p) and time t, in the principal body frame.

    Writes acc[0:3] = F_body (N), acc[3:6] = torque about the COM, body frame (N m),
    acc[6] = wetted area (m^2).  ``win``/``winfo``: the ocean window (:func:`setup_window`,
    :func:`fill_window`); triangles above the surface bound are skipped unsampled.
    """
    for i in range(7):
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
    b00, b10, b01, b11 = hermite_basis(params, t)
    inv_cell = 1.0 / params[P_CELL]
    r00 = rot[0, 0]
    r01 = rot[0, 1]
    r02 = rot[0, 2]
    r10 = rot[1, 0]
    r11 = rot[1, 1]
    r12 = rot[1, 2]
    r20 = rot[2, 0]
    r21 = rot[2, 1]
    r22 = rot[2, 2]
    # the whole hull inside the filled window: its bound holds everywhere, no per-row checks
    all_in = use and hull_in_window(rot, px, py, params, winfo)
    zcut = zmax_in if all_in else max(zmax_in, zmax_out)
    if modes[M_HYDRO] == HYDRO_CENTROID and all_in:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_CENTROID)
        fx = 0.0
        fy = 0.0
        fz = 0.0
        mx = 0.0
        my = 0.0
        mz = 0.0
        wet = 0.0
        one = np.uint64(1)
        for a in range(n_tri):
            rx = tri[a, 0]
            ry = tri[a, 1]
            rz = tri[a, 2]
            z = pz + r20 * rx + r21 * ry + r22 * rz
            if z >= zmax_in:
                continue
            u = (px + r00 * rx + r01 * ry + r02 * rz) * inv_cell - j0
            v = (py + r10 * rx + r11 * ry + r12 * rz) * inv_cell - i0
            j = np.uint64(np.int64(u))        # u >= 0 here: plain truncation
            i = np.uint64(np.int64(v))
            ax = u - np.float64(j)
            ay = v - np.float64(i)
            d = sea - z + ((1.0 - ay) * ((1.0 - ax) * win[i, j] + ax * win[i, j + one])
                           + ay * ((1.0 - ax) * win[i + one, j] + ax * win[i + one, j + one]))
            wet += tri[a, 9] if d > 0.0 else 0.0           # thesis (2.19), branch-free
            d = max(d, 0.0)
            fx += d * tri[a, 3]
            fy += d * tri[a, 4]
            fz += d * tri[a, 5]
            mx += d * tri[a, 6]
            my += d * tri[a, 7]
            mz += d * tri[a, 8]
        acc[0] = fx
        acc[1] = fy
        acc[2] = fz
        acc[3] = mx
        acc[4] = my
        acc[5] = mz
        acc[6] = wet
    elif modes[M_HYDRO] == HYDRO_CENTROID:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_CENTROID)
        fx = 0.0
        fy = 0.0
        fz = 0.0
        mx = 0.0
        my = 0.0
        mz = 0.0
        wet = 0.0
        for a in range(n_tri):
            rx = tri[a, 0]
            ry = tri[a, 1]
            rz = tri[a, 2]
            z = pz + r20 * rx + r21 * ry + r22 * rz
            x = px + r00 * rx + r01 * ry + r02 * rz
            y = py + r10 * rx + r11 * ry + r12 * rz
            u = x * inv_cell - j0
            v = y * inv_cell - i0
            inside = (u >= 0.0) & (v >= 0.0) & (u < nxm1) & (v < nym1)
            if z >= (zmax_in if inside else zmax_out):
                continue            # certainly dry: above every wave it can meet
            d = sea - z
            if not flat:
                d += _surface(win, use, j0, i0, nxm1, nym1, eta0, rate0, eta1, rate1,
                              inv_cell, b00, b10, b01, b11, x, y)
            # thesis (2.19): F_a = -rho g d A n on a wet centroid (d > 0), torque r x F_a
            # (body-frame sums).  Branch-free: a mispredicted branch on d would wait for the
            # ocean sample; max(d, 0) lets the samples of several triangles overlap.
            wet += tri[a, 9] if d > 0.0 else 0.0
            d = max(d, 0.0)
            fx += d * tri[a, 3]
            fy += d * tri[a, 4]
            fz += d * tri[a, 5]
            mx += d * tri[a, 6]
            my += d * tri[a, 7]
            mz += d * tri[a, 8]
        acc[0] = fx
        acc[1] = fy
        acc[2] = fz
        acc[3] = mx
        acc[4] = my
        acc[5] = mz
        acc[6] = wet
    else:
        n_tri = active_rows(tri, rot, pz, zcut, params, T_KEY_LOWEST)
        for a in range(n_tri):
            rx = tri[a, 0]
            ry = tri[a, 1]
            rz = tri[a, 2]
            radius = tri[a, T_RADIUS]
            u = (px + r00 * rx + r01 * ry + r02 * rz) * inv_cell - j0
            v = (py + r10 * rx + r11 * ry + r12 * rz) * inv_cell - i0
            reach = radius * inv_cell
            inside = (u >= reach and v >= reach and u < nxm1 - reach and v < nym1 - reach)
            if pz + r20 * rx + r21 * ry + r22 * rz - radius >= (zmax_in if inside
                                                                else zmax_out):
                continue
            u0x = verts[a, 0]
            u0y = verts[a, 1]
            u0z = verts[a, 2]
            u1x = verts[a, 3]
            u1y = verts[a, 4]
            u1z = verts[a, 5]
            u2x = verts[a, 6]
            u2y = verts[a, 7]
            u2z = verts[a, 8]
            d0 = sea - (pz + r20 * u0x + r21 * u0y + r22 * u0z)
            d1 = sea - (pz + r20 * u1x + r21 * u1y + r22 * u1z)
            d2 = sea - (pz + r20 * u2x + r21 * u2y + r22 * u2z)
            if not flat:
                d0 += _surface(win, use, j0, i0, nxm1, nym1, eta0, rate0, eta1, rate1,
                               inv_cell, b00, b10, b01, b11,
                               px + r00 * u0x + r01 * u0y + r02 * u0z,
                               py + r10 * u0x + r11 * u0y + r12 * u0z)
                d1 += _surface(win, use, j0, i0, nxm1, nym1, eta0, rate0, eta1, rate1,
                               inv_cell, b00, b10, b01, b11,
                               px + r00 * u1x + r01 * u1y + r02 * u1z,
                               py + r10 * u1x + r11 * u1y + r12 * u1z)
                d2 += _surface(win, use, j0, i0, nxm1, nym1, eta0, rate0, eta1, rate1,
                               inv_cell, b00, b10, b01, b11,
                               px + r00 * u2x + r01 * u2y + r02 * u2z,
                               py + r10 * u2x + r11 * u2y + r12 * u2z)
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
                _piece(acc, area, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y, u2z,
                       d0, d1, d2, nx, ny, nz)
                continue
            # roll the odd vertex (the wet one of one, the dry one of two) to slot 0,
            # keeping the cyclic order and so the winding (Kerner 2015)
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
    rho_g = params[P_DENSITY] * params[P_GRAVITY]
    for i in range(6):
        acc[i] *= -rho_g


@njit(cache=True, inline='always')
def _evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot,
              acc):
    """Pressure load (body frame, into acc) at the state's pose and time; fills rot."""
    _state_matrix(state, rot)
    if win.shape[0] > 0:
        fill_window(win, winfo, params, eta0, rate0, eta1, rate1, state[S_TIME])
    hydrostatic_body(tri, verts, rot, state[S_POS], state[S_POS + 1], state[S_POS + 2],
                     state[S_TIME], params, modes, eta0, rate0, eta1, rate1, win, winfo, acc)


@njit(cache=True)
def make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo):
    """Set up the frame's ocean window; the (rows, columns) array to fill (maybe 0 x 0)."""
    samples = tri.shape[0] * (1 if modes[M_HYDRO] == HYDRO_CENTROID else 3)
    nodes = setup_window(state, params, modes, samples, eta0, rate0, eta1, rate1, rot, winfo)
    if nodes > 0:
        return np.empty((np.int64(winfo[W_NY]), np.int64(winfo[W_NX])))
    return np.empty((0, 0))


@njit(cache=True, nogil=True)
def hydrostatic_world(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, out):
    """Pressure force and torque about the COM (world) at the state's pose and time."""
    rot = np.empty((3, 3))
    acc = np.empty(7)
    winfo = np.zeros(WIN_INFO_SIZE)
    win = make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo)
    _evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot, acc)
    for i in range(3):
        out[O_FORCE + i] = rot[i, 0] * acc[0] + rot[i, 1] * acc[1] + rot[i, 2] * acc[2]
        out[O_TORQUE + i] = rot[i, 0] * acc[3] + rot[i, 1] * acc[4] + rot[i, 2] * acc[5]
    out[O_WET_AREA] = acc[6]


# --- the flows ------------------------------------------------------------------------------

@njit(cache=True, inline='always')
def _integrals_before(state, dt, params, modes, key_times, key_pos, rot, tp, tv):
    """Error integrals over a drift of dt, part 1; returns the heading error at its start.

    PID: ``int_0^dt (p_t(t + s) - p - v s) ds`` with the target by the trapezoid rule (exact
    for a constant or piecewise-linear target), clamped per axis (anti-windup).
    """
    t = state[S_TIME]
    if params[P_KI] != 0.0 or params[P_KI + 1] != 0.0 or params[P_KI + 2] != 0.0:
        _target(params, modes, key_times, key_pos, t, tp, tv)
        a0 = tp[0]
        a1 = tp[1]
        a2 = tp[2]
        _target(params, modes, key_times, key_pos, t + dt, tp, tv)
        limit = params[P_INTEGRAL_LIMIT]
        for i in range(3):
            target_mean = 0.5 * ((a0 if i == 0 else (a1 if i == 1 else a2)) + tp[i])
            value = state[S_INTEGRAL + i] + dt * (
                target_mean - state[S_POS + i] - 0.5 * dt * state[S_VEL + i])
            if limit > 0.0:
                value = min(max(value, -limit), limit)   # anti-windup
            state[S_INTEGRAL + i] = value
    _state_matrix(state, rot)
    return wrap_angle(params[P_HEADING_TARGET] - _yaw(rot, params))


@njit(cache=True, inline='always')
def _integrals_after(state, dt, params, rot, e0):
    """Error integrals, part 2: heading error integral by the trapezoid rule over the drift."""
    _state_matrix(state, rot)
    e1 = wrap_angle(params[P_HEADING_TARGET] - _yaw(rot, params))
    state[S_HEADING] += 0.5 * dt * (e0 + e1)


@njit(cache=True, inline='always')
def _drift(state, dt, params, modes, rot):
    """Positions, rotation and ocean time advance by dt, velocities frozen (2.8, 2.10)."""
    for i in range(3):
        state[S_POS + i] += state[S_VEL + i] * dt          # thesis (2.8)
    if modes[M_ROTATION] == ROTATION_THESIS:
        _rotate_world(state, state[S_OMEGA], state[S_OMEGA + 1], state[S_OMEGA + 2], dt)
    else:
        _free_drift(state, dt, params, rot)
    state[S_TIME] += dt


@njit(cache=True, inline='always')
def _body_turn(qx, qy, qz, qw, p0, p1, p2, axis, angle):
    """Turn about principal body axis ``axis`` by ``angle``: q <- q (x) exp, Pi <- E^T Pi.

    Pi = R^T L is the body-frame angular momentum (its ``axis`` component is unchanged).
    """
    sh = math.sin(0.5 * angle)
    ch = math.cos(0.5 * angle)
    s = 2.0 * sh * ch                                  # sin(angle)
    c = 1.0 - 2.0 * sh * sh                            # cos(angle)
    if axis == 0:
        qx, qy, qz, qw = quat_multiply(qx, qy, qz, qw, sh, 0.0, 0.0, ch)
        p1, p2 = c * p1 + s * p2, c * p2 - s * p1
    elif axis == 1:
        qx, qy, qz, qw = quat_multiply(qx, qy, qz, qw, 0.0, sh, 0.0, ch)
        p0, p2 = c * p0 - s * p2, s * p0 + c * p2
    else:
        qx, qy, qz, qw = quat_multiply(qx, qy, qz, qw, 0.0, 0.0, sh, ch)
        p0, p1 = c * p0 + s * p1, c * p1 - s * p0
    return qx, qy, qz, qw, p0, p1, p2


@njit(cache=True, inline='always')
def _free_drift(state, dt, params, rot):
    """Free rigid body for dt with world L fixed: T1(dt/2) T2(dt/2) T3(dt) T2(dt/2) T1(dt/2).

    T_i = Pi_i^2 / (2 I_i) is a rotation about principal axis i at rate Pi_i / I_i (exact);
    the symmetric sequence is second order, conserves L exactly and the energy to O(dt^2).
    """
    _state_matrix(state, rot)
    lx = state[S_MOMENTUM]
    ly = state[S_MOMENTUM + 1]
    lz = state[S_MOMENTUM + 2]
    p0 = rot[0, 0] * lx + rot[1, 0] * ly + rot[2, 0] * lz     # Pi = R^T L
    p1 = rot[0, 1] * lx + rot[1, 1] * ly + rot[2, 1] * lz
    p2 = rot[0, 2] * lx + rot[1, 2] * ly + rot[2, 2] * lz
    qx = state[S_QUAT]
    qy = state[S_QUAT + 1]
    qz = state[S_QUAT + 2]
    qw = state[S_QUAT + 3]
    i0 = params[P_INV_INERTIA] * dt
    i1 = params[P_INV_INERTIA + 1] * dt
    i2 = params[P_INV_INERTIA + 2] * dt
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 0, 0.5 * p0 * i0)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 1, 0.5 * p1 * i1)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 2, p2 * i2)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 1, 0.5 * p1 * i1)
    qx, qy, qz, qw, p0, p1, p2 = _body_turn(qx, qy, qz, qw, p0, p1, p2, 0, 0.5 * p0 * i0)
    inv = 1.0 / math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    state[S_QUAT] = qx * inv
    state[S_QUAT + 1] = qy * inv
    state[S_QUAT + 2] = qz * inv
    state[S_QUAT + 3] = qw * inv


@njit(cache=True, inline='always')
def _velocity_flow(state, dt, fraction, params, modes, key_times, key_pos, rot, tp, tv):
    """Exact flow over dt of the linear velocity terms (PID derivative, damping, heading kd).

    ``fraction`` is dt / h, for the per-solver-step angular damping (1 - c)^fraction.
    """
    mass = params[P_MASS]
    c_lin = params[P_LINEAR_DAMPING]
    have_kd = params[P_KD] != 0.0 or params[P_KD + 1] != 0.0 or params[P_KD + 2] != 0.0
    if have_kd or c_lin != 0.0:
        _target(params, modes, key_times, key_pos, state[S_TIME], tp, tv)
        for i in range(3):
            kd_m = params[P_KD + i] / mass
            rate = kd_m + c_lin
            if rate > 0.0:
                v_inf = kd_m * tv[i] / rate
                state[S_VEL + i] = v_inf + (state[S_VEL + i] - v_inf) * math.exp(-rate * dt)
    momentum = modes[M_ROTATION] == ROTATION_MOMENTUM
    c_ang = params[P_ANGULAR_DAMPING]
    if c_ang > 0.0:
        factor = 0.0 if c_ang >= 1.0 else math.exp(fraction * math.log1p(-c_ang))
        base = S_MOMENTUM if momentum else S_OMEGA
        for i in range(3):
            state[base + i] *= factor
    kd_h = params[P_HEADING_KD]
    if kd_h > 0.0:
        _state_matrix(state, rot)
        ux, uy, uz = world_inverse_inertia_apply(rot, params, 0.0, 0.0, 1.0)  # I_w^-1 e_z
        growth = math.expm1(-kd_h * uz * dt)    # exp(lambda dt) - 1, lambda = -kd u_z
        if momentum:
            wz = ux * state[S_MOMENTUM] + uy * state[S_MOMENTUM + 1] + uz * state[
                S_MOMENTUM + 2]
            state[S_MOMENTUM + 2] += growth * wz / uz
        else:
            scale = growth * state[S_OMEGA + 2] / uz
            state[S_OMEGA] += scale * ux
            state[S_OMEGA + 1] += scale * uy
            state[S_OMEGA + 2] += scale * uz


@njit(cache=True, inline='always')
def _control(state, params, modes, key_times, key_pos, rot, tp, tv, control):
    """PID (2.24) position and integral force and the heading torque at the current pose.

    control[0:3] = force (N, world), control[3] = torque about world z (N m).  The velocity
    terms (kd) are exact flows in :func:`_velocity_flow`.
    """
    _target(params, modes, key_times, key_pos, state[S_TIME], tp, tv)
    for i in range(3):
        control[i] = (params[P_KP + i] * (tp[i] - state[S_POS + i])
                      + params[P_KI + i] * state[S_INTEGRAL + i])
    _state_matrix(state, rot)
    error = wrap_angle(params[P_HEADING_TARGET] - _yaw(rot, params))
    control[3] = params[P_HEADING_KP] * error + params[P_HEADING_KI] * state[S_HEADING]


@njit(cache=True, inline='always')
def _kick(state, dt, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot, acc,
          control):
    """Velocities change by dt under the forces at the frozen pose and time (2.9, 2.11)."""
    _evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot, acc)
    mass = params[P_MASS]
    g = params[P_GRAVITY]
    fx = rot[0, 0] * acc[0] + rot[0, 1] * acc[1] + rot[0, 2] * acc[2]
    fy = rot[1, 0] * acc[0] + rot[1, 1] * acc[1] + rot[1, 2] * acc[2]
    fz = rot[2, 0] * acc[0] + rot[2, 1] * acc[1] + rot[2, 2] * acc[2] - mass * g
    tx = rot[0, 0] * acc[3] + rot[0, 1] * acc[4] + rot[0, 2] * acc[5]
    ty = rot[1, 0] * acc[3] + rot[1, 1] * acc[4] + rot[1, 2] * acc[5]
    tz = rot[2, 0] * acc[3] + rot[2, 1] * acc[4] + rot[2, 2] * acc[5]
    # per-centroid gravity torque: (R sum m_a r_a) x (0, 0, -g)  (~0 about the COM)
    sx = (rot[0, 0] * params[P_FIRST_MOMENT] + rot[0, 1] * params[P_FIRST_MOMENT + 1]
          + rot[0, 2] * params[P_FIRST_MOMENT + 2])
    sy = (rot[1, 0] * params[P_FIRST_MOMENT] + rot[1, 1] * params[P_FIRST_MOMENT + 1]
          + rot[1, 2] * params[P_FIRST_MOMENT + 2])
    tx += -sy * g
    ty += sx * g
    fx += control[0]                     # PID position + integral terms (zero when off)
    fy += control[1]
    fz += control[2]
    tz += control[3]                     # heading torque
    inv_m = dt / mass
    state[S_VEL] += fx * inv_m                               # thesis (2.9)
    state[S_VEL + 1] += fy * inv_m
    state[S_VEL + 2] += fz * inv_m
    if modes[M_ROTATION] == ROTATION_THESIS:
        ax, ay, az = world_inverse_inertia_apply(rot, params, tx, ty, tz)
        state[S_OMEGA] += ax * dt                            # thesis (2.5)
        state[S_OMEGA + 1] += ay * dt
        state[S_OMEGA + 2] += az * dt
    else:
        state[S_MOMENTUM] += tx * dt                         # L += tau dt
        state[S_MOMENTUM + 1] += ty * dt
        state[S_MOMENTUM + 2] += tz * dt


@njit(cache=True)
def sync_angular(state, params, modes, rot):
    """Make omega and L consistent (L = I_w omega) from the mode's own variable."""
    _state_matrix(state, rot)
    if modes[M_ROTATION] == ROTATION_THESIS:
        lx, ly, lz = world_inertia_apply(rot, params, state[S_OMEGA], state[S_OMEGA + 1],
                                         state[S_OMEGA + 2])
        state[S_MOMENTUM] = lx
        state[S_MOMENTUM + 1] = ly
        state[S_MOMENTUM + 2] = lz
    else:
        wx, wy, wz = world_inverse_inertia_apply(rot, params, state[S_MOMENTUM],
                                                 state[S_MOMENTUM + 1], state[S_MOMENTUM + 2])
        state[S_OMEGA] = wx
        state[S_OMEGA + 1] = wy
        state[S_OMEGA + 2] = wz


@njit(cache=True, nogil=True)
def advance_frame(state, tri, verts, params, modes, drift_coef, kick_coef, key_times, key_pos,
                  eta0, rate0, eta1, rate1, out):
    """Advance ``state`` in place by ``modes[M_SUBSTEPS]`` solver steps; fill ``out``.

    ``state`` (STATE_SIZE,), ``tri`` (F, TRI_COLS), ``verts`` (F, 9) principal-frame vertex
    offsets (used by the clipped method), ``params`` (PARAM_SIZE,), ``modes`` (MODE_SIZE,)
    int64, ``drift_coef``/``kick_coef`` the stage coefficients of one solver step,
    ``key_times`` (K,) / ``key_pos`` (K, 3) the keyframe trajectory, ``eta*``/``rate*`` the
    ocean grids at P_GRID_T0 / P_GRID_T1 (excluding sea level).  ``out`` gets the hydrostatic
    force and torque about the COM (world) at the end state.  Releases the GIL (several
    simulations can run in threads).
    """
    rot = np.empty((3, 3))
    acc = np.empty(7)
    tp = np.empty(3)
    tv = np.empty(3)
    control = np.zeros(4)
    winfo = np.zeros(WIN_INFO_SIZE)
    win = make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo)
    h = params[P_STEP]
    n_stage = drift_coef.shape[0]
    evaluations = 0
    # What is switched on, decided once per frame: the guards are loop-invariant, so the
    # compiler hoists them and a switched-off controller costs nothing in the loop.
    need_integral = (params[P_KI] != 0.0 or params[P_KI + 1] != 0.0 or params[P_KI + 2] != 0.0
                     or params[P_HEADING_KI] != 0.0)
    need_heading_integral = params[P_HEADING_KI] != 0.0
    need_control = (need_integral or params[P_KP] != 0.0 or params[P_KP + 1] != 0.0
                    or params[P_KP + 2] != 0.0 or params[P_HEADING_KP] != 0.0)
    need_flow = (params[P_KD] != 0.0 or params[P_KD + 1] != 0.0 or params[P_KD + 2] != 0.0
                 or params[P_LINEAR_DAMPING] != 0.0 or params[P_ANGULAR_DAMPING] != 0.0
                 or params[P_HEADING_KD] != 0.0)
    sync_angular(state, params, modes, rot)
    for _ in range(modes[M_SUBSTEPS]):
        for k in range(n_stage):
            dc = drift_coef[k]
            if dc != 0.0:
                dt = dc * h
                e0 = 0.0
                if need_integral:
                    e0 = _integrals_before(state, dt, params, modes, key_times, key_pos, rot,
                                           tp, tv)
                _drift(state, dt, params, modes, rot)
                if need_heading_integral:
                    _integrals_after(state, dt, params, rot, e0)
            kc = kick_coef[k]
            if kc != 0.0:
                half = 0.5 * kc
                if need_flow:
                    _velocity_flow(state, half * h, half, params, modes, key_times, key_pos,
                                   rot, tp, tv)
                if need_control:
                    _control(state, params, modes, key_times, key_pos, rot, tp, tv, control)
                _kick(state, kc * h, tri, verts, params, modes, eta0, rate0, eta1, rate1, win,
                      winfo, rot, acc, control)
                if need_flow:
                    _velocity_flow(state, half * h, half, params, modes, key_times, key_pos,
                                   rot, tp, tv)
                evaluations += 1
    sync_angular(state, params, modes, rot)
    _evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo, rot, acc)
    for i in range(3):
        out[O_FORCE + i] = rot[i, 0] * acc[0] + rot[i, 1] * acc[1] + rot[i, 2] * acc[2]
        out[O_TORQUE + i] = rot[i, 0] * acc[3] + rot[i, 1] * acc[4] + rot[i, 2] * acc[5]
    out[O_WET_AREA] = acc[6]
    out[O_EVALUATIONS] = float((evaluations + 1) * tri.shape[0])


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
