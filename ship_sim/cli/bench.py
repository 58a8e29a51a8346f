"""``ship-sim bench``: run benchmark suites side by side.

A suite is a module of :mod:`ship_sim.benchmarks` (the ROS-free ones: accuracy, dynamics,
ocean) or of
``ship_sim.ros.benchmarks`` (those that start nodes); the latter suites run only where rclpy
is installed (``--help`` lists every suite on every machine; naming a ROS suite where rclpy is
missing is one sentence saying so).  Each suite module
defines ``run(config, args) -> None`` and prints what it measured (times and ratios measured
in the same run); nothing is asserted, since timings on a shared machine are noisy.
"""
from __future__ import annotations

import argparse
import importlib
import importlib.util
import pkgutil

from ship_sim.config import Config
from ship_sim.errors import ShipSimError

SUITE_PACKAGES = ('ship_sim.benchmarks', 'ship_sim.ros.benchmarks')
ROS_PACKAGE = 'ship_sim.ros.benchmarks'   # searched only where rclpy is installed


def _rclpy_installed() -> bool:
    # find_spec locates rclpy without importing it (only ship_sim.ros imports rclpy)
    return importlib.util.find_spec('rclpy') is not None


def _suites_in(package: str) -> list[str]:
    """Module names in ``package``; none when the package does not import."""
    if package == ROS_PACKAGE and not _rclpy_installed():
        return []
    try:
        module = importlib.import_module(package)
    except ImportError:
        return []
    return [m.name for m in pkgutil.iter_modules(module.__path__) if not m.ispkg]


def suite_names(package: str) -> list[str]:
    """Module names in ``package`` found on disk, without importing them (nor rclpy)."""
    try:
        spec = importlib.util.find_spec(package)
    except ImportError:
        return []
    if spec is None or not spec.submodule_search_locations:
        return []
    return sorted(m.name for m in pkgutil.iter_modules(spec.submodule_search_locations)
                  if not m.ispkg)


def available_suites() -> dict[str, str]:
    """Suite name -> module, sorted by name (the first package wins a name in both)."""
    suites: dict[str, str] = {}
    for package in SUITE_PACKAGES:
        for name in _suites_in(package):
            suites.setdefault(name, f'{package}.{name}')
    return dict(sorted(suites.items()))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    # The help is the same on every machine (docs/cli.md is generated from it).
    every = sorted({name for package in SUITE_PACKAGES for name in suite_names(package)})
    parser.add_argument('--suite', action='append', default=[], metavar='NAME[,NAME]',
                        help='Run only these suites (repeatable, or comma-separated): '
                             + ', '.join(every) + '; '
                             + ', '.join(suite_names(ROS_PACKAGE))
                             + ' start ROS 2 nodes and need rclpy. Default: every suite '
                               'this machine can run.')
    parser.add_argument('--quick', action='store_true',
                        help='Shorter measurements (smoke test; numbers are noisier).')


def run(args: argparse.Namespace, config: Config) -> int:
    suites = available_suites()
    names = [n.strip() for text in args.suite for n in text.split(',') if n.strip()]
    names = names or list(suites)
    unknown = sorted(set(names) - set(suites))
    needs_ros = [name for name in unknown if name in suite_names(ROS_PACKAGE)]
    if needs_ros:
        raise ShipSimError(f"--suite {', '.join(needs_ros)} starts ROS 2 nodes and needs "
                           'rclpy, which is not installed here.')
    if unknown:
        raise ShipSimError(f"--suite expects one of {', '.join(suites)}, "
                           f"got {', '.join(unknown)}.")
    for name in names:
        print(f'== {name} ==', flush=True)
        importlib.import_module(suites[name]).run(config, args)
    return 0
