"""The ``ship-sim`` command line: one subcommand per module of :mod:`ship_sim.cli`.

Every subcommand takes ``--params-file FILE`` (repeatable, ROS 2 parameters YAML) and
``--set KEY=VALUE`` (repeatable, VALUE parsed as YAML).  User errors print one sentence and
exit with status 2; they never print a traceback.

A subcommand module (``ship_sim/cli/NAME.py``) defines ``add_arguments(parser)`` and
``run(args, config) -> int`` and imports what its run needs at its top (numba, trimesh,
matplotlib, ... take seconds to import).  So :func:`main` imports only the module of the
subcommand it was given: ``ship-sim --help`` imports none, ``ship-sim run ...`` only
``ship_sim.cli.run``.  :func:`build_parser` without arguments imports them all, for the full
parser (the documentation of every option).
"""
from __future__ import annotations

import argparse
import importlib
import sys
from types import ModuleType
from typing import Iterable, Optional, Sequence

from ship_sim.config import Config
from ship_sim.errors import ShipSimError

# subcommand (= module ship_sim.cli.NAME) -> its one-line help
COMMANDS = {
    'ocean': 'Evaluate the FFT ocean: spectrum statistics, a height grid.',
    'hydrostatics': 'Calm-water equilibrium and hydrostatic report of the configured hull.',
    'manoeuvring': "The vessel's resistance, wind and actuator coefficients from the mesh.",
    'run': 'Simulate frames offline and write trajectory, bag, summary and plots.',
    'bench': 'Measure ocean, solver and node speed side by side.',
    'render': 'Render a preview (MP4/GIF/PNG) of a run directory.',
    'export': 'Export a run as USD, Houdini/Nuke .chan, CSV or glTF.',
    'thesis': "Reproduce the thesis' chapter 3 experiments.",
    'record': 'Record live ROS 2 topics to an MCAP bag (for installs without rosbag2).',
    'seakeeping': 'Hydrodynamic database (Capytaine) and frequency-domain report of the hull.',
}


def build_parser(commands: Optional[Iterable[str]] = None) -> argparse.ArgumentParser:
    """The ``ship-sim`` parser with every subcommand's options, or (``commands``) only those
    of the subcommands named; the others are listed with their help line only."""
    detailed = set(COMMANDS if commands is None else commands)
    parser = argparse.ArgumentParser(
        prog='ship-sim', description='Ships on an FFT ocean: offline runs, reports, exports.')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)
    for name, help_text in COMMANDS.items():
        command = sub.add_parser(name, help=help_text, description=help_text)
        command.add_argument('--params-file', action='append', default=[], metavar='FILE',
                             help='ROS 2 parameters YAML file (repeatable, later wins).')
        command.add_argument('--set', action='append', default=[], metavar='KEY=VALUE',
                             dest='assignments',
                             help='Override one parameter, VALUE as YAML (repeatable).')
        command.add_argument('--node-name', default='/ship_sim', metavar='FQN',
                             help='Node whose sections of the params files apply '
                                  '(default /ship_sim).')
        module = _command_module(name, required=False) if name in detailed else None
        if module is not None:
            module.add_arguments(command)
    return parser


def _command_module(name: str, required: bool = True) -> Optional[ModuleType]:
    try:
        return importlib.import_module(f'ship_sim.cli.{name}')
    except ModuleNotFoundError as error:
        if required or error.name != f'ship_sim.cli.{name}':
            raise
        return None


def main(argv: Optional[Sequence[str]] = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    # ship-sim has no options of its own but --help: the subcommand is the first word
    requested = [argv[0]] if argv and argv[0] in COMMANDS else []
    args = build_parser(requested).parse_args(argv)
    try:
        config = Config.load(args.params_file, args.assignments, node_fqn=args.node_name)
        module = _command_module(args.command, required=False)
        if module is None:
            raise ShipSimError(f"subcommand '{args.command}' is not available in this build.")
        return int(module.run(args, config) or 0)
    except ShipSimError as error:
        print(f'ship-sim {args.command}: error: {error}', file=sys.stderr)
        return 2
    except MemoryError:  # e.g. ocean.grid_size 4096 on a small machine
        print(f'ship-sim {args.command}: error: out of memory; lower ocean.grid_size (or the '
              'mesh size / frame count) and try again.', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f'ship-sim {args.command}: interrupted.', file=sys.stderr)
        return 130


if __name__ == '__main__':
    sys.exit(main())
