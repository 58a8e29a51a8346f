"""Helpers shared by the launch files in ``launch/`` (importable without ``launch`` installed)."""
from __future__ import annotations

import os

from ship_sim.config.files import config_dir

__all__ = ['config_dir', 'params_files']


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
