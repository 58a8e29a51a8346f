"""``ship-sim thesis --out DIR [--frames N] [--jobs 2]``: reproduce the thesis' chapter 3."""
from __future__ import annotations

import argparse
import os
import sys
import time

from ship_sim.config import Config
from ship_sim.errors import ShipSimError
from ship_sim.experiments.thesis import figures, registry, runner


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--out', required=True, metavar='DIR',
                        help='Output directory (one run directory per experiment, results.csv, '
                             'results.md, report.md, figures).')
    parser.add_argument('--frames', type=int, default=registry.FRAMES, metavar='N',
                        help=f'Frames per run (default {registry.FRAMES}, the thesis).')
    parser.add_argument('--substeps', type=int, default=registry.SUBSTEPS, metavar='S',
                        help=f'Solver sub-steps per frame (default {registry.SUBSTEPS}).')
    parser.add_argument('--jobs', type=int, default=min(2, os.cpu_count() or 1), metavar='J',
                        help='Runs in parallel (default 2: both cores).')
    parser.add_argument('--only', nargs='+', default=[], metavar='NAME',
                        help='Run only experiments whose name contains one of these '
                             '(e.g. torus-flat pid-animation).')
    parser.add_argument('--no-plots', action='store_true', help='Skip the PNG plots.')
    parser.add_argument('--publish', default='', metavar='DIR',
                        help='Also copy results.csv/.md, report.md and the comparison figures '
                             'to DIR (the repository keeps them in docs/thesis).')
    parser.add_argument('--quiet', action='store_true', help='No progress lines.')


def run(args: argparse.Namespace, config: Config) -> int:
    if args.frames < 1:
        raise ShipSimError(f'--frames expects a positive number of frames, got {args.frames}.')
    if args.substeps < 1:
        raise ShipSimError(f'--substeps expects a positive integer, got {args.substeps}.')
    if args.jobs < 1:
        raise ShipSimError(f'--jobs expects a positive integer, got {args.jobs}.')
    began = time.perf_counter()
    done = []

    def progress(row: dict) -> None:
        done.append(row)
        if not args.quiet:
            status = f"error: {row['error']}" if row.get('error') else (
                f"{row.get('seconds', 0):.1f} s, {row.get('ms_per_frame', 0):.1f} ms/frame")
            print(f"[{len(done):2d}/{total}] {row['name']}: {status}", flush=True)

    total = len(registry.select(args.only))
    result = runner.reproduce(args.out, args.frames, args.substeps, args.jobs, args.only,
                              args.assignments, not args.no_plots, progress)
    if args.publish:
        figures.publish(result, args.publish)
    verdicts = [v for _, v, _ in result['claims']]
    print(f"{result['report']}: {verdicts.count(True)} claims hold, {verdicts.count(False)} "
          f'do not, {verdicts.count(None)} not measured '
          f'({time.perf_counter() - began:.0f} s)')
    failed = [r['name'] for r in result['rows'] if r.get('error')]
    if failed:
        print(f"runs that failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
