"""``report.html``: the page a researcher opens first in a result folder.

One self-contained HTML file per folder (no server, no network request, no
script): what was run (robot, controller and its gains, motors, reference,
disturbance, time settings), the metrics with units, the figures (embedded),
the animation (a link to ``animation.html`` beside it), and the resolved
config. :func:`write_report` recognises three kinds of folder:

* a **run** (``simulate``, or one controller of a comparison): ``config.yaml``,
  ``metrics.json``, ``timeseries.npz``, ``figures/``;
* a **comparison** (``compare``): ``comparison.csv`` and one run folder per
  controller; the report ranks the controllers and links each run's report;
* a **sweep** (``sweep``): ``sweep.yaml``, ``summary.md``, ``summary.png``.

Figures are taken from ``figures/`` (PNG, else SVG); if there are none (PDF
figures, or ``--no-plots``) they are drawn in memory for the page.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from ..atomic import atomic_write_text
from ..figures.labels import controller_title
from ..reading import folder_kind, read_run
from ..reading_tables import read_comparison
from .facts import Table, gains_text, metrics_table, setup_table
from .page import Link, Section, figure_url, folder_images, images, render
from .ranking import metrics_by_joint, winners_table
from .sweep import sweep_sections
from .verdict import verdict

REPORT = "report.html"
NO_FIGURES = (
    "Not drawn for this folder (--no-plots); `voltage-asmc report FOLDER` draws them into the page."
)


def report_kind(folder: str | Path) -> str:
    """``"run"``, ``"compare"`` or ``"sweep"``; else a :class:`ResultError` (a
    :class:`ConfigError`) saying what the folder is (:func:`..reading.folder_kind`)."""
    return folder_kind(folder)


def _run_images(folder: Path) -> dict[str, str]:
    urls = folder_images(folder / "figures")
    if urls:
        return urls
    from ..figures import result_figures
    from ..result import load_result

    return {name: figure_url(fig) for name, fig in result_figures(load_result(folder)).items()}


def _figures_section(urls: dict[str, str] | None, wide: tuple[str, ...] = ()) -> Section:
    if urls is None:
        return Section("Figures", text=NO_FIGURES)
    return Section("Figures", images=images(urls, wide))


def run_html(folder: str | Path, figures: bool = True) -> str:
    """The report of one run folder (``figures=False``: without figures)."""
    folder = Path(folder)
    files = read_run(folder, signals=False)  # every file checked: a damaged one is refused
    config, metrics = files.config, files.metrics
    controller = str(metrics.get("controller") or (config.get("controller") or {}).get("type"))
    robot = (config.get("robot") or {}).get("example_robot_data") or Path(
        str((config.get("robot") or {}).get("urdf", "robot"))
    ).stem
    duration = (config.get("simulation") or {}).get("duration")
    sections = [
        Section("What was run", tables=[setup_table(config, metrics, controller)]),
        Section("Metrics", tables=[metrics_table(metrics)]),
    ]
    if (folder / "animation.html").is_file():
        sections.append(
            Section(
                "Animation",
                link=Link(
                    "animation.html",
                    "Open the 3D animation (animation.html, in this folder)",
                    ": the robot along the simulated q(t) at real speed, the reference path, "
                    "one self-contained page.",
                ),
            )
        )
    sections.append(_figures_section(_run_images(folder) if figures else None))
    sections.append(_config_section(yaml.safe_dump(config, sort_keys=False)))
    title = f"{controller_title(controller)} on {robot}"
    return render(title, f"{duration} s simulated", sections)


def _config_section(text: str, heading: str = "Resolved config") -> Section:
    return Section(
        heading,
        text="Every value the run used (reload it to repeat the run: config.yaml).",
        pre=text,
        pre_summary="config.yaml",
    )


def compare_html(folder: str | Path, figures: bool = True) -> str:
    """The report of a comparison folder (``figures=False``: without figures)."""
    folder = Path(folder)
    rows = read_comparison(folder)  # the table and every controller's folder checked
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    first = read_run(folder / controllers[0], signals=False)
    config, metrics = first.config, first.metrics
    setup = setup_table(config, metrics, controllers[0])
    setup.rows = [r for r in setup.rows if r[0] not in ("controller", "gains", "run")]
    setup.rows.insert(2, ["controllers", ", ".join(controller_title(c) for c in controllers)])
    urls = folder_images(folder / "figures") if figures else None
    if urls == {}:
        from ..figures import overlay_figures
        from ..result import load_result

        runs = {c: load_result(folder / c) for c in controllers}
        urls = {name: figure_url(fig) for name, fig in overlay_figures(runs).items()}
    links = [
        Link(f"{c}/{REPORT}", f"{controller_title(c)}: its own report", f" ({c}/)")
        for c in controllers
    ]
    steady = (config.get("metrics") or {}).get("steady_after")
    when = "in steady state" if steady is None else f"t \u2265 {steady:g} s"
    sections = [
        Section(
            "Verdict",
            text="Computed from the metrics below (every metric is a cost: lower is better).",
            items=verdict(rows, f"{when}, outside the disturbance response"),
        ),
        Section("Winners per metric", tables=[winners_table(rows)]),
        Section("Metrics per joint", tables=[metrics_by_joint(rows)]),
        Section("What was run", tables=[setup, _gains_table(folder, controllers)]),
        _figures_section(urls, ("compare_errors", "compare_disturbance")),
        Section("Each controller", links=links),
        _config_section(
            yaml.safe_dump(config, sort_keys=False), f"Resolved config of {controllers[0]}"
        ),
    ]
    title = "Comparison: " + ", ".join(controller_title(c) for c in controllers)
    return render(title, f"{len(controllers)} controllers on one set-up", sections)


def _gains_table(folder: Path, controllers: list[str]) -> Table:
    """Every controller's gains, from its folder's config.yaml."""
    rows = []
    for c in controllers:
        config = yaml.safe_load((folder / c / "config.yaml").read_text()) or {}
        rows.append([controller_title(c), gains_text(config.get("controller") or {})])
    return Table(["controller", "gains"], rows, caption="As each run used them (its config.yaml).")


def sweep_html(folder: str | Path) -> str:
    """The report of a sweep folder."""
    folder = Path(folder)
    title, subtitle, sections = sweep_sections(folder)
    return render(title, subtitle, sections)


def report_html(folder: str | Path, figures: bool = True) -> str:
    """The report page of a run, comparison or sweep folder."""
    kind = report_kind(folder)
    if kind == "sweep":
        return sweep_html(folder)
    return {"run": run_html, "compare": compare_html}[kind](folder, figures)


def _write(path: Path, html: str) -> None:
    """Write a page atomically, as ASCII (characters beyond it as HTML references,
    so that the locale's encoding does not matter)."""
    atomic_write_text(path, html.encode("ascii", "xmlcharrefreplace").decode("ascii"))


def write_report(folder: str | Path, figures: bool = True, runs: bool = True) -> Path:
    """Write ``folder/report.html`` (and, for a comparison, each controller's unless
    ``runs`` is False); return it.

    Figures come from ``figures/`` or, if there are none, are drawn for the page;
    ``figures=False`` leaves them out (``--no-plots``).
    """
    folder = Path(folder)
    if runs and report_kind(folder) == "compare":
        for c in dict.fromkeys(r["controller"] for r in read_comparison(folder)):
            _write(folder / c / REPORT, run_html(folder / c, figures))
    path = folder / REPORT
    _write(path, report_html(folder, figures))
    return path.resolve()


__all__ = [
    "REPORT",
    "compare_html",
    "report_html",
    "report_kind",
    "run_html",
    "sweep_html",
    "write_report",
]
