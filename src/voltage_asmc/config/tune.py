"""The ``tune:`` section of ``voltage-asmc tune`` (:mod:`voltage_asmc.studies.tune`, which
documents the cost): the gains to tune with their ranges, the cost weights and the
study's settings.

Only the shape of the section is checked here; whether each key is a numeric gain
of the active controller, and both ends of its range valid values of it, is checked
once the controller is known (:func:`voltage_asmc.controllers.gains.check_tune`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field, ValidationError, model_validator

from ..errors import ConfigError
from .fields import Integer, NonNegative, PerJointPositive, Positive, Real, Section
from .messages import allowed_keys, format_validation_error, unknown_key_message


class TuneRange(Section):
    """One tuned gain: ``{low: 1, high: 50, log: true}``; ``type: int`` for
    integer gains (e.g. ``controller.terms``)."""

    low: Real
    high: Real
    log: bool = False
    type: Literal["float", "int"] = "float"

    @model_validator(mode="after")
    def _range(self) -> TuneRange:
        if not self.low < self.high:
            raise ValueError(f"needs low < high, got low={self.low:g}, high={self.high:g}")
        if self.log and self.low <= 0:
            raise ValueError(f"log: true needs low > 0, got low={self.low:g}")
        if self.type == "int" and not (self.low.is_integer() and self.high.is_integer()):
            raise ValueError(
                f"type: int needs whole numbers, got low={self.low:g}, high={self.high:g}"
            )
        return self


class TuneWeights(Section):
    """Weights of the normalised cost terms (see :mod:`voltage_asmc.studies.tune`) [-]."""

    iae: NonNegative = 1.0
    effort: NonNegative = 0.2
    chattering: NonNegative = 0.2

    @model_validator(mode="after")
    def _some_weight(self) -> TuneWeights:
        if self.iae == self.effort == self.chattering == 0:
            raise ValueError("at least one weight must be > 0")
        return self


class TuneReference(Section):
    """Normalisers of the cost terms, per joint (written by ``tune`` into best.yaml);
    if absent they are measured on the config's own gains."""

    iae: PerJointPositive  # [rad s or m s]
    effort: PerJointPositive  # rms(U) / U_max [-]
    chattering: PerJointPositive  # [V/s]


class TuneConfig(Section):
    """``tune:``: the gains to tune (dotted ``controller.<gain>`` keys -> a
    :class:`TuneRange`), the cost weights, the default number of trials and seed,
    and an optional shorter ``duration`` [s] of the tuning runs."""

    params: dict[str, dict[str, Any]] = Field(min_length=1)
    weights: TuneWeights = Field(default_factory=TuneWeights)
    trials: Integer = Field(50, ge=1, le=1_000_000)
    seed: Integer = Field(0, ge=0, le=2**32 - 1)  # numpy's legacy seeds are 32-bit
    startup_trials: Integer = Field(10, ge=1, le=1_000_000)  # random trials before TPE models
    duration: Positive | None = None  # [s]; default: simulation.duration
    penalty: Positive = 1000.0  # cost of a failed / diverging trial [-]
    reference: TuneReference | None = None

    def ranges(self, file: Path | None = None) -> dict[str, TuneRange]:
        """Dotted key -> validated range (raises ConfigError naming ``tune.params.<key>``)."""
        out = {}
        allowed = allowed_keys(TuneRange)
        for key, raw in self.params.items():
            # a misspelt key first: it also makes a required one look missing
            for name in raw:
                if name not in allowed:
                    reason = unknown_key_message(str(name), allowed)
                    raise ConfigError(reason, f"tune.params.{key}.{name}", file)
            try:
                out[key] = TuneRange.model_validate(raw)
            except ValidationError as exc:
                sub, reason = format_validation_error(
                    exc, TuneRange, prefix=f"tune.params.{key}", section_model=TuneRange
                )
                raise ConfigError(reason, sub, file) from None
        return out


def check_tune_duration(tune: TuneConfig | None, control_period: float, file: Path | None) -> None:
    """``tune.duration`` must be at least one control period [s] (or unset)."""
    if tune is not None and tune.duration is not None and tune.duration < control_period:
        raise ConfigError(
            f"must be at least one control_period ({control_period:g} s), got {tune.duration:g}",
            "tune.duration",
            file,
        )
