#!/usr/bin/env python3
"""Screenshot a ship_sim Rerun recording in Rerun's own viewer, headless (docs/viewer.md).

    python tools/rerun_screenshot.py RUN.rrd OUT.png [--time SECONDS]

Spawns ``rerun --headless`` (it renders offscreen with wgpu: a GPU, or Mesa's llvmpipe
software Vulkan from Debian's ``mesa-vulkan-drivers``), opens the recording in its default
layout, moves the time cursor to ``--time`` and saves a screenshot through ``rerun.Viewer``.
"""
from __future__ import annotations

import argparse
import pathlib
import sys
import time

import rerun as rr


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('recording')
    parser.add_argument('png')
    parser.add_argument('--time', type=float, default=None, help='sim_time to show (s).')
    parser.add_argument('--port', type=int, default=9877)
    parser.add_argument('--window-size', default='1280x720')
    args = parser.parse_args()
    beside = pathlib.Path(sys.executable).with_name('rerun')   # the venv's viewer
    viewer = rr.Viewer.spawn(headless=True, port=args.port, hide_welcome_screen=True,
                             executable_path=str(beside) if beside.exists() else None,
                             extra_args=['--window-size', args.window_size])
    try:
        viewer.open(args.recording)
        deadline = time.monotonic() + 600.0
        while viewer.get_state().loading and time.monotonic() < deadline:
            time.sleep(1.0)
        if args.time is not None:
            viewer.set_time('sim_time', duration=args.time, play_state='paused')
        time.sleep(5.0)                      # let the software rasterizer draw a few frames
        viewer.save_screenshot(args.png)
    finally:
        viewer.quit()
    print(f'{args.png} written.')
    return 0


if __name__ == '__main__':
    sys.exit(main())
