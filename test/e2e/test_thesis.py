"""`ship-sim thesis` end to end with a tiny frame count, and the claim verdict rules."""
import csv
import json
import subprocess
import sys

import pytest

from ship_sim.experiments.thesis import claims, registry


def _thesis(out, *extra):
    return subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'thesis', '--out', str(out), '--frames', '6',
         '--substeps', '4', '--jobs', '2', *extra], capture_output=True, text=True,
        timeout=600)


@pytest.fixture(scope='module')
def tiny_run(tmp_path_factory):
    """Every experiment, 6 frames of 4 sub-steps, without the PNGs (plotted below)."""
    out = tmp_path_factory.mktemp('thesis')
    return out, _thesis(out, '--no-plots')


def test_every_experiment_runs_and_lands_in_the_tables(tiny_run):
    out, result = tiny_run
    assert result.returncode == 0, result.stdout + result.stderr
    with open(out / 'results.csv', newline='') as stream:
        rows = list(csv.DictReader(stream))
    names = [r['name'] for r in rows]
    assert names == [e.name for e in registry.EXPERIMENTS]
    assert len([e for e in registry.EXPERIMENTS if e.group == 'grid']) == 24
    scale = {e.name: e.frames_scale for e in registry.EXPERIMENTS}
    for row in rows:
        assert row['error'] == ''
        frames = round(6 * scale[row['name']]) + 1   # frame 0 plus the steps
        assert int(row['frames']) == frames
        assert row['substeps'] == '4'
        summary = json.loads((out / row['name'] / 'summary.json').read_text())
        assert summary['frames'] == frames
        assert (out / row['name'] / 'trajectory.csv').read_text().count('\n') == frames + 1
        assert not (out / row['name'] / 'motion.png').exists()   # --no-plots
    markdown = (out / 'results.md').read_text()
    assert all(f'| {name} |' in markdown for name in names)


def test_report_sets_every_claim_beside_numbers_and_a_verdict(tiny_run):
    out, _ = tiny_run
    report = (out / 'report.md').read_text()
    for claim in claims.CLAIMS:
        line = next(line for line in report.splitlines() if claim.text in line)
        assert line.rstrip().endswith(('| holds |', '| **does not hold** |',
                                       '| not measured |'))


def test_plots_and_comparison_figures(tmp_path):
    result = _thesis(tmp_path, '--only', 'torus-flat', 'equilibrium', '--publish',
                     tmp_path / 'docs')
    assert result.returncode == 0, result.stdout + result.stderr
    assert '[ 7/7]' in result.stdout
    for name in ('torus-flat-none', 'equilibrium-damping'):
        for png in ('motion.png', 'forces.png', 'track.png'):
            assert (tmp_path / name / png).stat().st_size > 1000
    assert (tmp_path / 'torus_damping.png').exists() and (tmp_path / 'equilibrium.png').exists()
    report = (tmp_path / 'report.md').read_text()
    assert '![equilibrium.png](equilibrium.png)' in report
    assert 'not measured' in report   # the runs left out are reported as such
    assert not (tmp_path / 'cargo_damping.png').exists()   # no cargo grid run here
    published = sorted(p.name for p in (tmp_path / 'docs').iterdir())
    assert published == ['equilibrium.png', 'report.md', 'results.csv', 'results.md',
                         'torus_damping.png']


def _rows(**overrides):
    """Synthetic results rows: names -> values for the claims under test."""
    base = {name: {'name': name} for name in (e.name for e in registry.EXPERIMENTS)}
    for key, value in overrides.items():
        name, column = key.split('__')
        base[name.replace('_', '-')][column] = value
    return list(base.values())


def _verdict(rows, text):
    return next(v for c, v, _ in claims.evaluate_claims(rows) if c.text.startswith(text))


def test_verdicts_follow_the_numbers():
    bouncing = _rows(torus_flat_none__quarters_heave_amplitude_early=0.2,
                     torus_flat_none__quarters_heave_amplitude_late=0.19)
    assert _verdict(bouncing, 'The undamped torus on flat water bounces') is True
    decayed = _rows(torus_flat_none__quarters_heave_amplitude_early=0.2,
                    torus_flat_none__quarters_heave_amplitude_late=0.01)
    assert _verdict(decayed, 'The undamped torus on flat water bounces') is False
    nose = _rows(cargo_mild_nose_heavy__pitch_mean=2.0,
                 cargo_mild_default_painting__pitch_mean=0.1)
    assert _verdict(nose, 'A nose-heavy painting') is True
    level = _rows(cargo_mild_nose_heavy__pitch_mean=0.2,
                  cargo_mild_default_painting__pitch_mean=0.1)
    assert _verdict(level, 'A nose-heavy painting') is False
    lag_only = _rows(pid_animation__tracking_max_lag=300.0,
                     pid_animation__tracking_max_overshoot=0.0,
                     pid_animation__tracking_lag_frame=500,
                     pid_animation__tracking_overshoot_frame=0)
    assert _verdict(lag_only, 'The PID animation lags') is True
    assert _verdict(lag_only, '... then overshoots') is False
    assert _verdict(_rows(), 'A nose-heavy painting') is None  # not measured


def test_bad_arguments_are_user_errors(tmp_path):
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'thesis', '--out', str(tmp_path), '--frames',
         '0'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and '--frames' in result.stderr
    result = subprocess.run(
        [sys.executable, '-m', 'ship_sim.cli', 'thesis', '--out', str(tmp_path), '--only',
         'no-such-run'], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and 'matches no experiment' in result.stderr
