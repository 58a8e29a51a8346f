"""``ship-sim record [TOPICS...] --out DIR [--duration S]``: live topics -> MCAP rosbag2 bag."""
from __future__ import annotations

import argparse
import sys

from ship_sim.config import Config


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('topics', nargs='*', metavar='TOPIC',
                        help='Topics to record (relative names resolve in the root namespace); '
                             'none = all but hidden topics, /rosout and /parameter_events.')
    parser.add_argument('--out', required=True, metavar='DIR',
                        help='Bag directory to create (must not exist).')
    parser.add_argument('--duration', type=float, default=0.0, metavar='S',
                        help='Stop after S seconds of wall time (default: until Ctrl-C).')
    parser.add_argument('--use-sim-time', action='store_true',
                        help='Log times from /clock (simulation time) instead of system time.')
    parser.add_argument('--quiet', action='store_true', help='No per-topic lines.')


def run(args: argparse.Namespace, config: Config) -> int:
    # ship_sim.ros.recorder imports rclpy: loaded only to record (ship-sim works without ROS)
    from ship_sim.ros.recorder import record

    def log(text: str) -> None:
        if not args.quiet:
            print(f'ship-sim record: {text}', file=sys.stderr, flush=True)
    counts = record(args.out, args.topics, args.duration, args.use_sim_time, log=log)
    total = sum(counts.values())
    print(f'{args.out}: {total} messages on {len(counts)} topics'
          + ''.join(f'\n  {topic}: {n}' for topic, n in sorted(counts.items())))
    return 0
