"""``voltage-asmc simulate``: one closed-loop run into a result folder."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .console import err, out, print_wide
from .options import FormatOption, FpsOption, SetOption


def simulate(
    config: Annotated[Path, typer.Argument(help="YAML config, e.g. configs/scara.yaml")],
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Result folder (default: output.dir of the config)")
    ] = None,
    overrides: SetOption = None,
    fmt: FormatOption = "png",
    no_plots: Annotated[
        bool, typer.Option("--no-plots", help="Do not write DIR/figures/.")
    ] = False,
    no_html: Annotated[
        bool, typer.Option("--no-html", help="Do not write DIR/animation.html.")
    ] = False,
    fps: FpsOption = 30.0,
) -> None:
    """Run one closed-loop simulation and write config.yaml, timeseries.{npz,csv},
    metrics.json, figures/, animation.html and report.html (open it first)."""
    from ..results.figures import check_format
    from ..results.folder import output_dir, write_run_folder
    from ..sim import build, load_config
    from ..sim import simulate as run
    from .progress import DelayedProgress
    from .tables import metrics_table

    check_format(fmt)
    cfg = load_config(config, overrides)
    setup = build(cfg)
    target = out_dir if out_dir is not None else output_dir(cfg)
    with DelayedProgress(f"simulating {cfg.simulation.duration:g} s", err) as bar:
        result = run(setup, progress=bar)
    folder = write_run_folder(
        result,
        target,
        setup.robot,
        fmt=None if no_plots else fmt,
        fps=None if no_html else fps,
    )
    m = result.metrics
    print_wide(metrics_table(m, title=f"{m['controller']} on {config} ({m['wall_time_s']:.2f} s)"))
    out.print(f"results written to {folder}")
