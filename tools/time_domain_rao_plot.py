"""Make docs/images/time_domain_rao.png: time-domain RAO points on Capytaine's RAO curves.

Runs the comparison of test/physics/test_time_domain_rao.py (Capytaine solved on a coarse
box mesh, the box in regular head waves with ``hydrodynamics.model: linear``) and plots the
heave and pitch amplitudes per metre of wave amplitude against the wave period.  Needs the
``seakeeping`` extra; takes a few minutes.

    .venv/bin/python tools/time_domain_rao_plot.py [OUT.png]
"""
from __future__ import annotations

import math
import pathlib
import sys

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / 'test' / 'physics'))
import test_time_domain_rao as comparison  # noqa: E402


def main(out: str) -> None:
    dataset, model = comparison.box.__wrapped__()
    shortest = max(0.5 * comparison.HEAVE_PERIOD, 2.0 * math.pi / comparison.OMEGAS[-1])
    periods = np.linspace(shortest, 3.0 * comparison.HEAVE_PERIOD, 200)
    curve = np.array([comparison.capytaine_rao(dataset, 2.0 * math.pi / t) for t in periods])
    periods_run = [getattr(t, 'values', (t,))[0] for t in comparison.PERIODS]
    points = [(t, *comparison.time_domain_rao(model, t)) for t in periods_run]
    points = np.array(points)
    print('period s   heave time domain / Capytaine (m/m)   pitch time domain / Capytaine (rad/m)')
    for t, heave, pitch in points:
        reference = comparison.capytaine_rao(dataset, 2.0 * math.pi / t)
        print(f'{t:7.2f}   {heave:.4f} / {reference[0]:.4f} ({heave / reference[0] - 1:+.1%})'
              f'   {pitch:.4f} / {reference[1]:.4f} ({pitch / reference[1] - 1:+.1%})')
    figure, axes = plt.subplots(1, 2, figsize=(9.0, 3.6))
    for axis, column, label in ((axes[0], 0, 'heave (m/m)'), (axes[1], 1, 'pitch (rad/m)')):
        axis.plot(periods, curve[:, column], color='0.3', label='Capytaine (frequency domain)')
        axis.plot(points[:, 0], points[:, 1 + column], 'o', color='C3',
                  label='ship_sim linear (time domain)')
        axis.set_xlabel('wave period (s)')
        axis.set_ylabel(label)
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle('box 10 x 4 x 2 m in regular head waves: RAO', fontsize=10)
    figure.tight_layout()
    figure.savefig(out, dpi=110)
    print(f'wrote {out}')


if __name__ == '__main__':
    default = ROOT / 'docs' / 'images' / 'time_domain_rao.png'
    main(sys.argv[1] if len(sys.argv) > 1 else str(default))
