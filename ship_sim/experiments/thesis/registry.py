"""The thesis' chapter 3 experiments: which params files, overrides and start each run has.

Every scenario is the ``config/*.yaml`` files layered in order (the same files the node
reads) plus the few overrides listed in :data:`EXPERIMENTS`; :func:`experiment_config` builds
an experiment's :class:`~ship_sim.config.Config`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import os
from typing import Sequence

from ship_sim.config import Config
from ship_sim.config.files import config_dir
from ship_sim.errors import ShipSimError

FRAMES = 500        # thesis §3.1: 500 frames at 20 fps
SUBSTEPS = 100      # thesis §3.1: 100 solver sub-steps per frame
CARGO_DROP = 1.0    # m above the calm-water equilibrium where the grid's cargo runs start

HULLS = {'torus': 'torus.yaml', 'cargo': 'cargo.yaml'}
SEAS = {'flat': 'sea_flat.yaml', 'mild': 'sea_mild.yaml', 'storm': 'sea_storm.yaml'}
DAMPINGS = {'none': 'damping_none.yaml', 'pid': 'damping_pid.yaml',
            'angular': 'damping_angular.yaml', 'both': 'damping_both.yaml'}

THESIS_MODEL = 'thesis_model.yaml'  # the thesis' model pinned, layered under every experiment
RENDER_MESH = 'cargo_render_mesh.ply'  # builtin:cargo's render mesh, written into the output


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
    """§3.2, §3.3: both hulls x flat, mild, storm seas x the four damping variants."""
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


def select(only: Sequence[str] = ()) -> list[Experiment]:
    """The experiments whose name contains one of ``only`` (all when empty), in order."""
    chosen = [e for e in EXPERIMENTS if not only or any(o in e.name for o in only)]
    if not chosen:
        raise ShipSimError(f"--only {' '.join(only)} matches no experiment.")
    return chosen


def experiment_config(exp: Experiment, substeps: int, extra: Sequence[str] = (),
                      out_root: str = '.') -> Config:
    """The experiment's Config: thesis_model.yaml, its params files in order, overrides, then
    ``extra``."""
    directory = config_dir()
    overrides = dict(exp.overrides)
    overrides['solver.substeps'] = substeps
    if exp.render_as_proxy:
        overrides['ship.mesh'] = os.path.abspath(os.path.join(out_root, RENDER_MESH))
        overrides['ship.render_mesh'] = ''
    files = (THESIS_MODEL,) + exp.files
    return Config.load([os.path.join(directory, f) for f in files], list(extra),
                       overrides=overrides)
