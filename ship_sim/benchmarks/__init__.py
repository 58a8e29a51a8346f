"""Benchmark suites run by ``ship-sim bench``: each module defines run(config, args) -> None."""
