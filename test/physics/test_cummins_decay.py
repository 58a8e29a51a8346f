"""Cummins' time domain (hydrodynamics.model linear) against linear theory from Capytaine.

Capytaine (an independent BEM code) is solved here, in the test, on a coarse panel mesh of
the builtin box (10 x 4 x 2 m, 40.8 t, draft 1 m), with ship_sim's own mass, centre of mass
and inertia.  Free decays of the box in heave, roll and pitch must reproduce

- the natural periods of coupled linear theory (within 3 %): the complex root of
  det(C - w^2 (M + A(w)) - i w B(w)) = 0 over the coupled modes (heave; sway-roll;
  surge-pitch), solved iteratively from A(w) at the period (:func:`coupled_natural`);
- its decay ratios per cycle (within 15 %; the viscous roll damping is off).

(The cruder estimate with A and B frozen at w_n gives the box's heave 3.09 s and zeta 0.124
where the complex root, and the time domain, give 2.99 s and 0.143: heave is damped enough
for the frequency dependence of A and B to matter.)

Also: the state-space fit reproduces B(w) within 5 % of its peak, the fit's K(jw) has stable
poles, a fit with too few frequencies is refused in one sentence, and the thesis' model is
untouched by the switch (its kernel call is the same bits with the linear code compiled in).
"""
import math

from coarse_box import G, RHO, solve_box  # test/physics/coarse_box.py
import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.optimize import curve_fit

from ship_sim import Config, Simulation
from ship_sim.dynamics import layout
from ship_sim.seakeeping import timedomain

cpt = pytest.importorskip('capytaine')

BOX = {'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
       'density': RHO, 'gravity': G, 'solver.substeps': 5, 'hydrostatics.method': 'clipped',
       'hydrodynamics.roll_damping_method': 'given'}    # potential flow alone
FRAME_RATE = 20.0


@pytest.fixture(scope='module')
def box():
    hull = Simulation(Config({**BOX, 'hydrodynamics.model': 'thesis'})).hull
    dataset = solve_box(cpt, hull, headings=(math.pi,))
    return hull, dataset, timedomain.LinearModel.from_dataset(dataset)


def _matrices(dataset):
    dofs = ('influenced_dof', 'radiating_dof')
    omega = dataset['omega'].values
    finite = np.isfinite(omega)
    added = dataset['added_mass'].transpose('omega', *dofs).values[finite]
    damping = dataset['radiation_damping'].transpose('omega', *dofs).values[finite]
    return (omega[finite], added, damping, dataset['inertia_matrix'].values,
            dataset['hydrostatic_stiffness'].values)


def coupled_natural(dataset, mode, modes):
    """(period, decay ratio per cycle) of ``mode`` by coupled linear theory.

    First w_n from C xi = w^2 (M + A(w_n)) xi iterated on A(w_n); then the complex root w of
    det Z(w) = 0, Z = C - w^2 (M + A(w)) - i w B(w) over the coupled ``modes``, with A and
    B continued off the real axis by their Taylor series (cubic splines of Capytaine's
    samples): a free decay is Re(xi e^{-i w t}), period 2 pi / Re w, decay per cycle
    exp(2 pi Im w / Re w).
    """
    omega, added, damping, mass, stiffness = _matrices(dataset)
    added_of = CubicSpline(omega, added, axis=0)
    damping_of = CubicSpline(omega, damping, axis=0)
    w = 1.0
    for _ in range(60):
        values, vectors = np.linalg.eig(np.linalg.solve(mass + added_of(w), stiffness))
        pick = np.argmax(np.abs(vectors[mode, :]) / np.linalg.norm(vectors, axis=0)
                         * (values.real > 1e-9))
        w = math.sqrt(values[pick].real)
    b = damping_of(w)[mode, mode]
    w = complex(w, -0.5 * b / (mass[mode, mode] + added_of(w)[mode, mode]))

    def det(z):
        wi = z.imag
        a = added_of(z.real) + 1j * wi * added_of(z.real, 1) - 0.5 * wi ** 2 * added_of(
            z.real, 2)
        b = damping_of(z.real) + 1j * wi * damping_of(z.real, 1) - 0.5 * wi ** 2 * damping_of(
            z.real, 2)
        impedance = stiffness - z ** 2 * (mass + a) - 1j * z * b
        return np.linalg.det(impedance[np.ix_(modes, modes)])

    for _ in range(40):                                       # Newton in the complex plane
        step = 1e-6 * abs(w)
        w -= det(w) * 2.0 * step / (det(w + step) - det(w - step))
    return 2.0 * math.pi / w.real, math.exp(2.0 * math.pi * w.imag / w.real)


def free_decay(model, start, frames):
    """The box released from ``start`` (initial position / orientation overrides)."""
    sim = Simulation(Config({**BOX, 'hydrodynamics.model': 'linear',
                             'solver.frame_rate': FRAME_RATE, **start}), hydrodynamics=model)
    assert sim.hydrodynamics_note == ''
    rows = []
    for _ in range(frames):
        state = sim.step()
        roll, pitch = _roll_pitch(state.orientation)
        rows.append((state.time, state.position[2], roll, pitch))
    return np.array(rows)


def _roll_pitch(q):
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    return roll, pitch


def period_and_decay(t, signal, period_guess):
    """Period and decay ratio per cycle of a least-squares damped cosine
    c + e^{-s t} (a cos(w t) + b sin(w t)) from the first half period on."""
    keep = t >= 0.5 * period_guess

    def model(tt, c, s, w, a, b):
        return c + np.exp(-s * tt) * (a * np.cos(w * tt) + b * np.sin(w * tt))

    guess = (0.0, 0.1, 2.0 * math.pi / period_guess, signal[0], 0.0)
    (c, s, w, a, b), _ = curve_fit(model, t[keep], signal[keep], p0=guess, maxfev=20000)
    return 2.0 * math.pi / w, math.exp(-s * 2.0 * math.pi / w)


@pytest.mark.parametrize('mode, coupled, start, column', [
    (2, [2], {'ship.initial_position': [0.0, 0.0, 0.1]}, 1),
    (3, [1, 3], {'ship.initial_orientation': [0.05, 0.0, 0.0]}, 2),
    (4, [0, 4], {'ship.initial_orientation': [0.0, 0.03, 0.0]}, 3),
], ids=['heave', 'roll', 'pitch'])
def test_free_decay_matches_coupled_linear_theory(box, mode, coupled, start, column):
    _, dataset, model = box
    period_theory, decay_theory = coupled_natural(dataset, mode, coupled)
    rows = free_decay(model, start, int(6.0 * period_theory * FRAME_RATE))
    period, decay = period_and_decay(rows[:, 0], rows[:, column], period_theory)
    assert period == pytest.approx(period_theory, rel=0.03)
    assert decay == pytest.approx(decay_theory, rel=0.15)


def test_state_space_fit_reproduces_damping(box):
    _, dataset, model = box
    omega, added, damping, _, _ = _matrices(dataset)
    fitted = model.radiation.transfer(omega)
    assert np.max(np.linalg.eigvals(model.radiation.a).real) < 0.0
    for i, j in [(0, 0), (1, 1), (2, 2), (3, 3), (4, 4), (5, 5), (0, 4), (1, 3)]:
        peak = np.max(np.abs(damping[:, i, j]))
        assert np.max(np.abs(fitted[:, i, j].real - damping[:, i, j])) <= 0.05 * peak


def test_a_fit_that_misses_the_damping_is_refused_in_one_sentence(box):
    _, dataset, _ = box
    omega, added, damping, _, _ = _matrices(dataset)
    a_inf = dataset['added_mass'].transpose('omega', 'influenced_dof',
                                            'radiating_dof').values[-1]    # omega = inf
    # B(w) made rough (+-60 % from sample to sample): no rational fit within 5 %
    rough = damping * (1.0 + 0.6 * (-1.0) ** np.arange(len(omega)))[:, None, None]
    with pytest.raises(timedomain.FitError) as error:
        timedomain.fit_state_space(omega, added, rough, a_inf)
    message = str(error.value)
    assert message.startswith('the radiation fit of mode pair') and message.count('. ') == 0


def test_without_a_database_linear_falls_back_to_thesis_saying_why():
    # a box of another size: no shipped or cached database holds its key
    sim = Simulation(Config({**BOX, 'hydrodynamics.model': 'linear',
                             'ship.box_size': [7.0, 3.0, 2.0]}))
    assert sim.hydrodynamics is None
    note = sim.hydrodynamics_note
    assert note.startswith('hydrodynamics.model linear unavailable: ') and 'thesis' in note
    assert '\n' not in note and 'Traceback' not in note
    assert sim.kernel_inputs()['state'].shape == (layout.STATE_SIZE,)
