"""Boundary-layer switching functions (switching.py)."""

import numpy as np
import pytest

from voltage_asmc.controllers.switching import make_switch


def test_sign_is_the_paper_switch():
    s = np.array([-2.0, -1e-9, 0.0, 1e-9, 3.0])
    np.testing.assert_array_equal(make_switch("sign")(s), np.sign(s))


@pytest.mark.parametrize("kind", ["sat", "tanh"])
def test_boundary_layer_tends_to_sign(kind):
    s = np.array([-0.5, -0.01, 0.02, 0.4])
    for phi in (1e-3, 1e-6):
        np.testing.assert_allclose(make_switch(kind, phi)(s), np.sign(s), atol=1e-6)


def test_sat_is_linear_inside_the_layer():
    f = make_switch("sat", 0.1)
    np.testing.assert_allclose(f(np.array([-0.05, 0.0, 0.02, 0.3])), [-0.5, 0.0, 0.2, 1.0])


def test_tanh_closed_form():
    np.testing.assert_allclose(make_switch("tanh", 0.2)(np.array([0.1])), np.tanh(0.5))


@pytest.mark.parametrize("kind", ["sat", "tanh"])
def test_layer_needs_positive_width(kind):
    with pytest.raises(ValueError, match="phi > 0"):
        make_switch(kind, 0.0)


# ------------------------------------------- the boundary layer in a sampled SMC loop


def _smc_chattering(switching: str, phi: float, d: float = 4.0, gamma: float = 10.0):
    """SMC (eq. 32) on unit double integrators q_ddot = U - d with a constant d.

    Inside a sat layer s_dot = d - Gamma s / phi, so the sampled s obeys
    s_{k+1} = s_k + Ts (d - Gamma s_k / phi): it converges without switching
    iff Gamma Ts / phi < 2, to s = phi d / Gamma. With phi < Gamma Ts / 2 the
    layer is thinner than one sample's step and the loop chatters like sign().
    Returns (chattering after reaching [V/s], final s).
    """
    from voltage_asmc.controllers import ControllerContext, make_controller
    from voltage_asmc.controllers.smc import SMCParams
    from voltage_asmc.model.plant import DoubleIntegrator
    from voltage_asmc.signals.disturbance import Step
    from voltage_asmc.signals.trajectory import Cosine
    from voltage_asmc.sim import LoopOptions, run_loop

    n, Ts = 1, 1e-3
    plant = DoubleIntegrator(n)
    ctx = ControllerContext(n, Ts, np.full(n, 1e6))
    params = SMCParams(**{"lambda": 10.0, "gamma": gamma, "switching": switching, "phi": phi})
    ctrl = make_controller("smc", params, ctx)
    traj = Cosine(np.zeros(n), np.full(n, 28.0), np.zeros(n))  # regulate to 0
    x0 = plant.initial_state(np.array([-0.05]), np.zeros(n))
    dist = Step(np.full(n, d), np.zeros(n))
    t, sig, _ = run_loop(plant, ctrl, traj, dist, ctx.U_max, x0, LoopOptions(2.0, Ts, Ts))
    after = t >= 0.5  # |s(0)| / (Gamma - d) = 0.083 s: well past reaching
    U = sig["U"][after, 0]
    chat = np.abs(np.diff(U)).sum() / (t[after][-1] - t[after][0])
    return chat, sig["s"][-1, 0]


def test_sat_layer_removes_chattering_past_the_discrete_bound():
    """Chattering falls from ~Gamma/Ts to ~0 once phi exceeds Gamma Ts / 2; the price
    is a steady s = phi d / Gamma (closed form)."""
    gamma, d, Ts = 10.0, 4.0, 1e-3
    sign_chat, _ = _smc_chattering("sign", 0.0, d, gamma)
    assert sign_chat > 0.5 * gamma / Ts  # switches most samples: 2 Gamma per switch
    thin, _ = _smc_chattering("sat", 0.25 * gamma * Ts, d, gamma)
    assert thin > 0.3 * sign_chat  # a layer thinner than one step does not help
    for factor in (2.0, 10.0, 100.0):
        phi = factor * gamma * Ts
        chat, s_end = _smc_chattering("sat", phi, d, gamma)
        assert chat < 1e-3 * sign_chat, (factor, chat)
        np.testing.assert_allclose(s_end, phi * d / gamma, rtol=1e-3)


def test_tanh_layer_steady_state():
    """tanh(s / phi) = d / Gamma in steady state: s = phi artanh(d / Gamma)."""
    gamma, d, phi = 10.0, 4.0, 0.1
    chat, s_end = _smc_chattering("tanh", phi, d, gamma)
    np.testing.assert_allclose(s_end, phi * np.arctanh(d / gamma), rtol=1e-3)
    assert chat < 1.0


def test_the_default_switch_is_sign_and_a_layer_has_no_default_width():
    assert make_switch() is np.sign
    for kind in ("sat", "tanh"):
        with pytest.raises(ValueError, match="phi > 0"):
            make_switch(kind)


@pytest.mark.parametrize("kind", ["sign", "sat", "tanh"])
def test_switch_writes_into_out_and_allocates_nothing(kind):
    """switch(s, out=buf) returns buf holding the values (the control laws call it once
    per sample): no array of the size of s is allocated."""
    from allocation import peak_allocation

    s = np.linspace(-1.0, 1.0, 100_001)
    f = make_switch(kind, 0.1)
    out = np.full_like(s, np.nan)
    assert f(s, out=out) is out
    np.testing.assert_array_equal(out, f(s))
    assert peak_allocation(lambda: f(s, out=out)) < s.nbytes / 10
