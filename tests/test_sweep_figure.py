"""The sweep summary figure: points for small groups, boxes for large ones, units."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from matplotlib.collections import LineCollection
from matplotlib.patches import PathPatch

from voltage_asmc.studies.sweep_summary import (
    BOX_MIN_SAMPLES,
    GroupStats,
    boxplot,
    key_label,
    summary_figure,
)

JOINTS = ["joint1", "joint2", "joint3"]
UNITS = ["rad", "rad", "m"]


def group(controller: str, value: str | None, samples: np.ndarray, failed: int = 0) -> GroupStats:
    values = {} if value is None else {"disturbance.amplitude": value}
    return GroupStats(controller, values, len(samples) + failed, failed, samples)


def boxes(ax) -> list:
    return [p for p in ax.patches if isinstance(p, PathPatch)]


def points(ax) -> int:
    return sum(len(ln.get_xdata()) for ln in ax.get_lines() if ln.get_linestyle() == "None")


def test_one_run_per_group_is_drawn_as_points_with_units():
    """A grid sweep (one run per controller and amplitude): no box of one sample."""
    rng = np.random.default_rng(0)
    stats = [
        group(c, a, rng.uniform(1e-4, 1e-2, size=(1, 3)))
        for a in ("0", "2", "5")
        for c in ("asmc", "smc", "dsmc")
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig = summary_figure(stats, "rms_error_steady", JOINTS, UNITS)
    assert len(fig.axes) == 3
    for ax, joint, unit in zip(fig.axes, JOINTS, UNITS, strict=True):
        assert boxes(ax) == []
        assert points(ax) == 9
        assert ax.get_ylabel() == f"{joint} [{unit}]"
    assert fig.axes[-1].get_xlabel() == "disturbance.amplitude [V]"
    assert [t.get_text() for t in fig.axes[-1].get_xticklabels()] == ["0", "2", "5"]
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == [
        "Proposed ASMC",
        "Conventional SMC, eq. (32)",
        "Dynamic SMC, eqs. (33)-(34)",
    ]
    assert "rms_error_steady" in legend.get_title().get_text()


def test_large_groups_get_boxes_small_ones_a_median_bar():
    rng = np.random.default_rng(1)
    stats = [
        group("asmc", None, rng.uniform(1e-4, 2e-4, size=(BOX_MIN_SAMPLES, 3))),
        group("dsmc", None, rng.uniform(1e-3, 2e-3, size=(BOX_MIN_SAMPLES - 1, 3))),
    ]
    fig = summary_figure(stats, "rms_error_steady", JOINTS, UNITS)
    for ax in fig.axes:
        assert len(boxes(ax)) == 1  # asmc only
        assert points(ax) == 2 * BOX_MIN_SAMPLES - 1  # every run is still a point
        bars = [c for c in ax.collections if isinstance(c, LineCollection)]
        assert len(bars) == 1  # the median of the small group
    assert [t.get_text() for t in fig.axes[-1].get_xticklabels()] == ["all runs"]


def test_failed_group_is_marked(tmp_path):
    stats = [
        group("asmc", "0", np.full((1, 3), 1e-4)),
        group("smc", "0", np.empty((0, 3)), failed=1),
    ]
    fig = summary_figure(stats, "rms_error_steady", JOINTS, UNITS)
    assert any(t.get_text() == "failed" for t in fig.axes[0].texts)
    boxplot(tmp_path / "summary.png", stats, "rms_error_steady", JOINTS, UNITS)
    assert (tmp_path / "summary.png").read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize(
    ("key", "label"),
    [
        ("disturbance.amplitude", "disturbance.amplitude [V]"),
        ("motors.R", "motors.R [ohm]"),
        ("plant.mass_scale", "plant.mass_scale [-]"),
        ("controller.k", "controller.k"),
    ],
)
def test_key_labels(key, label):
    assert key_label(key) == label
