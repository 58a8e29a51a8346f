"""``ship-sim export RUN_DIR --format usd|chan|csv|gltf --out PATH``: motion for DCC tools.

Conventions (axes, frames, rotation order) are in :mod:`ship_sim.io.export`.
"""
from __future__ import annotations

import argparse

from ship_sim.config import Config
from ship_sim.io import export

SUFFIX = {'usd': '.usda', 'chan': '.chan', 'csv': '_transforms.csv', 'gltf': '.glb'}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('run_dir', metavar='RUN_DIR', help='Directory written by ship-sim run.')
    parser.add_argument('--format', required=True, choices=export.FORMATS,
                        help='usd (.usd/.usda/.usdc), chan (Nuke/Houdini), csv (rotation '
                             'vectors), gltf (.glb/.gltf).')
    parser.add_argument('--out', default='', metavar='PATH',
                        help='Output file (default RUN_DIR/export.usda, .chan, '
                             '_transforms.csv or .glb).')
    parser.add_argument('--up', choices=('y', 'z'), default='',
                        help='Up axis: z = the simulation frame (ENU), y = Maya/Houdini/'
                             'glTF. Default: z for usd (stage upAxis Z) and csv, y for chan '
                             'and gltf.')
    parser.add_argument('--start-frame', type=int, default=1, metavar='N',
                        help='DCC frame number of trajectory frame 0 (default 1).')
    parser.add_argument('--ocean', type=int, default=0, metavar='CELLS',
                        help='USD only: add the animated ocean surface, a grid of CELLS x CELLS '
                             'quads over the track (e.g. 64; prefer a binary .usd/.usdc).')
    parser.add_argument('--ocean-margin', type=float, default=0.0, metavar='M',
                        help='Ocean grid margin around the track in m (default: hull length).')


def run(args: argparse.Namespace, config: Config) -> int:
    out = args.out or f'{args.run_dir.rstrip("/")}/export{SUFFIX[args.format]}'
    up = args.up or export.DEFAULT_UP[args.format]
    path = export.export_run(args.run_dir, args.format, out, up, args.start_frame,
                             args.ocean, args.ocean_margin)
    print(f'{path}: {export.describe(args.format, up)}')
    return 0
