"""Radiation memory as a state-space model fitted in the frequency domain (Perez & Fossen 2008).

Cummins (1962): the radiation force of the past motion is the convolution mu(t) = int_0^t
K(t - tau) xdot(tau) dtau; Ogilvie (1964) relates its kernel to the database,
K^(j omega) = int K(t) e^{-j omega t} dt = B(omega) + j omega (A(omega) - A_inf).
Each coupled mode pair (i, j) with radiation damping gets a rational approximation

    K_ij(s) = P(s) / Q(s),  P(s) = p_{n-1} s^{n-1} + ... + p_1 s,  Q(s) = s^n + ... + q_0,

(zero at s = 0 and relative degree 1, the structure Perez & Fossen, "Time- vs.
frequency-domain identification of parametric radiation force models for marine structures
at zero speed", Modeling, Identification and Control 29(1), 2008, derive), fitted by linear
least squares with Sanathanan-Koerner re-weighting on frequencies scaled by the band's centre.
Poles found in the right half plane are reflected into the left one and the numerator refitted;
a pair whose stable fit still misses B(omega) by more than ``max_error`` is refused with its
error (:class:`FitError`).  The realisation (controllable canonical form, as scipy.signal.tf2ss) is
xdot_r = A_r z + B_r xdot_j, mu_i = C_r z, stacked block-diagonally into one model of all
pairs: z' = A z + B xdot, mu = C z.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from ship_sim.errors import ShipSimError
from ship_sim.seakeeping.database import Database, DOFS

#: Largest relative error of the fitted B(omega) accepted (max |B_fit - B| / max |B|).
MAX_ERROR = 0.05
#: Orders n tried, lowest first; the first whose error is below TARGET_ERROR is kept.
ORDERS = tuple(range(2, 13))
TARGET_ERROR = 0.02
#: A coupling pair is fitted if its peak |B_ij| exceeds this fraction of sqrt(B_ii B_jj) peaks.
COUPLING_THRESHOLD = 0.05
#: A mode whose peak damping B_ii stays below this fraction of omega_max M_ii (a damping ratio
#: of ~5e-7) radiates no waves -- the yaw of a body of revolution, whose B_66 is solver noise
#: of either sign (1e-4 kg m^2/s on the torus against 680 kg m^2 of inertia) -- and gets no
#: fit, nor do its couplings: B is positive semi-definite, so |B_ij| <= sqrt(B_ii B_jj).
NEGLIGIBLE_DAMPING = 1e-5
#: Weight of the added-mass (imaginary) part of K^ against the damping (real) part: A_inf and
#: the band's last A(omega) need not agree, and the check that counts is on B(omega).
IMAG_WEIGHT = 0.3
#: Sanathanan-Koerner iterations.
SK_ITERATIONS = 8


class FitError(ShipSimError):
    """A radiation state-space fit was refused (unstable, or too far from B(omega))."""


@dataclass(frozen=True)
class PairFit:
    """One fitted pair: transfer function numerator/denominator (in s) and its realisation."""

    pair: tuple  # (influenced i, radiating j), indices into DOFS
    numerator: np.ndarray  # highest power first, in s
    denominator: np.ndarray
    a: np.ndarray  # (n, n)
    b: np.ndarray  # (n,)
    c: np.ndarray  # (n,)
    error_b: float  # max |B_fit - B| / max |B| over the band
    error_a: float  # max |A_fit - A| / max |A - A_inf| over the band

    @property
    def order(self) -> int:
        return len(self.b)


@dataclass(frozen=True, eq=False)
class RadiationModel:
    """All pairs stacked: z' = A z + B xdot, mu = C z (xdot, mu 6-vectors in DOFS order)."""

    a: np.ndarray  # (n, n)
    b: np.ndarray  # (n, 6)
    c: np.ndarray  # (6, n)
    fits: dict = field(default_factory=dict)  # (i, j) -> PairFit

    @property
    def pairs(self) -> list:
        return sorted(self.fits)

    @property
    def errors(self) -> dict:
        return {pair: f.error_b for pair, f in self.fits.items()}

    @property
    def states(self) -> int:
        return self.a.shape[0]


def kernel_samples(db: Database, i: int, j: int) -> np.ndarray:
    """K^_ij(j omega) = B_ij + j omega (A_ij - A_inf,ij) at the database's frequencies."""
    w = db.omega
    return (db.radiation_damping[:, i, j]
            + 1j * w * (db.added_mass[:, i, j] - db.added_mass_inf[i, j]))


def _levy(w: np.ndarray, k: np.ndarray, n: int, weight: np.ndarray) -> tuple:
    """One weighted linear least-squares solve of P(jw) - K Q(jw) = 0 (Q monic, P(0) = 0)."""
    s = 1j * w
    cols = [s ** m for m in range(1, n)]  # p_1 .. p_{n-1}
    cols += [-k * s ** m for m in range(n)]  # q_0 .. q_{n-1}
    matrix = np.stack(cols, axis=1) * weight[:, None]
    rhs = k * s ** n * weight
    stacked = np.concatenate([matrix.real, IMAG_WEIGHT * matrix.imag])
    target = np.concatenate([rhs.real, IMAG_WEIGHT * rhs.imag])
    theta, *_ = np.linalg.lstsq(stacked, target, rcond=None)
    p = np.concatenate([theta[:n - 1][::-1], [0.0]])  # highest power first, p_0 = 0
    q = np.concatenate([[1.0], theta[n - 1:][::-1]])
    return p, q


def _numerator_for(w: np.ndarray, k: np.ndarray, q: np.ndarray, n: int) -> np.ndarray:
    """The numerator (P(0) = 0) that best fits K for a fixed denominator."""
    s = 1j * w
    qv = np.polyval(q, s)
    cols = np.stack([s ** m / qv for m in range(1, n)], axis=1)
    stacked = np.concatenate([cols.real, IMAG_WEIGHT * cols.imag])
    target = np.concatenate([k.real, IMAG_WEIGHT * k.imag])
    theta, *_ = np.linalg.lstsq(stacked, target, rcond=None)
    return np.concatenate([theta[::-1], [0.0]])


def _stable(q: np.ndarray) -> np.ndarray:
    """``q`` with every right-half-plane root reflected into the left half plane."""
    roots = np.roots(q)
    if np.all(roots.real < 0.0):
        return q
    roots = np.where(roots.real >= 0.0, -np.abs(roots.real) - 1e-9 + 1j * roots.imag, roots)
    return np.real(np.poly(roots))


def _errors(w, b, a_minus_inf, p, q) -> tuple[float, float]:
    fitted = np.polyval(p, 1j * w) / np.polyval(q, 1j * w)
    scale_b = max(float(np.max(np.abs(b))), 1e-300)
    scale_a = max(float(np.max(np.abs(a_minus_inf))), 1e-300)
    err_b = float(np.max(np.abs(fitted.real - b)) / scale_b)
    err_a = float(np.max(np.abs(fitted.imag / w - a_minus_inf)) / scale_a)
    return err_b, err_a


def _canonical(numerator: np.ndarray, denominator: np.ndarray) -> tuple:
    """Controllable canonical form (A, B, C) of a strictly proper numerator / denominator
    (highest power first), the form scipy.signal.tf2ss gives, without importing scipy.signal
    (a second of the linear model's start-up): A's first row -q_{n-1} .. -q_0 (q monic),
    ones below the diagonal, B = e_1, C the numerator padded to n coefficients."""
    q = np.asarray(denominator, float)
    q = q / q[0]
    n = len(q) - 1
    a = np.zeros((n, n))
    a[0, :] = -q[1:]
    a[1:, :-1] = np.eye(n - 1)
    b = np.zeros(n)
    b[0] = 1.0
    c = np.zeros(n)
    num = np.asarray(numerator, float) / float(np.asarray(denominator, float)[0])
    c[n - len(num):] = num
    return a, b, c


def fit_pair(omega, damping, added_minus_inf, pair=(2, 2), max_error: float = MAX_ERROR,
             orders=ORDERS) -> PairFit:
    """Fit one K_ij(s) to B(omega) and A(omega) - A_inf (arrays over ``omega``, rad/s)."""
    w = np.asarray(omega, float)
    b = np.asarray(damping, float)
    am = np.asarray(added_minus_inf, float)
    name = f'{DOFS[pair[0]]}-{DOFS[pair[1]]}'
    if not (np.all(np.isfinite(b)) and np.all(np.isfinite(am)) and np.all(w > 0.0)):
        raise FitError(f'the radiation fit of {name} needs finite B(omega), A(omega) at '
                       'positive frequencies.')
    w0 = float(np.sqrt(w.min() * w.max()))  # scale frequencies around the band's centre
    k_scale = max(float(np.max(np.abs(b + 1j * w * am))), 1e-300)
    ws = w / w0
    ks = (b + 1j * w * am) / k_scale
    best = None
    for n in orders:
        weight = np.ones_like(ws)
        q = None
        for _ in range(SK_ITERATIONS):  # Sanathanan-Koerner: divide by the last |Q(jw)|
            p, q = _levy(ws, ks, n, weight)
            weight = 1.0 / np.maximum(np.abs(np.polyval(q, 1j * ws)), 1e-12)
        q = _stable(q)
        p = _numerator_for(ws, ks, q, n)
        # back to s: K(s) = k_scale P(s/w0) / Q(s/w0), both multiplied by w0^n (Q stays
        # monic); coefficient idx (highest power first) of P multiplies s^(n-1-idx).
        p_s = k_scale * p * w0 ** (np.arange(n) + 1.0)
        q_s = q * w0 ** np.arange(n + 1.0)
        err_b, err_a = _errors(w, b, am, p_s, q_s)
        stable = bool(np.all(np.roots(q_s).real < 0.0))
        if stable and (best is None or err_b < best[0]):
            best = (err_b, err_a, p_s, q_s)
        if stable and err_b <= TARGET_ERROR:
            break
    if best is None or best[0] > max_error:
        error = best[0] if best is not None else float('nan')
        raise FitError(f'the radiation fit of {name} is refused: its best stable fit misses '
                       f'B(omega) by {100 * error:.1f} % (> {100 * max_error:g} %).')
    err_b, err_a, p_s, q_s = best
    a, bb, c = _canonical(p_s, q_s)
    return PairFit(tuple(pair), p_s, q_s, a, bb, c, err_b, err_a)


def realise(numerator, denominator, pair=(2, 2)) -> PairFit:
    """A user-given K(s) = numerator/denominator (highest power first) as a state-space block;
    :class:`FitError` if it is unstable or not strictly proper."""
    p = np.atleast_1d(np.asarray(numerator, float))
    q = np.atleast_1d(np.asarray(denominator, float))
    name = f'{DOFS[pair[0]]}-{DOFS[pair[1]]}'
    if len(p) >= len(q):
        raise FitError(f'the radiation model of {name} must be strictly proper (numerator '
                       f'degree {len(p) - 1} < denominator degree {len(q) - 1}).')
    poles = np.roots(q)
    if not np.all(poles.real < 0.0):
        worst = poles[np.argmax(poles.real)]
        raise FitError(f'the radiation model of {name} is refused: it is unstable (pole '
                       f'{worst.real:.3g}{worst.imag:+.3g}j in the right half plane).')
    a, bb, c = _canonical(p, q)
    return PairFit(tuple(pair), p, q, a, bb, c, float('nan'), float('nan'))


def coupled_pairs(db: Database, threshold: float = COUPLING_THRESHOLD) -> list[tuple]:
    """The (i, j) pairs worth a fit: diagonals with damping (more than
    :data:`NEGLIGIBLE_DAMPING`), couplings of two such modes above ``threshold``."""
    peak = np.max(np.abs(db.radiation_damping), axis=0)  # (6, 6)
    scale = float(np.max(db.omega)) * np.abs(np.diag(db.inertia))
    radiates = peak.diagonal() > NEGLIGIBLE_DAMPING * scale
    pairs = []
    for i in range(6):
        for j in range(6):
            ref = np.sqrt(peak[i, i] * peak[j, j])
            if not (radiates[i] and radiates[j]):
                continue
            if i == j and peak[i, i] > 0.0:
                pairs.append((i, j))
            elif i != j and ref > 0.0 and peak[i, j] > threshold * ref:
                pairs.append((i, j))
    return pairs


def fit_radiation(db: Database, max_error: float = MAX_ERROR,
                  pairs: Optional[list] = None) -> RadiationModel:
    """Fit every coupled pair of ``db`` and stack them (see the module docstring)."""
    pairs = coupled_pairs(db) if pairs is None else pairs
    fits = {}
    for i, j in pairs:
        # (j, i) gets its own fit: B_ij = B_ji holds in theory, on a coarse BEM mesh only to
        # ~25 % for the weak couplings.
        fits[(i, j)] = fit_pair(db.omega, db.radiation_damping[:, i, j],
                                db.added_mass[:, i, j] - db.added_mass_inf[i, j], (i, j),
                                max_error)
    n = sum(f.order for f in fits.values())
    a = np.zeros((n, n))
    b = np.zeros((n, 6))
    c = np.zeros((6, n))
    at = 0
    for (i, j), f in sorted(fits.items()):
        m = f.order
        a[at:at + m, at:at + m] = f.a
        b[at:at + m, j] = f.b
        c[i, at:at + m] = f.c
        at += m
    return RadiationModel(a, b, c, fits)


def kernel_response(model: RadiationModel, omega) -> np.ndarray:
    """K^(j omega) of the stacked model, (W, 6, 6) complex: C (j omega I - A)^-1 B."""
    w = np.atleast_1d(np.asarray(omega, float))
    eye = np.eye(model.states)
    out = np.empty((len(w), 6, 6), complex)
    for m, wm in enumerate(w):
        out[m] = model.c @ np.linalg.solve(1j * wm * eye - model.a, model.b)
    return out
