"""The closed loop (simulator.py) on the shipped configs, results on disk, divergence."""

import json

import numpy as np
import pytest

import voltage_asmc as va


@pytest.fixture(scope="module")
def scara_result(scara_config):
    return va.simulate(va.load_config(scara_config))


def test_proposed_controller_reproduces_section_v(scara_result):
    """Section V claims for eq. (12) on the SCARA: tracking errors converge, voltages
    stay inside +-40 V without chattering, Legendre coefficients stay bounded."""
    m = scara_result.metrics
    assert m["joint_names"] == ["joint1", "joint2", "joint3"]
    assert max(m["rms_error_steady"]) < 5e-4
    assert max(m["max_abs_voltage"]) <= 40.0
    assert max(m["chattering"]) < 20.0
    P = scara_result["P_hat"]  # (N, m+1, n)
    assert P.shape == (len(scara_result.t), 5, 3)
    assert np.isfinite(P).all() and np.abs(P).max() < 100.0
    # bounded and settled: the last quarter moves far less than the coefficients' size
    last = P[3 * len(P) // 4 :]
    assert np.ptp(last, axis=0).max() < 0.5 * np.abs(P).max()


def test_log_layout(scara_result):
    r = scara_result
    N = len(r.t)
    assert N == 28001 and r.t[0] == 0 and r.t[-1] == pytest.approx(28.0)
    for name in ("q", "q_dot", "Ia", "q_d", "U_cmd", "U", "d", "s", "eps_hat", "rho_hat"):
        assert r[name].shape == (N, 3), name
    assert r.units["q"] == ["rad", "rad", "m"]
    # saturation: the applied voltage is the commanded one clipped at U_max
    np.testing.assert_array_equal(r["U"], np.clip(r["U_cmd"], -40, 40))
    # the default disturbance: 2 V on every motor for 10 <= t < 12 (Fig. 3)
    on = (r.t >= 10 - 1e-9) & (r.t < 12 - 1e-9)
    np.testing.assert_array_equal(r["d"][on], 2.0)
    np.testing.assert_array_equal(r["d"][~on], 0.0)
    # the controller starts at q(0) of Section V with zero estimator states (paper-notes)
    np.testing.assert_array_equal(r["q"][0], [0.04, 0.05, 0.06])
    assert not r["P_hat"][0].any() and not r["rho_hat"][0].any()


def test_save_and_load_round_trip(scara_result, tmp_path):
    folder = scara_result.save(tmp_path / "run")
    assert sorted(p.name for p in folder.iterdir()) == [
        "config.yaml",
        "metrics.json",
        "timeseries.csv",
        "timeseries.npz",
    ]
    again = va.load_result(folder)
    np.testing.assert_array_equal(again["q"], scara_result["q"])
    np.testing.assert_array_equal(again["P_hat"], scara_result["P_hat"])
    assert again.units == scara_result.units
    metrics = json.loads((folder / "metrics.json").read_text())
    for key in (
        "rms_error",
        "rms_error_steady",
        "max_abs_error_steady",
        "iae",
        "rms_voltage",
        "max_abs_voltage",
        "saturation_fraction",
        "chattering",
    ):
        assert len(metrics[key]) == 3
    assert metrics["controller"] == "asmc" and metrics["steps"] == 56000
    header = (folder / "timeseries.csv").open().readline().strip().split(",")
    assert header[:4] == ["t [s]", "q.joint1 [rad]", "q.joint2 [rad]", "q.joint3 [m]"]
    assert "P_hat[4].joint3 [V]" in header and "Ia.joint1 [A]" in header
    table = np.loadtxt(folder / "timeseries.csv", delimiter=",", skiprows=1, max_rows=3)
    np.testing.assert_allclose(table[:, 1:4], scara_result["q"][:3], rtol=1e-9)


def test_metrics_against_their_definitions(scara_result):
    r, m = scara_result, scara_result.metrics
    e = r["q_d"] - r["q"]
    steady = r.t >= 5.0
    np.testing.assert_allclose(m["rms_error_steady"], np.sqrt((e[steady] ** 2).mean(0)))
    np.testing.assert_allclose(m["iae"], np.trapezoid(np.abs(e), r.t, axis=0))
    np.testing.assert_allclose(m["chattering"], np.abs(np.diff(r["U"], axis=0)).sum(0) / 28.0)


def test_same_controller_runs_on_the_ur5(ur5_config):
    """No code change: 6 joints from example-robot-data, the same gains; it tracks."""
    r = va.simulate(va.load_config(ur5_config, ["simulation.duration=8"]))
    m = r.metrics
    assert len(m["joint_names"]) == 6 and r["P_hat"].shape[1:] == (5, 6)
    assert max(m["rms_error_steady"]) < 1e-3
    assert max(m["max_abs_voltage"]) <= 48.0


def test_reduced_model_locks_joints(scara_config):
    cfg = va.load_config(
        scara_config,
        [
            "robot.joints=[joint1,joint2]",
            "robot.locked={joint3: 0.2}",
            "initial.q=[0.04,0.05]",
            "simulation.duration=1",
        ],
    )
    r = va.simulate(cfg)
    assert r.joint_names == ["joint1", "joint2"] and r["q"].shape[1] == 2


def test_divergence_says_when_and_where(scara_config):
    """An unstable RK4 step (h R / L = 126 >> 2.8) must stop with a clear error."""
    cfg = va.load_config(scara_config, ["motors.L=1e-5", "simulation.step=0.001"])
    with pytest.raises(va.SimulationError) as info:
        va.simulate(cfg)
    err = info.value
    assert err.time < 0.1 and err.joint in ("joint1", "joint2", "joint3")
    assert "diverged at t =" in str(err) and err.joint in str(err)
    assert str(scara_config.resolve()) in str(err)


def test_reference_outside_joint_limits_is_a_config_error(scara_config):
    with pytest.raises(va.ConfigError, match="outside its URDF limits") as info:
        va.build(va.load_config(scara_config, ["trajectory.amplitude=2.0"]))
    assert info.value.field == "trajectory"
