"""simulation.log_every: which control samples the simulator keeps, and that keeping
fewer changes nothing but the log (the closed loop is the same run)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.errors import ConfigError

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "scara.yaml"
SHORT = ["simulation.duration=0.25"]  # 250 control periods of 1 ms


@pytest.fixture(scope="module")
def full():
    return va.simulate(va.load_config(CONFIG, SHORT))


@pytest.mark.parametrize("every", [1, 7, 50, 250, 1000])
def test_log_every_keeps_every_kth_sample_and_the_last(full, every):
    res = va.simulate(va.load_config(CONFIG, [*SHORT, f"simulation.log_every={every}"]))
    kept = sorted(set(range(0, 251, every)) | {250})
    np.testing.assert_array_equal(res.t, full.t[kept])
    for name, arr in full.signals.items():
        # the same closed loop: the kept rows are the full run's rows, bit for bit
        np.testing.assert_array_equal(res.signals[name], arr[kept], err_msg=name)
        assert res.signals[name].shape == (len(kept), *arr.shape[1:])
    assert res.metrics["steps"] == full.metrics["steps"] == 500


def test_log_every_one_is_the_default():
    assert va.load_config(CONFIG).simulation.log_every == 1


@pytest.mark.parametrize("bad", ["0", "-3", "2.5"])
def test_log_every_must_be_a_positive_integer(bad):
    with pytest.raises(ConfigError, match="log_every"):
        va.load_config(CONFIG, [f"simulation.log_every={bad}"])


@pytest.mark.parametrize("every", [1, 3])
def test_log_every_on_the_generic_stepper_path(every):
    """run_loop on a DoubleIntegrator (generic RK4 through derivative_into): same rows kept."""
    from voltage_asmc.controllers import ControllerContext, make_controller
    from voltage_asmc.controllers.gains import params_for
    from voltage_asmc.model.plant import DoubleIntegrator
    from voltage_asmc.signals.disturbance import Disturbance
    from voltage_asmc.signals.trajectory import Cosine
    from voltage_asmc.sim.simulator import run_loop

    n = 2
    ctx = ControllerContext(n, 1e-3, np.full(n, 40.0))
    runs = {}
    for k in (1, every):
        ctrl = make_controller("asmc", params_for({"type": "asmc"}), ctx)
        traj = Cosine(np.full(n, 0.6), np.full(n, 28.0), np.zeros(n))
        plant = DoubleIntegrator(n)
        x0 = plant.initial_state(np.array([0.04, 0.05]), np.zeros(n))
        runs[k] = run_loop(
            plant, ctrl, traj, Disturbance(n), ctx.U_max, x0, 0.1, 1e-3, 5e-4, log_every=k
        )
    (t1, s1, steps1), (tk, sk, stepsk) = runs[1], runs[every]
    kept = sorted(set(range(0, 101, every)) | {100})
    np.testing.assert_array_equal(tk, t1[kept])
    assert steps1 == stepsk == 200
    for name in ("q", "q_dot", "U", "P_hat"):
        np.testing.assert_array_equal(sk[name], s1[name][kept])
    # the loop moved the plant: q follows the reference's start, q_dot grew from 0
    assert np.all(np.abs(s1["q_dot"][-1]) > 0)
