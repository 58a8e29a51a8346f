"""Run the thesis experiments: one into its run directory, or all of them in parallel.

A run directory holds what ``ship-sim run`` writes (the writers of
:mod:`ship_sim.io.trajectory`, the summary of :mod:`ship_sim.io.summary`, the plots of
:mod:`ship_sim.io.plots`); the summary becomes the run's results row.  :func:`reproduce` runs
the experiments and writes the tables, the comparison figures and the report.
"""
from __future__ import annotations

import multiprocessing
import os
import time
from typing import Any, Callable, Optional, Sequence

import numpy as np
from scipy.spatial.transform import Rotation
import trimesh

from ship_sim.config import Config
from ship_sim.dynamics.equilibrium import find_equilibrium
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import ShipSimError
from ship_sim.experiments.thesis.claims import evaluate_claims
from ship_sim.experiments.thesis.figures import comparison_figures
from ship_sim.experiments.thesis.registry import (CARGO_DROP, Experiment, experiment_config,
                                                  EXPERIMENTS, FRAMES, RENDER_MESH, select,
                                                  SUBSTEPS)
from ship_sim.experiments.thesis.report import write_report, write_results
from ship_sim.hull.loading import load_hull
from ship_sim.io.plots import PlotWriter
from ship_sim.io.summary import SummaryWriter, write_summary
from ship_sim.io.trajectory import ParamsYamlWriter, TrajectoryCsvWriter

DAMPED_REST = 1e-3  # m/s and rad/s: the §3.5 method-2 run counts as at rest below these


def write_render_mesh(out_root: str) -> str:
    """builtin:cargo's render mesh as a PLY file (to simulate on it, thesis figs 2.2/2.3)."""
    path = os.path.join(out_root, RENDER_MESH)
    hull = load_hull(Config({'ship.mesh': 'builtin:cargo'}))
    trimesh.Trimesh(hull.render_vertices, hull.render_faces, process=False).export(path)
    return path


def _start_pose(exp: Experiment, config: Config) -> tuple[Config, dict]:
    """Apply the experiment's start rule; return the config and what was found."""
    if exp.start == 'config':
        return config, {}
    calm = config.replace({'ship.start_at_equilibrium': False})
    rest = find_equilibrium(calm)
    above = list(rest.position)
    above[2] += CARGO_DROP
    euler = Rotation.from_quat(rest.orientation).as_euler('xyz')
    start = calm.replace({'ship.initial_position': above,
                          'ship.initial_orientation': list(euler)})
    info = {'rest_z': float(rest.position[2]), 'start_z': float(above[2])}
    if exp.start == 'above_equilibrium':
        return start, info
    began = time.perf_counter()
    # method 2 stops at an approximate rest (thesis §3.5): below 1 mm/s and 1 mrad/s
    options = {'tolerance': DAMPED_REST} if exp.start == 'damping' else {}
    found = find_equilibrium(start, method=exp.start, **options)
    info['method_seconds'] = time.perf_counter() - began
    euler = Rotation.from_quat(found.orientation).as_euler('xyz')
    info.update({'found_z': float(found.position[2]),
                 'found_error': float(found.position[2] - rest.position[2])})
    return start.replace({'ship.initial_position': list(found.position),
                          'ship.initial_orientation': list(euler)}), info


def run_experiment(exp: Experiment, out_root: str, frames: int = FRAMES,
                   substeps: int = SUBSTEPS, extra: Sequence[str] = (),
                   plots: bool = True) -> dict[str, Any]:
    """Simulate one experiment into ``out_root/NAME``; return its results row."""
    began = time.perf_counter()
    frames = max(1, int(round(frames * exp.frames_scale)))
    out_dir = os.path.join(out_root, exp.name)
    os.makedirs(out_dir, exist_ok=True)
    config = experiment_config(exp, substeps, extra, out_root)
    config, start_info = _start_pose(exp, config)
    sim = Simulation(config)
    summary_writer = SummaryWriter()
    writers: list[Any] = [TrajectoryCsvWriter(), ParamsYamlWriter(), summary_writer]
    if plots:
        writers.append(PlotWriter(title=exp.name))
    for writer in writers:
        writer.open(out_dir, sim)
    error = ''
    simulated = 0
    try:
        state = sim.state
        for writer in writers:
            writer.write(state)
        stepping = time.perf_counter()
        for _ in range(frames):
            state = sim.step(1)
            simulated += 1
            if not np.all(np.isfinite(state.position)):
                raise ShipSimError(f'non-finite state at frame {state.frame}')
            for writer in writers:
                writer.write(state)
        step_seconds = time.perf_counter() - stepping
    except ShipSimError as problem:
        error = str(problem)
        step_seconds = time.perf_counter() - began
    finally:
        for writer in writers:
            writer.close()
    summary = summary_writer.summary or {}
    summary['experiment'] = {'name': exp.name, 'group': exp.group, 'files': list(exp.files),
                             'start': exp.start, 'note': exp.note, **start_info}
    write_summary(summary, os.path.join(out_dir, 'summary.json'))
    row = flatten_summary(summary)
    row.update({'name': exp.name, 'group': exp.group, 'hull': exp.hull, 'sea': exp.sea,
                'damping': exp.damping, 'frames_simulated': simulated, 'substeps': substeps,
                'seconds': round(time.perf_counter() - began, 2),
                'ms_per_frame': round(1e3 * step_seconds / max(simulated, 1), 2),
                'error': error})
    row.update(start_info)
    return row


def flatten_summary(summary: dict[str, Any], prefix: str = '') -> dict[str, Any]:
    """Nested summary -> flat ``heave_amplitude``-style keys (quarters as _early/_late)."""
    flat: dict[str, Any] = {}
    for key, value in summary.items():
        name = f'{prefix}{key}'
        if key == 'experiment':
            continue
        if isinstance(value, dict):
            flat.update(flatten_summary(value, name + '_'))
        elif isinstance(value, list) and len(value) == 2:
            flat[f'{name}_early'], flat[f'{name}_late'] = value
        else:
            flat[name] = value
    return flat


def _run_job(job: tuple) -> dict[str, Any]:
    exp, out_root, frames, substeps, extra, plots = job
    try:
        return run_experiment(exp, out_root, frames, substeps, extra, plots)
    except Exception as error:  # noqa: BLE001 - one failed run must not lose the others
        return {'name': exp.name, 'group': exp.group, 'hull': exp.hull, 'sea': exp.sea,
                'damping': exp.damping, 'error': f'{type(error).__name__}: {error}'}


def run_all(out_root: str, frames: int = FRAMES, substeps: int = SUBSTEPS, jobs: int = 2,
            only: Sequence[str] = (), extra: Sequence[str] = (), plots: bool = True,
            progress: Optional[Callable[[dict], None]] = None) -> list[dict[str, Any]]:
    """Run the experiments (all, or those whose name contains one of ``only``)."""
    chosen = select(only)
    os.makedirs(out_root, exist_ok=True)
    if any(e.render_as_proxy for e in chosen):
        write_render_mesh(out_root)
    # longest first (cargo, then storms) so two workers finish together
    chosen.sort(key=lambda e: (e.hull != 'cargo', e.sea != 'storm'))
    jobs_list = [(e, out_root, frames, substeps, tuple(extra), plots) for e in chosen]
    rows: list[dict[str, Any]] = []
    if jobs <= 1:
        for job in jobs_list:
            rows.append(_run_job(job))
            if progress:
                progress(rows[-1])
    else:
        context = multiprocessing.get_context('spawn')
        with context.Pool(jobs) as pool:
            for row in pool.imap_unordered(_run_job, jobs_list):
                rows.append(row)
                if progress:
                    progress(row)
    order = {e.name: i for i, e in enumerate(EXPERIMENTS)}
    rows.sort(key=lambda r: order[r['name']])
    return rows


def reproduce(out_root: str, frames: int = FRAMES, substeps: int = SUBSTEPS, jobs: int = 2,
              only: Sequence[str] = (), extra: Sequence[str] = (), plots: bool = True,
              progress: Optional[Callable[[dict], None]] = None) -> dict[str, Any]:
    """Run everything and write the tables, figures and report; return paths and verdicts."""
    rows = run_all(out_root, frames, substeps, jobs, only, extra, plots, progress)
    csv_path, md_path = write_results(rows, out_root)
    figures = comparison_figures(rows, out_root) if plots else []
    report = write_report(rows, out_root, figures)
    return {'rows': rows, 'results_csv': csv_path, 'results_md': md_path, 'report': report,
            'figures': figures, 'claims': evaluate_claims(rows)}
