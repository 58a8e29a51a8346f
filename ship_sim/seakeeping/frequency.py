"""Frequency-domain seakeeping from the database: natural periods, damping ratios, RAOs.

Linear theory for the six rigid-body modes about the centre of mass (Faltinsen, *Sea Loads on
Ships and Offshore Structures*, 1990, ch. 3 and 7), time factor ``e^{-i omega t}``:

    [-omega^2 (M + A(omega)) - i omega B(omega) + C] xi = X(omega, beta)

- Natural periods with added mass, coupled: the undamped eigenproblem
  ``C phi = omega^2 (M + A(omega)) phi`` over all six modes (so roll feels the sway-roll added
  mass), iterated until ``omega`` is the eigenfrequency at ``A(omega)`` itself; the mode is the
  eigenvector with the largest share of heave, roll or pitch.
- Damping ratio at resonance: ``zeta = phi^H B phi / (2 omega_n phi^H (M + A) phi)``.
- RAO: ``|xi| / a`` per mode (m/m, rad/m) over the database's periods and headings.

A(omega), B(omega), X(omega) between the database's frequencies are linear interpolation; outside
the band A and B keep their end values, X its low-frequency value and zero above the band.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import linalg

from ship_sim.seakeeping.database import Database, DOFS

#: Restoring modes whose natural periods are reported (index into DOFS).
MODES = {'heave': 2, 'roll': 3, 'pitch': 4}
#: Fixed-point iterations of omega_n = eig(C, M + A(omega_n)).
ITERATIONS = 60


def coefficients(db: Database, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """A(omega), B(omega) (6, 6), linear in omega between the database's frequencies."""
    w = db.omega
    a = np.stack([[np.interp(omega, w, db.added_mass[:, i, j]) for j in range(6)]
                  for i in range(6)])
    b = np.stack([[np.interp(omega, w, db.radiation_damping[:, i, j]) for j in range(6)]
                  for i in range(6)])
    return a, b


def excitation(db: Database, omega: float, heading: float) -> np.ndarray:
    """X(omega, beta) (6,) complex, linear in omega and periodic-linear in the heading; below
    the band the lowest frequency's value, above it zero (waves too short to move the hull)."""
    h = np.concatenate([db.headings, [db.headings[0] + 2.0 * math.pi]])
    beta = float(heading) % (2.0 * math.pi)
    out = np.empty(6, complex)
    for m in range(6):
        per_heading = np.array([
            np.interp(omega, db.omega, db.excitation[:, k, m].real, right=0.0)
            + 1j * np.interp(omega, db.omega, db.excitation[:, k, m].imag, right=0.0)
            for k in range(len(db.headings))])
        ring = np.concatenate([per_heading, per_heading[:1]])
        out[m] = np.interp(beta, h, ring.real) + 1j * np.interp(beta, h, ring.imag)
    return out


def _modes(db: Database, omega: float):
    a, _ = coefficients(db, omega)
    values, vectors = linalg.eig(db.stiffness, db.inertia + a)
    return np.real(values), vectors


def natural_mode(db: Database, mode: int) -> tuple[float, np.ndarray]:
    """(omega_n, phi) of the coupled mode dominated by ``mode`` (2 heave, 3 roll, 4 pitch);
    omega_n NaN if it has no positive restoring."""
    k = db.stiffness[mode, mode]
    m = db.inertia[mode, mode]
    if not k > 0.0:
        return math.nan, np.zeros(6)
    omega = math.sqrt(k / m)  # hydrostatic start
    vector = np.zeros(6)
    for _ in range(ITERATIONS):
        values, vectors = _modes(db, omega)
        share = np.abs(vectors[mode]) / np.maximum(np.linalg.norm(vectors, axis=0), 1e-300)
        share = np.where(values > 0.0, share, -1.0)
        pick = int(np.argmax(share))
        if values[pick] <= 0.0:
            return math.nan, np.zeros(6)
        new = math.sqrt(values[pick])
        vector = np.real(vectors[:, pick])
        if abs(new - omega) <= 1e-10 * omega:
            omega = new
            break
        omega = 0.5 * (omega + new)  # damped fixed point: A(omega) can fall steeply
    return omega, vector


def natural_periods(db: Database) -> dict:
    """Coupled natural periods (s) of heave, roll and pitch with A(omega)."""
    out = {}
    for name, mode in MODES.items():
        omega, _ = natural_mode(db, mode)
        out[name] = 2.0 * math.pi / omega if omega > 0.0 else math.nan
    return out


def hydrostatic_periods(db: Database) -> dict:
    """Periods without added mass: 2 pi sqrt(M_ii / C_ii)."""
    out = {}
    for name, mode in MODES.items():
        k = db.stiffness[mode, mode]
        out[name] = 2.0 * math.pi * math.sqrt(db.inertia[mode, mode] / k) if k > 0 else math.nan
    return out


def damping_ratios(db: Database) -> dict:
    """Potential-flow damping ratio of each coupled mode at its natural frequency."""
    out = {}
    for name, mode in MODES.items():
        omega, phi = natural_mode(db, mode)
        if not omega > 0.0:
            out[name] = math.nan
            continue
        a, b = coefficients(db, omega)
        out[name] = float(phi @ b @ phi / (2.0 * omega * (phi @ (db.inertia + a) @ phi)))
    return out


def free_decay(db: Database, mode: int, times, start: float = 1.0,
               samples: int = 20000) -> np.ndarray:
    """Linear theory's free decay of one restoring ``mode`` released from rest at ``start``.

    Cummins' equation held at ``start`` until t = 0 and released has the Laplace transform
    X(s) = start ((M + A_inf) s + K(s)) / ((M + A_inf) s^2 + s K(s) + C), on s = i w
    X = start (B + i w (M + A)) / (C - w^2 (M + A) + i w B), whose real part is
    start B C / |C - w^2 (M + A) + i w B|^2; x being causal,
    x(t) = (2 / pi) int_0^inf Re X(w) cos(w t) dw (t > 0).  Evaluated over the database's band
    (A a cubic spline, B linear, B -> 0 at w = 0) by the trapezoidal rule on ``samples``
    points; the part above the band is left out.  All of the response, every pole of the
    coupled hull-and-fluid system (on the torus: its heave and the moonpool's piston mode),
    not one complex root of det Z.
    """
    from scipy.interpolate import CubicSpline

    w = np.linspace(db.omega[-1] / samples, db.omega[-1], samples)
    added = CubicSpline(db.omega, db.added_mass[:, mode, mode])(np.maximum(w, db.omega[0]))
    damping = np.interp(w, np.concatenate([[0.0], db.omega]),
                        np.concatenate([[0.0], db.radiation_damping[:, mode, mode]]))
    mass, stiffness = db.inertia[mode, mode], db.stiffness[mode, mode]
    real = damping * stiffness / ((stiffness - w ** 2 * (mass + added)) ** 2
                                  + (w * damping) ** 2)
    times = np.atleast_1d(np.asarray(times, float))
    out = np.empty(len(times))
    for n, t in enumerate(times):
        out[n] = 2.0 / math.pi * start * np.trapezoid(real * np.cos(w * t), w)
    return out


def added_mass_ratios(db: Database) -> dict:
    """A_ii(omega_n) / M_ii at each mode's coupled natural frequency."""
    out = {}
    for name, mode in MODES.items():
        omega, _ = natural_mode(db, mode)
        if omega > 0.0:
            a, _ = coefficients(db, omega)
            out[name] = float(a[mode, mode] / db.inertia[mode, mode])
        else:
            out[name] = math.nan
    return out


def rao(db: Database, omega: float, heading: float) -> np.ndarray:
    """Complex motion per unit wave amplitude xi / a (6,): m/m and rad/m."""
    a, b = coefficients(db, omega)
    impedance = -omega ** 2 * (db.inertia + a) - 1j * omega * b + db.stiffness
    return np.linalg.solve(impedance, excitation(db, omega, heading))


def rao_table(db: Database, omegas=None, headings=None) -> np.ndarray:
    """(W, H, 6) complex RAOs over the database's frequencies and headings (or those given)."""
    omegas = db.omega if omegas is None else np.asarray(omegas, float)
    headings = db.headings if headings is None else np.asarray(headings, float)
    return np.array([[rao(db, w, h) for h in headings] for w in omegas])


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_clean(v) for v in value]
    value = float(value)
    return value if math.isfinite(value) else None


def report(db: Database) -> dict:
    """The ``ship-sim seakeeping --json`` object (SI; angles of the RAOs in deg per m)."""
    order = np.argsort(-db.omega)  # increasing period
    omegas = db.omega[order]
    table = rao_table(db, omegas)
    return _clean({
        'natural_periods': natural_periods(db),
        'hydrostatic_periods': hydrostatic_periods(db),
        'damping_ratios': damping_ratios(db),
        'added_mass_ratios': added_mass_ratios(db),
        'rao': {
            'period': 2.0 * math.pi / omegas,
            'heading_deg': np.degrees(db.headings),
            'heave': np.abs(table[:, :, 2]),
            'roll_deg': np.degrees(np.abs(table[:, :, 3])),
            'pitch_deg': np.degrees(np.abs(table[:, :, 4])),
        },
    }) | {'database': {'source': db.source, 'key': db.key, 'mass': db.mass, 'rho': db.rho,
                       'g': db.g, 'depth': db.depth, 'frequencies': int(len(db.omega)),
                       'headings': int(len(db.headings)), 'dofs': list(DOFS)}}


def summary(rep: dict) -> str:
    """A short text table of the report's periods and damping ratios."""
    lines = [f"{'mode':<6} {'T hydrostatic':>14} {'T linear':>9} {'zeta':>7} {'A/M':>6}"]
    for name in MODES:
        def num(v, fmt):
            return format(v, fmt) if v is not None else 'n/a'
        lines.append(f"{name:<6} {num(rep['hydrostatic_periods'][name], '13.3f')} s "
                     f"{num(rep['natural_periods'][name], '7.3f')} s "
                     f"{num(rep['damping_ratios'][name], '7.3f')} "
                     f"{num(rep['added_mass_ratios'][name], '6.2f')}")
    return '\n'.join(lines)


def plot(db: Database, rep: dict, path: str) -> None:
    """Heave, roll and pitch RAO against period for head, bow-quartering, beam and following
    seas, natural periods marked; written to ``path`` (PNG)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    period = np.array(rep['rao']['period'])
    headings = np.array(rep['rao']['heading_deg'])
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, (key, label) in zip(axes, (('heave', 'heave (m/m)'), ('roll_deg', 'roll (deg/m)'),
                                       ('pitch_deg', 'pitch (deg/m)'))):
        values = np.array(rep['rao'][key], float)
        for target in (180.0, 135.0, 90.0, 0.0):
            k = int(np.argmin(np.abs((headings - target + 180.0) % 360.0 - 180.0)))
            ax.plot(period, values[:, k], label=f'beta {headings[k]:.0f} deg')
        mode = key.split('_')[0]
        tn = rep['natural_periods'].get(mode)
        if tn:
            ax.axvline(tn, color='k', lw=0.8, ls='--')
        longest = max(v for v in rep['natural_periods'].values() if v) if any(
            rep['natural_periods'].values()) else period.max()
        ax.set_xlim(0.0, min(period.max(), 4.0 * longest))
        ax.set_xlabel('wave period (s)')
        ax.set_title(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Frequency-domain RAOs (Capytaine database, {db.source.split('/')[-1]})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
