"""Configuration schema (pydantic) and YAML loading with ``--set`` overrides.

A config is a YAML file with the sections ``robot``, ``motors``,
``controller``, ``trajectory``, ``disturbance``, ``initial``, ``simulation``,
``metrics``, ``output``, ``controllers`` (gains per controller type, read
by ``compare``), ``plant`` (how the simulated plant differs from the
robot description), ``sensors`` (what the controller measures) and ``tune``
(what ``voltage-asmc tune`` varies and minimises; ignored by every other
command). Every per-joint value accepts a scalar (the same for every joint) or
a list of length n; lengths are checked when the robot is
known (:func:`per_joint`). Unknown keys are errors with a did-you-mean.
Controller gains are validated by the controller's own parameter model
(:mod:`voltage_asmc.controllers`), so a new controller brings its own schema.
"""

from __future__ import annotations

import copy
import difflib
import math
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)

from ..errors import ConfigError

Positive = Annotated[float, Field(gt=0)]
NonNegative = Annotated[float, Field(ge=0)]
PerJoint = float | list[float]
PerJointPositive = Positive | list[Positive]
PerJointNonNegative = NonNegative | list[NonNegative]


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class RobotConfig(_Section):
    """``robot:``: a URDF file or an example-robot-data name, and the actuated joints."""

    urdf: str | None = None
    example_robot_data: str | None = None
    joints: list[str] | None = None
    locked: dict[str, float] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _one_source(self) -> RobotConfig:
        if (self.urdf is None) == (self.example_robot_data is None):
            raise ValueError("give exactly one of 'urdf: PATH' or 'example_robot_data: NAME'")
        return self


class MotorsConfig(_Section):
    """``motors:``: DC-motor constants, eqs. (2)-(3). Scalar or one value per joint."""

    R: PerJointPositive = 1.26  # armature resistance [ohm]
    L: PerJointPositive = 0.001  # armature inductance [H]
    Km: PerJointPositive = 0.26  # torque / back-EMF constant [N m/A] = [V s/rad]
    Jm: PerJointNonNegative = 0.0002  # rotor inertia [kg m^2]
    Bm: PerJointNonNegative = 0.001  # rotor viscous friction [N m s/rad]
    r: PerJointPositive = 0.01  # gear ratio, joint speed / motor speed [-]
    U_max: PerJointPositive = 40.0  # voltage limit [V]


class ControllerConfig(BaseModel):
    """``controller:``: ``type`` picks a registered controller; the other keys
    are that controller's gains, validated by its own parameter model."""

    model_config = ConfigDict(extra="allow")
    type: str = "asmc"


class CosineTrajectory(_Section):
    """Eq. (31): q_d = offset + A (1 - cos(2 pi t / T))."""

    type: Literal["cosine"] = "cosine"
    amplitude: PerJoint = 0.6  # A [rad or m]
    period: PerJointPositive = 28.0  # T [s]
    offset: PerJoint = 0.0  # [rad or m]


class NoDisturbance(_Section):
    type: Literal["none"]


class PulseDisturbance(_Section):
    """Rectangular pulse of ``amplitude`` [V] from ``start`` for ``width`` [s],
    repeated every ``period`` [s] if given."""

    type: Literal["pulse"]
    amplitude: PerJoint = 2.0
    start: PerJointNonNegative = 10.0
    width: PerJointPositive = 2.0
    period: PerJointPositive | None = None


class StepDisturbance(_Section):
    type: Literal["step"]
    amplitude: PerJoint = 2.0  # [V]
    start: PerJointNonNegative = 10.0  # [s]


class SineDisturbance(_Section):
    """d = offset + amplitude sin(2 pi frequency (t - start) + phase) for t >= start."""

    type: Literal["sine"]
    amplitude: PerJoint = 2.0  # [V]
    frequency: PerJointPositive = 1.0  # [Hz]
    phase: PerJoint = 0.0  # [rad]
    offset: PerJoint = 0.0  # [V]
    start: PerJointNonNegative = 0.0  # [s]


Disturbance = Annotated[
    NoDisturbance | PulseDisturbance | StepDisturbance | SineDisturbance,
    Field(discriminator="type"),
]


class InitialConfig(_Section):
    """``initial:``: plant state at t = 0 (paper: q(0) = (0.04, 0.05, 0.06))."""

    q: PerJoint = 0.0  # [rad or m]
    q_dot: PerJoint = 0.0  # [rad/s or m/s]
    Ia: PerJoint = 0.0  # [A]


class SimulationConfig(_Section):
    """``simulation:``: sampled controller (zero-order hold) and fixed-step RK4 plant."""

    duration: Positive = 28.0  # [s]
    control_period: Positive = 1e-3  # Ts [s]
    step: Positive = 5e-4  # RK4 step [s], <= control_period, divides it
    max_speed: Positive = 1e3  # divergence guard on |q_dot| [rad/s or m/s]
    # keep every k-th control sample in the log (and the last one): bounds memory on long
    # runs; metrics are computed from the kept samples
    log_every: int = Field(1, ge=1)
    # Remark 1: the voltage computed at t_k is applied at t_k + input_delay [s], a multiple
    # of control_period (0: no delay); zero voltage is applied before the first arrives
    input_delay: NonNegative = 0.0

    @model_validator(mode="after")
    def _step_divides_period(self) -> SimulationConfig:
        if self.step > self.control_period * (1 + 1e-12):
            raise ValueError(
                f"step ({self.step:g} s) must be <= control_period ({self.control_period:g} s)"
            )
        ratio = self.control_period / self.step
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(
                f"control_period / step must be an integer, got {ratio:g} "
                f"(control_period={self.control_period:g} s, step={self.step:g} s)"
            )
        if self.duration < self.control_period:
            raise ValueError("duration must be at least one control_period")
        return self

    @field_validator("input_delay")
    @classmethod
    def _delay_in_periods(cls, value: float, info: ValidationInfo) -> float:
        period = info.data.get("control_period")
        if period is None:  # control_period itself is invalid (reported on its own)
            return value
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


class MetricsConfig(_Section):
    steady_after: NonNegative = 5.0  # start of the "steady" window [s]


class OutputConfig(_Section):
    dir: str = "results"  # relative to the config file


class PayloadConfig(_Section):
    """``plant.payload:``: a rigid payload fixed to ``link`` at ``time`` (plant only).

    ``com`` is its centre of mass in the link's URDF frame [m]; ``inertia`` its
    rotational inertia about that COM in the same frame [kg m^2], either the
    principal values [ixx, iyy, izz] or the URDF six [ixx, ixy, ixz, iyy, iyz, izz]
    (default: a point mass).
    """

    link: str
    mass: Positive  # [kg]
    time: NonNegative = 0.0  # [s], applied at the first control sample t_k >= time
    com: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    inertia: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0])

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


class PlantConfig(_Section):
    """``plant:``: how the simulated plant differs from the robot description.

    Applied to the plant's copy of the Pinocchio model only
    (:mod:`voltage_asmc.model.perturbation`); the controllers are model-free and do
    not change. Per-link values are one per actuated joint, for the body that
    joint moves (in the reduced model, with the locked bodies merged into it).
    The defaults leave the plant exactly as described by the URDF. New plant
    variations (payload, friction, ...) are new fields here.
    """

    # scales the link's whole inertia (mass and rotational inertia about its
    # COM, COM kept), as a denser material would [-]
    mass_scale: PerJointPositive = 1.0
    # scales only the rotational inertia about the COM (mass distribution) [-]
    inertia_scale: PerJointPositive = 1.0
    # --- issue 7: time-varying plant and joint friction (link side, into ABA's tau)
    payload: PayloadConfig | None = None
    friction_viscous: PerJointNonNegative = 0.0  # b_v [N m s/rad | N s/m]
    friction_coulomb: PerJointNonNegative = 0.0  # tau_c [N m | N]
    # velocity [rad/s | m/s] of tanh(q_dot / w) replacing sign(q_dot); 0: the exact sign
    coulomb_smoothing: NonNegative = 0.0


class SensorsConfig(_Section):
    """``sensors:``: what the controller measures (:mod:`voltage_asmc.signals.sensors`).

    The defaults are the paper's assumption: q and q_dot measured exactly.
    """

    # encoder resolution: counts per revolution of revolute joints and metres per count
    # of prismatic joints (0: not quantised); a scalar applies to the joints of its kind
    counts_per_rev: PerJointNonNegative = 0.0
    metres_per_count: PerJointNonNegative = 0.0
    noise_std: PerJointNonNegative = 0.0  # Gaussian noise on q [rad | m]
    seed: int = 0  # of the noise generator (reproducible runs)
    # the velocity the controller sees: true / measured (exact), filtered (first-order
    # low-pass of the backward difference of the measured q), levant (robust exact
    # differentiator, first order)
    velocity: Literal[True, "measured", "filtered", "levant"] = True
    filter_time_constant: PerJointPositive = 0.005  # [s], velocity: filtered
    # Lipschitz constant of q_dot, L >= |q_ddot| [rad/s^2 | m/s^2], velocity: levant
    levant_L: PerJointPositive | None = None
    levant_lambda1: Positive = 1.5
    levant_lambda0: Positive = 1.1
    levant_substeps: int = Field(1, ge=1)  # Euler steps per control period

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


# --------------------------------------------------------------------------- tune:
# The ``tune:`` section of ``voltage-asmc tune`` (:mod:`voltage_asmc.studies.tune`, which
# documents the cost). Its keys are checked by :func:`check_tune` once the
# controller is known.


class TuneRange(_Section):
    """One tuned gain: ``{low: 1, high: 50, log: true}``; ``type: int`` for
    integer gains (e.g. ``controller.terms``)."""

    low: float
    high: float
    log: bool = False
    type: Literal["float", "int"] = "float"

    @model_validator(mode="after")
    def _range(self) -> TuneRange:
        if not self.low < self.high:
            raise ValueError(f"needs low < high, got low={self.low:g}, high={self.high:g}")
        if self.log and self.low <= 0:
            raise ValueError(f"log: true needs low > 0, got low={self.low:g}")
        if self.type == "int" and not (self.low.is_integer() and self.high.is_integer()):
            raise ValueError(
                f"type: int needs whole numbers, got low={self.low:g}, high={self.high:g}"
            )
        return self


class TuneWeights(_Section):
    """Weights of the normalised cost terms (see :mod:`voltage_asmc.studies.tune`) [-]."""

    iae: NonNegative = 1.0
    effort: NonNegative = 0.2
    chattering: NonNegative = 0.2

    @model_validator(mode="after")
    def _some_weight(self) -> TuneWeights:
        if self.iae == self.effort == self.chattering == 0:
            raise ValueError("at least one weight must be > 0")
        return self


class TuneReference(_Section):
    """Normalisers of the cost terms, per joint (written by ``tune`` into best.yaml);
    if absent they are measured on the config's own gains."""

    iae: PerJointPositive  # [rad s or m s]
    effort: PerJointPositive  # rms(U) / U_max [-]
    chattering: PerJointPositive  # [V/s]


class TuneConfig(_Section):
    """``tune:``: the gains to tune (dotted ``controller.<gain>`` keys -> a
    :class:`TuneRange`), the cost weights, the default number of trials and seed,
    and an optional shorter ``duration`` [s] of the tuning runs."""

    params: dict[str, dict[str, Any]] = Field(min_length=1)
    weights: TuneWeights = Field(default_factory=TuneWeights)
    trials: int = Field(50, ge=1)
    seed: int = Field(0, ge=0)
    startup_trials: int = Field(10, ge=1)  # random trials before TPE models the cost
    duration: Positive | None = None  # [s]; default: simulation.duration
    penalty: Positive = 1000.0  # cost of a failed / diverging trial [-]
    reference: TuneReference | None = None

    def ranges(self, file: Path | None = None) -> dict[str, TuneRange]:
        """Dotted key -> validated range (raises ConfigError naming ``tune.params.<key>``)."""
        out = {}
        allowed = _allowed_keys(TuneRange)
        for key, raw in self.params.items():
            # a misspelt key first: it also makes a required one look missing
            for name in raw:
                if name not in allowed:
                    reason = unknown_key_message(str(name), allowed)
                    raise ConfigError(reason, f"tune.params.{key}.{name}", file)
            try:
                out[key] = TuneRange.model_validate(raw)
            except ValidationError as exc:
                sub, reason = format_validation_error(
                    exc, TuneRange, prefix=f"tune.params.{key}", section_model=TuneRange
                )
                raise ConfigError(reason, sub, file) from None
        return out


def check_tune(cfg: Config) -> None:
    """Check the ``tune:`` keys against the active controller: each must be
    ``controller.<gain>`` with a numeric gain, and both ends of its range must be
    valid values of that gain. Raises :class:`ConfigError` with a did-you-mean."""
    from ..controllers import controller_class, params_for

    tune, src = cfg.tune, cfg.source
    if tune is None:
        return
    name = cfg.controller.type
    fields = controller_class(name, "controller.type", src).Params.model_fields
    numeric = {
        (f.alias or k): f.default
        for k, f in fields.items()
        if isinstance(f.default, int | float) and not isinstance(f.default, bool)
    }
    if tune.duration is not None and tune.duration < cfg.simulation.control_period:
        raise ConfigError(
            f"must be at least one control_period ({cfg.simulation.control_period:g} s), "
            f"got {tune.duration:g}",
            "tune.duration",
            src,
        )
    gains = dict(cfg.controller.model_extra or {})
    for key, rng in tune.ranges(src).items():
        field = f"tune.params.{key}"
        section, _, gain = key.partition(".")
        if section != "controller" or not gain or "." in gain:
            close = difflib.get_close_matches(section, ["controller"], n=1, cutoff=0.5)
            hint = " (did you mean 'controller'?)" if close and section != "controller" else ""
            raise ConfigError(
                f"only gains of the controller can be tuned: give 'controller.<gain>'{hint}, "
                f"one of {', '.join('controller.' + g for g in numeric)}",
                field,
                src,
            )
        if gain not in numeric:
            raise ConfigError(
                unknown_key_message(gain, list(numeric))
                + f" (numeric gains of controller '{name}')",
                field,
                src,
            )
        if isinstance(numeric[gain], int) and rng.type != "int":
            raise ConfigError(
                f"'{gain}' is an integer gain: add 'type: int' to its range", field, src
            )
        for end in ("low", "high"):
            value = getattr(rng, end)
            value = int(value) if rng.type == "int" else value
            try:
                params_for({"type": name, **gains, gain: value}, file=src)
            except ConfigError as exc:
                raise ConfigError(
                    f"{end}={value:g} is not a valid '{gain}': {exc.reason}", f"{field}.{end}", src
                ) from None


class Config(_Section):
    """A whole run. ``source`` is the file it came from (``None`` if built in Python)."""

    robot: RobotConfig
    motors: MotorsConfig = Field(default_factory=MotorsConfig)
    controller: ControllerConfig = Field(default_factory=ControllerConfig)
    trajectory: CosineTrajectory = Field(default_factory=CosineTrajectory)
    disturbance: Disturbance = Field(default_factory=lambda: PulseDisturbance(type="pulse"))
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
                    f"got {block!r}"
                )
        return value

    def controller_params(self) -> BaseModel:
        """The active controller's validated parameter model.

        A ``controller:`` block with a type and no gains takes the gains of
        ``controllers.<type>`` when the config has that block (so
        ``--set "controller={type: dsmc}"`` runs the config's DSMC).
        """
        from ..controllers import params_for

        if not self.controller.model_extra and self.controller.type in self.controllers:
            return self.gains_for(self.controller.type)
        try:
            return params_for(self.controller, field="controller", file=self.source)
        except ConfigError as exc:
            if "unknown key" not in exc.reason:
                raise
            hint = (
                f". The controller: block holds gains of another controller? Replace the whole "
                f'block, e.g. --set "controller={{type: {self.controller.type}}}" (its gains then '
                f"come from controllers.{self.controller.type} or its defaults)."
            )
            raise ConfigError(exc.reason + hint, exc.field, exc.file) from None

    def gains_for(self, name: str) -> BaseModel:
        """Validated gains of controller ``name`` for ``compare``.

        Taken from ``controllers.<name>`` if present, else from ``controller:``
        if that is the same type, else the controller's defaults (the paper's
        values). Raises :class:`ConfigError` naming ``controllers.<name>.<key>``.
        """
        from ..controllers import controller_class, params_for

        if name in self.controllers:
            block = dict(self.controllers[name] or {})
            field = f"controllers.{name}"
            controller_class(name, field, self.source)
            if block.pop("type", name) != name:
                raise ConfigError(
                    f"a block under 'controllers:' is named by its controller type; "
                    f"remove 'type' or set it to '{name}'",
                    f"{field}.type",
                    self.source,
                )
            return params_for({"type": name, **block}, field=field, file=self.source)
        if self.controller.type == name:
            return self.controller_params()
        return params_for({"type": name}, field=f"controllers.{name}", file=self.source)

    def with_controller(self, name: str) -> Config:
        """A copy of this config that runs controller ``name`` (gains of :meth:`gains_for`)."""
        gains = self.gains_for(name).model_dump(mode="json", by_alias=True)
        cfg = self.model_copy(update={"controller": ControllerConfig(type=name, **gains)})
        cfg.source = self.source
        return cfg

    def resolve_path(self, value: str) -> Path:
        """A path of the config, relative to the config file's folder."""
        p = Path(value).expanduser()
        if not p.is_absolute() and self.source is not None:
            p = self.source.parent / p
        return p.resolve()

    def to_dict(self) -> dict[str, Any]:
        """The resolved config as plain data (paths absolute, gains complete)."""
        data = self.model_dump(mode="json", by_alias=True, exclude={"source"})
        if self.robot.urdf is not None:
            data["robot"]["urdf"] = str(self.resolve_path(self.robot.urdf))
        data["output"]["dir"] = str(self.resolve_path(self.output.dir))
        data["controller"] = {
            "type": self.controller.type,
            **self.controller_params().model_dump(mode="json", by_alias=True),
        }
        if self.controllers:
            data["controllers"] = {
                name: self.gains_for(name).model_dump(mode="json", by_alias=True)
                for name in self.controllers
            }
        else:
            data.pop("controllers", None)
        if self.tune is None:
            data.pop("tune", None)
        return data


def per_joint(value: Any, n: int, field: str, *, file: Path | None = None) -> np.ndarray:
    """Broadcast a scalar or check a list against the number of joints n.

    Returns a float array of shape (n,). Raises :class:`ConfigError` naming
    ``field`` if a list has the wrong length.
    """
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(n, float(arr))
    if arr.shape != (n,):
        raise ConfigError(
            f"expected a scalar or a list of {n} values (one per actuated joint), "
            f"got {len(value) if isinstance(value, list) else arr.shape} values: {value!r}",
            field,
            file,
        )
    return arr.copy()


# --------------------------------------------------------------------------- loading


def _set_dotted(data: dict, dotted: str, value: Any, file: Path | None) -> None:
    keys = dotted.split(".")
    node = data
    for i, key in enumerate(keys[:-1]):
        nxt = node.get(key)
        if nxt is None:
            nxt = node[key] = {}
        if not isinstance(nxt, dict):
            raise ConfigError(
                f"--set {dotted}: '{'.'.join(keys[: i + 1])}' is a value, not a section",
                dotted,
                file,
            )
        node = nxt
    node[keys[-1]] = value


def parse_override(text: str) -> tuple[str, Any]:
    """Split ``key.path=value``; the value is parsed as YAML (``[1,2,3]``, ``5``, ``none``)."""
    if "=" not in text:
        raise ConfigError(
            f"--set expects key.path=value (e.g. controller.lambda=5), got {text!r}", "--set"
        )
    key, raw = text.split("=", 1)
    key = key.strip()
    if not key or any(not part for part in key.split(".")):
        raise ConfigError(f"--set expects key.path=value, got {text!r}", "--set")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError as exc:
        raise ConfigError(f"--set {key}: value {raw!r} is not valid YAML ({exc})", key) from None
    return key, value


def apply_overrides(
    data: dict, overrides: list[str] | dict[str, Any] | None, file: Path | None = None
) -> dict:
    """Return a copy of ``data`` with dotted overrides applied."""
    data = copy.deepcopy(data)
    if not overrides:
        return data
    items = overrides.items() if isinstance(overrides, dict) else map(parse_override, overrides)
    for key, value in items:
        _set_dotted(data, key, value, file)
    return data


def _read_yaml(path: Path) -> dict:
    if not path.is_file():
        raise ConfigError(f"config file not found ({path.resolve()})", None, path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"malformed YAML{where}: {problem}", None, path) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(
            f"the top level must be a mapping of sections, got {type(data).__name__}", None, path
        )
    return data


def _allowed_keys(model: type[BaseModel]) -> list[str]:
    return [f.alias or name for name, f in model.model_fields.items() if name != "source"]


def unknown_key_message(key: str, allowed: list[str]) -> str:
    """'unknown key X; did you mean Y? allowed: ...'"""
    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
    hint = f"; did you mean '{close[0]}'?" if close else "."
    return f"unknown key '{key}'{hint} Allowed keys: {', '.join(allowed)}"


def format_validation_error(
    exc: ValidationError, root: type[BaseModel], prefix: str = "", section_model=None
) -> tuple[str, str]:
    """(field, reason) of the first error of a pydantic ValidationError."""
    # the deepest location is the most specific branch of a union
    # (a bad list element beats "not a number" for a list input)
    errors = exc.errors()
    err = max(errors, key=lambda e: len(e["loc"]))
    loc = tuple(err["loc"])
    # pydantic puts the union tag in the location of discriminated unions: drop it
    clean = tuple(p for p in loc if not _is_union_label(p))
    field = ""
    for p in (prefix.split(".") if prefix else []) + list(clean):
        field += f"[{p}]" if isinstance(p, int) else (f".{p}" if field else str(p))
    kind = err["type"]
    if kind == "extra_forbidden":
        owner = section_model or _owner_model(loc, root)
        allowed = _allowed_keys(owner) if owner is not None else []
        return field, unknown_key_message(str(loc[-1]), allowed)
    if kind == "union_tag_invalid":
        ctx = err.get("ctx", {})
        return field + ".type" if not field.endswith("type") else field, (
            f"unknown type {ctx.get('tag')!r}; allowed: {ctx.get('expected_tags')}"
        )
    if kind == "union_tag_not_found":
        return (
            field + ".type",
            f"missing 'type'; allowed: {err.get('ctx', {}).get('discriminator')}",
        )
    value = err.get("input")
    msg = err["msg"].removeprefix("Value error, ")
    if kind.startswith("greater_than") or kind.startswith("less_than"):
        msg = f"must be {msg.lower().replace('input should be ', '')} (non-physical value)"
    shown = "" if isinstance(value, dict) else f", got {value!r}"
    return field, f"{msg}{shown}"


_UNION_TAGS = {"none", "pulse", "step", "sine", "cosine"}


def _is_union_label(part) -> bool:
    """pydantic puts union members ('constrained-float', 'list[float]') and
    discriminator tags ('pulse') into error locations; they are not fields."""
    if not isinstance(part, str):
        return False
    return (
        part in _UNION_TAGS
        or part in ("float", "int", "str", "bool", "constrained-float", "constrained-int")
        or part.startswith(("list[", "function-", "nullable[", "literal["))
    )


def _owner_model(loc: tuple, root: type[BaseModel]) -> type[BaseModel] | None:
    model: Any = root
    for part in loc[:-1]:
        if isinstance(part, int):
            continue
        if isinstance(part, str) and part in _UNION_TAGS:
            tag = part
            options = [
                m
                for m in _DISTURBANCES
                if m.model_fields["type"].default == tag
                or tag in str(m.model_fields["type"].annotation)
            ]
            model = options[0] if options else None
            continue
        if not (isinstance(model, type) and issubclass(model, BaseModel)):
            return None
        field = model.model_fields.get(part)
        if field is None:
            return None
        ann = field.annotation
        model = ann if isinstance(ann, type) and issubclass(ann, BaseModel) else None
        if model is None:
            args = [a for a in getattr(ann, "__args__", ()) if isinstance(a, type)]
            bm = [a for a in args if issubclass(a, BaseModel)]
            model = bm[0] if len(bm) == 1 else None
    return model if isinstance(model, type) and issubclass(model, BaseModel) else None


_DISTURBANCES = (NoDisturbance, PulseDisturbance, StepDisturbance, SineDisturbance)


def config_from_dict(data: dict, source: str | Path | None = None) -> Config:
    """Validate plain data into a :class:`Config` (raises :class:`ConfigError`)."""
    src = None if source is None else Path(source).resolve()
    dist = data.get("disturbance")
    if isinstance(dist, str):  # 'disturbance: none' is short for {type: none}
        data = {**data, "disturbance": {"type": dist}}
    elif isinstance(dist, dict):
        data = {**data, "disturbance": {"type": "pulse", **dist}}
    try:
        cfg = Config.model_validate(data)
    except ValidationError as exc:
        field, reason = format_validation_error(exc, Config)
        raise ConfigError(reason, field, src) from None
    cfg.source = src
    cfg.controller_params()  # validate the gains now, not at run time
    for name in cfg.controllers:
        cfg.gains_for(name)
    check_tune(cfg)
    return cfg


def load_config(path: str | Path, overrides: list[str] | dict[str, Any] | None = None) -> Config:
    """Read a YAML config, apply ``--set`` style overrides, and validate it.

    Args:
        path: The YAML file. Relative paths inside it are relative to its folder.
        overrides: ``["controller.lambda=5", ...]`` or ``{"controller.lambda": 5}``.

    Raises:
        ConfigError: malformed YAML, unknown key, wrong type or non-physical value.
    """
    path = Path(path)
    data = apply_overrides(_read_yaml(path), overrides, path)
    return config_from_dict(data, path)
