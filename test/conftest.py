"""Shared fixtures and the test kinds.

Tests live in folders by kind, and each folder is a pytest marker (``pytest -m "not ros"``):

- ``unit/``: one module's contract (config, meshes, summaries, telemetry numbers, lint);
- ``physics/``: the physics against independent truth (spectra, hydrostatics, periods,
  convergence orders, bit-identity of trajectories);
- ``e2e/``: the ``ship-sim`` command line run as processes, its files read back by other
  libraries;
- ``ros/``: the ROS 2 node and recorder over real DDS (skipped where rclpy is not installed).

Keep this file small: add a fixture only when several test files need it.
"""
import os
import pathlib

import pytest

# DDS traffic of the tests stays on this machine (and each test gets its own domain below).
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')

KINDS = ('unit', 'physics', 'e2e', 'ros')
HERE = pathlib.Path(__file__).resolve().parent


def pytest_configure(config):
    config.addinivalue_line(
        'markers', "thesis_model: the test is of the thesis' free-floating ship, so the "
        "defaults in it are config/thesis_model.yaml's control.mode force (the PID force at the "
        'centre of mass: no actuators, resistance or wind) and hydrodynamics.model thesis (the '
        'pressure rho g (eta - z): no radiation); an explicit value still wins')


#: The settings of config/thesis_model.yaml that make the thesis' ship a free-floating body of
#: the thesis' model (its other lines pin numerics the tests choose themselves).
THESIS_SHIP = ('control.mode', 'hydrodynamics.model')


@pytest.fixture(autouse=True)
def _thesis_model(request, monkeypatch):
    """``@pytest.mark.thesis_model``: :data:`THESIS_SHIP` default to config/thesis_model.yaml's
    values (in this process)."""
    if request.node.get_closest_marker('thesis_model') is not None:
        from ship_sim.config import table
        from ship_sim.config.params_file import read_params_file
        pinned = read_params_file(str(HERE.parent / 'config' / 'thesis_model.yaml'))
        for name in THESIS_SHIP:
            monkeypatch.setitem(table.DEFAULTS, name, pinned[name])


def pytest_collection_modifyitems(config, items):
    """Mark every test with the kind of the folder it lives in."""
    for item in items:
        kind = pathlib.Path(str(item.fspath)).resolve().relative_to(HERE).parts[0]
        if kind in KINDS:
            item.add_marker(getattr(pytest.mark, kind))


@pytest.fixture
def ros_domain():
    """A ROS_DOMAIN_ID no other test process on this machine uses meanwhile."""
    domain_coordinator = pytest.importorskip('domain_coordinator')
    with domain_coordinator.domain_id() as domain:
        yield domain


@pytest.fixture
def ros_context(ros_domain):
    """An initialised rclpy Context of its own (``rclpy.init(context=..., domain_id=...)``)."""
    rclpy = pytest.importorskip('rclpy')
    from rclpy.context import Context
    context = Context()
    rclpy.init(context=context, domain_id=ros_domain)
    try:
        yield context
    finally:
        rclpy.try_shutdown(context=context)
