"""The ``sensors:`` section: what the controller measures (encoder resolution, noise on q
and on the current, the velocity estimate)."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, field_validator, model_validator

from .fields import Integer, PerJointNonNegative, PerJointPositive, Positive, Section


class SensorsConfig(Section):
    """``sensors:``: what the controller measures (:mod:`voltage_asmc.signals.sensors`).

    The defaults are the paper's assumption: q and q_dot measured exactly.
    """

    # encoder resolution: counts per revolution of revolute joints and metres per count
    # of prismatic joints (0: not quantised); a scalar applies to the joints of its kind
    counts_per_rev: PerJointNonNegative = 0.0
    metres_per_count: PerJointNonNegative = 0.0
    noise_std: PerJointNonNegative = 0.0  # Gaussian noise on q [rad | m]
    # the motor current Ia of a controller that measures it: Gaussian noise (its own
    # generator, seeded from seed) and the current sensor's resolution (0: exact)
    current_noise_std: PerJointNonNegative = Field(
        0.0, description="standard deviation of Gaussian noise on the measured Ia [A]"
    )
    current_resolution: PerJointNonNegative = Field(
        0.0, description="resolution of the current sensor, Ia rounded to it; 0: exact [A]"
    )
    seed: Integer = Field(0, ge=0)  # of the noise generator (reproducible runs)
    # the velocity the controller sees: true / measured (exact), filtered (first-order
    # low-pass of the backward difference of the measured q), levant (robust exact
    # differentiator, first order)
    velocity: Literal[True, "measured", "filtered", "levant"] = True
    # the angle the encoder reads with elastic joints: the link's q or the motor's theta
    position: Literal["link", "motor"] = "link"
    filter_time_constant: PerJointPositive = 0.005  # [s], velocity: filtered
    # Lipschitz constant of q_dot, L >= |q_ddot| [rad/s^2 | m/s^2], velocity: levant
    levant_L: PerJointPositive | None = None
    levant_lambda1: Positive = 1.5
    levant_lambda0: Positive = 1.1
    levant_substeps: Integer = Field(1, ge=1, le=1000)  # Euler steps per control period

    @field_validator("velocity", mode="before")
    @classmethod
    def _velocity_word(cls, value: Any) -> Any:
        if value is False or value is None:
            raise ValueError("the controller needs a velocity: true (measured), filtered or levant")
        return value

    @model_validator(mode="after")
    def _levant_needs_L(self) -> SensorsConfig:
        if self.velocity == "levant" and self.levant_L is None:
            raise ValueError(
                "velocity: levant needs levant_L, the Lipschitz constant of q_dot "
                "(a bound on |q_ddot|) [rad/s^2 or m/s^2], scalar or one per joint"
            )
        return self
