"""How long and how large a run may be: absurd runs are refused when the config is read.

A config whose ``simulation.duration``, ``control_period`` and ``step`` ask for more
RK4 steps than :data:`MAX_RK4_STEPS` (hours of computing) would hang the command, or
fail after allocating its log; such a config is refused with the estimate. The log's
size for the actual robot is checked once the robot is known
(:func:`log_bytes`, :mod:`voltage_asmc.sim.checks`).
"""

from __future__ import annotations

from .fields import FieldValueError

#: the most RK4 steps a run may take (about 7 hours at :data:`SECONDS_PER_STEP`)
MAX_RK4_STEPS = 1e9
#: the cost of one RK4 step with its share of the controller, measured on the SCARA [s]
SECONDS_PER_STEP = 25e-6
#: the least a logged control sample costs per joint (q, q_dot, Ia, the reference and its
#: two derivatives, U_cmd, U, d, one controller state) [bytes]
BYTES_PER_JOINT_SAMPLE = 8 * 11


def duration_text(seconds: float) -> str:
    """A duration [s] in the largest fitting unit: '40 s', '3.2 h', '1.2e+05 years'."""
    for unit, size in (("years", 3.15e7), ("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= 2 * size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.2g} s"


def log_bytes(samples: float, log_every: int, values_per_sample: float) -> float:
    """Size of a run's log [bytes]: the kept samples times the logged values (float64)."""
    return (samples / log_every + 2) * values_per_sample * 8


def check_run_length(duration: float, control_period: float, step: float, log_every: int) -> None:
    """Refuse a run of more than :data:`MAX_RK4_STEPS` RK4 steps, with the estimate.

    Raises:
        FieldValueError: blaming ``step`` (many steps per control period),
            ``control_period`` (a sub-microsecond period) or ``duration``.
    """
    steps = duration / step  # a float: 1e308 / 1e-300 is inf, not an OverflowError
    if steps <= MAX_RK4_STEPS:
        return
    samples = duration / control_period
    gigabytes = log_bytes(samples, log_every, BYTES_PER_JOINT_SAMPLE) / 1e9
    if control_period / step > 1000:
        blamed = "step"
    elif control_period < 1e-6:
        blamed = "control_period"
    else:
        blamed = "duration"
    raise FieldValueError(
        blamed,
        f"simulation.duration / simulation.step = {steps:.3g} RK4 steps, more than a run may "
        f"take ({MAX_RK4_STEPS:.0e}, about {duration_text(MAX_RK4_STEPS * SECONDS_PER_STEP)}); "
        f"this one would take about {duration_text(steps * SECONDS_PER_STEP)} and log "
        f"{samples:.3g} control samples, about {gigabytes:.3g} GB per joint at log_every "
        f"{log_every}. Shorten simulation.duration or take a longer simulation.step "
        f"(duration {duration:g} s, control_period {control_period:g} s, step {step:g} s)",
    )
