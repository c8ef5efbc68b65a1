"""Reference trajectory, eq. (31): q_d = offset + A (1 - cos(2 pi t / T)).

Checked against central finite differences of q_d itself and against the closed
form at t = 0, T/4, T/2 (w = 2 pi / T):

    t = 0:   q_d = offset,      q_d' = 0,     q_d'' =  A w^2, q_d''' = 0
    t = T/4: q_d = offset + A,  q_d' = A w,   q_d'' = 0,      q_d''' = -A w^3
    t = T/2: q_d = offset + 2A, q_d' = 0,     q_d'' = -A w^2, q_d''' = 0
"""

from __future__ import annotations

import numpy as np
import pytest

from voltage_asmc import ConfigError
from voltage_asmc.signals.trajectory import Cosine, CosineTrajectory, make_trajectory


def paper_trajectory(n: int = 3) -> Cosine:
    """Eq. (31) with the paper's numbers: A = 0.6, T = 28 s, no offset."""
    return Cosine.from_config(CosineTrajectory(), n)


@pytest.mark.parametrize(
    "A, T, offset",
    [
        ([0.6, 0.6, 0.6], [28.0, 28.0, 28.0], [0.0, 0.0, 0.0]),
        ([0.6, -0.3, 0.1], [28.0, 10.0, 3.0], [0.04, -0.5, 0.06]),
    ],
)
@pytest.mark.parametrize("t", [0.3, 2.0, 7.7, 13.0, 26.5])
def test_derivatives_match_finite_differences(A, T, offset, t):
    """q_d_dot, q_d_ddot, q_d_dddot of eq. (31) equal central differences of the level below."""
    traj = Cosine(np.array(A), np.array(T), np.array(offset))
    h = 1e-5
    plus, minus = traj(t + h), traj(t - h)
    for k in range(3):
        fd = (plus[k] - minus[k]) / (2 * h)
        np.testing.assert_allclose(traj(t)[k + 1], fd, rtol=1e-6, atol=1e-8)
    # second difference of q_d directly
    fd2 = (plus[0] - 2 * traj(t)[0] + minus[0]) / h**2
    np.testing.assert_allclose(traj(t)[2], fd2, rtol=1e-3, atol=1e-3)


@pytest.mark.parametrize("A, offset", [(0.6, 0.0), (-0.25, 0.1), (1.5, -0.3)])
@pytest.mark.parametrize("T", [28.0, 4.0])
def test_closed_form_at_quarter_periods(A, T, offset):
    """eq. (31) at t = 0, T/4, T/2 (module docstring table)."""
    n = 3
    traj = Cosine(np.full(n, A), np.full(n, T), np.full(n, offset))
    w = 2 * np.pi / T
    table = {
        0.0: (offset, 0.0, A * w**2, 0.0),
        T / 4: (offset + A, A * w, 0.0, -A * w**3),
        T / 2: (offset + 2 * A, 0.0, -A * w**2, 0.0),
    }
    for t, expected in table.items():
        got = traj(t)
        for k in range(4):
            assert got[k].shape == (n,)
            np.testing.assert_allclose(got[k], np.full(n, expected[k]), rtol=1e-12, atol=1e-12)


def test_paper_numbers():
    """eq. (31) exactly: q_d = 0.6 (1 - cos(pi t / 14)) on every joint; peak 1.2 at t = 14 s."""
    traj = paper_trajectory()
    for t in [0.0, 3.0, 14.0, 20.0, 28.0]:
        np.testing.assert_allclose(traj(t)[0], np.full(3, 0.6 * (1 - np.cos(np.pi * t / 14))),
                                   rtol=1e-13, atol=1e-15)  # fmt: skip
    np.testing.assert_allclose(traj(14.0)[0], np.full(3, 1.2), rtol=1e-13)


def test_array_time():
    """An array t of shape (N,) gives results of shape (N, n), row i = traj(t[i])."""
    traj = Cosine(np.array([0.6, -0.3]), np.array([28.0, 5.0]), np.array([0.0, 0.2]))
    ts = np.linspace(0, 10, 7)
    out = traj(ts)
    for k in range(4):
        assert out[k].shape == (7, 2)
        for i, t in enumerate(ts):
            np.testing.assert_allclose(out[k][i], traj(t)[k], rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize(
    "A, offset, lo, hi",
    [([0.6, -0.4], [0.0, 0.1], [0.0, -0.7], [1.2, 0.1])],
)
def test_bounds(A, offset, lo, hi):
    """min/max of eq. (31) over t: offset and offset + 2A, whichever is smaller/larger."""
    traj = Cosine(np.array(A), np.array([28.0, 3.0]), np.array(offset))
    got_lo, got_hi = traj.bounds()
    np.testing.assert_allclose(got_lo, lo, rtol=1e-14)
    np.testing.assert_allclose(got_hi, hi, rtol=1e-14)
    samples = traj(np.linspace(0, 28, 2801))[0]
    assert np.all(samples >= got_lo - 1e-12) and np.all(samples <= got_hi + 1e-12)


def test_from_config_per_joint_and_errors():
    """Per-joint lists are taken in joint order; a wrong length names 'trajectory.<field>'."""
    traj = make_trajectory(CosineTrajectory(amplitude=[0.1, 0.2, 0.3], period=14.0), 3)
    np.testing.assert_allclose(traj(3.5)[0], [0.1, 0.2, 0.3], rtol=1e-13)  # t = T/4
    with pytest.raises(ConfigError) as info:
        make_trajectory(CosineTrajectory(period=[28.0, 14.0]), 3)
    assert info.value.field == "trajectory.period"
    assert "trajectory.period" in str(info.value)


@pytest.mark.parametrize("field", ["amplitude", "period", "offset"])
def test_a_wrong_length_names_the_field_and_the_file(field, tmp_path):
    path = tmp_path / "run.yaml"
    with pytest.raises(ConfigError) as info:
        make_trajectory(CosineTrajectory(**{field: [1.0, 2.0]}), 3, path)
    assert (info.value.field, info.value.file) == (f"trajectory.{field}", path)
    assert f"trajectory.{field}" in str(info.value) and str(path) in str(info.value)
