"""Regression pin of configs/scara.yaml: the numbers of ``metrics.json``.

The literals below were produced by the original, unoptimised simulation loop
(commit ad77ea6, RK4 at 0.5 ms, controller at 1 ms). Every
optimisation of the loop must reproduce them to 1e-9 relative: a faster loop
that changes results beyond round-off is a different simulation. Do not
loosen the tolerance; if a deliberate model change moves these numbers,
re-pin them in the same commit and say why.
"""

from __future__ import annotations

import numpy as np
import pytest

RTOL = 1e-9

PINNED = {
    "rms_error": [0.0020236910341518886, 0.002479323294791425, 0.0029625771604200155],
    "rms_error_steady": [0.00012759077877505677, 0.00012163539580081546, 0.00011959626345750085],
    "max_abs_error_steady": [0.0015739221220527622, 0.0014046371173919159, 0.0013414753281968395],
    "iae": [0.005566889148603902, 0.006604739024647482, 0.007645631608620536],
    "rms_voltage": [2.7498279573050866, 2.7598046141767605, 2.7801134663893303],
    "max_abs_voltage": [10.671530800077845, 10.36802899087474, 11.531173139461849],
    "saturation_fraction": [0.0, 0.0, 0.0],
    "chattering": [1.457440585009177, 1.4039151363420765, 1.470776544799147],
}

#: q at t = 14 s (the top of eq. (31)'s cosine) and P_hat at t = 28 s: states, not
#: only statistics, so that a compensating change in two metrics cannot hide.
PINNED_Q_14S = [1.2000585135902269, 1.2000540455779798, 1.2000495793388528]
PINNED_P_HAT_END = [
    [0.40579829081867164, 0.4032055724993033, 0.3146981339069097],
    [0.8368514984239716, 0.9232390979543629, 0.9920664459246167],
    [0.6677265677713395, 0.6746385726541305, 0.7234722883207713],
    [0.035656730987860846, -0.05268683555314726, -0.14203310763525898],
    [-0.21944277207078103, -0.23444722022965855, -0.2791036952756352],
]


@pytest.mark.parametrize("name", sorted(PINNED))
def test_scara_metrics_pinned(scara_result, name):
    np.testing.assert_allclose(scara_result.metrics[name], PINNED[name], rtol=RTOL, atol=0)


def test_scara_run_facts_pinned(scara_result):
    m = scara_result.metrics
    assert m["steps"] == 56000  # 28 s / 0.5 ms RK4 steps
    assert m["joint_names"] == ["joint1", "joint2", "joint3"]
    assert m["controller"] == "asmc"
    assert len(scara_result.t) == 28001  # control samples 0, 1 ms, ..., 28 s


def test_scara_states_pinned(scara_result):
    t = scara_result.t
    k = int(np.flatnonzero(np.isclose(t, 14.0))[0])
    np.testing.assert_allclose(scara_result["q"][k], PINNED_Q_14S, rtol=RTOL, atol=0)
    np.testing.assert_allclose(scara_result["P_hat"][-1], PINNED_P_HAT_END, rtol=RTOL, atol=0)
