"""``ship-sim hydrostatics``: calm-water equilibrium and hydrostatic report of the configured hull.

The pose is the direct calm-water solve of :mod:`ship_sim.hull.equilibrium` with the exact clipped
force (``--method half_period`` / ``damping`` run the thesis' §3.5 simulations instead).
``--json`` prints exactly the keys of :data:`ship_sim.hull.equilibrium.REPORT_KEYS` (a period is
``null`` when the hull is unstable in that direction); ``--export-mesh PATH`` writes the
simulation mesh in the equilibrium pose, world frame, in the format of PATH's extension.
"""
from __future__ import annotations

import argparse
import json
import os

import trimesh

from ship_sim.config import Config
from ship_sim.dynamics.equilibrium import find_equilibrium, METHODS
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.hull.equilibrium import EquilibriumReport
from ship_sim.hull.hydrostatics import world_vertices
from ship_sim.hull.loading import load_hull

EXPORT_EXTENSIONS = ('.stl', '.obj', '.ply', '.off', '.glb')


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--json', action='store_true',
                        help='Print the report as one JSON object (SI units).')
    parser.add_argument('--export-mesh', metavar='PATH', default=None,
                        help='Write the simulation mesh in the equilibrium pose, world frame '
                             f"({', '.join(EXPORT_EXTENSIONS)} by extension).")
    parser.add_argument('--method', choices=METHODS, default='direct',
                        help="'direct' root-finding (default), or the thesis' 3.5 methods: "
                             "'half_period' averaging, 'damping' (strong PID damping).")
    parser.add_argument('--force-method', choices=('clipped', 'centroid'), default='clipped',
                        help="Pressure force used to find the pose (default 'clipped', "
                             "exact); 'centroid' is the thesis' rule (2.19).")


def _table(report: EquilibriumReport, name: str) -> str:
    def vec(v) -> str:
        return '[' + ', '.join(f'{x:.4f}' for x in v) + ']'

    def num(value: float, fmt: str) -> str:
        return format(value, fmt) if value == value else 'n/a'

    rows = [
        ('hull', name, ''),
        ('mass', f'{report.mass:.6g}', 'kg'),
        ('draft', f'{report.draft:.4f}', 'm'),
        ('displaced volume', f'{report.displaced_volume:.6g}', 'm^3'),
        ('waterplane area', f'{report.waterplane_area:.6g}', 'm^2'),
        ('centre of mass', vec(report.center_of_mass), 'm'),
        ('centre of buoyancy', vec(report.center_of_buoyancy), 'm'),
        ('roll, pitch', f'{report.roll:.6f}, {report.pitch:.6f}', 'rad'),
        ('KB, KG', f'{report.kb:.4f}, {report.kg:.4f}', 'm'),
        ('BM transverse, longitudinal',
         f'{report.bm_transverse:.4f}, {report.bm_longitudinal:.4f}', 'm'),
        ('GM transverse', f'{report.gm_transverse:.4f}', 'm'),
        ('GM longitudinal', f'{report.gm_longitudinal:.4f}', 'm'),
        ('heave period', num(report.heave_period, '.4f'), 's'),
        ('roll period', num(report.roll_period, '.4f'), 's'),
        ('pitch period', num(report.pitch_period, '.4f'), 's'),
        ('method', f'{report.method} ({report.force_method} force)', ''),
    ]
    width = max(len(r[0]) for r in rows)
    return '\n'.join(f'{label:<{width}}  {value} {unit}'.rstrip() for label, value, unit in rows)


def export_mesh(path: str, hull, report: EquilibriumReport) -> None:
    """Write ``hull``'s simulation mesh in the report's pose (world frame) to ``path``."""
    ext = os.path.splitext(path)[1].lower()
    if ext not in EXPORT_EXTENSIONS:
        raise ParameterError(f'--export-mesh expects a path ending in '
                             f"{', '.join(EXPORT_EXTENSIONS)}, got '{path}'.")
    vertices = world_vertices(hull, report.position, report.orientation)
    mesh = trimesh.Trimesh(vertices, hull.faces, process=False)
    try:
        mesh.export(path)
    except OSError as error:
        raise ShipSimError(f"--export-mesh cannot write '{path}' ({error.strerror}).") from None


def run(args: argparse.Namespace, config: Config) -> int:
    hull = load_hull(config)
    report = find_equilibrium(config, hull, method=args.method, force_method=args.force_method)
    if args.export_mesh:
        export_mesh(args.export_mesh, hull, report)
    if args.json:
        print(json.dumps(report.as_dict()))
    else:
        print(_table(report, hull.name))
        if args.export_mesh:
            print(f'mesh written to {args.export_mesh}')
    return 0
