"""The ``voltage-asmc`` command line (typer).

Commands: ``simulate``, ``compare``, ``sweep``, ``tune``, ``animate``, ``validate``,
``robots``.
Bad input prints one
paragraph naming the file and field and exits with code 2; a diverging
simulation exits with code 3; nothing is written in either case.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .. import __version__
from ..errors import VoltageAsmcError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Voltage-level adaptive sliding-mode control of electrically driven robots.",
)
out = Console()
err = Console(stderr=True)

SetOption = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="Override a config value: key.path=value (YAML value), e.g. controller.lambda=5. "
        "Repeatable.",
    ),
]

FormatOption = Annotated[str, typer.Option("--format", help="Figure file format: png, svg or pdf.")]
FpsOption = Annotated[
    float, typer.Option("--fps", help="Frames per second of the animation.", min=0.1, max=240)
]


def metrics_table(metrics: dict, title: str | None = None) -> Table:
    """Per-joint metrics as a rich table (rows: metrics, columns: joints)."""
    from ..results.metrics import METRICS

    table = Table(title=title, show_lines=False)
    table.add_column("metric", no_wrap=True)
    table.add_column("unit", no_wrap=True)
    units = metrics.get("joint_units") or ["rad"] * len(metrics["joint_names"])
    for name, unit in zip(metrics["joint_names"], units, strict=True):
        table.add_column(escape(f"{name} [{unit}]"), justify="right", no_wrap=True)
    for key, (unit, _) in METRICS.items():
        if key in metrics:
            shown_unit = unit.replace("{q}", "q-unit")
            table.add_row(key, shown_unit, *(f"{v:.4g}" for v in metrics[key]))
    return table


def print_wide(table: Table) -> None:
    """Print a table without squeezing it into an 80-column non-terminal console."""
    if out.is_terminal:
        out.print(table)
        return
    width = out.measure(table, options=out.options.update_width(10_000)).maximum
    Console(width=max(out.width, width)).print(table)


@app.command()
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
    metrics.json, figures/ and animation.html."""
    from ..results.atomic import atomic_dir
    from ..results.figures import check_format
    from ..sim import build, load_config
    from ..sim import simulate as run
    from .progress import DelayedProgress

    check_format(fmt)
    cfg = load_config(config, overrides)
    setup = build(cfg)
    target = out_dir if out_dir is not None else cfg.resolve_path(cfg.output.dir)
    with DelayedProgress(f"simulating {cfg.simulation.duration:g} s", err) as bar:
        result = run(setup, progress=bar)
    # Everything is written inside one temporary folder, moved into place at the end.
    with atomic_dir(target) as tmp:
        result.write(tmp)
        if not no_plots:
            from ..results.figures import write_figures

            write_figures(result, tmp / "figures", fmt)
        if not no_html:
            from ..results.animation import write_animation

            write_animation(result, tmp / "animation.html", setup.robot, fps)
    folder = Path(target).resolve()
    m = result.metrics
    print_wide(metrics_table(m, title=f"{m['controller']} on {config} ({m['wall_time_s']:.2f} s)"))
    out.print(f"results written to {folder}")


@app.command()
def compare(
    config: Annotated[Path, typer.Argument(help="YAML config, e.g. configs/scara.yaml")],
    controllers: Annotated[
        str,
        typer.Option(
            "--controllers",
            help="Comma-separated controller types; gains from the config's controllers: "
            "section, else the paper's values.",
        ),
    ] = "asmc,smc,dsmc",
    out_dir: Annotated[
        Path | None,
        typer.Option("--out", help="Output folder (default: <output.dir>-compare)"),
    ] = None,
    overrides: SetOption = None,
    fmt: FormatOption = "png",
    no_plots: Annotated[bool, typer.Option("--no-plots", help="Do not write figures.")] = False,
) -> None:
    """Run several controllers on the same setup; write one result folder each,
    comparison.csv and comparison.md, and print that table (Markdown, on stdout)."""
    from ..results.figures import check_format
    from ..sim.load import load_config
    from ..studies.compare import (
        default_out_dir,
        parse_controllers,
        run_comparison,
        write_comparison,
    )
    from .progress import DelayedProgress

    check_format(fmt)
    names = parse_controllers(controllers)
    cfg = load_config(config, overrides)
    target = out_dir if out_dir is not None else default_out_dir(cfg)
    bars: dict[str, DelayedProgress] = {}

    def progress(name: str, done: int, total: int) -> None:
        if name not in bars:
            bars[name] = DelayedProgress(f"{name}: simulating {cfg.simulation.duration:g} s", err)
        bars[name](done, total)
        if done >= total:
            bars[name].close()

    try:
        results = run_comparison(cfg, names, progress=progress)
    finally:
        for bar in bars.values():
            bar.close()
    title = f"{', '.join(names)} on {config}"
    folder = write_comparison(results, target, title=title, fmt=None if no_plots else fmt)
    # stdout is exactly comparison.md (so `compare ... > table.md` is the same file)
    typer.echo((folder / "comparison.md").read_text(), nl=False)
    err.print(f"results written to {folder}", highlight=False)


@app.command()
def animate(
    result_dir: Annotated[Path, typer.Argument(help="A result folder written by simulate")],
    out_file: Annotated[
        Path | None, typer.Option("--out", help="HTML file (default: RESULT_DIR/animation.html)")
    ] = None,
    fps: FpsOption = 30.0,
) -> None:
    """Make the HTML animation again from saved results, without simulating."""
    from ..model.robot import Robot
    from ..results.animation import write_animation
    from ..results.result import load_result
    from ..sim.load import load_config

    result = load_result(result_dir)
    robot = Robot.from_config(load_config(result_dir / "config.yaml"))
    target = out_file if out_file is not None else result_dir / "animation.html"
    path = write_animation(result, target, robot, fps)
    out.print(f"animation written to {path}")


@app.command()
def validate(
    config: Annotated[Path, typer.Argument(help="YAML config to check")],
    overrides: SetOption = None,
) -> None:
    """Check a config and print the robot and the resolved parameters."""
    import yaml

    from ..sim import build, load_config, resolved_dict

    cfg = load_config(config, overrides)
    setup = build(cfg)
    out.print(setup.robot.describe())
    m = setup.motors
    table = Table(title="motors (per joint)")
    table.add_column("joint")
    for col in (
        "R [ohm]",
        "L [H]",
        "Km [N m/A]",
        "Jm [kg m^2]",
        "Bm [N m s/rad]",
        "r",
        "U_max [V]",
    ):
        table.add_column(col, justify="right")
    for i, name in enumerate(setup.robot.names):
        table.add_row(
            name, *(f"{getattr(m, k)[i]:g}" for k in ("R", "L", "Km", "Jm", "Bm", "r", "U_max"))
        )
    out.print(table)
    out.print("resolved config:")
    out.print(yaml.safe_dump(resolved_dict(cfg), sort_keys=False), markup=False, highlight=False)
    out.print(f"[green]{config}: OK[/green]")


@app.command()
def sweep(
    sweep_file: Annotated[
        Path, typer.Argument(help="Sweep YAML, e.g. configs/sweep-disturbance.yaml")
    ],
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs",
            min=1,
            help="Local worker processes (default: all cores; ignored with --scheduler).",
        ),
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", help="Run on a Dask distributed cluster (tcp://host:8786)."),
    ] = None,
    resume: Annotated[
        bool, typer.Option("--resume", help="Skip the runs already in DIR/sweep.csv.")
    ] = False,
    out_dir: Annotated[
        Path | None,
        typer.Option(
            "--out",
            help="Output folder (default: out: of the sweep file, else results/<sweep name>)",
        ),
    ] = None,
    keep_timeseries: Annotated[
        bool, typer.Option("--keep-timeseries", help="Also save every run to DIR/runs/<id>/.")
    ] = False,
    metric: Annotated[
        str,
        typer.Option(
            "--metric",
            help="Metric of the summary, a metrics.json key: rms_error, rms_error_steady, "
            "max_abs_error_steady, iae, rms_voltage, max_abs_voltage, saturation_fraction, "
            "chattering.",
        ),
    ] = "rms_error_steady",
) -> None:
    """Run a grid / Monte Carlo sweep; write DIR/sweep.csv, summary.md, summary.png."""
    from ..studies.sweep import SweepInterrupted, load_sweep, run_sweep
    from .progress import DelayedProgress

    sw = load_sweep(sweep_file)
    where = f"Dask at {scheduler}" if scheduler else f"{jobs or 'all'} local processes"
    bar = DelayedProgress(f"{len(sw.runs)} runs on {where}", err)
    try:
        with bar:
            done = run_sweep(
                sw,
                out_dir,
                jobs=jobs,
                scheduler=scheduler,
                resume=resume,
                keep_timeseries=keep_timeseries,
                metric=metric,
                progress=bar,
            )
    except KeyboardInterrupt:
        raise SweepInterrupted() from None
    table = Table(title=f"{done.metric}: median / worst of the ok runs per group")
    keys = list(done.summary[0].values) if done.summary else []
    for col in ("controller", *keys, "runs", "failed", *done.joints):
        table.add_column(col, justify="left" if col == "controller" else "right")
    for g in done.summary:
        spread = [
            f"{m:.3g} / {w:.3g}" if g.runs > g.failed else "-"
            for m, w in zip(g.median, g.worst, strict=True)
        ]
        table.add_row(g.controller, *g.values.values(), str(g.runs), str(g.failed), *spread)
    from rich.measure import Measurement

    # a pipe or file gets the whole table, a terminal gets its own width
    needed = Measurement.get(out, out.options.update_width(10_000), table).maximum
    (out if out.is_terminal else Console(width=max(out.width, needed))).print(table)
    out.print(
        f"{done.total} runs ({done.skipped} already recorded): {done.ok} ok, {done.failed} "
        f"failed; written {done.out_dir}/sweep.csv, summary.md, summary.png",
        soft_wrap=True,
    )


@app.command()
def tune(
    config: Annotated[Path, typer.Argument(help="YAML config with a tune: section")],
    trials: Annotated[
        int | None,
        typer.Option(
            "--trials", min=1, help="Finished trials, the baseline included (default: tune.trials)."
        ),
    ] = None,
    jobs: Annotated[
        int, typer.Option("--jobs", min=1, help="Trials run at a time (local processes).")
    ] = 1,
    storage: Annotated[
        str | None,
        typer.Option(
            "--storage", help="Optuna RDB URL to keep / resume the study, e.g. sqlite:///tune.db."
        ),
    ] = None,
    seed: Annotated[
        int | None, typer.Option("--seed", min=0, help="TPE sampler seed (default: tune.seed).")
    ] = None,
    out_dir: Annotated[
        Path | None, typer.Option("--out", help="Output folder (default: <output.dir>-tune)")
    ] = None,
    scheduler: Annotated[
        str | None,
        typer.Option("--scheduler", help="Run the trials on a Dask cluster (tcp://host:8786)."),
    ] = None,
) -> None:
    """Tune the gains of the tune: section with Optuna; write DIR/trials.csv and
    DIR/best.yaml (the config with the best gains) and print the best cost."""
    from ..studies.tune import TuneInterrupted, run_tuning
    from .progress import DelayedProgress

    bar = DelayedProgress("tuning", err)
    try:
        with bar:
            done = run_tuning(
                config,
                trials,
                jobs=jobs,
                storage=storage,
                seed=seed,
                out_dir=out_dir,
                scheduler=scheduler,
                progress=bar,
            )
    except KeyboardInterrupt:
        raise TuneInterrupted(storage) from None
    table = Table(title=f"tuning {config}: {done.trials} trials, {done.failed} failed")
    for col in ("", "trial", *done.best_params, "iae", "effort", "chattering", "cost"):
        table.add_column(col, justify="left" if not col else "right")
    rows = [("best", done.best_number, done.best_params, done.best)]
    if done.baseline is not None:
        rows.insert(0, ("config's gains", 0, done.baseline_params, done.baseline))
    for label, number, params, c in rows:
        table.add_row(
            label,
            str(number),
            *(f"{v:.4g}" if isinstance(v, float) else str(v) for v in params.values()),
            *(f"{getattr(c, k):.4g}" for k in ("iae", "effort", "chattering", "cost")),
        )
    print_wide(table)
    if done.baseline is not None:
        out.print(
            f"best cost {done.best.cost:.6g} vs {done.baseline.cost:.6g} for the config's own "
            f"gains ({done.best.cost / done.baseline.cost:.3f}x)",
            soft_wrap=True,
        )
    out.print(f"written {done.out_dir}/trials.csv, best.yaml", soft_wrap=True)


@app.command()
def robots() -> None:
    """List the example-robot-data robots that load as fixed-base arms."""
    from ..model.robot import fixed_base_robots

    table = Table(title="example-robot-data robots (use robot: {example_robot_data: NAME})")
    table.add_column("name")
    table.add_column("joints", justify="right")
    table.add_column("joint names")
    table.add_column("mimic (lock these)")
    for name, info in fixed_base_robots().items():
        joints = info["joints"]
        table.add_row(name, str(len(joints)), ", ".join(joints), ", ".join(info["mimic"]))
    out.print(table)


def _version(value: bool) -> None:
    if value:
        out.print(f"voltage-asmc {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Show the version.")
    ] = False,
) -> None:
    pass


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the app, turning known errors into one paragraph and an exit code."""
    try:
        code = app(args=argv, standalone_mode=False)
    except VoltageAsmcError as exc:
        err.print(
            f"[bold red]error:[/bold red] {escape(str(exc))}", highlight=False, soft_wrap=True
        )
        return exc.exit_code
    except KeyboardInterrupt:
        code = 130
    except typer.Exit as exc:
        return exc.exit_code
    except Exception as exc:
        # click's usage errors (typer vendors its own click, so match by behaviour)
        if hasattr(exc, "show") and isinstance(getattr(exc, "exit_code", None), int):
            exc.show()
            return exc.exit_code
        if type(exc).__name__ == "Abort":
            code = 130
        else:
            raise
    if code == 130:  # typer turns Ctrl-C into Exit(130) and returns it here
        err.print("interrupted; nothing was written")
    return code if isinstance(code, int) else 0


if __name__ == "__main__":
    sys.exit(main())
