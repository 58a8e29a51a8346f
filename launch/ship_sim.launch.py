"""Launch one ship_sim node, optionally with ``ros2 bag record`` of its topics.

Arguments (``ros2 launch ship_sim ship_sim.launch.py name:=value``):

* ``namespace`` -- where the node's relative topics go (``''`` = the root);
* ``params_files`` -- parameter files, separated by commas or spaces, layered in order; a
  relative name is looked up in the package's ``config/`` directory
  (``params_files:=cargo.yaml,sea_storm.yaml,art_storm.yaml``); ``''`` = built-in defaults;
* ``use_sim_time`` -- the node (and the recorder) use ``/clock``; the node publishes it
  itself, its stepping timer runs on the steady clock, so this cannot deadlock;
* ``record`` -- also start ``ros2 bag record`` (MCAP) of the node's topics
  (``ship_sim.ros.topics.PUBLISHED``: pose, twist, odom, wrench, wave_height,
  wave_height/info, hull, /clock and /diagnostics; not /tf); ``bag`` names its folder.
"""
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from ship_sim.ros.launch_support import params_files
from ship_sim.ros.topics import PUBLISHED

PACKAGE = 'ship_sim'
RECORDED = [topic.name for topic in PUBLISHED if topic.name != '/tf']


def _truthy(text: str) -> bool:
    return text.strip().lower() in ('1', 'true', 'yes', 'on')


def _launch_setup(context, *args, **kwargs):
    namespace = LaunchConfiguration('namespace').perform(context).strip('/')
    use_sim_time = _truthy(LaunchConfiguration('use_sim_time').perform(context))
    parameters = params_files(LaunchConfiguration('params_files').perform(context))
    parameters.append({'use_sim_time': use_sim_time})
    actions = [Node(package=PACKAGE, executable='ship_sim_node', name='ship_sim',
                    namespace=namespace, parameters=parameters, output='screen',
                    emulate_tty=True)]
    if _truthy(LaunchConfiguration('record').perform(context)):
        prefix = f'/{namespace}' if namespace else ''
        topics = [name if name.startswith('/') else f'{prefix}/{name}' for name in RECORDED]
        command = ['ros2', 'bag', 'record', '--storage', 'mcap']
        bag = LaunchConfiguration('bag').perform(context)
        if bag:
            command += ['--output', bag]
        if use_sim_time:
            command.append('--use-sim-time')
        actions.append(ExecuteProcess(cmd=command + topics, output='screen'))
    return actions


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        DeclareLaunchArgument('namespace', default_value='',
                              description='Namespace of the node and its relative topics.'),
        DeclareLaunchArgument('params_files', default_value='',
                              description='Parameter files (comma or space separated, later '
                                          'wins); relative names come from config/.'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='Use /clock (published by the node itself).'),
        DeclareLaunchArgument('record', default_value='false',
                              description='Also run ros2 bag record (MCAP) of the topics.'),
        DeclareLaunchArgument('bag', default_value='',
                              description="Bag folder for record:=true ('' = ros2 bag's "
                                          'default name).'),
        OpaqueFunction(function=_launch_setup),
    ])
