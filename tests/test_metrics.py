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

from voltage_asmc.results.metrics import (
    DEPRECATED,
    METRICS,
    REPORTED,
    compute_metrics,
    metrics_from_json,
    metrics_to_json,
)

DT = 2.0**-10  # [s]
T = 10.0  # [s]
N = int(T / DT) + 1
t = np.arange(N) * DT
STEADY = 5.0  # [s]
K = int(STEADY / DT)  # index of t = 5 s


def metrics(e=None, U=None, U_cmd=None, U_max=(40.0, 40.0, 40.0), steady=STEADY, tt=t, d=None):
    """compute_metrics with q_d = e, q = 0 and zeros for what is not given."""
    zero = np.zeros((len(tt), 3))
    e = zero if e is None else e
    U = zero if U is None else U
    U_cmd = U if U_cmd is None else U_cmd
    return compute_metrics(tt, zero, e, U, U_cmd, np.asarray(U_max), steady, d)


def test_every_metric_is_a_list_of_floats_in_joint_order():
    out = metrics()
    assert list(out) == [*METRICS, "not_available", "deprecated"]
    for key in METRICS:
        assert len(out[key]) == 3 and all(type(v) is float for v in out[key])
    assert set(out["deprecated"]) == set(DEPRECATED) == {"rms_error_steady", "max_abs_error_steady"}
    assert set(REPORTED).isdisjoint(DEPRECATED) and set(REPORTED) | set(DEPRECATED) == set(METRICS)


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
    split = {
        "steady_rms_error",
        "steady_max_error",
        "disturbance_peak_error",
        "disturbance_recovery_time",
    }
    assert all(np.isfinite(out[k]).all() for k in METRICS if k not in split)
    assert all(np.isnan(out[k]).all() and out["not_available"][k] for k in split)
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


# --- the steady error and the disturbance response (results/metric_split.py) ---------


def pulse(a=7.0, b=8.0, amplitude=2.0):
    """d = amplitude [V] on every joint for a <= t < b."""
    on = (t >= a) & (t < b)
    return np.repeat(np.where(on, amplitude, 0.0)[:, None], 3, axis=1)


def test_the_steady_error_leaves_out_the_disturbance_response():
    """Steady e = +-c alternating; d on [7, 8) s; inside [7, 9] s (the pulse and as long
    again after it) a peak P at 7.5 s, then e decays exactly back to +-c at 8.25 s.
    steady_rms = steady_max = c over [5, 7) and (9, 10]; the peak is P; the band is 2c,
    so the recovery instant is the first sample after 8 s with |e| <= 2c for good."""
    c = np.array([1e-4, 2e-4, 5e-5])
    P = np.array([3e-3, 3e-3, 2e-3])  # P + c > 10c: the peak is the tent's
    sign = np.where(np.arange(N) % 2 == 0, 1.0, -1.0)[:, None]
    e = sign * c
    up = (t >= 7.0) & (t < 8.0)
    e[up] = P * (1 - np.abs(t[up, None] - 7.5) / 0.5) + c  # a tent up to P + c at 7.5 s
    tail = (t >= 8.0) & (t < 8.25)
    e[tail] = 10 * c * (8.25 - t[tail, None]) / 0.25  # 10c at 8 s, down to 0 at 8.25 s
    out = metrics(e, d=pulse())
    np.testing.assert_allclose(out["steady_rms_error"], c, rtol=1e-12)
    np.testing.assert_array_equal(out["steady_max_error"], c)
    np.testing.assert_allclose(out["disturbance_peak_error"], P + c, rtol=1e-12)
    # |e| = 10c (8.25 - t)/0.25 <= 2c from t = 8.2 s on (a sample: 8.2 * 1024 is not whole,
    # so the first sample at or after it)
    first = t[np.argmax(t >= 8.2 - 1e-12)]
    np.testing.assert_allclose(out["disturbance_recovery_time"], first - 8.0, atol=1e-12)
    assert out["not_available"] == {}
    # the deprecated keys keep their old meaning: every sample t >= 5 s
    np.testing.assert_allclose(out["max_abs_error_steady"], P + c, rtol=1e-12)
    assert all(out["rms_error_steady"][j] > c[j] for j in range(3))


def test_no_disturbance_gives_n_a_for_the_response_and_the_old_steady_values():
    e = np.repeat(np.sin(t)[:, None], 3, axis=1)
    out = metrics(e)  # d = None
    window = t >= STEADY
    np.testing.assert_allclose(out["steady_rms_error"], np.sqrt(np.mean(np.sin(t[window]) ** 2)))
    np.testing.assert_allclose(out["steady_rms_error"], out["rms_error_steady"], rtol=1e-13)
    assert np.isnan(out["disturbance_peak_error"]).all()
    assert np.isnan(out["disturbance_recovery_time"]).all()
    assert "no disturbance" in out["not_available"]["disturbance_peak_error"]


@pytest.mark.parametrize(
    ("steady", "tt", "reason"),
    [
        (T + 1.0, t, "ends at 10 s, before the steady window"),
        (T - 4 * DT, t, "only 5 samples"),
    ],
)
def test_a_short_steady_window_is_n_a_with_the_reason(steady, tt, reason):
    out = metrics(np.ones((len(tt), 3)), steady=steady, tt=tt)
    for key in ("steady_rms_error", "steady_max_error"):
        assert np.isnan(out[key]).all()
        assert reason in out["not_available"][key]


def test_a_disturbance_until_the_end_has_no_recovery_and_covers_the_steady_window():
    e = np.ones((N, 3))
    out = metrics(e, d=pulse(a=4.0, b=T + 1.0))
    assert "until the run ends" in out["not_available"]["disturbance_recovery_time"]
    assert "covers the whole of the steady window" in out["not_available"]["steady_rms_error"]
    np.testing.assert_array_equal(out["disturbance_peak_error"], [1.0, 1.0, 1.0])


def test_a_joint_that_does_not_recover_is_n_a():
    """d on [7, 9.5) s; joint 0 keeps an error of 1 after it, 20x its steady 0.05 before
    it, until the run ends: no recovery (the band, 0.1, is set by [5, 7) s alone, as
    [7, 12] s holds the response)."""
    e = np.full((N, 3), 0.05)
    e[t >= 7.0, 0] = 1.0
    out = metrics(e, d=pulse(b=9.5))
    assert np.isnan(out["disturbance_recovery_time"][0])
    why = out["not_available"]["disturbance_recovery_time"]
    assert "not back within 2x the steady max |e| before the next disturbance" in why
    assert "(joints 1)" in why
    # joints 2 and 3 stay at 0.05 (within the band 0.1) throughout: nothing to time
    assert np.isnan(out["disturbance_recovery_time"][1:]).all()
    assert "never leaves 2x the steady max |e| under the disturbance" in why
    assert "(joints 2, 3)" in why


def test_a_disturbance_that_stays_within_the_band_has_no_recovery_time():
    """A steady error larger than the disturbance's effect (the SMC's chattering on the
    SCARA): e = +-c throughout, d on [7, 8) s. |e| never leaves the band 2c, so there is
    nothing to time: n/a, not the 0 s that would rank as the fastest recovery."""
    c = np.array([1e-3, 2e-3, 3e-3])
    sign = np.where(np.arange(N) % 2 == 0, 1.0, -1.0)[:, None]
    out = metrics(sign * c, d=pulse())
    assert np.isnan(out["disturbance_recovery_time"]).all()
    why = out["not_available"]["disturbance_recovery_time"]
    assert "no recovery to time (joints 1, 2, 3)" in why
    np.testing.assert_array_equal(out["disturbance_peak_error"], c)


def test_a_joint_back_within_the_band_by_the_disturbance_s_end_recovers_in_0_s():
    """|e| = 10c during [7, 7.5) s (out of the band 2c), c again from 7.5 s: the error
    left the band and was back before b = 8 s, a recovery time of exactly 0 s."""
    c = np.array([1e-4, 2e-4, 5e-5])
    e = np.repeat(c[None, :], N, axis=0)
    e[(t >= 7.0) & (t < 7.5)] = 10 * c
    out = metrics(e, d=pulse())
    np.testing.assert_array_equal(out["disturbance_recovery_time"], [0.0, 0.0, 0.0])
    assert "disturbance_recovery_time" not in out["not_available"]


def test_n_a_values_are_null_in_json_and_nan_when_read():
    import json

    out = metrics(np.ones((N, 3)))
    text = json.dumps(metrics_to_json(out), allow_nan=False)
    assert '"disturbance_peak_error": [\n' not in text and "null" in text
    back = metrics_from_json(json.loads(text))
    assert np.isnan(back["disturbance_peak_error"]).all()
    assert back["steady_rms_error"] == out["steady_rms_error"]


@pytest.mark.slow
def test_the_split_on_the_scara_excludes_the_pulse_from_the_steady_error():
    """configs/scara.yaml (the paper's Section V, 2 V pulse 10-12 s, steady t >= 5 s):
    the steady error is measured outside [10, 14] s and is the max |e| there; the
    disturbance peak lies in the pulse's response window and is the old
    max_abs_error_steady; the ratio is the one the report quotes (> 10)."""
    from pathlib import Path

    from voltage_asmc.config import read_config
    from voltage_asmc.sim.run import simulate

    r = simulate(read_config(Path(__file__).parents[1] / "configs" / "scara.yaml"))
    m = r.metrics
    e = np.abs(r["q_d"] - r["q"])
    steady = r.t >= 5.0
    outside = steady & ((r.t < 10.0) | (r.t > 14.0))
    np.testing.assert_allclose(m["steady_max_error"], e[outside].max(axis=0), rtol=1e-12)
    np.testing.assert_allclose(
        m["steady_rms_error"], np.sqrt(np.mean(e[outside] ** 2, axis=0)), rtol=1e-12
    )
    peak_at = r.t[np.argmax(e * steady[:, None], axis=0)]
    assert ((peak_at >= 10.0) & (peak_at <= 14.0)).all()
    np.testing.assert_allclose(m["disturbance_peak_error"], m["max_abs_error_steady"], rtol=0)
    assert (np.asarray(m["disturbance_peak_error"]) > 10 * np.asarray(m["steady_max_error"])).all()
    assert (0 < np.asarray(m["disturbance_recovery_time"])).all()
    assert (np.asarray(m["disturbance_recovery_time"]) < 2.0).all()
