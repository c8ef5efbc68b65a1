"""voltage-asmc: voltage-level adaptive sliding-mode control of electrically
driven robot manipulators, with a Legendre-polynomial uncertainty estimator.

Python API (the CLI does the same)::

    import voltage_asmc as va
    cfg = va.load_config("configs/scara.yaml", overrides=["controller.lambda=5"])
    result = va.simulate(cfg)
    result.save("results/scara")
    again = va.load_result("results/scara")
"""

from .config import Config, load_config
from .errors import ConfigError, RobotError, SimulationError, VoltageAsmcError
from .result import Result, load_result
from .robot import Robot
from .simulator import build, simulate

__version__ = "0.1.0"

__all__ = [
    "Config",
    "ConfigError",
    "Result",
    "Robot",
    "RobotError",
    "SimulationError",
    "VoltageAsmcError",
    "build",
    "load_config",
    "load_result",
    "simulate",
]
