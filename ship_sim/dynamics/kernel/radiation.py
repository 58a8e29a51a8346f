"""Linear seakeeping terms of the kernel (``hydrodynamics.model: linear``): Cummins' equation.

    (M + A_inf) nu' + mu = F_hydrostatic + F_exc + F_viscous + F_other,
    mu = C_r z,   z' = A_r z + B_r nu                    (Cummins 1962; Perez & Fossen 2008)

nu = (v, omega) is the generalised velocity about the centre of mass in the principal body
frame, z the radiation states (``state[STATE_SIZE:]``), mu the memory (radiation) force.
The solver's kick stays the velocity update of the splitting and the radiation states are a
second linear flow driven by nu, so each kick becomes the symmetric sequence

    z <- Phi_k z + Gamma_k nu   (exact flow of z over half the kick, nu frozen)
    nu <- nu + dt (M + A_inf)^-1 (F - C_r z)         (the kick, z frozen)
    z <- Phi_k z + Gamma_k nu

(Strang splitting of the joint linear system, second order and time-symmetric like the
velocity flows of :func:`ship_sim.dynamics.kernel.terms.velocity_flow`).  Phi_k =
exp(A_r dt_k), Gamma_k = A_r^-1 (Phi_k - I) B_r are computed once per configuration by
:mod:`ship_sim.seakeeping.timedomain`, in the real modal form of each mode pair's block
(1 x 1 and 2 x 2 blocks) and stored as lists of their non-zero terms, so a flow costs a few
multiplications per state; the radiation model works in model axes (turned by the yaw).
F_exc (Froude-Krylov + diffraction, linear) is given at the frame's two ends with its time
derivative and interpolated by cubic Hermite at each kick's time (the sum over the sea's
components at the two ends is :func:`excitation_sums`, one compiled call per frame); the
quadratic viscous roll damping -(b1 + b2 |p|) p acts about the model x axis.
The added mass makes the kick's mass matrix a full 6 x 6 one; its inverse is packed in the
principal frame.  The linear terms act in the seakeeping frame, the model axes turned by the
ship's yaw alone (as linear theory about the mean attitude has it; turning them with the roll
and pitch too would add spurious second-order forces, e.g. a mean surge force from the heave
excitation times the pitch, which the free surge would integrate into a drift):
dnu_world = S6 (M + A_inf)^-1 S6^T F_world dt, S the yaw rotation.  Coriolis terms of the
added mass are neglected (linear theory); so is the change of the rigid inertia's axes with
roll and pitch inside the kick (small angles).
"""
from __future__ import annotations

import math

from numba import njit

from ship_sim.dynamics.kernel.rigid import (state_matrix, world_inertia_apply,
                                            world_inverse_inertia_apply)
from ship_sim.dynamics.layout import (H_AXES, H_EXC0, H_EXC1, H_EXC_RATE0, H_EXC_RATE1,
                                      H_EXC_T0, H_EXC_T1, H_INV_MASS, H_N_STATES,
                                      H_ROLL_AXIS, H_ROLL_LINEAR, H_ROLL_QUADRATIC, HYDRO_SIZE,
                                      M_ROTATION, P_BOW, PARAM_SIZE, ROTATION_MOMENTUM,
                                      S_MOMENTUM, S_OMEGA, S_TIME, S_VEL, STATE_SIZE)
from ship_sim.geometry.rotation import rotate
from ship_sim.ocean.sampler import hermite_weights

#: First index of the hydrodynamics block in the parameter vector.
BASE = PARAM_SIZE


@njit(cache=True, inline='always')
def state_count(params):
    """Number of radiation states n (0: no memory term)."""
    return int(params[BASE + H_N_STATES])


@njit(cache=True, inline='always')
def _world_omega(state, params, modes, rot):
    """The angular velocity from the mode's own variable (L in the momentum mode)."""
    if modes[M_ROTATION] == ROTATION_MOMENTUM:
        return world_inverse_inertia_apply(rot, params, state[S_MOMENTUM],
                                           state[S_MOMENTUM + 1], state[S_MOMENTUM + 2])
    return state[S_OMEGA], state[S_OMEGA + 1], state[S_OMEGA + 2]


@njit(cache=True, inline='always')
def heading(params, rot):
    """(cos, sin) of the ship's yaw: the bow's horizontal direction in the world."""
    bx, by, _ = rotate(rot, params[P_BOW], params[P_BOW + 1], params[P_BOW + 2])
    norm = math.hypot(bx, by)
    if norm == 0.0:
        return 1.0, 0.0
    return bx / norm, by / norm


@njit(cache=True, inline='always')
def to_seakeeping(params, c, s, x, y, z):
    """A world vector in the seakeeping frame (the model axes turned by the yaw only),
    principal components (as the database's matrices are packed)."""
    m0 = c * x + s * y
    m1 = c * y - s * x
    a = BASE + H_AXES
    return (params[a] * m0 + params[a + 3] * m1 + params[a + 6] * z,
            params[a + 1] * m0 + params[a + 4] * m1 + params[a + 7] * z,
            params[a + 2] * m0 + params[a + 5] * m1 + params[a + 8] * z)


@njit(cache=True, inline='always')
def from_seakeeping(params, c, s, x, y, z):
    """The inverse of :func:`to_seakeeping`."""
    a = BASE + H_AXES
    m0 = params[a] * x + params[a + 1] * y + params[a + 2] * z
    m1 = params[a + 3] * x + params[a + 4] * y + params[a + 5] * z
    m2 = params[a + 6] * x + params[a + 7] * y + params[a + 8] * z
    return c * m0 - s * m1, s * m0 + c * m1, m2


@njit(cache=True, inline='always')
def body_velocity(state, params, modes, rot, nu):
    """nu = (v, omega) in the seakeeping frame; rot must hold the current rotation."""
    c, s = heading(params, rot)
    nu[0], nu[1], nu[2] = to_seakeeping(params, c, s, state[S_VEL], state[S_VEL + 1],
                                        state[S_VEL + 2])
    wx, wy, wz = _world_omega(state, params, modes, rot)
    nu[3], nu[4], nu[5] = to_seakeeping(params, c, s, wx, wy, wz)


@njit(cache=True, inline='always')
def model_velocity(state, params, modes, rot, nu):
    """nu = (v, omega) in the seakeeping frame, model-axes components (the radiation model's
    own axes); rot must hold the current rotation."""
    c, s = heading(params, rot)
    vx = state[S_VEL]
    vy = state[S_VEL + 1]
    nu[0] = c * vx + s * vy
    nu[1] = c * vy - s * vx
    nu[2] = state[S_VEL + 2]
    wx, wy, wz = _world_omega(state, params, modes, rot)
    nu[3] = c * wx + s * wy
    nu[4] = c * wy - s * wx
    nu[5] = wz


@njit(cache=True, inline='always')
def _term_counts(params):
    """(start, n_phi, n_gamma, n_c) of the sparse radiation model after the fixed header."""
    head = BASE + HYDRO_SIZE
    return head + 3, int(params[head]), int(params[head + 1]), int(params[head + 2])


@njit(cache=True, inline='always')
def radiation_flow(state, params, modes, rot, stage, nu, zbuf):
    """Exact flow of the radiation states over half of stage ``stage``'s kick, nu frozen:
    z <- Phi_k z + Gamma_k nu over the model's non-zero terms (real modal form: Phi_k has
    1 x 1 and 2 x 2 blocks, Gamma_k one input per state)."""
    n = state_count(params)
    if n == 0:
        return
    state_matrix(state, rot)
    model_velocity(state, params, modes, rot, nu)
    at, n_phi, n_gamma, n_c = _term_counts(params)
    phi_rows = at
    phi_cols = phi_rows + n_phi
    gamma_rows = phi_cols + n_phi
    gamma_modes = gamma_rows + n_gamma
    values = gamma_modes + n_gamma + 3 * n_c + stage * (n_phi + n_gamma)
    for i in range(n):
        zbuf[i] = 0.0
    for t in range(n_phi):
        zbuf[int(params[phi_rows + t])] += (params[values + t]
                                            * state[STATE_SIZE + int(params[phi_cols + t])])
    values += n_phi
    for t in range(n_gamma):
        zbuf[int(params[gamma_rows + t])] += params[values + t] * nu[int(params[gamma_modes + t])]
    for i in range(n):
        state[STATE_SIZE + i] = zbuf[i]


@njit(cache=True, inline='always')
def linear_apply_load(state, dt, params, modes, rot, fx, fy, fz, tx, ty, tz, nu, load):
    """The kick of the linear model: nu += dt (M + A_inf)^-1 (F + F_exc - C_r z + F_roll).

    ``fx .. tz``: the world force and torque about the COM of the still-water pressure,
    gravity and controller; ``rot`` the current rotation.
    """
    c, s = heading(params, rot)
    load[0], load[1], load[2] = to_seakeeping(params, c, s, fx, fy, fz)
    load[3], load[4], load[5] = to_seakeeping(params, c, s, tx, ty, tz)
    # wave excitation, cubic Hermite in time between the frame's ends
    h00, h10, h01, h11 = hermite_weights(params[BASE + H_EXC_T0], params[BASE + H_EXC_T1],
                                         state[S_TIME])
    for i in range(6):
        load[i] += (h00 * params[BASE + H_EXC0 + i] + h10 * params[BASE + H_EXC_RATE0 + i]
                    + h01 * params[BASE + H_EXC1 + i] + h11 * params[BASE + H_EXC_RATE1 + i])
    # radiation memory force mu = C_r z (model axes; nu is its scratch here)
    if state_count(params) > 0:
        at, n_phi, n_gamma, n_c = _term_counts(params)
        modes_at = at + 2 * n_phi + 2 * n_gamma
        for i in range(6):
            nu[i] = 0.0
        for t in range(n_c):
            nu[int(params[modes_at + t])] += (
                params[modes_at + 2 * n_c + t]
                * state[STATE_SIZE + int(params[modes_at + n_c + t])])
        m0, m1, m2 = to_seakeeping(params, 1.0, 0.0, nu[0], nu[1], nu[2])   # -> principal
        m3, m4, m5 = to_seakeeping(params, 1.0, 0.0, nu[3], nu[4], nu[5])
        load[0] -= m0
        load[1] -= m1
        load[2] -= m2
        load[3] -= m3
        load[4] -= m4
        load[5] -= m5
    # viscous roll damping about the model x axis (quadratic; Ikeda 1978 / fraction of critical)
    body_velocity(state, params, modes, rot, nu)
    b1 = params[BASE + H_ROLL_LINEAR]
    b2 = params[BASE + H_ROLL_QUADRATIC]
    if b1 != 0.0 or b2 != 0.0:
        ax = params[BASE + H_ROLL_AXIS]
        ay = params[BASE + H_ROLL_AXIS + 1]
        az = params[BASE + H_ROLL_AXIS + 2]
        p = ax * nu[3] + ay * nu[4] + az * nu[5]
        moment = -(b1 + b2 * abs(p)) * p
        load[3] += moment * ax
        load[4] += moment * ay
        load[5] += moment * az
    # dnu = (M + A_inf)^-1 load dt, principal frame -> world
    for i in range(6):
        value = 0.0
        for j in range(6):
            value += params[BASE + H_INV_MASS + 6 * i + j] * load[j]
        nu[i] = value * dt
    dvx, dvy, dvz = from_seakeeping(params, c, s, nu[0], nu[1], nu[2])
    dwx, dwy, dwz = from_seakeeping(params, c, s, nu[3], nu[4], nu[5])
    state[S_VEL] += dvx
    state[S_VEL + 1] += dvy
    state[S_VEL + 2] += dvz
    wx, wy, wz = _world_omega(state, params, modes, rot)
    wx += dwx
    wy += dwy
    wz += dwz
    state[S_OMEGA] = wx
    state[S_OMEGA + 1] = wy
    state[S_OMEGA + 2] = wz
    if modes[M_ROTATION] == ROTATION_MOMENTUM:
        # the free drift turns at omega: keep L = I_w omega (rigid inertia; the added
        # inertia's gyroscopic term is second order and neglected)
        lx, ly, lz = world_inertia_apply(rot, params, wx, wy, wz)
        state[S_MOMENTUM] = lx
        state[S_MOMENTUM + 1] = ly
        state[S_MOMENTUM + 2] = lz


# --- the wave excitation's sum over the sea's components, once per frame ---------------------

@njit(cache=True, inline='always')
def _heading_weights(headings, heading):
    """(lo, hi, f): X at ``heading`` (rad, in [0, 2 pi)) is (1 - f) X[lo] + f X[hi], linear
    and periodic between the table's ascending headings."""
    nd = headings.shape[0]
    if nd == 1:
        return 0, 0, 0.0
    if heading < headings[0]:
        lo = nd - 1
        heading += 2.0 * math.pi
    else:
        lo = 0
        while lo + 1 < nd and headings[lo + 1] <= heading:
            lo += 1
    hi = (lo + 1) % nd
    upper = headings[hi] if lo < nd - 1 else headings[0] + 2.0 * math.pi
    return lo, hi, (heading - headings[lo]) / (upper - headings[lo])


@njit(cache=True)
def excitation_sums(amplitude, kx, ky, omega, direction, iw, iw1, fw, table, headings, yaw,
                    t0, x0, y0, t1, x1, y1, vx, vy, out):
    """F_exc = Re sum_c X(w_c, beta_c - yaw) a_c exp(i (k_c . x - w_c t)) and its time
    derivative (the ship moving at (vx, vy)) at (t0, x0, y0) and (t1, x1, y1), model axes.

    ``table`` (W, D, 6) complex X, ``headings`` (D,) ascending in [0, 2 pi); per component
    its frequency's table rows ``iw``, ``iw1`` and weight ``fw`` (linear in omega).
    ``out`` (24,): F0, dF0/dt, F1, dF1/dt.
    """
    for i in range(24):
        out[i] = 0.0
    two_pi = 2.0 * math.pi
    for c in range(amplitude.shape[0]):
        heading = (direction[c] - yaw) % two_pi
        lo, hi, fh = _heading_weights(headings, heading)
        w0 = (1.0 - fw[c]) * (1.0 - fh)
        w1 = (1.0 - fw[c]) * fh
        w2 = fw[c] * (1.0 - fh)
        w3 = fw[c] * fh
        rate = kx[c] * vx + ky[c] * vy - omega[c]
        phase0 = kx[c] * x0 + ky[c] * y0 - omega[c] * t0
        phase1 = kx[c] * x1 + ky[c] * y1 - omega[c] * t1
        a0 = amplitude[c] * complex(math.cos(phase0), math.sin(phase0))
        a1 = amplitude[c] * complex(math.cos(phase1), math.sin(phase1))
        for m in range(6):
            x = (w0 * table[iw[c], lo, m] + w1 * table[iw[c], hi, m]
                 + w2 * table[iw1[c], lo, m] + w3 * table[iw1[c], hi, m])
            f0 = a0 * x
            f1 = a1 * x
            out[m] += f0.real
            out[6 + m] -= rate * f0.imag            # Re(i rate f) = -rate Im f
            out[12 + m] += f1.real
            out[18 + m] -= rate * f1.imag
