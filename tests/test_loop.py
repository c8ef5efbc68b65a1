"""The sampled loop (sim/loop.py) and its parts, on small plants with known answers.

The input delay (Remark 1): on a time-invariant plant at rest (unit double integrators,
RK4 exact for a held input), an open-loop command u(t) delayed by D samples gives
q_delayed(t_k) = q(t_{k-D}) exactly and q = 0 up to t_D, and the applied U is the
clipped command of D samples earlier (zero before). The log: which control samples are
kept, and that keeping fewer changes nothing else. The parts: the reference blocks, the
delay line, the event schedule, the divergence guard, the log's reserved names.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import pytest

from voltage_asmc.controllers import Controller, ControllerContext, Reference, make_controller
from voltage_asmc.controllers.base import ControllerParams
from voltage_asmc.controllers.gains import params_for
from voltage_asmc.errors import SimulationError
from voltage_asmc.model.plant import DoubleIntegrator
from voltage_asmc.signals.disturbance import Disturbance, NoDisturbance, make_disturbance
from voltage_asmc.signals.trajectory import Cosine
from voltage_asmc.sim import LoopOptions, run_loop
from voltage_asmc.sim.loop import (
    DelayLine,
    DivergenceGuard,
    EventSchedule,
    reference_samples,
)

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


class Logs(OpenLoop):
    """OpenLoop that logs one state under a given name (and may return a bad shape)."""

    def __init__(self, params, ctx, state="z", shape=(2,)):
        super().__init__(params, ctx)
        self.state, self.shape = state, shape

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        return np.zeros(self.shape)

    def log_values(self):
        return {self.state: np.ones(2)}


def double_integrator(n=2, q0=None):
    plant = DoubleIntegrator(n)
    traj = Cosine(np.full(n, 0.6), np.full(n, 28.0), np.zeros(n))
    q0 = np.zeros(n) if q0 is None else q0
    return plant, traj, plant.initial_state(q0, np.zeros(n))


def run_open_loop(delay_samples: int, U_max: float = 1e6):
    n = 2
    ctx = ControllerContext(n, TS, np.full(n, U_max))
    plant, traj, x0 = double_integrator(n)
    dist = make_disturbance(NoDisturbance(type="none"), n)
    ctrl = OpenLoop(ControllerParams(), ctx)
    opts = LoopOptions(0.5, TS, TS / 2, delay_samples=delay_samples)
    return run_loop(plant, ctrl, traj, dist, ctx.U_max, x0, opts)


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


def test_open_loop_log_layout_and_steps():
    t, sig, steps = run_open_loop(0)
    assert steps == 1000 and len(t) == 501
    np.testing.assert_array_equal(t, np.arange(501) * TS)
    assert list(sig) == ["q", "q_dot", "q_d", "q_d_dot", "q_d_ddot", "U_cmd", "U", "d"]
    np.testing.assert_array_equal(sig["U_cmd"][:, 0], 3.0 * np.sin(7.0 * t) + 0.5)


@pytest.mark.parametrize("every", [1, 3])
def test_log_every_on_the_generic_stepper_path(every):
    """run_loop on a DoubleIntegrator (generic RK4 through derivative_into): same rows kept."""
    n = 2
    ctx = ControllerContext(n, 1e-3, np.full(n, 40.0))
    runs = {}
    for k in (1, every):
        ctrl = make_controller("asmc", params_for({"type": "asmc"}), ctx)
        plant, traj, x0 = double_integrator(n, np.array([0.04, 0.05]))
        opts = LoopOptions(0.1, 1e-3, 5e-4, log_every=k)
        runs[k] = run_loop(plant, ctrl, traj, Disturbance(n), ctx.U_max, x0, opts)
    (t1, s1, steps1), (tk, sk, stepsk) = runs[1], runs[every]
    kept = sorted(set(range(0, 101, every)) | {100})
    np.testing.assert_array_equal(tk, t1[kept])
    assert steps1 == stepsk == 200
    for name in ("q", "q_dot", "U", "P_hat"):
        np.testing.assert_array_equal(sk[name], s1[name][kept])
    # the loop moved the plant: q follows the reference's start, q_dot grew from 0
    assert np.all(np.abs(s1["q_dot"][-1]) > 0)


@pytest.mark.parametrize("state", ["q", "U", "q_meas", "Ia"])
def test_a_controller_state_may_not_take_a_plant_signal_name(state):
    ctx = ControllerContext(2, TS, np.full(2, 1.0))
    plant, traj, x0 = double_integrator()
    ctrl = Logs(ControllerParams(), ctx, state=state)
    with pytest.raises(SimulationError, match=f"state '{state}' clashes with a plant signal"):
        run_loop(plant, ctrl, traj, Disturbance(2), ctx.U_max, x0, LoopOptions(0.01, TS, TS))


def test_a_controller_state_is_logged_under_its_name():
    ctx = ControllerContext(2, TS, np.full(2, 1.0))
    plant, traj, x0 = double_integrator()
    ctrl = Logs(ControllerParams(), ctx, state="z")
    t, sig, _ = run_loop(
        plant, ctrl, traj, Disturbance(2), ctx.U_max, x0, LoopOptions(0.01, TS, TS)
    )
    np.testing.assert_array_equal(sig["z"], np.ones((len(t), 2)))
    assert list(sig)[-1] == "z"


def test_a_command_of_the_wrong_shape_stops_the_run():
    ctx = ControllerContext(2, TS, np.full(2, 1.0))
    plant, traj, x0 = double_integrator()
    ctrl = Logs(ControllerParams(), ctx, shape=(3,))
    with pytest.raises(SimulationError, match=r"returned shape \(3,\), expected \(2,\)"):
        run_loop(plant, ctrl, traj, Disturbance(2), ctx.U_max, x0, LoopOptions(0.01, TS, TS))


@pytest.mark.parametrize("samples", [0, 5, 1023, 1024, 1025, 2500])
def test_reference_blocks_are_the_reference_at_every_sample(samples):
    traj = Cosine(np.array([0.6, 0.2]), np.array([28.0, 3.0]), np.array([0.0, 0.1]))
    refs = list(reference_samples(traj, samples, TS))
    assert len(refs) == samples + 1
    for k in sorted({0, samples // 2, max(0, samples - 1), samples}):
        expected = traj(np.array([k * TS]))
        got = refs[k]
        assert isinstance(got, Reference)
        for have, want in zip((got.q, got.q_dot, got.q_ddot, got.q_dddot), expected, strict=True):
            np.testing.assert_array_equal(have, want[0])


def test_delay_line_is_a_fifo_of_D_commands():
    line, out = DelayLine(3, 2), np.empty(2)
    seen = []
    for k in range(6):
        line.shift(k, np.full(2, float(k + 1)), out)
        seen.append(out[0])
    assert seen == [0.0, 0.0, 0.0, 1.0, 2.0, 3.0]


def test_without_delay_the_applied_voltage_is_the_clipped_command():
    _, sig, _ = run_open_loop(0, U_max=1.0)
    np.testing.assert_array_equal(sig["U"], np.clip(sig["U_cmd"], -1.0, 1.0))
    assert (np.abs(sig["U_cmd"]) > 1.0).any() and (np.abs(sig["U_cmd"]) < 1.0).any()


class Event:
    def __init__(self, time, journal):
        self.time, self.journal = time, journal

    def apply(self):
        self.journal.append(("apply", self.time))

    def undo(self):
        self.journal.append(("undo", self.time))


def test_event_schedule_undoes_all_then_applies_each_at_its_first_sample():
    journal = []
    events = [Event(0.0025, journal), Event(0.0, journal), Event(0.002, journal)]
    schedule = EventSchedule(events, TS)
    assert journal == [("undo", 0.002), ("undo", 0.0), ("undo", 0.0025)]
    journal.clear()
    applied_at = {}
    for k in range(5):
        if k == schedule.next_sample:
            schedule.apply_due(k)
            applied_at[k] = list(journal)
            journal.clear()
    # t = 0.0025 s takes effect at the first sample at or after it: t_3
    assert applied_at == {0: [("apply", 0.0)], 2: [("apply", 0.002)], 3: [("apply", 0.0025)]}
    assert schedule.next_sample == -1
    assert EventSchedule([], TS).next_sample == -1


def test_divergence_guard_names_the_joint():
    guard = DivergenceGuard(10.0, ["a", "b"], 2)
    assert guard.bound == 100.0
    guard.check(np.array([1e6, 0.0, 9.0, -9.0]), 0.5)  # large q, bounded speed: fine
    with pytest.raises(SimulationError, match="joint 'b': |q_dot| = 11") as info:
        guard.check(np.array([0.0, 0.0, 1.0, -11.0]), 0.5)
    assert (info.value.time, info.value.joint) == (0.5, "b")
    with pytest.raises(SimulationError, match="joint 'a': a state became NaN"):
        guard.check(np.array([0.0, 0.0, np.nan, 0.0]), 0.5)


def test_a_diverging_plant_stops_the_loop_at_the_next_sample():
    ctx = ControllerContext(2, TS, np.full(2, 1e6))
    plant, traj, x0 = double_integrator()
    ctrl = OpenLoop(ControllerParams(), ctx)
    opts = LoopOptions(1.0, TS, TS, max_speed=0.01, joint_names=("x", "y"))
    with pytest.raises(SimulationError, match="diverged") as info:
        run_loop(plant, ctrl, traj, Disturbance(2), ctx.U_max, x0, opts)
    # U ~ [0.5, -2] V near t = 0: |q_dot| of joint y ~ 2 k Ts passes 0.01 after 6 periods
    assert info.value.joint == "y" and info.value.time == pytest.approx(6 * TS)
