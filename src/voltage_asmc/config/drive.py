"""The ``plant:`` keys of the drive effects a rigid, friction-free, cold model leaves out:
elastic joints, stiction and a motor that heats up (each off by default).

:class:`PlantEffects` is a base of :class:`~voltage_asmc.config.plant.PlantConfig`, so
its keys are ``plant.<key>``; the plant they build is :mod:`voltage_asmc.model.drive`.
"""

from __future__ import annotations

from pydantic import Field

from .fields import (
    NonNegative,
    PerJoint,
    PerJointNonNegative,
    PerJointPositive,
    Positive,
    Real,
    Section,
)

#: temperature coefficient of copper's resistance [1/K] (at 20 degC)
COPPER_ALPHA = 0.00393


class ElasticityConfig(Section):
    """``plant.elasticity:``: elastic joints, Spong's model with the motor's electrics.

    Each actuated joint gets a motor angle theta (at the joint side, theta = r x rotor
    angle) besides the link angle q, coupled by a spring and a damper:

        tau_e = Ks (theta - q) + Ds (theta_dot - q_dot)
        D(q) q_ddot + C(q, q_dot) q_dot + G(q) = tau_e - friction      (link)
        (Jm / r^2) theta_ddot + (Bm / r^2) theta_dot + tau_e = (Km / r) Ia   (motor)
        L Ia_dot = U - R Ia - (Km / r) theta_dot - d                   (electrical)

    The motors start at the static deflection theta(0) = q(0) + G(q(0)) / Ks,
    theta_dot(0) = q_dot(0). `sensors.position` says which angle the encoder reads. A
    run is refused when RK4 at its step is unstable on a mode of the plant linearised
    at rest at q(0) (the joints' coupled modes; one joint alone rings at
    omega_i = sqrt(Ks_i (1 / D_ii(q0) + r_i^2 / Jm_i))): RK4 is stable on x_ddot =
    -omega^2 x for h omega <= 2 sqrt(2) (its amplification on the imaginary axis is
    |R(i y)|^2 = 1 - y^6 / 72 + y^8 / 576), so the largest stable step is
    2 sqrt(2) / omega (with damping, the root of |R(h lambda)| = 1 along the mode's
    eigenvalue lambda).
    """

    stiffness: PerJointPositive = Field(description="joint stiffness Ks [N m/rad or N/m]")
    damping: PerJointNonNegative = Field(
        0.0, description="joint damping Ds, parallel to the spring [N m s/rad or N s/m]"
    )


class ThermalConfig(Section):
    """``plant.thermal:``: the winding temperature T of each motor, a first-order model,

        C_th T_dot = Ia^2 R(T) - (T - T_amb) / R_th,   R(T) = R_20 (1 + alpha (T - 20 degC))

    with R_20 = `motors.R` (the resistance at 20 degC) and alpha = 0.00393 /K (copper).
    At a constant current the temperature settles at T = T_amb + R_th Ia^2 R(T), with
    the time constant R_th C_th / (1 - alpha R_20 R_th Ia^2) (thermal runaway when
    alpha R_20 R_th Ia^2 >= 1). With `km_coefficient` beta, Km drifts too,
    Km(T) = Km_20 (1 + beta (T - 20 degC)), in the torque and the back-EMF (eqs. 2-3).
    """

    capacity: PerJointPositive = Field(description="heat capacity C_th of a winding [J/K]")
    resistance: PerJointPositive = Field(
        description="thermal resistance R_th, winding to ambient [K/W]"
    )
    ambient: Real = Field(20.0, description="ambient temperature T_amb [degC]")
    initial: PerJoint | None = Field(
        None, description="winding temperature T(0) (default: ambient) [degC]"
    )
    alpha: NonNegative = Field(
        COPPER_ALPHA, description="temperature coefficient of R at 20 degC (copper) [1/K]"
    )
    km_coefficient: Real = Field(
        0.0,
        description="beta of Km(T) = Km_20 (1 + beta (T - 20 degC)), about -0.001 for "
        "magnets; 0: Km does not drift [1/K]",
    )


class PlantEffects(Section):
    """Drive effects, each off by default: elastic joints (`plant.elasticity`), stiction
    (below) and a heating motor (`plant.thermal`). The controllers never see them; a run
    with one on takes the serial loop (not the batch engine).

    Stiction is a stick-slip switching model (Karnopp 1985, with a stick state that
    holds the joint exactly): a joint whose velocity reaches zero (or |q_dot| <
    `stick_velocity`) sticks, q_dot = 0 and q_ddot = 0 held by the friction torque
    tau_f the rest of the arm needs, while |tau_f| <= tau_s; it slips when tau_f would
    exceed tau_s. Slipping, the friction follows the Stribeck curve

        tau_f = -sgn(q_dot) [tau_c + (tau_s - tau_c) exp(-(q_dot / v_s)^2)] - b_v q_dot

    with tau_c = `friction_coulomb`, tau_s = `friction_static`, b_v = `friction_viscous`.
    """

    elasticity: ElasticityConfig | None = None
    friction_static: PerJointNonNegative = Field(
        0.0,
        description="breakaway (static) friction tau_s, >= friction_coulomb; 0: none [N m or N]",
    )
    stribeck_velocity: PerJointPositive = Field(
        0.001,
        description="Stribeck velocity v_s (Canudas de Wit et al. 1995) [rad/s or m/s]",
    )
    stick_velocity: Positive = Field(
        1e-4, description="a joint slower than this may stick [rad/s or m/s]"
    )
    thermal: ThermalConfig | None = None
