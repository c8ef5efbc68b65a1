"""simulation.log_every: which control samples the simulator keeps, and that keeping
fewer changes nothing but the log (the closed loop is the same run)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import voltage_asmc as va
from voltage_asmc.errors import ConfigError

CONFIG = Path(__file__).resolve().parents[1] / "configs" / "scara.yaml"
SHORT = ["simulation.duration=0.25"]  # 250 control periods of 1 ms


@pytest.fixture(scope="module")
def full():
    return va.simulate(va.load_config(CONFIG, SHORT))


@pytest.mark.parametrize("every", [1, 7, 50, 250, 1000])
def test_log_every_keeps_every_kth_sample_and_the_last(full, every):
    res = va.simulate(va.load_config(CONFIG, [*SHORT, f"simulation.log_every={every}"]))
    kept = sorted(set(range(0, 251, every)) | {250})
    np.testing.assert_array_equal(res.t, full.t[kept])
    for name, arr in full.signals.items():
        # the same closed loop: the kept rows are the full run's rows, bit for bit
        np.testing.assert_array_equal(res.signals[name], arr[kept], err_msg=name)
        assert res.signals[name].shape == (len(kept), *arr.shape[1:])
    assert res.metrics["steps"] == full.metrics["steps"] == 500


def test_log_every_one_is_the_default():
    assert va.load_config(CONFIG).simulation.log_every == 1


@pytest.mark.parametrize("bad", ["0", "-3", "2.5"])
def test_log_every_must_be_a_positive_integer(bad):
    with pytest.raises(ConfigError, match="log_every"):
        va.load_config(CONFIG, [f"simulation.log_every={bad}"])
