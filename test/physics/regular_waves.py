"""One regular head wave and a hull's steady response to it, shared by the RAO tests.

test_time_domain_rao.py, test_froude_krylov.py and test_cargo_time_domain.py run a hull in one
regular wave travelling to -x (an FFT ocean holding a single mode, one wavelength per patch) and
read its steady heave and pitch amplitudes by least squares at the wave frequency; the first two
compare them with the frequency-domain RAO of a Capytaine dataset, ``[-w^2 (M + A) - i w B + C]
xi = X``, solved here independently of ship_sim/seakeeping/frequency.py.
"""
import math

import numpy as np

from ship_sim import Config
from ship_sim.ocean import dispersion
from ship_sim.ocean.surface import OceanSurface


def head_sea(period, amplitude, n=16, depth=0.0, gravity=9.8):
    """(ocean, k, omega): one wave of ``amplitude`` travelling to -x, one wavelength per patch."""
    omega = 2.0 * math.pi / period
    k = float(dispersion.wavenumber(omega, depth, gravity))
    ocean = OceanSurface(Config({'ocean.spectrum': 'flat', 'ocean.grid_size': n,
                                 'ocean.patch_size': 2.0 * math.pi / k, 'gravity': gravity,
                                 'ocean.depth': depth}))
    h0 = np.zeros((n, n), complex)
    h0[0, n - 1] = amplitude / 2.0          # kx = -k: the travelling mode a cos(-k x - w t)
    ocean = ocean.with_amplitudes(h0)
    assert math.isclose(ocean.omega[0, n - 1], omega, rel_tol=1e-9)
    return ocean, k, omega


def pitch_angle(q):
    """Pitch (rad) of an x, y, z, w quaternion."""
    x, y, z, w = q
    return math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))


def steady_heave_and_pitch(sim, period, amplitude, settled):
    """Step ``sim`` for ``settled`` s and three wave periods more; the heave (m/m) and pitch
    (rad/m) amplitudes at the wave frequency over those last three periods, per metre of wave
    (least squares on a mean, cos and sin)."""
    duration = settled + 3.0 * period
    rows = []
    for _ in range(int(duration * sim.frame_rate)):
        state = sim.step()
        rows.append((state.time, state.position[2], pitch_angle(state.orientation)))
    rows = np.array(rows)
    last = rows[rows[:, 0] >= duration - 3.0 * period]
    omega = 2.0 * math.pi / period
    basis = np.stack([np.ones(len(last)), np.cos(omega * last[:, 0]),
                      np.sin(omega * last[:, 0])], axis=1)
    out = []
    for column in (1, 2):
        coef, *_ = np.linalg.lstsq(basis, last[:, column], rcond=None)
        out.append(math.hypot(coef[1], coef[2]) / amplitude)
    return out


def capytaine_rao(dataset, omega):
    """|xi| / a of heave (m/m) and pitch (rad/m) at ``omega`` by Capytaine's coefficients, for
    the dataset's first wave direction."""
    dofs = ('influenced_dof', 'radiating_dof')
    table = dataset['omega'].values
    finite = np.isfinite(table)
    w = table[finite]
    added = dataset['added_mass'].transpose('omega', *dofs).values[finite]
    damping = dataset['radiation_damping'].transpose('omega', *dofs).values[finite]
    exc = dataset['excitation_force'].transpose('omega', 'wave_direction', 'influenced_dof')
    exc_w = exc['omega'].values
    exc = exc.values[np.isfinite(exc_w), 0, :]
    exc_w = exc_w[np.isfinite(exc_w)]
    mass = dataset['inertia_matrix'].values
    stiffness = dataset['hydrostatic_stiffness'].values
    a = np.array([[np.interp(omega, w, added[:, i, j]) for j in range(6)] for i in range(6)])
    b = np.array([[np.interp(omega, w, damping[:, i, j]) for j in range(6)] for i in range(6)])
    x = np.array([np.interp(omega, exc_w, exc[:, i].real)
                  + 1j * np.interp(omega, exc_w, exc[:, i].imag) for i in range(6)])
    xi = np.linalg.solve(-omega ** 2 * (mass + a) - 1j * omega * b + stiffness, x)
    return abs(xi[2]), abs(xi[4])
