"""Human names of controllers, signals and config facts shown in figures and reports."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..result import Result

_SYMBOLS = {
    "eps_hat": r"$\hat\varepsilon$",
    "rho_hat": r"$\hat\rho$",
    "Y_hat": r"$\hat Y$",
    "P_hat": r"$\hat P$",
    "s": "$s$",
}


def controller_title(name: str) -> str:
    """The human title of a controller (its class's ``title``, e.g. "Proposed ASMC");
    ``name`` itself for a label that is no registered controller."""
    from ...controllers import REGISTRY

    cls = REGISTRY.get(name)
    return getattr(cls, "title", name) if cls is not None else name


def symbol(name: str) -> str:
    """The mathtext symbol of a logged signal (its name, escaped, if none is known)."""
    return _SYMBOLS.get(name, name.replace("_", r"\_"))


def units_text(units: list[str]) -> str:
    """Distinct units in order, e.g. "rad/s, m/s" for a mixed arm."""
    return ", ".join(dict.fromkeys(units))


def steady_after(result: Result) -> float | None:
    """``metrics.steady_after`` [s] of the run's config (None if it has none)."""
    value = (result.config or {}).get("metrics", {}).get("steady_after")
    return None if value is None else float(value)


def u_max(result: Result) -> np.ndarray | None:
    """``motors.U_max`` [V] per joint (None if the config has no value)."""
    motors = (result.config or {}).get("motors", {})
    if "U_max" not in motors:
        return None
    from ...config import per_joint

    return per_joint(motors["U_max"], result.n, "motors.U_max")


def disturbance_text(config: dict[str, Any]) -> str:
    """One line that says which disturbance d of eq. (3) acted, e.g.
    "pulse 2 V from 10 s for 2 s"."""
    d = dict((config or {}).get("disturbance") or {"type": "none"})
    kind = d.pop("type", "none")
    if kind == "none":
        return "none"
    words = {
        "amplitude": "{} V",
        "start": "from {} s",
        "width": "for {} s",
        "frequency": "{} Hz",
        "offset": "offset {} V",
        "phase": "phase {} rad",
        "period": "every {} s",
    }
    parts = [words.get(k, f"{k} {{}}").format(_value(v)) for k, v in d.items() if v is not None]
    return " ".join([kind, *parts])


def _value(v: Any) -> str:
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return f"{v:g}" if isinstance(v, int | float) and not isinstance(v, bool) else str(v)
