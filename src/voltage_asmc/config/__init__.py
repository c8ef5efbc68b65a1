"""Configuration: the YAML schema (pydantic), reading with ``base:`` and ``--set``, messages.

The modules, each with one job: :mod:`.fields` (value types, ``per_joint``; a leaf),
:mod:`.schema` (the section models and :class:`Config`), :mod:`.tune` (the ``tune:``
section), :mod:`.messages` (pydantic error -> field and reason, did-you-mean) and
:mod:`.loading` (YAML, ``base:`` inheritance, ``--set``, data -> Config).

Everything here checks the schema only; :func:`voltage_asmc.load_config` also checks
the parameters of the registered controllers, trajectories and disturbances.
"""

from .fields import (
    DEFAULT_CONTROLLER,
    NonNegative,
    PerJoint,
    PerJointNonNegative,
    PerJointPositive,
    Positive,
    Section,
    broadcast,
    per_joint,
)
from .loading import (
    BASE,
    apply_overrides,
    config_from_dict,
    load_config,
    merge,
    parse_config,
    parse_override,
    read_config,
    read_config_data,
    read_yaml,
    resolve_base,
    resolve_bases,
)
from .messages import (
    allowed_keys,
    format_validation_error,
    unknown_key_message,
    unknown_type_message,
)
from .plant import PayloadConfig, PlantConfig
from .schema import (
    Config,
    ControllerConfig,
    DisturbanceConfig,
    InitialConfig,
    KindSection,
    MetricsConfig,
    MotorsConfig,
    OutputConfig,
    RobotConfig,
    SimulationConfig,
    TrajectoryConfig,
)
from .sensors import SensorsConfig
from .tune import TuneConfig, TuneRange, TuneReference, TuneWeights

__all__ = [
    "BASE",
    "DEFAULT_CONTROLLER",
    "Config",
    "ControllerConfig",
    "DisturbanceConfig",
    "InitialConfig",
    "KindSection",
    "MetricsConfig",
    "MotorsConfig",
    "NonNegative",
    "OutputConfig",
    "PayloadConfig",
    "PerJoint",
    "PerJointNonNegative",
    "PerJointPositive",
    "PlantConfig",
    "Positive",
    "RobotConfig",
    "Section",
    "SensorsConfig",
    "SimulationConfig",
    "TrajectoryConfig",
    "TuneConfig",
    "TuneRange",
    "TuneReference",
    "TuneWeights",
    "allowed_keys",
    "apply_overrides",
    "broadcast",
    "config_from_dict",
    "format_validation_error",
    "load_config",
    "merge",
    "parse_config",
    "parse_override",
    "per_joint",
    "read_config",
    "read_config_data",
    "read_yaml",
    "resolve_base",
    "resolve_bases",
    "unknown_key_message",
    "unknown_type_message",
]
