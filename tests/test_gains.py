"""Gain resolution (controllers/gains.py): which gains a config's controllers run with."""

from pathlib import Path

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.config import parse_config
from voltage_asmc.controllers import REGISTRY, Controller, ControllerContext, ControllerParams
from voltage_asmc.controllers.gains import (
    build_controller,
    check_gains,
    controller_params,
    controller_type,
    gains_field,
    gains_for,
    resolved_gains,
    switch_controller,
    takes_block,
    with_controller,
)
from voltage_asmc.sim.load import config_from_dict

FILE = Path("/configs/robot.yaml")  # errors name it; nothing is read from it
CTX = ControllerContext(n=3, control_period=1e-3, U_max=np.full(3, 40.0))


def cfg_of(controller=None, controllers=None):
    data = {"robot": {"urdf": "robot.urdf"}}
    if controller is not None:
        data["controller"] = controller
    if controllers is not None:
        data["controllers"] = controllers
    return parse_config(data, FILE)


@pytest.mark.parametrize(
    "block, controllers, takes",
    [({"type": "smc"}, {"smc": {"gamma": 3}}, True),
     ({"type": "smc"}, {"smc": None}, True),
     ({}, {"asmc": {"k": 2}}, True),  # no type: the default controller
     ({"type": "smc"}, {"dsmc": {}}, False),
     ({"type": "smc", "gamma": 1}, {"smc": {"gamma": 3}}, False),
     ({"type": "smc"}, {}, False)],
)  # fmt: skip
def test_type_only_block_rule(block, controllers, takes):
    assert takes_block(block, controllers) is takes


@pytest.mark.parametrize(
    "controller, controllers, gamma, field",
    [
        ({"type": "smc"}, {"smc": {"gamma": 3}}, 3.0, "controllers.smc"),
        ({"type": "smc"}, {"dsmc": {"L": 2}}, 10.0, "controller"),  # the paper's value
        ({"type": "smc", "gamma": 5}, {"smc": {"gamma": 3}}, 5.0, "controller"),
    ],
)
def test_active_gains_follow_the_rule(controller, controllers, gamma, field):
    cfg = cfg_of(controller, controllers)
    assert controller_params(cfg).gamma == gamma
    assert gains_field(cfg) == field


@pytest.mark.parametrize(
    "controller, controllers, name, lam",
    [
        ({"type": "smc", "lambda": 7}, {"smc": {"lambda": 3}}, "smc", 3.0),  # controllers first
        ({"type": "smc", "lambda": 7}, {"dsmc": {}}, "smc", 7.0),  # then controller:
        ({"type": "asmc", "lambda": 7}, {"dsmc": {}}, "smc", 10.0),  # then the defaults
        ({"type": "asmc", "lambda": 7}, None, "asmc", 7.0),
    ],
)
def test_gains_for_precedence(controller, controllers, name, lam):
    assert gains_for(cfg_of(controller, controllers), name).lambda_ == lam


@pytest.mark.parametrize(
    "controller, controllers, field, words",
    [
        ({"type": "smc", "gama": 1}, None, "controller.gama", ["did you mean 'gamma'"]),
        ({"type": "smc", "eta": 1}, None, "controller.eta", ["controller={type: smc}"]),
        ({"type": "smc"}, {"smc": {"gamma": -1}}, "controllers.smc.gamma", ["greater than"]),
        (None, {"smc": {"type": "dsmc"}}, "controllers.smc.type", ["named by its controller"]),
        (None, {"pidd": {}}, "controllers.pidd", ["unknown controller 'pidd'"]),
        ({"type": "pid"}, None, "controller.type", ["unknown controller 'pid'"]),
    ],
)  # fmt: skip
def test_bad_gains_name_the_field_and_file(controller, controllers, field, words):
    with pytest.raises(va.ConfigError) as info:
        check_gains(cfg_of(controller, controllers))
    assert (info.value.field, info.value.file) == (field, FILE)
    assert all(w in str(info.value) for w in words), str(info.value)


def test_a_typo_gets_only_its_did_you_mean():
    """The hint about another controller's gains is for keys of another controller."""
    with pytest.raises(va.ConfigError) as info:
        check_gains(cfg_of({"type": "smc", "gama": 1}, None))
    assert "controller={type: smc}" not in str(info.value)


@pytest.mark.parametrize(
    "controller, controllers, name, field",
    [
        ({"lambda": [1, 2]}, None, "asmc", "controller.lambda"),
        (None, {"smc": {"gamma": [1, 2]}}, "smc", "controllers.smc.gamma"),
        ({"type": "smc"}, {"smc": {"gamma": [1, 2]}}, "smc", "controllers.smc.gamma"),
        ({"type": "smc", "gamma": [1, 2]}, None, "smc", "controller.gamma"),
    ],
)
def test_a_gain_that_does_not_fit_the_robot_names_its_field(controller, controllers, name, field):
    """The controller raises ValueError; the build names the block the value came from."""
    cfg = with_controller(cfg_of(controller, controllers), name)
    with pytest.raises(va.ConfigError, match="list of 3 values") as info:
        build_controller(cfg, CTX)
    assert (info.value.field, info.value.file) == (field, FILE)


class _Fussy(Controller):
    """Rejects a robot with more than ``most`` joints (a plain ValueError)."""

    name = "test_fussy"

    class Params(ControllerParams):
        most: int = 2

    def __init__(self, params, ctx):
        super().__init__(params, ctx)
        if ctx.n > params.most:
            raise ValueError(f"at most {params.most} joints, got {ctx.n}")

    def reset(self) -> None:
        pass

    def compute(self, t, q, q_dot, ref, q_ddot=None):
        return np.zeros(self.n)


def test_a_controllers_value_error_names_its_block(monkeypatch):
    monkeypatch.setitem(REGISTRY, "test_fussy", _Fussy)
    with pytest.raises(va.ConfigError, match="at most 2 joints") as info:
        build_controller(cfg_of({"type": "test_fussy"}), CTX)
    assert (info.value.field, info.value.file) == ("controller", FILE)
    cfg = cfg_of({"type": "test_fussy"}, {"test_fussy": {"most": 1}})
    with pytest.raises(va.ConfigError, match="at most 1 joints") as info:
        build_controller(cfg, CTX)
    assert info.value.field == "controllers.test_fussy"
    assert build_controller(cfg_of({"type": "test_fussy", "most": 3}), CTX).n == 3


@pytest.mark.parametrize("name", ["asmc", "smc", "dsmc"])
def test_with_controller_runs_the_gains_of_gains_for(name):
    cfg = cfg_of({"type": "asmc", "k": 3}, {"smc": {"gamma": 4}, "dsmc": None})
    other = with_controller(cfg, name)
    assert other.controller.type == name and other.source == FILE
    assert controller_params(other) == gains_for(cfg, name)
    assert resolved_gains(other)["controllers"] == resolved_gains(cfg)["controllers"]


def test_with_controller_validates_at_once():
    with pytest.raises(va.ConfigError) as info:
        with_controller(cfg_of(None, {"dsmc": {"acceleration": "exact"}}), "dsmc")
    assert info.value.field == "controllers.dsmc.acceleration"


def test_resolved_gains_are_complete():
    got = resolved_gains(cfg_of({"type": "smc"}, {"smc": {"gamma": 4}}))
    assert got["controller"] == {"type": "smc", "switching": "sign", "phi": 0.0,
                                 "lambda": 10.0, "gamma": 4.0}  # fmt: skip
    assert got["controllers"] == {"smc": {"switching": "sign", "phi": 0.0, "lambda": 10.0,
                                          "gamma": 4.0}}  # fmt: skip
    assert "controllers" not in resolved_gains(cfg_of())


@pytest.mark.parametrize(
    "data, name, block",
    [({"controller": {"type": "asmc", "k": 2}}, "smc", {"type": "smc"}),
     ({"controllers": {"smc": {"gamma": 4}}}, "smc", {"gamma": 4, "type": "smc"}),
     ({"controllers": {"smc": None}}, "smc", {"type": "smc"})],
)  # fmt: skip
def test_switch_controller_on_plain_data(data, name, block):
    out = switch_controller(data, name)
    assert out["controller"] == block and controller_type(out) == name
    assert controller_type(data) == data.get("controller", {}).get("type", "asmc")


def test_tune_ranges_are_checked_against_the_block_the_gains_come_from():
    tune = {"params": {"controller.phi": {"low": 0.0, "high": 1.0}}}
    base = {"robot": {"urdf": "robot.urdf"}, "tune": tune}
    ok = config_from_dict({**base, "controller": {"type": "smc"}}, FILE)
    assert ok.tune is not None
    sat = {"controller": {"type": "smc"}, "controllers": {"smc": {"switching": "sat", "phi": 1}}}
    with pytest.raises(va.ConfigError, match="low=0 is not a valid 'phi'") as info:
        config_from_dict({**base, **sat}, FILE)  # sat needs phi > 0
    assert info.value.field == "tune.params.controller.phi.low"
