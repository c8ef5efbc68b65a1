"""The closed loop of B runs advanced together (same sampling as :func:`run_loop`).

Runs share the time grid (duration, control period, RK4 step, log_every); everything
else is per run: gains, motors, plant (mass_scale, payload), reference, disturbance.
Plants are advanced by :class:`~voltage_asmc.sim.batch_plant.BatchPlant`, controllers
by the batch laws of :mod:`voltage_asmc.sim.batch_laws` (one per group of runs of one
controller structure, a per-run fallback otherwise). A run that diverges is stopped
(its row frozen) and reported with the serial loop's message; the others go on.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..controllers import Reference
from ..errors import SimulationError
from .batch_laws import batch_key, make_batch_law
from .batch_plant import BatchPlant, batchable


@dataclass
class BatchRun:
    """The outcome of one run of a batch: its log, or the error that stopped it."""

    t: np.ndarray | None
    signals: dict[str, np.ndarray] | None
    steps: int
    error: SimulationError | None = None


class _Disturbances:
    """d(t) of every run, each distinct disturbance evaluated once per change."""

    def __init__(self, dists: Sequence, n: int):
        groups: dict[tuple, list[int]] = {}
        objs: dict[tuple, object] = {}
        for b, d in enumerate(dists):
            key = _key(d, b)
            groups.setdefault(key, []).append(b)
            objs.setdefault(key, d)
        self.groups = []
        for key, rows in groups.items():
            sel = (
                slice(rows[0], rows[-1] + 1)
                if rows == list(range(rows[0], rows[-1] + 1))
                else np.array(rows)
            )
            self.groups.append([objs[key], sel, np.zeros(n), -np.inf])
        self.until = -np.inf

    def update(self, t: float, D: np.ndarray) -> bool:
        """Make D = d(t) (rows per run); True if any group was evaluated."""
        if t < self.until:
            return False
        until = np.inf
        for g in self.groups:
            d, sel, value, g_until = g
            if t >= g_until:
                d.evaluate_into(t, value)
                D[sel] = value
                g[3] = g_until = d.constant_until(t)
            until = min(until, g_until)
        self.until = until
        return True


def _key(obj, b: int) -> tuple:
    """Equal keys: disturbances of the same kind with equal public parameters."""
    try:
        items = tuple(
            (k, np.asarray(v).tobytes())
            for k, v in sorted(vars(obj).items())
            if not k.startswith("_")
        )
    except TypeError:
        return (id(obj), b)
    return (type(obj), items)


def run_batch(setups: Sequence, *, progress=None) -> list[BatchRun]:
    """Run the closed loops of ``setups`` (built by ``sim.simulator.build``) together.

    All setups must share n, duration, control period, step and log_every, and have
    batchable plants, no sensors and no input delay (the caller runs others serially).
    Returns one :class:`BatchRun` per setup, in order.
    """
    sim = setups[0].config.simulation
    Ts, duration, step = sim.control_period, sim.duration, sim.step
    N = int(np.floor(duration / Ts + 1e-9))
    sub = int(round(Ts / step))
    h = Ts / sub
    every = max(1, int(sim.log_every))
    logged = np.arange(0, N + 1, every)
    if logged[-1] != N:
        logged = np.append(logged, N)
    rows = len(logged)
    t_log = logged * Ts
    for s in setups:
        if not batchable(s.plant) or s.sensors is not None or s.config.simulation.delay_samples:
            raise ValueError("run_batch: a setup that only the serial loop runs")

    # order: by controller structure, then by model, so that groups are contiguous
    keys = [batch_key(s.controller) for s in setups]
    key_ids = {k: i for i, k in enumerate(dict.fromkeys(keys))}
    order = sorted(range(len(setups)), key=lambda b: key_ids[keys[b]])
    runs = [setups[b] for b in order]
    B, n = len(runs), runs[0].plant.n

    x0 = np.stack([s.x0 for s in runs])
    plant = BatchPlant([s.plant for s in runs], x0, h)
    laws = []
    start = 0
    while start < B:
        stop = start + 1
        while stop < B and keys[order[stop]] == keys[order[start]]:
            stop += 1
        law = make_batch_law([s.controller for s in runs[start:stop]])
        law.reset()
        laws.append((slice(start, stop), law))
        start = stop
    dists = _Disturbances([s.disturbance for s in runs], n)
    U_hi = np.stack([np.asarray(s.motors.U_max, dtype=float) for s in runs])
    U_lo = -U_hi
    max_speed = np.array([s.config.simulation.max_speed for s in runs])
    speed2 = float(np.min(max_speed) ** 2)
    names = runs[0].robot.names

    state_log = np.empty((rows, 3, B, n))
    U_cmd_log, U_log = np.empty((rows, B, n)), np.empty((rows, B, n))
    ctrl_logs: list[dict[str, np.ndarray]] = [{} for _ in laws]
    U_cmd = np.zeros((B, n))
    U = np.zeros((B, n))
    alive = np.ones(B, dtype=bool)
    last_row = np.full(B, rows - 1)
    errors: list[SimulationError | None] = [None] * B
    acc_needed = any(law.needs_acceleration for _, law in laws)
    X3 = plant.X[:3]
    Xflat = X3.reshape(-1)
    Q, V = plant.q, plant.q_dot
    D_acc = np.zeros((B, n))

    block = 1024
    kept = logged.tolist()
    r = 0
    next_logged = kept[0]
    with np.errstate(all="ignore"):
        for k in range(N + 1):
            t = k * Ts
            j = k % block
            if j == 0:
                tk = np.arange(k, min(k + block, N + 1)) * Ts
                refs = [
                    np.stack(parts, axis=1)
                    for parts in zip(*(s.trajectory(tk) for s in runs), strict=True)
                ]
            ref = Reference(refs[0][j], refs[1][j], refs[2][j], refs[3][j])
            acc = None
            if acc_needed:
                # the plant's q_ddot at t_k with the held U and d(t_k) (serial: derivative)
                saved = plant.D.copy()
                for g in dists.groups:
                    D_acc[g[1]] = g[0](t)
                plant.D[...] = D_acc
                plant.refresh_input()
                acc = plant.acceleration()
                plant.D[...] = saved
                plant.refresh_input()
            for sl, law in laws:
                ref_sl = Reference(ref.q[sl], ref.q_dot[sl], ref.q_ddot[sl], ref.q_dddot[sl])
                U_cmd[sl] = law.compute(t, Q[sl], V[sl], ref_sl, None if acc is None else acc[sl])
            np.minimum(U_cmd, U_hi, out=U)
            np.maximum(U, U_lo, out=U)
            if k == next_logged:
                state_log[r] = X3
                U_cmd_log[r] = U_cmd
                U_log[r] = U
                for (_, law), logs in zip(laws, ctrl_logs, strict=True):
                    for name, val in law.log_values().items():
                        arr = logs.get(name)
                        if arr is None:
                            arr = logs[name] = np.empty((rows, *val.shape))
                        arr[r] = val
                r += 1
                next_logged = kept[r] if r < rows else -1
            if k == N:
                break
            if not alive.all():
                U[~alive] = 0.0
            plant.set_input(U)
            plant.advance(t, sub, dists)
            if not Xflat.dot(Xflat) <= speed2:
                _stop_diverged(plant, X3, alive, errors, last_row, r, t + Ts, max_speed, names, x0)
            if progress is not None and k % max(1, (N + 1) // 200) == 0:
                progress(k, N)
    if progress is not None:
        progress(N, N)

    out: list[BatchRun | None] = [None] * B
    # one pass per log array puts the batch axis first: each run's signals are views
    states = np.moveaxis(state_log, 2, 0).copy()
    U_cmd_runs = np.moveaxis(U_cmd_log, 1, 0).copy()
    U_runs = np.moveaxis(U_log, 1, 0).copy()
    ctrl_runs = [{k: np.moveaxis(a, -2, 0).copy() for k, a in logs.items()} for logs in ctrl_logs]
    for i, b in enumerate(order):
        if errors[i] is not None:
            out[b] = BatchRun(None, None, 0, errors[i])
            continue
        s = runs[i]
        log = {"q": states[i, :, 0], "q_dot": states[i, :, 1], "Ia": states[i, :, 2]}
        q_d, q_d_dot, q_d_ddot, _ = s.trajectory(t_log)
        log.update(q_d=q_d, q_d_dot=q_d_dot, q_d_ddot=q_d_ddot)
        log.update(U_cmd=U_cmd_runs[i], U=U_runs[i])
        log["d"] = s.disturbance(t_log)
        for (sl, _), logs in zip(laws, ctrl_runs, strict=True):
            if sl.start <= i < sl.stop:
                log.update({name: arr[i - sl.start] for name, arr in logs.items()})
        out[b] = BatchRun(t_log, log, N * sub)
    return out  # type: ignore[return-value]


def _stop_diverged(plant, X3, alive, errors, last_row, r, t, max_speed, names, x0) -> None:
    n = plant.n
    V = plant.q_dot
    finite = np.isfinite(X3).all(axis=(0, 2))
    fast = np.abs(np.where(finite[:, None], V, 0.0)).max(axis=1) > max_speed
    bad = alive & (~finite | fast)
    for i in np.flatnonzero(bad):
        x = X3[:, i].reshape(-1)  # [q, q_dot, Ia] as in the serial loop
        if not np.isfinite(x).all():
            j = int(np.flatnonzero(~np.isfinite(x))[0]) % n
            what = "a state became NaN or infinite"
        else:
            j = int(np.argmax(np.abs(V[i])))
            what = f"|q_dot| = {abs(V[i, j]):.3g} exceeds simulation.max_speed = {max_speed[i]:g}"
        errors[i] = SimulationError(
            f"the simulation diverged at t = {t:.4f} s in joint '{names[j]}': {what}. "
            f"Lower the gains, shorten simulation.step, or check the motor constants.",
            t,
            names[j],
        )
        alive[i] = False
        last_row[i] = r - 1
        # frozen at rest at its initial state: keeps the other rows' arithmetic quiet
        plant.X[:3, i] = 0.0
        plant.X[0, i] = x0[i, :n]


__all__ = ["BatchRun", "run_batch", "pin"]
