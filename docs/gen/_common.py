"""Shared helpers of the documentation generators (``docs/gen/*.py``).

Every generator computes its figures from real runs of voltage-asmc (the public API or
the command line) and writes Markdown fragments into ``docs/generated/``, which the
pages pull in with ``--8<--`` (pymdownx.snippets). Each fragment ends with a line that
says what was measured, the command that reproduces it and the class of machine.

A run generator is two functions, so that CI can tell a stale fragment without the
minutes of its study (``tests/test_docs_fragments.py``):

* ``measure(quick, out) -> dict``: runs the study and returns what it measured, as plain
  JSON data (numbers, strings, lists, dicts with string keys); it may write pictures
  beside ``out``;
* ``render(data) -> {fragment name: text}``: the Markdown, from that data alone.

:func:`generator_main` runs both, and stores the data as ``data/<generator>.json`` beside
the fragments: CI renders every committed data file again and compares it with the
committed fragments, and compares the shape of a quick run's data with the committed
data's (:func:`shape_differences`).
"""

from __future__ import annotations

import argparse
import csv
import inspect
import json
import math
import os
import platform
import subprocess
import sys
import time
from collections.abc import Iterable, Sequence
from importlib import metadata
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GENERATED = ROOT / "docs" / "generated"
#: the measured data of each run generator, ``data/<generator>.json``
DATA = "data"


def ensure_src_on_path() -> None:
    """Import voltage-asmc from this checkout's ``src/`` (as the tests do)."""
    src = str(ROOT / "src")
    if src not in sys.path:
        sys.path.insert(0, src)


def parser(description: str) -> argparse.ArgumentParser:
    """The options every run generator takes: ``--quick`` and ``--out DIR``."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument(
        "--quick",
        action="store_true",
        help="short runs (for the tests); the fragments then say so",
    )
    ap.add_argument(
        "--out",
        type=Path,
        default=GENERATED,
        help="folder of the Markdown fragments (default: docs/generated)",
    )
    return ap


def _is_virtual() -> bool:
    """True on a virtual machine (the CPU flags of Linux name a hypervisor)."""
    try:
        flags = Path("/proc/cpuinfo").read_text()
    except OSError:
        return False
    return any(line.startswith("flags") and " hypervisor" in line for line in flags.splitlines())


def hardware_class() -> str:
    """A coarse description of the machine, e.g. '2-core x86_64 VM'."""
    cores = os.cpu_count() or 1
    kind = "VM" if _is_virtual() else "machine"
    return f"{cores}-core {platform.machine()} {kind}"


def versions() -> str:
    """Python, Pinocchio and voltage-asmc versions, e.g. 'Python 3.11, pin 4.1.0'."""
    parts = [f"Python {platform.python_version()}"]
    for dist in ("pin", "numpy"):
        try:
            parts.append(f"{dist} {metadata.version(dist)}")
        except metadata.PackageNotFoundError:
            pass
    ensure_src_on_path()
    import voltage_asmc

    parts.append(f"voltage-asmc {voltage_asmc.__version__}")
    return ", ".join(parts)


def machine() -> dict[str, str]:
    """Where a study ran: ``{"hardware": hardware_class(), "versions": versions()}``."""
    return {"hardware": hardware_class(), "versions": versions()}


def provenance(
    what: str, command: str, data: dict, quick_note: str = "", verb: str = "Measured"
) -> str:
    """The closing line of a fragment: what was measured, how to repeat it, where (the
    ``machine`` that :func:`generator_main` stored in ``data``).

    In quick mode (``data["quick"]``) the figures are not those of ``command``: the
    fragment then names the generator's ``--quick`` run that made it, and ``command`` as
    the full study."""
    quick = data["quick"]
    where = f"{verb} on a {data['machine']['hardware']} ({data['machine']['versions']})."
    if not quick:
        return f"*{what} Reproduce with `{command}`. {where}*\n"
    note = f" ({quick_note})" if quick_note else ""
    generator = f"python docs/gen/{data['generator']}.py --quick"
    return (
        f'!!! warning "Quick mode"\n    These figures come from `{generator}`{note}, a '
        f"shortened run that the tests also make. `{generator.removesuffix(' --quick')}` "
        f"runs the full study (`{command}`) and rewrites this table.\n\n"
        f"*{what} Reproduce with `{generator}`. {where}*\n"
    )


def md_table(header: Sequence[str], rows: Iterable[Sequence[object]], align: str = "") -> str:
    """A Markdown table; ``align`` gives one character per column: 'l' or 'r'."""
    header = list(header)
    marks = [("---:" if a == "r" else "---") for a in (align or "l" * len(header))]
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join(marks) + " |"]
    for row in rows:
        lines.append("| " + " | ".join(str(c) for c in row) + " |")
    return "\n".join(lines) + "\n"


def fmt(x: float | None, digits: int = 3) -> str:
    """``x`` to ``digits`` significant digits: plain from 0.01 up to 10**digits, else
    scientific without padding (6.8e-5, 9.7e3); "n/a" for NaN or None (a metric the run
    cannot give, as :func:`joint_values` stores it)."""
    if x is None:
        return "n/a"
    x = float(x)
    if x == 0:
        return "0"
    if math.isnan(x):
        return "n/a"
    if 1e-2 <= abs(x) < 10**digits:
        return f"{x:.{digits}g}"
    mant, exp = f"{x:.{digits - 1}e}".split("e")
    return f"{mant}e{int(exp)}"


def per_joint(values: Sequence[float | None], digits: int = 3) -> str:
    """'a / b / c' for per-joint values (None or NaN: n/a)."""
    return " / ".join(fmt(v, digits) for v in values)


def joint_values(x: Iterable[float]) -> list[float | None]:
    """Per-joint values as data: floats, None where not finite (a metric the run cannot
    give), so that the stored JSON holds no NaN."""
    return [float(v) if math.isfinite(v) else None for v in map(float, x)]


def plain(data: object) -> object:
    """``data`` as :func:`render` finds it in the stored file (a JSON round trip: tuples
    become lists, keys strings), so that rendering fresh data and stored data agree."""
    return json.loads(json.dumps(data))


def generator_main(
    doc: str, measure, render, argv: list[str] | None = None, name: str | None = None
) -> int:
    """The command line of a run generator (see the module's docstring).

    ``--quick``: the shortened study; ``--out DIR``: where the fragments go (the data in
    ``DIR/data/``); ``--render``: no study, render the data stored in ``DIR/data/`` again
    (after a change of the wording only)."""
    ap = parser(doc.splitlines()[0])
    ap.add_argument(
        "--render",
        action="store_true",
        help="render the stored data again without running the study",
    )
    args = ap.parse_args(argv)
    if name is None:
        name = Path(inspect.stack(0)[1].filename).stem
    path = args.out / DATA / f"{name}.json"
    if args.render:
        data = json.loads(path.read_text())
    else:
        payload = measure(args.quick, args.out)
        data = plain({"generator": name, "quick": args.quick, "machine": machine(), **payload})
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
        print(f"written {path}")
    for fragment, text in render(data).items():
        write(args.out, fragment, text)
    return 0


def shape_differences(full: object, quick: object, where: str = "data") -> list[str]:
    """Where ``quick`` (a quick run's data) is not shaped like ``full`` (the committed
    data): a dict with other keys, a value of another kind (text, number, list, dict),
    or a list item shaped unlike the full list's first item. Numbers and the lengths of
    lists may differ (a quick run is shorter and may take fewer robots); ``null`` and a
    number are the same kind (a metric a short run cannot give)."""

    def kind(x: object) -> str:
        if isinstance(x, bool):
            return "bool"
        if x is None or isinstance(x, (int, float)):
            return "number"
        return type(x).__name__

    if kind(full) != kind(quick):
        return [f"{where}: {kind(full)} in the committed data, {kind(quick)} in the quick run"]
    out: list[str] = []
    if isinstance(full, dict):
        assert isinstance(quick, dict)
        if set(full) != set(quick):
            only_full = sorted(set(full) - set(quick))
            only_quick = sorted(set(quick) - set(full))
            out.append(
                f"{where}: keys only committed {only_full}, only in the quick run {only_quick}"
            )
        for key in sorted(set(full) & set(quick)):
            out += shape_differences(full[key], quick[key], f"{where}.{key}")
    elif isinstance(full, list) and full:
        assert isinstance(quick, list)
        # a list of one length is a record (compared item by item), else a collection
        # of like items (each compared with the committed first)
        if len(full) == len(quick):
            pairs = list(zip(full, quick, strict=True))
        else:
            pairs = [(full[0], q) for q in quick]
        for i, (f, q) in enumerate(pairs):
            out += shape_differences(f, q, f"{where}[{i}]")
    return out


def write(out: Path, name: str, text: str) -> Path:
    """Write fragment ``name`` into ``out`` (created) and return its path."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / name
    path.write_text(text)
    print(f"written {path}")
    return path


def page_main(render, page: Path, script: str, doc: str, argv: list[str] | None = None) -> int:
    """Command line of a generator that writes one page: write it, or ``--check`` that the
    committed page equals what ``render()`` gives (exit 1 if stale)."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the page is stale")
    ap.add_argument("--out", type=Path, default=page)
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        current = args.out.read_text() if args.out.is_file() else ""
        if current != text:
            print(f"{args.out} is stale: run python docs/gen/{script}")
            return 1
        return 0
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    print(f"written {args.out}")
    return 0


def run_timed(cmd: Sequence[str], env: dict[str, str] | None = None) -> tuple[str, float]:
    """Run ``cmd`` from the checkout with its ``src`` on the path (``env``: extra
    variables); (what it printed, its wall time [s], start-up included). A failed command
    stops the generator with its stderr."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), **(env or {})}
    start = time.perf_counter()
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stderr}")
    return done.stdout, wall


def run_cli(args: Sequence[str], csv_path: Path) -> tuple[list[dict[str, str]], float]:
    """``voltage-asmc ARGS`` in a fresh interpreter (:func:`run_timed`); (rows of the CSV
    it wrote at ``csv_path``, wall [s])."""
    _, wall = run_timed([sys.executable, "-m", "voltage_asmc.cli", *args])
    with open(csv_path, newline="") as f:
        return list(csv.DictReader(f)), wall
