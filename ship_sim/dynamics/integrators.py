"""Solver methods of thesis §2.1: the leapfrog step (2.13) and its compositions (2.14).

A solver step of size ``h`` is a palindromic sequence of *drifts* (position, rotation and ocean
time advance with the velocities frozen) and *kicks* (velocities change with the positions
frozen).  The kernel (:func:`ship_sim.dynamics.kernel.advance_frame`) executes such a
sequence; this module only builds the coefficients.

``'leapfrog'`` (2.13)
    drift h/2, kick h, drift h/2: symmetric, order 2.
``'composition4'`` (2.14)
    ``S(A h) S(A h) S(B h) S(A h) S(A h)``, ``A = 1/(4 - 4^(1/3))``, ``B = 1 - 4 A`` (one negative
    sub-step).  The thesis calls it its "sixth-order" solver (``'sixth'`` is accepted as an
    alias), but this is Suzuki's (1990) *fourth*-order composition: it cancels the h^3 error of
    a symmetric second-order step and leaves the h^5 term.  The tests measure 4.
``'composition6'``
    The same five-fold composition applied once more to the fourth-order step, with
    ``p6 = 1/(4 - 4^(1/5))``: 25 kicks per step, order 6 (measured).

Adjacent drifts are merged into one only when the caller says the drift is an exact flow
(``merge_drifts``); an approximate drift (the free-rigid-body splitting of the ``momentum``
rotation mode) must not be merged or the composition loses its order.
"""
from __future__ import annotations

import math

import numpy as np

from ship_sim.errors import ParameterError

#: Suzuki/Yoshida fourth-order composition coefficients, thesis (2.14).
A4 = 1.0 / (4.0 - 4.0 ** (1.0 / 3.0))
B4 = 1.0 - 4.0 * A4
#: The same construction one order up.
A6 = 1.0 / (4.0 - 4.0 ** (1.0 / 5.0))
B6 = 1.0 - 4.0 * A6

#: Method name -> (integer code used by the kernel, formal order).  'sixth' is the thesis' name
#: for the fourth-order composition.
METHODS = {
    'leapfrog': (0, 2),
    'composition4': (1, 4),
    'sixth': (1, 4),
    'composition6': (2, 6),
}


def canonical_method(name: str) -> str:
    """Resolve an alias ('sixth' -> 'composition4') or raise ParameterError."""
    if name not in METHODS:
        raise ParameterError(f"parameter 'solver.method' expects one of "
                             f"{', '.join(METHODS)}, got {name!r}.")
    return 'composition4' if name == 'sixth' else name


def order(name: str) -> int:
    """Formal convergence order of a method (2, 4 or 6)."""
    return METHODS[canonical_method(name)][1]


def leapfrog_fractions(name: str) -> np.ndarray:
    """Sub-step sizes of one solver step as fractions of h: the leapfrog steps to compose.

    ``leapfrog`` -> [1]; ``composition4`` -> [A, A, B, A, A]; ``composition6`` -> the 25
    products of the two levels.  They always sum to 1.
    """
    method = canonical_method(name)
    base = np.array([1.0])
    if method in ('composition4', 'composition6'):
        base = np.array([A4, A4, B4, A4, A4])
    if method == 'composition6':
        outer = np.array([A6, A6, B6, A6, A6])
        base = (outer[:, None] * base[None, :]).ravel()
    return base


def stage_coefficients(name: str, merge_drifts: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """Drift and kick coefficients (fractions of h) of one solver step, thesis (2.13)/(2.14).

    Returns ``(drift, kick)`` of equal length K + 1; stage k drifts ``drift[k] h`` and then,
    if ``kick[k] != 0``, kicks ``kick[k] h``.  The last stage is a drift only (kick 0).  With
    ``merge_drifts`` the half drifts of neighbouring leapfrog steps are fused into one (exact
    when the drift is the exact flow of frozen velocities, as in the ``thesis`` rotation mode).
    """
    fractions = leapfrog_fractions(name)
    if merge_drifts:
        drift = np.empty(len(fractions) + 1)
        drift[0] = 0.5 * fractions[0]
        drift[1:-1] = 0.5 * (fractions[:-1] + fractions[1:])
        drift[-1] = 0.5 * fractions[-1]
        kick = np.append(fractions, 0.0)
    else:
        drift = np.repeat(0.5 * fractions, 2)
        kick = np.zeros_like(drift)
        kick[0::2] = fractions
        drift = np.append(drift, 0.0)
        kick = np.append(kick, 0.0)
    if not math.isclose(float(np.sum(drift)), 1.0, abs_tol=1e-12):
        raise AssertionError('drift coefficients must sum to 1')
    return np.ascontiguousarray(drift), np.ascontiguousarray(kick)


def force_evaluations_per_step(name: str) -> int:
    """Hydrostatic force evaluations (triangle passes) per solver step: 1, 5 or 25."""
    return int(len(leapfrog_fractions(name)))
