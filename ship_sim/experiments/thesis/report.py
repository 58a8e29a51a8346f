"""The thesis runs' tables (``results.csv``, ``results.md``) and ``report.md``.

``results.csv`` holds every column of every results row (floats to 6 significant digits);
:func:`read_results` reads it back into rows of the kind the runner returns, so
``results.md`` and ``report.md`` can be written again from a committed ``results.csv``
(``docs/thesis``).  Both Markdown files are functions of the rows alone.
"""
from __future__ import annotations

from collections import Counter
import csv
import math
import os
from typing import Any, Sequence

from ship_sim.experiments.thesis.claims import evaluate_claims
from ship_sim.experiments.thesis.registry import CARGO_DROP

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

# Where report.md says the rules live.  The committed docs/thesis/report.md names the module
# the claims lived in when it was generated; the text stays so that regenerating it from
# docs/thesis/results.csv reproduces it byte for byte.
CLAIMS_SOURCE = '`ship_sim/thesis.py`, `CLAIMS`'


def _cell(row: dict, column: str, fmt: str) -> str:
    value = row.get(column)
    if value is None or value == '':
        return '—'
    try:
        return fmt.format(value)
    except (TypeError, ValueError):
        return str(value)


def _csv_value(value: Any) -> Any:
    if isinstance(value, float):
        return '' if not math.isfinite(value) else f'{value:.6g}'
    return '' if value is None else value


def _parse_csv_value(text: str) -> Any:
    """The inverse of :func:`_csv_value`: '' -> None, then bool, int, float or the text."""
    if text == '':
        return None
    if text in ('True', 'False'):
        return text == 'True'
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_results(path: str) -> list[dict[str, Any]]:
    """Rows of a ``results.csv`` (every column, in file order; empty cells are None)."""
    with open(path, newline='', encoding='utf-8') as stream:
        return [{key: _parse_csv_value(text) for key, text in row.items()}
                for row in csv.DictReader(stream)]


def settings_line(rows: list[dict[str, Any]]) -> str:
    """'Frames per run: ... at 20 fps; solver sub-steps per frame: ...' of the rows."""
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


def write_results(rows: list[dict[str, Any]], out_root: str) -> tuple[str, str]:
    """results.csv (every column) and results.md (the main columns)."""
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
        stream.write(settings_line(rows) + '\n\n')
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


def write_report(rows: list[dict[str, Any]], out_root: str,
                 figures: Sequence[str] = ()) -> str:
    """report.md: every claim, the numbers beside it and the verdict computed from them."""
    results = evaluate_claims(rows)
    held = sum(1 for _, v, _ in results if v is True)
    failed = sum(1 for _, v, _ in results if v is False)
    path = os.path.join(out_root, 'report.md')
    with open(path, 'w', encoding='utf-8') as stream:
        stream.write("# The thesis' chapter 3 claims against the runs\n\n")
        stream.write(settings_line(rows) + ' Generated by `ship-sim thesis`; every verdict '
                     'below is computed from the numbers in `results.csv` by the rule stated '
                     f'beside it ({CLAIMS_SOURCE}).\n\n')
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
