"""Gain tuning with Optuna (Section VII: "gains are tuned by hand").

``voltage-asmc tune CONFIG`` minimises a cost over the controller gains named in
the config's ``tune:`` section (:class:`~voltage_asmc.config.TuneConfig`)::

    tune:
      params:                                   # controller.<gain>: range
        controller.lambda: {low: 1, high: 50, log: true}
        controller.terms: {low: 2, high: 8, type: int}
      weights: {iae: 1.0, effort: 0.2, chattering: 0.2}
      trials: 40                                # default of --trials
      seed: 0                                   # default of --seed
      startup_trials: 10                        # random trials before TPE models the cost
      duration: 4.0                             # [s] tuning runs (default: simulation.duration)
      penalty: 1000.0                           # cost of a failed trial

The cost. A trial runs the config with its gains for ``tune.duration``; per
joint j it measures (:mod:`voltage_asmc.results.metrics`)

* ``iae_j`` = integral of |e_j| dt [rad s or m s],
* ``effort_j`` = rms(U_j) / U_max_j, the applied voltage's RMS as a share of
  the limit [-],
* ``chattering_j`` = total variation of the applied U_j per second [V/s].

Each term is divided by its value for the *reference* gains: ``tune.reference``
if the config gives it (``best.yaml`` does), else the config's own gains,
measured as trial 0 (enqueued before any sampled trial). A normalised term is
therefore dimensionless (joints in rad and in m can be added) and equal to 1 at
the reference, so the weights are comparable: each prices a *relative* change
of its term. The cost is the weighted sum over joints, divided by n::

    J = (1/n) sum_j [ w_iae iae_j / iae_j_ref + w_effort effort_j / effort_j_ref
                      + w_chattering chattering_j / chattering_j_ref ]

so J(reference) = w_iae + w_effort + w_chattering and a lower J beats it. With
the default weights (1, 0.2, 0.2) halving the IAE (-0.5) is worth a 3.5-fold
effort (+0.2 x 2.5). A trial that fails (the run diverges, or any other error)
costs ``tune.penalty`` and is recorded with state ``failed`` and its error.

Engine. Trials are evaluated in batches on the sweep engine
(:func:`voltage_asmc.studies.sweep.run_tasks`: joblib process workers or a Dask
cluster, each trial one :func:`~voltage_asmc.studies.sweep.run_one` task):
``study.ask()`` ``jobs`` trials, run them in parallel, ``study.tell()`` them in
trial order. The sampler is ``TPESampler(seed=seed)``; as nothing depends on
which worker finishes first, the same seed and the same ``jobs`` give the same
trials (serially and in parallel). ``storage`` is an Optuna RDB URL
(``sqlite:///tune.db``): the study (named after the config file) is kept there
and a second run with the same URL continues it up to ``trials`` finished
trials, its sampler seeded with ``seed + trials already in the study`` (the
seed alone would redo the first random trials): a resumed study is valid and
reproducible, but not the same trials as an uninterrupted run. Trials a killed
run left unfinished are marked ``fail`` and not counted.
"""

from __future__ import annotations

import copy
import csv
import hashlib
import io
import json
import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..config import (
    Config,
    TuneConfig,
    TuneRange,
    apply_overrides,
    per_joint,
    read_config_data,
)
from ..controllers.gains import controller_params
from ..errors import ConfigError, VoltageAsmcError
from ..results.atomic import atomic_dir
from ..sim.load import config_from_dict, resolved_dict
from .sweep import Task, cached_robot, connect, run_one, run_tasks

TERMS = ("iae", "effort", "chattering")
DURATION = "simulation.duration"


class TuneInterrupted(VoltageAsmcError):
    """Ctrl-C during a tuning (exit code 130)."""

    exit_code = 130

    def __init__(self, storage: str | None) -> None:
        where = (
            f"the finished trials are in {storage}; continue with the same --storage"
            if storage
            else "nothing was written (pass --storage to keep the trials)"
        )
        super().__init__(f"interrupted; {where}")


# ----------------------------------------------------------------- the cost


@dataclass
class TrialCost:
    """A trial's cost: the joint means of the normalised terms, J, and the run status."""

    iae: float
    effort: float
    chattering: float
    cost: float
    status: str  # 'ok' | 'failed'
    error: str = ""
    raw: dict[str, list[float]] = field(default_factory=dict)  # per-joint raw terms


def raw_terms(metrics: dict[str, float], joints: list[str], U_max: np.ndarray) -> dict:
    """Per-joint raw terms from :func:`~voltage_asmc.studies.sweep.run_one` metric columns
    (``<metric>_<joint>``): iae [q-unit s], effort = rms_voltage / U_max [-],
    chattering [V/s]."""
    col = {m: np.array([metrics[f"{m}_{j}"] for j in joints]) for m in ("iae", "rms_voltage")}
    chat = np.array([metrics[f"chattering_{j}"] for j in joints])
    return {"iae": col["iae"], "effort": col["rms_voltage"] / U_max, "chattering": chat}


def trial_cost(
    result: dict[str, Any],
    joints: list[str],
    U_max: np.ndarray,
    reference: dict[str, np.ndarray],
    tune: TuneConfig,
) -> TrialCost:
    """J of one run_one result (see the module docstring); ``tune.penalty`` if it failed."""
    if result["status"] == "ok":
        raw = raw_terms(result["metrics"], joints, U_max)
        with np.errstate(divide="ignore", invalid="ignore"):  # a zero-weight term may be 0/0
            norm = {k: float(np.mean(raw[k] / reference[k])) for k in TERMS}
        weights = tune.weights.model_dump()
        cost = sum(weights[k] * norm[k] for k in TERMS if weights[k] > 0)
        if math.isfinite(cost):
            return TrialCost(
                **norm, cost=cost, status="ok", raw={k: raw[k].tolist() for k in TERMS}
            )
        error = f"non-finite cost {cost!r}"
    else:
        error = result["error"]
    nan = float("nan")
    return TrialCost(nan, nan, nan, tune.penalty, "failed", error)


def _reference_of(raw: dict, joints: list[str], tune: TuneConfig, file: Path | None) -> dict:
    """The reference terms; a weighted one must be > 0 on every joint (it divides)."""
    ref = {k: np.asarray(raw[k], dtype=float) for k in TERMS}
    for k in TERMS:
        if getattr(tune.weights, k) == 0:
            continue
        zero = [j for j, v in zip(joints, ref[k], strict=True) if not v > 0]
        if zero:
            raise ConfigError(
                f"the config's own gains give {k} = 0 on joint(s) {', '.join(zero)}, so that "
                f"term cannot be normalised; give tune.reference.{k} explicitly",
                "tune.reference",
                file,
            )
    return ref


# ----------------------------------------------------------------- the study


@dataclass
class TuneOutcome:
    """What :func:`run_tuning` did."""

    out_dir: Path
    trials: int
    failed: int
    baseline: TrialCost | None
    best: TrialCost
    best_number: int
    best_params: dict[str, Any]
    reference: dict[str, list[float]]
    baseline_params: dict[str, Any] = field(default_factory=dict)


def _require_optuna() -> None:
    try:
        import optuna  # noqa: F401
    except ImportError:
        raise ConfigError("tune needs Optuna: pip install 'voltage-asmc[tune]'", "tune") from None


def _load(config: str | Path) -> tuple[Path, dict, Config]:
    file = Path(config).resolve()
    data = read_config_data(file)
    cfg = config_from_dict(data, file)
    if cfg.tune is None:
        raise ConfigError(
            "no 'tune:' section: name the gains to tune, e.g. "
            "tune: {params: {controller.lambda: {low: 1, high: 50, log: true}}}",
            "tune",
            file,
        )
    return file, data, cfg


def _distributions(ranges: dict[str, TuneRange]) -> dict:
    from optuna.distributions import FloatDistribution, IntDistribution

    return {
        key: IntDistribution(int(r.low), int(r.high), log=r.log)
        if r.type == "int"
        else FloatDistribution(r.low, r.high, log=r.log)
        for key, r in ranges.items()
    }


def _own_gains(cfg: Config, ranges: dict[str, TuneRange]) -> dict[str, Any]:
    """The config's own value of each tuned gain (the baseline trial)."""
    gains = controller_params(cfg).model_dump(mode="json", by_alias=True)
    out = {}
    for key, r in ranges.items():
        value = gains[key.split(".", 1)[1]]
        if isinstance(value, list):
            if len(set(value)) != 1:
                raise ConfigError(
                    f"'{key}' is per joint in the config ({value}); tuning sets one value for "
                    f"every joint, so give a scalar there",
                    f"tune.params.{key}",
                    cfg.source,
                )
            value = value[0]
        out[key] = int(value) if r.type == "int" else float(value)
    return out


def _identity(cfg: Config) -> str:
    """What a resumed study must share with this run (config minus trials and seed)."""
    data = resolved_dict(cfg)
    data["tune"] = {k: v for k, v in data["tune"].items() if k not in ("trials", "seed")}
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()


def _open_study(file: Path, cfg: Config, storage: str | None, seed: int):
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    sampler = optuna.samplers.TPESampler(seed=seed, n_startup_trials=cfg.tune.startup_trials)
    try:
        study = optuna.create_study(
            study_name=f"voltage-asmc:{file.stem}",
            storage=storage,
            sampler=sampler,
            direction="minimize",
            load_if_exists=True,
        )
    except (ImportError, ValueError, optuna.exceptions.OptunaError) as exc:
        raise ConfigError(
            f"cannot open the Optuna storage {storage!r}: {exc}", "--storage"
        ) from None
    except Exception as exc:  # SQLAlchemy's errors (bad URL, unwritable file)
        raise ConfigError(
            f"cannot open the Optuna storage {storage!r}: {type(exc).__name__}: {exc}",
            "--storage",
        ) from None
    existing = len(study.get_trials(deepcopy=False))
    if existing:  # a resumed study: a fresh stream, else it would redo the first trials
        study.sampler = optuna.samplers.TPESampler(
            seed=seed + existing, n_startup_trials=cfg.tune.startup_trials
        )
    ident = _identity(cfg)
    old = study.user_attrs.get("identity")
    if old is None:
        study.set_user_attr("identity", ident)
        study.set_user_attr("config", str(file))
    elif old != ident:
        raise ConfigError(
            f"the study '{study.study_name}' in {storage} was made with a different config "
            f"(or tune: section; only trials and seed may change); use another --storage",
            "--storage",
            file,
        )
    return study


def run_tuning(
    config: str | Path,
    trials: int | None = None,
    *,
    jobs: int = 1,
    storage: str | None = None,
    seed: int | None = None,
    out_dir: str | Path | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> TuneOutcome:
    """Tune the gains of ``config``'s ``tune:`` section; write DIR/trials.csv, best.yaml.

    Args:
        trials: finished trials in the study, the baseline included (default tune.trials).
        jobs: trials asked and run at a time (local processes, or Dask tasks).
        storage: Optuna RDB URL to keep and resume the study (default: in memory).
        seed: TPE sampler seed (default tune.seed).
        out_dir: output folder (default ``<output.dir>-tune``).
        scheduler: Dask scheduler address instead of local processes.

    Raises:
        ConfigError: no or a bad ``tune:`` section, a bad storage, or reference
            gains that cannot be normalised (they fail, or give a zero term).
    """
    _require_optuna()
    from optuna.trial import TrialState

    file, data, cfg = _load(config)
    tune = cfg.tune
    trials = tune.trials if trials is None else trials
    seed = tune.seed if seed is None else seed
    if trials < 1 or jobs < 1:
        raise ConfigError("--trials and --jobs must be >= 1", "--trials")
    ranges = tune.ranges(file)
    dists = _distributions(ranges)
    robot = cached_robot(cfg)
    joints, n = robot.names, robot.n
    U_max = per_joint(cfg.motors.U_max, n, "motors.U_max", file=file)
    reference = None
    if tune.reference is not None:
        reference = {
            k: per_joint(getattr(tune.reference, k), n, f"tune.reference.{k}", file=file)
            for k in TERMS
        }
    out = Path(out_dir) if out_dir is not None else _default_out(cfg)
    fixed = {DURATION: tune.duration} if tune.duration is not None else {}
    own = _own_gains(cfg, ranges)
    client = connect(scheduler) if scheduler else None
    try:
        study = _open_study(file, cfg, storage, seed)
        # trials a killed run left RUNNING are given up (one tune process per study)
        for t in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
            study.tell(t.number, state=TrialState.FAIL)
        if reference is None and "reference" in study.user_attrs:
            reference = {k: np.asarray(v) for k, v in study.user_attrs["reference"].items()}
        has_baseline = any(
            t.user_attrs.get("baseline")
            for t in study.get_trials(
                deepcopy=False, states=(TrialState.COMPLETE, TrialState.WAITING)
            )
        )
        if not has_baseline:
            with warnings.catch_warnings():  # an own gain outside its range is still tried
                warnings.simplefilter("ignore")
                study.enqueue_trial(own, user_attrs={"baseline": True})

        def finished() -> int:
            return len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))

        done = finished()
        if progress is not None:
            progress(min(done, trials), trials)
        while done < trials:
            # without a reference the baseline runs alone first: it normalises the others
            size = 1 if reference is None else min(jobs, trials - done)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                batch = [study.ask(dists) for _ in range(size)]
            tasks = [Task(t.number, data, str(file), {**t.params, **fixed}) for t in batch]
            results = {r["run_id"]: r for r in run_tasks(tasks, jobs, client)}
            if reference is None:
                first = results[batch[0].number]
                if first["status"] != "ok":
                    study.tell(batch[0].number, state=TrialState.FAIL)
                    raise ConfigError(
                        f"the config's own gains, the reference of the cost, fail in a tuning "
                        f"run ({' '.join(first['error'].split())}); change them or give "
                        f"tune.reference",
                        "tune",
                        file,
                    )
                raw = raw_terms(first["metrics"], joints, U_max)
                reference = _reference_of(raw, joints, tune, file)
                study.set_user_attr("reference", {k: reference[k].tolist() for k in TERMS})
            for t in batch:  # in trial order: the study does not depend on who finished first
                c = trial_cost(results[t.number], joints, U_max, reference, tune)
                for k in (*TERMS, "status", "error"):
                    t.set_user_attr(k, getattr(c, k))
                study.tell(t, c.cost)
            done = finished()
            if progress is not None:
                progress(min(done, trials), trials)
    finally:
        if client is not None:
            client.close()
    return _write(out, study, file, data, cfg, ranges, reference)


def _default_out(cfg: Config) -> Path:
    """``<output.dir>-tune``, beside the folder ``simulate`` writes."""
    target = cfg.resolve_path(cfg.output.dir)
    return target.with_name(f"{target.name}-tune")


def _cost_of(t) -> TrialCost:
    a = t.user_attrs
    return TrialCost(
        a.get("iae", math.nan),
        a.get("effort", math.nan),
        a.get("chattering", math.nan),
        t.value,
        a.get("status", "ok"),
        a.get("error", ""),
    )


def _write(out: Path, study, file: Path, data: dict, cfg: Config, ranges, reference) -> TuneOutcome:
    from optuna.trial import TrialState

    all_trials = study.get_trials(deepcopy=False)
    complete = [t for t in all_trials if t.state == TrialState.COMPLETE]
    best_t = min(complete, key=lambda t: (t.value, t.number))
    base_t = next((t for t in complete if t.user_attrs.get("baseline")), None)
    ref = {k: [float(x) for x in reference[k]] for k in TERMS}
    header = ["number", *ranges, *TERMS, "cost", "state", "baseline", "error"]
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    for t in all_trials:
        state = (
            t.user_attrs.get("status", "ok")
            if t.state == TrialState.COMPLETE
            else (t.state.name.lower())
        )
        row = [t.number, *(t.params.get(k, "") for k in ranges)]
        row += [repr(float(t.user_attrs.get(k, math.nan))) for k in TERMS]
        row += ["" if t.value is None else repr(float(t.value)), state]
        row += [str(bool(t.user_attrs.get("baseline"))).lower()]
        row += [" ".join(str(t.user_attrs.get("error", "")).split())]
        writer.writerow(row)
    best = _cost_of(best_t)
    base = _cost_of(base_t) if base_t is not None else None
    text = _best_yaml(file, data, cfg, best_t, best, base, ref, len(complete))
    with atomic_dir(out) as tmp:
        (tmp / "trials.csv").write_text(buf.getvalue())
        (tmp / "best.yaml").write_text(text)
    return TuneOutcome(
        Path(out).resolve(),
        len(complete),
        sum(t.user_attrs.get("status") == "failed" for t in complete),
        base,
        best,
        best_t.number,
        dict(best_t.params),
        ref,
        dict(base_t.params) if base_t is not None else {},
    )


def best_data(file: Path, data: dict, cfg: Config, params: dict, reference: dict) -> dict:
    """The config data with ``params`` applied, its paths made absolute (it is
    written elsewhere) and ``tune.reference`` set, so that its cost is reproducible."""
    best = apply_overrides(data, params, file)
    if cfg.robot.urdf is not None:
        best["robot"]["urdf"] = str(cfg.resolve_path(cfg.robot.urdf))
    target = cfg.resolve_path(cfg.output.dir)
    best.setdefault("output", {})["dir"] = str(target.with_name(f"{target.name}-tuned"))
    best["tune"] = {**copy.deepcopy(best["tune"]), "reference": reference}
    return best


def _best_yaml(file, data, cfg, best_t, best: TrialCost, base, ref, count) -> str:
    body = yaml.safe_dump(best_data(file, data, cfg, dict(best_t.params), ref), sort_keys=False)
    vs = f" (config's own gains: {base.cost:.6g})" if base is not None else ""
    dur = cfg.tune.duration or cfg.simulation.duration
    return (
        f"# voltage-asmc tune {file}: best of {count} trials (trial {best_t.number}),\n"
        f"# cost {best.cost:.6g}{vs} on {dur:g} s tuning runs.\n"
        f"# A ready config: voltage-asmc simulate best.yaml (full simulation.duration).\n" + body
    )


def evaluate(config: str | Path, reference: dict | None = None) -> TrialCost:
    """The cost of a config's own gains as :func:`run_tuning` computes it (a tuning
    run of ``tune.duration``, normalised by ``tune.reference`` or ``reference``)."""
    file, data, cfg = _load(config)
    tune = cfg.tune
    robot = cached_robot(cfg)
    U_max = per_joint(cfg.motors.U_max, robot.n, "motors.U_max", file=file)
    if reference is None:
        if tune.reference is None:
            raise ConfigError("evaluate needs tune.reference (or a reference)", "tune", file)
        reference = {k: getattr(tune.reference, k) for k in TERMS}
    ref = {k: per_joint(v, robot.n, f"tune.reference.{k}", file=file) for k, v in reference.items()}
    fixed = {DURATION: tune.duration} if tune.duration is not None else {}
    result = run_one(Task(0, data, str(file), fixed))
    return trial_cost(result, robot.names, U_max, ref, tune)
