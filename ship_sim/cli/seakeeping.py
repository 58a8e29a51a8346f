"""``ship-sim seakeeping``: the hull's hydrodynamic database and its frequency-domain report.

``--prepare`` solves the database with Capytaine (the ``seakeeping`` extra; minutes, with a
progress bar) and writes it to the cache (or ``--out FILE.nc``); without it the database is the
shipped one of a builtin hull or the cached one, checked by its key.  ``--json`` prints the
natural periods with added mass (coupled linear theory), damping ratios and the RAOs of heave,
roll and pitch against period and heading (:mod:`ship_sim.seakeeping.frequency`) and Ikeda's
viscous roll damping from the hull form (:mod:`ship_sim.seakeeping.ikeda`); ``--plot
FILE.png`` draws the RAOs.  ``--coefficients FILE`` reads a user's own coefficients instead
(a Capytaine NetCDF dataset), without the key check.
"""
from __future__ import annotations

import argparse
import json
import shlex
import sys

from tqdm import tqdm

from ship_sim.config import Config
from ship_sim.errors import ParameterError
from ship_sim.seakeeping import database


def _torus_band() -> str:
    (low, high), count = database.band('builtin:torus')
    return f'{count} over {low:g}-{high:g}'


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--prepare', action='store_true',
                        help='Solve the database with Capytaine and write it (cache or --out).')
    parser.add_argument('--out', metavar='FILE.nc', default=None,
                        help='With --prepare: write the database here instead of the cache.')
    parser.add_argument('--force', action='store_true',
                        help='With --prepare: solve again even if a valid file exists.')
    parser.add_argument('--frequencies', type=int, default=None,
                        metavar='N', help='With --prepare: number of wave frequencies '
                        f'(default {database.N_FREQUENCIES}, evenly over '
                        f'{database.BAND[0]:g}-{database.BAND[1]:g} sqrt(g/L); builtin:torus '
                        f'{_torus_band()}).')
    parser.add_argument('--headings', type=int, default=database.N_HEADINGS, metavar='N',
                        help=f'With --prepare: number of wave headings over 360 degrees '
                             f'(default {database.N_HEADINGS}).')
    parser.add_argument('--coefficients', metavar='FILE', default=None,
                        help="Use a user's own coefficients (a Capytaine NetCDF dataset) "
                             'instead of the database, without the key check.')
    parser.add_argument('--json', action='store_true',
                        help='Print natural periods, damping ratios and RAOs as JSON.')
    parser.add_argument('--plot', metavar='FILE.png', default=None,
                        help='Plot the heave, roll and pitch RAOs against period.')


def _command(args: argparse.Namespace) -> str:
    words = ['ship-sim', 'seakeeping', '--prepare']
    for path in args.params_file:
        words += ['--params-file', path]
    for item in args.assignments:
        words += ['--set', item]
    if args.frequencies is not None:
        words += ['--frequencies', str(args.frequencies)]
    if args.headings != database.N_HEADINGS:
        words += ['--headings', str(args.headings)]
    if args.out:
        words += ['--out', args.out]
    return ' '.join(shlex.quote(w) for w in words)


def run(args: argparse.Namespace, config: Config) -> int:
    if (args.frequencies is not None and args.frequencies < 4) or args.headings < 1:
        given = 'the default' if args.frequencies is None else args.frequencies
        raise ParameterError(f'--frequencies expects at least 4 and --headings at least 1, got '
                             f'{given} and {args.headings}.')
    if args.coefficients:
        problem = database.hull_problem(config)
        db = database.read_user_coefficients(args.coefficients, problem)
        print(f"seakeeping: coefficients from '{args.coefficients}' (not key-checked).",
              file=sys.stderr)
    elif args.prepare:
        database.require_capytaine()  # before the progress bar
        problem = database.hull_problem(config)
        omegas = database.default_frequencies(problem, args.frequencies)
        headings = database.default_headings(args.headings)
        bar = tqdm(total=len(omegas) + 1, desc=f'Capytaine {problem.name}', unit='freq',
                   file=sys.stderr)

        def progress(done: int, total: int) -> None:
            bar.update(done - bar.n)

        db, path = database.prepare(config, omegas=omegas, headings=headings, out=args.out,
                                    command=_command(args), progress=progress,
                                    force=args.force)
        bar.close()
        print(f"seakeeping: database '{path}' (key {db.key}).", file=sys.stderr)
    else:
        db, sentence = database.find(config)
        if db is None:
            raise ParameterError(sentence)
        print(f'seakeeping: using {sentence}', file=sys.stderr)
    if args.json or args.plot or not args.prepare:
        from ship_sim.seakeeping import frequency  # scipy fits: only when reporting
        report = frequency.report(db)
        if not args.coefficients:
            from ship_sim.seakeeping import ikeda
            report['roll_damping_ikeda'] = ikeda.report(
                config, db, report['natural_periods']['roll'])
        if args.plot:
            frequency.plot(db, report, args.plot)
        if args.json:
            print(json.dumps(report, indent=1))
        elif not args.prepare:
            print(frequency.summary(report))
    return 0
