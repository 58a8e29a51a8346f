"""Benchmark suites of the ROS 2 node run by ``ship-sim bench`` (node, fleet, soak): each
module defines run(config, args) -> None and imports rclpy."""
