"""Write the Controllers page's tables from the controllers themselves.

    python docs/gen/controllers.py [--out DIR]

``controllers_summary.md``: one row per registered controller with what it declares it
measures (``measures``), whether it uses the nominal model (``uses_model``) and whether
it has a batch form; ``controller_gains_<name>.md``: its gains (key, default, unit,
meaning), from its parameter model as in the configuration reference. No run: the
tables are the code's declarations, so the page cannot drift from them.
"""

from __future__ import annotations

import sys

from _common import ensure_src_on_path, md_table, parser, write

ensure_src_on_path()

from config_reference import builtin, field_rows  # noqa: E402

from voltage_asmc.controllers import REGISTRY, Controller  # noqa: E402

#: the order of the page: the paper's controllers, then the field's baselines
ORDER = ["asmc", "smc", "dsmc", "vcs", "fat", "ladrc", "tde", "ctc"]
SIGNALS = {"q": "q", "q_dot": "q_dot", "q_ddot": "q_ddot (acceleration)", "Ia": "Ia (current)"}


#: the nominal motor constants each model-free baseline reads (docs/controllers.md)
CONSTANTS = {
    "vcs": "R_hat, K_hat = Km / r",
    "fat": "K_hat = Km / r",
    "ladrc": "K_hat (default b0 = 1 / K_hat), U_max",
    "tde": "K_hat (default K_bar = K_hat / 8), U_max",
}


def knows(name: str, cls: type[Controller]) -> str:
    """What the law knows besides its gains: the declaration (``uses_model``) and the
    nominal motor constants it reads."""
    if cls.uses_model:
        return "nominal model (D, C, G; Jm, Bm, Km, r, R), U_max"
    return CONSTANTS.get(name, "its gains only")


def summary() -> str:
    rows = []
    for name in ORDER:
        cls = REGISTRY[name]
        measured = ", ".join(SIGNALS[s] for s in SIGNALS if s in cls.measures)
        batch = "yes" if cls.stack.__func__ is not Controller.stack.__func__ else "no"
        rows.append([f"[`{name}`](#{name})", cls.title, measured, knows(name, cls), batch])
    head = ["type", "controller", "measures", "knows", "batch form"]
    return md_table(head, rows) + "\n"


def gains(name: str) -> str:
    keys = lambda key: [f"controllers.{name}.{key}", f"controllers.*.{key}"]  # noqa: E731
    rows = field_rows(REGISTRY[name].Params, name, keys)
    return (
        md_table(["key", "default", "unit", "meaning"], [[r[0], r[2], r[3], r[5]] for r in rows])
        + "\n"
    )


def fragments() -> dict[str, str]:
    """{fragment name: text}: the summary and one gains table per controller (no run:
    CI compares them with the committed fragments)."""
    missing = set(builtin(REGISTRY)) - set(ORDER)
    if missing:
        raise SystemExit(f"controllers.py: add {sorted(missing)} to ORDER and the page")
    return {
        "controllers_summary.md": summary(),
        **{f"controller_gains_{name}.md": gains(name) for name in ORDER},
    }


def main(argv: list[str] | None = None) -> int:
    args = parser(__doc__.splitlines()[0]).parse_args(argv)
    for name, text in fragments().items():
        write(args.out, name, text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
