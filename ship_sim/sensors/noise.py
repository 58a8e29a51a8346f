"""Discrete noise of a sensor sampled at a fixed rate (no ROS here).

A continuous white noise of density ``N`` (unit/sqrt(Hz)) sampled at ``rate`` Hz has the
per-sample standard deviation ``N * sqrt(rate)``; a bias driven by a white noise of density
``K`` (a random walk) moves by ``K * sqrt(dt)`` per sample of interval ``dt = 1 / rate``.
"""
from __future__ import annotations

import math

import numpy as np


def white_sigma(density: float, rate: float) -> float:
    """Per-sample standard deviation of white noise of ``density`` sampled at ``rate`` Hz."""
    return float(density) * math.sqrt(float(rate))


def random_walk_step(density: float, rate: float) -> float:
    """Standard deviation of one random-walk step of ``density`` over ``dt = 1 / rate``."""
    return float(density) * math.sqrt(1.0 / float(rate))


def seed_streams(seed: int, count: int) -> list[np.random.SeedSequence]:
    """``count`` independent seeds for ``numpy.random.default_rng`` from one seed (one per
    sensor: enabling one sensor does not change the samples of another)."""
    return np.random.SeedSequence(seed).spawn(count)
