"""Bad input gets one clear sentence, never a traceback, never a lost simulation.

* meshes and weight files through ``ship-sim run`` (exit 2, one ``error:`` line ending in a
  period that names the input; repairable meshes -- quads, inverted or duplicate triangles --
  load with the right volume);
* parameters through the ``ship-sim`` process (wrong type, NaN/Inf, out of range,
  inconsistent, unknown, malformed YAML): exit 2, one line on stderr, no ``Traceback``;
* target messages (hypothesis over every field, NaN/Inf/1e300, zero or non-unit quaternions,
  wrong frame ids): refused by the node's target validation exactly when the contract says,
  with one sentence, changing nothing.

The live node's side -- parameter sets, the same messages through its subscription callbacks,
a flood over DDS, a bad configuration given to the node process -- is
``test/ros/test_node_bad_input.py``.
"""
import math
import pathlib
import subprocess
import sys
import types
import warnings

from hypothesis import given, HealthCheck, settings, strategies as st
import numpy as np
import pytest

from ship_sim.cli import main as cli
from ship_sim.config import Config
from ship_sim.errors import MeshError, ParameterError, ShipSimError
from ship_sim.hull.loading import load_hull
from ship_sim.ros import telemetry
from ship_sim.ros.targets import TargetArbiter

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHEAP = ['ocean.grid_size=16', 'solver.substeps=5']

CUBE_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_F = [(1, 3, 2), (1, 4, 3), (5, 6, 7), (5, 7, 8), (1, 2, 6), (1, 6, 5), (4, 7, 3),
          (4, 8, 7), (1, 5, 8), (1, 8, 4), (2, 3, 7), (2, 7, 6)]         # outward, 1-based
CUBE_QUADS = [(1, 4, 3, 2), (5, 6, 7, 8), (1, 2, 6, 5), (4, 8, 7, 3), (1, 5, 8, 4),
              (2, 3, 7, 6)]


def _obj(path: pathlib.Path, vertices, faces) -> str:
    lines = [f'v {x} {y} {z}' for x, y, z in vertices]
    lines += ['f ' + ' '.join(str(i) for i in face) for face in faces]
    path.write_text('\n'.join(lines) + '\n')
    return str(path)


def _main(capsys, tmp_path, *settings_) -> tuple[int, str]:
    """``ship-sim run`` in this process (the same code path as the console script)."""
    argv = ['run', '--frames', '2', '--quiet', '--out', str(tmp_path / 'out')]
    for item in CHEAP + list(settings_):
        argv += ['--set', item]
    code = cli.main(argv)            # any exception other than a ShipSimError fails the test
    return code, capsys.readouterr().err


def _one_sentence(err: str, *words: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith('ship-sim run: error: ') and lines[0].endswith('.'), err
    assert 'Traceback' not in err
    for word in words:
        assert word in lines[0], (word, err)


# ------------------------------------------------------------------------------ meshes
def test_repairable_meshes_load_with_the_right_volume(tmp_path, capsys):
    inverted = [tuple(reversed(face)) for face in CUBE_F]
    degenerate = CUBE_F + [(1, 1, 2), (1, 2, 3), (3, 1, 2)]   # zero-area + duplicates
    for name, faces in (('good', CUBE_F), ('quads', CUBE_QUADS), ('inverted', inverted),
                        ('degenerate', degenerate)):
        mesh = _obj(tmp_path / f'{name}.obj', CUBE_V, faces)
        code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}', 'ship.mass=500.0')
        assert code == 0, (name, err)
        hull = load_hull(Config({'ship.mesh': mesh, 'ship.mass': 500.0}))
        assert hull.volume == pytest.approx(1.0, rel=1e-12), name      # the unit cube
        assert len(hull.faces) == 12, name


@pytest.mark.filterwarnings('error::RuntimeWarning')   # numpy noise on stderr is not a sentence
def test_broken_meshes_get_one_sentence(tmp_path, capsys):
    cases = {}
    cases['missing'] = (str(tmp_path / 'nowhere.obj'), 'does not exist')
    (tmp_path / 'folder.obj').mkdir()
    cases['unreadable'] = (str(tmp_path / 'folder.obj'), 'is a folder')
    (tmp_path / 'garbage.stl').write_bytes(bytes(np.random.default_rng(1).integers(
        0, 256, 3000, dtype=np.uint8)))
    cases['garbage'] = (str(tmp_path / 'garbage.stl'), 'garbage.stl')
    (tmp_path / 'garbage.obj').write_bytes(b'\x00\xff\x13 not an obj \x9c\n' * 50)
    cases['garbage obj'] = (str(tmp_path / 'garbage.obj'), 'garbage.obj')
    for extension in ('glb', 'ply', 'off', 'gltf'):          # every other reader trimesh has
        path = tmp_path / f'garbage.{extension}'
        path.write_bytes(bytes(np.random.default_rng(2).integers(0, 256, 3000, dtype=np.uint8)))
        cases[f'garbage {extension}'] = (str(path), f'garbage.{extension}')
    (tmp_path / 'empty.obj').write_text('')
    cases['empty'] = (str(tmp_path / 'empty.obj'), 'empty')
    cases['no faces'] = (_obj(tmp_path / 'points.obj', CUBE_V, []), 'points.obj')
    cases['open'] = (_obj(tmp_path / 'open.obj', CUBE_V, CUBE_F[:-2]), 'not closed')
    fin = CUBE_V + [(0.5, -1.0, 0.5), (0.5, -1.0, -0.5)]
    cases['non-manifold'] = (_obj(tmp_path / 'fin.obj', fin, CUBE_F + [(1, 2, 9), (2, 1, 10)]),
                             'non-manifold')
    nan = [list(v) for v in CUBE_V]
    nan[3][1] = 'nan'
    cases['nan'] = (_obj(tmp_path / 'nan.obj', nan, CUBE_F), 'NaN')
    point = [(1.0, 1.0, 1.0)] * 4                   # all coincident: the weld overflowed
    tetra = [(1, 3, 2), (1, 2, 4), (1, 4, 3), (2, 3, 4)]
    cases['coincident'] = (_obj(tmp_path / 'point.obj', point, tetra), 'fewer than four')
    huge = [[1e308 * c for c in v] for v in CUBE_V]          # overflowed the areas to NaN
    cases['huge'] = (_obj(tmp_path / 'huge.obj', huge, CUBE_F), 'within')
    (tmp_path / 'cube.xyz').write_text('1 2 3\n')
    cases['extension'] = (str(tmp_path / 'cube.xyz'), 'extension')
    for name, (mesh, words) in cases.items():
        code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}', 'ship.mass=500.0')
        assert code == 2, (name, err)
        _one_sentence(err, 'ship.mesh', words)


MESH_TEXT = st.lists(st.sampled_from(['v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'v 0 0 1', 'v nan 0 1',
                                      'v 1e308 1 1', 'f 1 2 3', 'f 1 3 4 2', 'f 1 2 9',
                                      'f 0 0 0', 'f -1 -2 -3', 'vn 0 0 1', 'solid x',
                                      'facet normal 0 0 1', 'vertex 0 0 0', 'ply', '{"asset":',
                                      '\x00\xff', '']), max_size=20).map('\n'.join)


def test_any_mesh_bytes_load_or_get_one_mesh_error(tmp_path):
    """Property: whatever a mesh file holds, load_hull builds a Hull or raises MeshError."""
    @settings(max_examples=300, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(extension=st.sampled_from(['obj', 'stl', 'ply', 'off', 'glb', 'gltf']),
           content=st.one_of(st.binary(max_size=400), MESH_TEXT.map(str.encode)))
    def check(extension, content):
        path = tmp_path / f'mesh.{extension}'
        path.write_bytes(content)
        try:
            with warnings.catch_warnings():          # a RuntimeWarning is noise on stderr
                warnings.simplefilter('error', RuntimeWarning)
                hull = load_hull(Config({'ship.mesh': str(path), 'ship.mass': 100.0}))
        except MeshError as error:
            text = str(error)
            assert text.endswith('.') and '\n' not in text and 'ship.mesh' in text, text
        else:
            assert hull.volume > 0.0 and np.all(np.isfinite(hull.vertices))
    check()


def test_absurd_scales_get_one_sentence(tmp_path, capsys):
    mesh = _obj(tmp_path / 'cube.obj', CUBE_V, CUBE_F)
    for scale in ('1.0e7', '1e7', '0.0', '-1.0', '1.0e-300'):
        code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}', 'ship.mass=500.0',
                          f'ship.scale={scale}')
        assert code == 2, (scale, err)
        _one_sentence(err)
    # a 1 km cube of 500 kg loads, and is thrown out of the water by 5e8 times its weight:
    # the instability guard stops the run in one sentence
    code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}', 'ship.mass=500.0',
                      'ship.scale=1000.0')
    assert code == 2, err
    _one_sentence(err, 'simulation unstable', 'speed')
    code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}', 'ship.mass=4000.0',
                      'ship.scale=2.0')
    assert code == 0, err
    # ship.mass 0 on a file: no nominal mass
    code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}')
    assert code == 2
    _one_sentence(err, 'ship.mass')
    # a needle of a box used to ask box_mesh for 1.4 TiB (MemoryError traceback)
    for sides in ('[1.0e20, 1.0, 1.0]', '[1.0e300, 1.0, 1.0]', '[2.0e5, 2.0e5, 2.0e5]'):
        code, err = _main(capsys, tmp_path, 'ship.mesh=builtin:box', f'ship.box_size={sides}')
        assert code == 2, (sides, err)
        _one_sentence(err, 'ship.box_size')


# ------------------------------------------------------------------------------ weights
def test_bad_weight_files_get_one_sentence(tmp_path, capsys):
    mesh = _obj(tmp_path / 'cube.obj', CUBE_V, CUBE_F)
    cases = {'count': ('0.5\n' * 7, '7'), 'range': ('0.5\n' * 7 + '1.5\n', '[0, 1]'),
             'negative': ('-0.1\n' + '0.5\n' * 7, '[0, 1]'),
             'nan': ('nan\n' + '0.5\n' * 7, 'NaN'), 'zero': ('0\n' * 8, 'zero'),
             'text': ('heavy\n' * 8, 'weights.text')}
    for name, (text, word) in cases.items():
        path = tmp_path / f'weights.{name}.txt'
        path.write_text(text)
        code, err = _main(capsys, tmp_path, f'ship.mesh={mesh}', 'ship.mass=500.0',
                          f'ship.weights={path}')
        assert code == 2, (name, err)
        _one_sentence(err, 'ship.weights', word)
    code, err = _main(capsys, tmp_path, 'ship.mesh=builtin:cargo', 'ship.weights=sideways')
    assert code == 2
    _one_sentence(err, 'sideways')


# ------------------------------------------------------------------------------ parameters
BAD_PARAMETERS = [
    (['--set', 'density=heavy'], "'density'"),                    # wrong type
    (['--set', 'solver.substeps=2.5'], "'solver.substeps'"),
    (['--set', 'density=.nan'], 'finite'),                        # YAML NaN
    (['--set', 'gravity=.inf'], 'finite'),
    (['--set', 'gravity=-9.8'], "'gravity'"),                     # out of range
    (['--set', 'ship.initial_velocity=[1.0e300, 0.0, 0.0]'], "'ship.initial_velocity'"),
    (['--set', 'ocean.grid_size=100'], 'power of two'),            # inconsistent
    (['--set', 'ocean.patch_size=5.0'], "'ocean.patch_size'"),     # smaller than a wave
    (['--set', 'pid.trajectory_times=[1.0, 2.0]'], 'pid.trajectory_positions'),
    (['--set', 'densty=1000.0'], 'unknown parameter'),            # unknown key
    (['--set', 'density'], 'KEY=VALUE'),
    (['--params-file', '{malformed}'], 'not valid YAML'),
    (['--params-file', '{flat}'], 'ros__parameters'),
    (['--params-file', '{missing}'], 'does not exist'),
    (['--params-file', '{binary}'], 'UTF-8'),
]


# one case per class runs as its own process (startup ~3 s each on this machine), the rest
# through cli.main in this process (the same code path; an escaping exception fails the test)
IN_PROCESS = {1, 3, 5, 7, 8, 10, 12, 14}


def test_bad_parameters_exit_2_with_one_line(tmp_path, capsys):
    (tmp_path / 'malformed.yaml').write_text('/**:\n  ros__parameters:\n    density: [1, 2\n')
    (tmp_path / 'flat.yaml').write_text('density: 1000.0\n')
    (tmp_path / 'binary.yaml').write_bytes(bytes(range(256)) * 4)
    paths = {name: str(tmp_path / f'{name}.yaml')
             for name in ('malformed', 'flat', 'missing', 'binary')}
    for index, (args, words) in enumerate(BAD_PARAMETERS):
        args = ['ocean', '--json'] + [arg.format(**paths) for arg in args]
        if index in IN_PROCESS:
            code = cli.main(args)
            out, err = capsys.readouterr()
        else:
            result = subprocess.run([sys.executable, '-m', 'ship_sim.cli'] + args,
                                    capture_output=True, text=True, timeout=120, cwd=ROOT)
            code, out, err = result.returncode, result.stdout, result.stderr
        assert code == 2, (args, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and 'Traceback' not in err, (args, err)
        assert lines[0].startswith('ship-sim ocean: error: ') and words in lines[0], (
            args, lines[0])
        assert lines[0].endswith('.') and out == ''


def test_an_out_dir_that_cannot_be_created_gets_one_sentence(tmp_path, capsys):
    (tmp_path / 'a_file').write_text('')
    code = cli.main(['run', '--frames', '1', '--quiet', '--out', str(tmp_path / 'a_file' / 'x')])
    assert code == 2
    _one_sentence(capsys.readouterr().err, '--out', 'cannot be created')


def test_running_out_of_memory_is_one_sentence():
    import resource

    def limit() -> None:                  # 1.5 GB of address space: a 4096^2 ocean needs more
        resource.setrlimit(resource.RLIMIT_AS, (1_500_000_000, 1_500_000_000))
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'ocean', '--json', '--set',
         'ocean.grid_size=4096', '--set', 'ocean.patch_size=100000.0'],
        capture_output=True, text=True, timeout=120, cwd=ROOT, preexec_fn=limit)
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and len(lines) == 1, result.stderr[-2000:]
    assert 'out of memory' in lines[0] and 'Traceback' not in result.stderr


def test_exponent_floats_are_numbers_as_in_ros(tmp_path, capsys):
    """PyYAML (YAML 1.1) reads ``1e5`` as a string; ROS 2 and YAML 1.2 read a double."""
    params = tmp_path / 'fetch.yaml'
    params.write_text('/**:\n  ros__parameters:\n    ocean:\n      fetch: 1e5\n'
                      '      grid_size: 1.6e1\n')
    config = Config.load([str(params)], ['density=1.02E3'])
    assert config['ocean.fetch'] == 1e5 and config['ocean.grid_size'] == 16
    assert config['density'] == 1020.0
    code = cli.main(['ocean', '--json', '--params-file', str(params), '--set', 'gravity=9.8e0'])
    assert code == 0, capsys.readouterr().err


# ------------------------------------------------------------------------------ targets
def _expected_pose_ok(position, quaternion, frame) -> bool:
    if frame not in ('', 'world'):
        return False
    if not all(math.isfinite(v) for v in position + quaternion):
        return False
    if math.hypot(*position) > telemetry.MAX_TARGET_DISTANCE:
        return False
    return abs(math.hypot(*quaternion) - 1.0) <= telemetry.QUATERNION_TOLERANCE


FIELD = st.one_of(st.floats(allow_nan=True, allow_infinity=True, width=64),
                  st.sampled_from([math.nan, math.inf, -math.inf, 1e300, -1e300, 0.0, 1.0,
                                   0.5, 1e6, 1e6 + 1.0]))
FRAMES = st.one_of(st.sampled_from(['', 'world', 'map', 'World', 'base_link', 'world ']),
                   st.text(max_size=12))
UNIT = st.sampled_from([(0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 0.0), (0.5, 0.5, 0.5, 0.5),
                        (0.0, 0.0, 0.7071067811865476, 0.7071067811865476),
                        (0.0, 0.0, 0.0, 1.0005), (0.0, 0.0, 0.0, 1.002), (1e300, 0, 0, 0),
                        (math.nan, 0.0, 0.0, 1.0)])


def test_target_messages_refused_exactly_when_invalid():
    """The node's target validation (its subscription callbacks use it: test/ros)."""
    arbiter = TargetArbiter()

    @settings(max_examples=300, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(position=st.tuples(FIELD, FIELD, FIELD),
           quaternion=st.one_of(UNIT, st.tuples(FIELD, FIELD, FIELD, FIELD)), frame=FRAMES)
    def check(position, quaternion, frame):
        ok = _expected_pose_ok(list(position), list(quaternion), frame)
        arbiter.clear()
        try:
            arbiter.offer_pose(position, quaternion, frame, 'world', sim_time=1.0)
        except telemetry.TargetRejected as error:
            assert not ok, (position, quaternion, frame, error)
            assert str(error).endswith('.') and '\n' not in str(error)
            assert arbiter.pending is None and not arbiter.active     # nothing changed
        else:
            assert ok, (position, quaternion, frame)
            target = arbiter.take(heading_enabled=True, state=None)
            assert np.all(np.isfinite(target['position'])) and math.isfinite(target['yaw'])
    check()


HERE = types.SimpleNamespace(position=(1.0, 2.0, 0.0))   # the ship now, for 'hold here'


def test_velocity_targets_refused_exactly_when_invalid():
    arbiter = TargetArbiter()

    @settings(max_examples=200, deadline=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(linear=st.tuples(FIELD, FIELD, FIELD), angular=st.tuples(FIELD, FIELD, FIELD),
           frame=st.one_of(st.none(), FRAMES))
    def check(linear, angular, frame):
        ok = (frame in (None, '', 'world') and all(math.isfinite(v) for v in linear + angular)
              and math.hypot(*linear) <= telemetry.MAX_TARGET_SPEED)
        arbiter.clear()
        try:
            arbiter.offer_velocity(linear, angular, frame, 'world', sim_time=1.0)
        except telemetry.TargetRejected as error:
            assert not ok, (linear, angular, frame, error)
            assert str(error).endswith('.') and '\n' not in str(error)
            assert arbiter.pending is None and not arbiter.active
        else:
            assert ok, (linear, angular, frame)
            assert np.all(np.isfinite(arbiter.take(heading_enabled=False, state=HERE)['velocity']))
    check()


def test_shipsimerror_is_what_the_cli_catches():
    assert issubclass(ParameterError, ShipSimError)
