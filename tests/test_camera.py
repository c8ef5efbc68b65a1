"""The animation's camera and floor: every point of the swept region in view, tight,
centred, from 40 deg above; a floor grid with round spacing at the base's height."""

from __future__ import annotations

import numpy as np
import pytest

from voltage_asmc.results.camera import camera_pose, floor_grid, nice_step


def _image(points, target, position):
    """Screen coordinates of points in a 640 x 480 view, -1..1 from edge to edge."""
    back = (position - target) / np.linalg.norm(position - target)
    right = np.cross([0, 0, 1], back)
    right /= np.linalg.norm(right)
    up = np.cross(back, right)
    tan_v = np.tan(np.radians(37.5))  # meshcat's 75 deg vertical field of view
    r = points - position
    depth = -r @ back
    assert np.all(depth > 0)
    return r @ right / depth / (tan_v * 640 / 480), r @ up / depth / tan_v


@pytest.mark.parametrize(
    "points",
    [
        # a SCARA-like region: a 1.6 m column, 0.6 m arm, a quill from 0.2 m to 3 m
        [[0.0, 0.0, 0.0], [0.6, 0.1, 1.5], [0.2, 0.55, 0.2], [0.3, 0.4, 3.0], [-0.2, -0.2, 0.05]],
        [[0.0, 0.0, 0.0], [0.4, 0.2, 1.0], [-0.2, 0.1, 0.5]],
    ],
)
def test_camera_frames_the_points(points):
    """Every point lies inside the view of a 640 x 480 window, from 40 deg above."""
    pts = np.array(points)
    target, position = camera_pose(pts)
    back = (position - target) / np.linalg.norm(position - target)
    assert np.degrees(np.arcsin(back[2])) == pytest.approx(40.0)
    u, v = _image(pts, target, position)
    assert max(np.abs(u).max(), np.abs(v).max()) < 1.0


def test_camera_is_as_close_as_the_margin_allows():
    pts = np.array([[0.0, 0.0, 0.0], [0.6, 0.1, 1.5], [0.2, 0.55, 0.2], [0.3, 0.4, 3.0]])
    u, v = _image(pts, *camera_pose(pts))
    # the binding axis: both edges reached up to the margin (1 / 1.15), so centred
    extent = max(np.abs(u).max(), np.abs(v).max())
    assert extent == pytest.approx(1 / 1.15, abs=1e-6)
    binding = v if np.abs(v).max() >= np.abs(u).max() else u
    assert binding.min() == pytest.approx(-binding.max(), abs=0.1)


@pytest.mark.parametrize(
    ("length", "step"), [(1.6, 0.2), (2.4, 0.25), (2.6, 0.5), (0.9, 0.1), (12.0, 2.0)]
)
def test_grid_spacing_is_round(length, step):
    assert nice_step(length) == pytest.approx(step)


def test_floor_grid_covers_the_points_at_the_floor():
    pts = np.array([[0.6, 0.1, 1.5], [-0.3, 0.5, 0.2]])
    segments = floor_grid(pts, 0.05)
    assert np.all(segments[:, 2] == 0.05)
    assert segments[:, 0].max() >= 0.6 * 1.3 and segments[:, 1].min() <= -0.6 * 1.3
    xs = np.unique(np.round(segments[::4, 0], 9))
    assert np.allclose(np.diff(xs), xs[1] - xs[0])  # evenly spaced lines
