"""Time-varying plant (payload event) and link-side joint friction of the ElectricRobot.

References:
* SCARA inertia matrix (tests/test_perturbation.py): a point mass m at the origin of
  link3 (the quill) is m3 -> m3 + m; at the end of link 2, r = (a2, 0, 0) in link2's
  frame, it adds m (a1^2 + a2^2) to alpha, m a1 a2 to beta and m a2^2 to delta and
  nothing to D33; a body of mass m and izz_p at (c, 0, 0) on link1 adds izz_p + m c^2 to
  alpha.
* Power balance of eqs. (1)-(3) with friction (D_dot - 2C skew): with
  E = 1/2 q_dot^T (D + Jm/r^2) q_dot + P(q) + 1/2 sum L Ia^2,
  dE/dt = (U - d) . Ia - R |Ia|^2 - (Bm/r^2 + b_v) |q_dot|^2 - tau_c sgn(q_dot) . q_dot.
* One SCARA joint (joint1, the others locked at 0) with U = 0, no gravity on a vertical
  axis: x = [q, q_dot, Ia] is linear while q_dot > 0,
  J q_ddot = Km/r Ia - (Bm/r^2 + b_v) q_dot - tau_c, L Ia_dot = -R Ia - Km/r q_dot,
  J = alpha + 2 beta + Jm/r^2: solved in closed form by the matrix exponential.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
from scipy.linalg import expm

import voltage_asmc as va
from scara_model import analytic_D, urdf_params
from voltage_asmc.config import MotorsConfig
from voltage_asmc.errors import ConfigError
from voltage_asmc.model.integrators import RK4, SemiLinearRK4
from voltage_asmc.model.motor import Motors
from voltage_asmc.model.plant import ElectricRobot
from voltage_asmc.model.robot import Robot
from voltage_asmc.signals.disturbance import NoDisturbance, make_disturbance

ROOT = Path(__file__).resolve().parents[1]
SCARA = ROOT / "configs" / "scara.yaml"
ARMATURE = np.full(3, 0.0002 / 0.01**2)


def added_D(p, link, m, r, izz, q):
    """D(q) increment of a body (mass m, izz about its COM) at (r, 0, 0) of a SCARA link."""
    dD = np.zeros((3, 3))
    if link == "link1":
        dD[0, 0] = izz + m * r**2
        return dD
    if link == "link3":  # the quill's origin is at the end of link 2, r = a2
        r = p["a2"]
        dD[2, 2] = m
    a1, c = p["a1"], np.cos(q[1])
    dD[0, 0] = izz + m * (a1**2 + r**2 + 2 * a1 * r * c)
    dD[0, 1] = dD[1, 0] = izz + m * (r**2 + a1 * r * c)
    dD[1, 1] = izz + m * r**2
    return dD


CASES = [
    ("link3", 2.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),  # the README's payload
    ("link3", 0.7, [0.0, 0.0, 0.0], [1e-3, 1e-3, 4e-3]),
    ("link2", 1.5, [0.27, 0.0, 0.0], [0.0, 0.0, 0.0]),
    ("link2", 3.0, [0.1, 0.0, 0.0], [0.0, 0.0, 0.02]),
    ("link1", 5.0, [0.2, 0.0, 0.0], [0.0, 0.0, 0.05]),
]


@pytest.mark.parametrize(("link", "mass", "com", "inertia"), CASES)
def test_payload_D_is_the_analytic_scara_with_the_added_body(link, mass, com, inertia):
    payload = {"link": link, "mass": mass, "time": 1.0, "com": com, "inertia": inertia}
    setup = va.build(va.load_config(SCARA, {"plant.payload": payload}))
    model = setup.plant.model
    p = urdf_params()
    (event,) = setup.events
    assert event.time == 1.0
    rng = np.random.default_rng(2)
    for _ in range(4):
        q = np.array([rng.uniform(-2.6, 2.6), rng.uniform(-2.6, 2.6), rng.uniform(-0.2, 1.4)])
        nominal = analytic_D(p, q) + np.diag(ARMATURE)
        np.testing.assert_allclose(pin.crba(model, model.createData(), q), nominal, rtol=1e-12)
        event.apply()
        after = nominal + added_D(p, link, mass, com[0], inertia[2], q)
        np.testing.assert_allclose(pin.crba(model, model.createData(), q), after, rtol=1e-12)
        event.undo()
        np.testing.assert_allclose(pin.crba(model, model.createData(), q), nominal, rtol=1e-12)
    # the controller's side (the robot description) never changes
    np.testing.assert_allclose(setup.robot.inertia(q), analytic_D(p, q), rtol=1e-12)


def test_payload_on_the_quill_adds_its_weight_to_joint3_gravity():
    """G3 = -(m3 + m) g (axis (0, 0, -1): gravity pulls q3 positive, G = dP/dq3 < 0)."""
    setup = va.build(va.load_config(SCARA, {"plant.payload": {"link": "link3", "mass": 2.0}}))
    model = setup.plant.model
    q = np.array([0.3, -0.4, 0.5])
    g = np.linalg.norm(model.gravity.linear)
    G0 = pin.computeGeneralizedGravity(model, model.createData(), q)
    setup.events[0].apply()
    G1 = pin.computeGeneralizedGravity(model, model.createData(), q)
    np.testing.assert_allclose(G1 - G0, [0.0, 0.0, -2.0 * g], atol=1e-12)


def test_payload_event_switches_the_plant_at_the_first_sample_at_or_after_its_time():
    short = {"simulation.duration": 0.4}
    nominal = va.simulate(va.load_config(SCARA, short))
    over = {**short, "plant.payload": {"link": "link3", "mass": 2.0, "time": 0.2005}}
    setup = va.build(va.load_config(SCARA, over))
    loaded = va.simulate(setup)
    k = 201  # first t_k >= 0.2005 s: the plant integrates [t_201, t_202) with the payload
    np.testing.assert_array_equal(loaded["q"][: k + 1], nominal["q"][: k + 1])
    assert np.abs(loaded["q"][k + 1 :, 2] - nominal["q"][k + 1 :, 2]).max() > 1e-6
    # a second run of the same setup starts on the nominal plant again: the same run
    np.testing.assert_array_equal(va.simulate(setup)["q"], loaded["q"])


@pytest.mark.parametrize(
    ("payload", "match"),
    [
        ({"link": "link4", "mass": 1.0}, "unknown link 'link4'; did you mean"),
        ({"link": "base_link", "mass": 1.0}, "fixed to the base"),
    ],
)
def test_bad_payload_link_names_the_field(payload, match):
    with pytest.raises(ConfigError, match=match) as info:
        va.build(va.load_config(SCARA, {"plant.payload": payload}))
    assert info.value.field == "plant.payload.link"
    with pytest.raises(ConfigError, match="plant.payload"):
        va.load_config(SCARA, {"plant.payload": {"link": "link3", "mass": -1.0}})


@pytest.mark.parametrize(
    ("inertia", "field"),
    [
        ([1.0, -1.0, 1.0], "plant.payload.inertia"),
        ([0.1, 2.0, 0.0, 0.1, 0.0, 0.1], "plant.payload.inertia"),
    ],
)
def test_payload_inertia_must_be_positive_semidefinite(inertia, field):
    payload = {"link": "link3", "mass": 1.0, "inertia": inertia}
    with pytest.raises(ConfigError, match="positive semi-definite") as info:
        va.build(va.load_config(SCARA, {"plant.payload": payload}))
    assert info.value.field == field


# ----------------------------------------------------------------------- friction


def power(plant: ElectricRobot, x, U, d, b_v, tau_c, w):
    n = plant.n
    v, Ia = x[n : 2 * n], x[2 * n :]
    sgn = np.tanh(v / w) if w > 0 else np.sign(v)
    damping = plant.motors.joint_damping + b_v
    return float((U - d) @ Ia - plant.motors.R @ Ia**2 - damping @ v**2 - tau_c * sgn @ v)


@pytest.mark.parametrize(
    ("b_v", "tau_c", "w"),  # [N m s/rad], [N m], [rad/s]
    [(0.0, 0.0, 0.0), (0.8, 0.0, 0.0), (0.0, 3.0, 0.0), (0.5, 2.0, 0.05), (0.3, 1.5, 0.0)],
)
def test_energy_balance_gains_the_friction_dissipation(b_v, tau_c, w):
    """dE/dt along x_dot (central difference of E, step 1e-6) = the power balance."""
    over = {"plant.friction_viscous": b_v, "plant.friction_coulomb": tau_c}
    if w:
        over["plant.coulomb_smoothing"] = w
    plant = va.build(va.load_config(SCARA, over)).plant
    rng = np.random.default_rng(9)
    for _ in range(5):
        x = np.concatenate(
            [rng.uniform([-2, -2, 0], [2, 2, 1]), rng.uniform(-1.5, 1.5, 3), rng.uniform(-3, 3, 3)]
        )
        U, d = rng.uniform(-20, 20, 3), rng.uniform(-2, 2, 3)
        f = plant.derivative(0.0, x, U, d)
        eps = 1e-6
        dE = (plant.energy(x + eps * f) - plant.energy(x - eps * f)) / (2 * eps)
        P = power(plant, x, U, d, b_v, tau_c, w)
        np.testing.assert_allclose(dE, P, rtol=1e-7, atol=1e-7)
        if b_v or tau_c:  # the friction term is really there
            P0 = power(plant, x, U, d, 0.0, 0.0, w)
            assert abs(P - P0) > 1e-3


def one_joint(b_v: float, tau_c: float, w: float = 0.0):
    urdf = ROOT / "urdf" / "scara.urdf"
    robot = Robot(urdf, ["joint1"], {"joint2": 0.0, "joint3": 0.0})
    motors = Motors.from_config(MotorsConfig(), 1)
    return ElectricRobot(robot, motors, np.array([b_v]), np.array([tau_c]), w)


def closed_form(plant: ElectricRobot, b_v, tau_c, x0, t):
    """x(t) of the single joint while q_dot > 0 (matrix exponential of [A b; 0 0])."""
    p = urdf_params()
    J = analytic_D(p, np.zeros(3))[0, 0] + 0.0002 / 0.01**2  # q2 = 0: alpha + 2 beta
    kt, R, L = 0.26 / 0.01, 1.26, 0.001
    damping = 0.001 / 0.01**2 + b_v
    A = np.zeros((4, 4))
    A[0, 1] = 1.0
    A[1, 1], A[1, 2], A[1, 3] = -damping / J, kt / J, -tau_c / J
    A[2, 1], A[2, 2] = -kt / L, -R / L
    z0 = np.append(x0, 1.0)
    return np.array([(expm(A * s) @ z0)[:3] for s in t])


def integrate(plant, x0, h, steps, every):
    dist = make_disturbance(NoDisturbance(type="none"), 1)
    st = plant.rk4_stepper(np.array(x0, dtype=float), h, dist)
    st.set_input(np.zeros(1))
    out = [st.x.copy()]
    for k in range(steps // every):
        st.advance(k * every * h, every)
        out.append(st.x.copy())
    return st, np.array(out)


@pytest.mark.parametrize(("b_v", "tau_c"), [(0.0, 0.0), (2.0, 0.0), (0.0, 4.0), (1.0, 6.0)])
def test_single_joint_with_friction_matches_the_closed_form(b_v, tau_c):
    """Before the stop (q_dot > 0) the run is the closed form up to RK4's O(h^4) error:
    below 1e-5 of each signal's range at h = 0.1 ms, and 16x smaller at h / 2."""
    plant = one_joint(b_v, tau_c)
    x0 = np.array([0.1, 0.8, 0.0])
    errors = []
    for h, every in ((1e-4, 10), (5e-5, 20)):
        # the fused stepper with viscous friction in its matrices; generic RK4 with Coulomb
        st, xs = integrate(plant, x0, h, int(round(0.1 / h)), every)
        assert isinstance(st, RK4 if tau_c else SemiLinearRK4)
        t = np.arange(len(xs)) * h * every
        ref = closed_form(plant, b_v, tau_c, x0, t)
        moving = ref[:, 1] > 0.05  # before the stop, where sign(q_dot) = 1
        assert moving.sum() > 20
        scale = np.abs(ref[moving]).max(axis=0)
        errors.append((np.abs(xs[moving] - ref[moving]) / scale).max())
    assert errors[0] <= 1e-5
    assert 12.0 <= errors[0] / errors[1] <= 20.0  # fourth order: 2^4 = 16


def test_coulomb_exact_sign_stops_the_joint_at_the_closed_form_time_and_holds_it():
    """Exact sign: q_dot reaches 0 when the closed form does, then stays within one step's
    Coulomb impulse tau_c h / J of zero (the sign switches every step: stick)."""
    tau_c = 6.0
    plant = one_joint(0.0, tau_c)
    x0 = np.array([0.0, 0.3, 0.0])
    h = 1e-4
    _, xs = integrate(plant, x0, h, 4000, 1)
    t = np.arange(len(xs)) * h
    ref = closed_form(plant, 0.0, tau_c, x0, t)
    stop_ref = t[np.argmax(ref[:, 1] <= 0)]
    stop_sim = t[np.argmax(xs[:, 1] <= 0)]
    assert abs(stop_sim - stop_ref) <= h
    J = pin.crba(plant.model, plant.data, np.zeros(1))[0, 0]
    after = t > stop_ref + 50 * h
    assert np.abs(xs[after, 1]).max() <= 2 * tau_c * h / J
    # and the position stays where the closed form stopped
    q_stop = np.interp(stop_ref, t, ref[:, 0])
    assert np.abs(xs[after, 0] - q_stop).max() <= 1e-6


def test_default_plant_keeps_the_fused_stepper_and_its_matrices():
    plant = va.build(va.load_config(SCARA)).plant
    assert plant.coulomb is None
    np.testing.assert_array_equal(plant._b, plant.motors.joint_damping)
    dist = make_disturbance(NoDisturbance(type="none"), 3)
    assert isinstance(plant.rk4_stepper(np.zeros(9), 5e-4, dist), SemiLinearRK4)


def test_payload_on_a_frame_link_is_expressed_in_its_joint_frame():
    """tool0 sits at (0, 0, -0.15) of link3 (fixed joint, merged into link3's body): a
    payload at tool0's origin is the same spatial inertia as one at that point of link3."""
    inertia = [1e-3, 2e-3, 3e-3]
    models = []
    for link, com in (("tool0", [0.0, 0.0, 0.0]), ("link3", [0.0, 0.0, -0.15])):
        payload = {"link": link, "mass": 1.3, "com": com, "inertia": inertia}
        setup = va.build(va.load_config(SCARA, {"plant.payload": payload}))
        setup.events[0].apply()
        models.append(setup.plant.model.inertias[3])
    a, b = models
    np.testing.assert_allclose(a.matrix(), b.matrix(), rtol=1e-14, atol=1e-14)
    assert a.mass == pytest.approx(0.263 + 1.3, rel=1e-14)
    np.testing.assert_allclose(a.lever, [0, 0, -0.15 * 1.3 / (0.263 + 1.3)], atol=1e-14)
