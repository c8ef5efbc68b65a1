"""Write docs/reference/config.md: every config key, from the pydantic schema.

    python docs/gen/config_reference.py            # rewrite the page
    python docs/gen/config_reference.py --check    # exit 1 if the page is stale

The page is generated from :class:`voltage_asmc.config.Config` and the parameter
model of every registered controller (``voltage_asmc.controllers.REGISTRY[name].Params``):
key, type, default, allowed values (from the field constraints: ``gt``, ``ge``, ``le``,
``Literal`` choices) and, for each key, its unit and meaning. A field's
``description`` gives both ("armature resistance [ohm]": the last bracket is the unit);
a field without one is looked up in :data:`NOTES` below, and a key found in neither
stops the generator, so a new key cannot reach the page undocumented.
"""

from __future__ import annotations

import argparse
import inspect
import json
import math
import re
import sys
import types
import typing
from pathlib import Path

from _common import ROOT, ensure_src_on_path

ensure_src_on_path()

from annotated_types import Ge, Gt, Le, Lt  # noqa: E402
from pydantic import BaseModel  # noqa: E402
from pydantic.fields import FieldInfo  # noqa: E402
from pydantic_core import PydanticUndefined  # noqa: E402

from voltage_asmc.config import BASE, Config, KindSection  # noqa: E402
from voltage_asmc.controllers import REGISTRY  # noqa: E402
from voltage_asmc.signals import SECTIONS  # noqa: E402

PAGE = ROOT / "docs" / "reference" / "config.md"

#: key -> (unit, meaning) for fields whose schema gives no ``description``. Keys are
#: dotted paths; ``disturbance.<type>.<key>``, ``tune.params.*.<key>`` and
#: ``controllers.<name>.<key>`` name the variant. Units in brackets as in the code;
#: "-" is dimensionless, "" not a quantity; {q} is the joint's unit (rad or m).
NOTES: dict[str, tuple[str, str]] = {
    "robot.urdf": ("", "URDF file, relative to the config file"),
    "robot.example_robot_data": ("", "name of an example-robot-data robot (`voltage-asmc robots`)"),
    "robot.joints": ("", "actuated joints, in control order (default: every movable joint)"),
    "robot.locked": ("{q}", "joints held at a fixed position, name: value"),
    "motors.R": ("ohm", "armature resistance, eq. (3)"),
    "motors.L": ("H", "armature inductance, eq. (3)"),
    "motors.Km": ("N m/A", "torque constant = back-EMF constant [V s/rad], eqs. (2)-(3)"),
    "motors.Jm": ("kg m^2", "rotor inertia, eq. (2)"),
    "motors.Bm": ("N m s/rad", "rotor viscous friction, eq. (2)"),
    "motors.r": ("-", "gear ratio, joint speed / motor speed, eq. (2)"),
    "motors.U_max": ("V", "voltage limit: the applied U is clipped to +-U_max"),
    "controller.type": ("", "a registered controller; the other keys are its gains"),
    "trajectory.type": ("", "a registered reference; the other keys are its parameters"),
    "trajectory.cosine.amplitude": ("{q}", "A of eq. (31)"),
    "trajectory.cosine.period": ("s", "T of eq. (31)"),
    "trajectory.cosine.offset": ("{q}", "offset of eq. (31)"),
    "disturbance.type": ("", "a registered disturbance; `disturbance: none` for none"),
    "disturbance.pulse.amplitude": ("V", "height of the pulse"),
    "disturbance.pulse.start": ("s", "start of the (first) pulse"),
    "disturbance.pulse.width": ("s", "duration of a pulse"),
    "disturbance.pulse.period": ("s", "repeat every period (default: one pulse)"),
    "disturbance.step.amplitude": ("V", "height of the step"),
    "disturbance.step.start": ("s", "time of the step"),
    "disturbance.sine.amplitude": ("V", "amplitude"),
    "disturbance.sine.frequency": ("Hz", "frequency"),
    "disturbance.sine.phase": ("rad", "phase at t = start"),
    "disturbance.sine.offset": ("V", "constant part"),
    "disturbance.sine.start": ("s", "d = 0 before start"),
    "initial.q": ("{q}", "q(0)"),
    "initial.q_dot": ("{q}/s", "q_dot(0)"),
    "initial.Ia": ("A", "armature currents Ia(0)"),
    "simulation.duration": ("s", "simulated time"),
    "simulation.control_period": (
        "s",
        "Ts: the controller is sampled, its U held (zero-order hold)",
    ),
    "simulation.step": ("s", "fixed RK4 step of the plant; <= control_period and divides it"),
    "simulation.max_speed": (
        "{q}/s",
        "divergence guard: a run stops when any abs(q_dot) exceeds it",
    ),
    "simulation.log_every": ("-", "keep every k-th control sample (and the last) in the log"),
    "simulation.input_delay": (
        "s",
        "U computed at t_k is applied at t_k + delay; a multiple of Ts",
    ),
    "metrics.steady_after": ("s", "start of the 'steady' window of the *_steady metrics"),
    "output.dir": ("", "result folder, relative to the config file"),
    "controllers": ("", "gains per controller type, read by compare and sweeps"),
    "plant.mass_scale": ("-", "scales a link's whole inertia (mass and rotational), COM kept"),
    "plant.inertia_scale": ("-", "scales only a link's rotational inertia about its COM"),
    "plant.payload": ("", "a rigid payload added to one link during the run"),
    "plant.payload.link": ("", "link (URDF name) the payload is fixed to"),
    "plant.payload.mass": ("kg", "payload mass"),
    "plant.payload.time": ("s", "applied at the first control sample t_k >= time"),
    "plant.payload.com": ("m", "centre of mass in the link's URDF frame, [x, y, z]"),
    "plant.payload.inertia": (
        "kg m^2",
        "about the COM: [ixx, iyy, izz] or [ixx, ixy, ixz, iyy, iyz, izz]",
    ),
    "plant.friction_viscous": ("N m s/rad or N s/m", "link-side viscous friction b_v"),
    "plant.friction_coulomb": ("N m or N", "link-side Coulomb friction tau_c"),
    "plant.coulomb_smoothing": ("{q}/s", "w of tanh(q_dot / w) for sgn(q_dot); 0: exact sign"),
    "sensors.counts_per_rev": ("-", "encoder counts per revolution (revolute joints); 0: exact"),
    "sensors.metres_per_count": ("m", "encoder resolution of prismatic joints; 0: exact"),
    "sensors.noise_std": ("{q}", "standard deviation of Gaussian noise on q"),
    "sensors.seed": ("", "seed of the noise generator"),
    "sensors.velocity": ("", "q_dot the controller sees: exact (true, measured), filtered, levant"),
    "sensors.filter_time_constant": ("s", "tau of the low-pass of `velocity: filtered`"),
    "sensors.levant_L": ("{q}/s^2", "bound on abs(q_ddot), required by `velocity: levant`"),
    "sensors.levant_lambda1": ("-", "gain of Levant's differentiator"),
    "sensors.levant_lambda0": ("-", "gain of Levant's differentiator"),
    "sensors.levant_substeps": ("-", "Euler steps of the differentiator per control period"),
    "tune.params": ("", "`controller.<gain>`: its search range (table below)"),
    "tune.params.*.low": ("", "lower end of the range, in the gain's unit"),
    "tune.params.*.high": ("", "upper end of the range, in the gain's unit"),
    "tune.params.*.log": ("", "sample on a log scale (needs low > 0)"),
    "tune.params.*.type": ("", "int for integer gains (e.g. controller.terms)"),
    "tune.weights.iae": ("-", "weight of the normalised IAE"),
    "tune.weights.effort": ("-", "weight of the normalised rms(U) / U_max"),
    "tune.weights.chattering": ("-", "weight of the normalised chattering"),
    "tune.trials": ("-", "finished trials, the baseline included (default of --trials)"),
    "tune.seed": ("-", "seed of Optuna's TPE sampler (default of --seed)"),
    "tune.startup_trials": ("-", "random trials before TPE models the cost"),
    "tune.duration": ("s", "duration of each tuning run (default: simulation.duration)"),
    "tune.penalty": ("-", "cost of a failed or diverging trial"),
    "tune.reference": ("", "normalisers per joint (tune writes them into best.yaml)"),
    "tune.reference.iae": ("{q} s", "IAE of the reference gains"),
    "tune.reference.effort": ("-", "rms(U) / U_max of the reference gains"),
    "tune.reference.chattering": ("V/s", "chattering of the reference gains"),
    # gains of the registered controllers
    "controllers.*.switching": (
        "",
        "sign (the paper) or a boundary layer: sat(s/phi), tanh(s/phi)",
    ),
    "controllers.asmc.phi": ("{q}/s", "boundary-layer width, in the unit of s"),
    "controllers.smc.phi": ("{q}/s", "boundary-layer width, in the unit of s"),
    "controllers.dsmc.phi": ("{q}/s^2", "boundary-layer width, in the unit of sigma_2"),
    "controllers.asmc.lambda": (
        "1/s",
        "slope of the sliding surface s = e_dot + lambda e, eq. (9)",
    ),
    "controllers.asmc.eta": ("V/{q}", "rate of rho_hat_dot = eta abs(s), eq. (29)"),
    "controllers.asmc.theta": ("V/{q}", "rate of P_hat_dot = theta s Psi, eq. (23) as corrected"),
    "controllers.asmc.vartheta": ("V/{q}", "rate of eps_hat_dot = vartheta s, eq. (27)"),
    "controllers.asmc.k": ("V s/{q}", "gain of the robust term U_r = eps_hat + k s, eq. (25)"),
    "controllers.asmc.omega0": ("rad/s", "x = sin(omega0 t) of the basis, eq. (14)"),
    "controllers.asmc.terms": ("-", "m: degree of zeta_0..zeta_m (fourier: harmonics)"),
    "controllers.asmc.basis": ("", "orthogonal basis of the estimator, eqs. (14)-(16)"),
    "controllers.smc.lambda": ("1/s", "slope of the sliding surface, eq. (9)"),
    "controllers.smc.gamma": ("V", "Gamma_smc of eq. (32), a bound on abs(Y + d)"),
    "controllers.dsmc.rho1": ("1/s", "varrho_1: weight of e in sigma_1, eq. (33)"),
    "controllers.dsmc.rho2": ("1/s^2", "varrho_2: weight of int(e) in sigma_1, eq. (33)"),
    "controllers.dsmc.b1": ("1/s", "weight of sigma_1 in sigma_2, eq. (33)"),
    "controllers.dsmc.b2": ("1/s^2", "weight of int(sigma_1) in sigma_2, eq. (33)"),
    "controllers.dsmc.L": ("V/s", "L_dsmc: switching gain of U_dot, eqs. (33)-(34)"),
    "controllers.dsmc.acceleration": ("", "e_ddot of sigma_2: the plant's (measured) or filtered"),
    "controllers.dsmc.filter_time_constant": ("s", "tau of the filtered derivative"),
    "controllers.dsmc.anti_windup": ("", "clamp the integrated U_DSMC to +-U_max"),
}

#: the NOTES keys looked up by the last render()
USED: set[str] = set()

INTRO = """# Configuration reference

A config is one YAML file; every section is optional except `robot`. Relative paths in
it (`robot.urdf`, `output.dir`, a sweep's `base`) are taken from the config file's
folder. "Per joint" means a scalar (the same value on every joint) or a list of one value
per actuated joint, in the order of `robot.joints`; lengths are checked once the robot is
loaded. Unknown keys are errors (with a did-you-mean), and so are values outside the
allowed range. Any key can be overridden from the command line with
`--set section.key=value` (the value is YAML: `--set disturbance.amplitude=[1,2,3]`).

A config may start with `{base}: other.yaml` (relative to the file that names it; chains
are allowed): it then holds only what differs from that config. Its mappings are merged
key by key into the base's and anything else replaces the base's value; a section whose
`type` differs from the base's replaces it whole. A relative path a base gives stays
relative to the base's own folder. `configs/tune-scara.yaml` is `configs/scara.yaml`
plus a `tune:` section, written that way.

Units are in brackets; `{q}` is the joint's unit (rad for revolute, m for prismatic
joints) and `-` a dimensionless number.

!!! note "Generated page"
    This page is written by `python docs/gen/config_reference.py` from the schema
    (`voltage_asmc.config.Config` and the parameter model of each registered controller);
    do not edit it by hand.
"""


# ------------------------------------------------------------------ describing one field


def _strip_annotated(tp):
    """(base type, constraints) of ``Annotated[float, Field(gt=0)]`` and plain types."""
    constraints = []
    while typing.get_origin(tp) is typing.Annotated:
        args = typing.get_args(tp)
        tp = args[0]
        for meta in args[1:]:
            constraints.extend(meta.metadata if isinstance(meta, FieldInfo) else [meta])
    return tp, constraints


def _union_args(tp) -> list:
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        return list(typing.get_args(tp))
    return [tp]


def _bounds(constraints) -> str:
    parts = []
    for c in constraints:
        if isinstance(c, Gt):
            parts.append(f"> {c.gt:g}")
        elif isinstance(c, Ge):
            parts.append(f">= {c.ge:g}")
        elif isinstance(c, Lt):
            parts.append(f"< {c.lt:g}")
        elif isinstance(c, Le):
            parts.append(f"<= {c.le:g}")
    return ", ".join(parts)


def _scalar_name(tp) -> str:
    if tp is bool:
        return "boolean"
    if tp is int:
        return "integer"
    if tp is float:
        return "number"
    if tp is str:
        return "string"
    if inspect.isclass(tp) and issubclass(tp, BaseModel):
        return "section"
    origin = typing.get_origin(tp)
    if origin is list:
        (item,) = typing.get_args(tp)
        return f"list of {_scalar_name(_strip_annotated(item)[0])}s"
    if origin is dict:
        key, value = typing.get_args(tp)
        value = _strip_annotated(value)[0]
        inner = "mapping" if typing.get_origin(value) is dict else _scalar_name(value)
        return f"mapping of {_scalar_name(key)} to {inner}"
    return getattr(tp, "__name__", str(tp))


def _literal_values(tp) -> list | None:
    if typing.get_origin(tp) is typing.Literal:
        return list(typing.get_args(tp))
    return None


def _yaml_value(value) -> str:
    if value is True:
        return "true"
    if value is False:
        return "false"
    if value is None:
        return "null"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def describe_type(field: FieldInfo) -> tuple[str, str]:
    """(type, allowed) of a field, e.g. ('number, per joint', '> 0')."""
    members = _union_args(field.annotation)
    optional = type(None) in members
    members = [m for m in members if m is not type(None)]
    bounds = _bounds(field.metadata)
    names: list[str] = []
    per_joint = False
    for member in members:
        base, constraints = _strip_annotated(member)
        bounds = bounds or _bounds(constraints)
        literal = _literal_values(base)
        if literal is not None:
            names.append("one of")
            choices = ", ".join(f"`{_yaml_value(v)}`" for v in literal)
            return "choice", choices
        if typing.get_origin(base) is list and len(members) > 1:
            item, item_constraints = _strip_annotated(typing.get_args(base)[0])
            bounds = bounds or _bounds(item_constraints)
            per_joint = True
            continue
        names.append(_scalar_name(base))
    kind = " or ".join(dict.fromkeys(names))
    if per_joint:
        kind += ", per joint"
    if optional:
        kind += " (optional)"
    if field.metadata and not bounds:
        for c in field.metadata:
            if getattr(c, "min_length", None):
                bounds = f"at least {c.min_length} entry"
    return kind, bounds


def describe_default(field: FieldInfo) -> str:
    if field.default_factory is not None:
        value = field.default_factory()
        if isinstance(value, BaseModel):
            return "(section defaults)"
    elif field.default is PydanticUndefined:
        return "**required**"
    else:
        value = field.default
    if isinstance(value, BaseModel):
        return "(section defaults)"
    if isinstance(value, list | dict):
        return (
            "`" + json.dumps(value) + "`"
            if value
            else ("`[]`" if isinstance(value, list) else "`{}`")
        )
    if isinstance(value, float) and math.isclose(value, math.pi / 14):
        return "`pi / 14`"
    return f"`{_yaml_value(value)}`"


_UNIT = re.compile(r"\s*\[([^\[\]]+)\]\s*$")


def notes_for(field: FieldInfo, keys: list[str]) -> tuple[str, str]:
    """(unit, meaning): the field's description if it has one, else :data:`NOTES`."""
    if field.description:
        match = _UNIT.search(field.description)
        if match:
            return match.group(1), field.description[: match.start()].strip()
        for key in keys:
            if key in NOTES:
                USED.add(key)
                return NOTES[key][0], field.description
    for key in keys:
        if key in NOTES:
            USED.add(key)
            return NOTES[key]
    raise SystemExit(
        f"config_reference: no unit/meaning for '{keys[0]}': give the field a "
        f"description ending in [unit] or add it to NOTES"
    )


def _unit_cell(unit: str) -> str:
    return f"[{unit}]" if unit else ""


def _clean_doc(doc: str | None) -> str:
    """A class docstring as Markdown: the reST roles and double backticks removed."""
    if not doc:
        return ""
    text = inspect.cleandoc(doc)
    text = re.sub(r":(?:class|func|mod|meth|data|attr):`~?([^`]+)`", r"`\1`", text)
    text = text.replace("``", "`")
    # "`motors:`: DC-motor constants" -> "DC-motor constants" (the heading names the section)
    stripped = re.sub(r"^`[\w.]+:`:\s*", "", text)
    if stripped != text and stripped[:1].isalpha():
        stripped = stripped[:1].upper() + stripped[1:]
    return stripped


# ------------------------------------------------------------------ whole sections


def anchor(path: str) -> str:
    """The id of a section's heading: ``tune.weights`` -> ``tune-weights``."""
    return path.replace(".", "-").replace("_", "-").lower()


def heading(level: int, path: str, title: str | None = None) -> str:
    return f"{'#' * level} {title or f'`{path}`'} {{ #{anchor(path)} }}\n"


def _section_of(field: FieldInfo) -> type[BaseModel] | None:
    base, _ = _strip_annotated(field.annotation)
    found = [m for m in _union_args(base) if inspect.isclass(m) and issubclass(m, BaseModel)]
    return found[0] if len(found) == 1 else None


def field_rows(model: type[BaseModel], path: str, note_keys, skip=()) -> list[list[str]]:
    rows = []
    for name, field in model.model_fields.items():
        if field.exclude or name in skip:
            continue
        key = field.alias or name
        kind, allowed = describe_type(field)
        sub = _section_of(field)
        if sub is not None and not field.description and note_keys(key)[0] not in NOTES:
            unit, meaning = "", f"see [`{path}.{key}`](#{anchor(f'{path}.{key}')})"
        else:
            unit, meaning = notes_for(field, note_keys(key))
        rows.append([f"`{key}`", kind, describe_default(field), _unit_cell(unit), allowed, meaning])
    return rows


HEADER = (
    "| key | type | default | unit | allowed | meaning |\n| --- | --- | --- | --- | --- | --- |\n"
)


def table(rows: list[list[str]]) -> str:
    for row in rows:
        if any("|" in cell for cell in row):
            raise ValueError(f"a '|' would break the table: {row}")
    return HEADER + "".join("| " + " | ".join(r) + " |\n" for r in rows)


def _submodels(model: type[BaseModel]) -> list[tuple[str, list[type[BaseModel]]]]:
    """(key, models) of the fields of ``model`` that are sections (or unions of them)."""
    out = []
    for name, field in model.model_fields.items():
        base, _ = _strip_annotated(field.annotation)
        found = [m for m in _union_args(base) if inspect.isclass(m) and issubclass(m, BaseModel)]
        if found:
            out.append((field.alias or name, found))
    return out


def section(model: type[BaseModel], path: str, level: int = 2) -> str:
    """The heading, intro and table of one section, then its subsections."""
    out = [heading(level, path), _clean_doc(model.__doc__) + "\n"]
    out.append(table(field_rows(model, path, lambda key: [f"{path}.{key}"])))
    for key, models in _submodels(model):
        if len(models) == 1:
            out.append(section(models[0], f"{path}.{key}", level + 1))
    return "\n".join(out)


def builtin(registry: dict[str, type]) -> dict[str, type]:
    """The kinds the package itself registers, in registry order (a script or a test
    may register more at run time; they are not part of the reference)."""
    return {n: c for n, c in registry.items() if c.__module__.startswith("voltage_asmc.")}


def kinds_of(path: str) -> dict[str, type[BaseModel]]:
    """Kind name -> parameter model of a section picked by ``type`` (controller,
    trajectory, disturbance): the registries of the package."""
    if path == "controller":
        return {name: cls.Params for name, cls in sorted(builtin(REGISTRY).items())}
    return {name: cls.Params for name, cls in builtin(SECTIONS[path].kinds).items()}


def kind_section(model: type[BaseModel], path: str) -> str:
    """A section whose ``type`` picks a registered kind: the ``type`` row, then one
    table per kind (the controllers' gains have their own chapter)."""
    kinds = kinds_of(path)
    out = [heading(2, path), _clean_doc(model.__doc__) + "\n"]
    field = model.model_fields["type"]
    unit, meaning = notes_for(field, [f"{path}.type"])
    choices = ", ".join(f"`{k}`" for k in kinds)
    out.append(
        table([["`type`", "choice", describe_default(field), _unit_cell(unit), choices, meaning]])
    )
    if path == "controller":
        see = "see [Controller gains](#controller-gains)"
        out.append(f"The other keys are the gains of that controller: {see}.\n")
        return "\n".join(out)
    for name, params in kinds.items():
        out.append(heading(3, f"{path}.{name}", f"`{path}: {{type: {name}}}`"))
        doc = _clean_doc(params.__doc__)
        if doc:
            out.append(doc + "\n")
        rows = field_rows(
            params, path, lambda key, name=name: [f"{path}.{name}.{key}"], skip=("type",)
        )
        out.append(table(rows) if rows else "No parameters.\n")
    return "\n".join(out)


def tune_section() -> str:
    from voltage_asmc.config import TuneConfig, TuneRange

    out = [section(TuneConfig, "tune")]
    out.append(heading(3, "tune.params", "`tune.params.<key>`"))
    out.append(_clean_doc(TuneRange.__doc__) + "\n")
    out.append(table(field_rows(TuneRange, "tune.params", lambda k: [f"tune.params.*.{k}"])))
    return "\n".join(out)


def controller_sections() -> str:
    out = [
        heading(2, "controller-gains", "Controller gains"),
        "The keys of `controller:` besides `type`, and of each block of `controllers:`, "
        "are the gains of that controller, checked by its own parameter model "
        "(`REGISTRY[name].Params`). Defaults are the paper's values (Section V). A "
        "`controller:` block with only a `type` takes the gains of `controllers.<type>` "
        "when the config has that block, else the defaults.\n",
    ]
    for name, cls in sorted(builtin(REGISTRY).items()):
        out.append(heading(3, f"controllers.{name}", f"`{name}`"))
        doc = _clean_doc(cls.__doc__)
        if doc:
            out.append(doc + "\n")

        def keys(key, name=name):
            return [f"controllers.{name}.{key}", f"controllers.*.{key}"]

        out.append(table(field_rows(cls.Params, f"controllers.{name}", keys)))
    return "\n".join(out)


def render() -> str:
    """The whole page as Markdown."""
    USED.clear()
    parts = [INTRO.replace("{base}", BASE)]
    for key, models in _submodels(Config):
        if key == "tune":
            parts.append(tune_section())
        elif issubclass(models[0], KindSection):
            parts.append(kind_section(models[0], key))
        else:
            parts.append(section(models[0], key))
    parts.append(heading(2, "controllers"))
    unit, meaning = NOTES["controllers"]
    USED.add("controllers")
    parts.append(
        f"{meaning[0].upper() + meaning[1:]}: one block per controller type, e.g. "
        "`controllers: {smc: {lambda: 10, gamma: 10}, dsmc: {L: 10}}`; each block holds "
        "the gains of that controller (see below).\n"
    )
    parts.append(controller_sections())
    text = "\n".join(p.rstrip("\n") + "\n" for p in parts)
    return re.sub(r"\n{3,}", "\n\n", text)


def unused_notes() -> list[str]:
    """NOTES entries that no field of the schema looked up (stale after a change)."""
    render()
    return sorted(set(NOTES) - USED)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the page is stale")
    ap.add_argument("--out", type=Path, default=PAGE)
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        current = args.out.read_text() if args.out.is_file() else ""
        if current != text:
            print(f"{args.out} is stale: run python docs/gen/config_reference.py")
            return 1
        return 0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(f"written {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
