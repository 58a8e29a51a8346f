"""``ship-sim bench``: run the benchmark suites in ``ship_sim.benchmarks`` side by side.

Each suite module defines ``run(config, args) -> None`` and prints what it measured (times
and ratios measured in the same run); nothing is asserted, since timings on a shared machine
are noisy.
"""
from __future__ import annotations

import argparse
import importlib
import pkgutil

from ship_sim import benchmarks
from ship_sim.config import Config
from ship_sim.errors import ShipSimError


def available_suites() -> list[str]:
    return sorted(m.name for m in pkgutil.iter_modules(benchmarks.__path__))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--suite', action='append', default=[], metavar='NAME',
                        help='Run only this suite (repeatable): ' + ', '.join(available_suites()))
    parser.add_argument('--quick', action='store_true',
                        help='Shorter measurements (smoke test; numbers are noisier).')


def run(args: argparse.Namespace, config: Config) -> int:
    names = args.suite or available_suites()
    unknown = sorted(set(names) - set(available_suites()))
    if unknown:
        raise ShipSimError(f"--suite expects one of {', '.join(available_suites())}, "
                           f"got {', '.join(unknown)}.")
    for name in names:
        print(f'== {name} ==', flush=True)
        importlib.import_module(f'ship_sim.benchmarks.{name}').run(config, args)
    return 0
