"""Metrics of a run (results/metrics.py) on synthetic signals with known answers.

Samples every 2^-10 s (exact in binary, so that t = steady_after and the peaks of the
sines fall on samples). e = q_d - q [rad|m], U [V]:

* RMS over the steady window t >= steady_after (the sample at steady_after included);
  the mean of sin^2 over whole periods is 1/2.
* IAE = int |e| dt by the trapezoid rule, exact for |e| piecewise linear with its kinks
  on samples: int_0^T t dt = T^2 / 2, int_0^T |t - T/2| dt = T^2 / 4.
* chattering = total variation of U / duration: A sin(2 pi f t) over whole periods,
  sampled at its peaks, has total variation 4 A f per second; U = k t has k; U
  alternating +V, -V every sample has 2 V (N - 1) / T.
* saturation_fraction = share of samples with |U_cmd| > U_max (strict).
"""

from __future__ import annotations

import numpy as np
import pytest

from voltage_asmc.results.metrics import METRICS, compute_metrics

DT = 2.0**-10  # [s]
T = 10.0  # [s]
N = int(T / DT) + 1
t = np.arange(N) * DT
STEADY = 5.0  # [s]
K = int(STEADY / DT)  # index of t = 5 s


def metrics(e=None, U=None, U_cmd=None, U_max=(40.0, 40.0, 40.0), steady=STEADY, tt=t):
    """compute_metrics with q_d = e, q = 0 and zeros for what is not given."""
    zero = np.zeros((len(tt), 3))
    e = zero if e is None else e
    U = zero if U is None else U
    U_cmd = U if U_cmd is None else U_cmd
    return compute_metrics(tt, zero, e, U, U_cmd, np.asarray(U_max), steady)


def test_every_metric_is_a_list_of_floats_in_joint_order():
    out = metrics()
    assert list(out) == list(METRICS)
    for values in out.values():
        assert len(values) == 3 and all(type(v) is float for v in values)


def test_rms_and_max_over_the_steady_window():
    """Before 5 s a large transient; from 5 s on e alternates +a, -a sample by sample,
    with 2a at t = 5 s exactly (the window includes it)."""
    a = np.array([1e-3, 2e-4, 0.5])
    sign = np.where(np.arange(N) % 2 == 0, 1.0, -1.0)[:, None]
    e = np.where(t[:, None] < STEADY, 100.0, sign * a)
    e[K] = 2 * a
    out = metrics(e)
    n = N - K  # samples in the window
    np.testing.assert_allclose(out["rms_error_steady"], a * np.sqrt((n + 3) / n), rtol=1e-12)
    np.testing.assert_array_equal(out["max_abs_error_steady"], 2 * a)
    whole = np.sqrt((K * 100.0**2 + (n + 3) * a**2) / N)
    np.testing.assert_allclose(out["rms_error"], whole, rtol=1e-12)


def test_steady_window_moves_with_steady_after():
    e = np.repeat(t[:, None], 3, axis=1)  # e = t: max |e| over t >= s is T, RMS known
    for s in (0.0, 2.5, 9.0):
        out = metrics(e, steady=s)
        window = t[t >= s]
        np.testing.assert_allclose(out["rms_error_steady"], np.sqrt(np.mean(window**2)))
        np.testing.assert_array_equal(out["max_abs_error_steady"], [T, T, T])
        assert window[0] == s


def test_steady_window_after_the_run_is_the_last_sample():
    e = np.column_stack([t, -2 * t, np.full(N, 0.3)])
    out = metrics(e, steady=T + 1.0)
    np.testing.assert_array_equal(out["rms_error_steady"], [T, 2 * T, 0.3])
    np.testing.assert_array_equal(out["max_abs_error_steady"], [T, 2 * T, 0.3])


def test_iae_of_piecewise_linear_errors():
    """|e| = t, |-t| and |t - T/2|: trapezoid-exact integrals T^2/2, T^2/2, T^2/4 [rad s]."""
    e = np.column_stack([t, -t, t - T / 2])
    out = metrics(e)
    np.testing.assert_allclose(out["iae"], [T**2 / 2, T**2 / 2, T**2 / 4], rtol=1e-13)


def test_iae_uses_the_sample_times():
    """Uneven samples: int of |e| = 1 over [0, 3] is 3 whatever the spacing."""
    tt = np.array([0.0, 0.1, 0.5, 2.0, 3.0])
    e = np.ones((5, 3))
    np.testing.assert_allclose(metrics(e, tt=tt)["iae"], [3.0, 3.0, 3.0], rtol=1e-15)


def test_chattering_is_the_total_variation_per_second():
    A, f, V = 3.0, 2.0, 0.25  # [V], [Hz], [V]
    sign = np.where(np.arange(N) % 2 == 0, 1.0, -1.0)
    U = np.column_stack([A * np.sin(2 * np.pi * f * t), V * sign, np.full(N, 7.0)])
    out = metrics(U=U)
    np.testing.assert_allclose(out["chattering"][0], 4 * A * f, rtol=1e-12)
    np.testing.assert_allclose(out["chattering"][1], 2 * V * (N - 1) / T, rtol=1e-14)
    assert out["chattering"][2] == 0.0
    # the voltage statistics of the same signals
    np.testing.assert_allclose(out["rms_voltage"][1:], [V, 7.0], rtol=1e-14)
    # sin^2 averages 1/2 over the N - 1 samples of whole periods; the last sample is 0
    np.testing.assert_allclose(out["rms_voltage"][0], A * np.sqrt((N - 1) / (2 * N)), rtol=1e-12)
    np.testing.assert_array_equal(out["max_abs_voltage"], [A, V, 7.0])


def test_chattering_divides_by_the_run_duration_not_its_end_time():
    """U = k t on t in [2, 6] s: total variation 4 k over 4 s, so k [V/s]."""
    tt = 2.0 + np.arange(4097) * DT
    k = np.array([1.5, -0.5, 0.0])
    out = metrics(U=tt[:, None] * k, tt=tt)
    np.testing.assert_allclose(out["chattering"], np.abs(k), rtol=1e-13)


def test_saturation_fraction_counts_samples_strictly_above_u_max():
    U_max = np.array([10.0, 10.0, 5.0])
    U_cmd = np.zeros((N, 3))
    U_cmd[:, 0] = 10.0  # at the limit, not above it
    U_cmd[:256, 1] = 11.0
    U_cmd[100:1100, 2] = -6.0  # |U_cmd| counts
    U = np.clip(U_cmd, -U_max, U_max)
    out = metrics(U=U, U_cmd=U_cmd, U_max=U_max)
    assert out["saturation_fraction"] == [0.0, 256 / N, 1000 / N]
    # the applied U is the saturated one
    assert out["max_abs_voltage"] == [10.0, 10.0, 5.0]


@pytest.mark.parametrize("n_samples", [1, 2])
def test_short_runs_give_finite_metrics(n_samples):
    tt = np.arange(n_samples) * DT
    e = np.full((n_samples, 3), 0.5)
    out = metrics(e, U=np.full((n_samples, 3), 2.0), tt=tt, steady=0.0)
    assert all(np.isfinite(v).all() for v in out.values())
    assert out["chattering"] == [0.0, 0.0, 0.0]
    np.testing.assert_allclose(out["iae"], [0.5 * (n_samples - 1) * DT] * 3)


def test_the_error_is_q_d_minus_q():
    """e = q_d - q on both signals nonzero: q_d = 2 q gives e = q (RMS, max and IAE of q)."""
    q = np.column_stack([np.full(N, 0.5), np.full(N, -0.25), t / T])
    zero = np.zeros((N, 3))
    out = compute_metrics(t, q, 2 * q, zero, zero, np.full(3, 40.0), STEADY)
    np.testing.assert_allclose(out["rms_error"][:2], [0.5, 0.25], rtol=1e-14)
    np.testing.assert_allclose(out["max_abs_error_steady"], [0.5, 0.25, 1.0], rtol=1e-14)
    np.testing.assert_allclose(out["iae"], [0.5 * T, 0.25 * T, T / 2], rtol=1e-13)


def test_two_samples_divide_the_variation_by_their_spacing():
    tt = np.array([0.0, 0.5])
    U = np.array([[0.0, 1.0, 3.0], [2.0, -1.0, 3.0]])
    np.testing.assert_allclose(metrics(U=U, tt=tt)["chattering"], [4.0, 4.0, 0.0], rtol=1e-15)


def test_metric_units_fill_in_each_joints_unit():
    from voltage_asmc.results.metrics import metric_units

    assert metric_units("iae", ["rad", "m"]) == ["rad s", "m s"]
    assert metric_units("rms_error", ["rad", "m"]) == ["rad", "m"]
    assert metric_units("chattering", ["rad", "m"]) == ["V/s", "V/s"]
