"""The cargo ship's IMO MSC.137(76) manoeuvres (config/turning_circle.yaml, config/zigzag.yaml).

Independent truth: IMO's manoeuvrability standards -- tactical diameter at most 5 ship
lengths and advance at most 4.5 L in the 35-degree turning circle; in the 10/10 zig-zag the
first overshoot within 5 + (L/V)/2 degrees (10 <= L/V <= 30 s) and the ship answering its
rudder (the heading crosses 10 degrees each way).  Also geometry that holds for any ship: the
turn is to the side the rudder convention says (positive rudder: starboard), and the
transfer at 90 degrees is less than the tactical diameter at 180.  The run stops at 180
degrees; a second run goes on until the steady turning diameter is measured (the circle
fitted from 270 degrees on, a full turn) and checks it against what real ships do: 2-4 ship
lengths for a merchant ship at 35 degrees rudder (IMO MSC/Circ.1053, Explanatory Notes to
the Standards for Ship Manoeuvrability, which give steady turning diameters of about 2-4 L,
somewhat under the tactical diameter), at a steady speed of 0.3-0.6 of the approach speed
(the speed loss of a full-form ship in a hard-over turn as recalled from Crane, Eda &
Landsburg 1989, "Controllability", in *Principles of Naval Architecture* vol. III, SNAME;
not checked against the text).
Fewer sub-steps than the thesis' 100 and 10 frames per second (the control rate) keep it
quick; the figures are from the same functions as ``summary.json``.
"""
import math
import pathlib

import numpy as np
import pytest

from ship_sim import Config, Simulation
from ship_sim.vessel.manoeuvres import figures_of, manoeuvre_driver, ship_length

ROOT = pathlib.Path(__file__).resolve().parents[2]
QUICK = ['solver.substeps=10', 'solver.frame_rate=10.0', 'ocean.grid_size=16']


def run(scenario, until, seconds):
    """Run cargo.yaml + ``scenario`` until ``until(figures)`` or ``seconds`` of sim time."""
    config = Config.load([str(ROOT / 'config' / 'cargo.yaml'),
                          str(ROOT / 'config' / scenario)], QUICK)
    sim = Simulation(config)
    driver = manoeuvre_driver(sim)
    rows = [sim.state]
    frames = int(seconds * sim.frame_rate)
    for frame in range(frames):
        driver.before_frame()
        rows.append(sim.step(1))
        if frame % 100 == 99:
            figures = figures_from(rows, config, sim.hull)
            if until(figures):
                break
    return figures_from(rows, config, sim.hull), sim


def figures_from(states, config, hull):
    time = np.array([s.time for s in states])
    position = np.array([s.position for s in states])
    quaternions = np.array([s.orientation for s in states])
    x, y, z, w = quaternions.T
    heading = np.arctan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return figures_of(config['manoeuvre.kind'], time, position, heading,
                      config['manoeuvre.start_time'], config['manoeuvre.check_angle'],
                      ship_length(hull))


def test_cargo_turning_circle_meets_imo():
    figures, sim = run('turning_circle.yaml', lambda f: f['tactical_diameter'] is not None,
                       600.0)
    length = figures['ship_length']
    assert length == pytest.approx(160.0, rel=0.02)            # builtin:cargo, stern to stem
    assert figures['approach_speed'] == pytest.approx(7.72, rel=0.05)   # 15 knots
    assert figures['turn'] == -1.0                            # positive rudder: starboard
    assert figures['tactical_diameter'] is not None
    assert figures['tactical_diameter'] <= 5.0 * length       # IMO MSC.137(76) 5.3.1
    assert figures['advance'] <= 4.5 * length
    # merchant ships at 35 degrees turn in 2.5-4.5 L (IMO's 5 L is the upper end): a
    # diameter under 1.5 L would be a rudder far too strong for the hull
    assert figures['tactical_diameter'] > 1.5 * length
    assert figures['transfer'] < figures['tactical_diameter']  # 90 degrees: part way across
    assert figures['imo_pass'] is True
    assert np.all(np.isfinite(sim.state.position))


def test_cargo_zigzag_answers_its_rudder_within_imo_overshoot():
    figures, _ = run('zigzag.yaml', lambda f: f['second_overshoot_deg'] is not None, 900.0)
    assert figures['initial_turning_time'] is not None
    assert figures['first_overshoot_deg'] is not None
    assert figures['second_overshoot_deg'] is not None
    ratio = figures['ship_length'] / figures['approach_speed']
    limit = 10.0 if ratio < 10 else 20.0 if ratio >= 30 else 5.0 + 0.5 * ratio
    assert 0.0 <= figures['first_overshoot_deg'] <= limit
    assert figures['initial_turning_distance'] <= 2.5 * figures['ship_length']
    assert math.isfinite(figures['second_overshoot_deg'])


def test_cargo_steady_turn_has_a_ships_diameter_and_speed_loss():
    figures, sim = run('turning_circle.yaml',
                       lambda f: f['steady_turning_diameter'] is not None, 900.0)
    length = figures['ship_length']
    steady = figures['steady_turning_diameter']
    assert steady is not None
    assert 2.0 * length <= steady <= 4.0 * length
    assert steady < figures['tactical_diameter']
    speed = float(np.hypot(*sim.state.velocity[:2]))
    assert 0.3 * figures['approach_speed'] <= speed <= 0.6 * figures['approach_speed']
