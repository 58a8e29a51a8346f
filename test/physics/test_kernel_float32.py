"""The float32 two-phase triangle sums (solver.precision float32) against the float64 ones.

- forces, torques and wetted area agree with the float64 kernel within a bound derived from
  float32 rounding (unit roundoff eps = 2^-24 ~ 6e-8), for both force methods (centroid,
  level waterline), on a wavy and a flat sea, for two hulls;
- the float32 path really runs (no silent fall-back to float64): its results differ from the
  float64 ones (which are deterministic, so a fall-back would reproduce them to the bit), and
  its work arrays are float32; in still water its 'level' waterline is exact to float64
  accuracy (closed forms for the wet rows, the band at float64 depths);
- float32 trajectories agree with float64 ones to float32 rounding and are bit-identical
  across two processes.

The rounding bound (per triangle a, depth d_a at the centroid, A_a its area):
the depth is a chain of a few float32 operations on the offset R r_a (|R| <= 1), the still
depth s - p_z, the window heights and the bilinear fractions (their error eps |u| cells times
the largest height step between neighbouring nodes), so
``delta d_a <= 2 eps (2 |s - p_z| + 6 |r_a|_1 + 7 max|eta| + |d_a| + (u_max + v_max +
10 |r_a|_1 / cell) max|step|)`` (factor 2 for safety).  Both force methods are Lipschitz in d
with constant A_a (the centroid rule's max(d, 0); the clipped integral of max(d - up.x, 0)),
so a depth error moves the force by at most A_a delta d_a and the torque by at most
A_a (|r_a| + radius_a) delta d_a.  The float32 block sums of B = 512 terms add at most
(B + 2) eps sum |term| (worst-case summation bound gamma_B plus the casts of the table).
"""
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics import kernel, layout
from ship_sim.dynamics.kernel import forces
from ship_sim.dynamics.simulation import Simulation

EPS32 = 2.0 ** -24
WAVY = {'ocean.spectrum': 'jonswap', 'ocean.significant_wave_height': 1.0,
        'ocean.peak_period': 3.0, 'ocean.grid_size': 64, 'ocean.patch_size': 80.0,
        'ocean.seed': 7, 'ocean.sea_level': 0.3}
FLAT = {'ocean.spectrum': 'flat', 'ocean.grid_size': 64, 'ocean.patch_size': 80.0,
        'ocean.sea_level': 0.3}
METHODS = {'centroid': {'hydrostatics.method': 'centroid'},
           'level': {'hydrostatics.method': 'clipped', 'hydrostatics.waterline': 'level'}}
POSES = {'builtin:torus': ((3.0, -2.0, 0.35), (0.2, -0.15, 0.7)),
         'builtin:box': ((-5.0, 4.0, 0.25), (0.1, 0.25, -0.4))}


def _simulation(mesh, sea, method, precision='float32'):
    position, euler = POSES[mesh]
    config = Config({'ship.mesh': mesh, 'ship.initial_position': list(position),
                     'ship.initial_orientation': list(euler), **sea, **METHODS[method],
                     'solver.precision': precision})
    return Simulation(config)


def _loads(sim, t0=1.0, t1=1.05, t=1.02):
    """(float64 acc, float32 acc, rot, window, winfo, state, params) of one evaluation."""
    inputs = sim.kernel_inputs()
    tri, verts, modes = inputs['tri'], inputs['verts'], inputs['modes']
    params = inputs['params'].copy()
    params[kernel.P_GRID_T0] = t0
    params[kernel.P_GRID_T1] = t1
    flat = sim.ocean.is_flat
    params[kernel.P_ZMAX] = sim.ocean.sea_level if flat else np.inf
    grids = ((np.zeros((1, 1)),) * 4 if flat else
             sim.ocean.height_and_rate(t0) + sim.ocean.height_and_rate(t1))
    state = inputs['state'].copy()
    state[kernel.S_TIME] = t
    results = []
    for precision in ('float64', 'float32'):
        rot = np.empty((3, 3))
        acc = np.empty(kernel.LOAD_SIZE)
        winfo = np.zeros(kernel.WIN_INFO_SIZE)
        win = kernel.make_window(state, tri, params, modes, *grids, rot, winfo)
        if precision == 'float64':
            kernel.evaluate(state, tri, verts, params, modes, *grids, win, winfo, rot, acc)
        else:
            work = forces.single_workspace(sim.kernel_inputs()['tables'], modes, win)
            assert work[0].dtype == np.float32 and work[0].shape[1] == tri.shape[0]
            forces.evaluate_at_precision(state, tri, verts, params, modes, *grids, win, winfo,
                                         rot, acc, work)
        results.append((acc.copy(), rot.copy(), win.copy(), winfo.copy()))
    return results, state, params


def _depths(sim, rot, win, winfo, state, params):
    """Centroid depths below the (window-interpolated) surface, in numpy float64."""
    tri = sim.kernel_inputs()['tri']
    r = tri[:, kernel.TRIANGLE.span('r')]
    centre = state[kernel.STATE.span('pos')] + r @ rot.T
    depth = params[kernel.P_SEA_LEVEL] - centre[:, 2]
    extra = {'u_max': 0.0, 'eta_max': 0.0, 'step_max': 0.0}
    if win.size:
        u = centre[:, 0] / params[kernel.P_CELL] - winfo[kernel.W_J0]
        v = centre[:, 1] / params[kernel.P_CELL] - winfo[kernel.W_I0]
        j = np.floor(u).astype(int)
        i = np.floor(v).astype(int)
        ax, ay = u - j, v - i
        depth += ((1 - ay) * ((1 - ax) * win[i, j] + ax * win[i, j + 1])
                  + ay * ((1 - ax) * win[i + 1, j] + ax * win[i + 1, j + 1]))
        extra = {'u_max': float(u.max() + v.max()), 'eta_max': float(np.abs(win).max()),
                 'step_max': float(max(np.abs(np.diff(win, axis=0)).max(),
                                       np.abs(np.diff(win, axis=1)).max()))}
    return depth, extra


@pytest.mark.parametrize('sea', ['wavy', 'flat'])
@pytest.mark.parametrize('method', sorted(METHODS))
@pytest.mark.parametrize('mesh', sorted(POSES))
def test_float32_load_agrees_with_float64_within_the_rounding_bound(mesh, method, sea):
    sim = _simulation(mesh, WAVY if sea == 'wavy' else FLAT, method)
    ((acc64, rot, win, winfo), (acc32, _, _, _)), state, params = _loads(sim)
    if sea == 'wavy':
        assert win.size > 0                       # the float32 sums need the window
    depth, extra = _depths(sim, rot, win, winfo, state, params)
    tri = sim.kernel_inputs()['tri']
    verts = sim.kernel_inputs()['verts']
    area = tri[:, kernel.T_AREA]
    radius = tri[:, kernel.T_RADIUS]
    r1 = np.abs(tri[:, kernel.TRIANGLE.span('r')]).sum(axis=1)
    still = abs(params[kernel.P_SEA_LEVEL] - state[kernel.S_POS + 2])
    delta = 2.0 * EPS32 * (2.0 * still + 6.0 * r1 + 7.0 * extra['eta_max'] + np.abs(depth)
                           + (extra['u_max'] + 10.0 * r1 / params[kernel.P_CELL])
                           * extra['step_max'])
    block = forces.BLOCK + 2.0
    # only rows that can be wet count (a row dry by more than its radius adds nothing)
    near = depth > -(radius + delta)
    rho_g = params[kernel.P_DENSITY] * params[kernel.P_GRAVITY]
    lever = np.linalg.norm(tri[:, kernel.TRIANGLE.span('r')], axis=1) + radius
    force_tol = rho_g * np.sum((area * (delta + block * EPS32 * np.abs(depth)))[near])
    torque_tol = rho_g * np.sum((area * lever * (delta + block * EPS32 * np.abs(depth)))[near])
    if method == 'level':
        moments = np.abs(verts[:, kernel.VERTEX.span('level_moment')]).sum(axis=1)
        torque_tol += rho_g * block * EPS32 * np.sum(moments[near])
    if method == 'level' and sea == 'wavy':
        # the float32 band pass sorts its sub-blocks by their corners' depths on each row's
        # level plane into all dry (skipped), all wet (whole triangles) and the rest
        # (clipped): each kind occurs in the box's load (the thin torus has no 32 band rows
        # all wet)
        pz = state[kernel.S_POS + 2]
        centroid = tri[:, kernel.TRIANGLE.span('r')]
        corners = np.stack([depth - (verts[:, getattr(layout, f'V_CORNER{c}') + np.arange(3)]
                                     - centroid) @ rot[2] for c in range(3)], axis=1)
        n_tri = forces.active_rows(tri, rot, pz, winfo[kernel.W_ZMAX], params,
                                   kernel.T_KEY_LOWEST)
        n_wet = forces.wet_rows(tri, verts, rot, pz, winfo[kernel.W_ZMIN], params, n_tri)
        kinds = set()
        for start in range(n_wet, n_tri, forces.BLOCK):
            stop = min(start + forces.BLOCK, n_tri)
            for sub in range(start, stop, forces.SUB_BLOCK):
                rows = slice(sub, min(sub + forces.SUB_BLOCK, stop))
                kinds.add('dry' if corners[rows].max() <= 0.0 else
                          'wet' if corners[rows].min() > 0.0 else 'cut')
        expected = {'dry', 'wet', 'cut'} if mesh == 'builtin:box' else {'dry', 'cut'}
        assert expected <= kinds, kinds
    force_err = np.abs(acc32[kernel.LOAD.span('force')] - acc64[kernel.LOAD.span('force')])
    torque_err = np.abs(acc32[kernel.LOAD.span('torque')] - acc64[kernel.LOAD.span('torque')])
    print(f'float32 - float64: force {force_err.max():.3g} N (bound {force_tol:.3g}), '
          f'torque {torque_err.max():.3g} N m (bound {torque_tol:.3g})')
    assert np.all(force_err <= force_tol), (force_err, force_tol)
    assert np.all(torque_err <= torque_tol), (torque_err, torque_tol)
    # wetted area: the rows whose wet part a depth error can change, whole, plus summation
    changing = (np.abs(depth) <= delta) if method == 'centroid' else (
        np.abs(depth) < radius + delta)
    area_tol = area[changing].sum() + block * EPS32 * area[near].sum()
    assert abs(acc32[kernel.L_WET_AREA] - acc64[kernel.L_WET_AREA]) <= area_tol
    # the float32 sums ran: float64 is deterministic, so a fall-back would match to the bit
    assert np.any(acc32[:kernel.L_WET_AREA] != acc64[:kernel.L_WET_AREA])
    scale = np.abs(acc64[kernel.LOAD.span('force')]).max()
    if sea == 'flat' and method == 'level':
        # still water: the wet rows in closed form and the band at float64 depths, so the
        # float64 sums' accuracy although the path is the float32 one (the work arrays)
        assert force_err.max() <= 1e-12 * scale
    else:
        # ... and their error is of float32 size, not float64's (relative > 1e-12)
        assert force_err.max() > 1e-12 * scale


def test_float32_work_arrays_only_where_the_float32_sums_run():
    sim = _simulation('builtin:box', WAVY, 'centroid')
    inputs = sim.kernel_inputs()
    win = np.zeros((3, 5))
    for precision, method, rows in (('float32', 'centroid', kernel.SINGLE_ROWS),
                                    ('float32', 'level', kernel.SINGLE_ROWS),
                                    ('float64', 'centroid', 0), ('float64', 'level', 0)):
        modes = inputs['modes'].copy()
        modes[kernel.M_PRECISION] = layout.PRECISIONS[precision]
        modes[kernel.M_HYDRO] = (layout.HYDRO_CENTROID if method == 'centroid'
                                 else layout.HYDRO_LEVEL)
        table, win32, scratch, cells, band = forces.single_workspace(inputs['tables'], modes,
                                                                     win)
        assert table.shape[0] == rows
        # the float64 band is still water's: on this wavy sea the level waterline's band pass
        # reads the float32 table
        assert band.dtype == np.float64 and band.shape[0] == 0
        assert (table.dtype, win32.dtype, scratch.dtype, cells.dtype) == (
            np.float32, np.float32, np.float32, np.int32)
        if rows:
            assert win32.size == win.size
            np.testing.assert_array_equal(table[kernel.F_AREA], np.float32(
                inputs['tri'][:, kernel.T_AREA]))
    # still water (the modes of a flat sea): the level waterline's band in float64 instead
    modes = inputs['modes'].copy()
    modes[kernel.M_PRECISION] = layout.PRECISION_FLOAT32
    modes[kernel.M_HYDRO] = layout.HYDRO_LEVEL
    modes[kernel.M_FLAT] = 1
    band = forces.single_workspace(inputs['tables'], modes, win)[4]
    assert band.dtype == np.float64 and band.shape[0] == kernel.BAND_ROWS
    # the 'corners' waterline has no float32 sums: the float64 ones run
    modes[kernel.M_HYDRO] = layout.HYDRO_CLIPPED
    assert forces.single_workspace(inputs['tables'], modes, win)[0].size == 0


TRAJECTORY = '''
import numpy as np
from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
config = Config({config!r})
sim = Simulation(config)
sim.step(4)
print(sim.kernel_inputs()['state'].tobytes().hex())
'''


@pytest.mark.parametrize('method', sorted(METHODS))
def test_float32_trajectory_is_close_to_float64_and_identical_across_processes(method):
    config = {'ship.mesh': 'builtin:torus', **WAVY, **METHODS[method],
              'ship.start_at_equilibrium': True, 'solver.substeps': 20,
              'solver.precision': 'float32'}
    root = pathlib.Path(__file__).resolve().parents[2]
    runs = [subprocess.run([sys.executable, '-c', TRAJECTORY.format(config=config)], cwd=root,
                           capture_output=True, text=True, timeout=900) for _ in range(2)]
    for run in runs:
        assert run.returncode == 0, run.stderr
    assert runs[0].stdout == runs[1].stdout
    state32 = np.frombuffer(bytes.fromhex(runs[0].stdout.strip()), dtype=np.float64)
    sim64 = Simulation(Config({**config, 'solver.precision': 'float64'}))
    sim64.step(4)
    state64 = sim64.kernel_inputs()['state']
    position = kernel.STATE.span('pos')
    # 4 frames of a floating torus: float32 depths (~1e-7 m relative) move the position by
    # far less than a micrometre; a wrong float32 sum (a cell off, a lost triangle) by mm
    gap = np.abs(state32[position] - state64[position]).max()
    assert 0.0 < gap < 1e-6, gap


@pytest.mark.parametrize('mesh', sorted(POSES))
def test_still_water_wet_rows_are_summed_in_closed_form(mesh):
    """float32 in still water: the certainly wet rows in float64 closed form (prefix sums).

    A fully submerged hull (every row certainly wet, no band to sum in float32) must get
    Archimedes' load to float64 accuracy: F = rho g V up (V and the centre of buoyancy B from
    trimesh's mass properties of the mesh) and the torque (B - G) x F about the COM G.  The
    float32 block sums would be off by ~1e-7 of the load (the rounding bound above).
    """
    import trimesh
    position, euler = POSES[mesh]
    sim = Simulation(Config({'ship.mesh': mesh, **FLAT, **METHODS['level'],
                             'ship.initial_position': [position[0], position[1], -6.0],
                             'ship.initial_orientation': list(euler)}))
    assert sim.config['solver.precision'] == 'float32'          # the default
    ((_, _, _, _), (acc32, rot, _, _)), state, params = _loads(sim)
    solid = trimesh.Trimesh(np.asarray(sim.hull.vertices, float),
                            np.asarray(sim.hull.faces), process=False)
    rho_g = params[kernel.P_DENSITY] * params[kernel.P_GRAVITY]
    buoyancy = np.array([0.0, 0.0, rho_g * solid.volume])
    world_com = state[kernel.STATE.span('pos')]
    # the hull's mass centre (its painted masses) sits at the simulation's position
    lever = rot @ (solid.center_mass - np.asarray(sim.hull.center_of_mass, float))
    force = rot @ acc32[kernel.LOAD.span('force')]
    torque = rot @ acc32[kernel.LOAD.span('torque')]
    np.testing.assert_allclose(force, buoyancy, rtol=0, atol=1e-12 * buoyancy[2])
    np.testing.assert_allclose(torque, np.cross(lever, buoyancy), rtol=0,
                               atol=1e-11 * buoyancy[2])
    assert world_com[2] == pytest.approx(-6.0)
