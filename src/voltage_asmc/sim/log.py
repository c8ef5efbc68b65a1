"""The log of the sampled loop: preallocated rows for the kept control samples.

Per kept sample the loop records the plant state (one row, split into q, q_dot and the
plant's extra states at the end), the commanded and applied voltages, what the
controller measured (with a sensor model) and the controller's logged states. The
time-only signals (the reference, d) are evaluated once, vectorised, at the end.
Signal names and units: :mod:`voltage_asmc.results.signals`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..controllers import Controller
from ..errors import SimulationError
from ..model.plant import Plant
from ..results.signals import reserved_names
from ..signals.disturbance import Disturbance


class Log:
    """Rows for the control samples ``kept`` (increasing, from 0).

    Attributes:
        next_sample: The next control sample to record (-1 once every row is full).
    """

    __slots__ = (
        "U",
        "U_cmd",
        "_kept",
        "_row",
        "controller",
        "controller_states",
        "measured",
        "n",
        "next_sample",
        "plant",
        "reserved",
        "rows",
        "state",
        "t",
    )

    def __init__(
        self,
        plant: Plant,
        controller: Controller,
        kept: np.ndarray,
        control_period: float,
        measured: bool = False,
    ):
        n, rows = plant.n, len(kept)
        self.n, self.rows = n, rows
        self.plant, self.controller = plant, controller
        self.t = kept * control_period  # [s]
        self.state = np.empty((rows, plant.state_size))
        self.U_cmd, self.U = np.empty((rows, n)), np.empty((rows, n))  # [V]
        self.measured = np.empty((rows, 2 * n)) if measured else None
        self.controller_states: dict[str, np.ndarray] = {}
        self.reserved = reserved_names(plant.extra)
        self._kept = kept.tolist()
        self._row = 0
        self.next_sample = self._kept[0]

    def record(
        self,
        x: np.ndarray,
        U_cmd: np.ndarray,
        U: np.ndarray,
        q_m: np.ndarray,
        v_m: np.ndarray,
        t: float,
    ) -> int:
        """Record sample ``next_sample`` at time t [s]; return the next one to record."""
        r = self._row
        self.state[r] = x
        self.U_cmd[r] = U_cmd
        self.U[r] = U
        measured = self.measured
        if measured is not None:
            measured[r, : self.n] = q_m
            measured[r, self.n :] = v_m
        states = self.controller_states
        for name, val in self.controller.log_values().items():
            try:
                states[name][r] = val
            except KeyError:  # first time this state is seen
                self._add_state(name, val, r, t)
        self._row = r = r + 1
        self.next_sample = self._kept[r] if r < self.rows else -1
        return self.next_sample

    def _add_state(self, name: str, val: np.ndarray, r: int, t: float) -> None:
        """Make the rows of a controller state seen for the first time at row r."""
        if name in self.reserved:
            raise SimulationError(
                f"controller state '{name}' clashes with a plant signal", t
            ) from None  # raised while a KeyError is handled: not its consequence
        self.controller_states[name] = np.empty((self.rows, *np.shape(val)))
        self.controller_states[name][r] = val

    def signals(
        self, trajectory: Callable, disturbance: Disturbance
    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(t [s], name -> array (rows, ..., n)): q, q_dot, the plant's extra states, q_d,
        q_d_dot, q_d_ddot, U_cmd, U, q_meas and q_dot_meas (with a sensor model), d, then
        the controller's states."""
        n, t = self.n, self.t
        log: dict[str, np.ndarray] = {"q": self.state[:, :n], "q_dot": self.state[:, n : 2 * n]}
        for i, name in enumerate(self.plant.extra):
            log[name] = self.state[:, (2 + i) * n : (3 + i) * n]
        q_d, q_d_dot, q_d_ddot, _ = trajectory(t)
        log.update(q_d=q_d, q_d_dot=q_d_dot, q_d_ddot=q_d_ddot, U_cmd=self.U_cmd, U=self.U)
        if self.measured is not None:
            log.update(q_meas=self.measured[:, :n], q_dot_meas=self.measured[:, n:])
        log["d"] = disturbance(t)
        log.update(self.controller_states)
        return t, log
