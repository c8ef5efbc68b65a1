"""Messages of config errors (config/messages.py): field and reason of a pydantic error."""

import pytest
from pydantic import BaseModel, ValidationError

from voltage_asmc.config import Config
from voltage_asmc.config.fields import PerJointPositive, Positive, Section
from voltage_asmc.config.messages import (
    allowed_keys,
    format_validation_error,
    unknown_key_message,
    unknown_type_message,
)


class _Inner(Section):
    width: Positive = 1.0
    gains: PerJointPositive = 1.0


class _Outer(Section):
    inner: _Inner = _Inner()
    maybe: _Inner | None = None
    count: int = 0


def reason_of(model: type[BaseModel], data: dict, **kw) -> tuple[str, str]:
    with pytest.raises(ValidationError) as info:
        model.model_validate(data)
    return format_validation_error(info.value, model, **kw)


@pytest.mark.parametrize(
    "key, allowed, words",
    [("amplitud", ["amplitude", "start"], ["did you mean 'amplitude'?", "amplitude, start"]),
     ("zzz", ["amplitude", "start"], ["unknown key 'zzz'.", "Allowed keys: amplitude, start"])],
)  # fmt: skip
def test_unknown_key_message(key, allowed, words):
    text = unknown_key_message(key, allowed)
    assert all(w in text for w in words)
    assert ("did you mean" in text) == (key != "zzz")


def test_unknown_type_message():
    assert unknown_type_message("ramp", ["none", "pulse"]) == (
        "unknown type 'ramp'; allowed: 'none', 'pulse'"
    )


@pytest.mark.parametrize(
    "data, field, words",
    [
        ({"inner": {"width": 0}}, "inner.width", ["greater than 0", "non-physical", "got 0"]),
        ({"inner": {"gains": [1, -2]}}, "inner.gains[1]", ["greater than 0", "got -2"]),
        ({"inner": {"widht": 1}}, "inner.widht", ["did you mean 'width'", "width, gains"]),
        ({"maybe": {"widht": 1}}, "maybe.widht", ["did you mean 'width'"]),
        ({"count": "x"}, "count", ["valid integer", "got 'x'"]),
        ({"cuont": 1}, "cuont", ["did you mean 'count'", "inner, maybe, count"]),
    ],
)
def test_field_and_reason(data, field, words):
    got_field, reason = reason_of(_Outer, data)
    assert got_field == field
    assert all(w in reason for w in words), reason


def test_prefix_and_section_model():
    field, reason = reason_of(_Inner, {"wdth": 2}, prefix="disturbance", section_model=_Inner)
    assert field == "disturbance.wdth" and "did you mean 'width'" in reason


def test_allowed_keys_are_the_yaml_names():
    assert "source" not in allowed_keys(Config)
    assert allowed_keys(_Outer) == ["inner", "maybe", "count"]
