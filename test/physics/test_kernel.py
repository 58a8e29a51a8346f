"""The compiled kernel against independent evaluations.

- forces and torques: the statics engineer's plain-numpy reference (ship_sim.hull.hydrostatics) on
  a posed hull in a wavy sea, between two grid times, both force methods, with and without
  the kernel's ocean window, across the periodic wrap of the patch;
- the kernel's ocean sampling against ship_sim.ocean.surface.interpolated_height (the same
  compiled sampler, ship_sim.ocean.sampler: equal to the last bit);
- rotations against scipy; orthonormality and the exact spin angle over 10^5 solver steps;
- the dry-triangle bound never skips a wet triangle.
"""
import math
import pathlib
import subprocess
import sys

from numba.core.dispatcher import Dispatcher
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.dynamics import kernel
from ship_sim.dynamics.simulation import Simulation
from ship_sim.geometry import rotation
from ship_sim.hull.hydrostatics import hull_hydrostatics
from ship_sim.hull.loading import load_hull
from ship_sim.ocean import sampler
from ship_sim.ocean.surface import interpolated_heights

WAVY = {'ocean.spectrum': 'jonswap', 'ocean.significant_wave_height': 1.0,
        'ocean.peak_period': 3.0,
        'ocean.grid_size': 64, 'ocean.patch_size': 80.0, 'ocean.seed': 7,
        'ocean.sea_level': 0.3}


def _posed(mesh: str, position, euler, extra=None) -> Simulation:
    config = Config({'ship.mesh': mesh, 'ship.initial_position': list(position),
                     'ship.initial_orientation': list(euler), **WAVY, **(extra or {})})
    return Simulation(config)


def _kernel_load(sim: Simulation, t0: float, t1: float, t: float, method: int,
                 window: bool) -> tuple[np.ndarray, np.ndarray, float]:
    """World pressure force, torque about the COM and wetted area from the kernel."""
    eta0, rate0 = sim.ocean.height_and_rate(t0)
    eta1, rate1 = sim.ocean.height_and_rate(t1)
    top0, fast0 = kernel.grid_bound(eta0, rate0)
    top1, fast1 = kernel.grid_bound(eta1, rate1)
    params = sim.kernel_inputs()['params'].copy()
    params[kernel.P_GRID_T0] = t0
    params[kernel.P_GRID_T1] = t1
    # a global surface bound (Hermite h10, h11 <= 4/27): exercises skipping outside the window
    params[kernel.P_ZMAX] = (sim.ocean.sea_level + max(top0, top1)
                             + 4.0 / 27.0 * (t1 - t0) * (fast0 + fast1) + 1e-9)
    modes = sim.kernel_inputs()['modes'].copy()
    modes[kernel.M_HYDRO] = method
    state = sim.kernel_inputs()['state'].copy()
    state[kernel.S_TIME] = t
    rot = np.empty((3, 3))
    acc = np.empty(kernel.LOAD_SIZE)
    winfo = np.zeros(kernel.WIN_INFO_SIZE)
    tri, verts = sim.kernel_inputs()['tri'], sim._verts
    win = kernel.make_window(state, tri, params, modes, eta0, rate0, eta1, rate1, rot, winfo)
    if not window:
        win = np.empty((0, 0))
        winfo[:] = 0.0
        winfo[kernel.W_ZMAX] = params[kernel.P_ZMAX]
    assert (win.size > 0) == window
    kernel.evaluate(state, tri, verts, params, modes, eta0, rate0, eta1, rate1, win, winfo,
                    rot, acc)
    return (rot @ acc[kernel.LOAD.span('force')], rot @ acc[kernel.LOAD.span('torque')],
            acc[kernel.L_WET_AREA])


def _reference(sim: Simulation, t0: float, t1: float, t: float, method: str):
    eta0, rate0 = sim.ocean.height_and_rate(t0)
    eta1, rate1 = sim.ocean.height_and_rate(t1)

    def surface(x, y):
        x = np.ascontiguousarray(np.ravel(x), dtype=float)
        y = np.ascontiguousarray(np.ravel(y), dtype=float)
        out = np.empty_like(x)
        interpolated_heights(eta0, rate0, eta1, rate1, t0, t1, sim.ocean.cell_size, x, y, t,
                             out)
        return out + sim.ocean.sea_level

    def shaped(x, y):
        return surface(x, y).reshape(np.shape(x))

    state = sim.state
    return hull_hydrostatics(sim.hull, state.position, state.orientation, shaped,
                             sim.config['density'], sim.config['gravity'], method)


CASES = [
    ('builtin:torus', (3.3, -2.1, 0.2), (0.3, -0.2, 1.0)),
    ('builtin:box', (-41.0, 95.5, -0.3), (0.1, 0.25, -2.0)),      # across the periodic wrap
    ('builtin:cargo', (10.0, 5.0, 0.0), (0.05, -0.03, 0.7)),
    ('builtin:box', (5.0, 3.0, 0.5), (1.2, 0.4, 0.3)),           # steep heel: the row cut
    ('builtin:cargo', (-20.0, 7.0, 3.0), (2.9, 0.1, -1.2)),      # capsized: no row cut
]


@pytest.mark.parametrize('mesh, position, euler', CASES)
@pytest.mark.parametrize('method', ['centroid', 'clipped'])
def test_kernel_forces_match_numpy_reference(mesh, position, euler, method):
    sim = _posed(mesh, position, euler)
    t0, t1, t = 2.0, 2.05, 2.0317
    ref = _reference(sim, t0, t1, t, method)
    scale_f = np.abs(ref.force).max()
    scale_t = np.abs(ref.torque).max() + scale_f * 1.0
    assert scale_f > 1e3                      # really wet
    for window in (True, False):
        force, torque, wet = _kernel_load(sim, t0, t1, t, kernel.HYDRO_METHODS[method],
                                          window)
        np.testing.assert_allclose(force, ref.force, rtol=0, atol=1e-10 * scale_f)
        np.testing.assert_allclose(torque, ref.torque, rtol=0, atol=1e-9 * scale_t)
        assert wet == pytest.approx(ref.wetted_area, rel=1e-10)


def test_kernel_sampling_equals_ocean_sampler_exactly():
    sim = _posed('builtin:torus', (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
    eta0, rate0 = sim.ocean.height_and_rate(1.0)
    eta1, rate1 = sim.ocean.height_and_rate(1.05)
    rng = np.random.default_rng(3)
    x = rng.uniform(-300.0, 300.0, 500)
    y = rng.uniform(-300.0, 300.0, 500)
    params = np.zeros(kernel.PARAM_SIZE)
    params[kernel.P_GRID_T0] = 1.0
    params[kernel.P_GRID_T1] = 1.05
    for t in (1.0, 1.013, 1.05):
        expected = np.empty_like(x)
        interpolated_heights(eta0, rate0, eta1, rate1, 1.0, 1.05, sim.ocean.cell_size, x, y,
                             t, expected)
        b = kernel.hermite_basis(params, t)
        got = np.array([sampler.sample_height(eta0, rate0, eta1, rate1,
                                              1.0 / sim.ocean.cell_size, *b, xi, yi)
                        for xi, yi in zip(x, y)])
        assert np.array_equal(got, expected)


def test_dry_bound_never_skips_a_wet_triangle():
    """The skipped (bounded-dry) triangles never matter: equal to the unskipped reference."""
    sim = _posed('builtin:torus', (1.0, 2.0, 0.35), (0.2, 0.1, 0.0))
    for method in (kernel.HYDRO_CENTROID, kernel.HYDRO_CLIPPED):
        for t in np.linspace(0.0, 0.05, 6):
            force, torque, _ = _kernel_load(sim, 0.0, 0.05, t, method, True)
            ref = _reference(sim, 0.0, 0.05, t, 'centroid' if method == 0 else 'clipped')
            np.testing.assert_allclose(force, ref.force, atol=1e-9 * (1 + abs(ref.force).max()))


def test_quaternion_exponential_matches_scipy_rotvec():
    rng = np.random.default_rng(5)
    for _ in range(20):
        w = rng.normal(size=3) * rng.choice([1e-9, 1e-3, 1.0, 10.0])
        dt = rng.uniform(-0.3, 0.3)
        q = np.array(rotation.quat_exp(w[0], w[1], w[2], dt))
        expected = Rotation.from_rotvec(w * dt).as_matrix()
        np.testing.assert_allclose(rotation.rotation_matrix(q), expected, atol=1e-14)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
@pytest.mark.parametrize('rotation', ['thesis', 'momentum'])
def test_rotation_stays_orthonormal_over_1e5_steps(rotation):
    """A free spin about a principal axis, 10^5 solver steps: R orthonormal, angle = w t."""
    spin = 1.7   # rad/s about the box's largest principal axis (the mesh tilts it ~1e-6)
    config = Config({'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat',
                     'ocean.grid_size': 4, 'ocean.sea_level': -1.0e4,
                     'solver.rotation': rotation, 'solver.method': 'leapfrog',
                     'solver.frame_rate': 10.0, 'solver.substeps': 1000})
    hull = load_hull(config)
    axis = np.linalg.eigh(hull.inertia)[1][:, 2]
    sim = Simulation(config.replace({'ship.initial_angular_velocity': list(spin * axis)}),
                     hull=hull)
    state = sim.step(100)                       # 100 frames x 1000 steps
    rot = state.rotation_matrix()
    np.testing.assert_allclose(rot.T @ rot, np.eye(3), atol=1e-13)
    expected = Rotation.from_rotvec(spin * state.time * axis).as_matrix()
    np.testing.assert_allclose(rot, expected, atol=1e-9)
    assert np.linalg.norm(state.orientation) == pytest.approx(1.0, abs=1e-15)


def test_frame_reports_evaluations_and_end_state_force():
    """out[] holds the load of the end state: equal to a fresh evaluation at that pose."""
    sim = _posed('builtin:torus', (0.0, 0.0, 0.3), (0.1, 0.0, 0.0),
                 {'solver.substeps': 4, 'hydrostatics.method': 'centroid',
                  'ocean.precision': 'float64',    # the reference's method, exact grids
                  'solver.precision': 'float64'})  # and float64 sums
    state = sim.step(3)
    eta, rate = sim.ocean.height_and_rate(state.time)
    ref = hull_hydrostatics(sim.hull, state.position, state.orientation,
                            lambda x, y: sim.ocean.sample(x, y, state.time),
                            sim.config['density'], sim.config['gravity'], 'centroid')
    np.testing.assert_allclose(state.force, ref.force, atol=1e-8 * abs(ref.force).max())
    np.testing.assert_allclose(state.torque, ref.torque,
                               atol=1e-8 * (abs(ref.torque).max() + abs(ref.force).max()))
    assert math.isfinite(state.wetted_area) and state.wetted_area > 0.0


@pytest.mark.parametrize('method', ['centroid', 'clipped'])
def test_blown_up_state_does_not_crash_the_kernel(method):
    """A non-finite pose gives non-finite numbers, never an out-of-bounds read."""
    sim = _posed('builtin:torus', (0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                 {'hydrostatics.method': method, 'solver.substeps': 2})
    inputs = sim.kernel_inputs()
    eta0, rate0 = sim.ocean.height_and_rate(0.0)
    eta1, rate1 = sim.ocean.height_and_rate(0.05)
    params = inputs['params'].copy()
    params[kernel.P_GRID_T1] = 0.05
    params[kernel.P_ZMAX] = 10.0
    for bad in (np.nan, np.inf, -np.inf, 1e300):
        state = inputs['state'].copy()
        state[kernel.S_POS] = bad
        state[kernel.S_POS + 1] = -bad
        out = np.zeros(kernel.OUT_SIZE)
        kernel.advance_frame(state, inputs['tri'], sim._verts, inputs['tables'], params,
                             inputs['modes'], inputs['drift_coef'], inputs['kick_coef'],
                             sim._key_times, sim._key_pos, eta0, rate0, eta1, rate1, out)
        assert not np.isfinite(state[kernel.S_POS]) or abs(state[kernel.S_POS]) > 1e100


CACHED_START = (
    'from ship_sim.dynamics import kernel\n'
    'from ship_sim.config import Config\n'
    'from ship_sim.dynamics.simulation import Simulation\n'
    "sim = Simulation(Config({'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat',\n"
    "                         'ocean.grid_size': 4, 'solver.substeps': 2}))\n"
    'sim.step(1)\n'
    'stats = kernel.advance_frame.stats\n'
    'print(sum(stats.cache_hits.values()), sum(stats.cache_misses.values()))\n')


def test_second_start_loads_the_compiled_frame_from_the_cache():
    """A fresh process finds advance_frame in numba's on-disk cache and does not recompile."""
    root = pathlib.Path(__file__).resolve().parents[2]
    runs = [subprocess.run([sys.executable, '-c', CACHED_START], cwd=root, capture_output=True,
                           text=True, timeout=600, check=True).stdout.split()
            for _ in range(2)]                # the first one fills the cache if it is cold
    hits, misses = (int(n) for n in runs[1])
    assert hits >= 1 and misses == 0


def test_the_cache_is_keyed_to_every_file_the_kernel_inlines(tmp_path):
    """An edit of any file the kernel is built of recompiles it (numba alone would only look
    at each function's own file and keep running stale inlined code)."""
    modules = (kernel.forces, kernel.frame, kernel.froude_krylov, kernel.radiation,
               kernel.rigid, kernel.terms, kernel.vessel, kernel.window)
    expected = kernel.caching.sources_digest(
        [m.__file__ for m in modules] + [kernel.caching.__file__, kernel.layout.__file__,
                                         kernel.control.__file__, rotation.__file__,
                                         sampler.__file__])
    for module in modules:
        for name, value in vars(module).items():
            if isinstance(value, Dispatcher):
                # every compiled function a kernel module uses comes from a digested file
                assert sys.modules[value.py_func.__module__].__file__ in {
                    m.__file__ for m in modules + (kernel.control, rotation, sampler)}, name
                if value.py_func.__module__ == module.__name__:
                    assert value._cache._cache_file._source_stamp[1] == expected, name
    one = tmp_path / 'a.py'
    one.write_text('x = 1\n')
    before = kernel.caching.sources_digest([str(one)])
    one.write_text('x = 2\n')
    assert kernel.caching.sources_digest([str(one)]) != before
