"""Controller registry. A new controller is one module plus a :func:`register` call.

>>> from voltage_asmc.controllers import available
>>> "asmc" in available()
True
"""

from __future__ import annotations

from pydantic import ValidationError

from ..errors import ConfigError
from .base import Controller, ControllerContext, ControllerParams, Reference

REGISTRY: dict[str, type[Controller]] = {}


def register(cls: type[Controller]) -> type[Controller]:
    """Class decorator: make ``cls`` available as ``controller: {type: cls.name}``."""
    REGISTRY[cls.name] = cls
    return cls


def available() -> list[str]:
    """Names of the registered controllers."""
    return sorted(REGISTRY)


def controller_class(name: str, field: str = "controller.type", file=None) -> type[Controller]:
    if name not in REGISTRY:
        import difflib

        close = difflib.get_close_matches(name, REGISTRY, n=1)
        hint = f" Did you mean '{close[0]}'?" if close else ""
        raise ConfigError(
            f"unknown controller '{name}'.{hint} Available: {', '.join(available())}", field, file
        )
    return REGISTRY[name]


def params_for(section, field: str = "controller", file=None) -> ControllerParams:
    """Validate a ``controller:`` section (type + gains) with that controller's model."""
    from ..config import format_validation_error

    data = dict(section.model_extra or {}) if hasattr(section, "model_extra") else dict(section)
    name = section.type if hasattr(section, "type") else data.pop("type", "asmc")
    cls = controller_class(name, f"{field}.type", file)
    try:
        return cls.Params.model_validate(data)
    except ValidationError as exc:
        sub, reason = format_validation_error(exc, cls.Params, section_model=cls.Params)
        raise ConfigError(
            f"{reason} (controller '{name}')", f"{field}.{sub}" if sub else field, file
        ) from None


def make_controller(
    name: str, params: ControllerParams, ctx: ControllerContext, file=None
) -> Controller:
    """Build a registered controller."""
    return controller_class(name, file=file)(params, ctx, file)


# Built-in controllers register themselves on import.
from . import asmc, dsmc, smc  # noqa: E402, F401

__all__ = [
    "REGISTRY",
    "Controller",
    "ControllerContext",
    "ControllerParams",
    "Reference",
    "available",
    "make_controller",
    "params_for",
    "register",
]
