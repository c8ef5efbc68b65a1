"""The zero-order hold and the saturation of the sampled loop (sim/loop.py), exactly.

On unit double integrators q_ddot = U - d with a held input, one RK4 step is exact, so
the velocity over a control period grows by exactly Ts U_k:

* hold timing (to the steppers' 2e-9 relative nudge of each step):
  q_dot(t_{k+1}) - q_dot(t_k) = Ts U_k and q(t_{k+1}) - q(t_k) = Ts q_dot(t_k) + Ts^2 / 2 U_k,
  with U_k the voltage applied at sample k: the clip of the command computed at t_k from
  the state at t_k (and of nothing else);
* saturation: U = clip(U_cmd, -U_max, U_max) per joint, |U| <= U_max, the plant
  integrates U (not U_cmd), and ``saturation_fraction`` is the share of samples where
  |U_cmd| > U_max.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest

from voltage_asmc.controllers import Controller, ControllerContext
from voltage_asmc.controllers.base import ControllerParams
from voltage_asmc.model.plant import DoubleIntegrator
from voltage_asmc.results.metrics import compute_metrics
from voltage_asmc.signals.disturbance import Disturbance, Step
from voltage_asmc.signals.trajectory import Cosine
from voltage_asmc.sim import LoopOptions, run_loop

TS = 1e-2
#: the steppers shorten each RK4 step by 2e-9 of itself (stage times nudged off the edges)
RTOL = 1e-8
SAMPLES = 40


class Script(Controller):
    """Returns the k-th row of a command table at the k-th call, and records what it saw
    (t, q, q_dot) at each call."""

    name = "script"
    Params = ControllerParams
    logged: ClassVar[dict[str, str]] = {}

    def __init__(self, params, ctx, table):
        super().__init__(params, ctx)
        self.table = table
        self.seen: list[tuple[float, np.ndarray, np.ndarray]] = []

    def reset(self) -> None:
        self.seen.clear()

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        self.seen.append((t, q.copy(), q_dot.copy()))
        return self.table[len(self.seen) - 1].copy()


def commands(scale: float = 1.0, seed: int = 0) -> np.ndarray:
    """A command per sample and joint, all different, of both signs [V]."""
    rng = np.random.default_rng(seed)
    return scale * rng.uniform(-1.0, 1.0, (SAMPLES + 1, 2))


def run(table, U_max, substeps=1, disturbance=None, x0=(0.3, -0.2, 0.5, 1.0)):
    n = 2
    ctx = ControllerContext(n, TS, np.asarray(U_max, dtype=float))
    ctrl = Script(ControllerParams(), ctx, table)
    plant = DoubleIntegrator(n)
    traj = Cosine(np.full(n, 0.6), np.full(n, 28.0), np.zeros(n))
    opts = LoopOptions(SAMPLES * TS, TS, TS / substeps)
    dist = Disturbance(n) if disturbance is None else disturbance
    t, sig, steps = run_loop(plant, ctrl, traj, dist, ctx.U_max, np.array(x0), opts)
    return t, sig, steps, ctrl


@pytest.mark.parametrize("substeps", [1, 4])
def test_the_state_after_period_k_reflects_the_command_of_sample_k_only(substeps):
    table = commands()
    t, sig, steps, _ = run(table, U_max=[10.0, 10.0], substeps=substeps)
    assert steps == SAMPLES * substeps
    q, v, U = sig["q"], sig["q_dot"], sig["U"]
    np.testing.assert_array_equal(U, table)  # within the limits: applied = commanded
    # exact for a held input: the increment over [t_k, t_{k+1}] is that of U_k alone
    np.testing.assert_allclose(np.diff(v, axis=0), TS * U[:-1], rtol=RTOL, atol=1e-15)
    np.testing.assert_allclose(
        np.diff(q, axis=0), TS * v[:-1] + 0.5 * TS**2 * U[:-1], rtol=RTOL, atol=1e-15
    )
    # a late hold (U_{k-1} on period k) would differ by this much at least
    assert np.abs(np.diff(table[:-1], axis=0)).max() * TS > 1e-3


def test_the_controller_reads_the_state_at_its_own_sample():
    table = commands()
    t, sig, _, ctrl = run(table, U_max=[10.0, 10.0])
    assert len(ctrl.seen) == SAMPLES + 1  # samples t_0 .. t_N, one call each
    np.testing.assert_allclose([s[0] for s in ctrl.seen], t, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(np.array([s[1] for s in ctrl.seen]), sig["q"])
    np.testing.assert_array_equal(np.array([s[2] for s in ctrl.seen]), sig["q_dot"])
    np.testing.assert_array_equal(sig["q"][0], [0.3, -0.2])  # x0 unchanged at t_0
    np.testing.assert_array_equal(sig["q_dot"][0], [0.5, 1.0])
    np.testing.assert_array_equal(sig["U_cmd"], table)


def test_the_disturbance_is_subtracted_from_the_held_voltage():
    """q_ddot = U - d: a step d of 0.4 V from t_10 on joint 2 only lowers its increments by
    Ts d from period 10 on."""
    table = commands()
    step = Step(np.array([0.0, 0.4]), np.array([0.0, 10 * TS]))
    _, sig, _, _ = run(table, U_max=[10.0, 10.0], disturbance=step)
    d = np.where(np.arange(SAMPLES)[:, None] >= 10, [0.0, 0.4], 0.0)
    np.testing.assert_allclose(
        np.diff(sig["q_dot"], axis=0), TS * (table[:-1] - d), rtol=RTOL, atol=1e-15
    )


def test_saturation_clips_each_joint_at_its_own_limit():
    U_max = np.array([0.5, 2.0])
    table = commands(scale=3.0, seed=1)
    _, sig, _, _ = run(table, U_max=U_max)
    U, U_cmd = sig["U"], sig["U_cmd"]
    np.testing.assert_array_equal(U_cmd, table)
    np.testing.assert_array_equal(U, np.clip(table, -U_max, U_max))
    assert np.all(np.abs(U) <= U_max)
    over = np.abs(table) > U_max
    # the run exercises the clip on both joints, both sides, and also stays inside it
    for j in range(2):
        assert (table[:, j] > U_max[j]).any() and (table[:, j] < -U_max[j]).any()
        assert (~over[:, j]).any()
    np.testing.assert_array_equal(np.abs(U[over]), np.broadcast_to(U_max, over.shape)[over])
    # the plant integrates the clipped voltage, not the command
    np.testing.assert_allclose(np.diff(sig["q_dot"], axis=0), TS * U[:-1], rtol=RTOL, atol=1e-15)


def test_saturation_fraction_of_a_run_is_the_share_of_clipped_samples():
    U_max = np.array([0.5, 2.0])
    table = commands(scale=3.0, seed=1)
    t, sig, _, _ = run(table, U_max=U_max)
    m = compute_metrics(t, sig["q"], sig["q_d"], sig["U"], sig["U_cmd"], U_max, 0.0)
    expected = (np.abs(table) > U_max).sum(axis=0) / (SAMPLES + 1)
    assert m["saturation_fraction"] == pytest.approx(expected.tolist(), abs=0)
    assert 0 < expected[1] < expected[0] < 1
    assert m["max_abs_voltage"] == pytest.approx(U_max.tolist(), abs=0)
