"""The ROS 2 adapter: the only subpackage that imports rclpy or message packages.

One job per module.  Without rclpy (importable where ROS is not installed):

- :mod:`ship_sim.ros.topics` -- the topic contract: names, types, QoS, schedules;
- :mod:`ship_sim.ros.telemetry` -- simulation state -> message numbers, target validation;
- :mod:`ship_sim.ros.targets` -- topic targets against parameter targets;
- :mod:`ship_sim.ros.pacing` -- frames due at a real-time factor, publishing instants;
- :mod:`ship_sim.ros.stepping` -- frame stepping that never publishes a bad state;
- :mod:`ship_sim.ros.status` -- counters and the periodic status report;
- :mod:`ship_sim.ros.arguments` -- the parameter names of ROS command lines;
- :mod:`ship_sim.ros.stopping` -- SIGINT/SIGTERM as an orderly stop, at any moment;
- :mod:`ship_sim.ros.launch_support` -- helpers of the launch files in ``launch/``.

With rclpy (each says so in its docstring): :mod:`ship_sim.ros.interfaces` (type names and
QoS as rclpy objects), :mod:`ship_sim.ros.parameters` (the parameter bridge),
:mod:`ship_sim.ros.publishing` (publishers and messages), :mod:`ship_sim.ros.node` (the node,
wiring the parts above), :mod:`ship_sim.ros.recorder` (``ship-sim record``) and the suites of
:mod:`ship_sim.ros.benchmarks`.
"""
