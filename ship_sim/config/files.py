"""Where the package's params files (``config/*.yaml``) are: the one :func:`config_dir`.

The thesis experiments (:mod:`ship_sim.experiments.thesis.registry`) and the launch files
(:mod:`ship_sim.ros.launch_support`) both look their bare file names up here.
"""
from __future__ import annotations

import os
import sys

from ship_sim.errors import ShipSimError

# The source tree's root: this file is ship_sim/config/files.py.
SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def config_dir() -> str:
    """The package's ``config/`` directory: the source tree's, else an installed share one.

    Installed, the files are in ``PREFIX/share/ship_sim/config`` (``setup.py`` data_files),
    PREFIX one of ``AMENT_PREFIX_PATH`` (colcon) or the interpreter's prefix (pip).
    """
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    candidates = [os.path.join(SOURCE_ROOT, 'config')] + [
        os.path.join(prefix, 'share', 'ship_sim', 'config') for prefix in prefixes + [sys.prefix]]
    for path in candidates:
        if os.path.isfile(os.path.join(path, 'torus.yaml')):
            return path
    raise ShipSimError('the ship_sim config/ directory (torus.yaml, ...) was not found.')
