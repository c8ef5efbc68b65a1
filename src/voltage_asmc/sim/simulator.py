"""The closed loop: sampled controller with zero-order hold, RK4 plant.

At each control instant t_k = k Ts (k = 0..N) the controller reads the
measured q, q_dot (and the plant's acceleration if it asks for it) and the
reference sample, and returns U_cmd; the applied U = clip(U_cmd, +-U_max) is
held while the plant is integrated from t_k to t_{k+1} by ``Ts / step``
fixed RK4 steps, the disturbance d(t) being evaluated at every stage. Every
``simulation.log_every``-th sample (and the last) is logged into arrays
preallocated from N; nothing else survives a step.

The plant is advanced in place by its ``rk4_stepper`` (for the ElectricRobot a
fused RK4 with one ABA call and two small matrix-vector products per stage);
the controller is evaluated once per control period; time-only signals (the
reference, the logged d) are evaluated vectorised.

Beyond the paper (each off by default, and then costing one test per sample):
the controller may read the plant through a sensor model (``sensors:``,
:mod:`voltage_asmc.signals.sensors`), its voltage may reach the plant
``simulation.input_delay`` later (a FIFO of commands, Remark 1), and the plant may
change at a control sample (``plant.payload``,
:class:`~voltage_asmc.model.perturbation.PlantEvent`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..config import Config, per_joint
from ..controllers import Controller, ControllerContext, Reference
from ..controllers.gains import build_controller
from ..errors import ConfigError, SimulationError
from ..model.motor import Motors
from ..model.perturbation import PlantEvent, payload_event, plant_robot
from ..model.plant import ElectricRobot, Plant
from ..model.robot import Robot
from ..results.metrics import compute_metrics
from ..results.result import Result
from ..signals.disturbance import Disturbance, make_disturbance
from ..signals.sensors import Sensors, make_sensors
from ..signals.trajectory import make_trajectory
from .load import resolved_dict

Progress = Callable[[int, int], None]


@dataclass
class Setup:
    """Everything a config builds, in data-flow order."""

    config: Config
    robot: Robot
    motors: Motors
    plant: Plant
    controller: Controller
    trajectory: Callable
    disturbance: Disturbance
    x0: np.ndarray
    #: what the controller measures (None: the plant's q, q_dot; ``sensors:``)
    sensors: Sensors | None = None
    #: plant changes during the run (``plant.payload``)
    events: list[PlantEvent] = field(default_factory=list)


def build(config: Config, robot: Robot | None = None) -> Setup:
    """config -> robot + motors -> plant, controller, reference, disturbance.

    ``robot``: the config's robot if already loaded (a sweep worker caches it).
    """
    src = config.source
    robot = Robot.from_config(config) if robot is None else robot
    n = robot.n
    try:
        motors = Motors.from_config(config.motors, n, file=src)
        traj = make_trajectory(config.trajectory, n, file=src)
        dist = make_disturbance(config.disturbance, n, file=src)
        q0 = per_joint(config.initial.q, n, "initial.q", file=src)
        v0 = per_joint(config.initial.q_dot, n, "initial.q_dot", file=src)
        i0 = per_joint(config.initial.Ia, n, "initial.Ia", file=src)
        ctx = ControllerContext(
            n, config.simulation.control_period, motors.U_max, tuple(robot.names)
        )
        controller = build_controller(config, ctx)
    except ConfigError as exc:
        raise exc.with_file(src) if src else exc from None
    _check_limits(robot, traj, q0, src)
    # the plant simulates the robot as changed by the 'plant:' section
    pc = config.plant
    try:
        plant = ElectricRobot(
            plant_robot(robot, pc, src),
            motors,
            per_joint(pc.friction_viscous, n, "plant.friction_viscous", file=src),
            per_joint(pc.friction_coulomb, n, "plant.friction_coulomb", file=src),
            pc.coulomb_smoothing,
        )
        events = [payload_event(plant.model, pc.payload, src)] if pc.payload else []
        Ts = config.simulation.control_period
        sensors = make_sensors(config.sensors, [j.type for j in robot.joints], Ts, src)
    except ConfigError as exc:
        raise exc.with_file(src) if src else exc from None
    x0 = plant.initial_state(q0, v0, {"Ia": i0})
    return Setup(config, robot, motors, plant, controller, traj, dist, x0, sensors, events)


def _check_limits(robot: Robot, traj, q0: np.ndarray, src) -> None:
    lo, hi = traj.bounds()
    for i, j in enumerate(robot.joints):
        if lo[i] < j.lower - 1e-12 or hi[i] > j.upper + 1e-12:
            raise ConfigError(
                f"the reference of joint '{j.name}' spans [{lo[i]:g}, {hi[i]:g}] {j.unit}, "
                f"outside its URDF limits [{j.lower:g}, {j.upper:g}]; change trajectory "
                f"amplitude/offset",
                "trajectory",
                src,
            )
        if not (j.lower - 1e-12 <= q0[i] <= j.upper + 1e-12):
            raise ConfigError(
                f"initial q of joint '{j.name}' = {q0[i]:g} {j.unit} is outside its limits "
                f"[{j.lower:g}, {j.upper:g}]",
                "initial.q",
                src,
            )


def run_loop(
    plant: Plant,
    controller: Controller,
    trajectory: Callable,
    disturbance: Disturbance,
    U_max: np.ndarray,
    x0: np.ndarray,
    duration: float,
    control_period: float,
    step: float,
    *,
    max_speed: float = 1e3,
    joint_names: list[str] | None = None,
    progress: Progress | None = None,
    log_every: int = 1,
    sensors: Sensors | None = None,
    delay_samples: int = 0,
    events: Sequence[PlantEvent] = (),
) -> tuple[np.ndarray, dict[str, np.ndarray], int]:
    """Run the sampled closed loop on any :class:`Plant`.

    The control samples k = 0, log_every, 2 log_every, ... and the last one are logged.

    Options beyond the paper (defaults: none of them):
        sensors: the controller sees ``sensors.measure(q, q_dot)`` instead of the
            plant's q, q_dot (logged as q_meas, q_dot_meas).
        delay_samples: D >= 0; the command computed at t_k is applied (clipped) on
            [t_{k+D}, t_{k+D+1}) (Remark 1); U = 0 before the first one arrives.
        events: plant changes, each applied at the first control sample t_k >= its
            time, before the controller reads that sample; undone first, so a run
            always starts on the nominal plant.

    Returns (t, signals, rk4_steps); signals has q, q_dot, the plant's extra
    states, q_d, q_d_dot, q_d_ddot, U_cmd, U, d and the controller's logged states.
    """
    n = plant.n
    names = joint_names or [f"joint{i + 1}" for i in range(n)]
    N = int(np.floor(duration / control_period + 1e-9))
    sub = int(round(control_period / step))
    h = control_period / sub
    every_k = max(1, int(log_every))
    logged = np.arange(0, N + 1, every_k)
    if logged[-1] != N:
        logged = np.append(logged, N)
    rows = len(logged)
    t_log = logged * control_period

    # The log is preallocated from the number of kept samples; the plant state is
    # logged as one row per sample and split into q, q_dot, extra... at the end.
    state_log = np.empty((rows, plant.state_size))
    U_cmd_log, U_log = np.empty((rows, n)), np.empty((rows, n))
    ctrl_log: dict[str, np.ndarray] = {}
    reserved = {"q", "q_dot", *plant.extra, "q_d", "q_d_dot", "q_d_ddot", "U_cmd", "U", "d"}
    reserved |= {"q_meas", "q_dot_meas"}
    meas_log = np.empty((rows, 2 * n)) if sensors is not None else None
    if sensors is not None:
        sensors.reset()
    # the FIFO of commands in flight: slot k % D holds the command of t_{k-D} (zero at first)
    fifo = np.zeros((delay_samples, n)) if delay_samples > 0 else None
    U_sat = np.zeros(n)
    for ev in reversed(list(events)):
        ev.undo()
    pending = sorted(events, key=lambda ev: ev.time)
    event_k = [int(np.ceil(ev.time / control_period - 1e-9)) for ev in pending]
    next_event = event_k[0] if pending else -1
    e = 0

    stepper = plant.rk4_stepper(np.asarray(x0, dtype=float), h, disturbance)
    x = stepper.x  # live view of the state, advanced in place
    U = np.zeros(n)
    U_hi = np.asarray(U_max, dtype=float)
    U_lo = -U_hi
    speed2 = max_speed**2
    report = max(1, (N + 1) // 200)
    needs_acc = controller.needs_acceleration
    shape = (n,)
    # The reference is a function of time only: evaluated in vectorised blocks.
    block = 1024
    kept = logged.tolist()

    r = 0  # next log row
    next_logged = kept[0]
    for k in range(N + 1):
        t = k * control_period
        j = k % block
        if j == 0:
            rq, rqd, rqdd, rqddd = trajectory(np.arange(k, min(k + block, N + 1)) * control_period)
        ref = Reference(rq[j], rqd[j], rqdd[j], rqddd[j])
        while k == next_event:  # a plant change takes effect from this sample on
            pending[e].apply()
            e += 1
            next_event = event_k[e] if e < len(pending) else -1
        if sensors is None:
            qv = x[: 2 * n].copy()  # the controller gets its own copies of the measurements
            q_m, v_m = qv[:n], qv[n:]
        else:
            q_m, v_m = sensors.measure(x[:n], x[n : 2 * n])
        acc = plant.acceleration(t, x.copy(), U, disturbance(t)) if needs_acc else None
        U_cmd = np.asarray(controller.compute(t, q_m, v_m, ref, acc), dtype=float)
        if U_cmd.shape != shape:
            raise SimulationError(
                f"controller '{controller.name}' returned shape {U_cmd.shape}, expected ({n},)",
                t,
            )
        if fifo is None:
            np.minimum(U_cmd, U_hi, out=U)  # |U| <= U_max (np.clip, without its overhead)
            np.maximum(U, U_lo, out=U)
        else:
            np.minimum(U_cmd, U_hi, out=U_sat)
            np.maximum(U_sat, U_lo, out=U_sat)
            slot = fifo[k % delay_samples]
            U[:] = slot  # the command of t_{k-D}
            slot[:] = U_sat

        if k == next_logged:
            state_log[r] = x
            U_cmd_log[r] = U_cmd
            U_log[r] = U
            if meas_log is not None:
                meas_log[r, :n] = q_m
                meas_log[r, n:] = v_m
            for name, val in controller.log_values().items():
                try:
                    ctrl_log[name][r] = val
                except KeyError:  # first time this state is seen
                    if name in reserved:
                        raise SimulationError(
                            f"controller state '{name}' clashes with a plant signal", t
                        ) from None
                    ctrl_log[name] = np.empty((rows, *np.shape(val)))
                    ctrl_log[name][r] = val
            r += 1
            next_logged = kept[r] if r < rows else -1

        if k == N:
            break
        stepper.set_input(U)
        stepper.advance(t, sub)
        # One dot product screens the state: x.x <= max_speed^2 means every entry is
        # finite and every |q_dot| <= max_speed; otherwise look closely.
        if not x.dot(x) <= speed2:
            _check_state(x, n, t + control_period, max_speed, names)
        if progress is not None and k % report == 0:
            progress(k, N)
    if progress is not None:
        progress(N, N)

    log: dict[str, np.ndarray] = {"q": state_log[:, :n], "q_dot": state_log[:, n : 2 * n]}
    for i, name in enumerate(plant.extra):
        log[name] = state_log[:, (2 + i) * n : (3 + i) * n]
    q_d, q_d_dot, q_d_ddot, _ = trajectory(t_log)
    log.update(q_d=q_d, q_d_dot=q_d_dot, q_d_ddot=q_d_ddot, U_cmd=U_cmd_log, U=U_log)
    if meas_log is not None:
        log.update(q_meas=meas_log[:, :n], q_dot_meas=meas_log[:, n:])
    log["d"] = disturbance(t_log)
    log.update(ctrl_log)
    return t_log, log, N * sub


def _check_state(x: np.ndarray, n: int, t: float, max_speed: float, names: list[str]) -> None:
    v = x[n : 2 * n]
    if np.isfinite(x).all() and np.abs(v).max() <= max_speed:
        return
    bad = ~np.isfinite(x)
    if bad.any():
        i = int(np.flatnonzero(bad)[0]) % n
        what = "a state became NaN or infinite"
    else:
        i = int(np.argmax(np.abs(v)))
        what = f"|q_dot| = {abs(v[i]):.3g} exceeds simulation.max_speed = {max_speed:g}"
    raise SimulationError(
        f"the simulation diverged at t = {t:.4f} s in joint '{names[i]}': {what}. "
        f"Lower the gains, shorten simulation.step, or check the motor constants.",
        t,
        names[i],
    )


def _units(result_signals, robot_units: list[str], plant: Plant, controller: Controller):
    qu = robot_units
    units: dict[str, list[str]] = {
        "q": qu,
        "q_dot": [f"{u}/s" for u in qu],
        "q_d": qu,
        "q_d_dot": [f"{u}/s" for u in qu],
        "q_d_ddot": [f"{u}/s^2" for u in qu],
        "U_cmd": ["V"] * len(qu),
        "U": ["V"] * len(qu),
        "d": ["V"] * len(qu),
        "q_meas": qu,
        "q_dot_meas": [f"{u}/s" for u in qu],
    }
    for name, u in plant.extra.items():
        units[name] = [u] * len(qu)
    for name in result_signals:
        if name not in units:
            template = controller.logged.get(name, "-")
            units[name] = [template.format(q=u) for u in qu]
    return units


def _run_setup(setup: Setup, progress: Progress | None):
    sim = setup.config.simulation
    return run_loop(
        setup.plant,
        setup.controller,
        setup.trajectory,
        setup.disturbance,
        setup.motors.U_max,
        setup.x0,
        sim.duration,
        sim.control_period,
        sim.step,
        max_speed=sim.max_speed,
        joint_names=setup.robot.names,
        progress=progress,
        log_every=sim.log_every,
        sensors=setup.sensors,
        delay_samples=sim.delay_samples,
        events=setup.events,
    )


def simulate(config: Config | Setup, progress: Progress | None = None) -> Result:
    """Run the config's closed loop; return a :class:`Result` with metrics.

    Raises:
        ConfigError: the config cannot be built (bad robot, lengths, limits).
        SimulationError: the run diverged (says when and in which joint).
    """
    setup = config if isinstance(config, Setup) else build(config)
    cfg = setup.config
    setup.controller.reset()
    start = time.perf_counter()
    try:
        t, signals, steps = _run_setup(setup, progress)
    except SimulationError as exc:
        if cfg.source is None:
            raise
        raise SimulationError(f"{cfg.source}: {exc}", exc.time, exc.joint) from None
    wall = time.perf_counter() - start
    metrics = compute_metrics(
        t,
        signals["q"],
        signals["q_d"],
        signals["U"],
        signals["U_cmd"],
        setup.motors.U_max,
        cfg.metrics.steady_after,
    )
    metrics.update(
        joint_names=setup.robot.names,
        controller=setup.controller.name,
        wall_time_s=wall,
        steps=steps,
    )
    return Result(
        t=t,
        signals=signals,
        units=_units(signals, [j.unit for j in setup.robot.joints], setup.plant, setup.controller),
        joint_names=setup.robot.names,
        joint_types=[j.type for j in setup.robot.joints],
        controller=setup.controller.name,
        config=resolved_dict(cfg),
        metrics=metrics,
    )
