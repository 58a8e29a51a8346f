"""PNG plots of a run (matplotlib, Agg backend: no display needed).

- ``motion.png``: heave (m), roll and pitch (deg) over time;
- ``forces.png``: total hydrostatic force and torque over time (the thesis' figures 2.2, 2.3),
  with the weight M g for reference;
- ``track.png``: top view of the centre-of-mass track, with the PID target path when a
  position target acts.
"""
from __future__ import annotations

import argparse
import os
from typing import Any, Optional

import numpy as np

from ship_sim.geometry.rotation import euler_angles
from ship_sim.io.summary import target_path
from ship_sim.io.trajectory import state_row, Trajectory

DPI = 110


def pyplot():
    """matplotlib.pyplot on the Agg backend (imported on first use: it takes ~0.5 s)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _title(fig: Any, title: str) -> None:
    if title:
        fig.suptitle(title, fontsize=11)


def plot_motion(trajectory: Trajectory, path: str, title: str = '') -> str:
    """Heave, roll and pitch over time."""
    plt = pyplot()
    angles = np.degrees(np.unwrap(euler_angles(trajectory.orientation), axis=0))
    fig, axes = plt.subplots(3, 1, figsize=(8, 6.5), sharex=True)
    series = ((trajectory.position[:, 2], 'heave z (m)', 'tab:blue'),
              (angles[:, 0], 'roll (deg)', 'tab:orange'),
              (angles[:, 1], 'pitch (deg)', 'tab:green'))
    for ax, (values, label, color) in zip(axes, series):
        ax.plot(trajectory.time, values, color=color, lw=1.2)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel('time (s)')
    _title(fig, title or 'Centre-of-mass heave, roll and pitch')
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_forces(trajectory: Trajectory, path: str, weight: Optional[float] = None,
                title: str = '') -> str:
    """Total hydrostatic force and torque (world components) over time (thesis 2.2, 2.3)."""
    plt = pyplot()
    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    t = trajectory.time
    top.plot(t, trajectory.force[:, 2] / 1e3, color='tab:blue', lw=1.1, label='Fz (up)')
    if weight:
        top.axhline(weight / 1e3, color='k', ls='--', lw=0.9, label='weight M g')
    for i, (name, color) in enumerate(zip('xy', ('tab:red', 'tab:green'))):
        middle.plot(t, trajectory.force[:, i] / 1e3, color=color, lw=1.1, label=f'F{name}')
    for i, (name, color) in enumerate(zip('xyz', ('tab:red', 'tab:green', 'tab:blue'))):
        bottom.plot(t, trajectory.torque[:, i] / 1e3, color=color, lw=1.1, label=f'tau {name}')
    top.set_ylabel('vertical force (kN)')
    middle.set_ylabel('horizontal force (kN)')
    bottom.set_ylabel('torque about COM (kN m)')
    bottom.set_xlabel('time (s)')
    for ax in (top, middle, bottom):
        ax.grid(alpha=0.3)
        ax.legend(loc='upper right', fontsize=8, ncol=3)
    _title(fig, title or 'Total hydrostatic force and torque')
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_track(trajectory: Trajectory, path: str, target: Optional[np.ndarray] = None,
               title: str = '') -> str:
    """Top view (x east, y north) of the centre-of-mass track and the PID target path.

    With a moving target a second panel shows the position along the target's direction of
    motion against time, ship and target, so lag and overshoot read directly.
    """
    plt = pyplot()
    moving = target is not None and np.ptp(target[:, :2], axis=0).max() > 0
    if moving:
        fig, (ax, along) = plt.subplots(2, 1, figsize=(8, 8),
                                        gridspec_kw={'height_ratios': [1.2, 1]})
    else:
        fig, ax = plt.subplots(figsize=(7, 6))
    x, y = trajectory.position[:, 0], trajectory.position[:, 1]
    points = ax.scatter(x, y, c=trajectory.time, s=6, cmap='viridis', zorder=3)
    ax.plot(x, y, color='tab:blue', lw=0.6, alpha=0.6, label='centre of mass')
    ax.plot(x[0], y[0], 'o', color='tab:green', label='start', zorder=4)
    ax.plot(x[-1], y[-1], 's', color='tab:red', label='end', zorder=4)
    if target is not None:
        if moving:
            ax.plot(target[:, 0], target[:, 1], color='k', ls='--', lw=1.0, label='PID target',
                    zorder=5)
        # a fixed target is only its point: the legend shows the cross then
        ax.plot(target[-1, 0], target[-1, 1], 'x', color='k', zorder=5,
                label=None if moving else 'PID target')
    fig.colorbar(points, ax=ax, label='time (s)')
    xs = np.concatenate([x, target[:, 0]]) if target is not None else x
    ys = np.concatenate([y, target[:, 1]]) if target is not None else y
    span_x, span_y = max(np.ptp(xs), 1e-6), max(np.ptp(ys), 1e-6)
    if max(span_x, span_y) < 0.5:  # keep tiny drifts readable: a 1 m window
        cx, cy = 0.5 * (xs.min() + xs.max()), 0.5 * (ys.min() + ys.max())
        ax.set_xlim(cx - 0.5, cx + 0.5)
        ax.set_ylim(cy - 0.5, cy + 0.5)
        ax.set_aspect('equal')
    elif max(span_x, span_y) / min(span_x, span_y) < 8:
        ax.set_aspect('equal', adjustable='datalim')
    ax.set_xlabel('x east (m)')
    ax.set_ylabel('y north (m)')
    ax.grid(alpha=0.3)
    ax.legend(loc='best', fontsize=8)
    ax.set_title('top view', fontsize=9)
    if moving:
        direction = target[-1, :2] - target[0, :2]
        direction = direction / np.linalg.norm(direction)
        along.plot(trajectory.time, trajectory.position[:, :2] @ direction, color='tab:blue',
                   lw=1.3, label='centre of mass')
        along.plot(trajectory.time, target[:, :2] @ direction, color='k', ls='--', lw=1.0,
                   label='PID target')
        along.set_xlabel('time (s)')
        along.set_ylabel('position along the target path (m)')
        along.grid(alpha=0.3)
        along.legend(loc='best', fontsize=8)
    _title(fig, title or 'Track')
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def plot_all(trajectory: Trajectory, out_dir: str, hull: Any = None, config: Any = None,
             title: str = '') -> list[str]:
    """Write motion.png, forces.png and track.png into ``out_dir``; return the paths."""
    weight = None
    if hull is not None:
        gravity = float(config['gravity']) if config is not None else 9.8
        weight = float(hull.total_mass) * gravity
    target = target_path(config, trajectory.time) if config is not None else None
    return [
        plot_motion(trajectory, os.path.join(out_dir, 'motion.png'), title),
        plot_forces(trajectory, os.path.join(out_dir, 'forces.png'), weight, title),
        plot_track(trajectory, os.path.join(out_dir, 'track.png'), target, title),
    ]


class PlotWriter:
    """Run writer (``open(out_dir, sim)``, ``write(state)``, ``close()``) for the PNGs."""

    filename = 'motion.png'

    def __init__(self, args: Optional[argparse.Namespace] = None, title: str = '') -> None:
        self.title = title
        self._rows: list[list[float]] = []
        self.paths: list[str] = []

    @classmethod
    def add_arguments(cls, parser: argparse.ArgumentParser) -> None:
        parser.add_argument('--no-plots', action='store_true',
                            help='Do not write motion.png, forces.png and track.png.')

    @classmethod
    def enabled(cls, args: argparse.Namespace) -> bool:
        return not getattr(args, 'no_plots', False)

    def open(self, out_dir: str, sim: Any) -> None:
        self._dir, self._sim, self._rows = out_dir, sim, []

    def write(self, state: Any) -> None:
        self._rows.append(state_row(state))

    def close(self) -> None:
        if len(self._rows) < 2:
            return
        trajectory = Trajectory.from_array(np.array(self._rows))
        self.paths = plot_all(trajectory, self._dir, self._sim.hull, self._sim.config,
                              self.title)
