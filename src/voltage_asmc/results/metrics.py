"""Per-joint performance metrics of a run (written to ``metrics.json``).

All metrics are lists in joint order. e = q_d - q [rad|m]; voltages are the
applied (saturated) U [V] unless said otherwise.
"""

from __future__ import annotations

import numpy as np

from .signals import SIGNALS, joint_units

_E = SIGNALS["q"].unit  # e = q_d - q has the unit of q
_U = SIGNALS["U"].unit

#: metric name -> unit template ({q} is the joint unit, as in the signal registry
#: :mod:`voltage_asmc.results.signals`) and a one-line meaning
METRICS: dict[str, tuple[str, str]] = {
    "rms_error": (_E, "RMS of e over the whole run"),
    "rms_error_steady": (_E, "RMS of e for t >= metrics.steady_after"),
    "max_abs_error_steady": (_E, "max |e| for t >= metrics.steady_after"),
    "iae": (f"{_E} s", "integral of |e| dt over the run"),
    "rms_voltage": (_U, "RMS of the applied voltage"),
    "max_abs_voltage": (_U, "max |U| applied"),
    "saturation_fraction": ("-", "share of samples with |U_cmd| > U_max"),
    "chattering": (f"{_U}/s", "total variation of the applied U per second"),
}


def metric_units(name: str, q_units: list[str]) -> list[str]:
    """The unit of metric ``name`` for each joint, e.g. ``iae`` -> ``["rad s", "m s"]``."""
    return joint_units(METRICS[name][0], q_units)


def compute_metrics(
    t: np.ndarray,
    q: np.ndarray,
    q_d: np.ndarray,
    U: np.ndarray,
    U_cmd: np.ndarray,
    U_max: np.ndarray,
    steady_after: float,
) -> dict[str, list[float]]:
    """Metrics of :data:`METRICS` from logged arrays (t: (N,), others (N, n))."""
    e = q_d - q
    steady = t >= steady_after
    if not steady.any():
        steady = np.zeros_like(t, dtype=bool)
        steady[-1] = True
    duration = float(t[-1] - t[0]) if len(t) > 1 else 1.0
    abs_e = np.abs(e)
    iae = np.sum(0.5 * (abs_e[1:] + abs_e[:-1]) * np.diff(t)[:, None], axis=0)
    out = {
        "rms_error": np.sqrt(np.mean(e**2, axis=0)),
        "rms_error_steady": np.sqrt(np.mean(e[steady] ** 2, axis=0)),
        "max_abs_error_steady": np.max(abs_e[steady], axis=0),
        "iae": iae,
        "rms_voltage": np.sqrt(np.mean(U**2, axis=0)),
        "max_abs_voltage": np.max(np.abs(U), axis=0),
        "saturation_fraction": np.mean(np.abs(U_cmd) > U_max, axis=0),
        "chattering": np.sum(np.abs(np.diff(U, axis=0)), axis=0) / duration,
    }
    return {k: [float(x) for x in v] for k, v in out.items()}
