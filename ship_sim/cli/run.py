"""``ship-sim run``: simulate N frames offline and write the run directory.

Always written: ``DIR/trajectory.csv`` (one row per frame including frame 0, the format of
:mod:`ship_sim.io.trajectory`) and ``DIR/params.yaml`` (the full configuration as a ROS 2
parameters file).  Output writers are objects with ``open(out_dir, sim)``, ``write(state)`` and
``close()``; :data:`WRITERS` lists their classes (constructed as ``cls(args)``; a class may add
its own command-line options with a ``add_arguments(parser)`` classmethod and decline to
run by returning False from ``enabled(args)``), so further writers (bag, summary, plots) plug
in without touching the loop.

An existing DIR is reused: files of the same names are overwritten (a note says which); other
files in it are left alone.
"""
from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from tqdm import tqdm

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import InstabilityError, ParameterError, ShipSimError
from ship_sim.io.bag import BagWriter
from ship_sim.io.plots import PlotWriter
from ship_sim.io.rerun_log import RerunWriter
from ship_sim.io.summary import SummaryWriter
from ship_sim.io.trajectory import ParamsYamlWriter, TrajectoryCsvWriter
from ship_sim.vessel.manoeuvres import manoeuvre_driver

#: Writer classes, in order.  Append yours (offline outputs) here.
WRITERS: list[Any] = [TrajectoryCsvWriter, ParamsYamlWriter]
# Offline outputs: rosbag2 bag DIR/bag (--no-bag), summary.json, motion/forces/track PNGs
# (--no-plots).
WRITERS += [BagWriter, SummaryWriter, PlotWriter]
# A Rerun recording for its 3-D viewer (--rerun FILE; the viewer extra).
WRITERS += [RerunWriter]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--frames', type=int, default=200, metavar='N',
                        help='Frames to simulate after frame 0 (default 200).')
    parser.add_argument('--out', required=True, metavar='DIR',
                        help='Run directory (created; same-named files are overwritten).')
    parser.add_argument('--quiet', action='store_true',
                        help='No progress bar and no summary line.')
    for cls in WRITERS:
        if hasattr(cls, 'add_arguments'):
            cls.add_arguments(parser)


def _progress_enabled(args: argparse.Namespace) -> bool:
    return (not args.quiet and sys.stderr.isatty() and not os.environ.get('CI'))


def run(args: argparse.Namespace, config: Config) -> int:
    if args.frames < 0:
        raise ParameterError(f'--frames expects a number of frames >= 0, got {args.frames}.')
    out_dir = args.out
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise ShipSimError(f"--out '{out_dir}' exists and is not a directory.")
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as error:
        raise ShipSimError(f"--out '{out_dir}' cannot be created ({error.strerror}).") from None
    writers = [cls(args) for cls in WRITERS
               if not hasattr(cls, 'enabled') or cls.enabled(args)]
    existing = [w.filename for w in writers
                if getattr(w, 'filename', None)
                and os.path.exists(os.path.join(out_dir, w.filename))]
    if existing and not args.quiet:
        print(f"ship-sim run: note: overwriting {', '.join(existing)} in '{out_dir}'.",
              file=sys.stderr)
    sim = Simulation(config)
    if sim.hydrodynamics_note and not args.quiet:   # linear -> thesis, and why (one line)
        print(f'ship-sim run: note: {sim.hydrodynamics_note}', file=sys.stderr)
    driver = manoeuvre_driver(sim)   # manoeuvre.kind: the IMO turning circle or zig-zag
    opened = []
    try:
        for writer in writers:
            writer.open(out_dir, sim)
            opened.append(writer)
        for writer in opened:
            writer.write(sim.state)
        with tqdm(total=args.frames, unit='frame', disable=not _progress_enabled(args),
                  file=sys.stderr, dynamic_ncols=True) as bar:
            for _ in range(args.frames):
                if driver is not None:
                    driver.before_frame()
                try:
                    state = sim.step(1)
                except InstabilityError as error:  # sim is back at the last good frame
                    raise InstabilityError(
                        f'simulation unstable: {error}; stopped, and the files in '
                        f"'{out_dir}' keep frames 0 to {sim.frame} (the last good one)."
                    ) from None
                for writer in opened:
                    writer.write(state)
                bar.update(1)
    finally:
        for writer in reversed(opened):
            writer.close()
    if not args.quiet:
        print(f'ship-sim run: {args.frames} frames ({args.frames / sim.frame_rate:g} s) '
              f"written to '{out_dir}'.")
    return 0
