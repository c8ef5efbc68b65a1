"""Signals of time that enter the loop: the reference trajectory, the voltage disturbance,
and the sensors through which the controller sees the plant.

Trajectories and disturbances are registries (:data:`TRAJECTORIES`,
:data:`DISTURBANCES`): each kind brings its own parameter model, which validates
its config section (:data:`SECTIONS`).
"""

from __future__ import annotations

from .disturbance import DISTURBANCES, Disturbance, Pulse, Sine, Step, make_disturbance
from .registry import Registry
from .sensors import Sensors, make_sensors
from .trajectory import TRAJECTORIES, Cosine, make_trajectory

#: config section -> the registry that validates it
SECTIONS: dict[str, Registry] = {"trajectory": TRAJECTORIES, "disturbance": DISTURBANCES}

__all__ = [
    "DISTURBANCES",
    "SECTIONS",
    "TRAJECTORIES",
    "Cosine",
    "Disturbance",
    "Pulse",
    "Registry",
    "Sensors",
    "Sine",
    "Step",
    "make_disturbance",
    "make_sensors",
    "make_trajectory",
]
