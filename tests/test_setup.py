"""build (sim/setup.py): a config becomes a Setup; limits are checked before a run."""

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.model.plant import ElectricRobot
from voltage_asmc.sim import Setup, build


def test_build_makes_the_setup_in_data_flow_order(scara_config):
    setup = build(va.load_config(scara_config))
    assert isinstance(setup, Setup) and isinstance(setup.plant, ElectricRobot)
    assert setup.robot.names == ["joint1", "joint2", "joint3"]
    assert setup.controller.name == "asmc"
    np.testing.assert_array_equal(setup.motors.U_max, [40.0] * 3)
    # x0 = [q0, q_dot0, Ia0] of Section V
    np.testing.assert_array_equal(setup.x0[:3], [0.04, 0.05, 0.06])
    np.testing.assert_array_equal(setup.x0[3:], 0.0)
    assert setup.sensors is None and setup.events == []


def test_build_reuses_a_loaded_robot(scara_config):
    cfg = va.load_config(scara_config)
    robot = build(cfg).robot
    assert build(cfg, robot=robot).robot is robot


def test_a_payload_is_a_plant_event(scara_config):
    cfg = va.load_config(
        scara_config, {"plant.payload": {"link": "link3", "mass": 0.5, "time": 2.0}}
    )
    (event,) = build(cfg).events
    assert event.time == 2.0


def test_reference_outside_joint_limits_is_a_config_error(scara_config):
    with pytest.raises(va.ConfigError, match="outside its URDF limits") as info:
        va.build(va.load_config(scara_config, ["trajectory.amplitude=2.0"]))
    assert info.value.field == "trajectory.amplitude"


def test_initial_q_outside_joint_limits_is_a_config_error(scara_config):
    with pytest.raises(va.ConfigError, match="initial q of joint 'joint3'") as info:
        va.build(va.load_config(scara_config, ["initial.q=[0.04, 0.05, 5.0]"]))
    assert info.value.field == "initial.q"
    assert str(scara_config.resolve()) in str(info.value)


def test_the_sim_package_exports_the_loop_api():
    import voltage_asmc.sim as sim

    loop_api = {"LoopOptions", "Progress", "Setup", "build", "run_loop", "simulate"}
    assert loop_api <= set(sim.__all__)
    assert all(hasattr(sim, name) for name in sim.__all__)


def test_the_old_simulator_module_name_still_imports():
    import importlib
    import sys

    sys.modules.pop("voltage_asmc.simulator", None)
    with pytest.warns(DeprecationWarning, match="voltage_asmc.simulator is deprecated"):
        old = importlib.import_module("voltage_asmc.simulator")
    for name in ("Setup", "build", "run_loop", "simulate"):
        assert getattr(old, name) is getattr(importlib.import_module("voltage_asmc.sim"), name)
