"""Gain resolution: the gains a config's controllers run with, validated, and the
controller built from them.

A config holds gains in two places: ``controller:`` (the active controller, its
``type`` and gains) and ``controllers:`` (one block of gains per controller type,
for ``compare`` and sweeps over ``controller.type``). Two rules connect them:

* a ``controller:`` block with a type and no gains takes the gains of
  ``controllers.<type>`` when the config has that block (:func:`takes_block`), so
  ``--set "controller={type: dsmc}"`` runs the config's DSMC;
* the gains of controller ``name`` for ``compare`` (:func:`gains_for`) are
  ``controllers.<name>`` if present, else ``controller:`` if it is that type, else
  the controller's defaults (the paper's values).

Every gain is validated by its controller's own parameter model; errors are
:class:`~voltage_asmc.errors.ConfigError` naming the field the value came from
(``controller.lambda``, ``controllers.smc.gamma``) and the config file.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from typing import Any

from pydantic import ValidationError

from ..config.fields import DEFAULT_CONTROLLER
from ..config.messages import format_validation_error, unknown_key_message
from ..config.schema import Config, ControllerConfig
from ..errors import ConfigError
from . import Controller, ControllerContext, ControllerParams, GainError, controller_class
from . import make_controller as _make


def params_for(section: Any, field: str = "controller", file=None) -> ControllerParams:
    """Validate a controller section (a mapping or model with ``type`` and gains)
    with that controller's own parameter model.

    Raises:
        ConfigError: unknown type (``<field>.type``), unknown gain or bad value
            (``<field>.<gain>``), with the controller named.
    """
    data = dict(section.model_extra or {}) if hasattr(section, "model_extra") else dict(section)
    name = section.type if hasattr(section, "type") else data.pop("type", DEFAULT_CONTROLLER)
    cls = controller_class(name, f"{field}.type", file)
    try:
        return cls.Params.model_validate(data)
    except ValidationError as exc:
        sub, reason = format_validation_error(exc, cls.Params, section_model=cls.Params)
        raise ConfigError(
            f"{reason} (controller '{name}')", f"{field}.{sub}" if sub else field, file
        ) from None


def takes_block(block: Mapping[str, Any], controllers: Mapping[str, Any]) -> bool:
    """True if a ``controller:`` block takes its gains from ``controllers.<type>``:
    it holds nothing but a type, and the config has that block."""
    return set(block) <= {"type"} and block.get("type", DEFAULT_CONTROLLER) in controllers


def _active_block(cfg: Config) -> dict[str, Any]:
    return {"type": cfg.controller.type, **(cfg.controller.model_extra or {})}


def gains_field(cfg: Config) -> str:
    """The field the active controller's gains come from: ``controller`` or
    ``controllers.<type>`` (:func:`takes_block`)."""
    if takes_block(_active_block(cfg), cfg.controllers):
        return f"controllers.{cfg.controller.type}"
    return "controller"


def controller_params(cfg: Config) -> ControllerParams:
    """The active controller's validated gains (``controllers.<type>`` for a type-only
    ``controller:`` block, :func:`takes_block`)."""
    if takes_block(_active_block(cfg), cfg.controllers):
        return gains_for(cfg, cfg.controller.type)
    try:
        return params_for(cfg.controller, field="controller", file=cfg.source)
    except ConfigError as exc:
        key = (exc.field or "").rpartition(".")[2]
        if "unknown key" not in exc.reason or not _gain_of_another(key, cfg.controller.type):
            raise  # a typo gets its did-you-mean only
        name = cfg.controller.type
        hint = (
            f". The controller: block holds gains of another controller? Replace the whole "
            f'block, e.g. --set "controller={{type: {name}}}" (its gains then '
            f"come from controllers.{name} or its defaults)."
        )
        raise ConfigError(exc.reason + hint, exc.field, exc.file) from None


def _gain_of_another(key: str, name: str) -> bool:
    """True if ``key`` is a gain of a registered controller other than ``name``."""
    from . import REGISTRY

    return any(
        key in {f.alias or k for k, f in cls.Params.model_fields.items()}
        for other, cls in REGISTRY.items()
        if other != name
    )


def gains_for(cfg: Config, name: str) -> ControllerParams:
    """Validated gains of controller ``name`` for ``compare``: ``controllers.<name>`` if
    present, else ``controller:`` if it is that type, else the controller's defaults.

    Raises:
        ConfigError: naming ``controllers.<name>.<key>`` (or ``controller.<key>``).
    """
    if name in cfg.controllers:
        block = dict(cfg.controllers[name] or {})
        field = f"controllers.{name}"
        controller_class(name, field, cfg.source)
        if block.pop("type", name) != name:
            raise ConfigError(
                f"a block under 'controllers:' is named by its controller type; "
                f"remove 'type' or set it to '{name}'",
                f"{field}.type",
                cfg.source,
            )
        return params_for({"type": name, **block}, field=field, file=cfg.source)
    if cfg.controller.type == name:
        return controller_params(cfg)
    return params_for({"type": name}, field=f"controllers.{name}", file=cfg.source)


def with_controller(cfg: Config, name: str) -> Config:
    """A copy of ``cfg`` that runs controller ``name`` with the gains of :func:`gains_for`
    (validated now). Its ``controller:`` block is ``{type: name}`` when those gains come
    from ``controllers.<name>``, so that errors name that block."""
    gains_for(cfg, name)
    if name == cfg.controller.type and name not in cfg.controllers:
        block = cfg.controller
    else:
        block = ControllerConfig(type=name)
    out = cfg.model_copy(update={"controller": block})
    out.source = cfg.source
    return out


def controller_type(data: Mapping[str, Any]) -> str:
    """The active controller type of config data (plain, not validated)."""
    return str((data.get("controller") or {}).get("type", DEFAULT_CONTROLLER))


def switch_controller(data: dict, name: str) -> dict:
    """Config data (plain, not validated) that runs controller ``name`` instead: its
    ``controller:`` block holds the gains that ``{type: name}`` takes
    (:func:`takes_block`: ``controllers.<name>``, else none, i.e. the defaults)."""
    controllers = data.get("controllers") or {}
    gains = (controllers.get(name) or {}) if takes_block({"type": name}, controllers) else {}
    return {**data, "controller": {**gains, "type": name}}


def resolved_gains(cfg: Config) -> dict[str, Any]:
    """The gains part of the resolved config: ``controller`` (type and every gain) and,
    if the config has it, ``controllers`` (every gain of each block)."""
    out: dict[str, Any] = {
        "controller": {
            "type": cfg.controller.type,
            **controller_params(cfg).model_dump(mode="json", by_alias=True),
        }
    }
    if cfg.controllers:
        out["controllers"] = {
            name: gains_for(cfg, name).model_dump(mode="json", by_alias=True)
            for name in cfg.controllers
        }
    return out


def check_gains(cfg: Config) -> None:
    """Validate the active controller's gains and every ``controllers:`` block now
    (not at run time), then the ``tune:`` ranges against them."""
    controller_params(cfg)
    for name in cfg.controllers:
        gains_for(cfg, name)
    check_tune(cfg)


def build_controller(cfg: Config, ctx: ControllerContext) -> Controller:
    """The active controller of ``cfg`` for a robot of ``ctx``.

    Raises:
        ConfigError: a gain that does not fit the robot (e.g. a list of the wrong
            length), naming its field (``controller.lambda``, ``controllers.smc.gamma``)
            and the config file.
    """
    params = controller_params(cfg)
    try:
        return _make(cfg.controller.type, params, ctx)
    except GainError as exc:
        raise ConfigError(exc.reason, f"{gains_field(cfg)}.{exc.key}", cfg.source) from None
    except ConfigError:
        raise
    except ValueError as exc:
        raise ConfigError(str(exc), gains_field(cfg), cfg.source) from None


# --------------------------------------------------------------------------- tune:


def _numeric_gains(cls: type[Controller]) -> dict[str, Any]:
    """Config key -> default of each numeric (int or float, not bool) gain."""
    return {
        (f.alias or k): f.default
        for k, f in cls.Params.model_fields.items()
        if isinstance(f.default, int | float) and not isinstance(f.default, bool)
    }


def check_tune(cfg: Config) -> None:
    """Check the ``tune:`` keys against the active controller: each must be
    ``controller.<gain>`` with a numeric gain, and both ends of its range must be
    valid values of that gain. Raises :class:`ConfigError` with a did-you-mean."""
    tune, src = cfg.tune, cfg.source
    if tune is None:
        return
    name = cfg.controller.type
    numeric = _numeric_gains(controller_class(name, "controller.type", src))
    block = _active_block(cfg)
    if takes_block(block, cfg.controllers):
        block = {**(cfg.controllers[name] or {}), "type": name}
    gains = {k: v for k, v in block.items() if k != "type"}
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
