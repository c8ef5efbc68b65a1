"""Dynamic SMC, eqs. (33)-(34) as corrected (docs/errata.md#erratum-eq-33), on the unit
double integrator q_ddot = U - d.

On that plant Y = 0 in eq. (7), so Phi = Y + d = d and e_ddot = Lambda + Phi
with Lambda = q_ddot_d - U (eq. 34). Differentiating
sigma_2 = sigma_1_dot + b1 sigma_1 + b2 int(sigma_1) (eq. 33) gives

    sigma_2_dot = e_dddot + delta1 e_ddot + delta2 e_dot + delta3 e + delta4 int(e)
                = delta1 Phi + Phi_dot - L sign(sigma_2)

for U_dot of eq. (33) with q_dddot_d. With Phi = 0, |sigma_2| falls at the
rate L and reaches zero at t* = |sigma_2(0)| / L exactly; with a constant
Phi = d, |delta1 d| < L, at t* = |sigma_2(0)| / (L - delta1 d sign(sigma_2(0))).
All integrals start at zero, so with q_d(0) = q_d_dot(0) = 0 and q_dot(0) = 0:

    sigma_2(0) = e_ddot(0) + (rho2 + rho1 b1) e(0),  e(0) = -q(0),

with e_ddot(0) = q_ddot_d(0) - (U(0^-) - d) = q_ddot_d(0) + d for the measured
acceleration (U = 0 before the first sample) and 0 for the filtered one.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from voltage_asmc.controllers import ControllerContext, available, make_controller
from voltage_asmc.controllers.base import Reference
from voltage_asmc.controllers.dsmc import DSMCParams
from voltage_asmc.model.plant import DoubleIntegrator
from voltage_asmc.signals.disturbance import Disturbance, Step
from voltage_asmc.signals.trajectory import Cosine
from voltage_asmc.sim import LoopOptions, run_loop

TS = 1e-3
N = 3
RHO1, RHO2, B1, B2, L = 30.0, 200.0, 60.0, 400.0, 10.0  # Section V
DELTA1 = RHO1 + B1  # eq. (34)
A, PERIOD = 0.6, 28.0  # eq. (31)
QDDOT_D0 = A * (2 * math.pi / PERIOD) ** 2  # q_ddot_d(0) of eq. (31)


def run_dsmc(q0, d=0.0, duration=12.5, **params):
    plant = DoubleIntegrator(N)
    ctx = ControllerContext(N, TS, np.full(N, 1e6))
    ctrl = make_controller("dsmc", DSMCParams(**params), ctx)
    traj = Cosine(np.full(N, A), np.full(N, PERIOD), np.zeros(N))
    dist = Step(np.full(N, d), np.zeros(N)) if d else Disturbance(N)
    x0 = plant.initial_state(np.asarray(q0, dtype=float), np.zeros(N))
    t, sig, _ = run_loop(plant, ctrl, traj, dist, ctx.U_max, x0, LoopOptions(duration, TS, TS))
    return ctrl, t, sig


def sigma2_0(q0, d, acceleration):
    e_ddot0 = QDDOT_D0 + d if acceleration == "measured" else 0.0
    return e_ddot0 + (RHO2 + RHO1 * B1) * (-np.asarray(q0))


def reaching(t, s):
    changed = np.sign(s) != np.sign(s[0])
    assert changed.any(axis=0).all(), "sigma_2 never reached zero"
    k = np.argmax(changed, axis=0)
    return t[k], k


@pytest.mark.parametrize("acceleration", ["measured", "filtered"])
def test_sigma2_reaches_zero_at_closed_form_time_with_phi_zero(acceleration):
    q0 = [0.04, 0.05, 0.06]  # q(0) of Section V
    _, t, sig = run_dsmc(q0, acceleration=acceleration)
    s2 = sig["sigma2"]
    expected0 = sigma2_0(q0, 0.0, acceleration)
    np.testing.assert_allclose(s2[0], expected0, rtol=1e-12)
    t_star = np.abs(expected0) / L  # sigma_2_dot = -L sign(sigma_2)
    t_reach, k = reaching(t, s2)
    np.testing.assert_allclose(t_reach, t_star, atol=5 * TS)
    for i in range(N):  # then it stays on a boundary of a few L Ts
        assert np.abs(s2[k[i] :, i]).max() <= 3 * L * TS, i


@pytest.mark.parametrize("d", [0.05, -0.05])
def test_sigma2_reaching_time_with_constant_phi(d):
    """|delta1 Phi| = 4.5 < L = 10: the sliding condition of eq. (34) holds."""
    q0 = [-0.01, -0.02, -0.03]  # sigma_2(0) > 0
    _, t, sig = run_dsmc(q0, d=d, duration=11.5)
    s2 = sig["sigma2"]
    expected0 = sigma2_0(q0, d, "measured")
    np.testing.assert_allclose(s2[0], expected0, rtol=1e-12)
    t_star = np.abs(expected0) / (L - DELTA1 * d * np.sign(expected0))
    t_reach, k = reaching(t, s2)
    np.testing.assert_allclose(t_reach, t_star, atol=5 * TS)
    for i in range(N):
        assert np.abs(s2[k[i] :, i]).max() <= 4 * L * TS, i


def test_sigma2_does_not_reach_zero_when_phi_exceeds_the_bound():
    """delta1 Phi = 90 * 0.2 = 18 > L pushes sigma_2 away: the law cannot slide."""
    q0 = [-0.01, -0.02, -0.03]
    _, t, sig = run_dsmc(q0, d=0.2, duration=3.0)
    s2 = sig["sigma2"]
    assert (s2 > 0).all()
    # sigma_2 grows at delta1 Phi - L (the discrete loop adds a few samples' worth)
    slope = (s2[-1] - s2[1000]) / (t[-1] - t[1000])
    np.testing.assert_allclose(slope, DELTA1 * 0.2 - L, rtol=0.02)


def test_u_internal_is_the_euler_integral_of_u_dot_starting_at_zero():
    _, t, sig = run_dsmc([0.04, 0.05, 0.06], duration=0.5)
    U = sig["U_internal"]
    np.testing.assert_array_equal(U[0], 0.0)
    np.testing.assert_allclose(U[1:], TS * np.cumsum(sig["U_dot"][:-1], axis=0), atol=1e-9)
    np.testing.assert_array_equal(sig["U_cmd"], U)  # the controller outputs U_DSMC
    e = sig["q_d"] - sig["q"]
    np.testing.assert_allclose(sig["int_e"][1:], TS * np.cumsum(e[:-1], axis=0), atol=1e-12)
    np.testing.assert_array_equal(sig["int_e"][0], 0.0)
    np.testing.assert_array_equal(sig["int_sigma1"][0], 0.0)


def test_one_step_of_eq_33_by_hand():
    """U_dot at a hand-picked sample, eq. (33) as corrected (docs/errata.md#erratum-eq-33),
    numbers written out."""
    ctx = ControllerContext(1, TS, np.array([40.0]))
    ctrl = make_controller("dsmc", DSMCParams(), ctx)
    ref = Reference(np.array([0.3]), np.array([0.2]), np.array([1.5]), np.array([-0.7]))
    q, q_dot, q_ddot = np.array([0.25]), np.array([0.1]), np.array([1.0])
    U0 = ctrl.compute(0.0, q, q_dot, ref, q_ddot)
    assert U0[0] == 0.0  # U_DSMC starts at zero
    e, e_dot, e_ddot = 0.05, 0.1, 0.5
    sigma1 = e_dot + 30 * e  # int(e) = 0
    sigma2 = (e_ddot + 30 * e_dot + 200 * e) + 60 * sigma1  # int(sigma1) = 0
    # delta1 = 90, delta2 = 200 + 400 + 1800, delta3 = 30*400 + 200*60, delta4 = 80000
    U_dot = -0.7 + 90 * (1.5 - 0.0) + 2400 * e_dot + 24000 * e + 0 + 10 * np.sign(sigma2)
    log = ctrl.log_values()
    np.testing.assert_allclose(log["sigma1"], [sigma1])
    np.testing.assert_allclose(log["sigma2"], [sigma2])
    np.testing.assert_allclose(log["U_dot"], [U_dot])
    U1 = ctrl.compute(TS, q, q_dot, ref, q_ddot)
    np.testing.assert_allclose(U1, [TS * U_dot])
    np.testing.assert_allclose(ctrl.int_e, [2 * TS * e])
    np.testing.assert_allclose(ctrl.int_sigma1, [TS * sigma1 + TS * (sigma1 + 200 * TS * e)])


@pytest.mark.parametrize("tau", [0.002, 0.01])
def test_filtered_acceleration_follows_a_ramp_in_closed_form(tau):
    """e_dot = c + a t gives the estimate a (1 - exp(-k Ts / tau)), no steady bias."""
    ctx = ControllerContext(1, TS, np.array([40.0]))
    ctrl = make_controller(
        "dsmc", DSMCParams(acceleration="filtered", filter_time_constant=tau), ctx
    )
    assert not ctrl.needs_acceleration
    a, c = 3.0, 0.2
    zero = np.zeros(1)
    est = []
    for k in range(200):
        ref = Reference(zero, np.array([c + a * k * TS]), zero, zero)
        ctrl.compute(k * TS, zero, zero, ref, None)
        est.append(ctrl.log_values()["e_ddot"][0])
    k = np.arange(200)
    np.testing.assert_allclose(est, a * (1 - np.exp(-k * TS / tau)), rtol=1e-9, atol=1e-12)


def test_measured_acceleration_is_requested_per_instance():
    ctx = ControllerContext(1, TS, np.array([40.0]))
    measured = make_controller("dsmc", DSMCParams(), ctx)
    filtered = make_controller("dsmc", DSMCParams(acceleration="filtered"), ctx)
    assert measured.needs_acceleration and not filtered.needs_acceleration


@pytest.mark.parametrize("anti_windup", [False, True])
def test_anti_windup_clamps_u_internal_at_u_max(anti_windup):
    """Phi = 2 with U_max = 0.5 V: the free U_DSMC winds beyond U_max, the clamped one not."""
    plant = DoubleIntegrator(1)
    ctx = ControllerContext(1, TS, np.array([0.5]))
    ctrl = make_controller("dsmc", DSMCParams(anti_windup=anti_windup), ctx)
    traj = Cosine(np.array([0.6]), np.array([28.0]), np.zeros(1))
    x0 = plant.initial_state(np.array([-0.3]), np.zeros(1))
    dist = Step(np.array([2.0]), np.zeros(1))
    t, sig, _ = run_loop(plant, ctrl, traj, dist, ctx.U_max, x0, LoopOptions(1.0, TS, TS))
    peak = np.abs(sig["U_internal"]).max()
    np.testing.assert_array_less(np.abs(sig["U"]), 0.5 + 1e-12)  # applied U is saturated
    if anti_windup:
        assert peak <= 0.5 + 1e-12
    else:
        assert peak > 1.0


def test_registered_with_paper_defaults():
    assert "dsmc" in available()
    p = DSMCParams()
    assert (p.rho1, p.rho2, p.b1, p.b2, p.L) == (RHO1, RHO2, B1, B2, L)  # Section V
    assert p.acceleration == "measured" and p.anti_windup is False


GAINS = {  # per joint, all different
    "rho1": np.array([30.0, 20.0, 10.0]),
    "rho2": np.array([200.0, 100.0, 50.0]),
    "b1": np.array([60.0, 40.0, 30.0]),
    "b2": np.array([400.0, 300.0, 200.0]),
    "L": np.array([10.0, 20.0, 5.0]),
}


def dsmc_by_the_equations(calls, g, Ts, U_max=None):
    """U and the logged values of eqs. (33)-(34) (errata.md#erratum-eq-33) over a sequence of
    (q, q_dot, q_ddot, ref), written plainly; every state starts at zero and is logged
    before its Euler update; with U_max the update of U_DSMC is clipped (anti-windup)."""
    n = len(g["L"])
    U, int_e, int_s1 = np.zeros(n), np.zeros(n), np.zeros(n)
    d1 = g["rho1"] + g["b1"]  # eq. (34)
    d2 = g["rho2"] + g["b2"] + g["rho1"] * g["b1"]
    d3 = g["rho1"] * g["b2"] + g["rho2"] * g["b1"]
    d4 = g["rho2"] * g["b2"]
    out = []
    for q, q_dot, q_ddot, ref in calls:
        e, e_dot, e_ddot = ref.q - q, ref.q_dot - q_dot, ref.q_ddot - q_ddot
        s1 = e_dot + g["rho1"] * e + g["rho2"] * int_e  # eq. (33)
        s2 = (e_ddot + g["rho1"] * e_dot + g["rho2"] * e) + g["b1"] * s1 + g["b2"] * int_s1
        lam = ref.q_ddot - U  # Lambda, eq. (34)
        U_dot = ref.q_dddot + d1 * lam + d2 * e_dot + d3 * e + d4 * int_e + g["L"] * np.sign(s2)
        out.append({"U": U.copy(), "sigma1": s1, "sigma2": s2, "U_internal": U.copy(),
                    "U_dot": U_dot, "int_e": int_e.copy(), "int_sigma1": int_s1.copy(),
                    "e_ddot": e_ddot})  # fmt: skip
        U = U + Ts * U_dot
        if U_max is not None:
            U = np.clip(U, -U_max, U_max)
        int_e, int_s1 = int_e + Ts * e, int_s1 + Ts * s1
    return out


def signed_calls(samples=5):
    """Samples with e, e_dot, e_ddot > 0 on joint 1, < 0 on joint 2 and = 0 on joint 3
    (so sigma_1, sigma_2 take both signs, and are zero on joint 3)."""
    ref = Reference(np.array([0.3, -0.2, 0.1]), np.array([0.2, 0.4, -0.1]),
                    np.array([1.5, -1.0, 0.5]), np.array([-0.7, 0.3, 0.2]))  # fmt: skip
    calls = []
    for j in range(samples):
        err = np.array([0.05 + 0.01 * j, -0.04 - 0.02 * j, 0.0])
        q = ref.q - err
        q_dot = ref.q_dot - np.array([0.1 + 0.01 * j, -0.2 - 0.03 * j, 0.0])
        q_ddot = ref.q_ddot - np.array([0.5, -0.3 * j, 0.0])
        calls.append((q, q_dot, q_ddot, ref))
    return calls


@pytest.mark.parametrize("anti_windup", [False, True])
def test_every_law_with_both_signs_on_different_joints(anti_windup):
    """eqs. (33)-(34) over five samples with per-joint gains: sigma_1, sigma_2 > 0 on
    joint 1, < 0 on joint 2 and zero on joint 3 (where the switching term vanishes); the
    integrals int(e), int(sigma_1) and U_DSMC are forward Euler sums from zero. With
    anti-windup and a per-joint U_max of 0.05 and 0.1 V, U_DSMC is held at +U_max on
    joint 1 and -U_max on joint 2 once it gets there."""
    U_max = np.array([0.05, 0.1, 40.0])
    ctx = ControllerContext(3, TS, U_max)
    params = DSMCParams(**{k: v.tolist() for k, v in GAINS.items()}, anti_windup=anti_windup)
    ctrl = make_controller("dsmc", params, ctx)
    calls = signed_calls()
    want = dsmc_by_the_equations(calls, GAINS, TS, U_max if anti_windup else None)
    for (q, q_dot, q_ddot, ref), expected in zip(calls, want, strict=True):
        U = ctrl.compute(0.0, q, q_dot, ref, q_ddot)
        np.testing.assert_allclose(U, expected["U"], rtol=1e-13, atol=1e-15)
        log = ctrl.log_values()
        assert set(log) == set(ctrl.logged)
        for name in ctrl.logged:
            np.testing.assert_allclose(log[name], expected[name], rtol=1e-13, atol=1e-15)
        s1, s2 = expected["sigma1"], expected["sigma2"]
        assert s1[0] > 0 > s1[1] and s2[0] > 0 > s2[1] and s1[2] == s2[2] == 0
    last = want[-1]["U"]
    if anti_windup:
        np.testing.assert_array_equal(last[:2], [0.05, -0.1])  # held at the limits
    else:
        assert last[0] > 0.05 and last[1] < -0.1  # the free U_DSMC winds past them


@pytest.mark.parametrize("acceleration", ["measured", "filtered"])
def test_reset_gives_the_fresh_controller_back(acceleration):
    """reset() puts U_DSMC, both integrals and the derivative filter back to zero: the
    same samples then give the same outputs as a new controller."""
    ctx = ControllerContext(3, TS, np.full(3, 40.0))
    params = DSMCParams(**{k: v.tolist() for k, v in GAINS.items()}, acceleration=acceleration)
    used, fresh = make_controller("dsmc", params, ctx), make_controller("dsmc", params, ctx)
    calls = signed_calls()
    for q, q_dot, q_ddot, ref in calls:
        used.compute(0.0, q, q_dot, ref, q_ddot)
    used.reset()
    for k, (q, q_dot, q_ddot, ref) in enumerate(calls):
        t = k * TS
        np.testing.assert_array_equal(
            used.compute(t, q, q_dot, ref, q_ddot), fresh.compute(t, q, q_dot, ref, q_ddot)
        )
        for name in used.logged:
            np.testing.assert_array_equal(used.log_values()[name], fresh.log_values()[name])
