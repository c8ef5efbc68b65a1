"""Reading result folders back: the one reader of ``report``, ``animate`` and ``load_result``.

Everything read from a result folder (a run's ``config.yaml``, ``metrics.json`` and
``timeseries.npz``, a comparison's ``comparison.csv`` and controller folders, a sweep's
``sweep.yaml`` and ``sweep.csv``, :mod:`.reading_tables`) goes through this module,
which checks what it loads before anything is drawn: a file that is missing, is not
what its name says, has the wrong type of content, holds arrays of different lengths
or of another joint count than ``config.yaml``, or a table with damaged rows is a
:class:`ResultError` (exit code 2) naming the file and what is wrong with it.

Two levels: :func:`read_run` checks what every result holds (each file parses, has
the right types, and the arrays agree in length and joint count with each other and
with ``config.yaml``; a config with a ``robot:`` section, as every run of the
command line writes, is checked field by field as a config); with ``complete`` (the
report and the animation) also the signals and metrics a simulated run always has.
The rule is the same for every file: a folder is read whole or refused. There is no
report "anyway" of a partly readable folder; the optional parts (``figures/``,
``animation.html``, ``summary.md``, ``summary.png``) may be absent.
"""

from __future__ import annotations

import csv
import json
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ConfigError, ResultError, echo, option
from .metrics import METRICS, metrics_from_json
from .outputs import read_manifest

#: the files of a run's folder
RUN_FILES = ("config.yaml", "metrics.json", "timeseries.npz")
#: the signals every run logs (:mod:`voltage_asmc.sim.log`), time first, joint last
REQUIRED_SIGNALS = ("q", "q_dot", "q_d", "q_d_dot", "q_d_ddot", "U_cmd", "U", "d")
#: the largest metadata or table file read [bytes]; results' own are a few kB to MB
MAX_TEXT_BYTES = 256 << 20


@dataclass
class RunFiles:
    """The checked content of a run's folder.

    Attributes:
        config: ``config.yaml`` as plain data (it loads as a config).
        metrics: ``metrics.json``.
        t: Sample times [s], shape (N,).
        signals: name -> array (N, ..., n).
        meta: ``units``, ``joint_names``, ``joint_types``, ``controller`` of the npz.
    """

    config: dict[str, Any]
    metrics: dict[str, Any]
    t: np.ndarray
    signals: dict[str, np.ndarray]
    meta: dict[str, Any]


def _fail(path: Path, reason: str) -> ResultError:
    return ResultError(reason, None, path)


def read_text(path: Path) -> str:
    """The text of a result's file (UTF-8), or the error that says why it cannot be read."""
    if not path.is_file():
        what = "is not a file" if path.exists() else "is missing"
        raise _fail(path, f"{what}; the folder is not a complete voltage-asmc result")
    if path.stat().st_size > MAX_TEXT_BYTES:
        raise _fail(path, f"is larger than {MAX_TEXT_BYTES >> 20} MB; not a file this tool wrote")
    try:
        return path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise _fail(path, f"is not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise _fail(path, f"cannot be read: {exc.strerror}") from None


# ------------------------------------------------------------------ folders


def folder_kind(folder: str | Path) -> str:
    """``"run"``, ``"compare"`` or ``"sweep"`` (by the manifest, else by the files).

    Raises:
        ResultError: the folder does not exist, is a file, or holds no result.
    """
    folder = Path(folder)
    if not folder.exists():
        raise _fail(folder, "no such folder; give a folder written by simulate, compare or sweep")
    if not folder.is_dir():
        raise _fail(folder, "is a file, not a result folder (simulate, compare or sweep write one)")
    kind = (read_manifest(folder) or {}).get("kind")
    if kind in ("compare", "sweep"):
        return kind
    if (folder / "comparison.csv").is_file():
        return "compare"
    if (folder / "sweep.yaml").is_file():
        return "sweep"
    if kind == "tune":
        raise _fail(folder, "is a tune result (trials.csv, best.yaml); it has no report or "
                    "animation: run simulate on its best.yaml")  # fmt: skip
    missing = [name for name in RUN_FILES if not (folder / name).is_file()]
    if missing:
        raise _fail(folder, f"not a voltage-asmc result folder (a run, a comparison or a "
                    f"sweep): {', '.join(missing)} missing")  # fmt: skip
    return "run"


def csv_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    """(header, rows) of a CSV file of this tool; an empty or non-CSV file is refused."""
    text = read_text(path)
    try:
        lines = list(csv.reader(text.splitlines()))
    except csv.Error as exc:
        raise _fail(path, f"is not CSV ({exc})") from None
    if not lines or not lines[0]:
        raise _fail(path, "is empty (no header)")
    return lines[0], lines[1:]


def comparison_controllers(folder: Path) -> list[str]:
    """The controllers a comparison folder names (its rows; no check)."""
    try:
        _, rows = csv_rows(folder / "comparison.csv")
    except ResultError:
        return []
    return list(dict.fromkeys(r[2] for r in rows if len(r) > 2))


def run_folder(folder: str | Path, command: str) -> Path:
    """``folder`` if it is one run's folder; else the error that says what it is and what
    ``command`` (``animate``, ``load_result``) takes instead."""
    folder = Path(folder)
    kind = folder_kind(folder)
    if kind == "compare":
        names = ", ".join(comparison_controllers(folder)) or "one per controller"
        raise _fail(folder, f"is a comparison folder; {command} takes one controller's folder "
                    f"inside it ({names})")  # fmt: skip
    if kind == "sweep":
        keep = option("--keep-timeseries", "keep_timeseries=True")
        raise _fail(folder, f"is a sweep folder; {command} takes one run's folder: run the "
                    f"sweep with {keep} and give runs/<id>/")  # fmt: skip
    return folder


# ------------------------------------------------------------------ one run


def read_yaml_mapping(path: Path) -> dict[str, Any]:
    """A YAML file of a result (bounded, duplicate keys refused) whose top is a mapping."""
    from ..config.yaml_reader import load_yaml_file

    read_text(path)  # missing, too large or not text: said the same way for every file
    try:
        data = load_yaml_file(path)
    except ConfigError as exc:
        raise _fail(path, exc.reason) from None
    if data is None:
        raise _fail(path, "is empty; it must hold a mapping of sections")
    if not isinstance(data, dict):
        raise _fail(path, f"must hold a mapping of sections, got {type(data).__name__}")
    return data


def read_config_file(path: Path, complete: bool = True) -> dict[str, Any]:
    """A result's ``config.yaml``: a mapping that loads as a config (every field
    checked); without ``complete``, one without a ``robot:`` section (a Result made in
    Python with a partial config) is only checked to be a mapping of mappings."""
    from ..config import parse_config
    from ..controllers import gains
    from ..signals import SECTIONS

    data = read_yaml_mapping(path)
    if not complete and "robot" not in data:
        for key, value in data.items():
            if not isinstance(value, dict | None):
                raise ResultError(f"must be a section (a mapping), got {echo(value)}", key, path)
        return data
    try:  # the checks of voltage_asmc.sim.load.config_from_dict (a layer above)
        cfg = parse_config(data, path)
        for section, registry in SECTIONS.items():
            registry.params(getattr(cfg, section), cfg.source)
        gains.check_gains(cfg)
    except ConfigError as exc:
        raise ResultError(exc.reason, exc.field, path) from None
    return data


def _numbers(value: Any, missing: bool = False) -> bool:
    """A list of numbers (``missing``: ``null`` items allowed, a metric a run cannot give)."""
    return isinstance(value, list) and all(
        (isinstance(v, int | float) and not isinstance(v, bool)) or (missing and v is None)
        for v in value
    )


def read_metrics(path: Path, joints: list[str], complete: bool = True) -> dict[str, Any]:
    """A run's ``metrics.json``: a mapping with each metric (every one of
    :data:`METRICS` if ``complete``) a list of numbers, one per joint of ``joints``,
    and the same joint names. A ``null`` item (a metric the run cannot give, its reason
    under ``not_available``) is NaN in the mapping returned."""
    try:
        data = json.loads(read_text(path))
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno}, column {exc.colno}"
        raise _fail(path, f"is not JSON: {exc.msg} at {where}") from None
    if not isinstance(data, dict):
        raise _fail(path, f"must hold a JSON object, got {type(data).__name__}")
    names = data.get("joint_names", joints)
    if names != joints:
        raise _fail(path, f"joint_names {echo(names)} differ from the time series' {joints}")
    for key in METRICS:
        value = data.get(key)
        if value is None and not complete and key not in data:
            continue
        if value is None:
            raise _fail(path, f"metric '{key}' is missing")
        if not _numbers(value, missing=True) or len(value) != len(joints):
            raise _fail(path, f"metric '{key}' must be a list of {len(joints)} numbers (one "
                        f"per joint), got {echo(value)}")  # fmt: skip
    if not isinstance(data.get("controller", ""), str):
        raise _fail(path, f"'controller' must be a name, got {echo(data['controller'])}")
    return metrics_from_json(data)


def _meta(path: Path, raw: Any) -> dict[str, Any]:
    try:
        meta = json.loads(str(raw))
    except json.JSONDecodeError:
        meta = None
    if not isinstance(meta, dict):
        raise _fail(path, "its _meta entry is not the JSON object this tool writes")
    joints = meta.get("joint_names")
    if not (isinstance(joints, list) and joints and all(isinstance(j, str) for j in joints)):
        raise _fail(path, f"_meta joint_names must be a list of names, got {echo(joints)}")
    n = len(joints)
    types = meta.get("joint_types")
    if not (isinstance(types, list) and len(types) == n and all(isinstance(k, str) for k in types)):
        raise _fail(path, f"_meta joint_types must be {n} names, got {echo(types)}")
    units = meta.get("units")
    if not isinstance(units, dict) or not all(
        isinstance(u, list) and len(u) == n and all(isinstance(x, str) for x in u)
        for u in units.values()
    ):
        raise _fail(path, f"_meta units must map signals to {n} unit names, got {echo(units)}")
    if not isinstance(meta.get("controller"), str):
        raise _fail(path, f"_meta controller must be a name, got {echo(meta.get('controller'))}")
    return meta


#: bytes read at a time when a member is checked without being kept
_CHUNK = 1 << 22


def _checked_member(zf: zipfile.ZipFile, key: str) -> np.ndarray:
    """Member ``key`` of an npz read through to its end (the zip's CRC checks every byte)
    without keeping it: a stand-in of its dtype and shape that holds no data (strides 0),
    so that a run's folder is checked in memory that does not grow with its length."""
    with zf.open(f"{key}.npy") as f:
        version = np.lib.format.read_magic(f)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(f)
        else:
            shape, _, dtype = np.lib.format.read_array_header_2_0(f)
        if dtype.hasobject:
            raise ValueError("Object arrays cannot be loaded when allow_pickle=False")
        need, got = int(np.prod(shape)) * dtype.itemsize, 0
        while chunk := f.read(_CHUNK):
            got += len(chunk)
    if got != need:
        raise ValueError(f"member '{key}' holds {got} bytes of data, its header says {need}")
    return np.lib.stride_tricks.as_strided(np.zeros(1, dtype), shape, (0,) * len(shape))


def read_timeseries(
    path: Path, complete: bool = True, signals: bool = True
) -> tuple[np.ndarray, dict[str, np.ndarray], dict[str, Any]]:
    """A run's ``timeseries.npz``: (t, signals, meta), every array numeric, each signal
    of shape (N, ..., n) with N samples of increasing t (and, if ``complete``, every
    signal of :data:`REQUIRED_SIGNALS`). ``signals=False``: every member is checked the
    same, but the signals are not kept (``{}``; a report needs t and the meta alone)."""
    if not path.is_file():
        raise _fail(path, "is missing; the folder is not a complete voltage-asmc result")
    if not zipfile.is_zipfile(path):  # else numpy's message speaks of pickled data
        raise _fail(path, "is not an npz archive (this tool writes a zip of .npy arrays; "
                    "this file is not a zip archive)")  # fmt: skip
    try:
        with np.load(path, allow_pickle=False) as z:
            kept = set(z.files) if signals else {"t", "_meta"}
            arrays = {k: z[k] if k in kept else _checked_member(z.zip, k) for k in z.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as exc:
        reason = " ".join(str(exc).split()) or type(exc).__name__
        if "pickle" in reason:  # numpy's hint (allow_pickle) misleads: no result pickles
            reason = "a member holds Python objects, not the numeric arrays this tool writes"
        raise _fail(path, f"is not a readable npz archive ({reason})") from None
    if not arrays:
        raise _fail(path, "holds no arrays")
    for key, arr in arrays.items():
        if not isinstance(arr, np.ndarray):  # a member that is not an .npy file
            raise _fail(path, f"is not a readable npz archive (member '{key}' is not an array)")
    for key in ("t", "_meta", *(REQUIRED_SIGNALS if complete else ())):
        if key not in arrays:
            logged = ", ".join(REQUIRED_SIGNALS)
            raise _fail(path, f"lacks the array '{key}' (every run logs {logged})")
    meta = _meta(path, arrays.pop("_meta"))
    n = len(meta["joint_names"])
    t = arrays.pop("t")
    for key, arr in {"t": t, **arrays}.items():
        if arr.dtype.kind not in "fiu":
            raise _fail(path, f"array '{key}' holds {arr.dtype} data, not numbers")
    if t.ndim != 1 or len(t) == 0:
        raise _fail(path, f"array 't' must be a non-empty list of times, got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise _fail(path, "array 't' must hold finite, increasing times")
    for key, arr in arrays.items():
        if arr.ndim < 2 or arr.shape[0] != len(t) or arr.shape[-1] != n:
            raise _fail(path, f"array '{key}' has shape {arr.shape}; it must be ({len(t)}, ..., "
                        f"{n}): as many samples as 't' and one column per joint")  # fmt: skip
    return t.astype(float, copy=False), (arrays if signals else {}), meta


def read_run(folder: str | Path, complete: bool | None = True, signals: bool = True) -> RunFiles:
    """Every file of a run's folder, checked and consistent with each other.

    ``complete``: also every signal and metric of a simulated run (the report and the
    animation need them); ``None``: if ``config.yaml`` has a ``robot:`` section (a run
    of ``simulate``, ``compare`` or ``sweep``), not for a Result made by hand in Python.
    ``signals=False``: the signals are checked but not kept (``RunFiles.signals`` is
    empty), in memory that does not grow with the run's length.

    Raises:
        ResultError: naming the file at fault (or the folder) and what is wrong.
    """
    folder = Path(folder)
    if not folder.is_dir():
        what = "is a file, not" if folder.exists() else "no such folder; expected"
        raise _fail(folder, f"{what} a run's result folder (config.yaml, metrics.json, "
                    f"timeseries.npz)")  # fmt: skip
    if complete is None:
        complete = "robot" in read_yaml_mapping(folder / "config.yaml")
    t, arrays, meta = read_timeseries(folder / "timeseries.npz", complete, signals)
    joints = meta["joint_names"]
    config = read_config_file(folder / "config.yaml", complete)
    named = (config.get("robot") or {}).get("joints")
    if named is not None and list(named) != joints:
        raise ResultError(f"names the joints {echo(named)}, timeseries.npz holds {joints}: "
                          f"the files are of different runs", "robot.joints",
                          folder / "config.yaml")  # fmt: skip
    metrics = read_metrics(folder / "metrics.json", joints, complete)
    return RunFiles(config, metrics, t, arrays, meta)
