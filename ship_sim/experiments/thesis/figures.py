"""Comparison figures across the thesis runs, and publishing the results into the repository.

:func:`planned_figures` says which figures the finished runs allow (in the order report.md
lists them); :func:`comparison_figures` draws them from the run directories' trajectories;
:func:`publish` copies the tables, the report and the figures to ``docs/thesis``.
"""
from __future__ import annotations

from functools import partial
import os
import shutil
from typing import Any, Callable

import numpy as np

from ship_sim.experiments.thesis.registry import DAMPINGS, HULLS, SEAS
from ship_sim.geometry.rotation import euler_angles, tilt_angles
from ship_sim.io.plots import pyplot
from ship_sim.io.render import Renderer
from ship_sim.io.trajectory import load_run, load_trajectory, Trajectory

# Identical curves (a 12,000 t ship hardly feels kd = 10) must stay distinguishable.
STYLES = {'none': {'color': 'tab:blue', 'lw': 2.6, 'alpha': 0.55, 'ls': '-'},
          'pid': {'color': 'tab:orange', 'lw': 1.2, 'ls': '--'},
          'angular': {'color': 'tab:green', 'lw': 2.6, 'alpha': 0.55, 'ls': '-'},
          'both': {'color': 'tab:red', 'lw': 1.2, 'ls': ':'}}

EQUILIBRIUM_RUNS = ('equilibrium-offset', 'equilibrium-half-period', 'equilibrium-damping')
GEOMETRY_RUNS = ('geometry-render', 'geometry-proxy')
PAINTING_RUNS = ('cargo-mild-default-painting', 'cargo-mild-nose-heavy')
PREVIEW_RUNS = ('torus-storm-none', 'cargo-storm-none')   # a rendered frame of each
TRACK_RUNS = ('pid-animation', 'pid-animation-long')      # their track.png, copied

# draw(out_root, path) -> whether the figure was written
Draw = Callable[[str, str], bool]


def finished(rows: list[dict[str, Any]]) -> set[str]:
    """Names of the runs that finished without error."""
    return {r['name'] for r in rows if not r.get('error')}


def _load(out_root: str, name: str) -> Trajectory:
    return load_trajectory(os.path.join(out_root, name, 'trajectory.csv'))


def _has_grid_runs(done: set[str], hull: str) -> bool:
    return any(name.startswith(f'{hull}-') and name.split('-')[1] in SEAS for name in done)


def planned_figures(done: set[str]) -> list[tuple[str, Draw]]:
    """(file name, draw) of every comparison figure the finished runs ``done`` allow."""
    plan: list[tuple[str, Draw]] = [
        (f'{hull}_damping.png', partial(_draw_damping, hull=hull, done=done))
        for hull in HULLS if _has_grid_runs(done, hull)]
    for runs, filename, draw in ((EQUILIBRIUM_RUNS, 'equilibrium.png', _draw_equilibrium),
                                 (GEOMETRY_RUNS, 'geometry_force_torque.png', _draw_geometry),
                                 (PAINTING_RUNS, 'painting.png', _draw_painting)):
        if set(runs) <= done:
            plan.append((filename, draw))
    plan += [(f"{name.replace('-', '_')}_frame.png", partial(_draw_largest_tilt, name=name))
             for name in PREVIEW_RUNS if name in done]
    plan += [(f"{name.replace('-', '_')}_track.png", partial(_copy_track, name=name))
             for name in TRACK_RUNS if name in done]
    return plan


def figure_names(rows: list[dict[str, Any]]) -> list[str]:
    """The file names :func:`comparison_figures` writes for these rows (a track figure is
    left out only when its run directory has no track.png)."""
    return [filename for filename, _ in planned_figures(finished(rows))]


def comparison_figures(rows: list[dict[str, Any]], out_root: str) -> list[str]:
    """Heave and tilt of the four damping variants per hull and sea; PID; equilibrium."""
    paths = []
    for filename, draw in planned_figures(finished(rows)):
        path = os.path.join(out_root, filename)
        if draw(out_root, path):
            paths.append(path)
    return paths


def _draw_damping(out_root: str, path: str, hull: str, done: set[str]) -> bool:
    """COM height and tilt of the hull's grid runs: one column per sea, a curve per damping."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
    for column, sea in enumerate(SEAS):
        for damping in DAMPINGS:
            name = f'{hull}-{sea}-{damping}'
            if name not in done:
                continue
            traj = _load(out_root, name)
            style = STYLES[damping]
            axes[0, column].plot(traj.time, traj.position[:, 2], label=damping, **style)
            axes[1, column].plot(traj.time, np.degrees(tilt_angles(traj.orientation)),
                                 label=damping, **style)
        axes[0, column].set_title(f'{hull}, {sea} sea')
        axes[1, column].set_xlabel('time (s)')
        for ax in axes[:, column]:
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel('COM height z (m)')
    axes[1, 0].set_ylabel('tilt (deg)')
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if handles:  # one legend above the panels, so it hides no curve
        fig.legend(handles, labels, loc='upper center', ncol=len(handles), fontsize=9,
                   title='damping', title_fontsize=9, frameon=False)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.92))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def _draw_runs(out_root: str, path: str, runs, value, ylabel: str, title: str) -> bool:
    """One curve ``value(trajectory)`` over time per run of ``runs``, labelled by run."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 4))
    for name in runs:
        traj = _load(out_root, name)
        ax.plot(traj.time, value(traj), lw=1.2, label=name)
    ax.set_xlabel('time (s)')
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def _draw_equilibrium(out_root: str, path: str) -> bool:
    """§3.5: COM height of the three starts."""
    return _draw_runs(out_root, path, EQUILIBRIUM_RUNS, lambda traj: traj.position[:, 2],
                      'COM height z (m)', '§3.5: cargo ship on flat water, undamped, three starts')


def _draw_geometry(out_root: str, path: str) -> bool:
    """Thesis figs 2.2/2.3: vertical force and torque on the render and the proxy mesh."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
    for column, name in enumerate(GEOMETRY_RUNS):
        traj = _load(out_root, name)
        axes[0, column].plot(traj.time, traj.force[:, 2] / 1e6, lw=1.0)
        axes[1, column].plot(traj.time, np.linalg.norm(traj.torque, axis=1) / 1e6, lw=1.0,
                             color='tab:red')
        axes[0, column].set_title(name.replace('geometry-', '') + ' geometry')
        axes[1, column].set_xlabel('time (s)')
        for ax in axes[:, column]:
            ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel('vertical force (MN)')
    axes[1, 0].set_ylabel('|torque| (MN m)')
    fig.suptitle('Figs 2.2/2.3: cargo ship on flat water, render mesh vs proxy mesh')
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def _draw_painting(out_root: str, path: str) -> bool:
    """§3.6: pitch of the default and the nose-heavy painting."""
    return _draw_runs(out_root, path, PAINTING_RUNS,
                      lambda traj: np.degrees(euler_angles(traj.orientation)[:, 1]),
                      'pitch (deg, > 0 bow down)', '§3.6: painting, cargo ship on mild waves')


def _draw_largest_tilt(out_root: str, path: str, name: str) -> bool:
    """A preview frame (:mod:`ship_sim.io.render`) of the run's most tilted moment."""
    import imageio.v3 as iio  # optional (the export extra), as for ship-sim render

    trajectory, config, hull = load_run(os.path.join(out_root, name))
    frame = int(np.argmax(tilt_angles(trajectory.orientation)))
    renderer = Renderer(trajectory, config, hull, 'chase')
    try:
        iio.imwrite(path, renderer.frame(frame))
    finally:
        renderer.close()
    return True


def _copy_track(out_root: str, path: str, name: str) -> bool:
    """The run's own track.png (PID target path and lag), when its plots were written."""
    source = os.path.join(out_root, name, 'track.png')
    if not os.path.exists(source):
        return False
    shutil.copyfile(source, path)
    return True


def publish(result: dict[str, Any], target: str) -> list[str]:
    """Copy the tables, the report and the comparison figures (not the run directories) to
    ``target`` (``docs/thesis`` in the repository)."""
    os.makedirs(target, exist_ok=True)
    copied = []
    for path in [result['results_csv'], result['results_md'], result['report'],
                 *result['figures']]:
        destination = os.path.join(target, os.path.basename(path))
        shutil.copyfile(path, destination)
        copied.append(destination)
    return copied
