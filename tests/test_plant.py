"""Plants: energy balance of the coupled SCARA + DC-motor plant, eqs. (1)-(3), link-side
joint friction, and the closed-form double integrator.

Energy balance of eqs. (1)-(3). Multiply eq. (3), L Ia_dot = U - R Ia - Km/r q_dot - d,
by Ia and the motor-side eq. (1)+(2), (D + Jm/r^2) q_ddot + C q_dot + G
= Km/r Ia - Bm/r^2 q_dot, by q_dot; add them and use q_dot^T (D_dot - 2C) q_dot = 0:

    sum((U - d) Ia) = sum(R Ia^2) + sum(Bm/r^2 q_dot^2) + dE/dt,
    E = 1/2 q_dot^T (D + Jm/r^2) q_dot + V(q) + sum(1/2 L Ia^2),  V = -m3 g q3 + const.

The test integrates the plant with RK4 and checks the integrated form
E(T) - E(0) = int_0^T [input power - losses] dt. E is computed here from an
analytic D(q) (planar two-link arm + quill, inertias read from the URDF), not
from Pinocchio.

Friction. The power balance with link-side viscous b_v and Coulomb tau_c friction is
dE/dt = (U - d) . Ia - R |Ia|^2 - (Bm/r^2 + b_v) |q_dot|^2 - tau_c sgn(q_dot) . q_dot.
One SCARA joint (joint1, the others locked at 0) with U = 0, no gravity on a vertical
axis: x = [q, q_dot, Ia] is linear while q_dot > 0,
J q_ddot = Km/r Ia - (Bm/r^2 + b_v) q_dot - tau_c, L Ia_dot = -R Ia - Km/r q_dot,
J = alpha + 2 beta + Jm/r^2: solved in closed form by the matrix exponential.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from scipy.linalg import expm

import voltage_asmc as va
from scara_model import analytic_D, coefficients, urdf_params
from voltage_asmc.config import MotorsConfig
from voltage_asmc.model.integrators import RK4, SemiLinearRK4, rk4_step
from voltage_asmc.model.motor import Motors
from voltage_asmc.model.plant import DoubleIntegrator, ElectricRobot
from voltage_asmc.model.robot import Robot
from voltage_asmc.signals.disturbance import NoDisturbance, make_disturbance

G0 = 9.81
N = 3
# Section V of the paper, the same motor on every joint
PAPER_MOTOR = dict(R=1.26, L=0.001, Km=0.26, Jm=2e-4, Bm=1e-3, r=0.01, U_max=40.0)

# prescribed smooth inputs (U(0) = 0, so Ia stays smooth from Ia(0) = 0)
U_AMP = np.array([3.0, -2.0, 4.0])  # [V]
U_W = np.array([5.0, 7.0, 11.0])  # [rad/s]
D_AMP = np.array([0.5, 0.3, -0.4])  # [V]
D_PHASE = np.array([0.0, 1.0, 2.0])  # [rad]


def U_of(t):
    return U_AMP * np.sin(U_W * t)


def d_of(t):
    return D_AMP * np.sin(3.0 * t + D_PHASE)


def paper_motors(n: int = N) -> Motors:
    return Motors(**{k: np.full(n, v) for k, v in PAPER_MOTOR.items()})


@pytest.fixture(scope="module")
def robot(scara_urdf) -> Robot:
    return Robot(scara_urdf)


@pytest.fixture(scope="module")
def plant(robot) -> ElectricRobot:
    return ElectricRobot(robot, paper_motors())


@pytest.fixture(scope="module")
def scara_params(scara_urdf) -> dict[str, float]:
    """Masses, COM offsets, izz and lengths of the SCARA's links, read from its URDF."""
    return urdf_params(scara_urdf)


@pytest.fixture(scope="module")
def D_of(scara_params):
    """Analytic SCARA D(q) (tests/scara_model.py) from the URDF's own inertials."""
    p = scara_params

    def D(q):
        return analytic_D(p, q)

    D.m3, D.beta = p["m3"], coefficients(p)[1]
    return D


def stored_energy(D_of, x) -> float:
    """E = 1/2 q_dot^T (D + Jm/r^2) q_dot - m3 g q3 + sum 1/2 L Ia^2 (independent of src)."""
    p = PAPER_MOTOR
    q, v, Ia = x[:N], x[N : 2 * N], x[2 * N :]
    M = D_of(q) + np.eye(N) * p["Jm"] / p["r"] ** 2
    return 0.5 * v @ M @ v - D_of.m3 * G0 * q[2] + 0.5 * p["L"] * np.sum(Ia**2)


@pytest.fixture(scope="module")
def trajectory(plant):
    """RK4 at h = 1e-4 s over 0.5 s from rest under U(t), d(t); states on the grid."""
    h, steps = 1e-4, 5000
    x = plant.initial_state([0.2, -0.4, 0.1], [0.0, 0.0, 0.0])

    def f(t, x):
        return plant.derivative(t, x, U_of(t), d_of(t))

    xs = np.empty((steps + 1, x.size))
    xs[0] = x
    for k in range(steps):
        xs[k + 1] = x = rk4_step(f, k * h, x, h)
    return h, np.arange(steps + 1) * h, xs


def _powers(ts, xs):
    p = PAPER_MOTOR
    v, Ia = xs[:, N : 2 * N], xs[:, 2 * N :]
    P_in = np.sum((U_of(ts[:, None]) - d_of(ts[:, None])) * Ia, axis=1)
    P_R = np.sum(p["R"] * Ia**2, axis=1)
    P_B = np.sum(p["Bm"] / p["r"] ** 2 * v**2, axis=1)
    return P_in, P_R, P_B


def _trapezoid(y, h):
    return h * (np.sum(y) - 0.5 * (y[0] + y[-1]))


def test_energy_balance(trajectory, D_of):
    """Integrated power balance of eqs. (1)-(3):
    E(T) - E(0) = int (U - d) Ia - R Ia^2 - Bm/r^2 q_dot^2 dt (trapezoid, and its Romberg
    extrapolation from the h and 2h grids)."""
    h, ts, xs = trajectory
    P_in, P_R, P_B = _powers(ts, xs)
    net = P_in - P_R - P_B
    dE = stored_energy(D_of, xs[-1]) - stored_energy(D_of, xs[0])
    W_h = _trapezoid(net, h)
    W_2h = _trapezoid(net[::2], 2 * h)
    W_romberg = (4 * W_h - W_2h) / 3
    # trapezoid error is O(h^2): ~2e-5 relative here; Romberg is O(h^4): ~2e-7
    np.testing.assert_allclose(W_h, dE, rtol=5e-5)
    np.testing.assert_allclose(W_romberg, dE, rtol=1e-6)
    # every term matters: leaving out friction or copper loss would break it by far more
    tol = 1e-6 * abs(dE)
    assert _trapezoid(P_B, h) > 1e3 * tol
    assert _trapezoid(P_R, h) > 1e3 * tol
    assert abs(dE) > 1e-3  # [J]: the arm really moved / stored energy


def test_energy_method_matches_independent(plant, trajectory, D_of):
    """ElectricRobot.energy (E of the balance above) equals the analytic E up to V's constant."""
    _, _, xs = trajectory
    ref = xs[0]
    for x in xs[:: len(xs) // 10]:
        np.testing.assert_allclose(
            plant.energy(x) - plant.energy(ref),
            stored_energy(D_of, x) - stored_energy(D_of, ref),
            rtol=1e-10,
            atol=1e-12,
        )


@pytest.mark.parametrize("seed", range(5))
def test_derivative_is_eqs_1_to_3(plant, D_of, seed):
    """x_dot of ElectricRobot written out: eq. (3) for Ia_dot, and
    (D + Jm/r^2) q_ddot + C q_dot + G = Km/r Ia - Bm/r^2 q_dot with the analytic D, G."""
    rng = np.random.default_rng(seed)
    q = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 1)])
    v = rng.uniform(-1, 1, N)
    Ia = rng.uniform(-3, 3, N)
    U, d = rng.uniform(-40, 40, N), rng.uniform(-2, 2, N)
    p = PAPER_MOTOR
    x_dot = plant.derivative(0.0, np.concatenate((q, v, Ia)), U, d)
    np.testing.assert_allclose(x_dot[:N], v, rtol=0, atol=0)
    Ia_dot = (U - p["R"] * Ia - p["Km"] / p["r"] * v - d) / p["L"]
    np.testing.assert_allclose(x_dot[2 * N :], Ia_dot, rtol=1e-12, atol=1e-9)
    # residual of the motor-side eq. (1)+(2) with analytic D, C q_dot, G
    Cqd = D_of.beta * np.sin(q[1]) * np.array([-(2 * v[0] * v[1] + v[1] ** 2), v[0] ** 2, 0.0])
    G = np.array([0.0, 0.0, -D_of.m3 * G0])
    M = D_of(q) + np.eye(N) * p["Jm"] / p["r"] ** 2
    tau = p["Km"] / p["r"] * Ia - p["Bm"] / p["r"] ** 2 * v
    np.testing.assert_allclose(M @ x_dot[N : 2 * N] + Cqd + G, tau, rtol=1e-10, atol=1e-9)


@pytest.fixture(scope="module")
def scara_setup(scara_config):
    return va.build(va.load_config(scara_config))


def test_electric_robot_derivative_into_matches_eqs_1_to_3(scara_setup):
    """x_dot = [q_dot, ABA(q, q_dot, Km/r Ia - Bm/r^2 q_dot), (U - R Ia - Km/r q_dot - d)/L]."""
    plant, mot = scara_setup.plant, scara_setup.motors
    q, v, ia = np.array([0.3, -0.4, 0.05]), np.array([0.2, -0.1, 0.03]), np.array([1.5, -2, 0.4])
    U, d = np.array([12.0, -8.0, 3.0]), np.array([2.0, 0.0, -1.0])
    tau = mot.Km / mot.r * ia - mot.Bm / mot.r**2 * v
    M = scara_setup.robot.inertia(q) + np.diag(mot.armature)  # the URDF model has no armature
    a = np.linalg.solve(M, tau - scara_setup.robot.nonlinear(q, v))
    expected = np.concatenate((v, a, (U - mot.R * ia - mot.Km / mot.r * v - d) / mot.L))
    out = np.empty(9)
    plant.derivative_into(0.0, np.concatenate((q, v, ia)), U, d, out)
    np.testing.assert_allclose(out, expected, rtol=1e-10)
    np.testing.assert_allclose(plant.derivative(0.0, np.concatenate((q, v, ia)), U, d), out)


def test_electric_robot_rejects_wrong_motor_count(robot):
    """One motor per joint (docs/errata.md#decision-shapes)."""
    with pytest.raises(ValueError, match="2 motors for 3 joints"):
        ElectricRobot(robot, paper_motors(2))


def test_electric_robot_keeps_robot_model_clean(robot, plant):
    """The armature Jm/r^2 goes into the plant's model copy, not into the robot's D(q)."""
    np.testing.assert_allclose(plant.model.armature, np.full(N, 2.0), rtol=1e-12)
    np.testing.assert_allclose(robot.model.armature, np.zeros(N), atol=0)


# ----------------------------------------------------------------- double integrator


@pytest.mark.parametrize(
    "q0, v0, U, d",
    [
        ([0.0], [0.0], [1.0], [0.0]),
        ([0.1, -0.2, 0.3], [1.0, 0.0, -2.0], [2.0, -1.0, 0.5], [0.5, 0.25, -1.0]),
    ],
)
def test_double_integrator_closed_form(q0, v0, U, d):
    """q_ddot = U - d: q(t) = q0 + v0 t + (U - d) t^2 / 2, q_dot(t) = v0 + (U - d) t.
    RK4 is exact on this polynomial solution (up to rounding)."""
    q0, v0, U, d = map(np.asarray, (q0, v0, U, d))
    n = q0.size
    plant = DoubleIntegrator(n)
    assert plant.state_size == 2 * n
    x = plant.initial_state(q0, v0)
    h, steps = 0.01, 150
    for k in range(steps):
        x = rk4_step(lambda t, x: plant.derivative(t, x, U, d), k * h, x, h)
    t = steps * h
    np.testing.assert_allclose(x[:n], q0 + v0 * t + (U - d) * t**2 / 2, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(x[n:], v0 + (U - d) * t, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(plant.acceleration(0.0, x, U, d), U - d, rtol=0, atol=0)


def test_initial_state_layout(plant):
    """x = [q, q_dot, Ia] for ElectricRobot (extra block 'Ia')."""
    x = plant.initial_state([1, 2, 3], [4, 5, 6], {"Ia": np.array([7, 8, 9])})
    np.testing.assert_array_equal(x, np.arange(1, 10, dtype=float))
    assert plant.state_size == 9


# ----------------------------------------------------------------- friction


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
def test_energy_balance_gains_the_friction_dissipation(b_v, tau_c, w, scara_config):
    """dE/dt along x_dot (central difference of E, step 1e-6) = the power balance."""
    over = {"plant.friction_viscous": b_v, "plant.friction_coulomb": tau_c}
    if w:
        over["plant.coulomb_smoothing"] = w
    plant = va.build(va.load_config(scara_config, over)).plant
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


@pytest.fixture(scope="module")
def one_joint(scara_urdf):
    """Joint1 of the SCARA alone (joint2, joint3 locked at 0), default motor, given friction."""

    def make(b_v: float, tau_c: float, w: float = 0.0) -> ElectricRobot:
        robot = Robot(scara_urdf, ["joint1"], {"joint2": 0.0, "joint3": 0.0})
        motors = Motors.from_config(MotorsConfig(), 1)
        return ElectricRobot(robot, motors, np.array([b_v]), np.array([tau_c]), w)

    return make


def closed_form(p: dict[str, float], b_v, tau_c, x0, t):
    """x(t) of the single joint while q_dot > 0 (matrix exponential of [A b; 0 0]);
    p: the SCARA's link parameters (scara_model.urdf_params)."""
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
def test_single_joint_with_friction_matches_the_closed_form(b_v, tau_c, one_joint, scara_params):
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
        ref = closed_form(scara_params, b_v, tau_c, x0, t)
        moving = ref[:, 1] > 0.05  # before the stop, where sign(q_dot) = 1
        assert moving.sum() > 20
        scale = np.abs(ref[moving]).max(axis=0)
        errors.append((np.abs(xs[moving] - ref[moving]) / scale).max())
    assert errors[0] <= 1e-5
    assert 12.0 <= errors[0] / errors[1] <= 20.0  # fourth order: 2^4 = 16


@pytest.mark.slow
def test_coulomb_exact_sign_stops_the_joint_at_the_closed_form_time_and_holds_it(
    one_joint, scara_params
):
    """Exact sign: q_dot reaches 0 when the closed form does, then stays within one step's
    Coulomb impulse tau_c h / J of zero (the sign switches every step: stick)."""
    tau_c = 6.0
    plant = one_joint(0.0, tau_c)
    x0 = np.array([0.0, 0.3, 0.0])
    h = 1e-4
    _, xs = integrate(plant, x0, h, 4000, 1)
    t = np.arange(len(xs)) * h
    ref = closed_form(scara_params, 0.0, tau_c, x0, t)
    stop_ref = t[np.argmax(ref[:, 1] <= 0)]
    stop_sim = t[np.argmax(xs[:, 1] <= 0)]
    assert abs(stop_sim - stop_ref) <= h
    J = pin.crba(plant.model, plant.data, np.zeros(1))[0, 0]
    after = t > stop_ref + 50 * h
    assert np.abs(xs[after, 1]).max() <= 2 * tau_c * h / J
    # and the position stays where the closed form stopped
    q_stop = np.interp(stop_ref, t, ref[:, 0])
    assert np.abs(xs[after, 0] - q_stop).max() <= 1e-6


def test_default_plant_keeps_the_fused_stepper_and_its_matrices(scara_config):
    plant = va.build(va.load_config(scara_config)).plant
    assert plant.coulomb is None
    np.testing.assert_array_equal(plant._b, plant.motors.joint_damping)
    dist = make_disturbance(NoDisturbance(type="none"), 3)
    assert isinstance(plant.rk4_stepper(np.zeros(9), 5e-4, dist), SemiLinearRK4)
