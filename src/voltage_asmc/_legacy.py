"""Old flat module names (``voltage_asmc.simulator`` ...) kept importable.

Until version 0.2 the package was flat; its modules now live in layers
(``model``, ``signals``, ``controllers``, ``sim``, ``results``, ``studies``,
``cli``). Importing an old name returns the module at its new place and emits
a :class:`DeprecationWarning` naming it.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys
import warnings

#: old module name (under ``voltage_asmc.``) -> its new place
MOVED: dict[str, str] = {
    "robot": "model.robot",
    "motor": "model.motor",
    "plant": "model.plant",
    "perturbation": "model.perturbation",
    "integrators": "model.integrators",
    "trajectory": "signals.trajectory",
    "disturbance": "signals.disturbance",
    "sensors": "signals.sensors",
    "basis": "controllers.basis",
    "switching": "controllers.switching",
    "simulator": "sim",
    "result": "results.result",
    "metrics": "results.metrics",
    "figures": "results.figures",
    "animation": "results.animation",
    "atomic": "results.atomic",
    "compare": "studies.compare",
    "sweep": "studies.sweep",
    "sweep_spec": "studies.sweep_spec",
    "sweep_summary": "studies.sweep_summary",
    "sweep_table": "studies.sweep_table",
    "tune": "studies.tune",
    "progress": "cli.progress",
}

_PREFIX = __name__.rpartition(".")[0] + "."


class _Alias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds ``voltage_asmc.<old>`` and loads it as the module at its new place."""

    def __init__(self) -> None:
        self._specs: dict = {}

    def find_spec(self, fullname, path=None, target=None):
        if not fullname.startswith(_PREFIX) or fullname[len(_PREFIX) :] not in MOVED:
            return None
        return importlib.util.spec_from_loader(fullname, self)

    def create_module(self, spec):
        new = _PREFIX + MOVED[spec.name[len(_PREFIX) :]]
        warnings.warn(
            f"{spec.name} is deprecated; import {new} instead", DeprecationWarning, stacklevel=2
        )
        module = importlib.import_module(new)
        self._specs[module.__name__] = module.__spec__
        return module

    def exec_module(self, module):
        # the import system stamps the alias spec on the module it gets: give it back its own
        module.__spec__ = self._specs[module.__name__]


def install() -> None:
    """Put the alias finder on ``sys.meta_path`` (once)."""
    if not any(isinstance(f, _Alias) for f in sys.meta_path):
        sys.meta_path.append(_Alias())
