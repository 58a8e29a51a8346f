"""hydrodynamics.froude_krylov nonlinear: the incident pressure on the instantaneous wet surface.

Truths, none of them ship_sim's own output:
- still water: the integral is the clipped hydrostatic load (Archimedes; the corners
  waterline clips the same triangles);
- the depth levels against the exact mode sum of linear wave theory,
  q = sum h(k, t) Z_k(z) e^{i k.x} summed over every mode of the sea at sample points
  (numpy, no FFT), on grid nodes so that only the interpolation in z is measured;
- the decay of one regular wave's pressure, e^{k z} in deep water and cosh k (z + h) / cosh k h
  in finite depth (Airy), at the Wheeler-stretched depth z - eta (deep);
- the box held at its equilibrium in a small regular head wave: the first harmonic of the
  load minus the still-water one against the linear Froude-Krylov force of the same box by
  the closed-form pressure rho g a e^{k z} cos(k.x - w t) integrated over its mean wetted
  faces by Gauss-Legendre quadrature (nonlinear FK tends to linear FK as a -> 0: the changes
  are O(a^2), at zero and twice the wave frequency, so the first harmonic at a = 1 cm is the
  linear one up to the mesh's and the levels' discretisation);
- the box's heave and pitch RAOs in regular head waves (3.1 and 4.5 s) against Capytaine's,
  solved in the test (test/physics/coarse_box.py), with the excitation then its diffraction
  part only, within 10 % (as the linear model's own RAO test).
"""
import math
import pathlib

import numpy as np
import pytest
from regular_waves import capytaine_rao, head_sea, steady_heave_and_pitch  # test/physics/

from ship_sim import Config, Simulation
from ship_sim.dynamics import kernel, layout
from ship_sim.dynamics.kernel import froude_krylov
from ship_sim.ocean import pressure
from ship_sim.ocean.surface import OceanSurface
from ship_sim.seakeeping import timedomain

G = 9.8
RHO = 1020.0
BOX = {'ship.mesh': 'builtin:box', 'density': RHO, 'gravity': G, 'solver.substeps': 4,
       'hydrostatics.method': 'clipped', 'solver.frame_rate': 20.0,
       'hydrodynamics.model': 'linear'}


def load_at(sim, t):
    """The kernel's incident-pressure load (world force, torque) at time t, pose held."""
    ocean = sim.ocean
    eta, rate = ocean.height_and_rate(t)
    levels = sim._pressure.at_time(t)
    params = sim.kernel_inputs()['params'].copy()
    params[layout.P_GRID_T0] = t
    params[layout.P_GRID_T1] = t + 1.0
    state = sim.kernel_inputs()['state'].copy()
    state[layout.S_TIME] = t
    out = np.zeros(layout.OUT_SIZE)
    kernel.froude_krylov_world(state, sim._tri, sim._verts, params, eta, rate, eta, rate,
                               levels, levels, sim._pressure.level_z, out)
    return out[layout.OUT.span('force')], out[layout.OUT.span('torque')]


def head(levels, x, y, zs, t):
    """The kernel's dynamic head q at points (x, y, z_s) at time t (eta sampled as the kernel
    does, at a grid time so that its Hermite weights are (1, 0, 0, 0))."""
    ocean = levels.ocean
    eta, rate = ocean.height_and_rate(t)
    grid = levels.at_time(t)
    inv_cell = 1.0 / ocean.cell_size
    out = np.empty(len(x))
    for p in range(len(x)):
        surface = kernel.sampler.sample_height(eta, rate, eta, rate, inv_cell, 1.0, 0.0, 0.0,
                                               0.0, x[p], y[p])
        out[p] = froude_krylov.dynamic_head(grid, grid, levels.level_z, 0.0, inv_cell, x[p],
                                            y[p], zs[p], surface)
    return out


def test_still_water_is_the_clipped_hydrostatic_load():
    flat = {**BOX, 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
            'hydrostatics.waterline': 'corners'}
    nonlinear = Simulation(Config({**flat, 'hydrodynamics.froude_krylov': 'nonlinear'}))
    still = Simulation(Config(flat))
    assert nonlinear.hydrodynamics_note == '' and nonlinear._pressure is not None
    np.testing.assert_allclose(nonlinear.state.force, still.state.force, rtol=1e-12,
                               atol=1e-9 * np.abs(still.state.force).max())
    np.testing.assert_allclose(nonlinear.state.torque, still.state.torque,
                               atol=1e-9 * np.abs(still.state.force).max())
    weight = nonlinear.hull.total_mass * G
    assert nonlinear.state.force[2] == pytest.approx(weight, rel=1e-6)     # Archimedes
    a, b = nonlinear.step(20), still.step(20)
    np.testing.assert_allclose(a.position, b.position, atol=1e-9)


def test_depth_levels_match_the_exact_mode_sum():
    """A wind sea (Ochi, H_s 2 m) on a 128 x 128 grid: q by the levels vs the exact sum over
    all its modes, at grid nodes (bilinear is exact there) and depths down to the reach."""
    config = Config({'ocean.spectrum': 'ochi', 'ocean.significant_wave_height': 2.0,
                     'ocean.grid_size': 128, 'ocean.patch_size': 320.0, 'gravity': G})
    ocean = OceanSurface(config)
    levels = pressure.PressureLevels(ocean, 20.0, reach=12.0)
    assert 3 <= levels.count <= pressure.MAX_LEVELS
    rng = np.random.default_rng(7)
    nodes = rng.integers(0, 128, size=(2, 300))
    x, y = nodes[0] * ocean.cell_size, nodes[1] * ocean.cell_size
    zs = -12.0 * rng.random(300) ** 2                 # denser near the surface
    t = 3.0
    exact = levels.exact_head(x, y, zs, t)
    measured = head(levels, x, y, zs, t)
    scale = float(np.std(ocean.height_grid(t)))
    error = np.abs(measured - exact) / scale
    print(f'levels {pressure.describe(levels)}; max error {error.max():.4f}, rms '
          f'{np.sqrt(np.mean(error ** 2)):.4f} of the rms eta {scale:.3f} m')
    assert error.max() < 0.01
    top = np.zeros(300)
    np.testing.assert_allclose(head(levels, x, y, top, t), levels.exact_head(x, y, top, t),
                               atol=1e-9 * scale)     # z = 0: the surface itself


@pytest.mark.parametrize('period, depth', [(2.0, 0.0), (6.0, 12.0)])
def test_regular_wave_pressure_decays_as_airy(period, depth):
    ocean, k, omega = head_sea(period, 0.5, n=16, depth=depth)
    levels = pressure.PressureLevels(ocean, 20.0, reach=min(3.0 / k, depth or 3.0 / k))
    t = 0.0
    x = np.zeros(8)
    y = np.zeros(8)
    eta = 0.5 * math.cos(-omega * t)                   # at x = 0
    zs = np.linspace(-0.1, levels.level_z[-1] * 0.999, 8)
    measured = head(levels, x, y, zs, t)
    if depth > 0.0:
        expected = eta * np.cosh(k * (zs + depth)) / math.cosh(k * depth)
    else:
        expected = eta * np.exp(k * zs)
    # the levels' cubic Hermite in z: at most (k dz)^4 / 384 = 1.3 % (ship_sim/ocean/pressure.py)
    np.testing.assert_allclose(measured, expected, rtol=0.013)


def test_stretched_depth_is_zero_on_the_surface():
    for depth in (0.0, 20.0):
        for eta in (-0.7, 0.0, 1.3):
            assert froude_krylov.stretched_depth(eta, eta, depth) == 0.0
            assert froude_krylov.stretched_depth(-depth if depth else -50.0, eta, depth) \
                == pytest.approx(-depth if depth else -50.0 - eta)


def _box_linear_fk(sim, k, omega, amplitude, times):
    """Linear FK load on the box's mean wetted surface (world axes, about the COM) by the
    closed-form pressure rho g a e^{k z} cos(-k x - w t), Gauss-Legendre on each face."""
    rot = sim.state.rotation_matrix()
    com = sim.state.position
    corners = (np.asarray(sim.hull.vertices, float) - sim.hull.center_of_mass) @ rot.T + com
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    nodes, weights = np.polynomial.legendre.leggauss(40)

    def rule(a, b):
        return 0.5 * (b - a) * nodes + 0.5 * (a + b), 0.5 * (b - a) * weights

    bottom_z = lo[2]
    xs, wx = rule(lo[0], hi[0])
    ys, wy = rule(lo[1], hi[1])
    zs, wz = rule(bottom_z, 0.0)
    faces = []      # (points (P, 3), weights (P,), outward normal)
    gx, gy = np.meshgrid(xs, ys, indexing='ij')
    faces.append((np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, bottom_z)], 1),
                  np.outer(wx, wy).ravel(), np.array([0.0, 0.0, -1.0])))
    gx, gz = np.meshgrid(xs, zs, indexing='ij')
    for y, sign in ((lo[1], -1.0), (hi[1], 1.0)):
        faces.append((np.stack([gx.ravel(), np.full(gx.size, y), gz.ravel()], 1),
                      np.outer(wx, wz).ravel(), np.array([0.0, sign, 0.0])))
    gy, gz = np.meshgrid(ys, zs, indexing='ij')
    for x, sign in ((lo[0], -1.0), (hi[0], 1.0)):
        faces.append((np.stack([np.full(gy.size, x), gy.ravel(), gz.ravel()], 1),
                      np.outer(wy, wz).ravel(), np.array([sign, 0.0, 0.0])))
    out = []
    for t in times:
        force = np.zeros(3)
        torque = np.zeros(3)
        for points, w, normal in faces:
            p = RHO * G * amplitude * np.exp(k * points[:, 2]) * np.cos(-k * points[:, 0]
                                                                        - omega * t)
            f = -(p * w)[:, None] * normal
            force += f.sum(axis=0)
            torque += np.cross(points - com, f).sum(axis=0)
        out.append(np.concatenate([force, torque]))
    return np.array(out)


def _first_harmonic(values, times, omega):
    basis = np.stack([np.cos(omega * times), np.sin(omega * times)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, values, rcond=None)
    return coef[0] - 1j * coef[1]


@pytest.mark.parametrize('period', [2.0, 3.1, 4.5])
def test_box_first_harmonic_is_the_linear_froude_krylov_force(period):
    """Tolerance 3 % of the largest component: the levels' z interpolation (< 1 %, above),
    the 32 cells per wavelength of the bilinear sampling ((k dx)^2 / 8 = 0.5 %) and the pressure
    taken linear across the 0.5 m triangles ((k dx)^2 / 24, 1 % at T 2 s)."""
    amplitude = 0.01
    ocean, k, omega = head_sea(period, amplitude, n=32)
    sim = Simulation(Config({**BOX, 'hydrodynamics.froude_krylov': 'nonlinear'}),
                     ocean=ocean, hydrodynamics=_model())
    assert sim.hydrodynamics_note == ''
    still = Simulation(Config({**BOX, 'ocean.spectrum': 'flat', 'ocean.grid_size': 4}),
                       hydrodynamics=_model())
    times = np.linspace(0.0, period, 33)[:-1]
    loads = []
    for t in times:
        force, torque = load_at(sim, t)
        loads.append(np.concatenate([force - still.state.force, torque - still.state.torque]))
    loads = np.array(loads)
    truth = _box_linear_fk(sim, k, omega, amplitude, times)
    for dof in (0, 2, 4):                # surge, heave, pitch (the head sea's modes)
        measured = _first_harmonic(loads[:, dof], times, omega)
        expected = _first_harmonic(truth[:, dof], times, omega)
        print(f'T {period} s dof {dof}: {abs(measured):.5g} vs {abs(expected):.5g}, '
              f'error {abs(measured - expected) / abs(expected):.4f}')
        assert abs(measured - expected) <= 0.03 * abs(expected)


_MODEL = {}


def _model():
    """A ready linear model with a diffraction part (the shipped box database)."""
    if 'box' not in _MODEL:
        sim = Simulation(Config({**BOX, 'ocean.spectrum': 'flat', 'ocean.grid_size': 4}))
        assert sim.hydrodynamics is not None, sim.hydrodynamics_note
        _MODEL['box'] = sim.hydrodynamics.model
    return _MODEL['box']


def test_thesis_model_says_nonlinear_has_no_effect():
    sim = Simulation(Config({**BOX, 'hydrodynamics.model': 'thesis',
                             'hydrodynamics.froude_krylov': 'nonlinear',
                             'ocean.spectrum': 'flat', 'ocean.grid_size': 4}))
    assert sim.hydrodynamics is None and sim._pressure is None
    assert sim.hydrodynamics_note == ('hydrodynamics.froude_krylov nonlinear has no effect: '
                                      'it needs hydrodynamics.model linear (running thesis).')


def test_a_model_without_diffraction_falls_back_to_thesis_saying_why():
    import dataclasses
    model = dataclasses.replace(_model(), diffraction=None)
    sim = Simulation(Config({**BOX, 'hydrodynamics.froude_krylov': 'nonlinear',
                             'ocean.spectrum': 'flat', 'ocean.grid_size': 4}),
                     hydrodynamics=model)
    assert sim.hydrodynamics is None
    assert 'no separate diffraction force' in sim.hydrodynamics_note
    assert sim.hydrodynamics_note.endswith('using thesis. hydrodynamics.froude_krylov '
                                           'nonlinear has no effect: it needs '
                                           'hydrodynamics.model linear (running thesis).')


def test_the_excitation_is_the_diffraction_part_alone():
    ocean, _, _ = head_sea(3.0, 0.1, n=32)
    model = _model()
    sim = Simulation(Config({**BOX, 'hydrodynamics.froude_krylov': 'nonlinear'}), ocean=ocean,
                     hydrodynamics=model)
    np.testing.assert_array_equal(sim.hydrodynamics.model.excitation, model.diffraction)
    linear = Simulation(Config(BOX), ocean=ocean, hydrodynamics=model)
    np.testing.assert_array_equal(linear.hydrodynamics.model.excitation, model.excitation)
    assert linear.kernel_inputs()['modes'][layout.M_FROUDE_KRYLOV] == 0
    assert sim.kernel_inputs()['modes'][layout.M_FROUDE_KRYLOV] == 1


# --- the box's RAOs with nonlinear FK against Capytaine (solved here) ------------------------

RAO_AMPLITUDE = 0.05
RAO_PERIODS = (3.1, 4.5)


@pytest.fixture(scope='module')
def capytaine_box():
    cpt = pytest.importorskip('capytaine')
    from coarse_box import solve_box          # test/physics/coarse_box.py
    hull = Simulation(Config({**BOX, 'ocean.spectrum': 'flat', 'ocean.grid_size': 4,
                              'hydrodynamics.model': 'thesis'})).hull
    dataset = solve_box(cpt, hull, headings=(math.pi,))
    return dataset, timedomain.LinearModel.from_dataset(dataset)


@pytest.mark.parametrize('period', RAO_PERIODS)
def test_box_raos_with_nonlinear_froude_krylov_match_capytaine(capytaine_box, period):
    """Heave and pitch RAOs in a regular head wave of 5 cm within 10 % of Capytaine's (the
    linear model's own test allows the same): the FK force from the mesh integral, the
    diffraction part from X."""
    dataset, model = capytaine_box
    ocean, _, omega = head_sea(period, RAO_AMPLITUDE, n=16)
    ramp = 2.0 * period
    ocean.ramp_time = ramp                    # the incident wave ramps in (grids and levels)
    sim = Simulation(Config({**BOX, 'hydrodynamics.froude_krylov': 'nonlinear'}),
                     ocean=ocean, hydrodynamics=model)
    assert sim.hydrodynamics_note == '' and sim._pressure is not None
    sim.hydrodynamics.excitation.ramp_time = ramp
    measured = steady_heave_and_pitch(sim, period, RAO_AMPLITUDE, ramp + 45.0)
    for mode, value, truth in zip(('heave', 'pitch'), measured, capytaine_rao(dataset, omega)):
        print(f'T {period} s {mode}: {value:.4g} vs Capytaine {truth:.4g} '
              f'({100 * (value / truth - 1):+.1f} %)')
        assert value == pytest.approx(truth, rel=0.10)


def test_a_light_shallow_hull_riding_waves_higher_than_its_draft_gets_no_linear_fk():
    """docs/seakeeping.md, "Validity": the builtin torus (500 kg, draft 0.17 m) of
    config/torus.yaml on config/sea_mild.yaml (H_s 0.54 m).  Linear FK on the still-water
    restoring launches it (dry by the still-water integral on a crest, pushed up by
    rho g A_wp eta), so the default refuses it there and runs the thesis' model, saying why;
    forced (its database's model handed in), it flies.  Nonlinear FK keeps it in the water, as
    the thesis' model does."""
    from ship_sim.seakeeping import database
    config = pathlib.Path(__file__).resolve().parents[2] / 'config'
    highest = {}
    for name, model, fk in (('linear FK', 'linear', 'linear'),
                            ('nonlinear FK', 'linear', 'nonlinear'),
                            ("thesis' model", 'thesis', 'linear')):
        cfg = Config.load(
            [str(config / 'torus.yaml'), str(config / 'sea_mild.yaml')],
            ['ocean.grid_size=64', 'solver.substeps=20', 'control.mode=force',
             'pid.enabled=false', f'hydrodynamics.model={model}',
             f'hydrodynamics.froude_krylov={fk}'])
        sim = Simulation(cfg)
        if name == 'linear FK':
            assert sim.hydrodynamics is None
            assert "reaches the 0.17 m draft of 'builtin:torus'" in sim.hydrodynamics_note
            found, sentence = database.find(cfg)
            assert found is not None, sentence
            sim = Simulation(cfg, hydrodynamics=timedomain.model_from_database(found))
        assert sim.hydrodynamics_note == '' and (sim.hydrodynamics is None) == (model == 'thesis')
        highest[name] = max(sim.step(1).position[2] for _ in range(100))     # 5 s
    # the figures of docs/seakeeping.md, "Validity" (`pytest -s` shows them)
    print('highest centre of mass over 5 s (m): '
          + ', '.join(f'{name} {value:.2f}' for name, value in highest.items()))
    # the centre of mass floats 0.33 m above the sea at rest; the tube's bottom is 0.5 m below it
    assert highest['linear FK'] > 2.0              # measured 4.3 m, still rising
    assert highest['nonlinear FK'] < 1.0           # measured 0.58 m (thesis' model: 0.63 m):
    #                                                the bottom no higher than this sea's crests
