"""Exports re-read by their own libraries reproduce the motion of trajectory.csv.

For every format the test re-derives the render mesh's world vertices from the exported
transforms (pxr for USD, pygltflib for glTF, plain parsing for .chan/CSV, scipy for Euler
angles and rotation vectors) and compares them with p + R (v - c) from trajectory.csv.
"""
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.io.export import Z_TO_Y
from ship_sim.io.trajectory import COLUMNS, load_run

FRAMES = 40
FPS = 20.0


@pytest.fixture(scope='module')
def run_dir(tmp_path_factory):
    """A run directory with a tumbling, drifting torus (large rotations, two flips)."""
    path = tmp_path_factory.mktemp('run')
    config = Config({'ship.mesh': 'builtin:torus'})
    (path / 'params.yaml').write_text(config.to_params_yaml())
    t = np.arange(FRAMES) / FPS
    rotvec = np.stack([4.0 * t, 1.5 * np.sin(3 * t), 0.8 * t], 1)  # up to ~8 rad about x
    quat = Rotation.from_rotvec(rotvec).as_quat()
    data = np.zeros((FRAMES, len(COLUMNS)))
    data[:, 0] = t
    data[:, 1:4] = np.stack([10 + 3 * t, -2 * t, 0.3 * np.sin(5 * t)], 1)
    data[:, 4:8] = quat
    np.savetxt(path / 'trajectory.csv', data, delimiter=',', header=','.join(COLUMNS),
               comments='')
    return path


def _expected(run_dir, up='z'):
    trajectory, _, hull = load_run(str(run_dir))
    rot = Rotation.from_quat(trajectory.orientation).as_matrix()
    world = trajectory.position[:, None, :] + np.einsum(
        'nij,vj->nvi', rot, hull.render_vertices - hull.center_of_mass)
    if up == 'y':
        world = world @ Z_TO_Y.T
    return world, hull


def _export(run_dir, fmt, out, *extra):
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'export', str(run_dir), '--format', fmt,
         '--out', str(out), *extra], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert os.path.exists(out)


def _apply(rotations, translations, points):
    return np.einsum('nij,vj->nvi', rotations, points) + translations[:, None, :]


def test_usd_stage_has_one_sample_per_frame_and_reproduces_the_motion(run_dir, tmp_path):
    from pxr import Usd, UsdGeom
    for up in ('z', 'y'):
        out = tmp_path / f'ship_{up}.usda'
        _export(run_dir, 'usd', out, '--up', up)
        stage = Usd.Stage.Open(str(out))
        assert UsdGeom.GetStageUpAxis(stage) == up.upper()
        assert stage.GetTimeCodesPerSecond() == FPS
        xform = UsdGeom.Xformable(stage.GetPrimAtPath('/Ship'))
        for op in xform.GetOrderedXformOps():
            assert len(op.GetTimeSamples()) == FRAMES
        mesh = UsdGeom.Mesh(stage.GetPrimAtPath('/Ship/Hull'))
        points = np.array(mesh.GetPointsAttr().Get(), dtype=float)
        expected, hull = _expected(run_dir, up)
        assert len(points) == len(hull.render_vertices)
        for k in (0, 17, FRAMES - 1):
            # USD matrices act on row vectors: p_world = p_local * M
            matrix = np.array(xform.ComputeLocalToWorldTransform(Usd.TimeCode(k + 1)))
            world = points @ matrix[:3, :3] + matrix[3, :3]
            assert np.allclose(world, expected[k], atol=1e-5)


def test_chan_has_one_line_per_frame_and_reproduces_the_motion(run_dir, tmp_path):
    out = tmp_path / 'ship.chan'
    _export(run_dir, 'chan', out)
    rows = np.loadtxt(out)
    assert rows.shape == (FRAMES, 7)
    assert np.array_equal(rows[:, 0], np.arange(1, FRAMES + 1))
    # y up, rotation order xyz (R = Rz Ry Rx), degrees
    rotation = Rotation.from_euler('xyz', rows[:, 4:7], degrees=True).as_matrix()
    expected, hull = _expected(run_dir, 'y')
    world = _apply(rotation, rows[:, 1:4], hull.render_vertices @ Z_TO_Y.T)
    assert np.allclose(world, expected, atol=1e-5)
    assert np.all(np.abs(np.diff(rows[:, 4:7], axis=0)) < 90.0)  # no 360-degree jumps


def test_csv_rotation_vectors_reproduce_the_motion(run_dir, tmp_path):
    out = tmp_path / 'ship.csv'
    _export(run_dir, 'csv', out)
    with open(out) as stream:
        header = stream.readline().strip().split(',')
    rows = np.loadtxt(out, delimiter=',', skiprows=1)
    assert len(rows) == FRAMES
    column = {name: i for i, name in enumerate(header)}
    rotation = Rotation.from_rotvec(rows[:, [column['rvx'], column['rvy'], column['rvz']]])
    translation = rows[:, [column['tx'], column['ty'], column['tz']]]
    expected, hull = _expected(run_dir, 'z')
    world = _apply(rotation.as_matrix(), translation, hull.render_vertices)
    assert np.allclose(world, expected, atol=1e-5)
    trajectory, _, _ = load_run(str(run_dir))
    assert np.allclose(rows[:, [column['com_x'], column['com_y'], column['com_z']]],
                       trajectory.position, atol=1e-6)


def test_gltf_node_animation_reproduces_the_motion(run_dir, tmp_path):
    import pygltflib
    import trimesh
    out = tmp_path / 'ship.glb'
    _export(run_dir, 'gltf', out)
    gltf = pygltflib.GLTF2().load(str(out))
    blob = gltf.binary_blob()

    def read(index, width):
        accessor = gltf.accessors[index]
        view = gltf.bufferViews[accessor.bufferView]
        dtype = np.uint32 if accessor.componentType == pygltflib.UNSIGNED_INT else np.float32
        data = np.frombuffer(blob, dtype=dtype, count=accessor.count * width,
                             offset=view.byteOffset + (accessor.byteOffset or 0))
        return data.reshape(accessor.count, width).astype(float)

    animation = gltf.animations[0]
    paths = {c.target.path: animation.samplers[c.sampler] for c in animation.channels}
    times = read(paths['translation'].input, 1)[:, 0]
    assert len(times) == FRAMES and np.allclose(times, np.arange(FRAMES) / FPS, atol=1e-6)
    translation = read(paths['translation'].output, 3)
    rotation = Rotation.from_quat(read(paths['rotation'].output, 4)).as_matrix()
    points = read(gltf.meshes[0].primitives[0].attributes.POSITION, 3)
    expected, hull = _expected(run_dir, 'y')
    assert np.allclose(_apply(rotation, translation, points), expected, atol=1e-4)
    # an independent reader sees the same mesh
    scene = trimesh.load(str(out))
    assert sum(len(g.faces) for g in scene.geometry.values()) == len(hull.render_faces)


def test_export_of_a_missing_run_is_a_user_error(tmp_path):
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'export', str(tmp_path / 'nope'), '--format',
         'csv'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert 'cannot be read' in result.stderr


def test_usd_with_a_foreign_extension_is_a_user_error(run_dir, tmp_path):
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'export', str(run_dir), '--format', 'usd',
         '--out', str(tmp_path / 'ship.abc')], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert 'ship.abc' in result.stderr and '.usda' in result.stderr
    assert 'Traceback' not in result.stderr


def test_usd_ocean_surface_is_animated_with_the_run_sea(run_dir, tmp_path):
    from pxr import Usd, UsdGeom

    from ship_sim.ocean.surface import OceanSurface
    out = tmp_path / 'ship_ocean.usd'
    _export(run_dir, 'usd', out, '--ocean', '8', '--ocean-margin', '5')
    stage = Usd.Stage.Open(str(out))
    sea = UsdGeom.Mesh(stage.GetPrimAtPath('/Ocean'))
    attr = sea.GetPointsAttr()
    assert len(attr.GetTimeSamples()) == FRAMES
    assert list(sea.GetFaceVertexCountsAttr().Get()) == [4] * 64
    ocean = OceanSurface(Config.load([str(run_dir / 'params.yaml')]))
    trajectory, _, _ = load_run(str(run_dir))
    for k in (0, 25):
        points = np.array(attr.Get(Usd.TimeCode(k + 1)), dtype=float)
        assert points.shape == (81, 3)
        truth = ocean.sample(points[:, 0], points[:, 1], trajectory.time[k])
        assert np.allclose(points[:, 2], truth, atol=1e-5)
    # the grid spans the track plus the margin
    span = np.ptp(trajectory.position[:, 0]) + 10.0
    assert np.ptp(points[:, 0]) == pytest.approx(max(span, np.ptp(trajectory.position[:, 1])
                                                     + 10.0), rel=1e-5)
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'export', str(run_dir), '--format', 'chan',
         '--ocean', '8'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and '--format usd' in result.stderr
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'export', str(run_dir), '--format', 'usd',
         '--out', str(tmp_path / 'm.usda'), '--ocean', '4', '--ocean-margin', '-4'],
        capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and '--ocean-margin' in result.stderr
