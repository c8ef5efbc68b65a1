"""Figures of one run and overlays of several: files, axes, labelled lines and data."""

from __future__ import annotations

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.controllers import Controller, ControllerParams, register
from voltage_asmc.errors import ConfigError
from voltage_asmc.results.figures import (
    compare_figures,
    controller_states,
    decimate,
    disturbance_window,
    overlay_figures,
    result_figures,
    save_figures,
    write_figures,
)
from voltage_asmc.results.outputs import MANIFEST

# 1.5 s of the paper's SCARA with the disturbance pulse moved into the run.
SHORT = ["simulation.duration=1.5", "disturbance.start=0.5", "disturbance.width=0.5"]
MAGIC = {"png": b"\x89PNG", "svg": b"<?xml", "pdf": b"%PDF"}


def _labelled(ax) -> list[str]:
    return [ln.get_label() for ln in ax.get_lines() if not ln.get_label().startswith("_")]


def _legend_texts(fig) -> list[str]:
    return [t.get_text() for leg in fig.legends for t in leg.get_texts()]


def _tags(fig) -> list[str]:
    """The joint names shown as (handle-less) legend titles of the axes."""
    return [ax.get_legend().get_title().get_text() for ax in fig.axes if ax.get_legend()]


#: the figures of one ASMC run, in the order result_figures returns them
ASMC_FIGURES = [
    "reference",
    "disturbance",
    "errors",
    "voltages",
    "legendre",
    "estimator",
    "states",
]


@pytest.fixture(scope="module")
def scara(scara_config):
    return va.simulate(va.load_config(scara_config, SHORT))


@pytest.fixture(scope="module")
def scara_slow(scara_config):
    return va.simulate(va.load_config(scara_config, [*SHORT, "controller.lambda=5"]))


# ------------------------------------------------------------------ one run


def test_asmc_run_has_the_papers_figures(scara):
    figs = result_figures(scara)
    assert list(figs) == ASMC_FIGURES
    joints = scara.joint_names  # joint1, joint2 revolute [rad]; joint3 prismatic [m]

    # Fig. 2: one axis per unit, lines labelled with the joints.
    ref = figs["reference"].axes
    assert [_labelled(ax) for ax in ref] == [joints[:2], joints[2:]]
    assert [ax.get_ylabel() for ax in ref] == ["$q_d$ [rad]", "$q_d$ [m]"]
    assert ref[-1].get_xlabel() == "t [s]"
    np.testing.assert_allclose(ref[1].get_lines()[0].get_ydata(), scara["q_d"][:, 2])

    # Fig. 3
    (dist,) = figs["disturbance"].axes
    assert _labelled(dist) == joints and dist.get_ylabel() == "$d$ [V]"
    np.testing.assert_allclose(dist.get_lines()[0].get_ydata().max(), 2.0)

    # Figs. 4, 7, 9: e = q_d - q, eq. (8)
    err = figs["errors"].axes
    assert [_labelled(ax) for ax in err] == [joints[:2], joints[2:]]
    assert "[rad]" in err[0].get_ylabel() and "[m]" in err[1].get_ylabel()
    e = scara["q_d"] - scara["q"]
    np.testing.assert_allclose(err[0].get_lines()[1].get_ydata(), e[:, 1])
    assert e[0, 1] == pytest.approx(-0.05)  # q(0) = 0.05 rad, q_d(0) = 0

    # Figs. 5, 8, 10: one axis per joint, U, U_cmd and the +-U_max band.
    volt = figs["voltages"]
    assert len(volt.axes) == 3
    for ax in volt.axes:
        assert _labelled(ax) == ["$U$ applied", "$U_{cmd}$ commanded", r"$\pm U_{max}$"]
        assert ax.get_ylabel() == "$U$ [V]"
        band = [ln.get_ydata()[0] for ln in ax.get_lines()[2:]]
        assert sorted(band) == [-40.0, 40.0]
    assert _tags(volt) == joints
    assert _legend_texts(volt) == ["$U$ applied", "$U_{cmd}$ commanded", r"$\pm U_{max}$"]
    np.testing.assert_allclose(volt.axes[2].get_lines()[1].get_ydata(), scara["U_cmd"][:, 2])

    # Fig. 6: m + 1 = 5 Legendre coefficients per joint.
    leg = figs["legendre"]
    assert len(leg.axes) == 3 and _tags(leg) == joints
    for i, ax in enumerate(leg.axes):
        assert _labelled(ax) == [rf"$\hat p_{{{k}}}$" for k in range(5)]
        np.testing.assert_allclose(ax.get_lines()[4].get_ydata(), scara["P_hat"][:, 4, i])

    est = figs["estimator"].axes
    assert [ax.get_ylabel() for ax in est] == [r"$\hat\varepsilon$ [V]", r"$\hat\rho$ [V]"]
    assert all(_labelled(ax) == joints for ax in est)
    # eq. (29): rho_hat never decreases
    assert np.all(np.diff(est[1].get_lines()[0].get_ydata()) >= 0)

    states = figs["states"].axes  # what asmc logs besides P_hat, eps_hat, rho_hat
    assert [ax.get_ylabel() for ax in states] == [r"$s$ [rad/s, m/s]", r"$\hat Y$ [V]"]


@pytest.mark.slow
def test_write_figures_writes_every_file(scara, tmp_path):
    paths = write_figures(scara, tmp_path / "figures")
    assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == sorted(
        f"{name}.png" for name in result_figures(scara)
    )
    for path in paths.values():
        assert path.read_bytes().startswith(MAGIC["png"])
        assert path.stat().st_size > 5000


@pytest.mark.parametrize("fmt", ["svg", pytest.param("pdf", marks=pytest.mark.slow)])
def test_vector_formats(scara, tmp_path, fmt):
    figs = result_figures(scara)
    (path,) = save_figures({"voltages": figs["voltages"]}, tmp_path, fmt).values()
    assert path.name == f"voltages.{fmt}"
    assert path.read_bytes().startswith(MAGIC[fmt]) and path.stat().st_size > 5000


def test_unknown_format_is_a_config_error(scara, tmp_path):
    with pytest.raises(ConfigError, match="png, svg, pdf"):
        write_figures(scara, tmp_path, "gif")
    assert list(tmp_path.iterdir()) == []


def test_decimation_keeps_the_envelope():
    t = np.linspace(0, 1, 100_001)
    y = np.sign(np.sin(2 * np.pi * 500 * t)) + 0.1 * t  # chattering between -1 and 1
    td, yd = decimate(t, y, 4000)
    assert len(td) <= 4000 and np.all(np.diff(td) > 0)
    assert yd.max() == y.max() and yd.min() == y.min()


# ------------------------------------------------------------------ another controller


class _PIParams(ControllerParams):
    kp: float = 100.0
    ki: float = 50.0


@register
class _PIForFigures(Controller):
    """U = kp e + ki int(e): logs its integral (per joint) and a (2, n) state."""

    name = "test_pi_figures"
    Params = _PIParams
    logged = {"integral": "{q} s", "gains": "-"}

    def __init__(self, params, ctx):
        super().__init__(params, ctx)
        self.integral = np.zeros(self.n)

    def reset(self):
        self.integral[:] = 0.0

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        e = ref.q - q
        self._log = {"integral": self.integral.copy(), "gains": np.array([[1.0] * self.n, e])}
        U = self.params.kp * e + self.params.ki * self.integral
        self.integral += self.Ts * e
        return U

    def log_values(self):
        return self._log


def test_other_controller_gets_its_own_states(scara_config):
    cfg = va.load_config(
        scara_config,
        ["simulation.duration=0.3", "controller={type: test_pi_figures}"],
    )
    result = va.simulate(cfg)
    assert controller_states(result) == ["integral", "gains"]
    figs = result_figures(result)
    assert list(figs) == ["reference", "disturbance", "errors", "voltages", "states", "state_gains"]
    (ax,) = figs["states"].axes
    assert ax.get_ylabel() == "integral [rad s, m s]"
    assert _labelled(ax) == result.joint_names
    gains = figs["state_gains"]
    assert len(gains.axes) == 3 and _tags(gains) == result.joint_names
    assert _labelled(gains.axes[0]) == ["gains[0]", "gains[1]"]
    np.testing.assert_allclose(gains.axes[0].get_lines()[0].get_ydata(), 1.0)


# ------------------------------------------------------------------ several runs


def test_overlays_share_axes(scara, scara_slow):
    results = {"asmc": scara, "asmc lambda=5": scara_slow}
    figs = overlay_figures(results)
    assert list(figs) == ["compare_errors", "compare_voltages", "compare_disturbance"]
    joints = scara.joint_names

    errors = figs["compare_errors"]
    assert len(errors.axes) == 3 and _tags(errors) == joints
    assert all(_labelled(ax) == list(results) for ax in errors.axes)
    assert [ax.get_ylabel() for ax in errors.axes] == ["$e$ [rad]", "$e$ [rad]", "$e$ [m]"]
    np.testing.assert_allclose(
        errors.axes[2].get_lines()[1].get_ydata(), (scara_slow["q_d"] - scara_slow["q"])[:, 2]
    )
    assert _legend_texts(errors) == list(results)

    volts = figs["compare_voltages"]
    assert len(volts.axes) == 3
    assert all(_labelled(ax) == [*results, r"$\pm U_{max}$"] for ax in volts.axes)

    zoom = figs["compare_disturbance"]
    assert len(zoom.axes) == 6  # (e, U) per joint
    t0, t1 = zoom.axes[0].get_xlim()
    assert t0 < 0.5 and 1.0 < t1 <= 1.5  # the pulse is on for 0.5 <= t < 1.0
    for ax in zoom.axes:
        assert _labelled(ax) == list(results)
        assert ax.get_lines()[0].get_xdata().min() >= t0 - 1e-12


def test_disturbance_window_brackets_the_pulse(scara):
    t0, t1 = disturbance_window(scara)
    assert (t0, t1) == pytest.approx((0.25, 1.5))  # pulse 0.5 <= t < 1.0, pad 0.25


def test_no_disturbance_no_zoom(scara_config):
    quiet = va.simulate(
        va.load_config(scara_config, ["simulation.duration=0.3", "disturbance=none"])
    )
    assert disturbance_window(quiet) is None
    assert list(overlay_figures({"a": quiet, "b": quiet})) == ["compare_errors", "compare_voltages"]


def test_compare_figures_writes_files(scara, scara_slow, tmp_path):
    paths = compare_figures({"asmc": scara, "asmc lambda=5": scara_slow}, tmp_path / "figs", "svg")
    assert sorted(p.name for p in (tmp_path / "figs").iterdir()) == [
        "compare_disturbance.svg",
        "compare_errors.svg",
        "compare_voltages.svg",
    ]
    assert all(p.stat().st_size > 5000 for p in paths.values())


def test_compare_refuses_different_robots(scara, ur5_config):
    ur5 = va.simulate(va.load_config(ur5_config, ["simulation.duration=0.05"]))
    with pytest.raises(ValueError, match="joints"):
        overlay_figures({"scara": scara, "ur5": ur5})


# ------------------------------------------------------------------ simulate writes them


@pytest.mark.slow
def test_simulate_command_writes_figures_and_animation(tmp_path, scara_config):
    from voltage_asmc.cli import main

    args = ["simulate", str(scara_config), "--set", "simulation.duration=0.5"]
    assert main([*args, "--out", str(tmp_path / "a"), "--fps", "4", "--format", "svg"]) == 0
    figs = sorted(p.name for p in (tmp_path / "a" / "figures").iterdir())
    assert figs == sorted(f"{n}.svg" for n in ASMC_FIGURES)
    assert (tmp_path / "a" / "animation.html").stat().st_size > 100_000

    assert main([*args, "--out", str(tmp_path / "c"), "--no-plots", "--no-html"]) == 0
    assert sorted(p.name for p in (tmp_path / "c").iterdir()) == [
        MANIFEST,
        "config.yaml",
        "metrics.json",
        "timeseries.csv",
        "timeseries.npz",
    ]

    assert main([*args, "--out", str(tmp_path / "d"), "--format", "gif"]) == 2
    assert not (tmp_path / "d").exists()
