"""Boundary-layer switching functions (switching.py)."""

import numpy as np
import pytest

from voltage_asmc.switching import make_switch


def test_sign_is_the_paper_switch():
    s = np.array([-2.0, -1e-9, 0.0, 1e-9, 3.0])
    np.testing.assert_array_equal(make_switch("sign")(s), np.sign(s))


@pytest.mark.parametrize("kind", ["sat", "tanh"])
def test_boundary_layer_tends_to_sign(kind):
    s = np.array([-0.5, -0.01, 0.02, 0.4])
    for phi in (1e-3, 1e-6):
        np.testing.assert_allclose(make_switch(kind, phi)(s), np.sign(s), atol=1e-6)


def test_sat_is_linear_inside_the_layer():
    f = make_switch("sat", 0.1)
    np.testing.assert_allclose(f(np.array([-0.05, 0.0, 0.02, 0.3])), [-0.5, 0.0, 0.2, 1.0])


def test_tanh_closed_form():
    np.testing.assert_allclose(make_switch("tanh", 0.2)(np.array([0.1])), np.tanh(0.5))


@pytest.mark.parametrize("kind", ["sat", "tanh"])
def test_layer_needs_positive_width(kind):
    with pytest.raises(ValueError, match="phi > 0"):
        make_switch(kind, 0.0)
