"""Benchmark suites run by ``ship-sim bench`` that need no ROS (those that start nodes belong in
``ship_sim.ros.benchmarks``): each module defines run(config, args) -> None."""
