"""``ship-sim render RUN_DIR [--out preview.mp4|.gif|.png] [--frames A:B] [--camera ...]``."""
from __future__ import annotations

import argparse
import os

from ship_sim.config import Config
from ship_sim.io import render


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('run_dir', metavar='RUN_DIR', help='Directory written by ship-sim run.')
    parser.add_argument('--out', default='', metavar='FILE',
                        help='preview.mp4 (default, in RUN_DIR), .gif, or .png (one frame).')
    parser.add_argument('--frames', default='', metavar='A:B',
                        help='Frames A (inclusive) to B (exclusive); default all.')
    parser.add_argument('--camera', choices=render.CAMERAS, default='chase',
                        help='chase: follow the ship; fixed: frame the whole track.')
    parser.add_argument('--step', type=int, default=1, metavar='K',
                        help='Render every K-th frame (faster previews).')
    parser.add_argument('--fps', type=float, default=0.0,
                        help='Playback rate (default: the run frame rate / step).')


def run(args: argparse.Namespace, config: Config) -> int:
    out = args.out or os.path.join(args.run_dir, 'preview.mp4')
    path = render.render_run(args.run_dir, out, args.frames, args.camera, args.step,
                             args.fps or None)
    print(path)
    return 0
