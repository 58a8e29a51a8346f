"""A fleet: three ship nodes in separate processes and namespaces share one sea by parameters
and seed alone -- their ``wave_height`` grids at equal stamps are byte-identical, while their
poses differ -- with no message traffic between the ships.  Plus the fleet config and launch
file.
"""
import ast
import pathlib
import signal

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
import numpy as np  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402

from ship_sim.config import Config  # noqa: E402
from ship_sim.ocean.surface import OceanSurface  # noqa: E402
from ship_sim.ros import telemetry  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS  # noqa: E402


ROOT = pathlib.Path(__file__).resolve().parents[2]
FLEET = ROOT / 'config' / 'fleet.yaml'
SHIPS = ('ship1', 'ship2', 'ship3')
# cheaper than the fleet file's thesis settings, same for every ship (after the file)
CHEAP = {'ocean.grid_size': 64, 'solver.substeps': 10, 'wave_height_rate': 4.0,
         'hull_rate': 0.0, 'status_period': 0.0, 'real_time_factor': 2.0}


def _stamp(msg) -> float:
    return msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec


def test_three_node_processes_see_the_same_sea(rig):
    client = rig.client
    grids = {ship: {} for ship in SHIPS}
    poses = {ship: None for ship in SHIPS}
    for ship in SHIPS:
        def on_grid(msg, ship=ship):
            grids[ship][round(_stamp(msg) * 1000)] = (msg.height, msg.width, msg.step,
                                                      msg.is_bigendian, bytes(msg.data))

        def on_pose(msg, ship=ship):
            poses[ship] = (msg.pose.position.x, msg.pose.position.y)
        client.create_subscription(Image, f'/{ship}/wave_height', on_grid, STATE_QOS)
        client.create_subscription(PoseStamped, f'/{ship}/pose', on_pose, STATE_QOS)
    processes = [rig.process(CHEAP, args=['-r', f'__ns:=/{ship}', '--params-file', str(FLEET)])
                 for ship in SHIPS]

    def common():
        return set.intersection(*(set(g) for g in grids.values()))

    def alive():
        assert all(p.running() for p in processes), 'a ship node died'
    rig.spin_until(lambda: len(common()) >= 3, 600.0, every=alive)
    for process in processes:
        process.send_signal(signal.SIGTERM)
    stopped = [process.stop(None, timeout=20.0) for process in processes]
    errors = [output for _, output in stopped]
    assert not any('Traceback' in text for text in errors), errors
    # SIGTERM is an orderly stop at any moment (ship_sim/ros/stopping.py): exit status 0
    assert [returncode for returncode, _ in stopped] == [0] * len(processes), errors
    stamps = sorted(common())
    assert len(stamps) >= 3, {ship: sorted(g)[:5] for ship, g in grids.items()}
    for stamp in stamps:
        first = grids['ship1'][stamp]
        assert grids['ship2'][stamp] == first and grids['ship3'][stamp] == first, stamp
    # the shared sea is a real, moving sea: the fleet file's ocean at those times
    config = Config.load([str(FLEET)], [f'{k}={v}' for k, v in CHEAP.items()],
                         node_fqn='/ship1/ship_sim')
    ocean = OceanSurface(config)
    for stamp in stamps[:2]:
        height, width, step, big, data = grids['ship1'][stamp]
        grid = telemetry.decode_grid_image(height, width, step, big, data)
        expected = ocean.height_grid(stamp / 1000.0) + ocean.sea_level
        assert np.array_equal(grid, expected.astype(np.float32)), stamp
        assert grid.std() > 0.05
    assert not np.array_equal(grids['ship1'][stamps[0]][4], grids['ship1'][stamps[-1]][4])
    # ... and three different ships on it
    xs = sorted(p[0] for p in poses.values() if p is not None)
    assert len(xs) == 3 and xs[1] - xs[0] > 5.0 and xs[2] - xs[1] > 5.0, poses


def test_fleet_config_gives_every_ship_the_same_sea_and_its_own_start():
    configs = [Config.load([str(FLEET)], node_fqn=f'/{ship}/ship_sim') for ship in SHIPS]
    for config in configs[1:]:
        assert config.section('ocean') == configs[0].section('ocean')
        assert config['gravity'] == configs[0]['gravity']
    starts = {config['ship.initial_position'] for config in configs}
    assert len(starts) == 3


def test_fleet_launch_file_declares_namespaced_ships_from_the_fleet_config():
    path = ROOT / 'launch' / 'fleet.launch.py'
    text = path.read_text()
    tree = ast.parse(text)
    names = {node.name for node in ast.walk(tree) if isinstance(node, ast.FunctionDef)}
    assert {'generate_launch_description', 'fleet_nodes'} <= names
    assert "'fleet.yaml'" in text and "namespace=f'ship{index}'" in text
    pytest.importorskip('launch_ros')                  # not in the ros-jazzy-* wheels
    launch = pytest.importorskip('launch')   # (the repo's launch/ folder imports as well)
    if not hasattr(launch, 'LaunchDescription'):
        pytest.skip('the launch package is not installed')
    import importlib.util
    spec = importlib.util.spec_from_file_location('fleet_launch', path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    description = module.generate_launch_description()
    assert isinstance(description, launch.LaunchDescription)
