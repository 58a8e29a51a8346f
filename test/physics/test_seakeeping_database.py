"""The seakeeping database: Capytaine solved in the test on a coarse box, against linear theory.

Truth: the reference table of Capytaine 3.0 runs on the builtin box (1,088 panels, lid) in
../shared/docs/seakeeping.md (periods with added mass, damping ratios), the long-wave limit of
the heave RAO (the ship follows the surface), and the file round trip (the cache must give back
exactly what was solved, and refuse a file made for another hull or sea).
"""
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

pytest.importorskip('capytaine')

from ship_sim.config import Config  # noqa: E402
from ship_sim.hull.builtin import box_mesh, TORUS_MAJOR_RADIUS  # noqa: E402
from ship_sim.seakeeping import database, fit, frequency  # noqa: E402

#: Reference (Capytaine 3.0, ../shared/docs/seakeeping.md): box 10 x 4 x 2 m, 40.8 t.
BOX_PERIODS = {'heave': 3.07, 'roll': 4.26, 'pitch': 3.25}
BOX_DAMPING = {'heave': 0.127, 'roll': 0.003, 'pitch': 0.053}
CARGO_PERIODS = {'heave': 6.69, 'roll': 7.65, 'pitch': 6.59}
CARGO_DAMPING = {'heave': 0.227, 'roll': 0.032, 'pitch': 0.198}
#: The coarse test mesh: ~330 wet panels, frequencies dense around the resonances.
COARSE_TRIANGLES = 500
COARSE_OMEGAS = np.array([0.3, 0.7, 1.1, 1.4, 1.6, 1.8, 2.0, 2.2, 2.6, 3.3, 4.3, 6.0])
HEADINGS = [0.0, 0.5 * math.pi, math.pi]
ROOT = Path(__file__).resolve().parents[2]


def box_config(*extra):
    return Config.load([], ['ship.mesh=builtin:box', *extra])


def coarse_problem(config):
    return database.hull_problem(config, mesh=box_mesh((10.0, 4.0, 2.0), COARSE_TRIANGLES))


@pytest.fixture(scope='module')
def coarse(tmp_path_factory):
    """(problem, path, dataset) of the coarse box, solved once per session (the same file as
    test/physics/test_radiation_fit.py uses)."""
    problem = coarse_problem(box_config())
    path = tmp_path_factory.getbasetemp() / 'coarse_box_seakeeping.nc'
    if not path.is_file():
        database.write(database.solve(problem, COARSE_OMEGAS, HEADINGS, command='test'), path)
    return problem, path, database.load(path, problem.key).dataset


def test_round_trip_gives_back_what_was_solved(coarse):
    problem, path, dataset = coarse
    db = database.load(path, problem.key, problem.fields)
    assert db.key == problem.key
    np.testing.assert_array_equal(db.omega, COARSE_OMEGAS)
    added = dataset['added_mass'].sel(influenced_dof=list(database.DOFS),
                                      radiating_dof=list(database.DOFS)).values
    np.testing.assert_array_equal(db.added_mass, added)
    exc = dataset['excitation_force'].transpose('omega', 'wave_direction', 'influenced_dof')
    np.testing.assert_array_equal(db.excitation, exc.sel(influenced_dof=list(database.DOFS)))
    np.testing.assert_allclose(db.excitation, db.froude_krylov + db.diffraction, rtol=1e-12)
    assert db.added_mass_inf.shape == (6, 6) and db.added_mass_inf[2, 2] > 0.0
    assert db.inertia[2, 2] == pytest.approx(problem.hull.total_mass)


@pytest.mark.parametrize('change, named', [('density=1025.0', 'density'),
                                           ('ocean.depth=30.0', 'depth'),
                                           ('ship.mass=35000.0', 'mass')])
def test_a_file_for_another_sea_or_mass_is_refused_by_its_key(coarse, change, named):
    _, path, _ = coarse
    other = coarse_problem(box_config(change))
    with pytest.raises(database.DatabaseError) as error:
        database.load(path, other.key, other.fields)
    message = str(error.value)
    assert named in message and 'another hull or sea' in message and '\n' not in message


def test_cache_lookup_finds_the_solved_file_and_skips_a_corrupt_one(coarse, tmp_path,
                                                                    monkeypatch):
    problem, path, _ = coarse
    monkeypatch.setenv('SHIP_SIM_CACHE_DIR', str(tmp_path))
    cached = database.cache_path(problem)
    cached.parent.mkdir(parents=True)
    cached.write_bytes(path.read_bytes())
    db, sentence = database.find(box_config(), problem=problem)
    assert db is not None and db.key == problem.key and str(cached) in sentence
    cached.write_bytes(b'\x89HDF\r\n garbage, not a dataset')
    db, sentence = database.find(box_config(), problem=problem)
    assert db is None and 'not a readable NetCDF' in sentence and '\n' not in sentence


def test_natural_periods_and_damping_of_the_box_match_the_reference(coarse):
    problem, path, _ = coarse
    db = database.load(path, problem.key)
    periods = frequency.natural_periods(db)
    for mode, expected in BOX_PERIODS.items():
        assert periods[mode] == pytest.approx(expected, rel=0.03), mode
    zeta = frequency.damping_ratios(db)
    for mode in ('heave', 'pitch'):
        assert zeta[mode] == pytest.approx(BOX_DAMPING[mode], rel=0.15), mode
    assert 0.0 < zeta['roll'] < 0.01   # potential-flow roll damping is tiny (0.003)


def test_heave_rao_tends_to_one_in_long_waves(coarse):
    problem, path, _ = coarse
    db = database.load(path, problem.key)
    omega_n = 2.0 * math.pi / frequency.natural_periods(db)['heave']
    for heading in HEADINGS:
        rao = abs(frequency.rao(db, 0.3, heading)[2])
        # quasi-static: |RAO - 1| of the order of (omega / omega_n)^2
        assert rao == pytest.approx(1.0, abs=2.0 * (0.3 / omega_n) ** 2), heading
    short = abs(frequency.rao(db, 5.0, math.pi)[2])
    assert short < 0.05   # a 2.5 m wave on a 10 m box: heave filtered out


@pytest.mark.parametrize('name, periods, damping', [
    ('builtin:box', BOX_PERIODS, BOX_DAMPING), ('builtin:cargo', CARGO_PERIODS, CARGO_DAMPING)])
def test_shipped_database_matches_its_hull_and_the_reference(name, periods, damping):
    path = database.SHIPPED[name]
    if not path.is_file():
        pytest.fail(f'{path} is missing: ship-sim seakeeping --prepare makes it')
    config = (Config.load([str(ROOT / 'config' / 'cargo.yaml')], []) if name == 'builtin:cargo'
              else box_config())
    db, sentence = database.find(config)
    assert db is not None, sentence
    assert db.source == str(path)
    assert 'ship-sim seakeeping --prepare' in db.dataset.attrs['ship_sim_command']
    found = frequency.natural_periods(db)
    for mode, expected in periods.items():
        assert found[mode] == pytest.approx(expected, rel=0.04), mode
    zeta = frequency.damping_ratios(db)
    for mode in ('heave', 'pitch'):
        assert zeta[mode] == pytest.approx(damping[mode], rel=0.15), mode


def test_shipped_torus_database_is_the_default_hulls_and_its_fit_is_accepted():
    """The default hull (builtin:torus) finds its shipped file by key; the band holds no
    artefact of under-resolution or irregular frequencies (B_ii >= 0: a body in waves only
    radiates energy); C_33 is rho g times the waterplane of the simulation mesh cut by trimesh
    (the BEM mesh is that mesh subdivided: same facets, same waterline); every coupled pair's
    state-space fit is accepted and its stacked realisation reproduces B(omega) within 5 % of
    the pair's peak over the band."""
    path = database.SHIPPED['builtin:torus']
    if not path.is_file():
        pytest.fail(f'{path} is missing: ship-sim seakeeping --prepare makes it')
    config = Config.load([], [])
    assert config['ship.mesh'] == 'builtin:torus'
    db, sentence = database.find(config)
    assert db is not None, sentence
    assert db.source == str(path)
    assert 'ship-sim seakeeping --prepare' in db.dataset.attrs['ship_sim_command']
    for i in range(6):
        damping = db.radiation_damping[:, i, i]
        noise = 1e-6 * db.omega[-1] * db.inertia[i, i]    # a damping ratio of 5e-7
        assert damping.min() >= -noise, database.DOFS[i]
    # the simulation mesh cut at its equilibrium waterline by trimesh: outer ring minus inner
    hull = database.hull_problem(config).hull
    waterline = float(hull.center_of_mass[2]) - db.key_fields['draft_pose'][0]
    cut = trimesh.intersections.mesh_plane(
        trimesh.Trimesh(np.asarray(hull.vertices), np.asarray(hull.faces), process=False),
        [0.0, 0.0, 1.0], [0.0, 0.0, waterline])
    a, b = cut[:, 0, :2], cut[:, 1, :2]
    wedges = 0.5 * np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    outer = np.hypot(*(0.5 * (a + b)).T) > TORUS_MAJOR_RADIUS
    waterplane = wedges[outer].sum() - wedges[~outer].sum()
    assert db.stiffness[2, 2] == pytest.approx(db.rho * db.g * waterplane, rel=1e-3)
    model = fit.fit_radiation(db)                 # FitError if any pair misses B by > 5 %
    assert {(0, 4), (4, 0), (2, 2), (4, 4)} <= set(model.pairs)
    assert np.max(np.linalg.eigvals(model.a).real) < 0.0
    response = fit.kernel_response(model, db.omega)
    for i, j in model.pairs:
        peak = np.max(np.abs(db.radiation_damping[:, i, j]))
        error = np.max(np.abs(response[:, i, j].real - db.radiation_damping[:, i, j]))
        assert error <= 0.05 * peak, (database.DOFS[i], database.DOFS[j])
    omega_n = 2.0 * math.pi / frequency.natural_periods(db)['heave']
    low = float(db.omega[0])
    assert abs(frequency.rao(db, low, math.pi)[2]) == pytest.approx(
        1.0, abs=2.0 * (low / omega_n) ** 2)       # long waves: the ring follows the surface


def test_a_users_capytaine_file_without_key_is_read_as_their_own_coefficients(coarse, tmp_path):
    problem, path, dataset = coarse
    theirs = dataset.copy()
    theirs.attrs = {}
    theirs = theirs.drop_vars(['added_mass_inf', 'inertia_matrix'])
    user_file = tmp_path / 'theirs.nc'
    database.write(theirs, user_file)
    with pytest.raises(database.DatabaseError):
        database.load(user_file, problem.key)   # never the hull's database without its key
    db = database.read_user_coefficients(user_file, problem)
    reference = database.load(path, problem.key)
    np.testing.assert_array_equal(db.radiation_damping, reference.radiation_damping)
    np.testing.assert_allclose(db.inertia, reference.inertia)
    np.testing.assert_array_equal(db.added_mass_inf, reference.added_mass[-1])
