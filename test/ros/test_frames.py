"""REP 105 frames over real DDS: ``odom -> base_link`` on ``/tf`` and the latched ``/tf_static``
(``base_link -> center_of_mass, imu_link, gps_link``) received by this process from a node
process, checked against the pose and against the geometry of a hull whose centre of mass is
known by symmetry; ``base_link`` is the mesh origin (not the centre of mass), the wrench is in
``center_of_mass``, ``publish_tf: false`` offers no TF, a renamed frame is re-sent on
``/tf_static`` and a bad frame name is refused in one sentence while the node goes on.

The TF tests need ``tf2_msgs``: a ROS install has it, the venv gets it from
``tools/build_tf2_msgs.py`` (``tools/setup_env.sh``); without it they skip.
"""
import pathlib

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped, WrenchStamped  # noqa: E402, I100
from nav_msgs.msg import Odometry  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
import trimesh  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.ros import telemetry  # noqa: E402
from ship_sim.ros.interfaces import qos_profile, STATE_QOS  # noqa: E402
from ship_sim.ros.topics import LATCHED, TF  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
# A 4 x 2 x 1 m box whose mesh spans x in [2, 6]: uniform, its centre of mass is (4, 0, 0) by
# symmetry, 4 m from the mesh origin (base_link).
BOX_CENTER = (4.0, 0.0, 0.0)
IMU_MOUNT = (1.0, -0.5, 0.75)
GPS_MOUNT = (5.5, 0.25, 1.5)
CHEAP = {'ocean.spectrum': 'flat', 'ocean.grid_size': 32, 'solver.substeps': 10,
         'status_period': 0.0, 'hull_rate': 0.0, 'wave_height_rate': 0.0,
         'sea_view.rate': 0.0, 'diagnostics_period': 0.0, 'real_time_factor': 1.0}


def _tf2_msgs():
    return pytest.importorskip('tf2_msgs.msg', reason='tf2_msgs is not installed (a ROS '
                               'install has it; tools/build_tf2_msgs.py builds it for a venv)')


@pytest.fixture
def box_mesh(tmp_path):
    mesh = trimesh.creation.box(extents=(4.0, 2.0, 1.0))
    mesh.apply_translation(BOX_CENTER)
    path = tmp_path / 'offset_box.obj'
    mesh.export(path)
    return str(path)


def _vector(v):
    return np.array([v.x, v.y, v.z])


def _quaternion(q):
    return np.array([q.x, q.y, q.z, q.w])


def _stamp_ns(header):
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


# ------------------------------------------------------------------ node process, second process
def test_tf_from_a_node_process_matches_the_pose_and_the_hull(rig, box_mesh):
    tf2_msgs = _tf2_msgs()
    values = dict(CHEAP, **{'ship.mesh': box_mesh, 'ship.mass': 4000.0,
                            'imu.enabled': True, 'imu.mount_point': list(IMU_MOUNT),
                            'gps.enabled': True, 'gps.mount_point': list(GPS_MOUNT)})
    process = rig.process(values)
    got = {'tf': [], 'tf_static': [], 'pose': [], 'odom': [], 'wrench': []}
    rig.client.create_subscription(tf2_msgs.TFMessage, '/tf', got['tf'].append,
                                   qos_profile(TF))
    rig.client.create_subscription(PoseStamped, 'pose', got['pose'].append, STATE_QOS)
    rig.client.create_subscription(Odometry, 'odom', got['odom'].append, STATE_QOS)
    rig.client.create_subscription(WrenchStamped, 'wrench', got['wrench'].append, STATE_QOS)
    # generous: start-up compiles the kernel when its cache is stale (minutes when loaded)
    assert rig.spin_until(lambda: len(got['pose']) >= 20 and len(got['tf']) >= 20
                          or not process.running(), 600.0), 'no pose and /tf'
    assert process.running(), process.output()
    # a late subscriber still gets the latched /tf_static (transient local)
    rig.client.create_subscription(tf2_msgs.TFMessage, '/tf_static', got['tf_static'].append,
                                   qos_profile(LATCHED))
    assert rig.spin_until(lambda: got['tf_static'], 60.0), 'no /tf_static'
    returncode, errors = process.stop(timeout=30.0)
    assert returncode == 0 and 'Traceback' not in errors, errors

    # /tf_static: base_link -> center_of_mass at the box's centre, the sensors at their mounts
    static = {t.child_frame_id: t for t in got['tf_static'][-1].transforms}
    assert set(static) == {'center_of_mass', 'imu_link', 'gps_link'}
    for child, expected in (('center_of_mass', BOX_CENTER), ('imu_link', IMU_MOUNT),
                            ('gps_link', GPS_MOUNT)):
        transform = static[child]
        assert transform.header.frame_id == 'base_link'
        assert np.allclose(_vector(transform.transform.translation), expected, atol=1e-9)
        assert np.array_equal(_quaternion(transform.transform.rotation), [0, 0, 0, 1])

    # /tf: odom -> base_link, each one the pose of the same stamp
    poses = {_stamp_ns(p.header): p for p in got['pose']}
    matched = 0
    for message in got['tf']:
        (transform,) = message.transforms
        assert transform.header.frame_id == 'odom' and transform.child_frame_id == 'base_link'
        pose = poses.get(_stamp_ns(transform.header))
        if pose is None:
            continue
        matched += 1
        assert pose.header.frame_id == 'odom'
        assert np.array_equal(_vector(transform.transform.translation),
                              _vector(pose.pose.position))
        assert np.array_equal(_quaternion(transform.transform.rotation),
                              _quaternion(pose.pose.orientation))
    assert matched >= 10, (len(got['tf']), len(poses))
    # base_link is the mesh origin, 4 m from the centre of mass: on flat water no horizontal
    # force acts (Newton), so the centre of mass stays above the world origin where it started,
    # while base_link swings round it as the coarse box yaws (the centroid rule's torque of
    # its 12 triangles)
    swing = []
    for pose in got['pose']:
        position = _vector(pose.pose.position)
        rotation = Rotation.from_quat(_quaternion(pose.pose.orientation))
        center = position + rotation.apply(BOX_CENTER)
        assert center[:2] == pytest.approx([0.0, 0.0], abs=1e-6)
        assert -1.0 < position[2] < 1.0      # floating: the keel under, the deck above water
        swing.append(np.linalg.norm(position[:2]))
    assert np.allclose(swing, BOX_CENTER[0], atol=1e-6)
    odom = got['odom'][-1]
    assert (odom.header.frame_id, odom.child_frame_id) == ('odom', 'base_link')
    assert got['wrench'][-1].header.frame_id == 'center_of_mass'


# ------------------------------------------------------------------ in-process node
def test_pose_is_the_mesh_origin_and_the_wrench_is_about_the_centre_of_mass(rig):
    # the cargo ship: its centre of mass is 1.4 m aft and 0.7 m above the mesh origin
    node = rig.node(CHEAP, {'ship.mesh': 'builtin:cargo', 'ocean.spectrum': 'ochi',
                            'ocean.grid_size': 64, 'ship.initial_orientation': [0.05, -0.03, 0.8],
                            'real_time_factor': 0.0})
    center = np.asarray(node.simulation.hull.center_of_mass)
    assert np.linalg.norm(center) > 1.0
    got = []
    wrenches = []
    rig.client.create_subscription(PoseStamped, 'pose', got.append, STATE_QOS)
    rig.client.create_subscription(WrenchStamped, 'wrench', wrenches.append, STATE_QOS)
    assert rig.spin_until(lambda: len(got) >= 3 and len(wrenches) >= 3)
    rig.executor.remove_node(node)               # hold the state still while comparing
    rig.spin_for(0.5)
    state = node.simulation.state
    stamp = round(state.time * 1e9)
    (pose,) = [p for p in got if _stamp_ns(p.header) == stamp]
    (wrench,) = [w for w in wrenches if _stamp_ns(w.header) == stamp]
    rig.executor.add_node(node)
    # where the rigid motion of thesis (2.6) puts the mesh origin (model point 0)
    origin = telemetry.world_points(np.zeros((1, 3)), center, state.position,
                                    state.orientation)[0]
    assert np.allclose(_vector(pose.pose.position), origin, atol=1e-9)
    assert not np.allclose(origin, state.position, atol=0.5)   # it is not the centre of mass
    assert np.array_equal(_quaternion(pose.pose.orientation), state.orientation)
    # the wrench in center_of_mass axes: its world components come back through the rotation
    q = state.orientation
    rotation = trimesh.transformations.quaternion_matrix([q[3], q[0], q[1], q[2]])[:3, :3]
    assert wrench.header.frame_id == 'center_of_mass'
    assert np.allclose(rotation @ _vector(wrench.wrench.force), state.force,
                       rtol=1e-12, atol=1e-9 * np.abs(state.force).max())
    assert np.allclose(rotation @ _vector(wrench.wrench.torque), state.torque,
                       rtol=1e-12, atol=1e-9 * np.abs(state.torque).max())


def test_a_renamed_frame_is_sent_again_on_tf_static(rig):
    tf2_msgs = _tf2_msgs()
    node = rig.node(CHEAP)
    got = []
    rig.client.create_subscription(tf2_msgs.TFMessage, '/tf_static', got.append,
                                   qos_profile(LATCHED))
    assert rig.spin_until(lambda: got)
    assert [t.child_frame_id for t in got[-1].transforms] == ['center_of_mass']
    result = node.set_parameters([Parameter('center_of_mass_frame_id',
                                            Parameter.Type.STRING, 'cog')])[0]
    assert result.successful, result.reason
    assert rig.spin_until(lambda: got[-1].transforms[0].child_frame_id == 'cog')
    assert got[-1].transforms[0].header.frame_id == 'base_link'


def test_publish_tf_false_offers_no_tf(rig):
    node = rig.node(CHEAP, {'publish_tf': False})
    poses = []
    rig.client.create_subscription(PoseStamped, 'pose', poses.append, STATE_QOS)
    assert rig.spin_until(lambda: len(poses) >= 3)
    names = dict(node.get_topic_names_and_types())
    assert '/tf' not in names and '/tf_static' not in names
    assert not node.get_publishers_info_by_topic('/tf')


@pytest.mark.parametrize('name, value, expected', [
    ('child_frame_id', 'base link', "parameter 'child_frame_id' expects a ROS frame name"),
    ('frame_id', '/odom', "no leading '/'"),
    ('center_of_mass_frame_id', '2nd_frame', 'none starting with a digit'),
    ('imu.frame_id', 'odom', 'five different frame names'),
])
def test_a_bad_frame_name_is_refused_in_one_sentence_and_the_node_goes_on(
        rig, name, value, expected):
    node = rig.node(CHEAP)
    before = node.config['child_frame_id']
    result = node.set_parameters([Parameter(name, Parameter.Type.STRING, value)])[0]
    assert not result.successful
    assert expected in result.reason and result.reason.count('.') >= 1
    assert '\n' not in result.reason and 'Traceback' not in result.reason
    assert node.config['child_frame_id'] == before
    frame = node.simulation.state.frame
    assert rig.spin_until(lambda: node.simulation.state.frame > frame + 2)


def test_the_fleet_ships_share_no_frame():
    fleet = ROOT / 'config' / 'fleet.yaml'
    names = []
    for ship in ('ship1', 'ship2', 'ship3'):
        config = Config.load([str(fleet)], node_fqn=f'/{ship}/ship_sim')
        names += [config[key] for key in ('frame_id', 'child_frame_id',
                                          'center_of_mass_frame_id', 'imu.frame_id',
                                          'gps.frame_id')]
    assert len(names) == 15 and len(set(names)) == 15, names
    assert all(name.startswith(('ship1/', 'ship2/', 'ship3/')) for name in names)
