"""Mutation testing of the numerical core with mutmut, one module at a time, in a time budget.

    python tools/mutation.py [MODULE ...] [--budget MINUTES] [--jobs 2] [--fresh]
    python tools/mutation.py --report [MODULE ...]      # results so far, nothing run

MODULE is a module of the core as ``controllers.asmc`` (default: every module of
``[tool.mutmut] only_mutate`` in pyproject.toml). Each module is mutated in its own
workspace ``mutants/modules/<module>/`` (git-ignored) whose generated pyproject.toml is the
project's with ``[tool.mutmut]`` narrowed to that one file and to the fast tests of
:data:`TESTS`; mutmut then runs, for every mutant, only those of them that execute the
mutated function. Results persist in the workspace: a second call resumes where the
budget stopped the first (``--fresh`` starts over), and mutmut re-tests the functions
whose source changed.

The mutants are imported from the workspace's copy of ``src/`` (mutmut puts it first on
sys.path); PYTHONPATH is removed from mutmut's environment so that it cannot shadow the
copy with the working tree. Any Python with the project's dependencies and mutmut 3
works, including a venv whose editable install points at another checkout.

Printed: per module the number of mutants, killed (failed tests or timed out), survived,
not covered by any selected test, not yet checked, equivalent, and the score
killed / (checked - equivalent); then every surviving mutant with its diff. Survivors
listed in ``tools/mutation_equivalent.toml`` (matched by function and changed lines, so
renumbering does not lose them) are reported as equivalent with their reason.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "voltage_asmc"
EQUIVALENT_FILE = ROOT / "tools" / "mutation_equivalent.toml"
WORKSPACES = ROOT / "mutants" / "modules"
#: the workspace links these from the project (mutmut copies them into its mutants/)
LINKED = ("src", "tests", "configs", "urdf")

#: module -> the fast test files that pin its contract (each mutant runs the subset of
#: them that executes the mutated function)
TESTS: dict[str, list[str]] = {
    "controllers.asmc": ["test_asmc.py"],
    "controllers.smc": ["test_smc.py"],
    "controllers.dsmc": ["test_dsmc.py"],
    "controllers.basis": ["test_basis.py", "test_asmc.py"],
    "controllers.switching": ["test_switching.py"],
    "model.plant": ["test_plant.py", "test_plant_interface.py", "test_integrators.py"],
    "model.motor": ["test_motor.py", "test_plant.py"],
    "model.integrators": ["test_integrators.py", "test_plant.py"],
    "sim.loop": ["test_loop.py", "test_loop_hold.py", "test_loop_inputs.py"],
    "sim.log": ["test_loop.py", "test_loop_hold.py", "test_loop_inputs.py"],
    "sim.options": ["test_options.py", "test_loop.py"],
    "results.metrics": ["test_metrics.py"],
    "signals.disturbance": ["test_disturbance.py"],
    "signals.trajectory": ["test_trajectory.py"],
}
#: mutmut exit codes that count as killed (besides what mutmut calls "killed")
KILLED = {"killed", "timeout", "caught by type check", "segfault"}


@dataclass
class ModuleResult:
    module: str
    status: dict[str, str] = field(default_factory=dict)  # mutant name -> mutmut status
    diffs: dict[str, str] = field(default_factory=dict)  # surviving mutant -> diff
    equivalent: dict[str, str] = field(default_factory=dict)  # mutant -> why

    def count(self, *statuses: str) -> int:
        return sum(s in statuses for s in self.status.values())

    @property
    def killed(self) -> int:
        return self.count(*KILLED)

    @property
    def unchecked(self) -> int:
        return self.count("not checked", "check was interrupted by user")

    @property
    def survivors(self) -> list[str]:
        """Checked mutants that no test killed (survived, no tests, suspicious)."""
        gone = KILLED | {"not checked", "check was interrupted by user", "skipped"}
        return sorted((m for m, s in self.status.items() if s not in gone), key=_mutant_order)

    @property
    def score(self) -> float | None:
        """killed / (checked - equivalent) [%]."""
        checked = self.killed + len(self.survivors) - len(self.equivalent)
        return None if checked <= 0 else 100.0 * self.killed / checked


def _mutant_order(name: str) -> tuple[str, int]:
    base, _, number = name.rpartition("__mutmut_")
    return base, int(number) if number.isdigit() else 0


def core_modules(config: dict) -> list[str]:
    """The dotted modules (``controllers.asmc``) of ``only_mutate``."""
    prefix = f"src/{PACKAGE}/"
    return [p.removeprefix(prefix).removesuffix(".py").replace("/", ".") for p in config]


def module_path(module: str) -> str:
    return f"src/{PACKAGE}/{module.replace('.', '/')}.py"


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    return json.dumps(value)  # strings, numbers and lists of them are valid TOML this way


def workspace_pyproject(module: str) -> str:
    """The project's pyproject.toml with ``[tool.mutmut]`` narrowed to ``module``."""
    text = (ROOT / "pyproject.toml").read_text()
    config = tomllib.loads(text)["tool"]["mutmut"]
    selection = config["pytest_add_cli_args_test_selection"]
    at = selection.index("-m") if "-m" in selection else None
    marker = [] if at is None else selection[at : at + 2]  # the quick set's marker expression
    config.update(
        only_mutate=[module_path(module)],
        pytest_add_cli_args_test_selection=marker + [f"tests/{t}" for t in TESTS[module]],
        use_git_change_detection=False,  # the workspace is not the repository
    )
    start = text.index("[tool.mutmut]")
    rest = re.search(r"^\[(?!tool\.mutmut\])", text[start + 1 :], re.M)
    end = len(text) if rest is None else start + 1 + rest.start()
    body = "\n".join(f"{k} = {_toml_value(v)}" for k, v in config.items())
    return text[:start] + "[tool.mutmut]\n" + body + "\n\n" + text[end:]


def prepare_workspace(module: str, fresh: bool) -> Path:
    """Make (or refresh) the workspace of ``module``; return its path."""
    ws = WORKSPACES / module
    if fresh and ws.exists():
        shutil.rmtree(ws)
    ws.mkdir(parents=True, exist_ok=True)
    for name in LINKED:
        link = ws / name
        if not link.is_symlink():
            link.symlink_to(ROOT / name, target_is_directory=True)
    (ws / "pyproject.toml").write_text(workspace_pyproject(module))
    _drop_stale_copies(ws, module)
    return ws


def _drop_stale_copies(ws: Path, module: str) -> None:
    """mutmut copies the unmutated sources once; drop copies that differ from the tree
    (another branch, an edit) so that it copies them again, and copies of removed files."""
    copy_root = ws / "mutants"
    mutated = module_path(module)
    for copy in (copy_root / "src").rglob("*.py"):
        rel = copy.relative_to(copy_root).as_posix()
        source = ROOT / rel
        if rel != mutated and (not source.exists() or copy.read_bytes() != source.read_bytes()):
            copy.unlink()


def run_mutmut(ws: Path, jobs: int, seconds: float) -> str:
    """``mutmut run`` in ``ws`` for at most ``seconds``; 'done', 'stopped' or 'failed'."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    log = (ws / "mutmut.log").open("a")
    cmd = [sys.executable, "-m", "mutmut", "run", "--max-children", str(jobs)]
    proc = subprocess.Popen(cmd, cwd=ws, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)  # fmt: skip
    try:
        code = proc.wait(timeout=max(seconds, 1.0))
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGINT)  # mutmut saves what it has and stops its workers
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        return "stopped"
    finally:
        log.close()
    return "done" if code == 0 else "failed"


def read_results(module: str, equivalents: list[dict]) -> ModuleResult:
    """The statuses of the module's mutants (from mutmut's .meta file) and the diffs of
    its survivors."""
    from mutmut.stats import status_by_exit_code

    ws = WORKSPACES / module
    result = ModuleResult(module)
    meta = ws / "mutants" / (module_path(module) + ".meta")
    if not meta.exists():
        return result
    codes = json.loads(meta.read_text())["exit_code_by_key"]
    result.status = {name: status_by_exit_code[code] for name, code in codes.items()}
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    for name in result.survivors:
        show = [sys.executable, "-m", "mutmut", "show", name]
        out = subprocess.run(show, cwd=ws, env=env, capture_output=True, text=True).stdout
        diff = "\n".join(line for line in out.splitlines() if line[:1] in "+-@")
        result.diffs[name] = diff
        why = match_equivalent(name, diff, equivalents)
        if why is not None:
            result.equivalent[name] = why
    return result


def _changed_lines(diff: str) -> tuple[list[str], list[str]]:
    body = [line for line in diff.splitlines() if not line.startswith(("---", "+++", "@@"))]
    before = [line[1:].strip() for line in body if line.startswith("-")]
    after = [line[1:].strip() for line in body if line.startswith("+")]
    return before, after


def match_equivalent(name: str, diff: str, equivalents: list[dict]) -> str | None:
    """The reason recorded for a survivor equal to a listed equivalent mutant, if any: same
    function (the mutant's name without its number), same changed lines."""
    function = name.rpartition("__mutmut_")[0]
    before, after = _changed_lines(diff)
    for eq in equivalents:
        same_lines = [s.strip() for s in eq["before"]] == before and [
            s.strip() for s in eq["after"]
        ] == after
        if eq["function"] == function and same_lines:
            return eq["why"]
    return None


def load_equivalents() -> list[dict]:
    if not EQUIVALENT_FILE.exists():
        return []
    return tomllib.loads(EQUIVALENT_FILE.read_text()).get("equivalent", [])


def print_report(results: list[ModuleResult], verbose: bool = True) -> None:
    """The score table, then every survivor (equivalent ones with their reason)."""
    head = f"{'module':24} {'mutants':>7} {'killed':>6} {'surv.':>5} {'equiv.':>6}"
    print(head + f" {'unchecked':>9} {'score':>7}")
    totals = ModuleResult("total")
    for r in results:
        score = "-" if r.score is None else f"{r.score:.1f}%"
        print(f"{r.module:24} {len(r.status):7d} {r.killed:6d} {len(r.survivors):5d}"
              f" {len(r.equivalent):6d} {r.unchecked:9d} {score:>7}")  # fmt: skip
        totals.status.update(r.status)
        totals.equivalent.update(r.equivalent)
    score = "-" if totals.score is None else f"{totals.score:.1f}%"
    print(f"{'total':24} {len(totals.status):7d} {totals.killed:6d} {len(totals.survivors):5d}"
          f" {len(totals.equivalent):6d} {totals.unchecked:9d} {score:>7}")  # fmt: skip
    if not verbose:
        return
    for r in results:
        for name in r.survivors:
            label = f"EQUIVALENT ({r.equivalent[name]})" if name in r.equivalent else r.status[name]
            print(f"\n# {name}: {label}")
            print(r.diffs.get(name, ""))


def main(argv: list[str] | None = None) -> int:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["mutmut"]
    core = core_modules(config["only_mutate"])
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("modules", nargs="*", help=f"default: {' '.join(core)}")
    parser.add_argument("--budget", type=float, default=60.0, help="minutes in all (60)")
    parser.add_argument("--jobs", type=int, default=2, help="mutants tested in parallel (2)")
    parser.add_argument("--fresh", action="store_true", help="forget earlier results")
    parser.add_argument("--report", action="store_true", help="only print the results so far")
    parser.add_argument("--json", type=Path, help="also write the statuses and survivors here")
    parser.add_argument("--quiet", action="store_true", help="the table without the diffs")
    args = parser.parse_args(argv)
    modules = args.modules or core
    unknown = [m for m in modules if m not in TESTS]
    if unknown:
        parser.error(f"no test selection for {unknown}; known: {', '.join(TESTS)}")
    deadline = time.monotonic() + 60.0 * args.budget
    if not args.report:
        for module in modules:
            left = deadline - time.monotonic()
            if left <= 0:
                print(f"{module}: not run (budget spent)", flush=True)
                continue
            ws = prepare_workspace(module, args.fresh)
            outcome = run_mutmut(ws, args.jobs, left)
            hint = f" (see {ws / 'mutmut.log'})" if outcome == "failed" else ""
            print(f"{module}: {outcome}{hint}", flush=True)
    equivalents = load_equivalents()
    results = [read_results(m, equivalents) for m in modules]
    print_report(results, verbose=not args.quiet)
    if args.json is not None:
        data = {r.module: {"status": r.status, "diffs": r.diffs, "equivalent": r.equivalent}
                for r in results}  # fmt: skip
        args.json.write_text(json.dumps(data, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
