"""The proposed controller, controllers/asmc.py, against eqs. (9)-(29) written out."""

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.config import parse_config
from voltage_asmc.controllers import ControllerContext, Reference, make_controller
from voltage_asmc.controllers.asmc import ASMCParams
from voltage_asmc.controllers.base import GainError
from voltage_asmc.controllers.gains import build_controller, params_for


def make(n=3, **gains):
    params = ASMCParams.model_validate(gains)
    ctx = ControllerContext(n=n, control_period=1e-3, U_max=np.full(n, 40.0))
    return make_controller("asmc", params, ctx)


def test_control_law_and_adaptive_laws_by_hand():
    """eq. (12) with Y_hat = P^T Psi (16), d_hat = rho sign(s) (18), U_r = eps + k s (25);
    then one Euler step of P_dot = theta s Psi (erratum 2), eps_dot = vartheta s (27),
    rho_dot = eta |s| (29)."""
    lam, eta, theta, vth, k, w = np.array([10.0, 5.0]), 0.5, 3.0, 2.0, 1.5, 0.4
    c = make(
        2, **{"lambda": lam.tolist()}, eta=eta, theta=theta, vartheta=vth, k=k, omega0=w, terms=2
    )
    Ts = 1e-3
    q, qd = np.array([0.1, -0.2]), np.array([0.3, 0.0])
    ref = Reference(
        np.array([0.15, -0.1]), np.array([0.2, 0.1]), np.array([1.0, -2.0]), np.zeros(2)
    )
    t = 1.3
    e, e_dot = ref.q - q, ref.q_dot - qd
    s = e_dot + lam * e
    # first call: all estimates zero -> U = q_ddot_d + lambda e_dot + k s
    U0 = c.compute(t, q, qd, ref)
    np.testing.assert_allclose(U0, ref.q_ddot + lam * e_dot + k * s, rtol=1e-14)
    x = np.sin(w * t)
    psi = np.array([1.0, x, 0.5 * (3 * x**2 - 1)])
    np.testing.assert_allclose(c.P_hat, Ts * theta * np.outer(psi, s), rtol=1e-14)
    np.testing.assert_allclose(c.eps_hat, Ts * vth * s, rtol=1e-14)
    np.testing.assert_allclose(c.rho_hat, Ts * eta * np.abs(s), rtol=1e-14)
    # second call at t + Ts with the updated estimates
    t2 = t + Ts
    x2 = np.sin(w * t2)
    psi2 = np.array([1.0, x2, 0.5 * (3 * x2**2 - 1)])
    P, eps, rho = c.P_hat.copy(), c.eps_hat.copy(), c.rho_hat.copy()
    U1 = c.compute(t2, q, qd, ref)
    expected = ref.q_ddot + psi2 @ P + rho * np.sign(s) + lam * e_dot + eps + k * s
    np.testing.assert_allclose(U1, expected, rtol=1e-14)
    np.testing.assert_allclose(c.log_values()["Y_hat"], psi2 @ P, rtol=1e-14)
    np.testing.assert_allclose(c.log_values()["s"], s, rtol=1e-14)
    c.reset()
    assert not c.P_hat.any() and not c.eps_hat.any() and not c.rho_hat.any()


@pytest.mark.parametrize("n", [1, 3, 7])
def test_any_number_of_joints(n):
    c = make(n)
    ref = Reference(np.ones(n), np.zeros(n), np.zeros(n), np.zeros(n))
    U = c.compute(0.0, np.zeros(n), np.zeros(n), ref)
    assert U.shape == (n,) and c.P_hat.shape == (5, n)


def test_per_joint_gain_length_is_checked():
    """The controller raises a plain ValueError naming the gain; the build names the field."""
    with pytest.raises(GainError, match="lambda") as info:
        make(3, **{"lambda": [1.0, 2.0]})
    assert not isinstance(info.value, va.ConfigError) and info.value.key == "lambda"
    cfg = parse_config({"robot": {"urdf": "x.urdf"}, "controller": {"lambda": [1, 2]}})
    ctx = ControllerContext(n=3, control_period=1e-3, U_max=np.full(3, 40.0))
    with pytest.raises(va.ConfigError, match="controller.lambda") as info:
        build_controller(cfg, ctx)
    assert "list of 3 values" in str(info.value)


def test_unknown_gain_has_did_you_mean():
    class Section:
        type = "asmc"
        model_extra = {"thetta": 1.0}

    with pytest.raises(va.ConfigError, match="did you mean 'theta'"):
        params_for(Section())


@pytest.mark.parametrize("basis, terms", [("legendre", 4), ("chebyshev", 4), ("fourier", 2)])
def test_bases_drive_the_scara(scara_config, basis, terms):
    """Every orthogonal basis behind the estimator interface tracks the SCARA."""
    cfg = va.load_config(
        scara_config,
        [f"controller.basis={basis}", f"controller.terms={terms}", "simulation.duration=6"],
    )
    m = va.simulate(cfg).metrics
    assert max(m["rms_error_steady"]) < 5e-4 and max(m["max_abs_voltage"]) <= 40
