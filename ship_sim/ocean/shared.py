"""One ocean per sea in a process: ships on the same sea share one :class:`OceanSurface`.

:func:`shared_surface` returns the surface of a configuration's sea, building it only when no
live simulation of this process already holds one with the same ocean parameters (every
``ocean.*`` parameter and ``gravity``, the inputs of the spectrum, the dispersion relation and
the seeded amplitudes).  Simulations on one surface read its grids through one
:class:`~ship_sim.ocean.frames.FrameGrids`, so a fleet in one process (ships composed in one
executor, several :class:`~ship_sim.dynamics.simulation.Simulation` objects) computes the
ocean once per frame, not once per ship.  Surfaces are held weakly: the last simulation on a
sea going away frees it.
"""
from __future__ import annotations

import threading
from typing import Any
import weakref

from ship_sim.config import Config, PARAMETERS
from ship_sim.ocean.surface import OceanSurface

#: Parameters that fix the sea (its spectrum, dispersion, grid, seed and sampling precision).
SEA_PARAMETERS = tuple(spec.name for spec in PARAMETERS
                       if spec.name.startswith('ocean.') or spec.name == 'gravity')

_SURFACES: 'weakref.WeakValueDictionary[tuple, OceanSurface]' = weakref.WeakValueDictionary()
_LOCK = threading.Lock()


def _hashable(value: Any) -> Any:
    if isinstance(value, (list, tuple)):
        return tuple(_hashable(v) for v in value)
    return value


def sea_key(config: Config) -> tuple:
    """The values of :data:`SEA_PARAMETERS`: equal keys, the same sea."""
    return tuple((name, _hashable(config[name])) for name in SEA_PARAMETERS)


def shared_surface(config: Config) -> OceanSurface:
    """The process's surface for the sea of ``config`` (built on first use)."""
    key = sea_key(config)
    with _LOCK:
        surface = _SURFACES.get(key)
        if surface is None:
            surface = OceanSurface(config)
            _SURFACES[key] = surface
        return surface
