"""Accuracy benchmark: position error after 10 s against a converged run, and its cost.

``ship-sim bench --suite accuracy`` runs ``builtin:torus`` (default force method, ``control.mode``
force, ``hydrodynamics.model`` thesis, the PID off: hydrostatics and gravity alone) for 10 s at 20
fps from a disturbed start (0.1 m above its calm-water equilibrium, rolled 0.1 rad and pitched 0.05
rad, so it heaves, rolls and pitches) on flat water and on the mild sea (Ochi H_s 0.54 m), with
each solver (``leapfrog``, ``composition4``, ``composition6``) over a range of sub-steps and both
precisions (``float32``: ``solver.precision`` and ``ocean.precision`` float32, the defaults;
``float64``: both float64, the thesis' arithmetic).  Printed per run: the distance of the centre of
mass after 10 s from the converged reference of that sea (``composition6`` at
:data:`REFERENCE_SUBSTEPS` sub-steps, both precisions float64), the largest rotation between
the two orientations, force evaluations per frame and the CPU time per frame (one core, each run
with an ocean of its own, so the ocean's cost is in it).  A user picks sub-steps and precision
from this table by the accuracy needed instead of by habit.  Nothing is asserted.
"""
from __future__ import annotations

import argparse
import time
from typing import Optional

import numpy as np
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.dynamics import integrators
from ship_sim.dynamics.simulation import Simulation
from ship_sim.hull.loading import load_hull
from ship_sim.ocean.surface import OceanSurface

MESH = 'builtin:torus'
SECONDS = 10.0
REFERENCE_SUBSTEPS = 1000
SEAS = {'flat': {'ocean.spectrum': 'flat', 'ocean.significant_wave_height': 0.0},
        'mild': {'ocean.spectrum': 'ochi', 'ocean.significant_wave_height': 0.54}}
SUBSTEPS = {'leapfrog': (25, 50, 100, 250, 500), 'composition4': (10, 25, 50, 100, 200),
            'composition6': (5, 10, 25, 50, 100)}
QUICK_SUBSTEPS = {'leapfrog': (50, 250), 'composition4': (25, 100), 'composition6': (10, 50)}
PRECISIONS = ('float32', 'float64')
START = {'ship.mesh': MESH, 'solver.frame_rate': 20.0, 'ship.start_at_equilibrium': False,
         'control.mode': 'force', 'hydrodynamics.model': 'thesis', 'pid.enabled': False,
         'pid.heading.enabled': False}


def _start(config: Config) -> dict:
    """The disturbed start: calm-water equilibrium + 0.1 m, rolled 0.1, pitched 0.05 rad."""
    at_rest = Simulation(config.replace({**SEAS['flat'], 'ship.start_at_equilibrium': True}))
    position = at_rest.state.position + np.array([0.0, 0.0, 0.1])
    return {'ship.initial_position': [float(v) for v in position],
            'ship.initial_orientation': [0.1, 0.05, 0.0]}


def _run(config: Config, hull, frames: int) -> tuple:
    """(final state, CPU seconds per frame) of one run with an ocean of its own."""
    sim = Simulation(config, hull=hull, ocean=OceanSurface(config))
    begin = time.process_time()
    state = sim.step(frames)
    return state, (time.process_time() - begin) / frames


def _rotation_between(a: np.ndarray, b: np.ndarray) -> float:
    return float((Rotation.from_quat(a).inv() * Rotation.from_quat(b)).magnitude())


def run(config: Config, args: Optional[argparse.Namespace] = None) -> None:
    """Print the accuracy table (see the module docstring)."""
    quick = bool(getattr(args, 'quick', False))
    substeps = QUICK_SUBSTEPS if quick else SUBSTEPS
    seconds = 2.0 if quick else SECONDS
    base = config.replace(START)
    base = base.replace(_start(base))
    hull = load_hull(base)
    frames = int(round(seconds * base['solver.frame_rate']))
    Simulation(base, hull=hull).step(1)                       # compile / load the cache
    print(f'{MESH}, {seconds:g} s at {base["solver.frame_rate"]:g} fps from a disturbed start, '
          f"hydrostatics {base['hydrostatics.method']}; reference: composition6 x "
          f'{REFERENCE_SUBSTEPS} sub-steps, float64; precision: solver.precision and '
          'ocean.precision; CPU per frame on one core')
    print(f"{'sea':<6}{'solver':<14}{'sub-steps':>10}{'prec.':>9}{'evals/frame':>12}"
          f"{'position err m':>16}{'rotation err rad':>18}{'ms/frame':>10}")
    for sea, changes in SEAS.items():
        reference_config = base.replace({**changes, 'solver.method': 'composition6',
                                         'solver.substeps': REFERENCE_SUBSTEPS,
                                         'ocean.precision': 'float64',
                                         'solver.precision': 'float64'})
        reference, _ = _run(reference_config, hull, frames)
        for method, counts in substeps.items():
            for count in counts:
                for precision in PRECISIONS:
                    run_config = base.replace({**changes, 'solver.method': method,
                                               'solver.substeps': count,
                                               'ocean.precision': precision,
                                               'solver.precision': precision})
                    state, cpu = _run(run_config, hull, frames)
                    evaluations = count * integrators.force_evaluations_per_step(method) + 1
                    error = float(np.linalg.norm(state.position - reference.position))
                    turn = _rotation_between(state.orientation, reference.orientation)
                    print(f'{sea:<6}{method:<14}{count:>10d}{precision:>9}{evaluations:>12d}'
                          f'{error:>16.2e}{turn:>18.2e}{cpu * 1e3:>10.2f}', flush=True)
