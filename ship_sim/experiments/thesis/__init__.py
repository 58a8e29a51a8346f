"""The thesis' chapter 3 experiments in one command (``ship-sim thesis``).

Runs (every scenario from the ``config/*.yaml`` files, layered in order, plus the overrides
listed in :data:`registry.EXPERIMENTS`, and the report):

- the grid (§3.2, §3.3): ``builtin:torus`` and ``builtin:cargo`` x flat, mild, storm seas x
  four damping variants (none; PID velocity damping kappa_d = 10; angular 0.001; both);
- the PID animation (§3.4, plus a 120 s continuation), the art-directed storm (§3.7), the
  nose-heavy painting against the default one (§3.6), the two equilibrium methods (§3.5)
  against a start 1 m above rest, and the cargo ship simulated on its coarse render mesh
  against its even proxy mesh (§2.6, figs 2.2/2.3).

The thesis starts its cargo ship "too high above the water" in §3.3 (§3.5 says so); the
grid's cargo runs therefore start :data:`registry.CARGO_DROP` above the calm-water
equilibrium (``cargo.yaml`` alone would start it at rest).  The torus starts half submerged
(torus.yaml).

Outputs in ``--out DIR``: one run directory per experiment (trajectory.csv, params.yaml,
summary.json, plots), ``results.csv`` and ``results.md`` (one row per run), comparison plots,
and ``report.md`` setting every qualitative claim of the thesis beside the measured numbers,
with a verdict computed from them.

Modules: :mod:`~ship_sim.experiments.thesis.registry` (the experiments and their configs),
:mod:`~ship_sim.experiments.thesis.runner` (run one, run all, :func:`reproduce` everything),
:mod:`~ship_sim.experiments.thesis.claims` (the claims table and its evaluator),
:mod:`~ship_sim.experiments.thesis.report` (results.csv/.md and report.md) and
:mod:`~ship_sim.experiments.thesis.figures` (comparison figures, publishing to docs/thesis).
"""
