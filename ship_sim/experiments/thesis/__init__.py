"""The thesis' chapter 3 experiments in one command (``ship-sim thesis``).

Runs (every scenario from the ``config/*.yaml`` files, layered in order, plus the overrides
listed in :data:`EXPERIMENTS` and the report):

- the grid (§3.2, §3.3): ``builtin:torus`` and ``builtin:cargo`` x flat, mild, storm seas x
  four damping variants (none; PID velocity damping kappa_d = 10; angular 0.001; both);
- the PID animation (§3.4, plus a 120 s continuation), the art-directed storm (§3.7), the
  nose-heavy painting against the default one (§3.6), the two equilibrium methods (§3.5)
  against a start 1 m above rest, and the cargo ship simulated on its coarse render mesh
  against its even proxy mesh (§2.6, figs 2.2/2.3).

The thesis starts its cargo ship "too high above the water" in §3.3 (§3.5 says so); the
grid's cargo runs therefore start :data:`CARGO_DROP` above the calm-water equilibrium
(``cargo.yaml`` alone would start it at rest).  The torus starts half submerged (torus.yaml).

Outputs in ``--out DIR``: one run directory per experiment (trajectory.csv, params.yaml,
summary.json, plots), ``results.csv`` and ``results.md`` (one row per run), comparison plots,
and ``report.md`` setting every qualitative claim of the thesis beside the measured numbers,
with a verdict computed from them (:data:`CLAIMS`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import json
import math
import multiprocessing
import os
import time
from typing import Any, Callable, Optional, Sequence

import numpy as np

from ship_sim.config import Config
from ship_sim.errors import ShipSimError
from ship_sim.io.plots import PlotWriter
from ship_sim.io.summary import SummaryWriter, write_summary

FRAMES = 500        # thesis §3.1: 500 frames at 20 fps
SUBSTEPS = 100      # thesis §3.1: 100 solver sub-steps per frame
CARGO_DROP = 1.0    # m above the calm-water equilibrium where the grid's cargo runs start
DAMPED_REST = 1e-3  # m/s and rad/s: the §3.5 method-2 run counts as at rest below these

HULLS = {'torus': 'torus.yaml', 'cargo': 'cargo.yaml'}
SEAS = {'flat': 'sea_flat.yaml', 'mild': 'sea_mild.yaml', 'storm': 'sea_storm.yaml'}
DAMPINGS = {'none': 'damping_none.yaml', 'pid': 'damping_pid.yaml',
            'angular': 'damping_angular.yaml', 'both': 'damping_both.yaml'}


@dataclass(frozen=True)
class Experiment:
    """One run: params files (config/), overrides, and how to choose the start."""

    name: str
    group: str
    files: tuple[str, ...]
    overrides: dict = field(default_factory=dict)
    hull: str = ''
    sea: str = ''
    damping: str = ''
    start: str = 'config'   # 'config' | 'above_equilibrium' | 'half_period' | 'damping'
    note: str = ''
    frames_scale: float = 1.0  # run this many times the --frames (longer experiments)
    render_as_proxy: bool = False  # simulate on builtin:cargo's render mesh (thesis figs 2.2/2.3)


def _grid() -> list[Experiment]:
    runs = []
    for hull, hull_file in HULLS.items():
        for sea, sea_file in SEAS.items():
            for damping, damping_file in DAMPINGS.items():
                runs.append(Experiment(
                    f'{hull}-{sea}-{damping}', 'grid', (hull_file, sea_file, damping_file),
                    hull=hull, sea=sea, damping=damping,
                    start='above_equilibrium' if hull == 'cargo' else 'config'))
    return runs


EXPERIMENTS: tuple[Experiment, ...] = tuple(_grid()) + (
    Experiment('pid-animation', 'pid', ('cargo.yaml', 'sea_mild.yaml', 'pid_animation.yaml'),
               hull='cargo', sea='mild', damping='pid animation',
               note='§3.4: kp 100, ki 200, kd 150; target x -200 -> +200 m over 500 frames, '
                    'z 3.0 m'),
    Experiment('pid-animation-long', 'pid',
               ('cargo.yaml', 'sea_mild.yaml', 'pid_animation.yaml'), hull='cargo', sea='mild',
               damping='pid animation', frames_scale=4.8,
               note='§3.4 continued: the same run for 120 s (the target rests at +200 m '
                    'after 25 s): does the lag turn into overshoot?'),
    Experiment('art-storm', 'art', ('cargo.yaml', 'sea_storm.yaml', 'art_storm.yaml'),
               hull='cargo', sea='storm', damping='art (kd 1000, angular 0.0001, rho 900)',
               start='above_equilibrium', note='§3.7, compared with cargo-storm-none'),
    Experiment('cargo-mild-default-painting', 'painting',
               ('cargo.yaml', 'sea_mild.yaml', 'damping_none.yaml'), hull='cargo', sea='mild',
               damping='none', note='§3.6: default painting, started at rest'),
    Experiment('cargo-mild-nose-heavy', 'painting',
               ('cargo.yaml', 'cargo_nose_heavy.yaml', 'sea_mild.yaml', 'damping_none.yaml'),
               hull='cargo', sea='mild', damping='none',
               note='§3.6: nose-heavy painting, started at its own rest'),
    Experiment('geometry-proxy', 'geometry',
               ('cargo.yaml', 'sea_flat.yaml', 'damping_none.yaml'), hull='cargo', sea='flat',
               damping='none', start='above_equilibrium', overrides={'ship.weights': 'uniform'},
               note='§2.6, figs 2.2/2.3: the even proxy mesh, uniform mass'),
    Experiment('geometry-render', 'geometry',
               ('cargo.yaml', 'sea_flat.yaml', 'damping_none.yaml'), hull='cargo', sea='flat',
               damping='none', start='above_equilibrium', overrides={'ship.weights': 'uniform'},
               render_as_proxy=True,
               note='§2.6, figs 2.2/2.3: simulated on the coarse render mesh itself'),
    Experiment('equilibrium-offset', 'equilibrium',
               ('cargo.yaml', 'sea_flat.yaml', 'damping_none.yaml'), hull='cargo', sea='flat',
               damping='none', start='above_equilibrium',
               note=f'§3.5: started {CARGO_DROP:g} m above rest (the reference)'),
    Experiment('equilibrium-half-period', 'equilibrium',
               ('cargo.yaml', 'sea_flat.yaml', 'damping_none.yaml'), hull='cargo', sea='flat',
               damping='none', start='half_period',
               note='§3.5 method 1: start at the mean height over half a free bob'),
    Experiment('equilibrium-damping', 'equilibrium',
               ('cargo.yaml', 'sea_flat.yaml', 'damping_none.yaml'), hull='cargo', sea='flat',
               damping='none', start='damping',
               note='§3.5 method 2: start where heavy velocity + angular damping came to rest'),
)


def config_dir() -> str:
    """The package's ``config/`` directory (source tree, or share/ship_sim/config)."""
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.path.join(os.path.dirname(here), 'config')]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(os.path.join(get_package_share_directory('ship_sim'), 'config'))
    except Exception:  # noqa: BLE001 - no ament index outside a ROS install
        pass
    import sys
    candidates.append(os.path.join(sys.prefix, 'share', 'ship_sim', 'config'))
    for path in candidates:
        if os.path.isfile(os.path.join(path, 'torus.yaml')):
            return path
    raise ShipSimError('the ship_sim config/ directory (torus.yaml, ...) was not found.')


RENDER_MESH = 'cargo_render_mesh.ply'


def write_render_mesh(out_root: str) -> str:
    """builtin:cargo's render mesh as a PLY file (to simulate on it, thesis figs 2.2/2.3)."""
    import trimesh

    from ship_sim.hull.loading import load_hull
    path = os.path.join(out_root, RENDER_MESH)
    hull = load_hull(Config({'ship.mesh': 'builtin:cargo'}))
    trimesh.Trimesh(hull.render_vertices, hull.render_faces, process=False).export(path)
    return path


def experiment_config(exp: Experiment, substeps: int, extra: Sequence[str] = (),
                      out_root: str = '.') -> Config:
    """The experiment's Config: its params files in order, overrides, then ``extra``."""
    directory = config_dir()
    overrides = dict(exp.overrides)
    overrides['solver.substeps'] = substeps
    if exp.render_as_proxy:
        overrides['ship.mesh'] = os.path.abspath(os.path.join(out_root, RENDER_MESH))
        overrides['ship.render_mesh'] = ''
    return Config.load([os.path.join(directory, f) for f in exp.files], list(extra),
                       overrides=overrides)


def _start_pose(exp: Experiment, config: Config) -> tuple[Config, dict]:
    """Apply the experiment's start rule; return the config and what was found."""
    if exp.start == 'config':
        return config, {}
    from scipy.spatial.transform import Rotation

    from ship_sim.dynamics.equilibrium import find_equilibrium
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
    from ship_sim.dynamics.simulation import Simulation
    from ship_sim.io.trajectory import ParamsYamlWriter, TrajectoryCsvWriter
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
    row.update({k: v for k, v in start_info.items()})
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
    chosen = [e for e in EXPERIMENTS if not only or any(o in e.name for o in only)]
    if not chosen:
        raise ShipSimError(f"--only {' '.join(only)} matches no experiment.")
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


# --- tables ----------------------------------------------------------------------------------

TABLE = (  # (column, header, format)
    ('name', 'run', '{}'),
    ('heave_amplitude', 'heave amp (m)', '{:.3f}'),
    ('heave_period', 'heave T (s)', '{:.2f}'),
    ('roll_amplitude', 'roll amp (deg)', '{:.2f}'),
    ('roll_rms', 'roll rms (deg)', '{:.2f}'),
    ('pitch_amplitude', 'pitch amp (deg)', '{:.2f}'),
    ('pitch_rms', 'pitch rms (deg)', '{:.2f}'),
    ('pitch_mean', 'pitch mean (deg)', '{:.2f}'),
    ('drift', 'drift (m)', '{:.2f}'),
    ('max_horizontal_speed', 'max v_h (m/s)', '{:.2f}'),
    ('max_tilt', 'max tilt (deg)', '{:.1f}'),
    ('capsizes', 'capsizes', '{}'),
    ('mean_draft', 'mean draft (m)', '{:.3f}'),
    ('min_draft', 'min draft (m)', '{:.3f}'),
    ('energy_start', 'E start (J)', '{:.4g}'),
    ('energy_end', 'E end (J)', '{:.4g}'),
    ('ms_per_frame', 'ms/frame', '{:.1f}'),
)


def _cell(row: dict, column: str, fmt: str) -> str:
    value = row.get(column)
    if value is None or value == '':
        return '—'
    try:
        return fmt.format(value)
    except (TypeError, ValueError):
        return str(value)


def write_results(rows: list[dict[str, Any]], out_root: str) -> tuple[str, str]:
    """results.csv (every column) and results.md (the main columns)."""
    import csv
    columns: list[str] = []
    for row in rows:
        for key in row:
            if key not in columns:
                columns.append(key)
    csv_path = os.path.join(out_root, 'results.csv')
    with open(csv_path, 'w', newline='', encoding='utf-8') as stream:
        writer = csv.DictWriter(stream, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: _csv_value(row.get(k)) for k in columns})
    md_path = os.path.join(out_root, 'results.md')
    with open(md_path, 'w', encoding='utf-8') as stream:
        stream.write('# Thesis chapter 3 runs: summary statistics\n\n')
        stream.write(_settings_line(rows) + '\n\n')
        stream.write('| ' + ' | '.join(h for _, h, _ in TABLE) + ' |\n')
        stream.write('|' + '---|' * len(TABLE) + '\n')
        for row in rows:
            cells = [_cell(row, c, f) for c, _, f in TABLE]
            if row.get('error'):
                cells[0] += f' (error: {row["error"]})'
            stream.write('| ' + ' | '.join(cells) + ' |\n')
        stream.write('\nAmplitude = half the peak-to-peak range over the run; rms about the '
                     'mean; T = dominant period (FFT); roll/pitch are fixed-axis x-y-z Euler '
                     'angles (pitch > 0: bow down); drift = horizontal COM displacement; '
                     'capsizes = rises of the tilt through 90 deg; draft = keel depth below '
                     'the mean sea level; E = kinetic + gravitational energy relative to the '
                     'start height.\n')
    return csv_path, md_path


def _csv_value(value: Any) -> Any:
    if isinstance(value, float):
        return '' if not math.isfinite(value) else f'{value:.6g}'
    return '' if value is None else value


def _settings_line(rows: list[dict[str, Any]]) -> str:
    from collections import Counter
    frames = Counter(int(r['frames_simulated']) for r in rows if r.get('frames_simulated'))
    substeps = sorted({int(r['substeps']) for r in rows if r.get('substeps')})
    if not frames:
        return 'No run finished.'
    common = frames.most_common(1)[0][0]
    others = [f"{r['name']}: {int(r['frames_simulated'])}" for r in rows
              if r.get('frames_simulated') and int(r['frames_simulated']) != common]
    extra = f" ({', '.join(others)})" if others else ''
    return (f'Frames per run: {common}{extra} at 20 fps; solver sub-steps per frame: '
            f'{", ".join(map(str, substeps))}.')


# --- claims ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Claim:
    section: str
    text: str
    test: Callable[[dict], tuple[Optional[bool], str]]  # runs by name -> (verdict, measured)


def _get(runs: dict, name: str, key: str) -> float:
    value = runs.get(name, {}).get(key)
    if value is None or value == '':
        raise KeyError(f'{name}.{key}')
    return float(value)


def _ratio(a: float, b: float) -> float:
    return a / b if b else math.inf


def _c_bounces(runs):
    early = _get(runs, 'torus-flat-none', 'quarters_heave_amplitude_early')
    late = _get(runs, 'torus-flat-none', 'quarters_heave_amplitude_late')
    return late > 0.5 * early and early > 0.01, (
        f'heave amplitude first quarter {early:.3f} m, last quarter {late:.3f} m '
        f'(holds if the last is > 50 % of the first)')


def _c_rocks(runs):
    early = _get(runs, 'torus-flat-none', 'quarters_max_tilt_early')
    late = _get(runs, 'torus-flat-none', 'quarters_max_tilt_late')
    return late > max(5.0, 2 * early), (
        f'max tilt first quarter {early:.2f} deg, last quarter {late:.2f} deg '
        f'(holds if the last exceeds 5 deg and twice the first)')


def _c_pid_no_rest(runs):
    early = _get(runs, 'torus-flat-pid', 'quarters_heave_amplitude_early')
    late = _get(runs, 'torus-flat-pid', 'quarters_heave_amplitude_late')
    return late > 0.1 * early, (
        f'torus-flat-pid heave amplitude first quarter {early:.3f} m, last {late:.3f} m '
        f'(holds if the last is > 10 % of the first: no rest within the run)')


def _c_angular_torus_flat(runs):
    tilt = _get(runs, 'torus-flat-angular', 'max_tilt')
    late = _get(runs, 'torus-flat-angular', 'quarters_heave_amplitude_late')
    return tilt < 2.0 and late > 0.01, (
        f'torus-flat-angular max tilt {tilt:.3f} deg, last-quarter heave amplitude '
        f'{late:.3f} m (holds if tilt < 2 deg while it still bounces > 1 cm)')


def _c_both_torus_flat(runs):
    tilt = _get(runs, 'torus-flat-both', 'max_tilt')
    both = _get(runs, 'torus-flat-both', 'quarters_heave_amplitude_late')
    angular = _get(runs, 'torus-flat-angular', 'quarters_heave_amplitude_late')
    return tilt < 5.0 and both < angular, (
        f'torus-flat-both max tilt {tilt:.3f} deg, last-quarter heave {both:.4f} m vs '
        f'{angular:.4f} m with angular damping alone (holds if tilt < 5 deg and the bounce '
        f'is lower)')


def _c_mild_drift(runs):
    mild = _get(runs, 'torus-mild-none', 'drift')
    flat = _get(runs, 'torus-flat-none', 'drift')
    return mild > max(0.05, 3 * flat), (
        f'drift {mild:.3f} m on mild waves vs {flat:.4f} m on flat water (holds if the mild '
        f'drift exceeds 5 cm and 3x the flat one)')


def _c_mild_coin(runs):
    tilt = _get(runs, 'torus-mild-none', 'max_tilt')
    return tilt > 45.0, (f'torus-mild-none max tilt {tilt:.1f} deg (holds if > 45 deg: it '
                         f'turns onto its side)')


def _c_mild_pid_drift(runs):
    pid = _get(runs, 'torus-mild-pid', 'drift')
    none = _get(runs, 'torus-mild-none', 'drift')
    return pid < none, f'drift with PID {pid:.3f} m vs {none:.3f} m without (holds if less)'


def _c_storm_fastest(runs):
    speeds = {n: _get(runs, n, 'max_horizontal_speed') for n in runs
              if n.startswith('torus-')}
    best = max(speeds, key=speeds.get)
    return best == 'torus-storm-none', (
        f'fastest torus run: {best} ({speeds[best]:.2f} m/s); torus-storm-none '
        f'{speeds.get("torus-storm-none", float("nan")):.2f} m/s')


def _c_storm_pid_slower(runs):
    pid = _get(runs, 'torus-storm-pid', 'drift')
    none = _get(runs, 'torus-storm-none', 'drift')
    return pid < none, f'drift with PID {pid:.2f} m vs {none:.2f} m without (holds if less)'


def _c_storm_angular_no_flip(runs):
    angular = _get(runs, 'torus-storm-angular', 'max_tilt')
    pid = _get(runs, 'torus-storm-pid', 'max_tilt')
    return angular < 90.0 and pid > angular, (
        f'max tilt with angular damping {angular:.1f} deg, with PID only {pid:.1f} deg '
        f'(holds if the angular run never passes 90 deg and tilts less)')


def _c_cargo_flat_rocks(runs):
    heave = _get(runs, 'cargo-flat-none', 'heave_amplitude')
    pitch = _get(runs, 'cargo-flat-none', 'pitch_amplitude')
    roll = _get(runs, 'cargo-flat-none', 'roll_amplitude')
    draft = _get(runs, 'cargo-flat-none', 'min_draft')
    return heave > 0.1 and max(pitch, roll) > 0.05 and draft > 0, (
        f'heave amplitude {heave:.3f} m, pitch {pitch:.3f} deg, roll {roll:.3f} deg, '
        f'minimum keel depth {draft:.2f} m (holds if it bobs > 10 cm, rocks > 0.05 deg and '
        f'the keel stays wet)')


def _c_cargo_pid_no_change(runs):
    lines, ok = [], True
    for sea in ('flat', 'mild'):
        pid = _get(runs, f'cargo-{sea}-pid', 'heave_amplitude')
        none = _get(runs, f'cargo-{sea}-none', 'heave_amplitude')
        change = abs(pid - none) / max(none, 1e-9)
        ok &= change < 0.05
        lines.append(f'{sea}: heave {pid:.4f} vs {none:.4f} m ({100 * change:.2f} %)')
    return ok, '; '.join(lines) + ' (holds if < 5 % change)'


def _c_cargo_angular_stops_rocking(runs):
    angular = _get(runs, 'cargo-flat-angular', 'pitch_rms') + _get(
        runs, 'cargo-flat-angular', 'roll_rms')
    none = (_get(runs, 'cargo-flat-none', 'pitch_rms')
            + _get(runs, 'cargo-flat-none', 'roll_rms'))
    heave_a = _get(runs, 'cargo-flat-angular', 'heave_amplitude')
    heave_n = _get(runs, 'cargo-flat-none', 'heave_amplitude')
    return angular < 0.1 * none and heave_a > 0.5 * heave_n, (
        f'roll + pitch rms {angular:.4f} deg with angular damping vs {none:.4f} deg without; '
        f'heave {heave_a:.3f} vs {heave_n:.3f} m (holds if rocking < 10 % while the heave '
        f'stays > 50 %)')


def _c_cargo_storm_upright(runs):
    tilt = _get(runs, 'cargo-storm-none', 'max_tilt')
    capsizes = _get(runs, 'cargo-storm-none', 'capsizes')
    return tilt < 30.0 and capsizes == 0, (
        f'cargo-storm-none max tilt {tilt:.2f} deg, capsizes {capsizes:.0f} (holds if it '
        f'stays upright: tilt < 30 deg)')


def _c_cargo_storm_pid(runs):
    heave_p = _get(runs, 'cargo-storm-pid', 'heave_rms')
    heave_n = _get(runs, 'cargo-storm-none', 'heave_rms')
    roll_p = _get(runs, 'cargo-storm-pid', 'roll_rms')
    roll_n = _get(runs, 'cargo-storm-none', 'roll_rms')
    return heave_p < 0.98 * heave_n and roll_p > 1.02 * roll_n, (
        f'heave rms {heave_p:.4f} vs {heave_n:.4f} m, roll rms {roll_p:.4f} vs {roll_n:.4f} '
        f'deg (holds if PID bobs > 2 % less and rocks > 2 % more)')


def _c_cargo_storm_angular(runs):
    rock = {v: _get(runs, f'cargo-storm-{v}', 'roll_rms') + _get(
        runs, f'cargo-storm-{v}', 'pitch_rms') for v in ('none', 'angular', 'both')}
    return rock['angular'] < 0.5 * rock['none'] and rock['both'] <= 1.01 * rock['angular'], (
        f"roll + pitch rms: none {rock['none']:.3f}, angular {rock['angular']:.3f}, both "
        f"{rock['both']:.3f} deg (holds if angular < 50 % of none and both <= angular)")


def _c_pid_lag(runs):
    lag = _get(runs, 'pid-animation', 'tracking_max_lag')
    return lag > 5.0, f'largest distance behind the target {lag:.1f} m (holds if > 5 m)'


def _c_pid_overshoot(runs):
    over = _get(runs, 'pid-animation', 'tracking_max_overshoot')
    lag_frame = _get(runs, 'pid-animation', 'tracking_lag_frame')
    over_frame = _get(runs, 'pid-animation', 'tracking_overshoot_frame')
    return over > 1.0 and over_frame > lag_frame, (
        f'largest distance ahead of the target {over:.2f} m at frame {over_frame:.0f} '
        f'(largest lag at frame {lag_frame:.0f}); holds if > 1 m after the lag')


def _c_pid_overshoot_long(runs):
    over = _get(runs, 'pid-animation-long', 'tracking_max_overshoot')
    lag = _get(runs, 'pid-animation-long', 'tracking_max_lag')
    lag_frame = _get(runs, 'pid-animation-long', 'tracking_lag_frame')
    over_frame = _get(runs, 'pid-animation-long', 'tracking_overshoot_frame')
    return over > 1.0 and over_frame > lag_frame, (
        f'over {_get(runs, "pid-animation-long", "duration"):.0f} s: largest lag {lag:.1f} m '
        f'at frame {lag_frame:.0f}, largest overshoot {over:.1f} m at frame {over_frame:.0f} '
        f'(holds if > 1 m after the lag)')


def _c_storm_angular_stays(runs):
    angular = _get(runs, 'torus-storm-angular', 'drift')
    none = _get(runs, 'torus-storm-none', 'drift')
    return angular < none, (f'torus drift on storm waves {angular:.2f} m with angular damping '
                            f'vs {none:.2f} m without (holds if less)')


def _c_cargo_mild_like_flat(runs):
    heave_m = _get(runs, 'cargo-mild-none', 'heave_amplitude')
    heave_f = _get(runs, 'cargo-flat-none', 'heave_amplitude')
    roll_m = _get(runs, 'cargo-mild-none', 'roll_rms')
    roll_f = _get(runs, 'cargo-flat-none', 'roll_rms')
    close = abs(heave_m - heave_f) < 0.1 * heave_f
    return close and roll_m > max(0.01, 2 * roll_f), (
        f'heave amplitude {heave_m:.3f} m mild vs {heave_f:.3f} m flat; roll rms {roll_m:.3f} '
        f'vs {roll_f:.4f} deg (holds if the heave is within 10 % and the roll appears: > 0.01 '
        f'deg and 2x flat)')


def _c_rest_on_waves(runs):
    rock_w = (_get(runs, 'cargo-mild-default-painting', 'roll_rms')
              + _get(runs, 'cargo-mild-default-painting', 'pitch_rms'))
    rock_f = (_get(runs, 'equilibrium-damping', 'roll_rms')
              + _get(runs, 'equilibrium-damping', 'pitch_rms'))
    drift_w = _get(runs, 'cargo-mild-default-painting', 'drift')
    drift_f = _get(runs, 'equilibrium-damping', 'drift')
    return rock_w > 3 * rock_f and drift_w > 3 * drift_f, (
        f'started at rest: roll + pitch rms {rock_w:.3f} deg on mild waves vs {rock_f:.4f} deg '
        f'on flat water, drift {drift_w:.3f} vs {drift_f:.4f} m (holds if both > 3x)')


def _c_geometry(runs):
    render_f = _get(runs, 'geometry-render', 'force_roughness')
    proxy_f = _get(runs, 'geometry-proxy', 'force_roughness')
    render_t = _get(runs, 'geometry-render', 'torque_roughness')
    proxy_t = _get(runs, 'geometry-proxy', 'torque_roughness')
    return render_f > 2 * proxy_f and render_t > 2 * proxy_t, (
        f'frame-to-frame roughness of the vertical force: render mesh {render_f:.4f}, proxy '
        f'{proxy_f:.4f}; of the torque: {render_t:.4f} vs {proxy_t:.4f} (holds if both are '
        f'> 2x rougher on the render mesh)')


def _c_art(runs):
    art_h = _get(runs, 'art-storm', 'heave_rms')
    none_h = _get(runs, 'cargo-storm-none', 'heave_rms')
    art_v = _get(runs, 'art-storm', 'max_speed')
    none_v = _get(runs, 'cargo-storm-none', 'max_speed')
    art_r = _get(runs, 'art-storm', 'roll_rms') + _get(runs, 'art-storm', 'pitch_rms')
    none_r = (_get(runs, 'cargo-storm-none', 'roll_rms')
              + _get(runs, 'cargo-storm-none', 'pitch_rms'))
    return art_h < none_h and art_v < none_v and 0.1 * none_r < art_r < none_r, (
        f'heave rms {art_h:.3f} vs {none_h:.3f} m, max speed {art_v:.2f} vs {none_v:.2f} m/s, '
        f'roll + pitch rms {art_r:.3f} vs {none_r:.3f} deg (holds if calmer in all three but '
        f'still rotating: > 10 %)')


def _c_nose(runs):
    nose = _get(runs, 'cargo-mild-nose-heavy', 'pitch_mean')
    default = _get(runs, 'cargo-mild-default-painting', 'pitch_mean')
    return nose > default + 0.5, (
        f'mean pitch {nose:.2f} deg nose-heavy vs {default:.2f} deg default (pitch > 0 = bow '
        f'down; holds if > 0.5 deg more)')


def _c_equilibrium(runs):
    offset = _get(runs, 'equilibrium-offset', 'heave_amplitude')
    lines, ok = [f'offset start {offset:.3f} m'], True
    for method in ('half-period', 'damping'):
        amp = _get(runs, f'equilibrium-{method}', 'heave_amplitude')
        ok &= amp < 0.2 * offset
        lines.append(f'{method} start {amp:.4f} m')
    return ok, 'heave amplitude: ' + ', '.join(lines) + ' (holds if both < 20 % of the offset)'


def _c_equilibrium_methods(runs):
    parts, ok = [], True
    for method in ('half-period', 'damping'):
        error = _get(runs, f'equilibrium-{method}', 'found_error')
        ok &= abs(error) < 0.05
        parts.append(f'{method}: {100 * error:+.2f} cm')
    return ok, ('start height minus the direct calm-water solve: ' + ', '.join(parts)
                + ' (holds if within 5 cm)')


CLAIMS: tuple[Claim, ...] = (
    Claim('2.6', 'Render-optimised geometry gives a much less smooth hydrostatic force and '
          'torque than the even proxy mesh (figs 2.2, 2.3).', _c_geometry),
    Claim('3.2.1', 'The undamped torus on flat water bounces indefinitely ...', _c_bounces),
    Claim('3.2.1', '... and eventually rocks side to side / turns towards its side.', _c_rocks),
    Claim('3.2.1', 'PID velocity damping (kd = 10) does not bring the torus to rest within 500 '
          'frames.', _c_pid_no_rest),
    Claim('3.2.1', 'With angular damping the torus bounces with little to no change in '
          'rotation.', _c_angular_torus_flat),
    Claim('3.2.1', 'PID + angular damping keeps the torus off its side and lowers the bounces.',
          _c_both_torus_flat),
    Claim('3.2.2', 'On mild waves the torus travels horizontally (unlike on flat water).',
          _c_mild_drift),
    Claim('3.2.2', 'Undamped on mild waves the torus turns onto its side (spins like a coin).',
          _c_mild_coin),
    Claim('3.2.2', "The PID reduces the torus' horizontal movement on mild waves.",
          _c_mild_pid_drift),
    Claim('3.2.3', 'On storm waves the undamped torus moves faster than in any other run.',
          _c_storm_fastest),
    Claim('3.2.3', "The PID slows the torus' movement on storm waves.", _c_storm_pid_slower),
    Claim('3.2.3', 'Angular damping keeps the torus from flipping on storm waves.',
          _c_storm_angular_no_flip),
    Claim('3.2.3', 'With angular damping the torus moves along the storm sea much less.',
          _c_storm_angular_stays),
    Claim('3.3.1', 'The undamped cargo ship on flat water rocks while it bobs, never leaving '
          'the water.', _c_cargo_flat_rocks),
    Claim('3.3.1-2', 'PID kd = 10 makes no noticeable difference to a 12,000 t ship.',
          _c_cargo_pid_no_change),
    Claim('3.3.1', "Angular damping prevents the cargo ship's rocking almost entirely while "
          'it still bobs.', _c_cargo_angular_stops_rocking),
    Claim('3.3.2', 'On mild waves the undamped cargo ship moves as on flat water, plus a '
          'small side-to-side roll.', _c_cargo_mild_like_flat),
    Claim('3.3.3', 'On storm waves the undamped cargo ship lists at moments but stays upright.',
          _c_cargo_storm_upright),
    Claim('3.3.3', 'With the PID the cargo ship bobs less but rocks more on storm waves.',
          _c_cargo_storm_pid),
    Claim('3.3.3', 'Angular damping makes the cargo ship barely rock on storm waves; PID + '
          'angular even less.', _c_cargo_storm_angular),
    Claim('3.4', 'The PID animation lags behind the moving target ...', _c_pid_lag),
    Claim('3.4', '... then overshoots it.', _c_pid_overshoot),
    Claim('3.4', '... then overshoots it, given longer than the 500 frames (120 s run).',
          _c_pid_overshoot_long),
    Claim('3.7', 'The art-directed storm (rho 900, kd 1000, angular 0.0001) is calmer but '
          'still rotates.', _c_art),
    Claim('3.6', 'A nose-heavy painting makes the ship trim by the head.', _c_nose),
    Claim('3.5', 'A ship started at equilibrium (either method) bobs far less.',
          _c_equilibrium),
    Claim('3.5', 'Both equilibrium methods find the calm-water rest height.',
          _c_equilibrium_methods),
    Claim('3.5', 'Started at rest on mild waves the ship still rolls, pitches and slides '
          '(fig 3.12), unlike at rest on flat water.', _c_rest_on_waves),
)


def evaluate_claims(rows: list[dict[str, Any]]) -> list[tuple[Claim, Optional[bool], str]]:
    """Each claim with its verdict (True holds, False does not, None: runs missing/failed)."""
    runs = {r['name']: r for r in rows if not r.get('error')}
    results = []
    for claim in CLAIMS:
        try:
            verdict, measured = claim.test(runs)
        except (KeyError, ValueError) as missing:
            verdict, measured = None, f'not measured (missing {missing})'
        results.append((claim, None if verdict is None else bool(verdict), measured))
    return results


def write_report(rows: list[dict[str, Any]], out_root: str,
                 figures: Sequence[str] = ()) -> str:
    """report.md: every claim, the numbers beside it and the verdict computed from them."""
    results = evaluate_claims(rows)
    held = sum(1 for _, v, _ in results if v is True)
    failed = sum(1 for _, v, _ in results if v is False)
    path = os.path.join(out_root, 'report.md')
    with open(path, 'w', encoding='utf-8') as stream:
        stream.write("# The thesis' chapter 3 claims against the runs\n\n")
        stream.write(_settings_line(rows) + ' Generated by `ship-sim thesis`; every verdict '
                     'below is computed from the numbers in `results.csv` by the rule stated '
                     'beside it (`ship_sim/thesis.py`, `CLAIMS`).\n\n')
        stream.write(f'**{held} of {len(results)} claims hold, {failed} do not'
                     + (f', {len(results) - held - failed} could not be measured' if
                        len(results) - held - failed else '') + '.**\n\n')
        stream.write('| § | thesis claim | measured | verdict |\n|---|---|---|---|\n')
        for claim, verdict, measured in results:
            word = {True: 'holds', False: '**does not hold**', None: 'not measured'}[verdict]
            stream.write(f'| {claim.section} | {claim.text} | {measured} | {word} |\n')
        stream.write('\nSet-up: scenario files from `config/` (torus.yaml / cargo.yaml, '
                     'sea_*.yaml, damping_*.yaml, pid_animation.yaml, art_storm.yaml, '
                     "cargo_nose_heavy.yaml). The grid's cargo runs, the art storm and the "
                     f'§3.5 reference start {CARGO_DROP:g} m above the calm-water rest (the '
                     'thesis drops its ship from too high, §3.5); the torus starts half '
                     'submerged; the painting runs start at their own rest.\n')
        errors = [r for r in rows if r.get('error')]
        if errors:
            stream.write('\nRuns that failed: ' + '; '.join(
                f'{r["name"]} ({r["error"]})' for r in errors) + '.\n')
        if figures:
            stream.write('\n## Figures\n\n')
            for figure in figures:
                stream.write(f'![{os.path.basename(figure)}]({os.path.basename(figure)})\n\n')
    return path


# --- comparison figures ---------------------------------------------------------------------

# Identical curves (a 12,000 t ship hardly feels kd = 10) must stay distinguishable.
STYLES = {'none': {'color': 'tab:blue', 'lw': 2.6, 'alpha': 0.55, 'ls': '-'},
          'pid': {'color': 'tab:orange', 'lw': 1.2, 'ls': '--'},
          'angular': {'color': 'tab:green', 'lw': 2.6, 'alpha': 0.55, 'ls': '-'},
          'both': {'color': 'tab:red', 'lw': 1.2, 'ls': ':'}}


def comparison_figures(rows: list[dict[str, Any]], out_root: str) -> list[str]:
    """Heave and tilt of the four damping variants per hull and sea; PID; equilibrium."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    from ship_sim.geometry.rotation import tilt_angles
    from ship_sim.io.trajectory import load_trajectory
    done = {r['name'] for r in rows if not r.get('error')}

    def load(name):
        return load_trajectory(os.path.join(out_root, name, 'trajectory.csv'))

    paths = []
    for hull in HULLS:
        if not any(name.startswith(f'{hull}-') and name.split('-')[1] in SEAS
                   for name in done):
            continue
        fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
        for column, sea in enumerate(SEAS):
            for damping in DAMPINGS:
                name = f'{hull}-{sea}-{damping}'
                if name not in done:
                    continue
                traj = load(name)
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
        path = os.path.join(out_root, f'{hull}_damping.png')
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    if {'equilibrium-offset', 'equilibrium-half-period', 'equilibrium-damping'} <= done:
        fig, ax = plt.subplots(figsize=(8, 4))
        for name in ('equilibrium-offset', 'equilibrium-half-period', 'equilibrium-damping'):
            traj = load(name)
            ax.plot(traj.time, traj.position[:, 2], lw=1.2, label=name)
        ax.set_xlabel('time (s)')
        ax.set_ylabel('COM height z (m)')
        ax.set_title('§3.5: cargo ship on flat water, undamped, three starts')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = os.path.join(out_root, 'equilibrium.png')
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    if {'geometry-proxy', 'geometry-render'} <= done:
        fig, axes = plt.subplots(2, 2, figsize=(12, 6), sharex=True)
        for column, name in enumerate(('geometry-render', 'geometry-proxy')):
            traj = load(name)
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
        path = os.path.join(out_root, 'geometry_force_torque.png')
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    if {'cargo-mild-default-painting', 'cargo-mild-nose-heavy'} <= done:
        from ship_sim.geometry.rotation import euler_angles
        fig, ax = plt.subplots(figsize=(8, 4))
        for name in ('cargo-mild-default-painting', 'cargo-mild-nose-heavy'):
            traj = load(name)
            ax.plot(traj.time, np.degrees(euler_angles(traj.orientation)[:, 1]), lw=1.2,
                    label=name)
        ax.set_xlabel('time (s)')
        ax.set_ylabel('pitch (deg, > 0 bow down)')
        ax.set_title('§3.6: painting, cargo ship on mild waves')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = os.path.join(out_root, 'painting.png')
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    for name in ('torus-storm-none', 'cargo-storm-none'):
        if name in done:
            paths.append(_render_largest_tilt(out_root, name))
    import shutil
    for name in ('pid-animation', 'pid-animation-long'):
        source = os.path.join(out_root, name, 'track.png')
        if name in done and os.path.exists(source):
            path = os.path.join(out_root, name.replace('-', '_') + '_track.png')
            shutil.copyfile(source, path)
            paths.append(path)
    return paths


def publish(result: dict[str, Any], target: str) -> list[str]:
    """Copy the tables, the report and the comparison figures (not the run directories) to
    ``target`` (``docs/thesis`` in the repository)."""
    import shutil
    os.makedirs(target, exist_ok=True)
    copied = []
    for path in [result['results_csv'], result['results_md'], result['report'],
                 *result['figures']]:
        destination = os.path.join(target, os.path.basename(path))
        shutil.copyfile(path, destination)
        copied.append(destination)
    return copied


def _render_largest_tilt(out_root: str, name: str) -> str:
    """A preview frame (ship_sim.io.render) of the run's most tilted moment."""
    import imageio.v3 as iio

    from ship_sim.geometry.rotation import tilt_angles
    from ship_sim.io.render import Renderer
    from ship_sim.io.trajectory import load_run
    run_dir = os.path.join(out_root, name)
    trajectory, config, hull = load_run(run_dir)
    frame = int(np.argmax(tilt_angles(trajectory.orientation)))
    renderer = Renderer(trajectory, config, hull, 'chase')
    try:
        path = os.path.join(out_root, f"{name.replace('-', '_')}_frame.png")
        iio.imwrite(path, renderer.frame(frame))
    finally:
        renderer.close()
    return path


def write_json(rows: list[dict[str, Any]], out_root: str) -> str:
    path = os.path.join(out_root, 'results.json')
    with open(path, 'w', encoding='utf-8') as stream:
        json.dump(rows, stream, indent=1, default=float)
    return path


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
