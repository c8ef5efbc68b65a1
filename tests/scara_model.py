"""The SCARA's dynamics written out by hand (eq. 1), from urdf/scara.urdf's own numbers.

An independent derivation for the tests, not a copy of Pinocchio: all joint
axes are parallel to z, so the arm is a planar two-link arm (links as bodies
with COM offsets c1, c2 and vertical inertias izz1, izz2) carrying the quill
(mass m3, izz3) at the end of link 2, which slides along -z:

    D(q) = [[alpha + 2 beta cos q2, delta + beta cos q2, 0],
            [delta + beta cos q2,   delta,               0],
            [0,                     0,                  m3]]
    alpha = izz1 + m1 c1^2 + izz2 + m2 (a1^2 + c2^2) + izz3 + m3 (a1^2 + a2^2)
    beta  = a1 (m2 c2 + m3 a2),   delta = izz2 + m2 c2^2 + izz3 + m3 a2^2
    C q_dot = [-beta sin q2 (2 q1_dot q2_dot + q2_dot^2), beta sin q2 q1_dot^2, 0]
    G = [0, 0, -m3 g]   (gravity pulls q3 positive: the holding force is negative)
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

G0 = 9.81  # Pinocchio's default gravity [m/s^2]


def urdf_params(urdf: Path) -> dict[str, float]:
    """Masses m_i, COM x offsets c_i, izz_i of link1..3 and lengths a1, a2 (xml.etree)."""
    root = ET.parse(urdf).getroot()
    links = {link.get("name"): link for link in root.findall("link")}
    joints = {joint.get("name"): joint for joint in root.findall("joint")}
    p: dict[str, float] = {}
    for i, name in enumerate(("link1", "link2", "link3"), start=1):
        inertial = links[name].find("inertial")
        p[f"m{i}"] = float(inertial.find("mass").get("value"))
        p[f"c{i}"] = float(inertial.find("origin").get("xyz").split()[0])
        p[f"izz{i}"] = float(inertial.find("inertia").get("izz"))
    p["a1"] = float(joints["joint2"].find("origin").get("xyz").split()[0])
    p["a2"] = float(joints["joint3"].find("origin").get("xyz").split()[0])
    return p


def coefficients(p: dict[str, float]) -> tuple[float, float, float]:
    """(alpha, beta, delta) of D(q)."""
    alpha = (
        p["izz1"]
        + p["m1"] * p["c1"] ** 2
        + p["izz2"]
        + p["m2"] * (p["a1"] ** 2 + p["c2"] ** 2)
        + p["izz3"]
        + p["m3"] * (p["a1"] ** 2 + p["a2"] ** 2)
    )
    beta = p["a1"] * (p["m2"] * p["c2"] + p["m3"] * p["a2"])
    delta = p["izz2"] + p["m2"] * p["c2"] ** 2 + p["izz3"] + p["m3"] * p["a2"] ** 2
    return alpha, beta, delta


def analytic_D(p: dict[str, float], q: np.ndarray) -> np.ndarray:
    """D(q) [kg m^2 | kg] without armature."""
    alpha, beta, delta = coefficients(p)
    c2 = np.cos(q[1])
    return np.array(
        [
            [alpha + 2 * beta * c2, delta + beta * c2, 0.0],
            [delta + beta * c2, delta, 0.0],
            [0.0, 0.0, p["m3"]],
        ]
    )


def analytic_D_dot(p: dict[str, float], q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
    """dD/dt = dD/dq2 * q2_dot."""
    _, beta, _ = coefficients(p)
    s = -beta * np.sin(q[1]) * q_dot[1]
    return np.array([[2 * s, s, 0.0], [s, 0.0, 0.0], [0.0, 0.0, 0.0]])


def analytic_Cqdot(p: dict[str, float], q: np.ndarray, q_dot: np.ndarray) -> np.ndarray:
    """C(q, q_dot) q_dot [N m | N]."""
    _, beta, _ = coefficients(p)
    h = beta * np.sin(q[1])
    q1d, q2d, _ = q_dot
    return np.array([-h * (2 * q1d * q2d + q2d**2), h * q1d**2, 0.0])


def analytic_G(p: dict[str, float]) -> np.ndarray:
    """G(q) [N m | N]."""
    return np.array([0.0, 0.0, -p["m3"] * G0])
