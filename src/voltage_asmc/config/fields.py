"""Value types shared by the config schema and the models that read it.

A leaf: it imports nothing of the package but :mod:`voltage_asmc.errors`, so the
controllers and signals (which declare their own parameter models) can use it
without depending on the config schema.

Every number of a config is finite (``.inf`` and ``.nan`` are refused, naming the
field) and a number, never a boolean (``true`` is not 1). Every per-joint value
accepts a scalar (the same for every joint) or a list of length n; the length is
checked once the robot, and so n, is known (:func:`per_joint`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from ..errors import ConfigError, echo


def _not_boolean(value: Any) -> Any:
    """Refuse ``true`` / ``false`` where a number is expected (pydantic's lax mode
    would read them as 1 and 0)."""
    if isinstance(value, bool | np.bool_):
        raise ValueError("must be a number, not a boolean")
    return value


_NUMBER = BeforeValidator(_not_boolean)

#: a finite number (not a boolean) [any unit]
Real = Annotated[float, _NUMBER, Field(allow_inf_nan=False)]
Positive = Annotated[float, _NUMBER, Field(gt=0, allow_inf_nan=False)]
NonNegative = Annotated[float, _NUMBER, Field(ge=0, allow_inf_nan=False)]
#: a whole number (not a boolean, not 2.5); bounds are given where it is used
Integer = Annotated[int, _NUMBER]
PerJoint = Real | list[Real]
PerJointPositive = Positive | list[Positive]
PerJointNonNegative = NonNegative | list[NonNegative]


class FieldValueError(ValueError):
    """A check across several keys of a section that blames one of them: raised in a
    model validator, it is reported as ``<section>.<field>`` (not as the section).

    Attributes:
        field: The key at fault, as written in YAML (e.g. ``step``).
    """

    def __init__(self, field: str, reason: str):
        self.field = field
        super().__init__(reason)


class Section(BaseModel):
    """A section of a YAML file: unknown keys are errors, fields go by name or alias,
    and no float field takes inf or nan."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True, allow_inf_nan=False)


#: the controller of a config that names none (``controller.type``): the paper's ASMC
DEFAULT_CONTROLLER = "asmc"


def broadcast(value: Any, n: int) -> np.ndarray:
    """A scalar broadcast to, or a list checked against, n joints: a float array (n,).

    Raises:
        ValueError: a list whose length is not n (the message says what was expected).
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(
            f"expected a scalar or a list of {n} values (one per actuated joint), "
            f"got {len(value) if isinstance(value, list) else arr.shape} values: {echo(value)}"
        )
    return arr.copy()


def per_joint(value: Any, n: int, field: str, *, file: Path | None = None) -> np.ndarray:
    """:func:`broadcast` for a config value: a wrong length is a :class:`ConfigError`
    naming ``field`` (e.g. ``motors.R``) and ``file``."""
    try:
        return broadcast(value, n)
    except ValueError as exc:
        raise ConfigError(str(exc), field, file) from None
