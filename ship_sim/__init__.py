"""ship_sim: rigid ships on a Tessendorf FFT ocean (the thesis' chapter 2), ROS 2 node and CLI.

The package reads like the thesis' chapter 2, one subpackage per concern:

- :mod:`ship_sim.config` -- every parameter (name, type, default, unit, range) and check;
- :mod:`ship_sim.geometry` -- rotations and triangle-mesh cleaning;
- :mod:`ship_sim.ocean` -- dispersion, spectra, spreading, the FFT height field (§2.2);
- :mod:`ship_sim.hull` -- hull meshes, painted mass, hydrostatics, rest pose (§2.1, §2.3, §2.4);
- :mod:`ship_sim.dynamics` -- the compiled solver, control and :class:`Simulation` (§2.1, §2.5);
- :mod:`ship_sim.io` -- trajectories, rosbag2 bags, exports, previews, plots, summaries;
- :mod:`ship_sim.experiments` -- the thesis' chapter 3 experiments;
- :mod:`ship_sim.ros` -- the ROS 2 node: the only subpackage that imports rclpy;
- :mod:`ship_sim.cli` -- the ``ship-sim`` command line.

The public Python API is the names in ``__all__``, importable from ``ship_sim`` directly::

    import ship_sim
    sim = ship_sim.Simulation(ship_sim.Config({'ship.mesh': 'builtin:cargo'}))
    state = sim.step(20)

They load on first use (PEP 562), so ``import ship_sim`` stays cheap for code that needs only
one part (the launch files, ``ship_sim.errors``); each name lives in exactly one module.
"""
from __future__ import annotations

import importlib
from typing import Any

__version__ = '0.1.0'

# public name -> module that defines it
_API = {
    'Config': 'ship_sim.config',
    'ParameterSpec': 'ship_sim.config',
    'PARAMETERS': 'ship_sim.config',
    'ShipSimError': 'ship_sim.errors',
    'ParameterError': 'ship_sim.errors',
    'MeshError': 'ship_sim.errors',
    'InstabilityError': 'ship_sim.errors',
    'OceanSurface': 'ship_sim.ocean.surface',
    'Hull': 'ship_sim.hull.loading',
    'load_hull': 'ship_sim.hull.loading',
    'hull_hydrostatics': 'ship_sim.hull.hydrostatics',
    'EquilibriumReport': 'ship_sim.hull.equilibrium',
    'solve_equilibrium': 'ship_sim.hull.equilibrium',
    'find_equilibrium': 'ship_sim.dynamics.equilibrium',
    'Simulation': 'ship_sim.dynamics.simulation',
    'ShipState': 'ship_sim.dynamics.simulation',
    'Trajectory': 'ship_sim.io.trajectory',
    'load_trajectory': 'ship_sim.io.trajectory',
    'load_run': 'ship_sim.io.trajectory',
}

__all__ = sorted(_API) + ['__version__']


def __getattr__(name: str) -> Any:
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'ship_sim' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value          # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
