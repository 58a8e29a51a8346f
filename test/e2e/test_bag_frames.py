"""The bag of ``ship-sim run`` in the node's REP 105 frames, read back by rosbags: ``/tf``
(odom -> base_link) equal to each pose, ``/tf_static`` once (base_link -> center_of_mass at a
centre of mass known by symmetry, the IMU at its mount), base_link at the mesh origin, the
hull marker frame-locked in base_link, and no TF at all with ``publish_tf`` false.
"""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
import trimesh

from ship_sim.io.trajectory import load_trajectory

ROOT = pathlib.Path(__file__).resolve().parents[2]
FRAMES = 12
BOX_CENTER = (4.0, 0.0, 0.0)       # the box spans x in [2, 6]: its centre of mass by symmetry
IMU_MOUNT = (1.0, -0.5, 0.75)


def _run(out, mesh, *settings):
    command = [sys.executable, '-m', 'ship_sim.cli', 'run', '--frames', str(FRAMES),
               '--out', str(out), '--quiet']
    for setting in ('ocean.spectrum=flat', 'ocean.grid_size=32', 'solver.substeps=10',
                    f'ship.mesh={mesh}', 'ship.mass=4000.0', 'hull_rate=20.0') + settings:
        command += ['--set', setting]
    result = subprocess.run(command, capture_output=True, text=True, timeout=900, cwd=ROOT,
                            env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    return out


def _messages(bag):
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import get_typestore, Stores
    messages = {}
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        for connection, log_time, raw in reader.messages():
            messages.setdefault(connection.topic, []).append(
                (log_time, reader.deserialize(raw, connection.msgtype)))
    return messages


def _vector(v):
    return np.array([v.x, v.y, v.z])


@pytest.fixture(scope='module')
def box_mesh(tmp_path_factory):
    mesh = trimesh.creation.box(extents=(4.0, 2.0, 1.0))
    mesh.apply_translation(BOX_CENTER)
    path = tmp_path_factory.mktemp('mesh') / 'offset_box.obj'
    mesh.export(path)
    return str(path)


def test_the_bag_carries_tf_in_the_node_frames(tmp_path, box_mesh):
    out = _run(tmp_path / 'run', box_mesh, 'imu.enabled=true',
               'imu.mount_point=[1.0, -0.5, 0.75]')
    messages = _messages(out / 'bag')
    trajectory = load_trajectory(str(out / 'trajectory.csv'))
    ((log_time, static),) = messages['/tf_static']           # once, at the first frame
    assert log_time == 0
    fixed = {t.child_frame_id: t for t in static.transforms}
    assert set(fixed) == {'center_of_mass', 'imu_link'}
    assert all(t.header.frame_id == 'base_link' for t in fixed.values())
    assert np.allclose(_vector(fixed['center_of_mass'].transform.translation), BOX_CENTER,
                       atol=1e-9)
    assert np.allclose(_vector(fixed['imu_link'].transform.translation), IMU_MOUNT)
    poses = messages['/pose']
    assert len(messages['/tf']) == len(poses) == FRAMES + 1
    for k, ((tf_time, tf), (pose_time, pose)) in enumerate(zip(messages['/tf'], poses)):
        (transform,) = tf.transforms
        assert tf_time == pose_time
        assert transform.header.stamp == pose.header.stamp
        assert (transform.header.frame_id, transform.child_frame_id) == ('odom', 'base_link')
        assert np.array_equal(_vector(transform.transform.translation),
                              _vector(pose.pose.position))
        # trajectory.csv has the centre of mass c; the mesh origin is at p - R c (thesis 2.6)
        rotation = Rotation.from_quat(trajectory.orientation[k])
        expected = trajectory.position[k] - rotation.apply(BOX_CENTER)
        assert np.allclose(_vector(pose.pose.position), expected, atol=1e-9), k
        assert np.allclose(_vector(transform.transform.translation), expected, atol=1e-9)
    marker = messages['/hull'][-1][1]
    assert marker.header.frame_id == 'base_link' and marker.frame_locked
    corners = np.array([(p.x, p.y, p.z) for p in marker.points])
    assert corners[:, 0].min() == pytest.approx(2.0) and corners[:, 0].max() == pytest.approx(6.0)
    assert all(m.header.frame_id == 'center_of_mass' for _, m in messages['/wrench'])
    assert all(m.header.frame_id == 'imu_link' for _, m in messages['/imu'])


def test_publish_tf_false_records_no_tf(tmp_path, box_mesh):
    out = _run(tmp_path / 'run', box_mesh, 'publish_tf=false')
    messages = _messages(out / 'bag')
    assert '/tf' not in messages and '/tf_static' not in messages
    assert len(messages['/pose']) == FRAMES + 1
