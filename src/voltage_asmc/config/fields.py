"""Value types shared by the config schema and the models that read it.

A leaf: it imports nothing of the package but :mod:`voltage_asmc.errors`, so the
controllers and signals (which declare their own parameter models) can use it
without depending on the config schema.

Every per-joint value accepts a scalar (the same for every joint) or a list of
length n; the length is checked once the robot, and so n, is known
(:func:`per_joint`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..errors import ConfigError

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
PerJoint = float | list[float]
PerJointPositive = Positive | list[Positive]
PerJointNonNegative = NonNegative | list[NonNegative]


class Section(BaseModel):
    """A section of a YAML file: unknown keys are errors, fields go by name or alias."""

    model_config = ConfigDict(extra="forbid", populate_by_name=True)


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
            f"got {len(value) if isinstance(value, list) else arr.shape} values: {value!r}"
        )
    return arr.copy()


def per_joint(value: Any, n: int, field: str, *, file: Path | None = None) -> np.ndarray:
    """:func:`broadcast` for a config value: a wrong length is a :class:`ConfigError`
    naming ``field`` (e.g. ``motors.R``) and ``file``."""
    try:
        return broadcast(value, n)
    except ValueError as exc:
        raise ConfigError(str(exc), field, file) from None
