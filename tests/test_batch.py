"""The batch loop (sim/batch.py): B closed loops advanced together, each equal to its
own serial run; a diverging or failing run stopped and reported while the others
finish; a controller without a batch form run once per run; runs grouped by plant
model; a run's numbers independent of the batch it is in.

Every run is a 1 s SCARA run (configs/scara.yaml shortened, the pulse at 0.3 s).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import voltage_asmc as va
from voltage_asmc.config.fields import PerJointNonNegative
from voltage_asmc.controllers import REGISTRY, Controller, ControllerParams, Reference
from voltage_asmc.errors import SimulationError
from voltage_asmc.model import batch_aba
from voltage_asmc.model.batch_aba import BatchABA, joint_model
from voltage_asmc.sim import build
from voltage_asmc.sim.batch import batchable, grid_key, run_batch
from voltage_asmc.sim.run import run_setup
from voltage_asmc.studies.engine import cached_robot

SHORT = ["simulation.duration=1.0", "disturbance.start=0.3", "disturbance.width=0.3"]

#: every controller and option the batch loop runs: id -> overrides of configs/scara.yaml
CASES = {
    "asmc": [],
    "asmc gains per joint": ["controller.lambda=[8, 10, 12]", "controller.theta=[500, 750, 900]"],
    "asmc chebyshev sat": [
        "controller.basis=chebyshev",
        "controller.switching=sat",
        "controller.phi=0.05",
    ],
    "asmc fourier tanh omega0": [
        "controller.basis=fourier",
        "controller.terms=3",
        "controller.switching=tanh",
        "controller.phi=0.02",
        "controller.omega0=0.5",
    ],
    "smc": ["controller={type: smc}"],
    "smc sat": ["controller={type: smc, switching: sat, phi: 0.1, gamma: [8, 10, 12]}"],
    "dsmc measured": ["controller={type: dsmc}"],
    "dsmc filtered tanh": [
        "controller={type: dsmc, acceleration: filtered, switching: tanh, phi: 1.0}"
    ],
    "dsmc anti-windup": ["controller={type: dsmc, anti_windup: true, L: 400}"],
    "mass and inertia scale": ["plant.mass_scale=[1.2, 0.8, 1.1]", "plant.inertia_scale=0.9"],
    "viscous friction": ["plant.friction_viscous=[0.5, 0.2, 0.1]"],
    "payload": ["plant.payload={link: link3, mass: 2.0, time: 0.5}"],
    "motors": ["motors.R=1.5", "motors.Km=[0.25, 0.26, 0.27]", "motors.U_max=[30, 40, 35]"],
    "step disturbance": ["disturbance={type: step, amplitude: [1.5, -1, 0.5], start: 0.2}"],
    "sine disturbance": ["disturbance={type: sine, amplitude: 1.0, frequency: 3.0}"],
    "no disturbance": ["disturbance={type: none}"],
    "reference": ["trajectory.amplitude=[0.4, 0.5, 0.3]"],
    "initial state": ["initial.q=[0.1, -0.05, 0.02]", "initial.q_dot=0.1", "initial.Ia=0.5"],
}


def config(*overrides: str, scara_config=None):
    return va.load_config(scara_config, [*SHORT, *overrides])


@pytest.fixture(scope="module")
def configs(scara_config):
    return {name: va.load_config(scara_config, [*SHORT, *o]) for name, o in CASES.items()}


def setup_of(cfg):
    return build(cfg, robot=cached_robot(cfg))


def serial_run(cfg):
    s = setup_of(cfg)
    s.controller.reset()
    return run_setup(s)


@pytest.fixture(scope="module")
def mixed(configs):
    """Every case in one batch, and each case alone on the serial loop."""
    runs = run_batch([setup_of(c) for c in configs.values()])
    return dict(zip(configs, runs, strict=True)), {n: serial_run(c) for n, c in configs.items()}


@pytest.mark.parametrize("name", CASES)
def test_each_run_of_a_batch_equals_its_serial_run(mixed, name):
    batch, serial = mixed
    run, (t, signals, steps) = batch[name], serial[name]
    assert run.error is None and run.steps == steps
    np.testing.assert_array_equal(run.t, t)
    assert list(run.signals) == list(signals)  # the serial log's names, in its order
    assert np.abs(run.signals["q"] - signals["q"]).max() <= 1e-12
    for key, value in signals.items():
        assert run.signals[key].shape == value.shape, key
        np.testing.assert_allclose(run.signals[key], value, rtol=1e-9, atol=1e-9, err_msg=key)


def test_every_case_is_batchable_and_shares_one_grid(configs):
    setups = [setup_of(c) for c in configs.values()]
    assert all(batchable(s) for s in setups)
    assert len({grid_key(s) for s in setups}) == 1


def test_a_runs_numbers_do_not_depend_on_its_batch(configs, mixed):
    """Alone (a batch of one) or among 17 others: the same numbers, bit for bit."""
    for name in ("asmc fourier tanh omega0", "dsmc measured", "payload"):
        alone = run_batch([setup_of(configs[name])])[0]
        for key, value in mixed[0][name].signals.items():
            np.testing.assert_array_equal(alone.signals[key], value, err_msg=f"{name}: {key}")


def test_a_diverging_run_is_stopped_and_reported_while_the_others_finish(scara_config):
    cfgs = [
        config(scara_config=scara_config),
        config("motors.L=0.0002", "simulation.max_speed=50", scara_config=scara_config),
        config("controller.lambda=7", scara_config=scara_config),
    ]
    runs = run_batch([setup_of(c) for c in cfgs])
    with pytest.raises(SimulationError) as serial_error:
        serial_run(cfgs[1])
    bad = runs[1]
    assert isinstance(bad.error, SimulationError) and bad.signals is None
    assert str(bad.error) == str(serial_error.value)  # the serial loop's message
    assert (bad.error.time, bad.error.joint) == (serial_error.value.time, serial_error.value.joint)
    for i in (0, 2):
        t, signals, _ = serial_run(cfgs[i])
        assert runs[i].error is None
        assert np.abs(runs[i].signals["q"] - signals["q"]).max() <= 1e-12


class PDParams(ControllerParams):
    kp: PerJointNonNegative = 300.0  # [V/rad]
    kd: PerJointNonNegative = 10.0  # [V s/rad]


class PD(Controller):
    """A controller without a batch form: U = Kp e + Kd e_dot [V]."""

    name = "test_pd"
    Params = PDParams
    logged = {"e": "{q}"}

    def __init__(self, params, ctx):
        super().__init__(params, ctx)
        self.kp, self.kd = self.gain("kp"), self.gain("kd")
        self._e = np.zeros(self.n)

    def reset(self) -> None:
        self._e[:] = 0.0

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        self._e[:] = ref.q - q
        return self.kp * self._e + self.kd * (ref.q_dot - q_dot)

    def log_values(self):
        return {"e": self._e}


class Broken(PD):
    """Returns one voltage too few from t = 0.2 s on."""

    name = "test_broken"

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        U = super().compute(t, q, q_dot, ref, q_ddot)
        return U if t < 0.2 else U[:-1]


@pytest.fixture
def custom(monkeypatch):
    monkeypatch.setitem(REGISTRY, "test_pd", PD)
    monkeypatch.setitem(REGISTRY, "test_broken", Broken)


def test_a_controller_without_a_batch_form_runs_once_per_run(custom, scara_config):
    cfgs = [
        config("controller={type: test_pd, kp: 200}", scara_config=scara_config),
        config(scara_config=scara_config),
        config("controller={type: test_pd}", scara_config=scara_config),
        config("controller={type: test_broken}", scara_config=scara_config),
    ]
    assert PD(PDParams(), setup_of(cfgs[0]).controller.ctx).batch_key() is None
    runs = run_batch([setup_of(c) for c in cfgs])
    for i in (0, 1, 2):
        t, signals, _ = serial_run(cfgs[i])
        assert runs[i].error is None and list(runs[i].signals) == list(signals)
        assert np.abs(runs[i].signals["q"] - signals["q"]).max() <= 1e-12
        np.testing.assert_allclose(runs[i].signals["U"], signals["U"], rtol=1e-9, atol=1e-9)
    assert "e" in runs[0].signals and runs[0].signals["e"].shape == (1001, 3)
    with pytest.raises(SimulationError) as serial_error:
        serial_run(cfgs[3])
    assert str(runs[3].error) == str(serial_error.value)  # returned shape (2,), expected (3,)


def test_aba_of_a_batch_is_each_runs_own_bit_for_bit(scara_config, monkeypatch):
    """Runs of one model share an abaInParallel call, the others are the branches of one
    joint model; either way a run's q_ddot is, bit for bit, pin.aba of its own model."""
    monkeypatch.setattr(batch_aba, "JOINT_MAX", 2)
    overrides = [["plant.mass_scale=1.2"], [], [], ["motors.Jm=0.0003"], ["plant.mass_scale=0.9"]]
    overrides += [["plant.inertia_scale=[1, 1.2, 1]"]]
    setups = [setup_of(config(*o, scara_config=scara_config)) for o in overrides]
    aba = BatchABA([s.plant.model for s in setups])
    assert aba.groups == [(0, 1, "joint"), (1, 3, "pool"), (3, 5, "joint"), (5, 6, "joint")]
    rng = np.random.default_rng(2)
    q, v, tau = (rng.normal(0, 0.5, (6, 3)) for _ in range(3))
    a = np.zeros((6, 3))
    aba.solver(q, v, tau, a)()
    for b, s in enumerate(setups):
        alone = pin.aba(s.plant.model, s.plant.data, q[b], v[b], tau[b], pin.Convention.WORLD)
        np.testing.assert_array_equal(a[b], alone)
    joint = joint_model([s.plant.model for s in setups[3:5]])
    assert joint.nv == 6 and joint.names[4] == "run1:joint1"
    for s, run in zip(setups, run_batch(setups), strict=True):
        t, signals, _ = serial_run(s.config)
        assert np.abs(run.signals["q"] - signals["q"]).max() <= 1e-12


def test_metrics_only_logs_what_the_metrics_need(configs):
    run = run_batch([setup_of(configs["asmc"]), setup_of(configs["smc"])], full=False)[0]
    assert sorted(run.signals) == ["U", "U_cmd", "q", "q_d"]


def test_setups_the_batch_loop_does_not_run_are_refused(scara_config):
    delayed = setup_of(config("simulation.input_delay=0.002", scara_config=scara_config))
    sensed = setup_of(config("sensors={noise_std: 1e-4}", scara_config=scara_config))
    coulomb = setup_of(config("plant.friction_coulomb=0.1", scara_config=scara_config))
    assert not any(batchable(s) for s in (delayed, sensed, coulomb))
    with pytest.raises(ValueError, match="batchable"):
        run_batch([setup_of(config(scara_config=scara_config)), delayed])
    longer = setup_of(config("simulation.duration=1.5", scara_config=scara_config))
    with pytest.raises(ValueError, match="time grid"):
        run_batch([setup_of(config(scara_config=scara_config)), longer])


@pytest.mark.parametrize(
    ("name", "exact"),
    [("asmc fourier tanh omega0", False), ("smc sat", True), ("dsmc filtered tanh", True)],
)
def test_a_stacked_controller_is_its_controllers_side_by_side(configs, name, exact):
    """One law: the stacked controller's row b is controller b's own compute (gains,
    omega0 and phi differ per run), bit for bit but for the ASMC's estimate Y_hat,
    which one run forms as a BLAS product and a batch elementwise (round-off)."""
    other = va.load_config(configs[name].source, [*SHORT, *CASES[name], "controller.phi=0.5"])
    cfgs = (configs[name], other, configs[name])
    singles = [setup_of(c).controller for c in cfgs]
    batch = type(singles[0]).stack([setup_of(c).controller for c in cfgs])
    same = (
        np.testing.assert_array_equal
        if exact
        else lambda a, b: np.testing.assert_allclose(a, b, rtol=1e-14, atol=1e-15)
    )
    rng = np.random.default_rng(0)
    for c in (*singles, batch):
        c.reset()
    for k in range(50):
        t = 0.013 * k
        q, v, acc = (rng.normal(0, 0.1, (3, 3)) for _ in range(3))
        ref = Reference(*rng.normal(0, 0.1, (4, 3, 3)))
        U = batch.compute(t, q, v, ref, acc)
        for b, c in enumerate(singles):
            rb = Reference(ref.q[b], ref.q_dot[b], ref.q_ddot[b], ref.q_dddot[b])
            same(U[b], c.compute(t, q[b], v[b], rb, acc[b]))
            for key, value in c.log_values().items():
                same(batch.log_values()[key][..., b, :], value)
