"""simulation.input_delay (Remark 1): the voltage computed at t_k is applied at t_k + delay.

Checks: on a time-invariant plant at rest (unit double integrators, RK4 exact for a held
input), an open-loop command u(t) delayed by D samples gives q_delayed(t_k) =
q(t_{k-D}) exactly and q = 0 up to t_D; in a closed loop the applied U is the clipped
command of D samples earlier (zero before); bad delays are config errors.
"""

from __future__ import annotations

from pathlib import Path
from typing import ClassVar

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.controllers import Controller, ControllerContext
from voltage_asmc.controllers.base import ControllerParams
from voltage_asmc.errors import ConfigError
from voltage_asmc.model.plant import DoubleIntegrator
from voltage_asmc.signals.disturbance import NoDisturbance, make_disturbance
from voltage_asmc.signals.trajectory import Cosine
from voltage_asmc.sim.simulator import run_loop

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "scara.yaml"
TS = 1e-3


class OpenLoop(Controller):
    """U(t) = a sin(w t) + b, whatever the measurements (a known input)."""

    name = "open-loop"
    Params = ControllerParams
    logged: ClassVar[dict[str, str]] = {}

    def reset(self) -> None:
        pass

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        return np.array([3.0 * np.sin(7.0 * t) + 0.5, -2.0 * np.cos(3.0 * t)])


def run_open_loop(delay_samples: int, U_max: float = 1e6):
    n = 2
    ctx = ControllerContext(n, TS, np.full(n, U_max))
    plant = DoubleIntegrator(n)
    traj = Cosine(np.full(n, 0.6), np.full(n, 28.0), np.zeros(n))
    dist = make_disturbance(NoDisturbance(type="none"), n)
    x0 = plant.initial_state(np.zeros(n), np.zeros(n))
    ctrl = OpenLoop(ControllerParams(), ctx)
    return run_loop(
        plant, ctrl, traj, dist, ctx.U_max, x0, 0.5, TS, TS / 2, delay_samples=delay_samples
    )


@pytest.mark.parametrize("D", [1, 3, 40])
def test_delay_shifts_the_response_by_exactly_D_samples(D):
    t, ref, _ = run_open_loop(0)
    _, sig, _ = run_open_loop(D)
    # the applied voltage is the command of D samples earlier, zero before the first arrives
    np.testing.assert_array_equal(sig["U"][D:], ref["U"][:-D])
    np.testing.assert_array_equal(sig["U"][:D], 0.0)
    np.testing.assert_array_equal(sig["U_cmd"], ref["U_cmd"])  # the command is not delayed
    # the plant starts at rest with zero input until t_D: its response is shifted exactly
    for name in ("q", "q_dot"):
        np.testing.assert_array_equal(sig[name][D:], ref[name][:-D], err_msg=name)
        np.testing.assert_array_equal(sig[name][: D + 1], 0.0, err_msg=name)
    assert np.abs(ref["q"][-1]).min() > 1e-3  # a real response


def test_delay_applies_the_clipped_command():
    _, sig, _ = run_open_loop(5, U_max=1.0)
    np.testing.assert_array_equal(sig["U"][5:], np.clip(sig["U_cmd"][:-5], -1.0, 1.0))


def test_closed_loop_scara_with_delay_applies_the_command_of_D_samples_earlier():
    D = 4
    res = va.simulate(
        va.load_config(CONFIG, {"simulation.duration": 0.2, "simulation.input_delay": D * TS})
    )
    U_max = 40.0
    np.testing.assert_array_equal(res["U"][D:], np.clip(res["U_cmd"][:-D], -U_max, U_max))
    np.testing.assert_array_equal(res["U"][:D], 0.0)
    nominal = va.simulate(va.load_config(CONFIG, {"simulation.duration": 0.2}))
    assert np.abs(res["q"] - nominal["q"]).max() > 1e-6


def test_zero_delay_is_the_default_run():
    short = {"simulation.duration": 0.1}
    a = va.simulate(va.load_config(CONFIG, short))
    b = va.simulate(va.load_config(CONFIG, {**short, "simulation.input_delay": 0.0}))
    for name in a.signals:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.mark.parametrize(
    ("delay", "match"),
    [
        (0.0015, r"input_delay \(0.0015 s\) must be a multiple of control_period"),
        (-0.001, "greater than or equal to 0"),
        (1e-4, "multiple of control_period"),
    ],
)
def test_delay_must_be_a_nonnegative_multiple_of_the_control_period(delay, match):
    with pytest.raises(ConfigError, match=match) as info:
        va.load_config(CONFIG, {"simulation.input_delay": delay})
    assert str(CONFIG.resolve()) in str(info.value)
    assert info.value.field == "simulation.input_delay"
