"""Launch a fleet of ship_sim nodes that share one sea (same ocean parameters and seed).

``ros2 launch ship_sim fleet.launch.py [ships:=3] [params_files:=fleet.yaml]``

Each ship is a ``ship_sim_node`` process named ``ship_sim`` in namespace ``/ship1`` ..
``/shipN``, so its topics are ``/shipK/pose``, ``/shipK/wave_height``, ... and its services
``/shipK/ship_sim/reset``, ...; ``config/fleet.yaml`` gives every node the ``/**`` section
(hull, ocean, seed, solver: the shared sea) and each ``/shipK/ship_sim`` section its own start.
No message passes between the ships: identical parameters and seed give identical waves at
equal stamps, on one machine or many (`docs/robustness.md`, "Fleets: many ships, one sea").

Arguments:

* ``ships`` -- number of ships (``fleet.yaml`` has start sections for three; more ships get
  only the shared ``/**`` section, i.e. the default start);
* ``params_files`` -- parameter files, comma or space separated, later wins; relative names
  come from the package's ``config/`` directory;
* ``first`` -- index of the first ship (``first:=4 ships:=3`` starts ship4..ship6, e.g. the
  share of a second machine).
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from ship_sim.ros.launch_support import params_files

PACKAGE = 'ship_sim'


def _whole(text: str, name: str, minimum: int) -> int:
    """``text`` as a whole number >= ``minimum``; one sentence (ValueError) otherwise."""
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or value < minimum:
        raise ValueError(f"launch argument '{name}' expects a whole number >= {minimum}, "
                         f'got {text!r}.')
    return value


def fleet_nodes(context) -> list:
    """One ``Node`` action per ship, namespaces ``shipK``."""
    count = _whole(LaunchConfiguration('ships').perform(context), 'ships', 1)
    first = _whole(LaunchConfiguration('first').perform(context), 'first', 0)
    parameters = params_files(LaunchConfiguration('params_files').perform(context))
    return [Node(package=PACKAGE, executable='ship_sim_node', name='ship_sim',
                 namespace=f'ship{index}', parameters=parameters, output='screen',
                 emulate_tty=True)
            for index in range(first, first + count)]


def _launch_setup(context, *args, **kwargs):
    return fleet_nodes(context)


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        DeclareLaunchArgument('ships', default_value='3', description='Number of ships.'),
        DeclareLaunchArgument('first', default_value='1',
                              description='Index of the first ship (namespace shipK).'),
        DeclareLaunchArgument('params_files', default_value='fleet.yaml',
                              description='Parameter files (comma or space separated, later '
                                          'wins); relative names come from config/.'),
        OpaqueFunction(function=_launch_setup),
    ])
