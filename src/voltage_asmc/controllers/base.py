"""The controller interface shared by every controller.

A controller is sampled: at each control instant t_k it reads the measured
joint positions and velocities (and, if it asks for it, an acceleration
signal) and the reference sample, returns the commanded motor voltages U [V]
(held constant until t_{k+1}) and advances its own internal states (adaptive
laws, integrals) by one control period. It never sees the robot model or the
motor constants.

A controller knows nothing of config files: it gets its gains as a validated
parameter model, turns each per-joint gain into an array of length n
(:meth:`Controller.gain`) and raises plain :class:`ValueError` on a bad one
(:class:`GainError` names the gain); the caller names the config field and file
(:func:`voltage_asmc.controllers.gains.build_controller`).

Internal states that should be logged are declared in :attr:`Controller.logged`
(name -> unit, where ``{q}`` stands for the joint's unit, rad or m) and
returned by :meth:`Controller.log_values` as arrays whose leading shape is
free and whose last axis is the joint.

Batches: a controller class may also run B closed loops at once. Its law is then
written once on arrays whose last axis is the joint and whose other leading axes are
free: one run works on arrays (n,), a batch on (B, n). :meth:`Controller.batch_key`
says which controllers can share a batch (same class and structure: basis, terms,
switching kind...), :meth:`Controller.stack` makes one controller of B of them, whose
``compute`` takes and returns (B, n) arrays and whose logged states carry the batch
axis just before the joint axis. The law's operations are elementwise, in one order,
so that row b of a batch equals run b alone. A class without a batch form (the
default) is run once per run by the batch engine.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from pydantic import BaseModel, ConfigDict, model_validator

from ..config.fields import NonNegative, broadcast
from .switching import Switching, make_switch, stack_switch


class GainError(ValueError):
    """A gain that does not fit the robot (e.g. a list of the wrong length).

    Attributes:
        key: The gain's key as written in a config (its alias, e.g. ``lambda``).
        reason: What is wrong.
    """

    def __init__(self, key: str, reason: str):
        self.key = key
        self.reason = reason
        super().__init__(f"gain '{key}': {reason}")


class ControllerParams(BaseModel):
    """Base of every controller's gain model (unknown keys are errors)."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, allow_inf_nan=False)


class SwitchingParams(ControllerParams):
    """Gains of a sliding-mode controller: its sign() may get a boundary layer.

    ``switching: sign`` (default, the paper's law) | ``sat`` | ``tanh`` with
    width ``phi`` in the units of the controller's sliding variable.
    """

    switching: Switching = "sign"
    phi: NonNegative = 0.0

    @model_validator(mode="after")
    def _layer_width(self):
        if self.switching != "sign" and self.phi <= 0:
            raise ValueError(f"switching '{self.switching}' needs phi > 0")
        return self


@dataclass(frozen=True)
class ControllerContext:
    """What a controller may know besides its gains: sizes and the voltage limit."""

    n: int
    control_period: float  # Ts [s]
    U_max: np.ndarray  # [V], known actuator limit (for optional anti-windup)
    joint_names: tuple[str, ...] = ()


@dataclass
class Reference:
    """Reference sample: q_d [rad|m] and its first three time derivatives."""

    q: np.ndarray
    q_dot: np.ndarray
    q_ddot: np.ndarray
    q_dddot: np.ndarray


class Controller(ABC):
    """Base class. Subclasses set ``name``, ``Params`` and ``logged``."""

    name: ClassVar[str]
    #: human name for figures and reports (default: ``name``)
    title: ClassVar[str]
    Params: ClassVar[type[ControllerParams]]
    logged: ClassVar[dict[str, str]] = {}
    #: True if :meth:`compute` needs the acceleration signal ``q_ddot``; a
    #: controller may set it per instance (e.g. from its params)
    needs_acceleration: bool = False

    def __init_subclass__(cls, **kwargs) -> None:
        super().__init_subclass__(**kwargs)
        if "title" not in cls.__dict__ and "name" in cls.__dict__:
            cls.title = cls.name

    def __init__(self, params: ControllerParams, ctx: ControllerContext):
        self.params = params
        self.ctx = ctx
        self.n = ctx.n
        self.Ts = ctx.control_period
        #: sign() of the law, or its boundary-layer replacement (SwitchingParams)
        self.switch = make_switch(getattr(params, "switching", "sign"), getattr(params, "phi", 0.0))

    def gain(self, name: str) -> np.ndarray:
        """The per-joint gain ``name`` (a field of :attr:`Params`) as an array (n,).

        Raises:
            GainError: a list whose length is not n (naming the gain's config key).
        """
        field = self.Params.model_fields[name]
        try:
            return broadcast(getattr(self.params, name), self.n)
        except ValueError as exc:
            raise GainError(field.alias or name, str(exc)) from None

    @abstractmethod
    def reset(self) -> None:
        """Put every internal state back to its initial value (zero)."""

    @abstractmethod
    def compute(
        self,
        t: float,
        q: np.ndarray,
        q_dot: np.ndarray,
        ref: Reference,
        q_ddot: np.ndarray | None = None,
    ) -> np.ndarray:
        """Commanded voltages U [V] at t [s]; advances internal states to t + Ts."""

    def log_values(self) -> dict[str, np.ndarray]:
        """Internal states at the last :meth:`compute` instant (before its update)."""
        return {}

    def batch_key(self) -> Hashable | None:
        """Controllers with equal keys can be :meth:`stack`-ed into one batch; ``None``
        (the default): this controller has no batch form."""
        return None

    @classmethod
    def stack(cls, controllers: Sequence[Controller]) -> Controller:
        """One controller that runs ``controllers`` (B of one :meth:`batch_key`) as a
        batch: ``compute`` on (B, n) arrays, row b being ``controllers[b]``'s run."""
        raise NotImplementedError(f"controller '{cls.name}' has no batch form")

    @staticmethod
    def stacked(controllers: Sequence[Controller], name: str) -> np.ndarray:
        """The attribute ``name`` (an array (n,)) of every controller, stacked (B, n)."""
        return np.stack([getattr(c, name) for c in controllers])

    @staticmethod
    def stacked_switch(controllers: Sequence[Controller]):
        """The switch of a batch of controllers of one switching kind (each run its
        own boundary-layer width phi)."""
        kind = getattr(controllers[0].params, "switching", "sign")
        return stack_switch(kind, [getattr(c.params, "phi", 0.0) for c in controllers])
