"""``voltage-asmc validate``, ``animate`` and ``robots``: look at configs, results
and robots without simulating."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .console import out
from .options import FpsOption, SetOption


def animate(
    result_dir: Annotated[Path, typer.Argument(help="A result folder written by simulate")],
    out_file: Annotated[
        Path | None, typer.Option("--out", help="HTML file (default: RESULT_DIR/animation.html)")
    ] = None,
    fps: FpsOption = 30.0,
) -> None:
    """Make the HTML animation again from saved results, without simulating."""
    from ..sim.replay import reanimate

    path = reanimate(result_dir, out_file, fps)
    out.print(f"animation written to {path}")


def validate(
    config: Annotated[Path, typer.Argument(help="YAML config to check")],
    overrides: SetOption = None,
) -> None:
    """Check a config and print the robot and the resolved parameters."""
    import yaml

    from ..sim import build, load_config, resolved_dict
    from .tables import motors_table

    cfg = load_config(config, overrides)
    setup = build(cfg)
    out.print(setup.robot.describe())
    out.print(motors_table(setup.robot.names, setup.motors))
    out.print("resolved config:")
    out.print(yaml.safe_dump(resolved_dict(cfg), sort_keys=False), markup=False, highlight=False)
    out.print(f"[green]{config}: OK[/green]")


def robots() -> None:
    """List the example-robot-data robots that load as fixed-base arms."""
    from ..model.robot import fixed_base_robots
    from .tables import robots_table

    out.print(robots_table(fixed_base_robots()))
