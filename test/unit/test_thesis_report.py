"""docs/thesis is a function of docs/thesis/results.csv: regenerating the tables and the report
from the committed results.csv gives the committed files.

``report.md`` and ``results.csv`` must come back byte for byte.  ``results.md`` too, except
where results.csv cannot decide a cell: the csv keeps 6 significant digits, and a value such
as -2673.5 formats as -2674 with '{:.4g}' while the run's -2673.49... gave -2673.  Such a cell
must be the format of a value the csv entry allows; every other cell and line must be equal.
"""
import math
import pathlib
import string

import pytest

from ship_sim.experiments.thesis import claims, figures, report

DOCS = pathlib.Path(__file__).resolve().parents[2] / 'docs' / 'thesis'


@pytest.fixture(scope='module')
def rows():
    return report.read_results(str(DOCS / 'results.csv'))


def test_read_results_gives_rows_like_the_runner(rows):
    first = rows[0]
    assert first['name'] == 'torus-flat-none' and first['frames'] == 501
    assert isinstance(first['heave_amplitude'], float) and first['finite'] is True
    assert first['error'] is None and first['rest_z'] is None   # empty cells
    assert len(rows) == 34


def test_report_md_is_regenerated_byte_for_byte(rows, tmp_path):
    path = report.write_report(rows, str(tmp_path), figures.figure_names(rows))
    assert pathlib.Path(path).read_bytes() == (DOCS / 'report.md').read_bytes()


def test_results_csv_round_trips_byte_for_byte(rows, tmp_path):
    csv_path, _ = report.write_results(rows, str(tmp_path))
    assert pathlib.Path(csv_path).read_bytes() == (DOCS / 'results.csv').read_bytes()


def _allowed_cells(value, fmt):
    """Formats of the values within half a unit of the 6th significant digit of ``value``."""
    if not isinstance(value, float) or value == 0.0:
        return {fmt.format(value)}
    half = 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - 5)
    return {fmt.format(value - half), fmt.format(value), fmt.format(value + half)}


def test_results_md_is_regenerated_wherever_results_csv_decides(rows, tmp_path):
    _, md_path = report.write_results(rows, str(tmp_path))
    ours = pathlib.Path(md_path).read_text(encoding='utf-8').splitlines()
    committed = (DOCS / 'results.md').read_text(encoding='utf-8').splitlines()
    assert len(ours) == len(committed)
    by_name = {r['name']: r for r in rows}
    for mine, theirs in zip(ours, committed):
        if mine == theirs:
            continue
        assert mine.startswith('| ') and theirs.startswith('| '), (mine, theirs)
        my_cells, their_cells = mine[2:-2].split(' | '), theirs[2:-2].split(' | ')
        assert my_cells[0] == their_cells[0] and len(my_cells) == len(their_cells)
        row = by_name[my_cells[0]]
        for (column, _, fmt), my_cell, their_cell in zip(report.TABLE, my_cells, their_cells):
            if my_cell != their_cell:
                allowed = _allowed_cells(row[column], fmt)
                assert len(allowed) > 1 and their_cell in allowed, (row['name'], column)


def test_the_figure_list_matches_the_committed_figures(rows):
    assert sorted(figures.figure_names(rows)) == sorted(p.name for p in DOCS.glob('*.png'))


# --- the claims table -----------------------------------------------------------------------

def _names(claim, rows):
    if callable(claim.metrics):
        runs = {r['name']: r for r in rows}
        return set(claim.metrics(runs))
    return set(claim.metrics)


def test_every_condition_and_template_uses_the_claims_metrics(rows):
    for claim in claims.CLAIMS:
        names = _names(claim, rows)
        for condition in claim.holds:
            left, op, *right = condition.split()
            assert left in names and op in claims.OPERATORS, (claim.text, condition)
            assert len(right) in (1, 3), condition
            terms = right[::2]
            assert all(t in names or t.startswith("'") or _is_number(t) for t in terms), (
                claim.text, condition)
        fields = {f for _, f, _, _ in string.Formatter().parse(claim.measured) if f}
        assert fields <= names, (claim.text, fields - names)
        if not callable(claim.metrics):
            for name, source in claim.metrics.items():
                if isinstance(source, claims.Derived):
                    assert set(source.of) <= names, name


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


@pytest.mark.parametrize('condition, expected', [
    ('a > 0.5 * b', True), ('a > 2 * b', False), ('a < b + 1', True), ('a <= b + 0.5', True),
    ('a >= 1.5', True), ('a == 1.5', True), ("name == 'run'", True), ("name == 'x'", False)])
def test_condition_holds(condition, expected):
    assert claims.condition_holds(condition, {'a': 1.5, 'b': 1.0, 'name': 'run'}) is expected


def test_claims_of_the_committed_runs(rows):
    verdicts = [v for _, v, _ in claims.evaluate_claims(rows)]
    assert len(verdicts) == 28 and verdicts.count(True) == 20 and verdicts.count(False) == 8
