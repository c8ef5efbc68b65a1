"""The ``plant:`` section: how the simulated plant differs from the robot description
(inertia scales, a payload, friction, motor-constant scales, and the drive effects of
:mod:`voltage_asmc.config.drive`)."""

from __future__ import annotations

from pydantic import Field, field_validator

from .drive import PlantEffects
from .fields import NonNegative, PerJointNonNegative, PerJointPositive, Positive, Real, Section


class PayloadConfig(Section):
    """``plant.payload:``: a rigid payload fixed to ``link`` at ``time`` (plant only).

    ``com`` is its centre of mass in the link's URDF frame [m]; ``inertia`` its
    rotational inertia about that COM in the same frame [kg m^2], either the
    principal values [ixx, iyy, izz] or the URDF six [ixx, ixy, ixz, iyy, iyz, izz]
    (default: a point mass).
    """

    link: str
    mass: Positive  # [kg]
    time: NonNegative = 0.0  # [s], applied at the first control sample t_k >= time
    com: list[Real] = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    inertia: list[Real] = Field(default_factory=lambda: [0.0, 0.0, 0.0])

    @field_validator("com")
    @classmethod
    def _three(cls, value: list[float]) -> list[float]:
        if len(value) != 3:
            raise ValueError(f"com must be [x, y, z] in metres, got {len(value)} values")
        return value

    @field_validator("inertia")
    @classmethod
    def _inertia_shape(cls, value: list[float]) -> list[float]:
        if len(value) not in (3, 6):
            raise ValueError(
                "inertia must be [ixx, iyy, izz] or [ixx, ixy, ixz, iyy, iyz, izz] [kg m^2], "
                f"got {len(value)} values"
            )
        return value


class PlantConfig(PlantEffects):
    """``plant:``: how the simulated plant differs from the robot description.

    Applied to the plant's copy of the Pinocchio model and motors only
    (:mod:`voltage_asmc.model.perturbation`); the controllers do not change (a
    model-based one keeps its nominal model, :mod:`voltage_asmc.model.nominal`).
    Per-link values are one per actuated joint, for the body that joint moves (in the
    reduced model, with the locked bodies merged into it).
    The defaults leave the plant exactly as described by the URDF. New plant
    variations (payload, friction, ...) are new fields here.
    """

    # scales the link's whole inertia (mass and rotational inertia about its
    # COM, COM kept), as a denser material would [-]
    mass_scale: PerJointPositive = 1.0
    # scales only the rotational inertia about the COM (mass distribution) [-]
    inertia_scale: PerJointPositive = 1.0
    # time-varying plant and joint friction (link side, into ABA's tau)
    payload: PayloadConfig | None = None
    friction_viscous: PerJointNonNegative = 0.0  # b_v [N m s/rad | N s/m]
    friction_coulomb: PerJointNonNegative = 0.0  # tau_c [N m | N]
    # velocity [rad/s | m/s] of tanh(q_dot / w) replacing sign(q_dot); 0: the exact sign
    coulomb_smoothing: NonNegative = 0.0
    # the plant's motor constants R, L, Km as multiples of the nominal ``motors:`` ones,
    # which the controllers keep (model/perturbation.py: plant_motors) [-]
    resistance_scale: PerJointPositive = Field(
        1.0, description="the plant's R as a multiple of motors.R (the controllers keep it) [-]"
    )
    inductance_scale: PerJointPositive = Field(
        1.0, description="the plant's L as a multiple of motors.L (the controllers keep it) [-]"
    )
    torque_constant_scale: PerJointPositive = Field(
        1.0,
        description="the plant's Km (torque and back-EMF) as a multiple of motors.Km [-]",
    )
