"""The verdict of a comparison (results/report/verdict.py) on rows with known answers:
a win on every joint with its factor range, a tie of every controller (no win), a
winner that differs by joint, and values that a run cannot give (n/a)."""

from __future__ import annotations

import math

import pytest

from voltage_asmc.results.report.verdict import factor_text, outcome, verdict, winners_rows


def rows(values: dict[str, dict[str, list[float]]]) -> list[dict]:
    """Rows of comparison.csv from metric -> controller -> per-joint values (2 joints)."""
    controllers = list(next(iter(values.values())))
    out = []
    for j, joint in enumerate(["j1", "j2"]):
        for c in controllers:
            row = {"joint": joint, "unit": "rad", "controller": c}
            row.update({m: repr(v[c][j]) for m, v in values.items()})
            out.append(row)
    return out


DATA = rows(
    {
        "steady_rms_error": {"asmc": [1e-4, 2e-4], "smc": [2e-3, 1e-3], "dsmc": [1e-3, 2e-3]},
        "chattering": {"asmc": [1.4, 1.5], "smc": [1e4, 1.2e4], "dsmc": [1.3, 1.35]},
        "disturbance_peak_error": {"asmc": [1e-3, 1e-3], "smc": [5e-4, 2e-3], "dsmc": [3e-3, 3e-3]},
        "saturation_fraction": {"asmc": [0.0, 0.0], "smc": [0.0, 0.0], "dsmc": [0.0, 0.0]},
        "rms_voltage": {"asmc": [2.75, 2.76], "smc": [10.1, 10.3], "dsmc": [2.74, 2.74]},
    }
)


def test_a_win_on_every_joint_gives_the_factor_range_against_each_other():
    o = outcome(DATA, "steady_rms_error")
    assert (o.kind, o.winner) == ("win", "asmc")
    assert o.factors["smc"] == pytest.approx((5.0, 20.0))  # 1e-3 / 2e-4, 2e-3 / 1e-4
    assert o.factors["dsmc"] == pytest.approx((10.0, 10.0))


def test_a_tie_of_every_controller_is_no_win():
    o = outcome(DATA, "saturation_fraction")
    assert o.kind == "tie" and o.value == 0.0
    assert verdict(DATA)[-1] == "Ties (no winner): saturation_fraction = 0 for every controller."
    assert ["saturation_fraction", "tie", "0 for every controller"] in winners_rows(DATA)


def test_a_winner_that_differs_by_joint_is_mixed():
    o = outcome(DATA, "disturbance_peak_error")
    assert o.kind == "mixed" and o.per_joint == {"j1": ["smc"], "j2": ["asmc"]}


def test_the_verdict_names_winners_and_factors_in_words():
    lines = verdict(DATA, "t \u2265 5 s")
    assert lines[0] == (
        "Proposed ASMC has the lowest steady tracking error (RMS of e, t \u2265 5 s) on every "
        "joint: 5x to 20x below Conventional SMC, eq. (32); 10x below Dynamic SMC, eqs. (33)-(34)."
    )
    assert lines[1].startswith("No controller has the smallest error peak")
    assert "0.36 % to 0.73 % below Proposed ASMC" in lines[2]  # 2.75/2.74, 2.76/2.74
    assert "7,700x to 8,900x below Conventional SMC" in lines[3]


def test_missing_values_take_no_part():
    data = rows({"steady_rms_error": {"a": [math.nan, 1.0], "b": [2.0, 3.0]}})
    o = outcome(data, "steady_rms_error")
    assert (o.kind, o.winner) == ("mixed", "") and o.per_joint == {"j1": ["b"], "j2": ["a"]}
    none = rows({"steady_rms_error": {"a": [math.nan] * 2, "b": [math.nan] * 2}})
    assert outcome(none, "steady_rms_error").kind == "n/a"


@pytest.mark.parametrize(
    ("low", "high", "text"),
    [
        (6660.0, 7380.0, "6,700x to 7,400x"),
        (11.0, 11.4, "11x"),
        (1.03, 1.2, "1.03x to 1.2x"),
        (1.0036, 1.0073, "0.36 % to 0.73 %"),
        (math.inf, math.inf, "\u221ex"),
    ],
)
def test_factor_text(low, high, text):
    assert factor_text(low, high) == text


def test_a_winner_at_zero_gives_the_others_values_not_an_infinite_factor():
    """A recovery time of 0 s (back within its band by the disturbance's end) has no
    factor against a positive one: the sentence and the table give the other
    controller's own values."""
    data = rows({"disturbance_recovery_time": {"smc": [0.0, 0.0], "asmc": [0.221, 0.239]}})
    o = outcome(data, "disturbance_recovery_time")
    assert (o.kind, o.winner) == ("win", "smc")
    assert o.values["asmc"] == pytest.approx((0.221, 0.239))
    (row,) = [r for r in winners_rows(data) if r[0].startswith("disturbance_recovery_time")]
    assert row[2] == "0 on a joint, against 0.221 to 0.239 for Proposed ASMC"
    assert "\u221e" not in row[2]
