"""The documentation's commands and Python snippets run, page by page, as a reader runs
them: in the order of the site (README.md, then mkdocs.yml's nav), in one fresh folder
that holds what a checkout holds (``configs/``, ``urdf/``) and no ``results/`` yet.

Each ``voltage-asmc`` command of a ```bash block runs for real, shortened with
``--set`` (2 s runs, the steady window from 1 s, 4 tuning trials of 1 s), and must exit
0; each ```python block runs in a fresh interpreter with the same shortening written into
its ``load_config`` / ``load_sweep`` calls. A command that needs what a reader brings
(their own ``myarm.yaml``, a Dask cluster, the wheel of README's packaging check) is
skipped with the reason; ``tests/test_docs_commands.py`` checks the result folders
statically. A page whose command runs into an earlier page's result (exit 2), names a
result no earlier page wrote, or a snippet that fails, fails here with the page and line.
"""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from test_docs_commands import ROOT, bash_blocks, pages, program, shell_commands

#: the shortening added to every command (all take --set)
SHORT = ["simulation.duration=2", "metrics.steady_after=1"]
#: and to the tuning commands: a few trials of short runs
SHORT_TUNE = ["tune.trials=4", "tune.duration=1", "tune.startup_trials=2"]
#: commands that need what a reader brings, by a word they contain
SKIP = {
    "myarm.yaml": "the reader's own robot config",
    "--scheduler": "a Dask cluster",
    "/tmp/voltage-asmc-wheel/": "the wheel of the packaging check (.ci/run runs it)",
}


def python_blocks(text: str) -> list[tuple[int, str]]:
    """The ```python blocks of a Markdown text with the line each starts on."""
    return [
        (text[: m.start()].count("\n") + 2, m.group(1))
        for m in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M)
    ]


def shortened_snippet(code: str) -> str:
    """``code`` with SHORT in every ``load_config(...)`` / ``load_sweep(...)`` call, and
    SHORT_TUNE too in every ``run_tuning(...)`` (its trial count stays the page's)."""

    def add(m: re.Match) -> str:
        call, args = m.group(1), m.group(2)
        extra = ", ".join(f'"{o}"' for o in SHORT + (SHORT_TUNE if "tuning" in call else []))
        if "overrides=[" in args:
            return f"{call}({args.replace('overrides=[', f'overrides=[{extra}, ', 1)})"
        return f"{call}({args}, overrides=[{extra}])"

    return re.sub(r"(va\.(?:load_config|load_sweep|run_tuning))\(([^()]*)\)", add, code)


def steps() -> list[tuple[str, int, str, list[str] | str]]:
    """(page, line, kind, the command's words | the snippet), in the site's order."""
    found: list[tuple[str, int, str, list[str] | str]] = []
    for page in pages():
        text = (ROOT / page).read_text()
        items: list[tuple[int, str, list[str] | str]] = []
        for block in bash_blocks(text):
            for number, line in block:
                for words in shell_commands(line):
                    words = program(words)
                    if len(words) >= 2 and Path(words[0]).name == "voltage-asmc":
                        items.append((number, "command", words))
        items += [(number, "python", code) for number, code in python_blocks(text)]
        items.sort(key=lambda item: item[0])
        found += [(page, number, kind, what) for number, kind, what in items]
    return found


def run_command(words: list[str], folder: Path) -> subprocess.CompletedProcess:
    name, args = words[1], words[2:]
    if name not in ("examples",):
        extra = SHORT + (SHORT_TUNE if name == "tune" else [])
        args = [*args, *(x for o in extra for x in ("--set", o))]
    if name == "tune" and "--jobs" not in args:
        args += ["--jobs", "2"]
    cmd = [sys.executable, "-m", "voltage_asmc.cli", name, *args]
    return subprocess.run(cmd, cwd=folder, capture_output=True, text=True, check=False)


@pytest.mark.slow
def test_the_pages_run_in_order_in_a_fresh_folder(tmp_path):
    folder = tmp_path / "reader"
    folder.mkdir()
    for part in ("configs", "urdf"):
        shutil.copytree(ROOT / part, folder / part)
    ran, failures, seconds = [], [], {}
    for page, number, kind, what in steps():
        where = f"{page}:{number}"
        if kind == "command":
            assert isinstance(what, list)
            text = shlex.join(what)
            reason = next((why for word, why in SKIP.items() if word in text), None)
            if reason:
                continue
            start = time.perf_counter()
            done = run_command(what, folder)
        else:
            assert isinstance(what, str)
            text = what.strip().splitlines()[-1]
            code = shortened_snippet(what)
            start = time.perf_counter()
            done = subprocess.run(
                [sys.executable, "-c", code], cwd=folder, capture_output=True, text=True,
                check=False,
            )  # fmt: skip
        ran.append(where)
        seconds[where] = time.perf_counter() - start
        if done.returncode != 0:
            tail = (done.stderr or done.stdout).strip().splitlines()[-6:]
            failures.append(f"{where} `{text}` exited {done.returncode}:\n  " + "\n  ".join(tail))
    slowest = sorted(seconds.items(), key=lambda kv: -kv[1])[:5]
    print("slowest:", ", ".join(f"{w} {t:.0f} s" for w, t in slowest))
    assert len(ran) >= 25, ran  # the extraction found the pages' commands and snippets
    assert not failures, "\n".join(failures)
