"""Shared fixtures.  Keep this file small: add a fixture only when several test files need it."""
import os

import pytest

# DDS traffic of the tests stays on this machine (and each test gets its own domain below).
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')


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
