"""The tables of a comparison report, from ``comparison.csv``.

Every metric is a cost (lower is better). Per joint and metric the
controllers are ranked 1, 2, ... (ties share the better rank); the ranking
table orders the controllers by their mean rank over every metric and joint.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..figures.labels import controller_title
from ..metrics import METRICS
from .facts import Table, number, with_unit


def read_rows(path: Path) -> list[dict[str, str]]:
    """The rows of ``comparison.csv`` (joint, unit, controller, metrics)."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _metric_keys(rows: list[dict[str, str]]) -> list[str]:
    return [k for k in METRICS if rows and k in rows[0]]


def ranks(rows: list[dict[str, str]]) -> dict[tuple[str, str], dict[str, int]]:
    """(joint, metric) -> controller -> rank (1 = lowest value; equal values share)."""
    out = {}
    joints = list(dict.fromkeys(r["joint"] for r in rows))
    for joint in joints:
        block = [r for r in rows if r["joint"] == joint]
        for key in _metric_keys(rows):
            values = {r["controller"]: float(r[key]) for r in block}
            out[(joint, key)] = {
                c: 1 + sum(other < v for other in values.values()) for c, v in values.items()
            }
    return out


def ranking_table(rows: list[dict[str, str]]) -> Table:
    """Controllers by mean rank: mean rank, first places, and the mean rank per metric."""
    table = ranks(rows)
    keys = _metric_keys(rows)
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    lines = []
    for c in controllers:
        per_metric = [
            float(np.mean([r[c] for (_, k), r in table.items() if k == key])) for key in keys
        ]
        every = [r[c] for r in table.values()]
        lines.append((float(np.mean(every)), sum(x == 1 for x in every), len(every), c, per_metric))
    lines.sort(key=lambda line: (line[0], -line[1]))
    head = ["place", "controller", "mean rank", "first places", *keys]
    body = [
        [str(i + 1), controller_title(c), f"{mean:.2f}", f"{firsts} of {count}"]
        + [f"{m:.2f}" for m in per_metric]
        for i, (mean, firsts, count, c, per_metric) in enumerate(lines)
    ]
    return Table(
        head,
        body,
        caption="Rank 1 = the lowest value of a metric for a joint (every metric is a cost); "
        "mean over joints per metric, and over every metric and joint.",
    )


def metrics_by_joint(rows: list[dict[str, str]]) -> Table:
    """Every metric per joint and controller, the best per joint in bold."""
    keys = _metric_keys(rows)
    table = ranks(rows)
    head = ["joint", "controller"] + [
        with_unit(k, f"[{METRICS[k][0].replace('{q}', 'q')}]") for k in keys
    ]
    body, bold = [], set()
    for i, r in enumerate(rows):
        cells = [f"{r['joint']} [{r['unit']}]", controller_title(r["controller"])]
        for j, key in enumerate(keys):
            cells.append(number(float(r[key])))
            if table[(r["joint"], key)][r["controller"]] == 1:
                bold.add((i, 2 + j))
        body.append(cells)
    return Table(
        head,
        body,
        bold,
        caption="Bold: the lowest value of the column for that joint; q is the joint's unit "
        "(rad or m).",
    )
