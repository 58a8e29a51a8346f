"""``ship-sim ocean``: statistics of the configured FFT ocean and one height grid.

``--json`` prints one object: ``hs_spectral`` (4 sqrt(m0) of the continuous spectrum),
``hs_grid`` (of the discrete spectrum on the grid), ``hs_measured`` (4 x the standard deviation
of the grid at ``--time``), ``peak_period`` (s, null for a flat sea), ``grid_size``,
``patch_size`` (m), and with ``--omega W1,W2,...`` also ``omega`` (rad/s) and
``spectral_density`` (one-sided S(omega), m^2 s/rad).  ``--save PATH.npy`` writes the grid at
``--time`` as float64, row i along y, column j along x, cell (i, j) at x = j L/N, y = i L/N,
world heights including ``ocean.sea_level`` (what ``OceanSurface.sample`` returns there).
"""
from __future__ import annotations

import argparse
import json
import math
from typing import Any

import numpy as np

from ship_sim.config import Config
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.ocean.surface import OceanSurface


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--json', action='store_true',
                        help='Print one JSON object instead of a summary.')
    parser.add_argument('--time', default='0', metavar='T',
                        help='Evaluation time in seconds (default 0).')
    parser.add_argument('--omega', default=None, metavar='W1,W2,...',
                        help='Also report S(omega) (m^2 s/rad) at these rad/s.')
    parser.add_argument('--save', default=None, metavar='PATH.npy',
                        help='Write the N x N height grid (float64, row along y).')


def _parse_time(text: Any) -> float:
    try:
        t = float(text)
    except (TypeError, ValueError):
        raise ParameterError(f'--time expects a number of seconds, got {text!r}.') from None
    if not math.isfinite(t):
        raise ParameterError(f'--time expects a finite number of seconds, got {text!r}.')
    return t


def _parse_omega(text: str) -> np.ndarray:
    try:
        values = [float(part) for part in text.split(',') if part.strip()]
    except ValueError:
        raise ParameterError(
            f'--omega expects comma-separated angular frequencies in rad/s, got {text!r}.'
        ) from None
    if not values or not all(math.isfinite(v) and v >= 0.0 for v in values):
        raise ParameterError(
            f'--omega expects finite angular frequencies >= 0 rad/s, got {text!r}.')
    return np.array(values)


def _finite_or_none(value: float) -> Any:
    return float(value) if math.isfinite(value) else None


def run(args: argparse.Namespace, config: Config) -> int:
    t = _parse_time(args.time)
    omega = _parse_omega(args.omega) if args.omega is not None else None
    ocean = OceanSurface(config)
    grid = ocean.height_grid(t)
    report: dict[str, Any] = {
        'spectrum': config['ocean.spectrum'],
        'spreading': config['ocean.spreading'],
        'hs_spectral': ocean.hs_spectral,
        'hs_grid': ocean.hs_grid,
        'hs_measured': 4.0 * float(np.std(grid)),
        'peak_period': _finite_or_none(ocean.spectrum.peak_period),
        'grid_size': ocean.grid_size,
        'patch_size': ocean.patch_size,
        'cell_size': ocean.cell_size,
        'time': t,
        'seed': ocean.seed,
    }
    if omega is not None:
        report['omega'] = omega.tolist()
        report['spectral_density'] = ocean.spectrum.density(omega).tolist()
    if args.save is not None:
        try:
            with open(args.save, 'wb') as stream:
                np.save(stream, np.ascontiguousarray(grid + ocean.sea_level, dtype=np.float64))
        except OSError as error:
            raise ShipSimError(f"--save '{args.save}' cannot be written ({error.strerror}).")
        report['saved'] = args.save
    if args.json:
        print(json.dumps(report))
        return 0
    peak = report['peak_period']
    print(f"ocean: {report['spectrum']} spectrum, {report['spreading']} spreading, "
          f'N = {ocean.grid_size}, L = {ocean.patch_size:g} m (cell {ocean.cell_size:.4g} m), '
          f'seed {ocean.seed}')
    print(f"  Hs spectral {report['hs_spectral']:.4f} m, grid {report['hs_grid']:.4f} m, "
          f"measured at t = {t:g} s {report['hs_measured']:.4f} m; peak period "
          + ('none' if peak is None else f'{peak:.3f} s'))
    print(f'  height range at t = {t:g} s: {grid.min() + ocean.sea_level:.4f} .. '
          f'{grid.max() + ocean.sea_level:.4f} m (sea level {ocean.sea_level:g} m)')
    if omega is not None:
        for w, s in zip(report['omega'], report['spectral_density']):
            print(f'  S({w:g} rad/s) = {s:.6g} m^2 s/rad')
    if args.save is not None:
        print(f'  saved {args.save}')
    return 0
