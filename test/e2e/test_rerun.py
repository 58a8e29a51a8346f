"""``ship-sim run --rerun FILE``: a Rerun recording, read back with rerun's own reader.

Truth: the run's ``trajectory.csv`` (the centre of mass and orientation of every frame), the
hull loaded here from the same parameters (its model-frame centre of mass c, so base_link's
world position is p - R c with R from scipy), the ocean built here (its heights at the sea
vertices), and ``rerun rrd verify`` as a second reader of the file.
"""
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

rerun = pytest.importorskip('rerun')

from ship_sim.config import Config  # noqa: E402, I100
from ship_sim.hull.loading import load_hull  # noqa: E402
from ship_sim.io.trajectory import load_trajectory  # noqa: E402
from ship_sim.ocean.surface import OceanSurface  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
FRAMES = 20
SETTINGS = {'ship.mesh': 'builtin:torus', 'ocean.grid_size': 32, 'solver.substeps': 10,
            'ship.initial_position': [3.0, -2.0, 0.3], 'sea_view.rate': 5.0,
            'sea_view.size': 30.0}


@pytest.fixture(scope='module')
def recording(tmp_path_factory):
    out = tmp_path_factory.mktemp('rerun')
    path = out / 'run.rrd'
    sets = [arg for key, value in SETTINGS.items() for arg in ('--set', f'{key}={value}')]
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(FRAMES), '--out',
         str(out / 'run'), '--quiet', '--no-bag', '--no-plots', '--rerun', str(path), *sets],
        cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert result.returncode == 0, result.stderr
    chunks = {}
    for chunk in rerun.chunk.RrdReader(str(path)).stream().to_chunks():
        batch = chunk.to_record_batch()
        columns = {name: batch.column(name).to_pylist() for name in batch.schema.names}
        entry = chunks.setdefault((chunk.entity_path, chunk.is_static), {})
        for name, values in columns.items():
            entry.setdefault(name, []).extend(values)
    return path, out / 'run', chunks


def test_the_recording_has_every_entity_and_one_ship_pose_per_frame(recording):
    path, run_dir, chunks = recording
    entities = {entity for entity, _ in chunks}
    assert {'/world', '/world/ship', '/world/ship/hull', '/world/ship/center_of_mass',
            '/world/sea', '/world/trajectory', '/world/force', '/plots/position',
            '/plots/force', '/plots/torque'} <= entities
    ship = chunks[('/world/ship', False)]
    order = np.argsort(ship['frame'])
    assert sorted(ship['frame']) == list(range(FRAMES + 1))       # frame 0 and every frame
    config = Config(SETTINGS)
    c = np.array(load_hull(config).center_of_mass)          # a writable copy for scipy
    trajectory = load_trajectory(str(run_dir / 'trajectory.csv'))
    translation = np.array([ship['Transform3D:translation'][k][0] for k in order])
    quaternion = np.array([ship['Transform3D:quaternion'][k][0] for k in order])
    rotations = Rotation.from_quat(trajectory.orientation)        # x y z w, body -> world
    np.testing.assert_allclose(translation, trajectory.position - rotations.apply(c),
                               atol=1e-5)
    np.testing.assert_allclose(quaternion, trajectory.orientation, atol=1e-6)
    # the hull: the render mesh in mesh coordinates, once (static)
    hull = load_hull(config)
    mesh = chunks[('/world/ship/hull', True)]
    np.testing.assert_allclose(np.array(mesh['Mesh3D:vertex_positions'][0]),
                               hull.render_vertices, atol=1e-5)
    assert len(mesh['Mesh3D:triangle_indices'][0]) == len(hull.render_faces)
    # a second reader of the file: the rerun command line
    rerun_cli = pathlib.Path(sys.executable).with_name('rerun')
    if rerun_cli.exists():
        verify = subprocess.run([str(rerun_cli), 'rrd', 'verify', str(path)],
                                capture_output=True, text=True, timeout=300)
        assert verify.returncode == 0, verify.stderr[-2000:]


def test_the_sea_is_the_oceans_surface_at_the_sea_rate(recording):
    _, run_dir, chunks = recording
    sea = chunks[('/world/sea', False)]
    times = sorted(t.total_seconds() for t in sea['sim_time'])
    # instants k / 5 Hz within the 1 s run: 0, 0.2, ..., 1.0
    np.testing.assert_allclose(times, np.arange(6) * 0.2, atol=1e-9)
    ocean = OceanSurface(Config(SETTINGS))
    for k, seconds in enumerate(t.total_seconds() for t in sea['sim_time']):
        vertices = np.array(sea['Mesh3D:vertex_positions'][k])
        assert len(sea['Mesh3D:vertex_colors'][k]) == len(vertices)
        truth = ocean.sample(vertices[:, 0], vertices[:, 1], seconds)
        np.testing.assert_allclose(vertices[:, 2], truth, atol=1e-5)
        assert np.ptp(vertices[:, 0]) >= 30.0
    trajectory = load_trajectory(str(run_dir / 'trajectory.csv'))
    path = chunks[('/world/trajectory', False)]
    last = np.array(path['LineStrips3D:strips'][int(np.argmax(
        [t.total_seconds() for t in path['sim_time']]))][0])
    np.testing.assert_allclose(last, trajectory.position, atol=1e-5)   # every frame's point


def test_rerun_needs_a_writable_place(tmp_path):
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', '1', '--out',
         str(tmp_path / 'run'), '--quiet', '--no-bag', '--no-plots', '--rerun',
         str(tmp_path / 'missing' / 'run.rrd'), '--set', 'ocean.spectrum=flat',
         '--set', 'ocean.grid_size=4', '--set', 'solver.substeps=3'],
        cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert result.returncode != 0
    assert 'Traceback' not in result.stderr
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and 'missing' in lines[0] and 'Rerun' in lines[0], result.stderr
