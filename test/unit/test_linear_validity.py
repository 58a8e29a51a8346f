"""Where the default ``hydrodynamics.model: linear`` applies (docs/seakeeping.md, "Validity").

Linear Froude-Krylov forces on the nonlinear still-water restoring hold while the hull stays
below its still-water waterline; the default uses them only where the sea's highest expected
crest stays below the draft, and runs the thesis' model elsewhere, saying why in one sentence.
Truth: the highest of N Rayleigh-distributed crests, sqrt(2 ln N) sigma with 4 sigma = H_s
(Longuet-Higgins 1952), and a regular wave's own amplitude.
"""
import math

import pytest

from ship_sim import Config, Simulation
from ship_sim.ocean.surface import OceanSurface
from ship_sim.seakeeping import timedomain

SMALL_SEA = {'ocean.grid_size': 64, 'solver.substeps': 5}


def test_highest_crest_of_a_gaussian_sea_is_longuet_higginss():
    config = Config({'ocean.grid_size': 64})
    crest = timedomain.highest_crest(OceanSurface(config))
    hs = float(config['ocean.significant_wave_height'])
    assert crest == pytest.approx(math.sqrt(2.0 * math.log(1000.0)) * hs / 4.0, rel=0.02)


def test_highest_crest_of_a_regular_wave_is_its_amplitude():
    config = Config({'ocean.spectrum': 'regular', 'ocean.wave_amplitude': 0.3,
                     'ocean.wave_period': 6.0, 'ocean.patch_size': 393.049,
                     'ocean.grid_size': 64})
    assert timedomain.highest_crest(OceanSurface(config)) == pytest.approx(0.3, rel=1e-9)


def test_the_default_is_linear_on_the_box_and_the_cargo_ship():
    assert Config()['hydrodynamics.model'] == 'linear'
    for mesh in ('builtin:box', 'builtin:cargo'):
        sim = Simulation(Config({**SMALL_SEA, 'ship.mesh': mesh}))
        assert sim.hydrodynamics_note == '' and sim.hydrodynamics is not None, mesh


def test_a_sea_higher_than_the_draft_runs_thesis_and_says_why():
    sim = Simulation(Config(SMALL_SEA))            # the torus, draft 0.17 m, H_s 0.54 m
    assert sim.hydrodynamics is None
    note = sim.hydrodynamics_note
    assert note.startswith('hydrodynamics.model linear unavailable: the sea')
    assert "0.17 m draft of 'builtin:torus'" in note and note.endswith('using thesis.')
    assert note.count('. ') == 0                    # one sentence
    storm = Simulation(Config({**SMALL_SEA, 'ship.mesh': 'builtin:box',
                               'ocean.significant_wave_height': 2.0}))
    assert storm.hydrodynamics is None and "draft of 'builtin:box'" in storm.hydrodynamics_note


def test_nonlinear_froude_krylov_lifts_the_limit():
    sim = Simulation(Config({**SMALL_SEA, 'hydrodynamics.froude_krylov': 'nonlinear'}))
    assert sim.hydrodynamics is not None and sim.hydrodynamics_note == ''


def test_the_run_summary_says_which_model_ran(tmp_path):
    from ship_sim.io.summary import SummaryWriter
    for mesh, model in (('builtin:torus', 'thesis'), ('builtin:box', 'linear')):
        sim = Simulation(Config({**SMALL_SEA, 'ship.mesh': mesh}))
        writer = SummaryWriter()
        writer.open(str(tmp_path), sim)
        for _ in range(3):
            writer.write(sim.step(1))
        writer.close()
        assert writer.summary['hydrodynamics']['model'] == model
        assert (writer.summary['hydrodynamics']['note'] == '') == (model == 'linear')
