"""Parameters: the one table of names, types, defaults, units and ranges, and their values.

The library, the ``ship-sim`` command line, the YAML files in ``config/`` and the ROS 2 node all
read this package.  Names are dotted (``ocean.wind_speed``), exactly as they appear as ROS 2
parameters; a ROS 2 parameters file nests them (``ocean: {wind_speed: 10.0}``).

- :mod:`ship_sim.config.spec`: :class:`ParameterSpec`, the declaration of one parameter, and
  the parameter kinds (``DOUBLE``, ``INTEGER``, ``BOOL``, ``STRING``, ``DOUBLE_ARRAY``);
- :mod:`ship_sim.config.table`: the table :data:`PARAMETERS`, :data:`PARAMETERS_BY_NAME`,
  :data:`DEFAULTS` and the tuples of allowed names (:data:`SPECTRA`, ...);
- :mod:`ship_sim.config.checks`: every cross-parameter check, in the one tuple :data:`CHECKS`;
- :mod:`ship_sim.config.params_file`: ROS 2 parameters files and ``KEY=VALUE`` overrides;
- :mod:`ship_sim.config.values`: :class:`Config`, the immutable, validated values.
- :mod:`ship_sim.config.files`: :func:`~ship_sim.config.files.config_dir`, where the package's
  ``config/*.yaml`` files are.

Any refusal raises :class:`~ship_sim.errors.ParameterError` with one sentence naming the
parameter and what was expected.
"""
from ship_sim.config.checks import CHECKS
from ship_sim.config.params_file import flatten, parse_assignment, read_params_file
from ship_sim.config.spec import BOOL, DOUBLE, DOUBLE_ARRAY, INTEGER, ParameterSpec, STRING
from ship_sim.config.table import (DEFAULTS, HYDROSTATICS_METHODS, INSTABILITY_ACTIONS,
                                   PARAMETERS, PARAMETERS_BY_NAME, ROTATION_METHODS,
                                   SOLVER_METHODS, SPECTRA, SPREADINGS)
from ship_sim.config.values import Config

__all__ = [
    'BOOL',
    'CHECKS',
    'Config',
    'DEFAULTS',
    'DOUBLE',
    'DOUBLE_ARRAY',
    'flatten',
    'HYDROSTATICS_METHODS',
    'INSTABILITY_ACTIONS',
    'INTEGER',
    'PARAMETERS',
    'PARAMETERS_BY_NAME',
    'ParameterSpec',
    'parse_assignment',
    'read_params_file',
    'ROTATION_METHODS',
    'SOLVER_METHODS',
    'SPECTRA',
    'SPREADINGS',
    'STRING',
]
