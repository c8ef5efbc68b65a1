"""Signals of time that enter the loop: the reference trajectory, the voltage disturbance,
and the sensors through which the controller sees the plant."""

from __future__ import annotations

from .disturbance import Disturbance, Pulse, Sine, Step, make_disturbance
from .sensors import Sensors, make_sensors
from .trajectory import Cosine, make_trajectory

__all__ = [
    "Cosine",
    "Disturbance",
    "Pulse",
    "Sensors",
    "Sine",
    "Step",
    "make_disturbance",
    "make_sensors",
    "make_trajectory",
]
