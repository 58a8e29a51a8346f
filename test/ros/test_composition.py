"""Composition: two ships in /ship1 and /ship2 and a client in ONE process and executor.

Parameters come from one YAML file with a ``/**`` section (shared sea and solver) and one
section per node (``/ship1/ship_sim``, ``/ship2/ship_sim``), as a launch file or
``--params-file`` would give them.
"""
import math

import pytest

pytest.importorskip('rclpy')

from geometry_msgs.msg import PoseStamped  # noqa: E402, I100
import numpy as np  # noqa: E402
from sensor_msgs.msg import Image  # noqa: E402

from ship_sim.ros import telemetry  # noqa: E402
from ship_sim.ros.interfaces import STATE_QOS, TARGET_QOS  # noqa: E402
from ship_sim.ros.node import ShipSimNode  # noqa: E402


FLEET = '''
/**:
  ros__parameters:
    ship: {mesh: 'builtin:torus'}
    ocean: {spectrum: ochi, significant_wave_height: 0.54, seed: 5, grid_size: 64}
    solver: {substeps: 20}
    pid: {enabled: true, mass_normalized: true, kp: [4.0, 4.0, 0.0], kd: [4.0, 4.0, 0.0]}
    control: {mode: force}      # the thesis' PID force: quick and exact, no thrust limit or wind
    real_time_factor: 3.0
    wave_height_rate: 4.0
    status_period: 0.0
/ship1/ship_sim:
  ros__parameters:
    ship: {initial_position: [-20.0, 0.0, 0.0]}
    pid: {target_position: [-20.0, 0.0, 0.0]}
/ship2/ship_sim:
  ros__parameters:
    ship: {initial_position: [20.0, 5.0, 0.0]}
    pid: {target_position: [20.0, 5.0, 0.0]}
    density: 1025
'''


def test_two_ships_and_a_client_in_one_executor(rig, tmp_path):
    path = tmp_path / 'fleet.yaml'
    path.write_text(FLEET)
    args = ['--ros-args', '--params-file', str(path)]
    ships = [rig.add(ShipSimNode(context=rig.context, namespace=ns, cli_args=args))
             for ns in ('/ship1', '/ship2')]
    client = rig.client
    poses, grids = {}, {}
    for name in ('ship1', 'ship2'):
        client.create_subscription(PoseStamped, f'/{name}/pose',
                                   lambda m, n=name: poses.__setitem__(n, m), STATE_QOS)
        client.create_subscription(
            Image, f'/{name}/wave_height',
            lambda m, n=name: grids.setdefault((n, m.header.stamp.sec, m.header.stamp.nanosec),
                                               m), STATE_QOS)
    target_pub = client.create_publisher(PoseStamped, '/ship1/target_pose', TARGET_QOS)
    one, two = ships
    assert one.get_fully_qualified_name() == '/ship1/ship_sim'
    assert two.get_fully_qualified_name() == '/ship2/ship_sim'
    # '/**' reached both, each section only its own node.
    for node in ships:
        assert node.config['ocean.seed'] == 5 and node.config['solver.substeps'] == 20
    assert one.config['ship.initial_position'] == (-20.0, 0.0, 0.0)
    assert two.config['ship.initial_position'] == (20.0, 5.0, 0.0)
    assert one.config['density'] == 1020.0 and two.config['density'] == 1025.0

    assert rig.spin_until(lambda: {'ship1', 'ship2'} <= set(poses), 240.0)
    # The same sea: grids at equal stamps are identical (no traffic between the ships).

    def common():
        stamps = {k[1:] for k in grids if k[0] == 'ship1'} & {
            k[1:] for k in grids if k[0] == 'ship2'}
        return sorted(s for s in stamps if s != (0, 0))
    assert rig.spin_until(lambda: len(common()) >= 1, 240.0)
    stamp = common()[0]
    decoded = [telemetry.decode_grid_image(g.height, g.width, g.step, g.is_bigendian,
                                           g.data)
               for g in (grids[('ship1',) + stamp], grids[('ship2',) + stamp])]
    np.testing.assert_array_equal(decoded[0], decoded[1])

    # Steer ship1 only: it goes 10 m north, ship2 stays put.
    target = PoseStamped()
    target.header.frame_id = 'odom'
    target.pose.position.x, target.pose.position.y = -20.0, 10.0
    target.pose.orientation.w = 1.0

    def arrived():
        target_pub.publish(target)
        p = poses['ship1'].pose.position
        return math.hypot(p.x + 20.0, p.y - 10.0) < 0.5
    assert rig.spin_until(arrived, 240.0)
    p = poses['ship2'].pose.position
    assert math.hypot(p.x - 20.0, p.y - 5.0) < 1.0
    assert one.simulation.state.time > 1.0 and two.simulation.state.time > 1.0
