"""Ocean benchmark: one grid at N = 256 and 512, 10,000 samples, and the sampler's error.

Printed (nothing asserted): construction time of the OceanSurface, time of one
``height_grid`` (one real inverse FFT), one ``height_and_rate`` (one complex inverse FFT) and
one choppy ``height_and_rate`` (batched FFT of 11 fields plus the per-node inversion), the
solver's grids of one frame (:mod:`ship_sim.ocean.frames`) at ``ocean.precision`` float64 and
float32 side by side with their ratio (consecutive frames, as the solver asks), time to
sample 10,000 points with ``OceanSurface.sample`` (bilinear on the cached grid of that time)
and with ``interpolated_heights`` (cubic Hermite in time, bilinear in space; both are the
compiled sampler of ``ship_sim/ocean/sampler.py``) for points spread over 2 km and for points
inside a 150 m x 30 m ship footprint.  Then, at the configured sea and ``solver.frame_rate``,
the error of the solver's sampler: time interpolation (vs bilinear on the exact grid at each
sub-step time) and space interpolation (vs Tessendorf's sum evaluated mode by mode at the
point); and the float32 grid's error against the exact phase after 2 h.
"""
from __future__ import annotations

import argparse
import time
from typing import Callable

import numpy as np

from ship_sim.config import Config
from ship_sim.ocean.sampler import bilinear, interpolated_heights
from ship_sim.ocean.surface import OceanSurface


def _best(func: Callable[[], object], repeats: int) -> float:
    best = float('inf')
    for _ in range(repeats):
        start = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - start)
    return best


def exact_heights(ocean: OceanSurface, x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
    """Tessendorf's sum (thesis 2.18) mode by mode at arbitrary points (slow reference)."""
    n = ocean.grid_size
    flip = (-np.arange(n)) % n
    ht = (ocean.h0 * np.exp(-1j * ocean.omega * t)
          + np.conj(ocean.h0[flip][:, flip]) * np.exp(1j * ocean.omega * t))
    keep = ht != 0
    kx, ky, amp = ocean.kx[keep], ocean.ky[keep], ht[keep]
    out = np.empty(len(x))
    for p in range(len(x)):
        out[p] = np.real(np.sum(amp * np.exp(1j * (kx * x[p] + ky * y[p]))))
    return out


def run(config: Config, args: argparse.Namespace) -> None:
    quick = bool(getattr(args, 'quick', False))
    repeats = 3 if quick else 10
    rng = np.random.default_rng(0)
    spread = rng.uniform(-1000.0, 1000.0, (2, 10_000))
    ship = np.stack([rng.uniform(-75.0, 75.0, 10_000), rng.uniform(-15.0, 15.0, 10_000)])
    out = np.empty(10_000)
    print(f"sea: {config['ocean.spectrum']} Hs {config['ocean.significant_wave_height']:g} m, "
          f"spreading {config['ocean.spreading']}, L {config['ocean.patch_size']:g} m")
    for n in (256, 512):
        start = time.perf_counter()
        ocean = OceanSurface(config.replace({'ocean.grid_size': n}))
        build = time.perf_counter() - start
        grid = _best(lambda: ocean.height_grid(1.234), repeats)
        both = _best(lambda: ocean.height_and_rate(1.234), repeats)
        choppy = OceanSurface(config.replace({'ocean.grid_size': n, 'ocean.choppiness': 1.0}))
        choppy.height_and_rate(0.0)   # compile / load from cache
        chop = _best(lambda: choppy.height_and_rate(1.234), max(repeats // 3, 1))
        print(f'N = {n}: build {build * 1e3:.1f} ms, height_grid {grid * 1e3:.2f} ms, '
              f'height_and_rate {both * 1e3:.2f} ms, choppy (lambda 1) height_and_rate '
              f'{chop * 1e3:.1f} ms')
        per_frame = {}
        for precision in ('float64', 'float32'):
            frames = OceanSurface(config.replace({'ocean.grid_size': n,
                                                  'ocean.precision': precision})
                                  ).frame_grids(float(config['solver.frame_rate']))
            frames.grids(1)                      # anchor, compile / load from cache
            counter = iter(range(2, 10 ** 9))
            per_frame[precision] = _best(lambda: frames.grids(next(counter)), repeats * 3)
        f64, f32 = per_frame['float64'], per_frame['float32']
        print(f'  solver grids per frame (ocean.precision): float64 {f64 * 1e3:.2f} ms, '
              f'float32 {f32 * 1e3:.2f} ms (recurrence + complex64 FFT), ratio {f32 / f64:.2f}')
        ocean.sample(0.0, 0.0, 2.0)   # cache the grid at t = 2
        e0, r0 = ocean.height_and_rate(2.0)
        e1, r1 = ocean.height_and_rate(2.05)
        interpolated_heights(e0, r0, e1, r1, 2.0, 2.05, ocean.cell_size, spread[0], spread[1],
                             2.02, out)   # compile / load from cache
        for label, pts in (('spread over 2 km', spread), ('150 m x 30 m footprint', ship)):
            t_np = _best(lambda: ocean.sample(pts[0], pts[1], 2.0), repeats)
            t_nb = _best(lambda: interpolated_heights(e0, r0, e1, r1, 2.0, 2.05,
                                                      ocean.cell_size, pts[0], pts[1], 2.02,
                                                      out), repeats)
            print(f'  10,000 points {label}: OceanSurface.sample {t_np * 1e3:.3f} ms, '
                  f'interpolated_heights {t_nb * 1e3:.3f} ms '
                  f'({t_nb / 1e4 * 1e9:.0f} ns/point)')

    ocean = OceanSurface(config)
    fps = float(config['solver.frame_rate'])
    sub = int(config['solver.substeps'])
    t0, t1 = 10.0, 10.0 + 1.0 / fps
    e0, r0 = ocean.height_and_rate(t0)
    e1, r1 = ocean.height_and_rate(t1)
    pts = spread[:, :2000]
    worst_time = 0.0
    for t in np.linspace(t0, t1, min(sub, 20) + 1)[1:-1]:
        approx = interpolated_heights(e0, r0, e1, r1, t0, t1, ocean.cell_size, pts[0], pts[1],
                                      t, out[:2000])
        exact = bilinear(ocean.height_grid(t), ocean.cell_size, pts[0], pts[1])
        worst_time = max(worst_time, float(np.max(np.abs(approx - exact))))
    print(f'sampler error at {fps:g} fps, N = {ocean.grid_size}, Hs {ocean.hs_spectral:g} m: '
          f'time (Hermite vs exact grid at sub-step times) max {worst_time:.2e} m')
    m = 100 if quick else 300
    tm = 0.5 * (t0 + t1)
    approx = interpolated_heights(e0, r0, e1, r1, t0, t1, ocean.cell_size, pts[0, :m],
                                  pts[1, :m], tm, out[:m])
    exact = exact_heights(ocean, pts[0, :m], pts[1, :m], tm)
    err = np.abs(approx - exact)
    print(f'  total (vs Tessendorf sum at the point, {m} points): max {err.max():.2e} m, '
          f'rms {np.sqrt(np.mean(err ** 2)):.2e} m (surface std {ocean.hs_grid / 4:.3f} m)')
    late = 2 * 3600 * int(fps) + 63                   # 2 h, the frame farthest from its anchor
    fast = OceanSurface(config.replace({'ocean.precision': 'float32'})).frame_grids(fps)
    exact = OceanSurface(config.replace({'ocean.precision': 'float64'}))
    drift = np.max(np.abs(fast.grids(late)[0] - exact.height_and_rate(late / fps)[0]))
    print(f'float32 grid (recurrence + complex64) vs exact phase at frame {late} '
          f'({late / fps:.0f} s): max {drift:.2e} m')
