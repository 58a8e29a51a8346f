"""Ikeda's viscous roll damping (ship_sim/seakeeping/ikeda.py) against independent forms of
its formulas and the hull form against Archimedes and the box's exact particulars."""
import math

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics import layout
from ship_sim.hull.equilibrium import solve_equilibrium
from ship_sim.hull.loading import load_hull
from ship_sim.seakeeping import ikeda

RHO, NU, G = 1025.0, 1.19e-6, 9.81
FORM = ikeda.HullForm(length=150.0, beam=25.0, draft=8.0, volume=150.0 * 25.0 * 8.0 * 0.7,
                      midship_area=0.95 * 25.0 * 8.0, og=-2.0)


def test_friction_is_katos_closed_form_and_independent_of_amplitude():
    # Kato (1958) as Ikeda (1978) quotes it: B_F0 = 0.787 rho S_f r_f^2 sqrt(w nu)
    omega = 0.6
    cb, d, b = 0.7, 8.0, 25.0
    r_f = d * ((0.887 + 0.145 * cb) * (1.7 + cb * b / d) + 2.0 * 2.0 / d) / math.pi
    s_f = 150.0 * (1.75 * d + cb * b)
    kato = 0.787 * RHO * s_f * r_f ** 2 * math.sqrt(omega * NU)
    for amplitude in (math.radians(5.0), math.radians(20.0)):
        value = ikeda.friction_damping(FORM, omega, amplitude, RHO, NU)
        assert value == pytest.approx(kato, rel=2e-3)
    # forward speed: (1 + 4.1 U / (w L))
    assert (ikeda.friction_damping(FORM, omega, 0.1, RHO, NU, speed=5.0)
            / ikeda.friction_damping(FORM, omega, 0.1, RHO, NU)) == pytest.approx(
        1.0 + 4.1 * 5.0 / (omega * 150.0))


def test_eddy_quadratic_gives_the_nondimensional_equivalent_damping():
    omega, amplitude = 0.5, math.radians(10.0)
    result = ikeda.roll_damping(FORM, omega, RHO, NU, roll_amplitude=amplitude)
    cr = ikeda.eddy_coefficient(FORM)
    assert cr > 0.0
    # Kawahara et al.: B_E^ = 4 w^ phi_a C_R / (3 pi C_B (B/d)^3), B^ = B / (rho V B^2)
    # sqrt(B / 2g); the equivalent linear damping of -b2 |p| p is 8/(3 pi) b2 w phi_a
    omega_hat = omega * math.sqrt(FORM.beam / (2.0 * G))
    b_hat = 4.0 * omega_hat * amplitude * cr / (3.0 * math.pi * 0.7 * (25.0 / 8.0) ** 3)
    dimensional = b_hat * RHO * FORM.volume * FORM.beam ** 2 / math.sqrt(FORM.beam / (2 * G))
    assert result.eddy_equivalent == pytest.approx(dimensional, rel=1e-9)
    assert 8.0 / (3.0 * math.pi) * result.eddy_quadratic * omega * amplitude == pytest.approx(
        dimensional, rel=1e-9)
    assert result.outside == ()


def test_lift_vanishes_at_rest_and_follows_ikedas_formula_under_way():
    assert ikeda.lift_damping(FORM, RHO, 0.0) == 0.0
    speed = 6.0
    k_n = 2 * math.pi * 8.0 / 150.0 + 0.1 * (4.1 * 25.0 / 150.0 - 0.045)   # C_m 0.95: kappa 0.1
    l_o, l_r = 2.4, 4.0
    expected = (0.5 * RHO * 150.0 * 8.0 * speed * k_n * l_o * l_r
                * (1 - 1.4 * 2.0 / l_r + 0.7 * 4.0 / (l_o * l_r)))
    assert ikeda.lift_damping(FORM, RHO, speed) == pytest.approx(expected, rel=1e-12)


def _form(mesh):
    cfg = Config().replace({'ship.mesh': mesh})
    hull = load_hull(cfg)
    eq = solve_equilibrium(cfg, hull, force_method='clipped', position=(0.0, 0.0), yaw=0.0)
    from scipy.spatial.transform import Rotation
    rotation = Rotation.from_euler('xyz', [eq.roll, eq.pitch, 0.0]).as_matrix()
    form = ikeda.hull_form(hull.vertices, hull.faces, hull.center_of_mass, rotation,
                           float(eq.position[2]), cfg['ocean.sea_level'])
    return cfg, hull, form


def test_hull_form_of_the_box_and_archimedes():
    cfg, hull, form = _form('builtin:box')
    extent = np.ptp(np.asarray(hull.vertices), axis=0)
    assert form.length == pytest.approx(extent[0], rel=1e-6)
    assert form.beam == pytest.approx(extent[1], rel=1e-6)
    assert form.block_coefficient == pytest.approx(1.0, rel=1e-3)
    assert form.midship_coefficient == pytest.approx(1.0, rel=1e-3)
    assert form.volume == pytest.approx(hull.total_mass / cfg['density'], rel=1e-3)
    result = ikeda.roll_damping(form, 1.5, cfg['density'], NU)
    assert any(text.startswith('C_B') for text in result.outside)


def test_ikeda_method_sets_the_kernels_roll_damping():
    from ship_sim.dynamics.simulation import Simulation
    cfg = Config().replace({'ship.mesh': 'builtin:box', 'hydrodynamics.model': 'linear',
                            'hydrodynamics.roll_damping_method': 'ikeda',
                            'ship.start_at_equilibrium': True})
    sim = Simulation(cfg)
    assert sim.hydrodynamics_note == ''
    inertia = sim._axes @ np.diag(sim._moments) @ sim._axes.T
    expected = sim.hydrodynamics.ikeda(cfg, float(inertia[0, 0]))
    params = sim._params
    assert expected.friction > 0.0
    assert params[layout.PARAM_SIZE + layout.H_ROLL_LINEAR] == expected.linear
    assert params[layout.PARAM_SIZE + layout.H_ROLL_QUADRATIC] == expected.eddy_quadratic


def test_a_form_far_outside_the_fit_gets_friction_and_no_eddy_part():
    """A 1 kg torus floats 6 mm deep (B/d 370): the eddy fit's exponent overflows there, so
    it has no eddy part and the particulars are reported outside, never an exception."""
    form = ikeda.HullForm(length=2.2, beam=2.2, draft=0.0059, volume=0.00098,
                          midship_area=0.00029, og=-0.486)
    result = ikeda.roll_damping(form, 3.0, 1020.0, NU)
    assert result.eddy_quadratic == 0.0 and result.eddy_equivalent == 0.0
    assert math.isfinite(result.friction) and result.friction > 0.0
    assert any(text.startswith('B/d') for text in result.outside)
