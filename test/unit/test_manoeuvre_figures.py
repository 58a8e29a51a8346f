"""IMO manoeuvre figures on analytic trajectories (independent truth: circle and sine geometry).

A straight approach followed by a circle of radius R has advance R, transfer R, tactical
diameter 2 R and steady turning diameter 2 R, whatever the original course; a heading
A sin(w t) has its first 10-degree change at asin(10/A)/w and both overshoots A - 10 degrees.
"""
import math

import numpy as np
import pytest

from ship_sim.vessel.manoeuvres import (figures_of, fit_circle, imo_criteria, RudderSchedule,
                                        turning_circle_figures, zigzag_figures)


def circle_track(radius, speed, course, turn, approach=30.0, turns=1.5, dt=0.05):
    """Straight for ``approach`` s along ``course``, then a circle of ``radius`` (turn +-1)."""
    t = np.arange(0.0, approach + turns * 2 * math.pi * radius / speed, dt)
    angle = np.where(t < approach, 0.0, (t - approach) * speed / radius)  # turned so far
    straight = np.minimum(t, approach) * speed
    # in the frame of the original course: x along, y towards the turn
    along = straight + radius * np.sin(angle)
    across = radius * (1.0 - np.cos(angle))
    c, s = math.cos(course), math.sin(course)
    x = 100.0 + c * along - s * turn * across
    y = -50.0 + s * along + c * turn * across
    heading = course + turn * angle
    heading = np.arctan2(np.sin(heading), np.cos(heading))  # wrapped, as a quaternion gives
    return t, np.column_stack([x, y, np.zeros_like(x)]), heading, approach


@pytest.mark.parametrize('course, turn', [(0.0, -1.0), (1.0, 1.0), (-2.5, -1.0), (3.0, 1.0)])
def test_turning_circle_of_a_circle(course, turn):
    radius = 400.0
    t, position, heading, execute = circle_track(radius, 7.5, course, turn)
    figures = turning_circle_figures(t, position, heading, execute)
    assert figures['turn'] == turn
    # the 90 / 180 degree crossings are interpolated between samples 0.05 s (0.4 m) apart
    assert figures['advance'] == pytest.approx(radius, abs=0.05)
    assert figures['transfer'] == pytest.approx(radius, abs=0.05)
    assert figures['tactical_diameter'] == pytest.approx(2 * radius, abs=0.05)
    assert figures['steady_turning_diameter'] == pytest.approx(2 * radius, rel=1e-9)
    assert figures['time_to_90'] == pytest.approx(0.5 * math.pi * radius / 7.5, abs=1e-3)
    assert figures['time_to_180'] == pytest.approx(math.pi * radius / 7.5, abs=1e-3)


def test_a_spiral_gives_a_tactical_diameter_larger_than_the_steady_one():
    # the radius shrinks from 600 m to a steady 300 m: the real ship's approach to its circle
    t = np.linspace(0.0, 1500.0, 30001)
    rate = 7.5 / (300.0 + 300.0 * np.exp(-t / 60.0))
    heading = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    vx, vy = 7.5 * np.cos(heading), 7.5 * np.sin(heading)
    dt = np.diff(t)
    x = np.concatenate([[0.0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * dt)])
    y = np.concatenate([[0.0], np.cumsum(0.5 * (vy[1:] + vy[:-1]) * dt)])
    figures = turning_circle_figures(t, np.column_stack([x, y]), heading, 0.0)
    assert figures['steady_turning_diameter'] == pytest.approx(600.0, rel=1e-3)
    assert figures['tactical_diameter'] > figures['steady_turning_diameter']


def test_unfinished_turn_reports_none():
    t, position, heading, execute = circle_track(300.0, 7.5, 0.0, 1.0, turns=0.4)
    figures = turning_circle_figures(t, position, heading, execute)
    assert figures['advance'] == pytest.approx(300.0, abs=0.05)
    assert figures['tactical_diameter'] is None and figures['steady_turning_diameter'] is None
    straight = turning_circle_figures(t, position, np.zeros_like(t), execute)
    assert all(value is None for value in straight.values())


def test_circle_fit_is_exact_on_a_circle():
    angle = np.linspace(0.3, 2.0, 50)
    centre, radius = fit_circle(np.column_stack([3.0 + 7.0 * np.cos(angle),
                                                 -2.0 + 7.0 * np.sin(angle)]))
    assert centre == pytest.approx([3.0, -2.0]) and radius == pytest.approx(7.0)


@pytest.mark.parametrize('amplitude_deg, sign, course', [(17.0, 1.0, 0.0), (25.0, -1.0, 3.1)])
def test_zigzag_of_a_sine_heading(amplitude_deg, sign, course):
    amplitude, omega, execute = math.radians(amplitude_deg), 2 * math.pi / 200.0, 20.0
    t = np.arange(0.0, 400.0, 0.02)
    phase = np.clip(t - execute, 0.0, None) * omega
    heading = course + sign * amplitude * np.sin(phase)
    heading = np.arctan2(np.sin(heading), np.cos(heading))
    position = np.column_stack([6.0 * t, np.zeros_like(t)])
    figures = zigzag_figures(t, position, heading, execute, math.radians(10.0))
    first_time = math.asin(10.0 / amplitude_deg) / omega
    assert figures['initial_turning_time'] == pytest.approx(first_time, abs=1e-3)
    assert figures['initial_turning_distance'] == pytest.approx(6.0 * first_time, abs=1e-2)
    assert math.degrees(figures['first_overshoot']) == pytest.approx(amplitude_deg - 10.0,
                                                                     abs=1e-3)
    assert math.degrees(figures['second_overshoot']) == pytest.approx(amplitude_deg - 10.0,
                                                                      abs=1e-3)


def test_zigzag_without_reversal_reports_none():
    t = np.linspace(0.0, 100.0, 1001)
    heading = np.radians(5.0) * np.sin(t / 10.0)
    figures = zigzag_figures(t, np.zeros((len(t), 2)), heading, 0.0, math.radians(10.0))
    assert all(value is None for value in figures.values())


def test_imo_criteria_follow_the_resolution():
    assert imo_criteria('turning_circle', 100.0, 7.0) == {'advance': 450.0,
                                                          'tactical_diameter': 500.0}

    def degrees(length, name):
        return math.degrees(imo_criteria('zigzag', length, 10.0)[name])
    assert degrees(50.0, 'first_overshoot') == pytest.approx(10.0)     # L/V 5 s
    assert degrees(200.0, 'first_overshoot') == pytest.approx(15.0)    # L/V 20 s
    assert degrees(200.0, 'second_overshoot') == pytest.approx(32.5)
    assert degrees(400.0, 'second_overshoot') == pytest.approx(40.0)   # L/V 40 s
    assert imo_criteria('zigzag', 200.0, 10.0)['initial_turning_distance'] == 500.0


def test_figures_of_reports_lengths_and_the_verdict():
    t, position, heading, execute = circle_track(400.0, 7.5, 0.0, -1.0)
    result = figures_of('turning_circle', t, position, heading, execute, 0.0, 200.0)
    assert result['tactical_diameter_lengths'] == pytest.approx(4.0, abs=1e-3)
    assert result['approach_speed'] == pytest.approx(7.5, rel=1e-6)
    assert result['imo_pass'] is True
    result = figures_of('turning_circle', t, position, heading, execute, 0.0, 100.0)
    assert result['imo_pass'] is False                       # 8 L > 5 L


def test_rudder_schedule_reverses_at_the_check_angle():
    schedule = RudderSchedule('zigzag', 0.2, 10.0, math.radians(10.0))
    assert schedule.rudder(5.0, 1.0) == 0.0
    heading = 1.0
    angles = []
    for step in range(1000):                 # the ship turns the way its rudder says, 0.1/s
        rudder = schedule.rudder(10.0 + step, heading)
        angles.append(rudder)
        heading += math.radians(1.0) * (1.0 if rudder < 0 else -1.0)  # negative rudder: port
    changes = np.flatnonzero(np.diff(np.sign(angles)))
    assert len(changes) > 10
    # first reversal after 10 degrees, then every 20 degrees
    assert changes[0] == 9 and np.all(np.diff(changes) == 20)  # angles[10] is the first -
    turning = RudderSchedule('turning_circle', 0.6, 3.0)
    assert turning.rudder(2.9, 0.0) == 0.0 and turning.rudder(3.0, 0.0) == 0.6
