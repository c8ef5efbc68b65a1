"""The simulated robot: its description (Pinocchio), DC motors, the plant and its variations,
and the integrators that advance it."""

from __future__ import annotations

from .integrators import RK4, SemiLinearRK4, rk4_step
from .motor import Motors
from .perturbation import PlantEvent, payload_event, plant_robot
from .plant import DoubleIntegrator, ElectricRobot, Plant
from .robot import JointInfo, Robot, fixed_base_robots

__all__ = [
    "DoubleIntegrator",
    "ElectricRobot",
    "JointInfo",
    "Motors",
    "Plant",
    "PlantEvent",
    "RK4",
    "Robot",
    "SemiLinearRK4",
    "fixed_base_robots",
    "payload_event",
    "plant_robot",
    "rk4_step",
]
