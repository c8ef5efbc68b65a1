"""Disturbance d(t) [V] of eq. (3): evaluate_into equals __call__, and constant_until
keeps its promise (d(t') == d(t) for t <= t' < T) without hiding a jump."""

from __future__ import annotations

import math

import numpy as np
import pytest

from voltage_asmc.signals.disturbance import Disturbance, Pulse, Sine, Step

N = 3
AMP = np.array([2.0, -1.0, 0.5])

CASES = {
    "none": Disturbance(N),
    "pulse": Pulse(AMP, np.array([10.0, 10.0, 3.0]), np.array([2.0, 2.0, 0.5])),
    "pulse_periodic": Pulse(AMP, np.full(N, 1.0), np.full(N, 0.3), np.array([1.0, 0.7, 2.0])),
    "step": Step(AMP, np.array([10.0, 4.0, 12.5])),
    "sine": Sine(AMP, np.full(N, 0.5), np.full(N, 0.3), np.full(N, 0.1), np.array([0, 1, 2.0])),
}
GRID = np.linspace(0.0, 14.0, 28001)  # 0.5 ms, hits every edge above exactly


@pytest.mark.parametrize("name", sorted(CASES))
def test_evaluate_into_equals_call(name):
    dist, out = CASES[name], np.empty(N)
    for t in GRID[::37]:
        np.testing.assert_array_equal(dist.evaluate_into(float(t), out), dist(float(t)))


@pytest.mark.parametrize("name", sorted(CASES))
def test_constant_until_keeps_its_promise(name):
    dist = CASES[name]
    values = dist(GRID)
    for i in range(0, len(GRID), 97):
        until = dist.constant_until(float(GRID[i]))
        assert until >= GRID[i]
        inside = (GRID >= GRID[i]) & (GRID < until)
        np.testing.assert_array_equal(
            values[inside], np.broadcast_to(values[i], values[inside].shape)
        )


@pytest.mark.parametrize(
    ("name", "t", "expected"),
    [
        ("none", 5.0, math.inf),
        ("sine", 5.0, 5.0),  # no promise: evaluated at every stage
        ("pulse", 0.0, 3.0),  # next edge: joint 3 switches on at 3 s
        ("pulse", 3.2, 3.5),
        ("pulse", 11.0, 12.0),
        ("pulse", 12.5, math.inf),
        ("pulse_periodic", 1.1, 1.3),  # on from 1.0 to 1.3 s on every joint
        ("pulse_periodic", 1.5, 1.7),  # joint 2 (period 0.7) starts again at 1.7 s
        ("step", 5.0, 10.0),
        ("step", 13.0, math.inf),
        ("pulse", 10.0 - 5e-13, 10.0 - 5e-13),  # inside the margin of an edge: no promise
    ],
)
def test_constant_until_stops_just_before_the_next_jump(name, t, expected):
    until = CASES[name].constant_until(t)
    if math.isinf(expected) or expected == t:
        assert until == expected
    else:
        assert expected - 1e-7 < until < expected  # margin 1e-9 relative
