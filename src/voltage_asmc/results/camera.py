"""Where the animation's camera looks from, and the floor under the robot.

The camera frames the region the robot sweeps over the whole run (every
corner of every visual's bounding box at every frame, and the end-effector
paths) from an elevated three-quarter view: from the front right, 40 deg
above the horizon, so that links moving in a horizontal plane (a SCARA's)
are seen from above at an angle rather than edge-on.
"""

from __future__ import annotations

import math

import numpy as np

#: meshcat's default perspective camera: vertical field of view [deg] (three.js)
FOV_DEG = 75.0
#: the narrowest window the framing allows for (width / height; 640 x 480 and wider)
ASPECT = 4.0 / 3.0
#: view direction: azimuth from +x towards +y and elevation above the horizon [deg]
AZIMUTH_DEG = 38.7
ELEVATION_DEG = 40.0
#: room around the framed region: the farthest point lies at 1 / MARGIN of the half view
MARGIN = 1.15
#: no point nearer to the camera than this share of its distance to the target
NEAR = 0.35


def view_direction(azimuth_deg: float = AZIMUTH_DEG, elevation_deg: float = ELEVATION_DEG):
    """Unit vector from the target towards the camera (world frame, z up)."""
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    return np.array([math.cos(az) * math.cos(el), math.sin(az) * math.cos(el), math.sin(el)])


def _basis(back: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(right, up) unit vectors of a camera looking along -back with z up."""
    right = np.cross([0.0, 0.0, 1.0], back)
    right /= np.linalg.norm(right)
    return right, np.cross(back, right)


def camera_pose(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(target, position) in world coordinates [m] framing ``points`` (K, 3).

    The camera looks along :func:`view_direction` from the nearest place from
    which every point (and the base, at the origin) lies inside the field of
    view of a window at least :data:`ASPECT` wide, the farthest at 1 /
    :data:`MARGIN` of the half view. Per screen axis the nearest distance is
    a 1-D convex problem with a closed form (below); the target is the
    point the camera looks at, on the view axis.
    """
    pts = np.vstack([np.asarray(points, dtype=float).reshape(-1, 3), np.zeros((1, 3))])
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    back = view_direction()
    right, up = _basis(back)
    tan_v = math.tan(math.radians(FOV_DEG) / 2) / MARGIN
    r = pts - centre
    z = r @ back
    offsets, distances = [], []
    for axis, tan in ((right, tan_v * ASPECT), (up, tan_v)):
        # a point is in view from distance D along back, shifted by c along axis,
        # if z + |x - c| / tan <= D: D(c) = max(A - c / tan, B + c / tan), least at
        # c = tan (A - B) / 2 where D = (A + B) / 2.
        x = r @ axis
        upper, lower = float((z + x / tan).max()), float((z - x / tan).max())
        offsets.append(0.5 * tan * (upper - lower))
        distances.append(0.5 * (upper + lower))
    target = centre + offsets[0] * right + offsets[1] * up
    # farther back (every point stays in view) if a point would come within
    # NEAR of the distance to the camera: a wide view of a close point distorts
    distance = max(max(distances), float(z.max()) / (1 - NEAR), 0.3)
    return target, target + distance * back


def nice_step(length: float) -> float:
    """A round grid spacing [m]: the smallest 1, 2, 2.5 or 5 x 10^k that is at least
    ``length`` / 10 (at most ten cells over ``length``)."""
    raw = max(length, 1e-3) / 10
    power = 10 ** math.floor(math.log10(raw))
    for factor in (1, 2, 2.5, 5, 10):
        if raw <= factor * power:
            return factor * power
    return 10 * power  # pragma: no cover - the loop always returns


def floor_grid(points: np.ndarray, height: float) -> np.ndarray:
    """Line segments (2 S, 3) of a square floor grid at ``height`` [m] under the
    robot, centred on the base (origin), covering ``points`` with a margin."""
    xy = np.abs(np.asarray(points, dtype=float)[:, :2]).max() if len(points) else 0.5
    half_raw = 1.3 * max(float(xy), 0.25)
    step = nice_step(2 * half_raw)
    half = step * math.ceil(half_raw / step)
    ticks = np.arange(-half, half + step / 2, step)
    segments = []
    for v in ticks:
        segments += [[v, -half, height], [v, half, height], [-half, v, height], [half, v, height]]
    return np.array(segments)
