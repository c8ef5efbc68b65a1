"""What the sampled loop (sim/loop.py, sim/log.py) hands to the controller and what it
keeps, on a small time-varying plant with two extra state blocks:

* the controller reads q = x[:n], q_dot = x[n:2n] of the plant at t_k (or, with a sensor
  model, ``sensors.measure(q, q_dot)``, logged as q_meas, q_dot_meas); a controller that
  asks for it also gets q_ddot = plant.acceleration(t_k, x_k, U, d(t_k)) with U the
  voltage still held from the last period (zero before the first), any other None;
* a plant change takes effect at the first sample at or after its time, before the
  controller reads that sample;
* the log holds every state block as the plant's own stepper advances it with the logged
  voltages, the reference and d at the logged times;
* progress(k, N) is reported every max(1, (N + 1) // 200)-th sample, then (N, N);
* the divergence guard stops only a non-finite state or |q_dot| > max_speed.
"""

from __future__ import annotations

import re
from typing import ClassVar

import numpy as np
import pytest

from voltage_asmc.controllers import Controller, ControllerContext
from voltage_asmc.controllers.base import ControllerParams
from voltage_asmc.errors import SimulationError
from voltage_asmc.model.plant import Plant
from voltage_asmc.signals.disturbance import Disturbance, Step
from voltage_asmc.signals.trajectory import Cosine
from voltage_asmc.sim import LoopOptions, run_loop
from voltage_asmc.sim.log import Log
from voltage_asmc.sim.loop import DivergenceGuard

TS = 1e-2
N = 20


class Coupled(Plant):
    """q' = q_dot, q_dot' = U - d + a + t, a' = b, b' = -a: depends on t and on its two
    extra blocks (so each block and t must reach it)."""

    n = 2
    extra = {"a": "A", "b": "V"}

    def derivative(self, t, x, U, d):
        v, a, b = x[2:4], x[4:6], x[6:8]
        return np.concatenate((v, U - d + a + t, b, -a))


class Recorder(Controller):
    """U_k = a known function of k and of what it reads; records what it was given."""

    name = "recorder"
    Params = ControllerParams
    logged: ClassVar[dict[str, str]] = {}

    def __init__(self, params, ctx, needs_acceleration=False):
        super().__init__(params, ctx)
        self.needs_acceleration = needs_acceleration
        self.seen: list[tuple] = []

    def reset(self) -> None:
        self.seen.clear()

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        self.seen.append((t, q.copy(), q_dot.copy(), None if q_ddot is None else q_ddot.copy()))
        return np.array([np.sin(3 * t) - 0.5 * q[0], 0.3 - q_dot[1]])


X0 = np.array([0.1, -0.2, 0.3, 0.4, 1.0, -1.0, 0.5, 2.0])
D = Step(np.array([0.0, 0.7]), np.array([0.0, 0.055]))  # d jumps on joint 2 at 0.055 s
TRAJ = Cosine(np.array([0.6, 0.2]), np.array([2.0, 1.0]), np.array([0.0, 0.1]))


def run(needs_acceleration=False, sensors=None, events=(), substeps=2):
    ctx = ControllerContext(2, TS, np.full(2, 0.4))
    ctrl = Recorder(ControllerParams(), ctx, needs_acceleration)
    opts = LoopOptions(N * TS, TS, TS / substeps)
    plant = Coupled()
    t, sig, _ = run_loop(plant, ctrl, TRAJ, D, ctx.U_max, X0, opts, sensors=sensors, events=events)
    return plant, ctrl, t, sig


def replay(plant, U, substeps=2):
    """The states x_0..x_N of the plant's own stepper with the held voltages U_k."""
    stepper = plant.rk4_stepper(X0.copy(), TS / substeps, D)
    xs = [stepper.x.copy()]
    for k in range(N):
        stepper.set_input(U[k])
        stepper.advance(k * TS, substeps)
        xs.append(stepper.x.copy())
    return np.array(xs)


def test_the_log_holds_every_state_block_the_reference_and_d():
    plant, ctrl, t, sig = run()
    x = replay(plant, sig["U"])
    for name, block in (("q", 0), ("q_dot", 1), ("a", 2), ("b", 3)):
        np.testing.assert_array_equal(sig[name], x[:, 2 * block : 2 * block + 2], err_msg=name)
    assert (np.abs(sig["U_cmd"]) > 0.4).any()  # saturated, and the plant got the clipped U
    for name, value in zip(("q_d", "q_d_dot", "q_d_ddot"), TRAJ(t), strict=False):
        np.testing.assert_array_equal(sig[name], value, err_msg=name)
    np.testing.assert_array_equal(sig["d"], D(t))
    assert sig["d"][-1, 1] == 0.7 and sig["d"][0, 1] == 0.0
    assert list(sig) == ["q", "q_dot", "a", "b", "q_d", "q_d_dot", "q_d_ddot", "U_cmd", "U", "d"]


def test_the_controller_reads_q_and_q_dot_and_no_acceleration_unless_it_asks():
    plant, ctrl, t, sig = run()
    assert len(ctrl.seen) == N + 1
    for k, (tk, q, q_dot, q_ddot) in enumerate(ctrl.seen):
        assert tk == pytest.approx(k * TS, abs=1e-15)
        np.testing.assert_array_equal(q, sig["q"][k])
        np.testing.assert_array_equal(q_dot, sig["q_dot"][k])
        assert q_ddot is None


def test_a_controller_that_asks_gets_the_acceleration_with_the_held_voltage():
    plant, ctrl, t, sig = run(needs_acceleration=True)
    x = replay(plant, sig["U"])
    held = np.vstack([np.zeros(2), sig["U"][:-1]])  # U of the last period, 0 before
    for k, (tk, _, _, q_ddot) in enumerate(ctrl.seen):
        want = plant.acceleration(tk, x[k], held[k], D(tk))
        np.testing.assert_array_equal(q_ddot, want)
    assert ctrl.seen[-1][3][1] != ctrl.seen[0][3][1]  # d, U and t all moved it


class Offset:
    """A sensor model: q + offset and 2 q_dot; counts resets and keeps what it was given.

    The offset is drawn afresh in every process: the log's rows are np.empty, and memory
    that a forked worker inherits may hold the rows of the same run made in its parent."""

    def __init__(self):
        self.resets, self.given = 0, []
        self.offset = np.random.default_rng().uniform(0.01, 0.02)

    def reset(self):
        self.resets += 1

    def measure(self, q, q_dot):
        self.given.append((q.copy(), q_dot.copy()))
        return q + self.offset, 2.0 * q_dot


def test_with_sensors_the_controller_sees_and_the_log_keeps_the_measurements():
    sensors = Offset()
    plant, ctrl, t, sig = run(sensors=sensors)
    assert sensors.resets == 1 and len(sensors.given) == N + 1
    x = replay(plant, sig["U"])
    np.testing.assert_array_equal([g[0] for g in sensors.given], x[:, :2])
    np.testing.assert_array_equal([g[1] for g in sensors.given], x[:, 2:4])
    np.testing.assert_array_equal(sig["q"], x[:, :2])  # the plant's own q is logged too
    np.testing.assert_array_equal(sig["q_meas"], x[:, :2] + sensors.offset)
    np.testing.assert_array_equal(sig["q_dot_meas"], 2.0 * x[:, 2:4])
    np.testing.assert_array_equal([s[1] for s in ctrl.seen], sig["q_meas"])
    np.testing.assert_array_equal([s[2] for s in ctrl.seen], sig["q_dot_meas"])


class Mark:
    """A plant change that notes how many samples the controller had read when applied."""

    def __init__(self, time, ctrl_box, journal):
        self.time, self.box, self.journal = time, ctrl_box, journal

    def apply(self):
        self.journal.append(("apply", self.time, len(self.box[0].seen)))

    def undo(self):
        self.journal.append(("undo", self.time, None))


def test_plant_changes_take_effect_at_their_sample_before_the_controller_reads_it():
    journal, box = [], [None]
    events = [Mark(0.0351, box, journal), Mark(0.03, box, journal), Mark(0.0, box, journal)]

    class Boxed(Recorder):
        def __init__(self, *a, **k):
            super().__init__(*a, **k)
            box[0] = self

    ctx = ControllerContext(2, TS, np.full(2, 0.8))
    opts = LoopOptions(N * TS, TS, TS)
    run_loop(Coupled(), Boxed(ControllerParams(), ctx), TRAJ, D, ctx.U_max, X0, opts,
             events=events)  # fmt: skip
    undone = [e for e in journal if e[0] == "undo"]
    assert [e[1] for e in undone] == [0.0, 0.03, 0.0351]  # all undone first, last one first
    applied = [(e[1], e[2]) for e in journal if e[0] == "apply"]
    # t = 0 before sample 0 is read, 0.03 s at sample 3, 0.0351 s at sample 4
    assert applied == [(0.0, 0), (0.03, 3), (0.0351, 4)]


@pytest.mark.parametrize("samples", [50, 998, 999, 1000])
def test_progress_every_max_1_n_plus_1_over_200_samples_then_the_end(samples):
    ctx = ControllerContext(2, 1e-3, np.full(2, 0.8))
    calls: list[tuple[int, int]] = []
    opts = LoopOptions(samples * 1e-3, 1e-3, 1e-3)
    run_loop(Coupled(), Recorder(ControllerParams(), ctx), TRAJ, Disturbance(2), ctx.U_max, X0,
             opts, progress=lambda k, n: calls.append((k, n)))  # fmt: skip
    every = max(1, (samples + 1) // 200)
    assert calls == [(k, samples) for k in range(0, samples, every)] + [(samples, samples)]


def test_divergence_guard_edges():
    guard = DivergenceGuard(10.0, ["a", "b"], 2)
    guard.check(np.array([0.0, 0.0, 10.0, -10.0]), 0.1)  # |q_dot| = max_speed: fine
    guard.check(np.array([0.0, 0.0, 1.0, -1.0, 1e6, -1e6]), 0.1)  # a large extra state: fine
    message = "in joint 'b': |q_dot| = 11 exceeds simulation.max_speed = 10. Lower the gains"
    with pytest.raises(SimulationError, match=re.escape(message)) as info:
        guard.check(np.array([0.0, 0.0, 1.0, -11.0, 0.0, 0.0]), 0.25)
    assert str(info.value).startswith("the simulation diverged at t = 0.2500 s")
    with pytest.raises(SimulationError, match=re.escape("joint 'b': a state became NaN")):
        guard.check(np.array([0.0, 0.0, 1.0, -1.0, 0.0, np.inf]), 0.25)


def test_the_log_by_itself():
    """Without ``measured`` no q_meas rows; next_sample is -1 once every row is full; a
    state that clashes with a plant signal is reported at the time of its first sample."""
    ctx = ControllerContext(2, TS, np.full(2, 0.8))
    plant, ctrl = Coupled(), Recorder(ControllerParams(), ctx)
    log = Log(plant, ctrl, np.array([0, 2]), TS)
    assert log.next_sample == 0
    assert log.record(X0, np.ones(2), np.ones(2), X0[:2], X0[2:4], 0.0) == 2
    assert log.record(X0, np.ones(2), np.ones(2), X0[:2], X0[2:4], 0.02) == -1
    assert log.next_sample == -1
    t, sig = log.signals(TRAJ, D)
    assert "q_meas" not in sig and "q_dot_meas" not in sig
    np.testing.assert_array_equal(t, [0.0, 0.02])
    ctrl.log_values = lambda: {"a": np.zeros(2)}  # the name of a plant block
    clash = Log(plant, ctrl, np.array([0, 1]), TS)
    with pytest.raises(SimulationError, match="clashes with a plant signal") as info:
        clash.record(X0, np.ones(2), np.ones(2), X0[:2], X0[2:4], 0.5)
    assert info.value.time == 0.5


class LateState(Recorder):
    """Logs a state named like a plant block from its fourth sample on."""

    def log_values(self):
        return {"a": np.zeros(2)} if len(self.seen) > 3 else {}


def test_a_clashing_state_stops_the_run_at_the_sample_it_first_appears():
    ctx = ControllerContext(2, TS, np.full(2, 0.4))
    opts = LoopOptions(N * TS, TS, TS)
    with pytest.raises(SimulationError, match="state 'a' clashes") as info:
        run_loop(Coupled(), LateState(ControllerParams(), ctx), TRAJ, D, ctx.U_max, X0, opts)
    assert info.value.time == pytest.approx(3 * TS, abs=1e-15)


class Note:
    def __init__(self, time):
        self.time = time

    def apply(self):
        pass

    def undo(self):
        pass


def test_a_late_plant_change_keeps_its_own_sample():
    """ceil(t / Ts): a change at 0.2 s with Ts = 1 ms comes at sample 200, one at 1e308 s
    never within a run."""
    from voltage_asmc.sim.loop import EventSchedule

    assert EventSchedule([Note(0.2)], 1e-3).next_sample == 200
    assert EventSchedule([Note(123456.789)], 1e-3).next_sample == 123456789
    assert EventSchedule([Note(1e308)], 1e-3).next_sample > 10**15
