"""Run several controllers on one setup and tabulate their metrics (``compare``).

Every controller runs on the same robot, motors, reference, disturbance,
initial state and simulation settings; only ``controller:`` changes. Gains come
from the config's ``controllers:`` section, one block per controller type
(:func:`~voltage_asmc.controllers.gains.gains_for`: ``controllers.<name>``, else
``controller:`` if it is that type, else the paper's values). With the default names
(asmc, smc, dsmc) on ``configs/scara.yaml`` this is the paper's Section V.

On disk (:func:`write_comparison`, all or nothing)::

    DIR/<controller>/      one result folder per controller, as ``simulate`` writes
    DIR/comparison.csv     one row per joint and controller, the metrics as columns
    DIR/comparison.md      the same as a Markdown table, the best value per joint in bold

:func:`run_comparison` returns the results as a dict name -> Result; anything
that should be added per comparison (e.g. overlay figures) belongs in
:func:`write_comparison`, which receives that dict.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

from ..config import Config
from ..controllers import available, controller_class
from ..controllers.gains import with_controller
from ..errors import ConfigError, SimulationError
from ..results.atomic import atomic_dir
from ..results.figures import compare_figures, write_figures
from ..results.metrics import METRICS
from ..results.result import Result

#: the paper's comparison (Section V): proposed controller, eq. (32), eqs. (33)-(34)
DEFAULT_CONTROLLERS: tuple[str, ...] = ("asmc", "smc", "dsmc")

#: which way is better for each metric of :data:`METRICS` (all are costs)
BETTER: dict[str, str] = {name: "lower" for name in METRICS}

#: progress callback: (controller name, samples done, samples total)
CompareProgress = Callable[[str, int, int], None]


def parse_controllers(names: str | Iterable[str] | None) -> list[str]:
    """Controller names from ``"asmc,smc,dsmc"`` (or a list), checked against the registry.

    Raises:
        ConfigError: an unknown or repeated name, or an empty list (field ``--controllers``).
    """
    if names is None:
        return list(DEFAULT_CONTROLLERS)
    items = names.split(",") if isinstance(names, str) else list(names)
    out = [item.strip() for item in items if item.strip()]
    if not out:
        raise ConfigError(
            f"give at least one controller, e.g. asmc,smc,dsmc (available: "
            f"{', '.join(available())})",
            "--controllers",
        )
    for name in out:
        controller_class(name, "--controllers")
    repeated = sorted({name for name in out if out.count(name) > 1})
    if repeated:
        raise ConfigError(f"controller(s) listed twice: {', '.join(repeated)}", "--controllers")
    return out


def default_out_dir(config: Config) -> Path:
    """``<output.dir>-compare``: beside, not inside, the folder ``simulate`` replaces."""
    target = config.resolve_path(config.output.dir)
    return target.with_name(f"{target.name}-compare")


def controller_configs(config: Config, names: Iterable[str]) -> dict[str, Config]:
    """One config per controller, identical except for ``controller:``.

    Every block is validated before anything runs, so a typo in the last
    controller's gains fails at once.
    """
    return {name: with_controller(config, name) for name in names}


def run_comparison(
    config: Config,
    names: Iterable[str] = DEFAULT_CONTROLLERS,
    progress: CompareProgress | None = None,
) -> dict[str, Result]:
    """Simulate each controller of ``names`` on ``config``; return name -> Result.

    Each Result is what ``simulate`` returns for that controller (its metrics
    also carry ``joint_units``, as ``simulate`` writes them).

    Raises:
        ConfigError: a bad name or gain block (before anything runs).
        SimulationError: a run diverged (the message names the controller).
    """
    from ..sim import build, simulate

    configs = controller_configs(config, parse_controllers(list(names)))
    setups = {name: build(cfg) for name, cfg in configs.items()}
    results: dict[str, Result] = {}
    for name, setup in setups.items():

        def report(done: int, total: int, _name: str = name) -> None:
            if progress is not None:
                progress(_name, done, total)

        try:
            result = simulate(setup, progress=report)
        except SimulationError as exc:
            raise SimulationError(f"controller '{name}': {exc}", exc.time, exc.joint) from None
        results[name] = result
    return results


def _metric_names(results: Mapping[str, Result]) -> list[str]:
    first = next(iter(results.values()))
    return [key for key in METRICS if key in first.metrics]


def comparison_rows(results: Mapping[str, Result]) -> list[dict[str, object]]:
    """One dict per joint and controller (joint-major): joint, unit, controller, metrics."""
    if not results:
        raise ValueError("no results to compare")
    metrics = _metric_names(results)
    first = next(iter(results.values()))
    rows = []
    for i, joint in enumerate(first.joint_names):
        for name, result in results.items():
            if result.joint_names != first.joint_names:
                raise ValueError(f"'{name}' ran on other joints: {result.joint_names}")
            row: dict[str, object] = {
                "joint": joint,
                "unit": result.units["q"][i],
                "controller": name,
            }
            row.update({key: float(result.metrics[key][i]) for key in metrics})
            rows.append(row)
    return rows


def comparison_csv(results: Mapping[str, Result]) -> str:
    """``comparison.csv``: header joint,unit,controller,<metrics>; full precision."""
    rows = comparison_rows(results)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
    return buf.getvalue()


def _fmt(value: float) -> str:
    if value == 0:
        return "0"
    if 1e-2 <= abs(value) < 1e4:
        return f"{value:#.3g}"
    return f"{value:.2e}"


def _best(values: list[float], better: str | None) -> set[int]:
    if better is None:
        return set()
    target = min(values) if better == "lower" else max(values)
    return {i for i, v in enumerate(values) if v == target}


def comparison_markdown(results: Mapping[str, Result], title: str | None = None) -> str:
    """``comparison.md``: the rows of :func:`comparison_rows` as a Markdown table.

    Within each joint, the best value of every metric column is bold
    (:data:`BETTER`: all metrics are costs, so the lowest).
    """
    rows = comparison_rows(results)
    metrics = _metric_names(results)
    lines = []
    if title:
        lines += [f"## {title}", ""]
    lines.append("| joint | controller | " + " | ".join(metrics) + " |")
    lines.append("| --- | --- | " + " | ".join("---:" for _ in metrics) + " |")
    per_joint = len(results)
    for start in range(0, len(rows), per_joint):
        block = rows[start : start + per_joint]
        best = {key: _best([float(r[key]) for r in block], BETTER.get(key)) for key in metrics}
        for j, row in enumerate(block):
            cells = [f"{row['joint']} [{row['unit']}]", str(row["controller"])]
            for key in metrics:
                text = _fmt(float(row[key]))
                cells.append(f"**{text}**" if j in best[key] else text)
            lines.append("| " + " | ".join(cells) + " |")
    first = next(iter(results.values()))
    steady = first.config.get("metrics", {}).get("steady_after")
    units = "; ".join(
        f"{key} [{unit.replace('{q}', 'q')}]"
        for key, (unit, _) in METRICS.items()
        if key in metrics
    )
    lines += [
        "",
        f"Bold: the lowest value of the column for that joint. Units (q: the joint's unit, "
        f"rad or m): {units}.",
    ]
    if steady is not None:
        lines.append(f"'steady' means t >= {steady:g} s.")
    return "\n".join(lines) + "\n"


def write_comparison(
    results: Mapping[str, Result],
    folder: str | Path,
    title: str | None = None,
    fmt: str | None = "png",
) -> Path:
    """Write every result folder, comparison.csv and comparison.md into ``folder``;
    with ``fmt`` (png | svg | pdf; ``None`` for none) also each run's figures in
    ``<name>/figures/`` and the overlays of all runs in ``figures/``.

    All or nothing: everything is written into a temporary folder that then
    replaces ``folder``. Returns the resolved folder.
    """
    markdown = comparison_markdown(results, title)
    with atomic_dir(folder) as tmp:
        for name, result in results.items():
            (tmp / name).mkdir()
            result.write(tmp / name)
            if fmt is not None:
                write_figures(result, tmp / name / "figures", fmt)
        if fmt is not None:
            compare_figures(results, tmp / "figures", fmt)
        (tmp / "comparison.csv").write_text(comparison_csv(results))
        (tmp / "comparison.md").write_text(markdown)
    return Path(folder).resolve()
