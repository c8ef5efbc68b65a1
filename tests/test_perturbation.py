"""The ``plant:`` section changes the simulated plant's model, not the robot
description and not the controller.

Reference: the analytic SCARA inertia matrix (see tests/test_robot.py),

    alpha = izz1 + m1 c1^2 + izz2 + m2 (a1^2 + c2^2) + izz3 + m3 (a1^2 + a2^2)
    beta  = a1 (m2 c2 + m3 a2)
    delta = izz2 + m2 c2^2 + izz3 + m3 a2^2
    D(q)  = [[alpha + 2 beta cos q2, delta + beta cos q2, 0],
             [delta + beta cos q2,   delta,               0],
             [0,                     0,                  m3]]

evaluated with m_i -> s_i m_i and izz_i -> s_i k_i izz_i (mass scale s_i,
inertia scale k_i of the perturbation module), plus the motors' armature
Jm / r^2 on the diagonal (eq. 2 divided by r) in the plant.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from scara_model import analytic_D, urdf_params
from voltage_asmc import ConfigError, load_config
from voltage_asmc.sim import build, simulate

ROOT = Path(__file__).parents[1]
SCARA = ROOT / "configs" / "scara.yaml"


def scaled(p: dict[str, float], mass: list[float], inertia: list[float]) -> dict[str, float]:
    out = dict(p)
    for i in range(3):
        out[f"m{i + 1}"] = p[f"m{i + 1}"] * mass[i]
        out[f"izz{i + 1}"] = p[f"izz{i + 1}"] * mass[i] * inertia[i]
    return out


CASES = [
    ([1.0, 1.0, 1.0], [1.0, 1.0, 1.0]),
    ([1.2, 1.2, 1.2], [1.0, 1.0, 1.0]),
    ([0.8, 1.15, 1.3], [1.0, 1.0, 1.0]),
    ([1.0, 1.0, 1.0], [2.0, 0.5, 3.0]),
    ([0.9, 1.1, 0.7], [1.3, 0.6, 1.0]),
]


@pytest.mark.parametrize(("mass", "inertia"), CASES)
def test_plant_inertia_matches_scaled_analytic_D(mass, inertia):
    """D(q) of the plant = analytic D(q) with scaled masses and izz, + diag(Jm/r^2)."""
    cfg = load_config(SCARA, {"plant.mass_scale": mass, "plant.inertia_scale": inertia})
    setup = build(cfg)
    p = urdf_params()
    armature = np.full(3, 0.0002 / 0.01**2)
    rng = np.random.default_rng(7)
    for _ in range(5):
        q = np.array([rng.uniform(-2.6, 2.6), rng.uniform(-2.6, 2.6), rng.uniform(-0.2, 1.4)])
        D_plant = pin.crba(setup.plant.model, setup.plant.model.createData(), q)
        expected = analytic_D(scaled(p, mass, inertia), q) + np.diag(armature)
        np.testing.assert_allclose(D_plant, expected, rtol=1e-12, atol=1e-12)
        # the robot description (what `validate` shows) keeps the URDF's D(q)
        np.testing.assert_allclose(setup.robot.inertia(q), analytic_D(p, q), rtol=1e-12)


def test_scalar_mass_scale_scales_link_part_of_D():
    """A scalar s scales every body: D_plant - diag(armature) = s (D_urdf) exactly."""
    setup = build(load_config(SCARA, {"plant.mass_scale": 1.2}))
    q = np.array([0.3, -1.1, 0.4])
    D = pin.crba(setup.plant.model, setup.plant.model.createData(), q)
    link_part = D - np.diag(setup.plant.model.armature)
    np.testing.assert_allclose(link_part, 1.2 * setup.robot.inertia(q), rtol=1e-12)
    assert [j.mass for j in setup.plant.robot.joints] == pytest.approx(
        [1.2 * j.mass for j in setup.robot.joints], rel=1e-12
    )


def test_default_plant_is_the_urdf_robot():
    """No plant: section -> the plant simulates the description itself (no copy)."""
    setup = build(load_config(SCARA))
    assert setup.plant.robot is setup.robot


def test_mass_scale_changes_the_run_but_not_the_controller():
    """A heavier plant gives other trajectories; the controller is built identically
    (same class, same gains, same context) since it never sees the model."""
    short = {"simulation.duration": 0.3}
    nominal = build(load_config(SCARA, short))
    heavy = build(load_config(SCARA, {**short, "plant.mass_scale": [1.2, 1.2, 1.2]}))
    assert type(heavy.controller) is type(nominal.controller)
    assert heavy.controller.params == nominal.controller.params
    assert heavy.controller.ctx.n == nominal.controller.ctx.n
    np.testing.assert_array_equal(heavy.controller.ctx.U_max, nominal.controller.ctx.U_max)
    q_nom = simulate(nominal)["q"]
    q_heavy = simulate(heavy)["q"]
    assert np.abs(q_heavy - q_nom).max() > 1e-5


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"plant.mass_scale": [1.0, 1.1]}, "plant.mass_scale"),
        ({"plant.inertia_scale": 0.0}, "plant.inertia_scale"),
        ({"plant.mass_scal": 1.1}, "plant.mass_scal"),
    ],
)
def test_bad_plant_values_name_the_field(overrides, field):
    with pytest.raises(ConfigError) as info:
        build(load_config(SCARA, overrides))
    assert info.value.field == field
    assert str(SCARA.resolve()) in str(info.value)
