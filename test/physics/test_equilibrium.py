"""Calm-water equilibrium and the hydrostatics report against textbook hydrostatics.

Box barge: V = L B T, KB = T/2, BM = B^2/(12 T), GM = KB + BM - KG, heave 2 pi sqrt(T/g),
roll 2 pi k_xx / sqrt(g GM_T) with k_xx of a uniform box shell worked out by hand; Archimedes
(M = rho V, B under G) for box, torus and cargo with both force methods; the thesis' §3.5
methods against the direct solve; the ``ship-sim hydrostatics`` command-line contract.
"""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import trimesh

from ship_sim.config import Config
from ship_sim.dynamics.equilibrium import find_equilibrium
from ship_sim.errors import ShipSimError
from ship_sim.hull.equilibrium import REPORT_KEYS
from ship_sim.hull.hydrostatics import hull_hydrostatics, world_vertices
from ship_sim.hull.loading import load_hull

RHO = 1020.0
G = 9.8
L, B, H = 10.0, 4.0, 2.0
BOX_MASS = 30000.0                     # kg: draft T = M / (rho L B) = 0.7353 m


def box_config(**extra) -> Config:
    values = {'ship.mesh': 'builtin:box', 'ship.box_size': [L, B, H], 'ship.mass': BOX_MASS,
              'density': RHO, 'gravity': G}
    values.update(extra)
    return Config(values)


def shell_radii_of_gyration(length, beam, height):
    """k_xx, k_yy of a closed box shell of uniform areal density (six plates, by hand)."""
    plates = [  # (area, I_xx / m, I_yy / m) of the plate pairs about the box centre
        (beam * height, (beam ** 2 + height ** 2) / 12, height ** 2 / 12 + length ** 2 / 4),
        (length * height, height ** 2 / 12 + beam ** 2 / 4, (length ** 2 + height ** 2) / 12),
        (length * beam, beam ** 2 / 12 + height ** 2 / 4, length ** 2 / 12 + height ** 2 / 4),
    ]
    total = sum(a for a, _, _ in plates)
    k_xx = math.sqrt(sum(a * ix for a, ix, _ in plates) / total)
    k_yy = math.sqrt(sum(a * iy for a, _, iy in plates) / total)
    return k_xx, k_yy


@pytest.mark.parametrize('force_method', ['clipped', 'centroid'])
def test_box_report_matches_textbook(force_method):
    rep = find_equilibrium(box_config(), force_method=force_method)
    draft = BOX_MASS / (RHO * L * B)
    # Upright box: only the bottom carries vertical pressure, so even the centroid rule is
    # exact here (measured 1e-15); the differences between the methods show when heeled.
    assert rep.draft == pytest.approx(draft, rel=1e-12)
    assert rep.displaced_volume == pytest.approx(L * B * draft, rel=1e-12)
    assert rep.waterplane_area == pytest.approx(L * B, rel=1e-12)
    kb, kg = draft / 2, H / 2
    bm_t, bm_l = B ** 2 / (12 * draft), L ** 2 / (12 * draft)
    assert rep.kb == pytest.approx(kb, rel=1e-12)
    assert rep.kg == pytest.approx(kg, rel=1e-12)
    assert rep.gm_transverse == pytest.approx(kb + bm_t - kg, rel=1e-12)
    assert rep.gm_longitudinal == pytest.approx(kb + bm_l - kg, rel=1e-12)
    assert rep.heave_period == pytest.approx(2 * math.pi * math.sqrt(draft / G), rel=1e-12)
    hull = load_hull(box_config())
    k_xx, k_yy = (math.sqrt(hull.inertia[i, i] / BOX_MASS) for i in (0, 1))
    assert rep.roll_period == pytest.approx(
        2 * math.pi * k_xx / math.sqrt(G * (kb + bm_t - kg)), rel=1e-12)
    assert rep.pitch_period == pytest.approx(
        2 * math.pi * k_yy / math.sqrt(G * (kb + bm_l - kg)), rel=1e-12)
    # That inertia (point masses at 3004 centroids) against the continuous shell by hand:
    # measured k_xx -9.8e-4, k_yy -2.9e-4 (each triangle's own second moment is left out).
    shell_xx, shell_yy = shell_radii_of_gyration(L, B, H)
    assert k_xx == pytest.approx(shell_xx, rel=2e-3)
    assert k_yy == pytest.approx(shell_yy, rel=1e-3)
    np.testing.assert_allclose(rep.center_of_buoyancy[:2], rep.center_of_mass[:2], atol=1e-12)
    assert rep.center_of_buoyancy[2] == pytest.approx(-draft / 2, abs=1e-12)
    assert abs(rep.roll) < 1e-12 and abs(rep.pitch) < 1e-12


def test_position_yaw_and_sea_level_are_kept():
    cfg = box_config(**{'ship.initial_position': [3.0, -4.0, 7.0],
                        'ship.initial_orientation': [0.2, 0.1, 0.8], 'ocean.sea_level': 1.5})
    rep = find_equilibrium(cfg)
    assert rep.position[:2] == pytest.approx([3.0, -4.0], abs=1e-12)
    assert rep.yaw == pytest.approx(0.8, abs=1e-12)
    assert abs(rep.roll) < 1e-9 and abs(rep.pitch) < 1e-9
    assert rep.draft == pytest.approx(BOX_MASS / (RHO * L * B), rel=1e-12)
    assert rep.position[2] == pytest.approx(1.5 - BOX_MASS / (RHO * L * B) + H / 2, abs=1e-12)
    # GM is about the ship's own axes: unchanged by the yaw.
    assert rep.gm_transverse == pytest.approx(find_equilibrium(box_config()).gm_transverse,
                                              rel=1e-12)


def test_unstable_box_reports_no_roll_period():
    # A deep, narrow box: KB + BM < KG -> GM_T < 0, no restoring roll.
    cfg = box_config(**{'ship.box_size': [10.0, 1.0, 4.0], 'ship.mass': 0.5 * 40 * RHO})
    rep = find_equilibrium(cfg)
    assert rep.gm_transverse == pytest.approx(1.0 + 1.0 / 24.0 - 2.0, rel=1e-9)
    assert math.isnan(rep.roll_period)
    assert rep.as_dict()['roll_period'] is None


def test_too_heavy_hull_sinks_with_one_sentence():
    cfg = box_config(**{'ship.mass': 2.0 * L * B * H * RHO})
    with pytest.raises(ShipSimError, match="'ship.mass'.*sinks"):
        find_equilibrium(cfg)


def test_torus_both_methods_archimedes():
    cfg = Config({'ship.mesh': 'builtin:torus'})
    hull = load_hull(cfg)
    for force_method in ('clipped', 'centroid'):
        rep = find_equilibrium(cfg, hull, force_method=force_method)
        own = hull_hydrostatics(hull, rep.position, rep.orientation, 0.0, RHO, G,
                                force_method)
        # Each method balances its own buoyancy against gravity (both are continuous in the
        # pose: measured 2e-15 of M g for both).
        assert own.force[2] == pytest.approx(hull.total_mass * G, rel=1e-12)
        np.testing.assert_allclose(own.torque, 0.0, atol=1e-9 * hull.total_mass * G)
        # The true displaced volume at that pose: exact for clipped, measured +6.0 % for
        # the centroid rule's deeper pose.
        error = rep.displaced_volume / (hull.total_mass / RHO) - 1.0
        if force_method == 'clipped':
            assert abs(error) < 1e-12
        else:
            assert 0.03 < error < 0.09


@pytest.fixture(scope='module')
def cargo_default():
    cfg = Config({'ship.mesh': 'builtin:cargo'})
    return cfg, load_hull(cfg)


@pytest.mark.parametrize('weights', ['', 'nose_heavy'])
def test_cargo_archimedes_and_buoyancy_under_gravity(weights, cargo_default):
    cfg, hull = cargo_default
    if weights:
        cfg = cfg.replace({'ship.weights': weights})
        hull = load_hull(cfg)
    rep = find_equilibrium(cfg, hull, force_method='clipped')
    length = float(np.ptp(hull.vertices[:, 0]))
    # Archimedes M = rho V at the pose, checked with trimesh's plane slice (independent).
    verts = world_vertices(hull, rep.position, rep.orientation)
    sliced = trimesh.intersections.slice_faces_plane(verts, hull.faces,
                                                     np.array([0.0, 0.0, -1.0]), np.zeros(3))
    tri = sliced[0][sliced[1]]
    six = np.einsum('ij,ij->i', tri[:, 0], np.cross(tri[:, 1], tri[:, 2]))
    volume = six.sum() / 6.0
    centroid = (six[:, None] * tri.sum(axis=1) / 4.0).sum(axis=0) / 6.0 / volume
    assert volume == pytest.approx(hull.total_mass / RHO, rel=1e-9)
    # B directly under G (the pressure force through G): trim found to round-off.
    np.testing.assert_allclose(centroid[:2], rep.position[:2], atol=1e-8 * length)
    np.testing.assert_allclose(rep.center_of_buoyancy, centroid, atol=1e-8 * length)
    assert rep.gm_transverse > 0 and rep.gm_longitudinal > rep.gm_transverse
    if weights == 'nose_heavy':
        # Thesis §3.6: the nose-heavy painting trims by the head (positive pitch = bow
        # down, REP 103); measured 0.079 rad against 0.0014 rad for the default painting.
        assert rep.pitch > 0.03
        return
    assert abs(rep.pitch) < 0.01
    # The centroid rule at the same pose, 13,442 even triangles: measured buoyancy -2.1e-4
    # of M g, pitch lever 1.1 mm (7e-6 L); its own rest draft 1.1 mm deeper.
    cen = hull_hydrostatics(hull, rep.position, rep.orientation, 0.0, RHO, G, 'centroid')
    force_error = abs(cen.force[2] / (hull.total_mass * G) - 1.0)
    lever = np.linalg.norm(cen.torque[:2]) / (hull.total_mass * G)
    assert 1e-5 < force_error < 1e-3
    assert 1e-7 * length < lever < 1e-4 * length
    own = find_equilibrium(cfg, hull, force_method='centroid')
    assert 1e-5 * rep.draft < abs(own.draft - rep.draft) < 1e-3 * rep.draft


def run_cli(*args):
    return subprocess.run([sys.executable, '-m', 'ship_sim.cli', 'hydrostatics', *args],
                          capture_output=True, text=True, timeout=300)


def test_cli_json_contract_and_mesh_export(tmp_path):
    path = tmp_path / 'torus_eq.stl'
    result = run_cli('--json', '--export-mesh', str(path))
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert tuple(report) == REPORT_KEYS == (   # the contract, spelled out
        'mass', 'draft', 'displaced_volume', 'waterplane_area', 'center_of_mass',
        'center_of_buoyancy', 'gm_transverse', 'gm_longitudinal', 'heave_period', 'roll_period',
        'pitch_period')
    assert report['mass'] == 500.0
    assert report['displaced_volume'] == pytest.approx(500.0 / 1020.0, rel=1e-12)
    assert len(report['center_of_mass']) == 3 and len(report['center_of_buoyancy']) == 3
    # The exported mesh, read back by trimesh: world frame, keel at -draft.
    mesh = trimesh.load(path, force='mesh')
    assert mesh.bounds[0, 2] == pytest.approx(-report['draft'], abs=1e-5)
    volume = trimesh.intersections.slice_faces_plane(
        mesh.vertices, mesh.faces, np.array([0.0, 0.0, -1.0]), np.zeros(3))
    assert len(volume[1]) > 0
    np.testing.assert_allclose(mesh.center_mass[:2], report['center_of_mass'][:2], atol=1e-5)

    obj = tmp_path / 'box.obj'
    result = run_cli('--set', 'ship.mesh=builtin:box', '--export-mesh', str(obj))
    assert result.returncode == 0, result.stderr
    assert 'GM transverse' in result.stdout and 'heave period' in result.stdout
    box = trimesh.load(obj, force='mesh')
    assert box.bounds[0, 2] == pytest.approx(-1.0, abs=1e-6)   # half-volume box, draft H/2


def test_cli_refuses_bad_export_path_with_exit_2(tmp_path):
    result = run_cli('--export-mesh', str(tmp_path / 'hull.xyz'))
    assert result.returncode == 2
    assert result.stderr.count('\n') == 1 and '--export-mesh' in result.stderr
    assert 'Traceback' not in result.stderr


# --- the thesis' methods (§3.5) and the dynamics against the report ------------------------

def calm(**extra) -> Config:
    values = {'ocean.spectrum': 'flat', 'solver.substeps': 20, 'density': RHO, 'gravity': G}
    values.update(extra)
    return Config(values)


def test_method1_half_period_matches_direct_solve():
    """Box (an exact harmonic oscillator in heave): started 0.165 m low, at rest."""
    cfg = box_config(**{'ocean.spectrum': 'flat', 'solver.substeps': 20,
                        'hydrostatics.method': 'clipped', 'ship.initial_position': [0, 0, 0.1]})
    direct = find_equilibrium(cfg)
    rep = find_equilibrium(cfg, method='half_period')
    draft = BOX_MASS / (RHO * L * B)
    # Measured: 2.5e-6 m off the direct solve (Hermite interpolation of 20 Hz frames), on an
    # amplitude of 0.165 m; the thesis' plain frame mean is 6.8e-3 m off (end samples).
    assert rep.details['amplitude'] == pytest.approx(0.1647, abs=1e-3)
    assert abs(rep.position[2] - direct.position[2]) < 1e-5
    assert 1e-3 < abs(rep.details['frame_mean'] - direct.position[2]) < 2e-2
    # Turning point to turning point is half the heave period 2 pi sqrt(T / g): measured 3e-5.
    start, stop = rep.details['turning_times']
    assert stop - start == pytest.approx(math.pi * math.sqrt(draft / G), rel=2e-4)
    assert rep.method == 'half_period'


def test_method1_refuses_a_bob_that_leaves_the_water():
    """The default torus start (COM on the surface, buoyancy 4.6 M g) is thrown clear of the
    water: a mean over that flight is no equilibrium, so it is refused in one sentence."""
    with pytest.raises(ShipSimError, match=r'out of the water.*direct or damping method\.$'):
        find_equilibrium(calm(**{'ship.mesh': 'builtin:torus'}), method='half_period')
    result = run_cli('--method', 'half_period')
    assert result.returncode == 2 and result.stderr.count('\n') == 1
    assert 'out of the water' in result.stderr and 'Traceback' not in result.stderr


@pytest.mark.parametrize('mesh, force_method', [('builtin:box', 'clipped'),
                                                ('builtin:torus', 'centroid')])
def test_method2_damping_matches_direct_solve(mesh, force_method):
    """Thesis method 2 from a tilted, displaced start comes to rest at the direct pose."""
    # float64 sums: the damping method comes to rest where the dynamics' load balances, and
    # float32 rounding would move that by ~1e-8 m (the start test below)
    cfg = calm(**{'ship.mesh': mesh, 'hydrostatics.method': force_method,
                  'ship.initial_position': [1.0, 2.0, 0.15],
                  'ship.initial_orientation': [0.05, -0.03, 0.4],
                  'solver.precision': 'float64'})
    rep = find_equilibrium(cfg, method='damping')
    direct = find_equilibrium(cfg.replace({'ship.initial_position': list(rep.position)}),
                              yaw=rep.yaw)
    # Measured: heave 1e-13 m (box), 2e-11 m (torus, the thesis' centroid rule); attitude
    # 5e-8 rad (box roll), 5e-10 rad (torus); net force 1e-13 and 5e-10 of M g.
    assert abs(rep.position[2] - direct.position[2]) < 1e-9
    assert abs(rep.roll - direct.roll) < 5e-7 and abs(rep.pitch - direct.pitch) < 5e-7
    assert np.linalg.norm(rep.residual_force) < 1e-8 * rep.mass * G
    assert rep.yaw == pytest.approx(0.4, abs=0.05)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
def test_free_roll_and_heave_periods_match_the_report():
    """The simulated box (clipped force) rolls at T4 = 2 pi k_xx / sqrt(g GM_T)."""
    from scipy.spatial.transform import Rotation
    from ship_sim.dynamics.simulation import Simulation
    cfg = calm(**{'ship.mesh': 'builtin:box', 'hydrostatics.method': 'clipped'})
    rep = find_equilibrium(cfg)
    sim = Simulation(cfg.replace({'ship.initial_position': list(rep.position),
                                  'ship.initial_orientation': [0.02, 0.0, 0.0]}))
    times, rolls = [], []
    for _ in range(130):
        state = sim.step(1)
        times.append(state.time)
        rolls.append(Rotation.from_quat(state.orientation).as_euler('xyz')[0])
    times, rolls = np.array(times), np.array(rolls)
    i = np.nonzero(np.diff(np.sign(rolls)))[0]
    zeros = times[i] - rolls[i] * (times[i + 1] - times[i]) / (rolls[i + 1] - rolls[i])
    period = 2.0 * np.mean(np.diff(zeros))
    # Measured 1.0e-4 short: the wall-sided GZ stiffens with amplitude (1/2 BM tan^2 phi).
    assert len(zeros) >= 3
    assert period == pytest.approx(rep.roll_period, rel=3e-4)


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
@pytest.mark.parametrize('mesh, force_method', [('builtin:torus', 'centroid'),
                                                ('builtin:box', 'centroid'),
                                                ('builtin:torus', 'clipped'),
                                                ('builtin:box', 'clipped')])
@pytest.mark.parametrize('precision, tolerance', [('float64', 1e-9), ('float32', 1e-6)])
def test_start_at_equilibrium_stays_at_rest(mesh, force_method, precision, tolerance):
    """The pose solved here (float64) is where the compiled load balances.

    float64 sums: measured 1e-14 m after 3 s.  float32 (the default): each centroid depth is
    rounded by ~2 eps (|s - p_z| + 6 |r|) ~ 1e-7 m at these sizes (test_kernel_float32.py's
    bound), so the float32 load balances that far from the float64 pose and the hull settles
    there: measured 1e-8 to 9e-8 m; a wrong equilibrium is off by millimetres.
    """
    from ship_sim.dynamics.simulation import Simulation
    sim = Simulation(calm(**{'ship.mesh': mesh, 'hydrostatics.method': force_method,
                             'ship.start_at_equilibrium': True, 'solver.precision': precision}))
    start = sim.state.position.copy()
    state = sim.step(60)
    assert np.linalg.norm(state.position - start) < tolerance
    assert np.linalg.norm(state.angular_velocity) < tolerance


@pytest.mark.thesis_model    # the thesis' free-floating ship (test/conftest.py)
@pytest.mark.parametrize('mesh, tolerance', [('builtin:torus', 1e-3), ('builtin:cargo', 3e-3)])
def test_small_free_heave_has_the_report_heave_period(mesh, tolerance):
    """Not wall-sided hulls, 2 mm bob (clipped): T3 = 2 pi sqrt(M / (rho g A_wp)).

    Measured: torus +2.5e-4 (20 Hz frames on a 0.34 s half period), cargo -1.0e-3 (its
    centre of flotation is not under G: heave and pitch couple, which T3 ignores).
    """
    cfg = calm(**{'ship.mesh': mesh, 'hydrostatics.method': 'clipped'})
    direct = find_equilibrium(cfg)
    start = cfg.replace({'ship.initial_position': list(direct.position - [0.0, 0.0, 0.002]),
                         'ship.initial_orientation': [direct.roll, direct.pitch, direct.yaw]})
    rep = find_equilibrium(start, method='half_period')
    first, last = rep.details['turning_times']
    assert 2.0 * (last - first) == pytest.approx(direct.heave_period, rel=tolerance)
    assert abs(rep.position[2] - direct.position[2]) < 2e-5
