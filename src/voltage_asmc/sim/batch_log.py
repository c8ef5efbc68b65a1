"""The log of a batch of runs: preallocated rows for the kept control samples, the
batch axis before the joint axis, so that one copy per signal records every run.

``full`` keeps what the serial :class:`~voltage_asmc.sim.log.Log` keeps (state,
commands, the controllers' states); otherwise only what the metrics need (q, U_cmd,
U), a sixth of the memory of an ASMC run.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..errors import SimulationError
from ..results.signals import reserved_names
from ..signals.disturbance import Disturbance
from .batch_control import BatchControl


class BatchLog:
    """Rows for the control samples ``kept`` (increasing, from 0) of B runs of n joints.

    Attributes:
        next_sample: The next control sample to record (-1 once every row is full).
    """

    def __init__(self, B: int, n: int, kept: np.ndarray, control: BatchControl, full: bool):
        rows = len(kept)
        self.n, self.rows, self.full = n, rows, full
        self.control = control
        self.state = np.empty((rows, 3, B, n)) if full else np.empty((rows, 1, B, n))
        self.U_cmd, self.U = np.empty((rows, B, n)), np.empty((rows, B, n))  # [V]
        self.states: list[dict[str, np.ndarray]] = [{} for _ in control.groups]
        self.reserved = reserved_names({"Ia": "A"})
        self._kept = kept.tolist()
        self._row = 0
        self.next_sample = self._kept[0]

    def record(self, X3: np.ndarray, U_cmd: np.ndarray, U: np.ndarray, t: float) -> list:
        """Record sample ``next_sample`` (X3: [q, q_dot, Ia] (3, B, n)); returns the
        controller groups that fail here: (rows, SimulationError) for a logged state whose
        name clashes with a plant signal, as the serial log says."""
        r = self._row
        self.state[r] = X3 if self.full else X3[:1]
        self.U_cmd[r] = U_cmd
        self.U[r] = U
        failed = []
        if self.full:
            for (rows, law), states in zip(self.control.groups, self.states, strict=True):
                for name, val in law.log_values().items():
                    arr = states.get(name)
                    if arr is None:
                        if name in self.reserved:
                            error = f"controller state '{name}' clashes with a plant signal"
                            failed.append((rows, SimulationError(error, t)))
                            continue
                        arr = states[name] = np.empty((self.rows, *np.shape(val)))
                    arr[r] = val
        self._row = r = r + 1
        self.next_sample = self._kept[r] if r < self.rows else -1
        return failed

    def signals(
        self, b: int, t: np.ndarray, trajectory: Callable, disturbance: Disturbance
    ) -> dict[str, np.ndarray]:
        """Run b's signals, in the serial log's order (:meth:`Log.signals
        <voltage_asmc.sim.log.Log.signals>`): q, q_dot, Ia, q_d, q_d_dot, q_d_ddot, U_cmd,
        U, d, the controller's states; with ``full`` False only q, q_d, U_cmd, U (views)."""
        q_d, q_d_dot, q_d_ddot, _ = trajectory(t)
        if not self.full:
            return {
                "q": self.state[:, 0, b],
                "q_d": q_d,
                "U_cmd": self.U_cmd[:, b],
                "U": self.U[:, b],
            }
        own = np.ascontiguousarray
        log = {"q": own(self.state[:, 0, b]), "q_dot": own(self.state[:, 1, b])}
        log["Ia"] = own(self.state[:, 2, b])
        log.update(q_d=q_d, q_d_dot=q_d_dot, q_d_ddot=q_d_ddot)
        log.update(U_cmd=own(self.U_cmd[:, b]), U=own(self.U[:, b]))
        log["d"] = disturbance(t)
        for (rows, _), states in zip(self.control.groups, self.states, strict=True):
            if rows.start <= b < rows.stop:
                log.update({k: own(a[..., b - rows.start, :]) for k, a in states.items()})
        return log
