"""Conventional SMC, eq. (32), on the unit double integrator q_ddot = U - d.

On that plant Y = 0 in eq. (7), so with s = e_dot + lambda e (eq. 9) and
U = q_ddot_d + lambda e_dot + Gamma sign(s) (eq. 32):

    s_dot = e_ddot + lambda e_dot = q_ddot_d - (U - d) + lambda e_dot = d - Gamma sign(s).

For a constant d with |d| < Gamma, |s| falls at the rate Gamma - d sign(s)
until it reaches zero at t* = |s(0)| / (Gamma - d sign(s(0))), exactly; for a
bounded d, |d| <= D < Gamma, by t* <= |s(0)| / (Gamma - D). Sampled at Ts
with a zero-order hold, s then switches inside a band |s| <= (Gamma + |d|) Ts
(one sample of the fastest slope).
"""

from __future__ import annotations

import numpy as np
import pytest

from voltage_asmc.controllers import ControllerContext, available, make_controller
from voltage_asmc.controllers.smc import SMCParams
from voltage_asmc.errors import ConfigError
from voltage_asmc.model.plant import DoubleIntegrator
from voltage_asmc.signals.disturbance import Sine, Step
from voltage_asmc.signals.trajectory import Cosine
from voltage_asmc.sim import LoopOptions, run_loop
from voltage_asmc.sim.load import config_from_dict

TS = 1e-3
N = 3
Q0 = np.array([-0.1, 0.05, 0.2])  # e(0) = -q(0): s(0) = lambda e(0) = 1, -0.5, -2 (lambda = 10)
QD0 = np.array([0.0, 0.0, 0.0])


def run_smc(disturbance, gamma=10.0, lam=10.0, duration=1.2):
    """SMC on n = 3 unit double integrators tracking eq. (31); returns (t, signals)."""
    plant = DoubleIntegrator(N)
    ctx = ControllerContext(N, TS, np.full(N, 1e6))  # no saturation on this plant
    ctrl = make_controller("smc", SMCParams(**{"lambda": lam, "gamma": gamma}), ctx)
    traj = Cosine(np.full(N, 0.6), np.full(N, 28.0), np.zeros(N))
    x0 = plant.initial_state(Q0, QD0)
    # RK4 is exact on a double integrator with a held U and a constant d
    t, sig, _ = run_loop(
        plant, ctrl, traj, disturbance, ctx.U_max, x0, LoopOptions(duration, TS, TS)
    )
    return t, sig


def first_crossing(t, s):
    """First sample time at which s has left the sign of s(0), per joint."""
    changed = np.sign(s) != np.sign(s[0])
    assert changed.any(axis=0).all(), "s never reached zero"
    return t[np.argmax(changed, axis=0)], np.argmax(changed, axis=0)


@pytest.mark.parametrize("d", [0.0, 5.0, 9.0, -5.0])
def test_reaching_time_equals_closed_form_for_constant_d(d):
    t, sig = run_smc(Step(np.full(N, d), np.zeros(N)))
    s = sig["s"]
    s0 = 10.0 * (-Q0)  # lambda e(0), e_dot(0) = 0
    np.testing.assert_allclose(s[0], s0, rtol=1e-12)
    t_star = np.abs(s0) / (
        10.0 - d * np.sign(s0)
    )  # eq. (32) on the plant: s_dot = d - Gamma sign s
    t_reach, k = first_crossing(t, s)
    assert np.all(t_reach <= t_star + 2 * TS), (t_reach, t_star)
    assert np.all(t_reach >= t_star - 2 * TS), (t_reach, t_star)
    for i in range(N):
        band = np.abs(s[k[i] :, i]).max()
        assert band <= 1.1 * (10.0 + abs(d)) * TS, (i, band)


def test_reaching_time_bound_for_bounded_d():
    D = 8.0  # |d| <= 8 < Gamma = 10
    dist = Sine(np.full(N, D), np.full(N, 3.0), np.array([0.0, 1.0, 2.0]), np.zeros(N), np.zeros(N))
    t, sig = run_smc(dist)
    s = sig["s"]
    t_reach, k = first_crossing(t, s)
    bound = np.abs(s[0]) / (10.0 - D)
    assert np.all(t_reach <= bound + 2 * TS), (t_reach, bound)
    for i in range(N):
        assert np.abs(s[k[i] :, i]).max() <= 1.1 * (10.0 + D) * TS


def test_per_joint_gains_reach_in_per_joint_times():
    gamma = np.array([10.0, 20.0, 40.0])
    t, sig = run_smc(Step(np.full(N, 5.0), np.zeros(N)), gamma=gamma.tolist())
    s0 = 10.0 * (-Q0)
    t_star = np.abs(s0) / (gamma - 5.0 * np.sign(s0))
    t_reach, _ = first_crossing(t, sig["s"])
    np.testing.assert_allclose(t_reach, t_star, atol=2 * TS)


def test_logged_s_and_voltage_follow_eq_32_from_the_logged_signals():
    t, sig = run_smc(Step(np.full(N, 3.0), np.zeros(N)), duration=0.3)
    e = sig["q_d"] - sig["q"]
    e_dot = sig["q_d_dot"] - sig["q_dot"]
    s = e_dot + 10.0 * e  # eq. (9)
    np.testing.assert_allclose(sig["s"], s, atol=1e-12)
    np.testing.assert_allclose(
        sig["U_cmd"], sig["q_d_ddot"] + 10.0 * e_dot + 10.0 * np.sign(s), atol=1e-12
    )


@pytest.mark.parametrize(("switching", "phi"), [("sign", 0.0), ("sat", 0.5)])
def test_eq_32_with_both_signs_of_s_on_different_joints(switching, phi):
    """U = q_ddot_d + lambda e_dot + Gamma switch(s) (eq. 32) with per-joint gains, s > 0 on
    joint 1, s < 0 on joint 2 and s = 0 on joint 3 (no switching term there)."""
    from voltage_asmc.controllers import Reference

    lam, gamma = np.array([10.0, 5.0, 2.0]), np.array([10.0, 4.0, 7.0])
    ctx = ControllerContext(N, TS, np.full(N, 40.0))
    params = SMCParams(**{"lambda": lam.tolist(), "gamma": gamma.tolist(),
                          "switching": switching, "phi": phi})  # fmt: skip
    ctrl = make_controller("smc", params, ctx)
    ref = Reference(np.array([0.15, -0.1, 0.2]), np.array([0.2, 0.1, -0.3]),
                    np.array([1.0, -2.0, 0.5]), np.zeros(N))  # fmt: skip
    e, e_dot = np.array([0.05, -0.1, 0.0]), np.array([-0.2, 0.3, 0.0])
    for _ in range(2):  # no internal state: the same sample gives the same U
        U = ctrl.compute(0.7, ref.q - e, ref.q_dot - e_dot, ref)
        s = e_dot + lam * e  # eq. (9): [0.3, -0.2, 0]
        switch = np.sign(s) if switching == "sign" else np.clip(s / phi, -1, 1)
        np.testing.assert_allclose(U, ref.q_ddot + lam * e_dot + gamma * switch, rtol=1e-14)
        np.testing.assert_allclose(ctrl.log_values()["s"], s, rtol=1e-14, atol=1e-16)
        assert s[0] > 0 > s[1] and s[2] == 0 and list(ctrl.log_values()) == ["s"]
        ctrl.reset()


def test_registered_with_paper_defaults():
    assert "smc" in available()
    p = SMCParams()
    assert (p.lambda_, p.gamma) == (10.0, 10.0)  # Section V: lambda = 10, Gamma = 10


@pytest.mark.parametrize(
    ("gains", "field"),
    [({"gama": 3}, "controller.gama"), ({"gamma": -1}, "controller.gamma")],
)
def test_bad_gains_name_the_field(gains, field):
    with pytest.raises(ConfigError) as info:
        config_from_dict({"robot": {"urdf": "x.urdf"}, "controller": {"type": "smc", **gains}})
    assert info.value.field == field
