"""The steady error and the disturbance response of a run, as two things.

The steady window is t >= ``metrics.steady_after``. A disturbance d of eq. (3) that acts
inside it makes a response (a peak of e and a recovery) that is not the steady accuracy.
This module splits the two, on the logged arrays, block by block
(:func:`~voltage_asmc.results.spool.row_blocks`):

* **episodes**: the maximal spans of samples with d != 0 on any joint, each from its
  first sample a [s] to the first sample after it b [s] (or the run's end, ``open``);
* **response window** of an episode: from a to the later of b + (b - a) (the
  disturbance and as long again after it) and the recovery instant;
* **band** of joint j: :data:`BAND_FACTOR` times the max |e_j| over the steady samples
  outside every [a, b + (b - a)];
* **recovery instant** of joint j after an episode: the first sample after b from
  which |e_j| stays within the band until the next episode (or the run's end);
  recovery time = that instant - b [s]. A joint whose |e_j| never leaves the band
  from a to the next episode (or the run's end) has no recovery to time: the
  disturbance does not show above its own steady error, and a time of 0 s would
  read as the fastest recovery (n/a, with the reason);
* **steady samples**: t >= steady_after outside every response window; fewer than
  :data:`MIN_STEADY_SAMPLES` of them give "n/a" with the reason.

e = q_d - q [rad|m].
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .spool import RowSum, row_blocks

#: fewest steady samples for a steady metric (else n/a, with the reason)
MIN_STEADY_SAMPLES = 10
#: the recovery band is this many times the steady max |e| outside the disturbance
BAND_FACTOR = 2.0


@dataclass(frozen=True)
class Episode:
    """d != 0 from ``a`` to ``b`` [s]; ``open``: it lasts to the end of the run."""

    a: float
    b: float
    open: bool

    @property
    def after(self) -> float:
        """b + (b - a) [s]: the disturbance and as long again after it."""
        return self.b + (self.b - self.a)


def episodes(t: np.ndarray, d: np.ndarray | None) -> list[Episode]:
    """The spans of samples with d != 0 (any joint), in order (none if d is None)."""
    if d is None:
        return []
    on_parts = [np.any(block != 0, axis=1) for _, _, (block,) in row_blocks([d])]
    on = np.concatenate(on_parts) if on_parts else np.zeros(0, bool)
    edges = np.diff(np.concatenate([[False], on, [False]]).astype(np.int8))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    out = []
    for i, k in zip(starts, stops, strict=True):
        is_open = k >= len(t)
        out.append(Episode(float(t[i]), float(t[-1] if is_open else t[k]), bool(is_open)))
    return out


def in_spans(t: np.ndarray, spans: list[tuple[float, float]]) -> np.ndarray:
    """Mask of the samples t within any closed span [lo, hi]."""
    mask = np.zeros(len(t), bool)
    for lo, hi in spans:
        mask |= (t >= lo) & (t <= hi)
    return mask


@dataclass
class Split:
    """The split metrics, per joint (NaN where not available) and the reasons."""

    steady_rms_error: np.ndarray
    steady_max_error: np.ndarray
    disturbance_peak_error: np.ndarray
    disturbance_recovery_time: np.ndarray
    reasons: dict[str, str] = field(default_factory=dict)


def _abs_e(q: np.ndarray, q_d: np.ndarray):
    for start, stop, (q_b, q_d_b) in row_blocks([q, q_d]):
        yield start, stop, np.abs(q_d_b - q_b)


def _masked_max(t, q, q_d, mask: np.ndarray, n: int) -> np.ndarray:
    out = np.full(n, -np.inf)
    for start, stop, abs_e in _abs_e(q, q_d):
        m = mask[start:stop]
        if m.any():
            np.maximum(out, abs_e[m].max(axis=0), out=out)
    return np.where(np.isfinite(out), out, np.nan)


def _recovery(
    t, q, q_d, eps: list[Episode], band: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray]:
    """(episodes, n) each: the recovery instant [s] of each joint after each closed
    episode (NaN: not back within the band before the next episode or the run's end),
    and whether |e| left the band at all from the episode's onset to then."""
    out = np.full((len(eps), n), np.nan)
    displaced = np.zeros((len(eps), n), bool)
    for k, ep in enumerate(eps):
        if ep.open:
            continue
        until = eps[k + 1].a if k + 1 < len(eps) else np.inf
        onset = np.searchsorted(t, ep.a)
        lo, hi = np.searchsorted(t, ep.b), np.searchsorted(t, until)  # samples [lo, hi)
        last_out = np.full(n, lo - 1)  # index of the last sample outside the band
        for start, stop, abs_e in _abs_e(q, q_d):
            a, b = max(start, onset), min(stop, hi)
            if a >= b:
                continue
            outside = abs_e[a - start : b - start] > band
            displaced[k] |= outside.any(axis=0)
            rows = np.where(outside, np.arange(a, b)[:, None], -1).max(axis=0)
            np.maximum(last_out, rows, out=last_out)
        first_in = last_out + 1  # >= lo: last_out starts at lo - 1
        ok = first_in < hi  # back within the band at a sample before the next episode
        out[k, ok] = t[first_in[ok]]
    return out, displaced


def split_metrics(
    t: np.ndarray, q: np.ndarray, q_d: np.ndarray, d: np.ndarray | None, steady_after: float
) -> Split:
    """The steady error outside the disturbance and the disturbance response (module
    docstring), per joint; NaN with a reason in ``Split.reasons`` where not available."""
    t = np.asarray(t, dtype=float)
    n = np.shape(q)[-1]
    nan = np.full(n, np.nan)
    reasons: dict[str, str] = {}
    eps = episodes(t, d)
    steady = t >= steady_after
    quiet0 = steady & ~in_spans(t, [(e.a, e.after) for e in eps])
    band = BAND_FACTOR * _masked_max(t, q, q_d, quiet0, n)
    recovered, displaced = _recovery(t, q, q_d, eps, band, n)
    in_window = in_spans(
        t, [(ep.a, _window_end(t, eps, k, recovered[k])) for k, ep in enumerate(eps)]
    )
    quiet = steady & ~in_window
    count = int(np.count_nonzero(quiet))
    if count >= MIN_STEADY_SAMPLES:
        rms, peak = _masked_rms(q, q_d, quiet, n), _masked_max(t, q, q_d, quiet, n)
    else:
        rms, peak = nan.copy(), nan.copy()
        why = _steady_reason(t, steady_after, int(np.count_nonzero(steady)), count)
        reasons["steady_rms_error"] = reasons["steady_max_error"] = why
    if eps:
        response = _masked_max(t, q, q_d, in_window, n)
        recovery = _recovery_time(eps, recovered, displaced, reasons, band)
    else:
        response, recovery = nan.copy(), nan.copy()
        reasons["disturbance_peak_error"] = reasons["disturbance_recovery_time"] = (
            "no disturbance acts in the run (d = 0 throughout)"
        )
    return Split(rms, peak, response, recovery, reasons)


def _window_end(t: np.ndarray, eps: list[Episode], k: int, recovered: np.ndarray) -> float:
    """End [s] of episode k's response window: the later of b + (b - a) and the last
    joint's recovery; the next episode's onset (or the run's end) if a joint has not
    recovered before it."""
    ep = eps[k]
    if ep.open:
        return float(t[-1])
    if np.isnan(recovered).any():
        return eps[k + 1].a if k + 1 < len(eps) else float(t[-1])
    return max(ep.after, float(recovered.max()))


def _masked_rms(q, q_d, mask: np.ndarray, n: int) -> np.ndarray:
    total = RowSum(n)  # row by row in order: the same sum for any block size
    for start, stop, abs_e in _abs_e(q, q_d):
        total.add(abs_e[mask[start:stop]] ** 2)
    return np.sqrt(total.total / np.count_nonzero(mask))


def _steady_reason(t: np.ndarray, steady_after: float, steady: int, quiet: int) -> str:
    window = f"the steady window t \u2265 {steady_after:g} s"
    if steady == 0:
        return f"the run ends at {t[-1]:g} s, before {window}"
    if quiet == 0:
        return f"the disturbance response covers the whole of {window}"
    return (
        f"only {quiet} samples in {window} outside the disturbance response "
        f"(at least {MIN_STEADY_SAMPLES} needed)"
    )


def _recovery_time(
    eps: list[Episode],
    recovered: np.ndarray,
    displaced: np.ndarray,
    reasons: dict[str, str],
    band: np.ndarray,
) -> np.ndarray:
    """Per joint the longest recovery (instant - b) over the closed episodes that moved
    its error out of the band (NaN if none did, or if one was not recovered)."""
    closed = [k for k, ep in enumerate(eps) if not ep.open]
    n = recovered.shape[1]
    if not closed:
        reasons["disturbance_recovery_time"] = "the disturbance acts until the run ends"
        return np.full(n, np.nan)
    if np.isnan(band).all():
        reasons["disturbance_recovery_time"] = (
            "no steady samples outside the disturbance to set the recovery band"
        )
        return np.full(n, np.nan)
    times = np.array([recovered[k] - eps[k].b for k in closed])
    moved = displaced[closed]
    lost = np.any(moved & np.isnan(times), axis=0)  # displaced and not back
    never = np.logical_not(moved.any(axis=0))
    out = np.where(moved, times, -np.inf).max(axis=0)
    out[lost | never] = np.nan
    why = []
    if lost.any():
        why.append(
            f"not back within {BAND_FACTOR:g}x the steady max |e| before the next "
            f"disturbance or the end of the run (joints {_joints(lost)})"
        )
    if never.any():
        why.append(
            f"the error never leaves {BAND_FACTOR:g}x the steady max |e| under the "
            f"disturbance, so there is no recovery to time (joints {_joints(never)})"
        )
    if why:
        reasons["disturbance_recovery_time"] = "; ".join(why)
    return out


def _joints(mask: np.ndarray) -> str:
    """'1, 3' for a mask of joints (counted from 1, as the tables name them)."""
    return ", ".join(str(j + 1) for j in np.flatnonzero(mask))
