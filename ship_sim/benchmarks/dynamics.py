"""Dynamics benchmark: the compiled frame step against real time and against plain numpy.

At the thesis' settings (20 fps x 100 solver steps, composition4 = 5 force evaluations per
step, the mild Ochi sea of H_s 0.54 m, centroid rule, float64 triangle sums: the reference
path), for ``builtin:torus`` and
``builtin:cargo`` started at their calm-water equilibrium, measured side by side in one run:

- CPU time per frame of :meth:`Simulation.step` (one core: process CPU time; the kernel and
  scipy's FFT are single-threaded here), split into the ocean's grids (one per frame, at the
  default ``ocean.precision``) and the rest (the compiled kernel + Python glue); the run is
  timed in chunks and the least disturbed chunk is reported (other processes share the
  machine);
- the real-time factor (simulated seconds per CPU second) of the whole step and of the kernel
  alone, and triangle evaluations per second (triangles x force evaluations of a frame; the
  rows the kernel proves dry are counted too, since resolving them is part of the work);
- the same solver step written straightforwardly in numpy (vectorised over triangles, a Python
  loop over the composition's stages, ``thesis`` rotation), timed over a few solver steps,
  and the kernel in the same rotation mode; their states are compared after those steps;
- side by side, best of two chunks each: the kernel with the centroid rule, with waterline
  clipping (``hydrostatics.waterline`` level, the default, and corners) and the ocean at
  ``ocean.precision`` float32 and float64, with their ratios (each simulation with an ocean
  of its own: a shared one would be computed once for all of them);
- ``hydrodynamics.model: linear`` on the cargo: the radiation memory, the linear kick and the
  excitation sum per frame, each as a fraction of the thesis' frame, side by side
  (:func:`_seakeeping_cost`; target radiation + excitation <= 10 %);
- ``hydrodynamics.froude_krylov`` nonlinear against linear on the cargo (linear model): the
  whole step per frame with each, side by side in interleaved rounds, their ratio and the
  depth levels' FFTs (:func:`_froude_krylov_cost`);
- a fleet of two ships on one sea in one process (:class:`ship_sim.dynamics.fleet.Fleet`,
  the default float32 sums): wall time per fleet frame on one thread and on the team of two,
  alternately, from a small frame (few sub-steps) to the cargo at the thesis' settings, and
  whether the team runs there by default (:func:`_fleet_rows`; the measured threshold
  :data:`~ship_sim.dynamics.fleet.PAYING_EVALUATIONS`);
- ``solver.precision`` float32 against float64, timed alternately, for the centroid rule and
  the level waterline (on the mild sea and in still water): the ratio, triangle evaluations
  per second and the whole step's real-time factor (:func:`_precision_rows`; targets torus
  >= 30x, cargo >= 3x, >= 4e8 evaluations/s, level <= 1.3 x centroid).

Targets: torus >= 20x real time, cargo >= 1x real time, >= 30x over numpy.
"""
from __future__ import annotations

import argparse
import time
from typing import Optional

import numpy as np
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.dynamics import integrators
from ship_sim.dynamics.fleet import Fleet, frame_evaluations, PAYING_EVALUATIONS
from ship_sim.dynamics.simulation import Simulation
from ship_sim.hull.loading import load_hull
from ship_sim.ocean.surface import OceanSurface

THESIS = {'solver.frame_rate': 20.0, 'solver.substeps': 100, 'solver.method': 'composition4',
          'ocean.spectrum': 'ochi', 'ocean.significant_wave_height': 0.54,
          'hydrostatics.method': 'centroid', 'ship.start_at_equilibrium': True,
          'pid.enabled': False, 'pid.heading.enabled': False, 'damping.angular': 0.0,
          'damping.linear': 0.0, 'hydrodynamics.model': 'thesis', 'control.mode': 'force',
          'solver.precision': 'float64'}
#: Largest cost of radiation + excitation (hydrodynamics.model linear) per cargo frame.
SEAKEEPING_TARGET = 0.10
HULLS = ('builtin:torus', 'builtin:cargo')
TARGETS = {'builtin:torus': 20.0, 'builtin:cargo': 1.0}
#: The timed run is split into this many chunks; the fastest one is reported.
CHUNKS = 4
SPEEDUP_TARGET = 30.0
#: Waterline clipping (level) against the centroid rule on the cargo hull (issue 10).
CLIPPED_TARGET = 1.3
CLIPPED_HULL = 'builtin:cargo'
#: solver.precision float32 (issue 10): whole-step real time, triangle evaluations/s.
PRECISION_TARGETS = {'builtin:torus': 30.0, 'builtin:cargo': 3.0}
EVALUATIONS_TARGET = 4e8
PRECISION_ROUNDS = 3
PRECISION_METHODS = {'centroid': {'hydrostatics.method': 'centroid'},
                     'level': {'hydrostatics.method': 'clipped',
                               'hydrostatics.waterline': 'level'},
                     # still water (a flat sea; hydrodynamics.model linear's integral): the
                     # float32 path's certainly wet rows in closed form
                     'still': {'hydrostatics.method': 'clipped',
                               'hydrostatics.waterline': 'level', 'ocean.spectrum': 'flat',
                               'ocean.significant_wave_height': 0.0}}


class NumpyStep:
    """The thesis' solver step in plain numpy: same forces (2.19), same composition, thesis
    rotation (omega += I_w^-1 tau h), same ocean interpolation (Hermite in time, bilinear)."""

    def __init__(self, sim: Simulation) -> None:
        hull = sim.hull
        self.r = np.asarray(hull.centroids, float) - hull.center_of_mass   # model frame
        self.n = np.asarray(hull.normals, float)
        self.area = np.asarray(hull.areas, float)
        self.mass = float(hull.total_mass)
        self.first = (np.asarray(hull.masses)[:, None] * self.r).sum(axis=0)
        self.inv_inertia = np.linalg.inv(np.asarray(hull.inertia, float))
        self.rho_g = sim.config['density'] * sim.config['gravity']
        self.g = sim.config['gravity']
        self.sea = sim.ocean.sea_level
        self.cell = sim.ocean.cell_size
        self.fractions = integrators.leapfrog_fractions(sim.config['solver.method'])
        self.h = 1.0 / (sim.frame_rate * sim.config['solver.substeps'])

    def heights(self, grids, t0, t1, x, y, t):
        eta0, rate0, eta1, rate1 = grids
        n = eta0.shape[0]
        span = t1 - t0
        s = (t - t0) / span
        b = ((1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2 * span, s * s * (3 - 2 * s),
             -s * s * (1 - s) * span)
        u, v = x / self.cell, y / self.cell
        fu, fv = np.floor(u), np.floor(v)
        ax, ay = u - fu, v - fv
        j0 = fu.astype(np.int64) % n
        i0 = fv.astype(np.int64) % n
        j1, i1 = (j0 + 1) % n, (i0 + 1) % n

        def node(i, j):
            return b[0] * eta0[i, j] + b[1] * rate0[i, j] + b[2] * eta1[i, j] + b[3] * rate1[i, j]
        return ((1 - ay) * ((1 - ax) * node(i0, j0) + ax * node(i0, j1))
                + ay * ((1 - ax) * node(i1, j0) + ax * node(i1, j1)))

    def forces(self, p, rot, grids, t0, t1, t):
        r = self.r @ rot.T
        c = p + r
        d = self.heights(grids, t0, t1, c[:, 0], c[:, 1], t) + self.sea - c[:, 2]
        wet = d > 0.0
        f = -self.rho_g * (d[wet] * self.area[wet])[:, None] * (self.n[wet] @ rot.T)
        force = f.sum(axis=0)
        torque = np.cross(r[wet], f).sum(axis=0)
        return force, torque

    def step(self, state, grids, t0, t1):
        """One solver step: S(a1 h) ... S(ak h), each drift h/2 - kick h - drift h/2."""
        p, q, v, w, t = state
        for a in self.fractions:
            dt = a * self.h
            p, q, t = self._drift(p, q, v, w, t, 0.5 * dt)
            rot = Rotation.from_quat(q).as_matrix()
            force, torque = self.forces(p, rot, grids, t0, t1, t)
            force[2] -= self.mass * self.g
            torque += np.cross(rot @ self.first, [0.0, 0.0, -self.g])
            v = v + force * dt / self.mass
            w = w + rot @ self.inv_inertia @ rot.T @ torque * dt
            p, q, t = self._drift(p, q, v, w, t, 0.5 * dt)
        return p, q, v, w, t

    @staticmethod
    def _drift(p, q, v, w, t, dt):
        q = (Rotation.from_rotvec(w * dt) * Rotation.from_quat(q)).as_quat()
        return p + v * dt, q, t + dt


def _cpu() -> float:
    return time.process_time()


def _timed_frames(sim: Simulation, frames: int) -> tuple[float, float]:
    """CPU seconds of ``sim.step(frames)`` and the part spent computing the ocean's grids."""
    spent = [0.0]
    grids = sim.ocean.frame_grids(sim.frame_rate)
    compute = grids._compute

    def timed(frame):
        begin = _cpu()
        result = compute(frame)
        spent[0] += _cpu() - begin
        return result

    grids._compute = timed
    try:
        begin = _cpu()
        sim.step(frames)
        total = _cpu() - begin
    finally:
        del grids._compute                       # back to the class method
    return total, spent[0]


def _own_ocean(cfg: Config, hull) -> Simulation:
    """A simulation with an ocean of its own (a shared one would compute each frame once for
    every simulation of the run, hiding the ocean's cost from all but the first)."""
    return Simulation(cfg, hull=hull, ocean=OceanSurface(cfg))


def _kernel_ms(cfg: Config, hull, frames: int, repeats: int = 2) -> tuple[float, float]:
    """(kernel ms, ocean ms) per frame, the best of ``repeats`` chunks of ``frames``."""
    sim = _own_ocean(cfg, hull)
    sim.step(1)                                  # compile / load the numba cache
    total, ocean = min((_timed_frames(sim, frames) for _ in range(repeats)),
                       key=lambda timing: timing[0])
    return 1e3 * (total - ocean) / frames, 1e3 * ocean / frames


def _measure(config: Config, mesh: str, frames: int, numpy_steps: int) -> dict:
    cfg = config.replace({**THESIS, 'ship.mesh': mesh})
    started = _cpu()
    hull = load_hull(cfg)
    sim = _own_ocean(cfg, hull)
    setup = _cpu() - started
    sim.step(1)                                    # compile / load the numba cache
    # CHUNKS consecutive chunks of the run; the least disturbed one (the machine is shared)
    chunk = max(1, frames // CHUNKS)
    total, ocean = min((_timed_frames(sim, chunk) for _ in range(CHUNKS)),
                       key=lambda timing: timing[0])
    kernel = total - ocean
    evaluations = (cfg['solver.substeps'] * integrators.force_evaluations_per_step(
        cfg['solver.method']) + 1) * len(hull.faces) * chunk
    sim_seconds = chunk / sim.frame_rate

    # the kernel and the numpy step in the same ('thesis') rotation mode, same start
    thesis = _own_ocean(cfg.replace({'solver.rotation': 'thesis', 'ocean.precision': 'float64'}),
                        hull)                    # exact grids: compared with numpy below
    thesis.step(1)
    start = thesis.state
    snapshot = thesis.snapshot()
    t0, t1 = start.time, start.time + 1.0 / thesis.frame_rate
    grids = thesis.ocean.height_and_rate(t0) + thesis.ocean.height_and_rate(t1)
    initial = (start.position, start.orientation, start.velocity, start.angular_velocity,
               start.time)
    baseline = NumpyStep(thesis)
    state = initial
    times = []
    for _ in range(numpy_steps):
        begin = _cpu()
        state = baseline.step(state, grids, t0, t1)
        times.append(_cpu() - begin)
    numpy_per_frame = min(times) * cfg['solver.substeps']
    thesis_frames = max(2, chunk)
    thesis_per_frame = min((total - ocean) / thesis_frames
                           for total, ocean in (_timed_frames(thesis, thesis_frames)
                                                for _ in range(2)))
    # same step, same h: a frame of numpy_steps solver steps in the kernel vs numpy
    short = Simulation(thesis.config.replace({'solver.substeps': numpy_steps}), hull=hull)
    short.restore(snapshot)
    kernel_state = short.step(1)
    same = NumpyStep(short)
    state = initial
    for _ in range(numpy_steps):
        state = same.step(state, grids, t0, t1)
    agreement = float(np.abs(kernel_state.position - state[0]).max())
    # side by side in this run: the centroid rule, waterline clipping with the level and the
    # corners waterline, and the ocean at both precisions
    short_chunk = max(2, chunk // 2)
    centroid_ms, ocean32_ms = _kernel_ms(cfg, hull, short_chunk)
    clipped_ms, _ = _kernel_ms(cfg.replace({'hydrostatics.method': 'clipped',
                                            'hydrostatics.waterline': 'level'}), hull,
                               short_chunk)
    corners_ms, _ = _kernel_ms(cfg.replace({'hydrostatics.method': 'clipped',
                                            'hydrostatics.waterline': 'corners'}), hull,
                               short_chunk)
    _, ocean64_ms = _kernel_ms(cfg.replace({'ocean.precision': 'float64'}), hull, short_chunk)
    return {
        'centroid_ms': centroid_ms, 'clipped_ms': clipped_ms, 'corners_ms': corners_ms,
        'ocean32_ms': ocean32_ms, 'ocean64_ms': ocean64_ms, 'precision': cfg['ocean.precision'],
        'mesh': mesh, 'triangles': len(hull.faces), 'frames': frames, 'setup_s': setup,
        'step_ms': 1e3 * total / chunk, 'ocean_ms': 1e3 * ocean / chunk,
        'kernel_ms': 1e3 * kernel / chunk, 'rtf': sim_seconds / total,
        'rtf_kernel': sim_seconds / kernel, 'tri_per_s': evaluations / kernel,
        'numpy_ms': 1e3 * numpy_per_frame, 'thesis_kernel_ms': 1e3 * thesis_per_frame,
        'speedup': numpy_per_frame / thesis_per_frame, 'agreement_m': agreement,
        'grid': cfg['ocean.grid_size'], 'rotation': cfg['solver.rotation'],
    }


class _FrameReplay:
    """One frame of the compiled kernel replayed from a fixed state of ``sim`` (same start,
    same excitation each time), optionally without the radiation states (their count set to
    0) or with the thesis' kick instead of the linear one on the same still-water mesh
    integral: the terms' costs side by side, not from runs whose motions differ."""

    def __init__(self, sim: Simulation, variant: str) -> None:
        from ship_sim.dynamics import layout
        self.sim = sim
        self.t0 = sim.frame / sim.frame_rate
        t1 = self.t0 + 1.0 / sim.frame_rate
        params = sim._params.copy()
        params[layout.P_GRID_T0] = self.t0
        params[layout.P_GRID_T1] = t1
        sim.hydrodynamics.set_excitation(params, sim._state, sim._axes, sim._bow, self.t0, t1)
        self.modes = sim._modes.copy()
        self.state = sim._state.copy()
        if variant == 'no_radiation':
            params[layout.PARAM_SIZE + layout.H_N_STATES] = 0.0
        elif variant == 'thesis_kick':
            params = params[:layout.PARAM_SIZE].copy()
            self.state = self.state[:layout.STATE_SIZE].copy()
            self.modes[layout.M_HYDRODYNAMICS] = layout.HYDRODYNAMICS_THESIS
        self.params = params
        self.calm = np.zeros((1, 1))
        self.out = np.zeros(layout.OUT_SIZE)
        self.time_index = layout.S_TIME

    def seconds(self, frames: int) -> float:
        """CPU seconds per frame of ``frames`` replays."""
        from ship_sim.dynamics import kernel
        sim = self.sim
        calm = self.calm
        begin = _cpu()
        for _ in range(frames):
            state = self.state.copy()
            state[self.time_index] = self.t0
            kernel.advance_frame(state, sim._tri, sim._verts, sim._tables, self.params,
                                 self.modes, sim._drift_coef, sim._kick_coef, sim._key_times,
                                 sim._key_pos, calm, calm, calm, calm, self.out)
        return (_cpu() - begin) / frames


def _seakeeping_cost(config: Config, quick: bool) -> str:
    """The terms of hydrodynamics.model linear on the cargo, per frame, as fractions of the
    thesis' frame (the whole wavy step, ocean included), measured side by side in
    interleaved rounds (best of each): the radiation memory (the kernel's frame with its
    states less the same frame without), the linear kick (added mass, Hermite excitation,
    roll damping: that frame less the thesis' kick on the same still-water integral) and the
    excitation sum over the sea's components (its one compiled call per frame)."""
    cfg = config.replace({**THESIS, 'ship.mesh': 'builtin:cargo'})
    hull = load_hull(cfg)
    linear = Simulation(cfg.replace({'hydrodynamics.model': 'linear'}), hull=hull)
    if linear.hydrodynamics_note:
        return f'seakeeping (linear): not measured, {linear.hydrodynamics_note}'
    frames, rounds = (1, 2) if quick else (4, 2 * CHUNKS)
    linear.step(4 if quick else 40)                  # the ship under way in the waves
    replays = {name: _FrameReplay(linear, name)
               for name in ('linear', 'no_radiation', 'thesis_kick')}
    hydro = linear.hydrodynamics
    excitation = hydro.excitation
    state = linear.state
    wavy = Simulation(cfg, hull=hull)
    wavy.step(1)
    best = {name: float('inf') for name in (*replays, 'excitation', 'thesis')}
    for _ in range(rounds):
        for name, replay in replays.items():
            best[name] = min(best[name], replay.seconds(frames))
        begin = _cpu()
        for _ in range(10 * frames):
            excitation.frame_ends(linear.time, linear.time + 0.05, state.position[0],
                                  state.position[1], 0.1, 1.0, 0.0)
        best['excitation'] = min(best['excitation'], (_cpu() - begin) / (10 * frames))
        best['thesis'] = min(best['thesis'], _timed_frames(wavy, frames)[0] / frames)
    frame = best['thesis']
    terms = {'radiation memory': best['linear'] - best['no_radiation'],
             'linear kick': best['no_radiation'] - best['thesis_kick'],
             'excitation sum': best['excitation']}
    total = sum(terms.values())
    ratio = total / frame
    parts = '; '.join(f'{name} {1e3 * value:.2f} ms = {100 * value / frame:.1f} %'
                      for name, value in terms.items())
    return (f'seakeeping (linear, builtin:cargo, {hydro.state_count} radiation states, '
            f'{excitation.amplitude.size} wave components), per frame as a fraction of the '
            f'thesis frame ({1e3 * frame:.2f} ms, side by side): {parts}; radiation + '
            f'excitation {1e3 * total:.2f} ms = {100 * ratio:.1f} % (target <= '
            f'{100 * SEAKEEPING_TARGET:.0f} %: '
            f"{'met' if ratio <= SEAKEEPING_TARGET else 'NOT met'})")


def _froude_krylov_cost(config: Config, quick: bool) -> str:
    """hydrodynamics.froude_krylov nonlinear against linear (hydrodynamics.model linear, the
    cargo at the thesis' settings, each with an ocean of its own): CPU ms per whole step,
    interleaved rounds, best of each, the ratio, and the part spent on the depth levels'
    FFTs (ship_sim/ocean/pressure.py); for scale, the thesis' wavy step with the 'corners'
    waterline (the same per-corner sampling and clipping, of eta alone)."""
    cfg = config.replace({**THESIS, 'ship.mesh': 'builtin:cargo',
                          'hydrodynamics.model': 'linear'})
    hull = load_hull(cfg)
    sims = {}
    for choice in ('linear', 'nonlinear'):
        sim = _own_ocean(cfg.replace({'hydrodynamics.froude_krylov': choice}), hull)
        if sim.hydrodynamics_note:
            return f'froude_krylov nonlinear: not measured, {sim.hydrodynamics_note}'
        sim.step(1)                              # compile / load the numba cache
        sims[choice] = sim
    # for scale: the thesis' wavy frame with its waterline clipped at the corners
    sims['thesis corners'] = _own_ocean(cfg.replace({
        'hydrodynamics.model': 'thesis', 'hydrostatics.method': 'clipped',
        'hydrostatics.waterline': 'corners'}), hull)
    sims['thesis corners'].step(1)
    levels = sims['nonlinear']._pressure
    spent = [0.0]
    compute = levels.at_time

    def timed(t):
        begin = _cpu()
        result = compute(t)
        spent[0] += _cpu() - begin
        return result

    levels.at_time = timed
    frames, rounds = (1, 2) if quick else (2, CHUNKS)
    best = {name: float('inf') for name in (*sims, 'levels')}
    try:
        for _ in range(rounds):
            for choice, sim in sims.items():
                spent[0] = 0.0
                seconds = _timed_frames(sim, frames)[0] / frames
                if seconds < best[choice]:
                    best[choice] = seconds
                    if choice == 'nonlinear':
                        best['levels'] = spent[0] / frames
    finally:
        del levels.at_time                       # back to the class method
    ratio = best['nonlinear'] / best['linear']
    return ('hydrodynamics.froude_krylov (builtin:cargo, hydrodynamics.model linear, '
            f"{len(hull.faces)} triangles, N = {cfg['ocean.grid_size']}, {levels.count} "
            'depth levels), whole step per frame side by side: linear '
            f"{1e3 * best['linear']:.1f} ms, nonlinear {1e3 * best['nonlinear']:.1f} ms "
            f"(depth levels' FFTs {1e3 * best['levels']:.1f} ms) = x{ratio:.2f}; the thesis' "
            f"wavy frame clipped at the corners {1e3 * best['thesis corners']:.1f} ms")


def _precision_rows(config: Config, quick: bool) -> None:
    """Print ``solver.precision`` float32 against float64 side by side (issue 10's targets).

    Per hull and force method (centroid rule, level waterline; the level waterline in still
    water, ``still``) the kernel's ms per frame at
    both precisions, timed alternately (best of PRECISION_ROUNDS rounds of a short chunk, so
    that both see the same machine load), their ratio, the float32 triangle evaluations per
    second and the whole step's real-time factor (float32 kernel + the ocean's grids).
    """
    frames = {'builtin:torus': 10 if quick else 40, 'builtin:cargo': 2 if quick else 8}
    print('solver.precision side by side (kernel ms per frame, best of '
          f'{PRECISION_ROUNDS} alternating rounds; evaluations: triangles x force passes):')
    print(f"{'hull':<15}{'method':<10}{'f64 ms':>8}{'f32 ms':>8}{'f64/f32':>8}"
          f"{'f64 evals/s':>13}{'f32 evals/s':>13}{'RT x f32':>9}")
    lines = []
    for mesh in HULLS:
        cfg = config.replace({**THESIS, 'ship.mesh': mesh})
        hull = load_hull(cfg)
        per_frame = (cfg['solver.substeps'] * integrators.force_evaluations_per_step(
            cfg['solver.method']) + 1) * len(hull.faces)
        kernel_ms = {}
        for method in PRECISION_METHODS:
            best = {}
            for _ in range(PRECISION_ROUNDS):
                for precision in ('float64', 'float32'):
                    run_cfg = cfg.replace({**PRECISION_METHODS[method],
                                           'solver.precision': precision})
                    ms, ocean_ms = _kernel_ms(run_cfg, hull, frames[mesh], repeats=1)
                    if ms < best.get(precision, (float('inf'), 0.0))[0]:
                        best[precision] = (ms, ocean_ms)
            (ms64, _), (ms32, ocean_ms) = best['float64'], best['float32']
            kernel_ms[method] = (ms64, ms32)
            rtf = 1e3 / (THESIS['solver.frame_rate'] * (ms32 + ocean_ms))
            print(f'{mesh:<15}{method:<10}{ms64:>8.2f}{ms32:>8.2f}{ms64 / ms32:>8.2f}'
                  f'{per_frame / (1e-3 * ms64):>13.3e}{per_frame / (1e-3 * ms32):>13.3e}'
                  f'{rtf:>9.2f}')
            if method == 'centroid':
                rate = per_frame / (1e-3 * ms32)
                lines.append(f'{mesh}: float32 whole step x{rtf:.2f} real time (target '
                             f'{PRECISION_TARGETS[mesh]:g}: '
                             f"{'met' if rtf >= PRECISION_TARGETS[mesh] else 'NOT met'}), "
                             f'{rate:.3g} evaluations/s (target {EVALUATIONS_TARGET:g}: '
                             f"{'met' if rate >= EVALUATIONS_TARGET else 'NOT met'})")
        ratio = kernel_ms['level'][1] / kernel_ms['centroid'][1]
        verdict = f'on {CLIPPED_HULL} only'
        if mesh == CLIPPED_HULL:
            verdict = 'met' if ratio <= CLIPPED_TARGET else 'NOT met'
        lines.append(f'{mesh}: float32 level waterline / centroid rule x{ratio:.2f} (target <= '
                     f'{CLIPPED_TARGET:g}: {verdict})')
    for line in lines:
        print(line)


#: (hull, solver changes) of the fleet rows: from a frame too small for threads to the cargo.
FLEET_CASES = (('builtin:torus', {'solver.substeps': 4, 'solver.method': 'leapfrog'}),
               ('builtin:box', {'solver.substeps': 10, 'solver.method': 'leapfrog'}),
               ('builtin:torus', {'solver.substeps': 25}),
               ('builtin:torus', {}),
               ('builtin:cargo', {}))


def _fleet_rows(config: Config, quick: bool) -> None:
    """Two ships on one sea, one thread against the team of two, wall time per fleet frame
    (best of 3 alternating rounds)."""
    print('fleet of two ships on one sea in one process (float32 sums; wall ms per fleet frame, '
          'best of 3 alternating rounds; evaluations: triangles x force passes per ship '
          'and frame):')
    print(f"{'hull':<15}{'substeps':>9}{'evaluations':>12}{'1 thread':>9}{'2 threads':>10}"
          f"{'speed-up':>9}  team by default")
    for mesh, solver in FLEET_CASES:
        cfg = config.replace({**THESIS, 'solver.precision': 'float32', 'ship.mesh': mesh,
                              **solver})
        ships = [Simulation(cfg.replace({'ship.initial_position': [80.0 * k, 0.0, 0.0]}))
                 for k in range(2)]
        evaluations = frame_evaluations(ships[0])
        frames = max(2, int((2e7 if quick else 1e8) / (2 * evaluations + 2e5)))
        teams = {1: Fleet(ships, threads=1), 2: Fleet(ships, threads=2, paying=0)}
        best = {1: np.inf, 2: np.inf}
        try:
            for threads in (1, 2):
                teams[threads].step(1)                     # compile, first grids
            for _ in range(3):
                for threads, fleet in teams.items():
                    begin = time.perf_counter()
                    fleet.step(frames)
                    best[threads] = min(best[threads],
                                        (time.perf_counter() - begin) / frames)
            default = Fleet(ships, threads=2)
            runs = default.parallel
            default.close()
        finally:
            for fleet in teams.values():
                fleet.close()
        print(f"{mesh:<15}{cfg['solver.substeps']:>9d}{evaluations:>12d}"
              f'{1e3 * best[1]:>9.2f}{1e3 * best[2]:>10.2f}{best[1] / best[2]:>9.2f}  '
              + ('yes' if runs else 'no'))
    print(f'(the team runs by default from {PAYING_EVALUATIONS:,} evaluations per ship and '
          'frame: ship_sim/dynamics/fleet.py)')


def run(config: Config, args: Optional[argparse.Namespace] = None) -> None:
    """Print the dynamics measurements (see the module docstring)."""
    quick = bool(getattr(args, 'quick', False))
    frames = {'builtin:torus': 20 if quick else 200, 'builtin:cargo': 4 if quick else 40}
    numpy_steps = 1 if quick else 3
    rows = [_measure(config, mesh, frames[mesh], numpy_steps) for mesh in HULLS]
    first = rows[0]
    print('thesis settings: 20 fps x 100 solver steps, composition4 (5 force evaluations '
          f"per step), Ochi H_s 0.54 m on a {first['grid']}^2 grid ({first['precision']} "
          f"ocean), centroid rule, rotation '{first['rotation']}'; one core (process CPU "
          f'time; best of {CHUNKS} chunks), start at equilibrium')
    header = (f"{'hull':<15}{'tris':>7}{'frames':>7}{'step ms':>9}{'ocean ms':>9}"
              f"{'kernel ms':>10}{'RT x':>7}{'RT x kern':>10}{'tri-evals/s':>13}"
              f"{'numpy ms':>10}{'speed-up':>9}")
    print(header)
    for row in rows:
        print(f"{row['mesh']:<15}{row['triangles']:>7d}{row['frames']:>7d}"
              f"{row['step_ms']:>9.2f}{row['ocean_ms']:>9.2f}{row['kernel_ms']:>10.2f}"
              f"{row['rtf']:>7.2f}{row['rtf_kernel']:>10.2f}{row['tri_per_s']:>13.3e}"
              f"{row['numpy_ms']:>10.0f}{row['speedup']:>8.0f}x")
    print('(numpy ms and speed-up: both in rotation mode thesis, kernel '
          + ', '.join(f"{r['thesis_kernel_ms']:.2f}" for r in rows) + ' ms per frame)')
    print('side by side in this run (kernel ms per frame; ocean ms per frame, N = '
          f"{first['grid']}; ratios to the reference path):")
    print(f"{'hull':<15}{'centroid':>9}{'clipped':>9}{'ratio':>7}{'corners':>9}{'ratio':>7}"
          f"{'ocean f64':>10}{'ocean f32':>10}{'ratio':>7}")
    for row in rows:
        print(f"{row['mesh']:<15}{row['centroid_ms']:>9.2f}{row['clipped_ms']:>9.2f}"
              f"{row['clipped_ms'] / row['centroid_ms']:>7.2f}{row['corners_ms']:>9.2f}"
              f"{row['corners_ms'] / row['centroid_ms']:>7.2f}{row['ocean64_ms']:>10.2f}"
              f"{row['ocean32_ms']:>10.2f}{row['ocean32_ms'] / row['ocean64_ms']:>7.2f}")
    print(f'(clipped: hydrostatics.waterline level, target <= {CLIPPED_TARGET:g} x the '
          'centroid rule on the cargo hull; corners: the surface sampled at every corner; '
          'ocean f32/f64: ocean.precision)')
    _precision_rows(config, quick)
    _fleet_rows(config, quick)
    for row in rows:
        target = TARGETS[row['mesh']]
        print(f"{row['mesh']}: real time x{row['rtf']:.2f} whole step "
              f"(target {target:g}: {'met' if row['rtf'] >= target else 'NOT met'}), "
              f"x{row['rtf_kernel']:.2f} without the ocean FFT; "
              f"speed-up over numpy x{row['speedup']:.0f} (target {SPEEDUP_TARGET:g}: "
              f"{'met' if row['speedup'] >= SPEEDUP_TARGET else 'NOT met'}); "
              f"kernel vs numpy after {numpy_steps} step(s): {row['agreement_m']:.1e} m; "
              f"set-up {row['setup_s']:.1f} s")
    print(_seakeeping_cost(config, quick))
    print(_froude_krylov_cost(config, quick))
