"""The time-domain seakeeping model (``hydrodynamics.model: linear``) made ready for the kernel.

From a hydrodynamic database (Capytaine's dataset layout: ``added_mass``,
``radiation_damping``, ``excitation_force`` over ``omega``, ``wave_direction`` and the six
rigid-body dofs about the centre of mass, model axes) this module builds

- the Cummins model (Cummins 1962): the infinite-frequency added mass A_inf (from the
  ``omega = inf`` row) and the radiation memory as a state-space model
  z' = A_r z + B_r nu, mu = C_r z fitted per coupled mode pair to
  K(jw) = B(w) + jw (A(w) - A_inf) (Perez & Fossen 2008), :func:`fit_state_space`;
- the wave excitation of the sea's components (:class:`Excitation`):
  F_exc(t) = Re sum_c X(w_c, beta_c - psi) a_c exp(i (k_c . x_ship - w_c t)), the phase at
  the ship's current horizontal position and X at the heading relative to its yaw psi, once at
  each frame end (with its time derivative; the kernel interpolates by cubic Hermite);
- the viscous roll damping: -(b1 + b2 |p|) p, either (``hydrodynamics.roll_damping_method:
  ikeda``, the default) from the hull form by Ikeda's method (:mod:`ship_sim.seakeeping.ikeda`:
  b1 friction + lift, b2 eddy), each part replaced by a non-zero given one, or (``given``)
  exactly b1 = 2 zeta sqrt(C44 (I44 + A44(w_n))) from a user-given fraction zeta of critical
  and a given quadratic coefficient b2;

and packs them into the parameter block the kernel reads
(:data:`ship_sim.dynamics.layout.HYDRO`, :mod:`ship_sim.dynamics.kernel.radiation`).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import math
from typing import Optional

import numpy as np
from scipy import linalg

from ship_sim.dynamics import layout
from ship_sim.errors import ShipSimError

#: Pairs whose peak damping is below this fraction of the diagonal pairs' (geometric mean) are
#: left out of the radiation model (e.g. heave-pitch of a fore-aft symmetric hull).
PAIR_THRESHOLD = 0.02
#: Largest accepted error of the fitted B(w), as a fraction of the pair's peak |B|.
FIT_TOLERANCE = 0.05
#: Largest accepted error of the fitted A(w) - A_inf, as a fraction of max |A - A_inf|.
ADDED_MASS_TOLERANCE = 0.10
#: Wave components kept from an FFT sea: the largest, holding this fraction of the energy.
ENERGY_FRACTION = 0.999
MAX_COMPONENTS = 4096
#: Waves met in a run whose highest crest decides whether the linear excitation holds.
CREST_WAVES = 1000


class FitError(ShipSimError):
    """The radiation state-space fit failed (unstable or inaccurate)."""


@dataclass(frozen=True)
class StateSpace:
    """Radiation memory z' = a z + b nu, mu = c z (model axes, about the COM)."""

    a: np.ndarray        # (n, n)
    b: np.ndarray        # (n, 6)
    c: np.ndarray        # (6, n)
    fit_error: float     # worst |B_fit - B| / max |B| over the pairs fitted

    @property
    def size(self) -> int:
        return self.a.shape[0]

    def transfer(self, omega: np.ndarray) -> np.ndarray:
        """K(jw) of the realisation, (len(omega), 6, 6) complex."""
        n = self.size
        out = np.empty((len(omega), 6, 6), dtype=complex)
        for m, w in enumerate(omega):
            out[m] = self.c @ np.linalg.solve(1j * w * np.eye(n) - self.a, self.b)
        return out


def _sk_fit(s: np.ndarray, k: np.ndarray, order: int, iterations: int = 20):
    """Rational K(s) = s P(s) / Q(s) (deg P = order - 2, Q monic of degree order) by
    Sanathanan-Koerner iterations of Levy's linear least squares; poles reflected stable."""
    weight = np.ones(len(s))
    q = None
    for _ in range(iterations):
        # unknowns: p_0 .. p_{order-2} (times s^1 .. s^{order-1}), q_0 .. q_{order-1}
        cols = [s ** (i + 1) for i in range(order - 1)] + [-k * s ** i for i in range(order)]
        matrix = np.stack(cols, axis=1) * weight[:, None]
        rhs = k * s ** order * weight
        real = np.concatenate([matrix.real, matrix.imag])
        rhs_real = np.concatenate([rhs.real, rhs.imag])
        x, *_ = np.linalg.lstsq(real, rhs_real, rcond=None)
        p = x[:order - 1]
        q = np.concatenate([x[order - 1:], [1.0]])             # ascending, monic
        q_value = np.polyval(q[::-1], s)
        weight = 1.0 / np.maximum(np.abs(q_value), 1e-300)
    poles = np.roots(q[::-1])
    poles = np.where(poles.real > 0.0, -poles.real + 1j * poles.imag, poles)  # reflect
    q = np.real(np.poly(poles))[::-1]
    # refit the numerator for the stabilised denominator (linear)
    q_value = np.polyval(q[::-1], s)
    cols = [s ** (i + 1) / q_value for i in range(order - 1)]
    matrix = np.stack(cols, axis=1)
    x, *_ = np.linalg.lstsq(np.concatenate([matrix.real, matrix.imag]),
                            np.concatenate([k.real, k.imag]), rcond=None)
    p = x
    return np.concatenate([[0.0], p]), q                     # numerator, denominator ascending


def _companion(num: np.ndarray, den: np.ndarray, scale: float):
    """Controllable canonical realisation of num(s')/den(s') with s' = s / scale."""
    n = len(den) - 1
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = -den[:-1]
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[:len(num)] = num
    return a * scale, b * scale, c      # d/dt = scale d/dt', so A and B scale, C not


def fit_state_space(omega: np.ndarray, added_mass: np.ndarray, damping: np.ndarray,
                    added_mass_inf: np.ndarray, orders=(4, 5, 6, 8, 10)) -> StateSpace:
    """Fit the radiation memory of every coupled pair (i, j); refuse an unstable or poor fit.

    ``omega`` (W,) finite rad/s, ``added_mass``/``damping`` (W, 6, 6), ``added_mass_inf``
    (6, 6).  Each pair gets the lowest order of ``orders`` whose B(w) is within
    :data:`FIT_TOLERANCE` of the pair's peak; the realisations are stacked block-diagonally.
    """
    omega = np.asarray(omega, float)
    scale = float(np.median(omega))
    s = 1j * omega / scale
    blocks = []
    worst = 0.0
    diag_b = np.array([np.max(np.abs(damping[:, i, i])) for i in range(6)])
    diag_a = np.array([np.max(np.abs(added_mass[:, i, i] - added_mass_inf[i, i]))
                       for i in range(6)])
    for i in range(6):
        for j in range(6):
            b_ij = damping[:, i, j]
            a_ij = added_mass[:, i, j] - added_mass_inf[i, j]
            peak = np.max(np.abs(b_ij))
            ref = math.sqrt(diag_b[i] * diag_b[j])
            if peak <= PAIR_THRESHOLD * max(ref, 1e-300) or peak == 0.0:
                continue
            k = b_ij + 1j * omega * a_ij
            best = None
            for order in orders:
                num, den = _sk_fit(s, k, order)
                fitted = np.polyval(num[::-1], s) / np.polyval(den[::-1], s)
                error_b = np.max(np.abs(fitted.real - b_ij)) / peak
                peak_a = max(np.max(np.abs(a_ij)), 1e-9 * math.sqrt(diag_a[i] * diag_a[j]))
                error_a = np.max(np.abs(fitted.imag / omega - a_ij)) / peak_a
                if best is None or error_b < best[0]:
                    best = (error_b, num, den)
                if error_b <= FIT_TOLERANCE and error_a <= ADDED_MASS_TOLERANCE:
                    break
            error_b, num, den = best
            if error_b > FIT_TOLERANCE:
                raise FitError(f'the radiation fit of mode pair ({i + 1}, {j + 1}) misses '
                               f'B(omega) by {100 * error_b:.1f} % of its peak (at most '
                               f'{100 * FIT_TOLERANCE:.0f} % accepted); give more frequencies.')
            a, b, c = _companion(num, den, scale)
            if np.max(np.linalg.eigvals(a).real) >= 0.0:
                raise FitError(f'the radiation fit of mode pair ({i + 1}, {j + 1}) is unstable '
                               f'(fit error {100 * error_b:.1f} %); it was refused.')
            worst = max(worst, error_b)
            blocks.append((i, j, a, b, c))
    n = sum(block[2].shape[0] for block in blocks)
    a_all = np.zeros((n, n))
    b_all = np.zeros((n, 6))
    c_all = np.zeros((6, n))
    start = 0
    for i, j, a, b, c in blocks:
        m = a.shape[0]
        a_all[start:start + m, start:start + m] = a
        b_all[start:start + m, j] = b
        c_all[i, start:start + m] = c
        start += m
    return StateSpace(a_all, b_all, c_all, worst)


@dataclass(frozen=True)
class LinearModel:
    """Database quantities of the time domain (model axes, about the COM, per unit amplitude)."""

    added_mass_inf: np.ndarray          # (6, 6) kg, kg m, kg m^2
    radiation: StateSpace
    omega: np.ndarray                   # (W,) rad/s of the excitation table (finite, ascending)
    headings: np.ndarray                # (D,) rad, direction the waves travel to, ascending
    excitation: np.ndarray              # (W, D, 6) complex, N/m and N m/m
    radiation_omega: np.ndarray         # (R,) rad/s of added_mass
    added_mass: np.ndarray              # (R, 6, 6), for the natural periods
    stiffness: np.ndarray               # (6, 6) hydrostatic stiffness (roll damping scale)
    #: (W, D, 6) complex, the diffraction part of ``excitation`` (X - X_FK), or None
    diffraction: Optional[np.ndarray] = None

    def diffraction_only(self) -> 'LinearModel':
        """This model with the excitation X - X_FK (hydrodynamics.froude_krylov nonlinear:
        the FK part is the mesh integral of the incident pressure); ShipSimError without one."""
        if self.diffraction is None:
            raise ShipSimError('the hydrodynamic database holds no separate diffraction force '
                               '(hydrodynamics.froude_krylov nonlinear needs X - X_FK).')
        return replace(self, excitation=np.asarray(self.diffraction, complex))

    @classmethod
    def from_dataset(cls, dataset, radiation: Optional[StateSpace] = None) -> 'LinearModel':
        """From a Capytaine-style dataset (``cpt.assemble_dataset``) holding an omega = inf
        row; ``radiation`` a ready fit (else :func:`fit_state_space`)."""
        omega_all = np.asarray(dataset['omega'].values, float)
        finite = np.isfinite(omega_all) & (omega_all > 0.0)
        dofs = ('influenced_dof', 'radiating_dof')
        added = np.asarray(dataset['added_mass'].transpose('omega', *dofs).values, float)
        damping = np.asarray(dataset['radiation_damping'].transpose('omega', *dofs).values,
                             float)
        if 'added_mass_inf' in dataset:
            a_inf = np.asarray(dataset['added_mass_inf'].transpose(*dofs).values, float)
        elif np.any(~np.isfinite(omega_all)):
            a_inf = added[np.argmax(~np.isfinite(omega_all))]
        else:
            raise ShipSimError('the hydrodynamic database holds no infinite-frequency added '
                               'mass (added_mass_inf or an omega = inf row was expected).')
        order = np.argsort(omega_all[finite])
        omega = omega_all[finite][order]
        added = added[finite][order]
        damping = damping[finite][order]
        if radiation is None:
            radiation = fit_state_space(omega, added, damping, a_inf)
        exc = dataset['excitation_force'].transpose('omega', 'wave_direction',
                                                    'influenced_dof')
        exc_omega = np.asarray(exc['omega'].values, float)
        keep = np.isfinite(exc_omega) & (exc_omega > 0.0)
        table = np.asarray(exc.values)[keep]
        exc_omega = exc_omega[keep]
        o = np.argsort(exc_omega)
        headings = np.mod(np.asarray(exc['wave_direction'].values, float), 2 * math.pi)
        h = np.argsort(headings)
        stiffness = (np.asarray(dataset['hydrostatic_stiffness'].values, float)
                     if 'hydrostatic_stiffness' in dataset else np.zeros((6, 6)))
        diffraction = None
        if 'diffraction_force' in dataset:
            diff = dataset['diffraction_force'].transpose('omega', 'wave_direction',
                                                          'influenced_dof')
            diffraction = np.asarray(diff.values)[keep][o][:, h]
        return cls(a_inf, radiation, exc_omega[o], headings[h], table[o][:, h], omega, added,
                   stiffness, diffraction)

    def excitation_at(self, omega: np.ndarray, heading: np.ndarray) -> np.ndarray:
        """X (len, 6) at each (omega, relative heading): linear in omega (held below the
        table, zero above it: short waves excite little), periodic linear in heading."""
        omega = np.asarray(omega, float)
        heading = np.mod(np.asarray(heading, float), 2 * math.pi)
        w = self.omega
        iw = np.clip(np.searchsorted(w, omega) - 1, 0, len(w) - 2) if len(w) > 1 else \
            np.zeros(len(omega), int)
        if len(w) > 1:
            fw = np.clip((omega - w[iw]) / (w[iw + 1] - w[iw]), 0.0, 1.0)
        else:
            fw = np.zeros(len(omega))
        hd = self.headings
        nd = len(hd)
        if nd == 1:
            lo = np.zeros(len(heading), int)
            hi = lo
            fh = np.zeros(len(heading))
        else:
            ext = np.concatenate([hd, [hd[0] + 2 * math.pi]])
            lo = np.clip(np.searchsorted(ext, heading, side='right') - 1, 0, nd - 1)
            below = heading < hd[0]
            heading = np.where(below, heading + 2 * math.pi, heading)
            lo = np.where(below, nd - 1, lo)
            hi = (lo + 1) % nd
            span = ext[lo + 1] - ext[lo]
            fh = (heading - ext[lo]) / span
        x0 = (1 - fh)[:, None] * self.excitation[iw, lo] + fh[:, None] * self.excitation[iw, hi]
        x1 = ((1 - fh)[:, None] * self.excitation[iw + (len(w) > 1), lo]
              + fh[:, None] * self.excitation[iw + (len(w) > 1), hi])
        out = (1 - fw)[:, None] * x0 + fw[:, None] * x1
        out[omega > w[-1] * (1.0 + 1e-9)] = 0.0
        return out

    def natural_frequency(self, mode: int, rigid_inertia: float) -> float:
        """w_n = sqrt(C / (I + A(w_n))) of one uncoupled mode, iterated on A(w)."""
        stiffness = self.stiffness[mode, mode]
        if not stiffness > 0.0:
            return 0.0
        w = math.sqrt(stiffness / (rigid_inertia + self.added_mass_inf[mode, mode]))
        for _ in range(50):
            a = float(np.interp(w, self.radiation_omega, self.added_mass[:, mode, mode]))
            w = math.sqrt(stiffness / (rigid_inertia + a))
        return w


class Excitation:
    """The linear wave excitation of a set of wave components on a :class:`LinearModel`.

    Components: complex amplitudes ``amplitude`` (m; the surface is
    ``Re sum a exp(i (k . x - w t))``), wave vectors ``kx``, ``ky`` (rad/m) and ``omega``.
    The sum over the components (and X's interpolation at the current yaw) is one compiled
    call per frame for both frame ends
    (:func:`ship_sim.dynamics.kernel.radiation.excitation_sums`).
    """

    def __init__(self, model: LinearModel, amplitude, kx, ky, omega,
                 ramp_time: float = 0.0) -> None:
        self.model = model
        #: the regular waves' ramp-in (ocean.wave_ramp_time): (1 - cos(pi t / T)) / 2
        self.ramp_time = float(ramp_time)
        self.amplitude = np.asarray(amplitude, complex).ravel()
        self.kx = np.asarray(kx, float).ravel()
        self.ky = np.asarray(ky, float).ravel()
        self.omega = np.asarray(omega, float).ravel()
        self.direction = np.arctan2(self.ky, self.kx)
        # X linear in omega between the table's samples, held below it, zero above it
        # (short waves excite little): those components are left out of the sum
        w = model.omega
        inside = self.omega <= w[-1] * (1.0 + 1e-9)
        self._amplitude = np.ascontiguousarray(self.amplitude[inside])
        self._kx = np.ascontiguousarray(self.kx[inside])
        self._ky = np.ascontiguousarray(self.ky[inside])
        self._omega = np.ascontiguousarray(self.omega[inside])
        self._direction = np.ascontiguousarray(self.direction[inside])
        if len(w) > 1:
            index = np.clip(np.searchsorted(w, self._omega) - 1, 0, len(w) - 2)
            self._fw = np.clip((self._omega - w[index]) / (w[index + 1] - w[index]), 0.0, 1.0)
            self._iw = index.astype(np.int64)
            self._iw1 = self._iw + 1
        else:
            self._fw = np.zeros(len(self._omega))
            self._iw = np.zeros(len(self._omega), np.int64)
            self._iw1 = self._iw
        self._table = np.ascontiguousarray(model.excitation, dtype=complex)
        self._headings = np.ascontiguousarray(model.headings, dtype=float)
        self._out = np.zeros(24)

    @classmethod
    def from_ocean(cls, model: LinearModel, ocean) -> 'Excitation':
        """The FFT sea's travelling modes (``2 h0(k)`` along +k, ship_sim/ocean/surface.py),
        the largest ones holding :data:`ENERGY_FRACTION` of the energy."""
        amplitude = 2.0 * np.asarray(ocean.h0, complex).ravel()
        energy = np.abs(amplitude) ** 2
        if not np.any(energy > 0.0):
            return cls(model, [], [], [], [])
        order = np.argsort(energy)[::-1]
        cumulative = np.cumsum(energy[order]) / energy.sum()
        count = min(int(np.searchsorted(cumulative, ENERGY_FRACTION)) + 1, MAX_COMPONENTS)
        keep = order[:count]
        return cls(model, amplitude[keep], np.asarray(ocean.kx).ravel()[keep],
                   np.asarray(ocean.ky).ravel()[keep], np.asarray(ocean.omega).ravel()[keep])

    def _ramp(self, t: float, value: np.ndarray, rate: np.ndarray):
        """The regular waves' ramp-in applied to (F, dF/dt) at time t."""
        if 0.0 <= t < self.ramp_time:
            angle = math.pi * t / self.ramp_time
            ramp = 0.5 * (1.0 - math.cos(angle))
            ramp_rate = 0.5 * math.pi / self.ramp_time * math.sin(angle)
            return ramp * value, ramp * rate + ramp_rate * value
        if t < 0.0 < self.ramp_time:
            return np.zeros(6), np.zeros(6)
        return value, rate

    def frame_ends(self, t0: float, t1: float, x: float, y: float, yaw: float,
                   vx: float = 0.0, vy: float = 0.0):
        """((F0, dF0/dt), (F1, dF1/dt)) (6,) model axes at t0 for the COM at (x, y) and at t1
        at (x, y) + (vx, vy) (t1 - t0), heading ``yaw``: one compiled call."""
        from ship_sim.dynamics.kernel.radiation import excitation_sums
        out = self._out
        if self._amplitude.size == 0:
            out[:] = 0.0
        else:
            span = t1 - t0
            excitation_sums(self._amplitude, self._kx, self._ky, self._omega, self._direction,
                            self._iw, self._iw1, self._fw, self._table, self._headings, yaw,
                            t0, x, y, t1, x + vx * span, y + vy * span, vx, vy, out)
        return (self._ramp(t0, out[0:6].copy(), out[6:12].copy()),
                self._ramp(t1, out[12:18].copy(), out[18:24].copy()))

    def force(self, t: float, x: float, y: float, yaw: float, vx: float = 0.0,
              vy: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(F, dF/dt) (6,) model axes at time t for the ship's COM at (x, y) moving at
        (vx, vy) with yaw ``yaw``."""
        return self.frame_ends(t, t, x, y, yaw, vx, vy)[0]


def roll_damping_coefficient(model: LinearModel, fraction: float, roll_inertia: float) -> float:
    """b1 = 2 zeta sqrt(C44 (I44 + A44(w_n))), N m s/rad, for a fraction zeta of critical."""
    if fraction == 0.0:
        return 0.0
    c44 = model.stiffness[3, 3]
    if not c44 > 0.0:
        return 0.0
    w = model.natural_frequency(3, roll_inertia)
    a44 = float(np.interp(w, model.radiation_omega, model.added_mass[:, 3, 3]))
    return 2.0 * fraction * math.sqrt(c44 * (roll_inertia + a44))


def ikeda_damping(config, hull, model: LinearModel, roll_inertia: float):
    """Ikeda's viscous roll damping (:mod:`ship_sim.seakeeping.ikeda`) of ``hull`` at its
    calm-water equilibrium, at the roll natural frequency with added mass (w_n of
    :meth:`LinearModel.natural_frequency`) and speed ``hydrodynamics.ikeda_speed``."""
    from ship_sim.seakeeping import ikeda

    form, _ = ikeda.calm_water_form(config, hull)
    omega = model.natural_frequency(3, roll_inertia)
    if not omega > 0.0:
        raise ShipSimError('Ikeda roll damping needs a positive roll stiffness C44 in the '
                           'seakeeping database.')
    return ikeda.configured_damping(config, form, omega)


def six_by_six(transform: np.ndarray) -> np.ndarray:
    """blockdiag(T, T) of a 3 x 3 frame change."""
    out = np.zeros((6, 6))
    out[:3, :3] = transform
    out[3:, 3:] = transform
    return out


def modal_form(a: np.ndarray, b: np.ndarray, c: np.ndarray):
    """A similar realisation (T^-1 A T, T^-1 B, C T) in real modal form per block of ``a``.

    Each block (one mode pair's fit) is diagonalised, a complex pair sigma +- i w with
    eigenvector v_r +- i v_i giving the real 2 x 2 block [[sigma, w], [-w, sigma]] on
    (v_r, v_i); a block with (near-)defective eigenvectors (condition > 1e8) is kept as it is.
    Returns the three matrices and the structural non-zero pattern of the new A (the blocks).
    """
    n = a.shape[0]
    first, stop = _blocks(a)
    a_m = np.zeros((n, n))
    b_m = np.zeros_like(b, dtype=float)
    c_m = np.zeros_like(c, dtype=float)
    pattern = np.zeros((n, n), bool)
    lo = 0
    while lo < n:
        hi = int(stop[lo])
        block = a[lo:hi, lo:hi]
        m = hi - lo
        values, vectors = np.linalg.eig(block)
        columns, sizes = [], []
        if np.all(np.isfinite(values)) and np.linalg.cond(vectors) < 1e8:
            used = np.zeros(m, bool)
            for k in range(m):
                if used[k]:
                    continue
                used[k] = True
                if abs(values[k].imag) <= 1e-12 * abs(values[k]):
                    columns.append(vectors[:, k].real)
                    sizes.append(1)
                    continue
                free = np.nonzero(~used)[0]
                partner = free[np.argmin(np.abs(values[free] - np.conj(values[k])))]
                used[partner] = True
                columns += [vectors[:, k].real, vectors[:, k].imag]
                sizes.append(2)
            transform = np.column_stack(columns)
        else:
            transform, sizes = np.eye(m), [m]
        local = np.zeros((m, m), bool)
        at = 0
        for size in sizes:
            local[at:at + size, at:at + size] = True
            at += size
        similar = np.linalg.solve(transform, block @ transform)
        a_m[lo:hi, lo:hi] = np.where(local, similar, 0.0)
        pattern[lo:hi, lo:hi] = local
        rows = np.any(b[lo:hi] != 0.0, axis=0)           # the block's inputs
        b_m[lo:hi] = np.where(rows, np.linalg.solve(transform, b[lo:hi]), 0.0)
        outputs = np.any(c[:, lo:hi] != 0.0, axis=1)      # the block's outputs
        c_m[:, lo:hi] = np.where(outputs[:, None], c[:, lo:hi] @ transform, 0.0)
        lo = hi
    return a_m, b_m, c_m, pattern


def pack(model: LinearModel, axes: np.ndarray, mass: float, moments: np.ndarray,
         step: float, kick_coef: np.ndarray, roll_linear: float,
         roll_quadratic: float) -> np.ndarray:
    """The kernel's hydrodynamics block (:data:`ship_sim.dynamics.layout.HYDRO` + the sparse
    radiation model).

    ``axes``: the Simulation's principal axes (model coords = axes @ principal), so a model
    vector is ``axes.T @ v`` in the principal frame; ``moments`` the principal inertia.  The
    radiation model stays in model axes (:func:`modal_form`), stored after the header as
    [n_phi, n_gamma, n_c], Phi's (row, column) lists, Gamma's (row, input mode) lists, C's
    (output mode, state, value) lists, then per kick stage Phi's and Gamma's values.
    """
    to_principal = six_by_six(axes.T)
    rs = model.radiation
    n = rs.size
    a, b, c, pattern = modal_form(rs.a, rs.b, rs.c)
    mass_matrix = np.diag([mass, mass, mass, *moments]) + (
        to_principal @ model.added_mass_inf @ to_principal.T)
    inv_mass = np.linalg.inv(mass_matrix)
    phi_rows, phi_cols = np.nonzero(pattern)
    gamma_pattern = np.zeros((n, 6), bool)
    for i in range(n):                           # the inputs of each state's block
        gamma_pattern[i] = np.any(b[pattern[i]] != 0.0, axis=0)
    gamma_rows, gamma_modes = np.nonzero(gamma_pattern)
    c_modes, c_states = np.nonzero(c)
    header = np.array([len(phi_rows), len(gamma_rows), len(c_modes)], float)
    stages = []
    for kc in kick_coef:
        dt = 0.5 * float(kc) * step
        # exp([[A, B], [0, 0]] dt) = [[Phi, Gamma], [0, I]] (Van Loan 1978), per block
        flow = linalg.expm(np.block([[a * dt, b * dt], [np.zeros((6, n + 6))]]))
        stages += [flow[:n, :n][phi_rows, phi_cols], flow[:n, n:][gamma_rows, gamma_modes]]
    block = np.zeros(layout.HYDRO_SIZE)
    block[layout.H_N_STATES] = n
    block[layout.HYDRO.span('inv_mass')] = inv_mass.ravel()
    block[layout.HYDRO.span('axes')] = np.asarray(axes, float).ravel()
    block[layout.HYDRO.span('roll_axis')] = axes[0, :]
    block[layout.H_ROLL_LINEAR] = roll_linear
    block[layout.H_ROLL_QUADRATIC] = roll_quadratic
    if n == 0:
        return block
    return np.concatenate([block, header, phi_rows, phi_cols, gamma_rows, gamma_modes,
                           c_modes, c_states, c[c_modes, c_states], *stages])


def _blocks(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row of a block-diagonal matrix, the first and one-past-last column of its block."""
    n = a.shape[0]
    first = np.zeros(n)
    stop = np.zeros(n)
    lo = 0
    while lo < n:
        hi = lo + 1
        reach = hi
        while True:
            nonzero = np.nonzero(np.any(a[lo:reach] != 0.0, axis=0)
                                 | np.any(a[:, lo:reach] != 0.0, axis=1))[0]
            reach_new = max(reach, int(nonzero.max()) + 1) if nonzero.size else reach
            if reach_new == reach:
                break
            reach = reach_new
        first[lo:reach] = lo
        stop[lo:reach] = reach
        lo = reach
    return first, stop


def model_to_principal(axes: np.ndarray, force: np.ndarray) -> np.ndarray:
    """A model-axes 6-vector (force, moment) in the principal frame."""
    return six_by_six(axes.T) @ force


#: Models made from databases in this process, by the database's key (the fit runs once).
_MODELS: dict = {}


def model_from_database(database, radiation: Optional[StateSpace] = None) -> LinearModel:
    """A :class:`LinearModel` from a :class:`ship_sim.seakeeping.database.Database`, the
    radiation fitted by :func:`ship_sim.seakeeping.fit.fit_radiation` (FitError, a
    ShipSimError, if it is unstable or misses B(w))."""
    cache_key = (str(database.source), str(database.key))
    if radiation is None and database.key and cache_key in _MODELS:
        return _MODELS[cache_key]
    omega = np.asarray(database.omega, float)
    finite = np.isfinite(omega) & (omega > 0.0)
    omega = omega[finite]
    added = np.asarray(database.added_mass, float)[finite]
    a_inf = np.asarray(database.added_mass_inf, float)
    if radiation is None:
        from ship_sim.seakeeping import fit
        fitted = fit.fit_radiation(database)
        radiation = StateSpace(np.asarray(fitted.a, float), np.asarray(fitted.b, float),
                               np.asarray(fitted.c, float),
                               max(fitted.errors.values(), default=0.0))
    headings = np.mod(np.asarray(database.headings, float), 2 * math.pi)
    h = np.argsort(headings)
    excitation = np.asarray(database.excitation, complex)[finite][:, h]
    diffraction = getattr(database, 'diffraction', None)
    if diffraction is not None:
        diffraction = np.asarray(diffraction, complex)[finite][:, h]
    model = LinearModel(a_inf, radiation, omega, headings[h], excitation, omega, added,
                        np.asarray(database.stiffness, float), diffraction)
    if database.key:
        _MODELS[cache_key] = model
    return model


class Hydrodynamics:
    """What the Simulation keeps of the linear model: the packed kernel block and the
    excitation of its sea (:func:`for_simulation`)."""

    def __init__(self, model: LinearModel, excitation: Excitation, source: str,
                 hull=None) -> None:
        self.model = model
        self.excitation = excitation
        self.source = source
        self.hull = hull

    @property
    def state_count(self) -> int:
        return self.model.radiation.size

    def ikeda(self, config, roll_inertia: float):
        """Ikeda's viscous roll damping of this hull (:func:`ikeda_damping`), computed again
        only when what it depends on changes (the speed, density, viscosity, sea level)."""
        key = tuple(float(config[name]) for name in (
            'hydrodynamics.ikeda_speed', 'density', 'vessel.kinematic_viscosity',
            'ocean.sea_level')) + (roll_inertia,)
        found = getattr(self, '_ikeda', None)
        if found is None or found[0] != key:
            self._ikeda = (key, ikeda_damping(config, self.hull, self.model, roll_inertia))
        return self._ikeda[1]

    def roll_damping(self, config, roll_inertia: float) -> tuple[float, float]:
        """(b1, b2) of the viscous roll damping -(b1 + b2 |p|) p: ``roll_damping_method`` ikeda
        (the default) Ikeda's parts, each replaced by a non-zero given one; given: exactly the
        given zeta (b1 with added mass, :func:`roll_damping_coefficient`) and b2."""
        given_linear = roll_damping_coefficient(
            self.model, config['hydrodynamics.roll_damping'], roll_inertia)
        given_quadratic = float(config['hydrodynamics.roll_damping_quadratic'])
        if config['hydrodynamics.roll_damping_method'] != 'ikeda':
            return given_linear, given_quadratic
        if not self.model.stiffness[3, 3] > 0.0:     # no roll frequency: nothing from the form
            return given_linear, given_quadratic
        from ship_sim.seakeeping import ikeda
        return ikeda.with_overrides(self.ikeda(config, roll_inertia), given_linear,
                                    given_quadratic)

    def extend_params(self, params: np.ndarray, config, axes: np.ndarray, mass: float,
                      moments: np.ndarray, kick_coef: np.ndarray) -> np.ndarray:
        """``params`` followed by the hydrodynamics block for this step and these stages."""
        model_inertia = axes @ np.diag(moments) @ axes.T          # about the COM, model axes
        roll_linear, roll_quadratic = self.roll_damping(config, float(model_inertia[0, 0]))
        block = pack(self.model, axes, mass, moments, float(params[layout.P_STEP]),
                     kick_coef, roll_linear, roll_quadratic)
        return np.concatenate([params[:layout.PARAM_SIZE], block])

    def set_excitation(self, params: np.ndarray, state: np.ndarray, axes: np.ndarray,
                       bow: np.ndarray, t0: float, t1: float) -> None:
        """Write F_exc and dF/dt at the frame's ends (principal frame) into ``params``."""
        from ship_sim.geometry.rotation import rotation_matrix
        rot = rotation_matrix(state[layout.STATE.span('quat')])
        heading = rot @ bow
        yaw = math.atan2(heading[1], heading[0])
        x, y = state[layout.S_POS], state[layout.S_POS + 1]
        vx, vy = state[layout.S_VEL], state[layout.S_VEL + 1]
        base = layout.PARAM_SIZE
        params[base + layout.H_EXC_T0] = t0
        params[base + layout.H_EXC_T1] = t1
        first, last = self.excitation.frame_ends(t0, t1, x, y, yaw, vx, vy)
        for (value, rate), start, rate_start in ((first, layout.H_EXC0, layout.H_EXC_RATE0),
                                                 (last, layout.H_EXC1, layout.H_EXC_RATE1)):
            params[base + start:base + start + 6] = model_to_principal(axes, value)
            params[base + rate_start:base + rate_start + 6] = model_to_principal(axes, rate)


def highest_crest(ocean) -> float:
    """The highest crest above the mean level expected among :data:`CREST_WAVES` waves of the
    sea, m: sqrt(2 ln N) sigma of a narrow-banded Gaussian sea (Longuet-Higgins 1952; 0.93 H_s
    for N = 1000), never more than the sum of its component amplitudes (a regular wave: its
    amplitude)."""
    amplitude = 2.0 * np.abs(np.asarray(ocean.h0, complex)).ravel()   # along +k, as F_exc
    sigma = math.sqrt(0.5 * float(np.sum(amplitude ** 2)))
    return min(float(amplitude.sum()), math.sqrt(2.0 * math.log(CREST_WAVES)) * sigma)


def steep_sea_sentence(config, ocean, draft: float) -> str:
    """Why the linear Froude-Krylov force does not apply to this hull on this sea ('' when it
    does): its expected highest crest reaches the still-water draft, where the hull would rise
    clear of its still-water waterline while the linear force rho g A_wp eta keeps lifting it
    (docs/seakeeping.md, "Validity")."""
    if config['hydrodynamics.froude_krylov'] != 'linear':
        return ''
    crest = highest_crest(ocean)
    if crest < draft:
        return ''
    return (f"the sea's highest crest (about {crest:.2g} m) reaches the {draft:.2g} m draft of "
            f"'{config['ship.mesh']}', where linear Froude-Krylov forces do not hold (set "
            'hydrodynamics.froude_krylov nonlinear to use linear seakeeping on it)')


def _maybe_database(config, hull, ocean=None):
    """H7's database of this hull, or None and one sentence why (never solves); None too where
    the sea is too steep for the linear excitation on this hull (:func:`steep_sea_sentence`)."""
    from ship_sim.seakeeping import database as db
    name = str(config['ship.mesh'])
    shipped = db.SHIPPED.get(name)
    cache = db.cache_dir()
    if (shipped is None or not shipped.is_file()) and not (
            cache.is_dir() and any(cache.glob('*.nc'))):
        return None, (f"no seakeeping database for '{name}' (run 'ship-sim seakeeping "
                      "--prepare')")
    problem = db.hull_problem(config, hull)
    steep = '' if ocean is None else steep_sea_sentence(config, ocean, problem.draft)
    if steep:
        return None, steep
    found, sentence = db.find(config, hull, problem)
    return found, sentence.rstrip('.')


def for_simulation(config, hull, ocean, model: Optional[LinearModel] = None
                   ) -> tuple[Optional[Hydrodynamics], str]:
    """The linear model of ``hydrodynamics.model: linear``, or None with the reason (then the
    Simulation runs ``thesis``); ``model`` a ready one (tests, a user's own coefficients)."""
    if config['hydrodynamics.model'] != 'linear':
        return None, ''
    source = 'the given model'
    if model is None:
        try:
            database, sentence = _maybe_database(config, hull, ocean)
        except ShipSimError as error:
            database, sentence = None, str(error).rstrip('.')
        if database is None:
            return None, f'hydrodynamics.model linear unavailable: {sentence}; using thesis.'
        try:
            model = model_from_database(database)
        except ShipSimError as error:
            return None, (f'hydrodynamics.model linear unavailable: '
                          f'{str(error).rstrip(".")}; using thesis.')
        source = database.source
    if config['hydrodynamics.froude_krylov'] == 'nonlinear':
        try:                 # the FK force is the kernel's integral of the incident pressure
            model = model.diffraction_only()
        except ShipSimError as error:
            return None, (f'hydrodynamics.model linear unavailable: '
                          f'{str(error).rstrip(".")}; using thesis.')
    excitation = Excitation.from_ocean(model, ocean)
    if config['ocean.spectrum'] == 'regular':
        excitation.ramp_time = float(config['ocean.wave_ramp_time'])
    return Hydrodynamics(model, excitation, source, hull), ''
