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
    then one Euler step of P_dot = theta s Psi (errata.md#erratum-eq-23), eps_dot = vartheta s (27),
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


def asmc_by_the_equations(calls, lam, eta, theta, vth, k, w, Ts):
    """U and the logged values of eqs. (9)-(29) over a sequence of (t, q, q_dot, ref),
    written plainly (Legendre zeta_0..zeta_3 of x = sin(w t)); states logged before
    their update, every estimate starting at zero."""
    n = len(lam)
    P, eps, rho = np.zeros((4, n)), np.zeros(n), np.zeros(n)
    out = []
    for t, q, q_dot, ref in calls:
        e, e_dot = ref.q - q, ref.q_dot - q_dot  # eq. (8)
        s = e_dot + lam * e  # eq. (9)
        x = np.sin(w * t)
        psi = np.array([1.0, x, (3 * x**2 - 1) / 2, (5 * x**3 - 3 * x) / 2])  # eq. (14)
        Y_hat = psi @ P  # eq. (16)
        U = ref.q_ddot + Y_hat + rho * np.sign(s) + lam * e_dot + eps + k * s  # eq. (12)
        out.append({"U": U, "s": s, "Y_hat": Y_hat, "P_hat": P.copy(), "eps_hat": eps.copy(),
                    "rho_hat": rho.copy()})  # fmt: skip
        P = P + Ts * theta * np.outer(psi, s)  # eq. (23) as corrected, errata.md#erratum-eq-23
        eps = eps + Ts * vth * s  # eq. (27)
        rho = rho + Ts * eta * np.abs(s)  # eq. (29)
    return out, (P, eps, rho)


def test_adaptive_laws_with_both_signs_of_s_on_different_joints():
    """Every law of eqs. (12)-(29) over four samples, per-joint gains, with s > 0 on joint 1,
    s < 0 on joint 2 and s = 0 on joint 3 at every sample: rho_hat grows by eta |s| on
    both signed joints (eq. 29), P_hat and eps_hat follow the sign of s (eq. 23 as corrected,
    eq. 27),
    d_hat = rho_hat sign(s) (eq. 18) and nothing moves where s = 0."""
    lam = np.array([10.0, 5.0, 2.0])
    eta, theta = np.array([0.5, 0.25, 0.75]), np.array([3.0, 7.0, 1.0])
    vth, k = np.array([2.0, 0.5, 4.0]), np.array([1.5, 2.5, 0.5])
    w, Ts = 0.4, 1e-3
    gains = {"lambda": lam, "eta": eta, "theta": theta, "vartheta": vth, "k": k}
    c = make(3, **{g: v.tolist() for g, v in gains.items()}, omega0=w, terms=3)
    ref = Reference(np.array([0.15, -0.1, 0.2]), np.array([0.2, 0.1, -0.3]),
                    np.array([1.0, -2.0, 0.5]), np.zeros(3))  # fmt: skip
    calls = []
    for j, t in enumerate([1.3, 1.301, 1.302, 1.303]):
        # e = [0.05 + j/100, -0.1 - j/100, 0], e_dot = [-0.1, 0.1, 0]: s = [+, -, 0]
        q = ref.q - np.array([0.05 + 0.01 * j, -0.1 - 0.01 * j, 0.0])
        q_dot = ref.q_dot - np.array([-0.1, 0.1, 0.0])
        calls.append((t, q, q_dot, ref))
    want, (P, eps, rho) = asmc_by_the_equations(calls, lam, eta, theta, vth, k, w, Ts)
    for (t, q, q_dot, r), expected in zip(calls, want, strict=True):
        U = c.compute(t, q, q_dot, r)
        s = expected["s"]
        assert s[0] > 0 and s[1] < 0 and s[2] == 0
        np.testing.assert_allclose(U, expected["U"], rtol=1e-13, atol=1e-15)
        log = c.log_values()
        assert set(log) == set(c.logged)
        for name in ("s", "Y_hat", "P_hat", "eps_hat", "rho_hat"):
            np.testing.assert_allclose(log[name], expected[name], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(c.P_hat, P, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(c.eps_hat, eps, rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(c.rho_hat, rho, rtol=1e-13, atol=1e-15)
    assert rho[0] > 0 and rho[1] > 0 and eps[0] > 0 > eps[1]  # |s| vs s: rho grows on both
    assert not c.P_hat[:, 2].any() and c.eps_hat[2] == 0 and c.rho_hat[2] == 0


def test_the_switch_of_d_hat_is_the_boundary_layer_one():
    """d_hat = rho_hat sat(s / phi) with switching: sat (eq. 18 with a boundary layer):
    after one sample, U differs from the sign() law by rho_hat (sat(s / phi) - sign(s))."""
    ctx_gains = {"lambda": 10.0, "eta": 100.0, "theta": 0.0, "vartheta": 0.0, "k": 0.0}
    sign, sat = make(2, **ctx_gains), make(2, **ctx_gains, switching="sat", phi=2.0)
    ref = Reference(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2))
    q = np.array([-0.1, 0.05])  # s = lambda e = [1, -0.5]
    for c in (sign, sat):
        c.compute(0.0, q, np.zeros(2), ref)
    U_sign, U_sat = (c.compute(1e-3, q, np.zeros(2), ref) for c in (sign, sat))
    rho = 1e-3 * 100.0 * np.array([1.0, 0.5])
    np.testing.assert_allclose(sat.rho_hat, 2 * rho, rtol=1e-14)
    np.testing.assert_allclose(U_sat - U_sign, rho * (np.array([0.5, -0.25]) - [1, -1]),
                               rtol=1e-12)  # fmt: skip


@pytest.mark.parametrize("basis", ["legendre", "chebyshev", "fourier"])
def test_compute_allocates_nothing_but_the_voltage_it_returns(basis):
    """The documented per-sample contract: e, e_dot, s, Psi, the log and the adaptive-law
    update live in the controller's own buffers; only U is new (here 40000 joints, so
    one more array of the joints' size would be plain)."""
    from allocation import peak_allocation

    n = 40_000
    c = make(n, basis=basis, terms=3)
    rng = np.random.default_rng(0)
    ref = Reference(*rng.normal(size=(4, n)))
    q, q_dot = rng.normal(size=(2, n))
    U = c.compute(0.1, q, q_dot, ref)
    assert peak_allocation(lambda: c.compute(0.1, q, q_dot, ref)) < 1.5 * U.nbytes


def test_a_basis_that_ignores_out_still_drives_the_estimator():
    """A user basis may return a new Psi instead of filling the buffer it is given: the
    controller then copies it, and the laws are the same as with the built-in basis."""

    class Fresh:
        def __init__(self, inner):
            self.inner, self.size = inner, inner.size

        def evaluate(self, t, out=None):
            return self.inner.evaluate(t)  # ignores out

    ref = Reference(np.array([0.1, -0.2]), np.array([0.3, 0.1]), np.zeros(2), np.zeros(2))
    own, fresh = make(2, terms=3), make(2, terms=3)
    fresh.basis = Fresh(fresh.basis)
    for k in range(3):
        t, q = 0.5 + k * 1e-3, np.array([0.05 * k, -0.1])
        np.testing.assert_array_equal(
            fresh.compute(t, q, np.zeros(2), ref), own.compute(t, q, np.zeros(2), ref)
        )
    np.testing.assert_array_equal(fresh.P_hat, own.P_hat)
    assert np.abs(own.P_hat).min() > 0
