"""Helpers shared by the launch files in ``launch/`` (importable without ``launch`` installed)."""
from __future__ import annotations

import os

PACKAGE = 'ship_sim'
# The source tree's root: this file is ship_sim/ros/launch_support.py.
SOURCE_ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def config_dir() -> str:
    """The package's ``config/``: the colcon share directory, else the source tree's."""
    try:  # ament_index_python is there only in a ROS install: imported when asked
        from ament_index_python.packages import get_package_share_directory
        return os.path.join(get_package_share_directory(PACKAGE), 'config')
    except Exception:  # not installed with colcon: the source tree
        return os.path.join(SOURCE_ROOT, 'config')


def params_files(text: str) -> list[str]:
    """Split a launch argument of params files (commas or spaces) into paths.

    A name that is neither absolute nor an existing path is looked up in :func:`config_dir`,
    so ``params_files:=cargo.yaml,sea_storm.yaml`` works from anywhere.
    """
    files = []
    for name in text.replace(',', ' ').split():
        if not os.path.isabs(name) and not os.path.exists(name):
            name = os.path.join(config_dir(), name)
        files.append(name)
    return files
