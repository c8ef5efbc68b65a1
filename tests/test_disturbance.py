"""External disturbance d(t) [V] of the voltage equation (3) (Fig. 3: "a pulse signal").

Written-out references (per joint i):

    pulse: d_i = a_i if start_i <= t < start_i + width_i (edges: on at start, off at end),
           repeated every period_i when a period is given, 0 before start_i
    step:  d_i = a_i for t >= start_i
    sine:  d_i = offset_i + a_i sin(2 pi f_i (t - start_i) + phase_i) for t >= start_i

The loop's fast path: evaluate_into equals __call__, and constant_until keeps its promise
(d(t') == d(t) for t <= t' < T) without hiding a jump.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from voltage_asmc import ConfigError
from voltage_asmc.signals import disturbance as C
from voltage_asmc.signals.disturbance import Disturbance, Pulse, Sine, Step, make_disturbance

# exactly representable times, so that the edges are tested exactly
AMP = np.array([2.0, -1.0, 0.5])
START = np.array([0.5, 1.0, 2.0])
WIDTH = np.array([0.25, 0.5, 1.0])
PERIOD = np.array([1.0, 2.0, 4.0])


def expected_pulse(t, period=None):
    out = np.zeros(3)
    for i in range(3):
        tau = t - START[i]
        if tau >= 0 and period is not None:
            tau = tau % period[i]
        out[i] = AMP[i] if 0 <= tau < WIDTH[i] else 0.0
    return out


PULSE_TIMES = [0.0, 0.49, 0.5, 0.6, 0.75, 0.99, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0, 3.5,
               4.0, 5.5, 6.0, 6.2, 9.0]  # fmt: skip


@pytest.mark.parametrize("t", PULSE_TIMES)
def test_pulse_single(t):
    """One rectangular pulse per joint: on at t = start (inclusive), off at start + width."""
    d = Pulse(AMP, START, WIDTH)(t)
    assert d.shape == (3,)
    np.testing.assert_array_equal(d, expected_pulse(t))


def test_pulse_edges():
    """Edges of joint 0's pulse [0.5, 0.75): values just inside and outside each edge."""
    p = Pulse(AMP, START, WIDTH)
    eps = 1e-9
    assert p(0.5 - eps)[0] == 0.0
    assert p(0.5)[0] == 2.0
    assert p(0.75 - eps)[0] == 2.0
    assert p(0.75)[0] == 0.0
    assert p(100.0)[0] == 0.0  # no period: a single pulse


@pytest.mark.parametrize("t", PULSE_TIMES)
def test_pulse_periodic(t):
    """With a period the pulse repeats at start + k period; nothing before start."""
    d = Pulse(AMP, START, WIDTH, PERIOD)(t)
    np.testing.assert_array_equal(d, expected_pulse(t, PERIOD))


def test_pulse_periodic_repeats():
    """Joint 1 (start 1, width 0.5, period 2): on in [1, 1.5), [3, 3.5), [5, 5.5), ..."""
    p = Pulse(AMP, START, WIDTH, PERIOD)
    for k in range(5):
        t0 = 1.0 + 2.0 * k
        assert p(t0)[1] == -1.0
        assert p(t0 + 0.25)[1] == -1.0
        assert p(t0 + 0.5)[1] == 0.0
        assert p(t0 + 1.0)[1] == 0.0
    assert p(0.999)[1] == 0.0


def test_pulse_array_time():
    """An array t of shape (N,) gives shape (N, n), row i = d(t[i])."""
    ts = np.array(PULSE_TIMES)
    for period in (None, PERIOD):
        d = Pulse(AMP, START, WIDTH, period)(ts)
        assert d.shape == (len(ts), 3)
        np.testing.assert_array_equal(d, np.array([expected_pulse(t, period) for t in ts]))


@pytest.mark.parametrize("t", [0.0, 0.4999, 0.5, 0.9, 1.0, 1.5, 2.0, 7.0])
def test_step(t):
    """d_i = a_i for t >= start_i (inclusive), 0 before."""
    d = Step(AMP, START)(t)
    np.testing.assert_array_equal(d, np.where(t >= START, AMP, 0.0))


@pytest.mark.parametrize("t", [0.0, 0.3, 0.5, 1.0, 1.7, 2.0, 2.25, 5.0])
def test_sine(t):
    """d_i = offset_i + a_i sin(2 pi f_i (t - start_i) + phase_i) for t >= start_i, else 0."""
    freq = np.array([1.0, 0.5, 2.0])
    phase = np.array([0.0, np.pi / 2, 1.0])
    offset = np.array([0.1, 0.0, -0.2])
    d = Sine(AMP, freq, phase, offset, START)(t)
    expected = [
        offset[i] + AMP[i] * np.sin(2 * np.pi * freq[i] * (t - START[i]) + phase[i])
        if t >= START[i]
        else 0.0
        for i in range(3)
    ]
    np.testing.assert_allclose(d, expected, rtol=1e-13, atol=1e-13)


def test_sine_hand_values():
    """At t = start + 1/(4 f) the phase-0 sine reaches its peak offset + a."""
    s = Sine(np.array([2.0]), np.array([0.5]), np.array([0.0]), np.array([1.0]), np.array([3.0]))
    np.testing.assert_allclose(s(3.5), [3.0], rtol=1e-14)
    np.testing.assert_allclose(s(3.0), [1.0], rtol=1e-14)
    np.testing.assert_array_equal(s(2.99), [0.0])


def test_no_disturbance():
    """type: none gives d = 0 of shape (n,) or (N, n)."""
    d = make_disturbance(C.NoDisturbance(type="none"), 4)
    assert type(d) is Disturbance
    np.testing.assert_array_equal(d(1.0), np.zeros(4))
    np.testing.assert_array_equal(d(np.arange(5.0)), np.zeros((5, 4)))


def test_make_pulse_from_config_defaults():
    """The project default (docs/errata.md#decision-disturbance): 2 V on every motor, 10-12 s."""
    d = make_disturbance(C.PulseDisturbance(type="pulse"), 3)
    assert isinstance(d, Pulse) and d.period is None
    np.testing.assert_array_equal(d(9.999), np.zeros(3))
    np.testing.assert_array_equal(d(10.0), np.full(3, 2.0))
    np.testing.assert_array_equal(d(11.999), np.full(3, 2.0))
    np.testing.assert_array_equal(d(12.0), np.zeros(3))


def test_make_pulse_from_config_per_joint_and_period():
    """Per-joint lists and an optional scalar period broadcast to every joint."""
    cfg = C.PulseDisturbance(type="pulse", amplitude=list(AMP), start=list(START),
                             width=list(WIDTH), period=list(PERIOD))  # fmt: skip
    d = make_disturbance(cfg, 3)
    for t in PULSE_TIMES:
        np.testing.assert_array_equal(d(t), expected_pulse(t, PERIOD))
    d = make_disturbance(C.PulseDisturbance(type="pulse", start=1.0, width=1.0, period=3.0), 2)
    np.testing.assert_array_equal(d.period, [3.0, 3.0])
    np.testing.assert_array_equal(d(4.5), [2.0, 2.0])
    np.testing.assert_array_equal(d(3.5), [0.0, 0.0])


def test_make_step_and_sine_from_config():
    """step and sine configs build Step / Sine with per-joint values."""
    step = make_disturbance(C.StepDisturbance(type="step", amplitude=[1.0, -2.0], start=1.0), 2)
    assert isinstance(step, Step)
    np.testing.assert_array_equal(step(1.0), [1.0, -2.0])
    np.testing.assert_array_equal(step(0.5), [0.0, 0.0])
    sine = make_disturbance(
        C.SineDisturbance(type="sine", amplitude=1.0, frequency=[1.0, 0.25], start=0.0), 2
    )
    assert isinstance(sine, Sine)
    np.testing.assert_allclose(sine(1.0), [0.0, 1.0], atol=1e-14)


@pytest.mark.parametrize(
    "cfg, field",
    [
        (C.PulseDisturbance(type="pulse", amplitude=[1.0, 2.0]), "disturbance.amplitude"),
        (C.PulseDisturbance(type="pulse", period=[1.0, 2.0, 3.0, 4.0]), "disturbance.period"),
        (C.StepDisturbance(type="step", start=[0.0, 1.0]), "disturbance.start"),
        (C.SineDisturbance(type="sine", frequency=[1.0, 2.0]), "disturbance.frequency"),
    ],
)
def test_make_disturbance_wrong_length(cfg, field):
    """A per-joint list of the wrong length raises ConfigError naming the field."""
    with pytest.raises(ConfigError) as info:
        make_disturbance(cfg, 3)
    assert info.value.field == field
    assert field in str(info.value)


# ------------------------------------------------------ evaluate_into, constant_until

N = 3
SIGNALS = {
    "none": Disturbance(N),
    "pulse": Pulse(AMP, np.array([10.0, 10.0, 3.0]), np.array([2.0, 2.0, 0.5])),
    "pulse_periodic": Pulse(AMP, np.full(N, 1.0), np.full(N, 0.3), np.array([1.0, 0.7, 2.0])),
    "step": Step(AMP, np.array([10.0, 4.0, 12.5])),
    "sine": Sine(AMP, np.full(N, 0.5), np.full(N, 0.3), np.full(N, 0.1), np.array([0, 1, 2.0])),
}
GRID = np.linspace(0.0, 14.0, 28001)  # 0.5 ms, hits every edge above exactly


@pytest.mark.parametrize("name", sorted(SIGNALS))
def test_evaluate_into_equals_call(name):
    dist, out = SIGNALS[name], np.empty(N)
    for t in GRID[::37]:
        np.testing.assert_array_equal(dist.evaluate_into(float(t), out), dist(float(t)))


@pytest.mark.parametrize("name", sorted(SIGNALS))
def test_constant_until_keeps_its_promise(name):
    dist = SIGNALS[name]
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
    until = SIGNALS[name].constant_until(t)
    if math.isinf(expected) or expected == t:
        assert until == expected
    else:
        assert expected - 1e-7 < until < expected  # margin 1e-9 relative


# ---------------------------------------- edges of constant_until, built inside the tests


def test_sine_evaluate_into_is_the_formula_with_per_joint_frequencies():
    """d = offset + a sin(2 pi f (t - start) + phase) for t >= start, 0 before, with a
    different frequency on every joint; evaluate_into gives the same bits as __call__."""
    a, f, ph = np.array([2.0, -1.0, 0.5]), np.array([0.5, 2.0, 3.0]), np.array([0.3, 0.0, 1.0])
    off, start = np.array([0.1, 0.0, -0.2]), np.array([0.0, 1.0, 2.0])
    sine, out = Sine(a, f, ph, off, start), np.empty(3)
    for t in (0.0, 0.7, 1.0, 1.9, 2.5, 4.25):
        want = np.where(t >= start, off + a * np.sin(2 * np.pi * f * (t - start) + ph), 0.0)
        np.testing.assert_allclose(sine(t), want, rtol=1e-14, atol=1e-15)
        assert sine.evaluate_into(t, out) is out
        np.testing.assert_array_equal(out, sine(t))


def test_sine_evaluate_into_allocates_nothing():
    """The loop evaluates a sine at every RK4 stage: into preallocated buffers only."""
    from allocation import peak_allocation

    n = 100_000
    ones = np.ones(n)
    sine, out = Sine(ones, 2 * ones, 0 * ones, 0 * ones, 0 * ones), np.empty(n)
    assert peak_allocation(lambda: sine.evaluate_into(0.3, out)) < out.nbytes / 10


def test_every_kind_knows_its_number_of_joints():
    three = np.ones(3)
    for dist in (Disturbance(3), Pulse(three, three, three), Step(three, three),
                 Sine(three, three, three, three, three)):  # fmt: skip
        assert dist.n == 3 and dist.evaluate_into(5.0, np.empty(3)).shape == (3,)


def test_a_periodic_pulse_shorter_than_a_second_repeats():
    """period 0.5 s, width 0.1 s from t = 0: on for tau mod 0.5 < 0.1."""
    p = Pulse(np.array([1.0]), np.array([0.0]), np.array([0.1]), np.array([0.5]))
    for t, on in ((0.05, 1.0), (0.3, 0.0), (0.55, 1.0), (0.75, 0.0), (0.5, 1.0)):
        assert p(t)[0] == on, t


def _margin(edge: float) -> float:
    """constant_until stops 1e-9 relative (at least 1e-9 s) before a jump."""
    return edge - 1e-9 * max(1.0, abs(edge))


def test_constant_until_exactly_at_the_edges():
    """At a jump time itself the next jump is the one that counts (or none)."""
    one = np.array([1.0])
    pulse = Pulse(one, np.array([0.5]), np.array([0.25]))
    assert pulse.constant_until(0.0) == _margin(0.5)
    assert pulse.constant_until(0.5) == _margin(0.75)  # switched on: off at 0.75
    assert pulse.constant_until(0.75) == math.inf  # switched off for good
    periodic = Pulse(one, np.array([0.0]), np.array([0.25]), np.array([1.0]))
    assert periodic.constant_until(1.25) == _margin(2.0)  # off at 1.25: on again at 2
    assert periodic.constant_until(1.0) == _margin(1.25)
    assert periodic.constant_until(0.0) == _margin(0.25)
    for width in (1.0, 1.5):  # as wide as the period or wider: on for good once started
        always = Pulse(one, np.array([2.0]), np.array([width]), np.array([1.0]))
        assert always.constant_until(0.0) == _margin(2.0)
        assert always.constant_until(2.0) == math.inf
        assert always.constant_until(7.3) == math.inf
    step = Step(one, np.array([10.0]))
    assert step.constant_until(0.0) == _margin(10.0) == 10.0 - 1e-8
    assert step.constant_until(10.0) == math.inf
    assert Step(one, np.array([0.5])).constant_until(0.0) == 0.5 - 1e-9


@pytest.mark.parametrize(
    ("cfg", "field"),
    [
        (C.PulseDisturbance(type="pulse", width=[1.0, 2.0]), "disturbance.width"),
        (C.StepDisturbance(type="step", amplitude=[0.0, 1.0]), "disturbance.amplitude"),
        (C.SineDisturbance(type="sine", phase=[1.0, 2.0]), "disturbance.phase"),
    ],
)
def test_a_wrong_length_names_the_field_and_the_file(cfg, field, tmp_path):
    path = tmp_path / "run.yaml"
    with pytest.raises(ConfigError) as info:
        make_disturbance(cfg, 3, path)
    assert (info.value.field, info.value.file) == (field, path)
