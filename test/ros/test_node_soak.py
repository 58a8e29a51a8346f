"""Short soak of the node: memory bounds, never timing.

A node stepping and publishing 6000 frames keeps its resident memory flat and its rotation
orthonormal.  The solver-only soak is ``test/physics/test_soak.py``; the long version with its
figures is ``ship-sim bench --suite soak`` (``docs/robustness.md``, "Long runs and load").
"""
import pytest

pytest.importorskip('rclpy')

from ship_sim.ros.benchmarks.soak import (  # noqa: E402
    orthonormality_error, rss_mb, SOAK)


def test_node_memory_is_flat_over_thousands_of_published_frames(rig):
    node = rig.node(SOAK, {'ocean.grid_size': 16, 'solver.substeps': 5})

    def run_to(frame: int, timeout: float = 90.0) -> None:
        assert rig.spin_until(lambda: node.simulation.state.frame >= frame, timeout)
    run_to(1000)
    rss0 = rss_mb()
    run_to(7000)
    growth = rss_mb() - rss0
    assert node.statistics.frames >= 7000      # every frame was published
    assert growth < 16.0, f'resident memory grew {growth:.1f} MB over 6000 frames'
    assert orthonormality_error(node.simulation) < 1e-9
