"""The simulated plant's robot: the URDF's robot changed by the ``plant:`` section.

Robustness studies need a plant that differs from the robot description while
the controllers stay as they are (they are model-free: they never see D, C or
G). :func:`plant_robot` returns a copy of a :class:`~voltage_asmc.robot.Robot`
whose Pinocchio model carries the changes of :class:`~voltage_asmc.config.PlantConfig`;
the simulator builds the plant (eqs. 1-3) from that copy and everything else
from the original, so nothing reaches back into the description.

Body i is the body moved by actuated joint i in the (reduced) model. With
mass scale s_m and inertia scale s_I, its spatial inertia (mass m, COM c, rotational
inertia I_c about the COM) becomes (s_m m, c, s_m s_I I_c): s_m alone is a denser
material (the link's terms of D(q), C and G all scale by s_m), s_I alone
redistributes the mass about the COM.
"""

from __future__ import annotations

import copy
import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin

from .config import PlantConfig, per_joint
from .robot import Robot


def scale_body_inertias(
    model: pin.Model, mass_scale: np.ndarray, inertia_scale: np.ndarray
) -> None:
    """In place: body of joint i (1..n) gets mass x mass_scale[i-1] and rotational
    inertia about its COM x mass_scale[i-1] x inertia_scale[i-1], COM unchanged."""
    for i in range(1, model.njoints):
        body = model.inertias[i]
        s_m, s_i = float(mass_scale[i - 1]), float(inertia_scale[i - 1])
        model.inertias[i] = pin.Inertia(
            body.mass * s_m, body.lever.copy(), body.inertia.copy() * (s_m * s_i)
        )


def plant_robot(robot: Robot, plant: PlantConfig, file: Path | None = None) -> Robot:
    """The robot the plant simulates: ``robot`` itself if ``plant`` is the default,
    else a shallow copy with its own changed Pinocchio model (and data).

    Raises:
        ConfigError: a per-link list does not have one value per actuated joint
            (field ``plant.<name>``).
    """
    if plant == PlantConfig():
        return robot
    n = robot.n
    mass = per_joint(plant.mass_scale, n, "plant.mass_scale", file=file)
    inertia = per_joint(plant.inertia_scale, n, "plant.inertia_scale", file=file)
    changed = copy.copy(robot)
    changed.model = pin.Model(robot.model)
    scale_body_inertias(changed.model, mass, inertia)
    changed.data = changed.model.createData()
    changed.joints = [
        dataclasses.replace(j, mass=float(changed.model.inertias[i + 1].mass))
        for i, j in enumerate(robot.joints)
    ]
    return changed
