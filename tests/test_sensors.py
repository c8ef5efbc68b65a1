"""Sensor models (sensors.py): encoder quantisation, seeded noise, velocity estimators.

Bounds checked:
* quantisation: |Q(q) - q| <= half a count (2 pi / counts [rad] or metres per count).
* noise: sample std of N draws within 5 standard errors (std / sqrt(2N)) of the set std.
* filtered difference, f = A sin(w t): in steady state the estimate is
  A |H| sin(w t + arg H), H(z) = (1 - z^-1) / Ts (1 - a) / (1 - a z^-1), a = e^(-Ts/tau),
  z = e^(j w Ts) (exact); and H approaches the continuous low-pass of the derivative,
  j w / (1 + j w tau), with the backward difference's half-sample lag w Ts / 2:
  |H| = w / sqrt(1 + (w tau)^2) (1 + O((w Ts)^2)),
  arg H = pi/2 - atan(w (tau - Ts/2)) - w Ts / 2 + O((w Ts)^2) (exact effective time
  constants in the test).
* Levant's first-order differentiator (Levant 1998, 2003): after convergence,
  |x1 - f'| <= mu L Ts without noise (sampling Ts) and <= mu' sqrt(eps L) with noise
  |n| <= eps; the constants are not given in closed form, so the test checks the order
  (error ratio when Ts or eps changes) and a fixed constant (3 for L Ts, measured 2.5;
  2.5 for sqrt(eps L), measured 1.4-1.9).
"""

from __future__ import annotations

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.config import SensorsConfig
from voltage_asmc.errors import ConfigError
from voltage_asmc.signals.sensors import (
    FilteredDifference,
    LevantDifferentiator,
    make_sensors,
    quantise,
)

SCARA_TYPES = ["revolute", "revolute", "prismatic"]


# ------------------------------------------------------------------ quantisation


@pytest.mark.parametrize(("counts", "m_per_count"), [(4096, 1e-5), (1000, 2e-4), (17, 0.01)])
def test_quantisation_error_is_at_most_half_a_count(counts, m_per_count):
    cfg = SensorsConfig(counts_per_rev=counts, metres_per_count=m_per_count)
    sensors = make_sensors(cfg, SCARA_TYPES, 1e-3)
    count = np.array([2 * np.pi / counts, 2 * np.pi / counts, m_per_count])
    np.testing.assert_allclose(sensors.resolution, count, rtol=1e-15)
    rng = np.random.default_rng(3)
    for q in rng.uniform(-2.5, 2.5, (500, 3)):
        qm, v = sensors.measure(q, np.zeros(3))
        assert np.all(np.abs(qm - q) <= count / 2 * (1 + 1e-12))
        # on the encoder's grid: an integer number of counts
        np.testing.assert_allclose(qm / count, np.round(qm / count), atol=1e-9)
    # an error of exactly half a count is reached (the bound is tight)
    worst = quantise(np.array([0.5 * count[0] * (1 - 1e-9)]), np.array([count[0]]))
    assert worst[0] == 0.0


def test_zero_resolution_leaves_the_joint_exact():
    q = np.array([0.123456789, -1.5, 0.3333])
    np.testing.assert_array_equal(quantise(q, np.zeros(3)), q)
    sensors = make_sensors(SensorsConfig(counts_per_rev=[100, 0, 0]), SCARA_TYPES, 1e-3)
    qm, _ = sensors.measure(q, np.zeros(3))
    assert qm[0] != q[0]
    np.testing.assert_array_equal(qm[1:], q[1:])


def test_encoder_of_the_wrong_kind_names_the_field():
    with pytest.raises(ConfigError) as info:
        make_sensors(SensorsConfig(counts_per_rev=[100, 100, 100]), SCARA_TYPES, 1e-3)
    assert info.value.field == "sensors.counts_per_rev"
    assert "metres_per_count" in str(info.value)
    with pytest.raises(ConfigError) as info:
        make_sensors(SensorsConfig(noise_std=[1e-3, 1e-3]), SCARA_TYPES, 1e-3)
    assert info.value.field == "sensors.noise_std"


# ------------------------------------------------------------------ noise


@pytest.mark.parametrize("std", [1e-4, [1e-3, 2e-4, 5e-6]])
def test_noise_is_seeded_reproducible_and_has_the_set_std(std):
    cfg = SensorsConfig(noise_std=std, seed=11)
    a, b = make_sensors(cfg, SCARA_TYPES, 1e-3), make_sensors(cfg, SCARA_TYPES, 1e-3)
    other = make_sensors(SensorsConfig(noise_std=std, seed=12), SCARA_TYPES, 1e-3)
    q = np.array([0.1, 0.2, 0.3])
    N = 20000
    draws = np.array([a.measure(q, np.zeros(3))[0] for _ in range(N)])
    again = np.array([b.measure(q, np.zeros(3))[0] for _ in range(N)])
    np.testing.assert_array_equal(draws, again)
    assert not np.array_equal(draws[:10], [other.measure(q, np.zeros(3))[0] for _ in range(10)])
    a.reset()  # a new run restarts the sequence
    np.testing.assert_array_equal(a.measure(q, np.zeros(3))[0], draws[0])
    sigma = np.broadcast_to(np.asarray(std, dtype=float), (3,))
    noise = draws - q
    np.testing.assert_allclose(noise.std(axis=0), sigma, rtol=5 / np.sqrt(2 * N))
    assert np.all(np.abs(noise.mean(axis=0)) <= 5 * sigma / np.sqrt(N))


# ------------------------------------------------------------------ filtered difference


def run_estimator(estimator, f, fdot, Ts, duration, noise=None):
    t = np.arange(0.0, duration, Ts)
    out = np.empty(len(t))
    for k, tk in enumerate(t):
        sample = f(tk) + (0.0 if noise is None else noise[k])
        out[k] = estimator.update(np.array([sample]))[0]
    return t, out, out - fdot(t)


@pytest.mark.parametrize(("omega", "tau"), [(2.0, 0.005), (20.0, 0.01), (50.0, 0.002)])
def test_filtered_difference_matches_its_frequency_response(omega, tau):
    Ts, A = 1e-3, 0.7
    est = FilteredDifference(Ts, np.array([tau]))
    t, y, _ = run_estimator(est, lambda s: A * np.sin(omega * s), lambda s: 0 * s, Ts, 2.0)
    H = complex(est.frequency_response(omega)[0])
    steady = t > 40 * tau  # transient a^k = e^(-t/tau) below 1e-17
    expected = A * abs(H) * np.sin(omega * t + np.angle(H))
    np.testing.assert_allclose(y[steady], expected[steady], rtol=0, atol=1e-10 * A * omega)
    # the discrete response is the continuous low-pass of the derivative within O((w Ts)^2),
    # with the discrete low-pass's effective time constants (tau and tau - Ts/2, + O(Ts^2)):
    # |1 - a z^-1|^2 = (1 - a)^2 (1 + (w tau_g)^2) + O(w^4 Ts^4), tau_g = sqrt(a) Ts / (1 - a),
    # arg(1 - a z^-1) = atan(w tau_p) + O((w Ts)^2), tau_p = a Ts / (1 - a); the backward
    # difference is w (1 - (w Ts)^2 / 24 + ...) with phase pi/2 - w Ts / 2.
    wT = omega * Ts
    a = np.exp(-Ts / tau)
    tau_g, tau_p = np.sqrt(a) * Ts / (1 - a), a * Ts / (1 - a)
    assert abs(tau_g - tau) <= Ts**2 / tau  # Ts / (2 sinh(Ts / 2 tau))
    assert abs(tau_p - (tau - Ts / 2)) <= Ts**2 / tau  # Ts / (exp(Ts / tau) - 1)
    gain = omega / np.sqrt(1 + (omega * tau_g) ** 2)
    phase = np.pi / 2 - np.arctan(omega * tau_p) - wT / 2
    assert abs(abs(H) / gain - 1) <= wT**2 / 20  # the difference's own -(w Ts)^2 / 24
    assert abs(np.angle(H) - phase) <= wT**2


# ------------------------------------------------------------------ Levant


def levant_error(Ts, L_factor=1.0, eps=0.0, substeps=1, seed=0):
    A, omega = 1.0, 2.0
    L = L_factor * A * omega**2  # |f''| <= A omega^2
    est = LevantDifferentiator(Ts, np.array([L]), 1.5, 1.1, substeps)
    duration = 8.0
    noise = np.random.default_rng(seed).uniform(-eps, eps, int(round(duration / Ts)) + 1)
    t, _, err = run_estimator(
        est,
        lambda s: A * np.sin(omega * s),
        lambda s: A * omega * np.cos(omega * s),
        Ts,
        duration,
        noise,
    )
    return np.abs(err[t > 4.0]).max(), L


@pytest.mark.parametrize("Ts", [4e-3, 1e-3, pytest.param(2.5e-4, marks=pytest.mark.slow)])
def test_levant_accuracy_is_order_L_Ts_without_noise(Ts):
    err, L = levant_error(Ts)
    assert err <= 3.0 * L * Ts
    err4, _ = levant_error(Ts / 4)
    assert 3.0 <= err / err4 <= 5.0  # first order in Ts


@pytest.mark.slow
@pytest.mark.parametrize("substeps", [4, 10])
def test_levant_substeps_keep_order_L_Ts(substeps):
    """Substeps on the linearly interpolated samples: still O(L Ts), a smaller constant."""
    err, L = levant_error(1e-3, substeps=substeps)
    assert err <= 1.0 * L * 1e-3
    err4, _ = levant_error(2.5e-4, substeps=substeps)
    assert 3.0 <= err / err4 <= 5.0


@pytest.mark.slow
@pytest.mark.parametrize("eps", [1e-5, 1e-4, 1e-3])
def test_levant_accuracy_is_order_sqrt_eps_L_with_noise(eps):
    Ts = 1e-4  # L Ts far below sqrt(eps L): the noise term dominates
    err, L = levant_error(Ts, eps=eps, seed=5)
    assert err <= 2.5 * np.sqrt(eps * L)
    err16, _ = levant_error(Ts, eps=16 * eps, seed=5)
    assert 2.5 <= err16 / err <= 6.0  # sqrt(16) = 4


def test_levant_is_exact_on_a_ramp_after_convergence():
    """f = 0.3 + 1.7 t has f'' = 0 <= L: x1 reaches f' = 1.7 (the 'exact' of the name)."""
    est = LevantDifferentiator(1e-3, np.array([2.0]))
    t, _, err = run_estimator(est, lambda s: 0.3 + 1.7 * s, lambda s: 1.7 + 0 * s, 1e-3, 10.0)
    assert np.abs(err[t > 8]).max() <= 2.0 * 2.0 * 1e-3


# ------------------------------------------------------------------ in the loop


def test_default_sensors_are_ideal_and_not_logged(scara_config):
    cfg = va.load_config(scara_config)
    assert va.build(cfg).sensors is None
    res = va.simulate(va.load_config(scara_config, ["simulation.duration=0.05"]))
    assert "q_meas" not in res.signals


def test_controller_sees_the_measurements_and_metrics_use_the_true_q(scara_config):
    over = {
        "simulation.duration": 0.3,
        "sensors.counts_per_rev": 2000,
        "sensors.metres_per_count": 1e-4,
        "sensors.noise_std": [1e-4, 1e-4, 0.0],
        "sensors.velocity": "filtered",
        "sensors.seed": 4,
    }
    res = va.simulate(va.load_config(scara_config, over))
    again = va.simulate(va.load_config(scara_config, over))
    np.testing.assert_array_equal(res["q"], again["q"])  # seeded: the same run
    qm, q = res["q_meas"], res["q"]
    count = np.array([2 * np.pi / 2000, 2 * np.pi / 2000, 1e-4])
    np.testing.assert_allclose(qm / count, np.round(qm / count), atol=1e-9)
    assert np.abs(qm - q)[:, 2].max() <= count[2] / 2 * (1 + 1e-9)
    assert np.abs(qm - q)[:, :2].max() > count[0] / 2  # the noise shows
    # the controller's sliding variable is built from the measurements (eq. 9 with lambda = 10)
    e, e_dot = res["q_d"] - qm, res["q_d_dot"] - res["q_dot_meas"]
    np.testing.assert_allclose(res["s"], e_dot + 10.0 * e, rtol=1e-12, atol=1e-12)
    e_true = res["q_d"] - q  # (and not from the plant's q)
    assert np.abs(res["s"] - (res["q_d_dot"] - res["q_dot"] + 10.0 * e_true)).max() > 1e-4
    rms = np.sqrt(np.mean((res["q_d"] - q) ** 2, axis=0))
    np.testing.assert_allclose(res.metrics["rms_error"], rms, rtol=1e-12)
    assert res.units["q_dot_meas"] == ["rad/s", "rad/s", "m/s"]


def test_levant_needs_its_lipschitz_constant(scara_config):
    with pytest.raises(ConfigError, match="levant_L"):
        va.load_config(scara_config, ["sensors.velocity=levant"])
    with pytest.raises(ConfigError) as info:
        va.load_config(scara_config, ["sensors.velocity=false"])
    assert "sensors.velocity" in info.value.field
