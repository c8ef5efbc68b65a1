"""The config schema (pydantic): one model per YAML section, and :class:`Config`.

A config is a YAML file with the sections ``robot``, ``motors``,
``controller``, ``trajectory``, ``disturbance``, ``initial``, ``simulation``,
``metrics``, ``output``, ``controllers`` (gains per controller type, read
by ``compare``), ``plant`` (how the simulated plant differs from the
robot description), ``sensors`` (what the controller measures) and ``tune``
(what ``voltage-asmc tune`` varies and minimises; ignored by every other
command). Every per-joint value accepts a scalar or a list of length n
(:mod:`voltage_asmc.config.fields`). Unknown keys are errors with a did-you-mean.

The sections that pick a registered kind by ``type`` (``controller``,
``trajectory``, ``disturbance``) are checked here only as ``{type: str, ...}``:
their other keys belong to the kind and are validated by its own parameter
model, in :mod:`voltage_asmc.controllers.gains` and :mod:`voltage_asmc.signals`
(so a new controller, trajectory or disturbance brings its own schema). The
complete check of a config is :func:`voltage_asmc.load_config`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from ..errors import echo
from .budget import check_run_length
from .fields import (
    DEFAULT_CONTROLLER,
    CheckedAssignment,
    FieldValueError,
    Integer,
    NonNegative,
    PerJoint,
    PerJointNonNegative,
    PerJointPositive,
    Positive,
    Real,
    Section,
)
from .plant import PlantConfig
from .sensors import SensorsConfig
from .shipped import output_path
from .tune import TuneConfig


class RobotConfig(Section):
    """``robot:``: a URDF file or an example-robot-data name, and the actuated joints."""

    urdf: str | None = None
    example_robot_data: str | None = None
    joints: list[str] | None = None
    locked: dict[str, Real] = Field(default_factory=dict)  # [rad or m]
    # position limits [lower, upper] [rad or m] replacing the URDF's, per actuated joint
    limits: dict[str, list[Real]] = Field(default_factory=dict)

    @field_validator("joints")
    @classmethod
    def _some_joint(cls, value: list[str] | None) -> list[str] | None:
        if value is not None and not value:
            raise ValueError(
                "must name at least one joint (leave it out to actuate every movable joint)"
            )
        return value

    @field_validator("limits")
    @classmethod
    def _limit_pairs(cls, value: dict[str, list[float]]) -> dict[str, list[float]]:
        for name, pair in value.items():
            if len(pair) != 2 or not pair[0] <= pair[1]:
                raise FieldValueError(
                    name, f"must be [lower, upper] with lower <= upper, got {echo(pair)}"
                )
        return value

    @model_validator(mode="after")
    def _one_source(self) -> RobotConfig:
        if (self.urdf is None) == (self.example_robot_data is None):
            raise ValueError("give exactly one of 'urdf: PATH' or 'example_robot_data: NAME'")
        return self


class MotorsConfig(Section):
    """``motors:``: DC-motor constants, eqs. (2)-(3). Scalar or one value per joint."""

    R: PerJointPositive = 1.26  # armature resistance [ohm]
    L: PerJointPositive = 0.001  # armature inductance [H]
    Km: PerJointPositive = 0.26  # torque / back-EMF constant [N m/A] = [V s/rad]
    Jm: PerJointNonNegative = 0.0002  # rotor inertia [kg m^2]
    Bm: PerJointNonNegative = 0.001  # rotor viscous friction [N m s/rad]
    r: PerJointPositive = 0.01  # gear ratio, joint speed / motor speed [-]
    U_max: PerJointPositive = 40.0  # voltage limit [V]


#: (section, key) of the config values that are paths, relative to the config file's folder
PATH_FIELDS: tuple[tuple[str, str], ...] = (
    ("robot", "urdf"),
    ("output", "dir"),
    ("trajectory", "file"),  # trajectory: {type: file, file: PATH}
)


class KindSection(CheckedAssignment):
    """A section whose ``type`` picks a registered kind; the other keys are that kind's
    parameters (kept as extras here, validated by the kind's own model)."""

    model_config = ConfigDict(extra="allow", validate_assignment=True)
    type: str

    @model_validator(mode="before")
    @classmethod
    def _mapping(cls, value: Any) -> Any:
        if not isinstance(value, dict | BaseModel):
            raise ValueError("Input should be a valid dictionary or object to extract fields from")
        return value


class ControllerConfig(KindSection):
    """``controller:``: ``type`` picks a registered controller; the other keys
    are that controller's gains, validated by its own parameter model."""

    type: str = DEFAULT_CONTROLLER


class TrajectoryConfig(KindSection):
    """``trajectory:``: ``type`` picks a registered reference (default: eq. (31)'s cosine)."""

    type: str = "cosine"


class DisturbanceConfig(KindSection):
    """``disturbance:``: ``type`` picks a registered disturbance (default: a pulse);
    ``disturbance: none`` is short for ``{type: none}``."""

    type: str = "pulse"

    @model_validator(mode="before")
    @classmethod
    def _word_for_type(cls, value: Any) -> Any:
        # runs before the mapping check of the base class
        return {"type": value} if isinstance(value, str) else value


class InitialConfig(Section):
    """``initial:``: plant state at t = 0 (paper: q(0) = (0.04, 0.05, 0.06))."""

    q: PerJoint = 0.0  # [rad or m]
    q_dot: PerJoint = 0.0  # [rad/s or m/s]
    Ia: PerJoint = 0.0  # [A]


class SimulationConfig(Section):
    """``simulation:``: sampled controller (zero-order hold) and fixed-step RK4 plant."""

    duration: Positive = 28.0  # [s]
    control_period: Positive = 1e-3  # Ts [s]
    step: Positive = 5e-4  # RK4 step [s], <= control_period, divides it
    max_speed: Positive = 1e3  # divergence guard on |q_dot| [rad/s or m/s]
    # keep every k-th control sample in the log (and the last one): bounds memory on long
    # runs; metrics are computed from the kept samples
    log_every: Integer = Field(1, ge=1, le=10**9)
    # Remark 1: the voltage computed at t_k is applied at t_k + input_delay [s], a multiple
    # of control_period (0: no delay); zero voltage is applied before the first arrives
    input_delay: NonNegative = 0.0

    @model_validator(mode="after")
    def _step_divides_period(self) -> SimulationConfig:
        if self.step > self.control_period * (1 + 1e-12):
            raise FieldValueError(
                "step",
                f"step ({self.step:g} s) must be <= simulation.control_period "
                f"({self.control_period:g} s)",
            )
        # the run's length first: the ratios below may not be representable otherwise
        check_run_length(self.duration, self.control_period, self.step, self.log_every)
        if self.duration < self.control_period:
            raise FieldValueError(
                "duration",
                f"duration ({self.duration:g} s) must be at least one simulation.control_period "
                f"({self.control_period:g} s)",
            )
        ratio = self.control_period / self.step
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise FieldValueError(
                "step",
                f"control_period / step must be an integer, got {ratio:g} "
                f"(control_period={self.control_period:g} s, step={self.step:g} s)",
            )
        return self

    @field_validator("input_delay")
    @classmethod
    def _delay_in_periods(cls, value: float, info: ValidationInfo) -> float:
        period, duration = info.data.get("control_period"), info.data.get("duration")
        if period is None or duration is None:  # reported on their own
            return value
        if value > duration:
            raise ValueError(
                f"input_delay ({value:g} s) is longer than the run (simulation.duration "
                f"{duration:g} s): no voltage would reach the plant"
            )
        delay = value / period
        if abs(delay - round(delay)) > 1e-9 * max(1.0, delay):
            raise ValueError(
                f"input_delay ({value:g} s) must be a multiple of control_period "
                f"({period:g} s), e.g. {max(1, round(delay)) * period:g} s"
            )
        return value

    @property
    def delay_samples(self) -> int:
        """input_delay in control periods."""
        return int(round(self.input_delay / self.control_period))

    @property
    def substeps(self) -> int:
        """RK4 steps per control period."""
        return int(round(self.control_period / self.step))

    @property
    def samples(self) -> int:
        """Number of control periods in the run."""
        return int(math.floor(self.duration / self.control_period + 1e-9))


class MetricsConfig(Section):
    steady_after: NonNegative = 5.0  # start of the "steady" window [s]


class OutputConfig(Section):
    dir: str = "results"  # relative to the config file


class Config(Section):
    """A whole run. ``source`` is the file it came from (``None`` if built in Python)."""

    robot: RobotConfig
    motors: MotorsConfig = Field(default_factory=MotorsConfig)
    controller: ControllerConfig = Field(default_factory=ControllerConfig)
    trajectory: TrajectoryConfig = Field(default_factory=TrajectoryConfig)
    disturbance: DisturbanceConfig = Field(default_factory=DisturbanceConfig)
    initial: InitialConfig = Field(default_factory=InitialConfig)
    simulation: SimulationConfig = Field(default_factory=SimulationConfig)
    metrics: MetricsConfig = Field(default_factory=MetricsConfig)
    output: OutputConfig = Field(default_factory=OutputConfig)
    #: gains per controller type for ``compare`` (``{smc: {lambda: 10, gamma: 10}, ...}``)
    controllers: dict[str, dict[str, Any] | None] = Field(default_factory=dict)
    plant: PlantConfig = Field(default_factory=PlantConfig)
    tune: TuneConfig | None = None  # voltage-asmc tune only
    sensors: SensorsConfig = Field(default_factory=SensorsConfig)
    source: Path | None = Field(default=None, exclude=True)

    #: the whole config's check after an assignment (:func:`voltage_asmc.sim.load.check_config`
    #: sets it; None: the schema alone)
    assignment_check: ClassVar[Callable[[Config], Any] | None] = None

    def model_post_init(self, context: Any) -> None:
        for name in type(self).model_fields:
            self._adopt(name)

    @field_validator("controllers", mode="before")
    @classmethod
    def _controllers_mapping(cls, value: Any) -> Any:
        hint = "e.g. controllers: {smc: {lambda: 10, gamma: 10}, dsmc: {L: 10}}"
        if value is None:
            return {}
        if not isinstance(value, dict):
            raise ValueError(f"must map controller types to their gains ({hint})")
        for name, block in value.items():
            if block is not None and not isinstance(block, dict):
                raise ValueError(
                    f"the gains of '{name}' must be a mapping of gain names to values ({hint}), "
                    f"got {echo(block)}"
                )
        return value

    def resolve_path(self, value: str) -> Path:
        """A path of the config, relative to the config file's folder."""
        p = Path(value).expanduser()
        if not p.is_absolute() and self.source is not None:
            p = self.source.parent / p
        return p.resolve()

    def to_dict(self) -> dict[str, Any]:
        """The config as plain data, paths absolute.

        The sections of a registered kind (``controller``, ``controllers``,
        ``trajectory``, ``disturbance``) are as written: their defaults belong to
        the kind. The complete resolved config (every gain and parameter, as a
        result's ``config.yaml`` holds it) is :func:`voltage_asmc.sim.load.resolved_dict`.
        """
        data = self.model_dump(mode="json", by_alias=True, exclude={"source"})
        if self.robot.urdf is not None:
            data["robot"]["urdf"] = str(self.resolve_path(self.robot.urdf))
        data["output"]["dir"] = str(output_path(self.resolve_path(self.output.dir)))
        if not self.robot.limits:  # the URDF's own limits
            data["robot"].pop("limits", None)
        if not self.controllers:
            data.pop("controllers", None)
        if self.tune is None:
            data.pop("tune", None)
        return data
