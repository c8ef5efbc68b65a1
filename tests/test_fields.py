"""Per-joint values and number types (config/fields.py, the leaf shared with the models)."""

from pathlib import Path

import numpy as np
import pytest
from pydantic import BaseModel, ValidationError

from voltage_asmc.config.fields import (
    NonNegative,
    PerJointPositive,
    Positive,
    Section,
    broadcast,
    per_joint,
)
from voltage_asmc.errors import ConfigError


@pytest.mark.parametrize(
    "value, n, expected",
    [(2.0, 3, [2.0, 2.0, 2.0]), (1, 2, [1.0, 1.0]), ([1, 2, 3], 3, [1.0, 2.0, 3.0]),
     ([0.5], 1, [0.5]), (np.array([4.0, 5.0]), 2, [4.0, 5.0])],
)  # fmt: skip
def test_broadcast(value, n, expected):
    got = broadcast(value, n)
    assert got.dtype == float and got.shape == (n,)
    np.testing.assert_allclose(got, expected, rtol=0, atol=0)


def test_broadcast_returns_a_copy():
    src = np.array([1.0, 2.0])
    got = broadcast(src, 2)
    got[0] = 9.0
    assert src[0] == 1.0


@pytest.mark.parametrize("value, n", [([1, 2], 3), ([1, 2, 3, 4], 3), ([[1, 2], [3, 4]], 2)])
def test_broadcast_wrong_length_is_a_plain_value_error(value, n):
    with pytest.raises(ValueError, match=f"a list of {n} values") as info:
        broadcast(value, n)
    assert not isinstance(info.value, ConfigError)


def test_per_joint_names_field_and_file():
    with pytest.raises(ConfigError, match="got 2 values: \\[1, 2\\]") as info:
        per_joint([1, 2], 3, "motors.R", file=Path("robot.yaml"))
    assert (info.value.field, info.value.file) == ("motors.R", Path("robot.yaml"))
    assert str(info.value).startswith("robot.yaml, field 'motors.R': expected a scalar")


class _Gains(Section):
    k: Positive = 1.0
    b: NonNegative = 0.0
    lam: PerJointPositive = 1.0


@pytest.mark.parametrize(
    "data, ok",
    [({"k": 2, "b": 0, "lam": [1, 2]}, True), ({"k": 0}, False), ({"b": -1}, False),
     ({"lam": [1, 0]}, False), ({"lam": 3}, True), ({"kk": 1}, False)],
)  # fmt: skip
def test_number_types_and_section(data, ok):
    if ok:
        assert isinstance(_Gains.model_validate(data), BaseModel)
    else:
        with pytest.raises(ValidationError):
            _Gains.model_validate(data)
