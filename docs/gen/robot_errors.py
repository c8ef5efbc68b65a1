"""The "typical errors" of the page "Your own robot", from real runs of the command line.

    python docs/gen/robot_errors.py [--quick] [--render] [--out DIR]

Builds a small project in a temporary folder (``myarm/``: a copy of urdf/scara.urdf as
``robot/arm.urdf`` and one config per mistake), runs ``voltage-asmc validate`` (or
``simulate``) on each config and writes ``robot_errors.md``: the config, the message
exactly as printed (the temporary folder shown as ``/home/me``) with the exit code, and
the fix. The data holds each case's config, command, message and exit code; the titles
and fixes are the wording of :data:`CASES`. Nothing here is shortened for the tests:
``--quick`` runs the same cases, and the fragment is the same.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import textwrap
from dataclasses import dataclass
from pathlib import Path

from _common import ROOT, generator_main, provenance

SHOWN_HOME = "/home/me"
MAX_MESSAGE = 400  # characters; longer messages (lists of every robot) are cut with [...]


@dataclass
class Case:
    title: str
    config: str
    fix: str
    command: str = "validate"


def _mesh_urdf(urdf: str) -> str:
    box = '<geometry><box size="0.40 0.40 0.05"/></geometry>'
    return urdf.replace(box, '<geometry><mesh filename="meshes/base.stl"/></geometry>', 1)


CASES = [
    Case(
        "A misspelt key",
        "robot: {urdf: robot/arm.urdf}\nmotor: {R: 1.26}\n",
        "Use the key the message suggests (`motors`); every section and key is listed in "
        "the [configuration reference](reference/config.md).",
    ),
    Case(
        "The URDF is not where the config says",
        "robot: {urdf: arm.urdf}\n",
        "Paths in a config are relative to the config file's folder, not to the folder you "
        "run the command from: here `robot/arm.urdf`.",
    ),
    Case(
        "Both a URDF and an example-robot-data name",
        "robot: {urdf: robot/arm.urdf, example_robot_data: ur5}\n",
        "Keep one of the two.",
    ),
    Case(
        "A joint name that is not in the URDF",
        "robot:\n  urdf: robot/arm.urdf\n  joints: [joint1, joint_2, joint3]\n",
        "Copy the names from the list in the message (the URDF's `<joint name=...>`).",
    ),
    Case(
        "Actuated joints out of order",
        "robot:\n  urdf: robot/arm.urdf\n  joints: [joint2, joint1, joint3]\n",
        "List the actuated joints from the base outwards, in the order the message gives; "
        "every per-joint list of the config follows that order.",
    ),
    Case(
        "A robot with a mimic joint (the Panda's fingers)",
        "robot: {example_robot_data: panda}\n",
        "Actuate the arm joints only and lock the others at a position: "
        "`joints: [panda_joint1, ..., panda_joint7]`, "
        "`locked: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}` "
        "(as `configs/panda.yaml` does).",
    ),
    Case(
        "`initial.q` of the wrong length",
        "robot: {urdf: robot/arm.urdf}\ninitial: {q: [0.04, 0.05]}\n",
        "Give one value per actuated joint, in the order of `robot.joints` (or one scalar "
        "for all of them). `voltage-asmc validate` prints the joints and their order.",
    ),
    Case(
        "A per-joint motor constant of the wrong length",
        "robot: {urdf: robot/arm.urdf}\nmotors: {R: [1.26, 1.26]}\n",
        "The same rule: one value for every joint, or one per actuated joint.",
    ),
    Case(
        "A non-physical value",
        "robot: {urdf: robot/arm.urdf}\nmotors: {L: -0.001}\n",
        "The allowed range of every key is in the [configuration reference](reference/config.md).",
    ),
    Case(
        "A reference outside the joint limits",
        "robot: {urdf: robot/arm.urdf}\ntrajectory: {amplitude: 2.0}\n",
        "q_d of eq. (31) spans [offset, offset + 2 amplitude]: choose `trajectory.amplitude` "
        "and `trajectory.offset` per joint inside the URDF's `<limit>`.",
    ),
    Case(
        "A mesh the URDF names but that is not there",
        "robot: {urdf: robot/mesh.urdf}\n",
        "Put the mesh where the message says it looked: relative paths from the URDF's "
        "folder; `package://NAME/...` from the URDF's folder and the two folders above it.",
    ),
    Case(
        "Malformed YAML",
        "robot: {urdf: robot/arm.urdf\nmotors: {R: 1.26}\n",
        "Close the brace on line 1 (the parser notices at line 2).",
    ),
    Case(
        "A run that diverges",
        "robot: {urdf: robot/arm.urdf}\ninitial: {q: [0.04, 0.05, 0.06]}\n"
        "motors: {U_max: 1.0e+9}\ncontroller: {type: asmc, k: 1.0e+4}\n"
        "simulation: {duration: 1}\n",
        "A gain far too high for the control period (here k), wrong motor constants, or "
        "a URDF with wrong masses: lower the gains first, then check the motors and the "
        "inertias that `validate` prints.",
        command="simulate",
    ),
]


def run_case(case: Case, project: Path, index: int) -> tuple[str, int]:
    config = project / f"case{index}.yaml"
    config.write_text(case.config)
    cmd = [sys.executable, "-m", "voltage_asmc.cli", case.command, config.name]
    if case.command == "simulate":
        cmd += ["--no-plots", "--no-html", "--out", str(project / "results")]
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "COLUMNS": "100"}
    done = subprocess.run(cmd, cwd=project, env=env, capture_output=True, text=True, check=False)
    lines = done.stderr.splitlines()
    first = next((i for i, line in enumerate(lines) if line.startswith("error:")), None)
    if done.returncode == 0 or first is None:
        raise SystemExit(f"case '{case.title}' did not fail as expected:\n{done.stderr}")
    message = " ".join(lines[first:]).replace(str(project.parent), SHOWN_HOME)
    if len(message) > MAX_MESSAGE:
        message = message[:MAX_MESSAGE].rsplit(" ", 1)[0] + " [...]"
    return message, done.returncode


def measure(quick: bool, out: Path) -> dict:
    """Run every case (``quick`` changes nothing); per case the config and command run,
    the message as shown and the exit code, and the length messages are cut at."""
    urdf = (ROOT / "urdf" / "scara.urdf").read_text()
    cases = []
    with tempfile.TemporaryDirectory() as tmp:
        project = Path(tmp) / "myarm"
        (project / "robot").mkdir(parents=True)
        shutil.copy(ROOT / "urdf" / "scara.urdf", project / "robot" / "arm.urdf")
        (project / "robot" / "mesh.urdf").write_text(_mesh_urdf(urdf))
        for i, case in enumerate(CASES, 1):
            message, code = run_case(case, project, i)
            cases.append(
                {
                    "config": case.config,
                    "command": case.command,
                    "message": message,
                    "exit_code": code,
                }
            )
    return {"cases": cases, "max_message": MAX_MESSAGE}


def render(data: dict) -> dict[str, str]:
    stored = data["cases"]
    if [(c["config"], c["command"]) for c in stored] != [(c.config, c.command) for c in CASES]:
        raise SystemExit(
            "the stored data is of other cases than CASES: run python docs/gen/robot_errors.py"
        )
    out = []
    for i, (case, run) in enumerate(zip(CASES, stored, strict=True), 1):
        shown = f"voltage-asmc {run['command']} case{i}.yaml"
        wrapped = "\n".join(textwrap.wrap(run["message"], 100, break_on_hyphens=False))
        out.append(f"### {case.title}\n")
        out.append(f'```yaml title="case{i}.yaml"\n{run["config"].rstrip()}\n```\n')
        out.append(f"```text\n$ {shown}\n{wrapped}\n$ echo $?\n{run['exit_code']}\n```\n")
        out.append(f"**Fix.** {case.fix}\n")
    what = (
        "Every message above was printed by the command shown, run in a folder `myarm/` "
        "that holds `robot/arm.urdf` (a copy of the shipped SCARA URDF); messages longer "
        f"than {data['max_message']} characters are cut at [...]."
    )
    # nothing is shortened in quick mode: the fragment is that of the full run
    full = {**data, "quick": False}
    out.append(provenance(what, "python docs/gen/robot_errors.py", full, verb="Run"))
    return {"robot_errors.md": "\n".join(out)}


def main(argv: list[str] | None = None) -> int:
    return generator_main(__doc__, measure, render, argv)


if __name__ == "__main__":
    sys.exit(main())
