"""Hostile and extreme config values, through the command line: every one refused
cleanly (exit 2, the field at fault named, no traceback, one short paragraph, nothing
written) or, for finite extremes, run to a clean end; ``validate`` and ``simulate``
refuse the same configs.

The numeric fields are found by walking the models (tests/edge_corpus.py), so every
field of the schema and of every registered controller, trajectory and disturbance is
tried.
"""

from __future__ import annotations

import time

import pytest

from edge_corpus import (
    QUIET,
    SCARA,
    SHORT,
    TUNE,
    assert_clean,
    assert_refused,
    numeric_fields,
    overrides,
    run,
)

FIELDS = numeric_fields()
FLOATS = [(f, base, pre) for f, kind, base, pre in FIELDS if kind.startswith("float")]
INTS = [(f, base, pre) for f, kind, base, pre in FIELDS if kind.startswith("int")]
LISTS = [(f, base, pre) for f, kind, base, pre in FIELDS if kind.endswith("-list")]
#: integer fields with an upper bound (a huge count would hang or overflow)
BOUNDED_INTS = {
    "simulation.log_every",
    "tune.trials",
    "tune.seed",
    "tune.startup_trials",
    "sensors.levant_substeps",
    "controllers.asmc.terms",
    "controller.terms",
}


def _ids(cases):
    return [c[0] for c in cases]


def test_the_corpus_holds_every_section():
    """The walk finds the fields of every section and kind (not an empty corpus)."""
    sections = {f.split(".")[0] for f, *_ in FIELDS}
    assert {"motors", "initial", "simulation", "plant", "sensors", "tune", "controllers"} <= (
        sections
    )
    assert {"controller", "trajectory", "disturbance", "metrics", "robot"} <= sections
    assert len(FLOATS) >= 70 and len(INTS) >= 8 and len(LISTS) >= 40


@pytest.mark.slow
@pytest.mark.parametrize("value", [".inf", "-.inf", ".nan", "[1, .nan, 1]"])
@pytest.mark.parametrize("field, base, pre", FLOATS, ids=_ids(FLOATS))
def test_non_finite_is_refused_by_validate_and_simulate(field, base, pre, value, tmp_path, capfd):
    """A non-finite number anywhere: exit 2 naming the field, the same message from
    validate and simulate, and simulate writes nothing."""
    args = overrides([*SHORT, *pre, f"{field}={value}"])
    code, out, err = run(["validate", base, *args], capfd)
    assert_refused(code, out, err, field)
    target = tmp_path / "out"
    code_s, out_s, err_s = run(["simulate", base, *args, "--out", target, *QUIET], capfd)
    assert_refused(code_s, out_s, err_s, field)
    assert err_s == err and not target.exists()


@pytest.mark.parametrize("value", ["true", "false"])
@pytest.mark.parametrize("field, base, pre", FLOATS + INTS, ids=_ids(FLOATS + INTS))
def test_booleans_are_not_numbers(field, base, pre, value, capfd):
    code, out, err = run(["validate", base, *overrides([*pre, f"{field}={value}"])], capfd)
    assert_refused(code, out, err, field)
    assert "not a boolean" in err or "a valid list" in err  # a vector field


@pytest.mark.parametrize("field, base, pre", LISTS, ids=_ids(LISTS))
def test_a_boolean_in_a_list_is_named_by_its_index(field, base, pre, capfd):
    code, out, err = run(["validate", base, *overrides([*pre, f"{field}=[1, true, 1]"])], capfd)
    assert_refused(code, out, err, f"{field}[1]")
    assert "not a boolean" in err


# 10**30 only where the field has an upper bound: a seed is unbounded (numpy takes any size)
INT_CASES = [
    (*case, value)
    for case in INTS
    for value in ["2.5", "1e308", "[1, 2]", str(10**30)]
    if value != str(10**30) or case[0] in BOUNDED_INTS
]


@pytest.mark.parametrize(
    "field, base, pre, value", INT_CASES, ids=[f"{c[0]}={c[3]}" for c in INT_CASES]
)
def test_integers_are_whole_and_bounded(field, base, pre, value, capfd):
    code, out, err = run(["validate", base, *overrides([*pre, f"{field}={value}"])], capfd)
    assert_refused(code, out, err, field)


@pytest.mark.slow
@pytest.mark.parametrize("value", ["1e308", "-1e308", "1e-300"])
@pytest.mark.parametrize("field, base, pre", FLOATS, ids=_ids(FLOATS))
def test_finite_extremes_end_cleanly(field, base, pre, value, tmp_path, capfd):
    """1e308 and friends: refused naming a field, or run to a clean end (exit 0, or 3 for
    a diverging run), never a traceback or a hang; validate OK means simulate runs."""
    args = overrides([*SHORT, *pre, f"{field}={value}"])
    code_v, out, err = run(["validate", base, *args], capfd)
    assert_clean(code_v, out, err)
    target = tmp_path / "out"
    start = time.perf_counter()
    code, out, err = run(["simulate", base, *args, "--out", target, *QUIET], capfd)
    assert time.perf_counter() - start < 30
    assert_clean(code, out, err)
    assert (code == 2) == (code_v == 2), (code_v, code, err)
    if code == 2:
        assert "field '" in err
    assert target.exists() == (code == 0)


@pytest.mark.parametrize(
    "sets, field, words",
    [
        (["simulation.step=1e-300"], "simulation.step", ["RK4 steps", "GB"]),
        (["simulation.duration=1e308"], "simulation.duration", ["RK4 steps", "GB"]),
        (["simulation.duration=1e7"], "simulation.duration", ["2e+10 RK4 steps", "days"]),
        (["simulation.control_period=1e-300", "simulation.step=1e-300"],
         "simulation.control_period", ["RK4 steps"]),
        (["simulation.duration=4e5", "simulation.step=1e-3"],
         "simulation.duration", ["GB of log", "log_every"]),
        (["simulation.duration=4e5", "simulation.step=1e-3", "simulation.log_every=2"],
         "simulation.duration", ["GB of log", "log_every 2"]),
    ],
)  # fmt: skip
def test_absurd_runs_are_refused_before_they_start(sets, field, words, tmp_path, capfd):
    """Too many steps or too large a log: refused at once, with the estimate."""
    for command in ("validate", "simulate"):
        start = time.perf_counter()
        target = tmp_path / "out"
        extra = ["--out", target] if command == "simulate" else []
        code, out, err = run([command, SCARA, *overrides(sets), *extra], capfd)
        assert time.perf_counter() - start < 10
        assert_refused(code, out, err, field)
        assert all(w in err for w in words), err
        assert not target.exists()


def test_a_long_run_with_a_thinned_log_is_accepted(capfd):
    sets = ["simulation.duration=4e5", "simulation.step=1e-3", "simulation.log_every=100000"]
    code, out, _ = run(["validate", SCARA, *overrides(sets)], capfd)
    assert code == 0 and "OK" in out


@pytest.mark.parametrize(
    "sets, field",
    [
        (["simulation.step=.nan"], "simulation.step"),
        (["simulation.step=0.002"], "simulation.step"),
        (["simulation.step=0.0003"], "simulation.step"),
        (["simulation.duration=0.0001"], "simulation.duration"),
        (["simulation.control_period=1e308"], "simulation.duration"),
        (["simulation.input_delay=100"], "simulation.input_delay"),
        (["simulation.input_delay=0.0015"], "simulation.input_delay"),
        (["controller.lambda=[1, .nan, 1]"], "controller.lambda[1]"),
        (["controller.lambda=[1, 2]"], "controller.lambda"),
        (["controllers.smc.gamma=.inf"], "controllers.smc.gamma"),
        (["disturbance.period=.inf"], "disturbance.period"),
        (["trajectory.amplitude=5"], "trajectory.amplitude"),
        (["trajectory.offset=5", "trajectory.amplitude=0"], "trajectory.offset"),
        (["trajectory.period=1e-300"], "trajectory"),
        (["initial.q=5"], "initial.q"),
        (["robot.joints=[]"], "robot.joints"),
        (["robot.limits={joint1: [1, 0]}"], "robot.limits.joint1"),
        (["robot.limits={joint9: [0, 1]}"], "robot.limits.joint9"),
        (["robot.locked={joint3: 5}", "robot.joints=[joint1, joint2]", "initial.q=0"],
         "robot.locked.joint3"),
        (["plant.payload={link: link3, mass: 1, inertia: [1, .nan, 1]}"],
         "plant.payload.inertia[1]"),
    ],
)  # fmt: skip
def test_the_field_named_is_the_field_at_fault(sets, field, tmp_path, capfd):
    code, out, err = run(["validate", SCARA, *overrides(sets)], capfd)
    assert_refused(code, out, err, field)
    code_s, _, err_s = run(["simulate", SCARA, *overrides(sets), "--out", tmp_path / "o"], capfd)
    assert code_s == 2 and err_s == err and not (tmp_path / "o").exists()


@pytest.mark.parametrize(
    "text, field",
    [
        ("tune:\n  params: {controller.lambda: {low: .nan, high: 50}}\n",
         "tune.params.controller.lambda.low"),
        ("tune:\n  params: {controller.lambda: {low: 1, high: .inf}}\n",
         "tune.params.controller.lambda.high"),
        ("tune:\n  params: {controller.terms: {low: true, high: 8, type: int}}\n",
         "tune.params.controller.terms.low"),
    ],
)  # fmt: skip
def test_tune_ranges_are_finite_numbers(text, field, tmp_path, capfd):
    cfg = tmp_path / "t.yaml"
    cfg.write_text(f"base: {TUNE}\n{text}")
    code, out, err = run(["validate", cfg], capfd)
    assert_refused(code, out, err, field)


@pytest.mark.parametrize(
    "sets",
    [
        [],
        ["controller={type: smc}"],
        ["controller={type: dsmc}"],
        ["sensors.velocity=levant", "sensors.levant_L=50"],
        ["plant.payload={link: link3, mass: 2, time: 0.005}"],
        ["simulation.input_delay=0.002"],
        ["simulation.log_every=7"],
        ["disturbance={type: sine, frequency: 1e6}"],
        ["motors.L=1e300"],
    ],
)
def test_validate_ok_means_simulate_runs(sets, tmp_path, capfd):
    args = overrides([*SHORT, *sets])
    code, _, err = run(["validate", SCARA, *args], capfd)
    assert code == 0, err
    code, _, err = run(["simulate", SCARA, *args, "--out", tmp_path / "o", *QUIET], capfd)
    assert code in (0, 3) and "Traceback" not in err, err


# --------------------------------------------------------------------------- YAML


def _bomb(levels: int = 9) -> str:
    """The 'billion laughs': each level a list of ten aliases of the one above."""
    lines = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for i in range(1, levels):
        refs = ", ".join([f"*a{i - 1}"] * 10)
        lines.append(f"a{i}: &a{i} [{refs}]")
    return "\n".join(lines) + f"\nmotors: {{R: *a{levels - 1}}}\n"


SCARA_TEXT = SCARA.read_text()
YAML_CASES = {
    "duplicate section": (
        f"base: {SCARA}\ncontroller: {{lambda: 5}}\nmotors: {{R: 1}}\ncontroller: {{k: 2}}\n",
        ["duplicate key 'controller'", "lines 2 and 4"],
    ),
    "duplicate nested key": (
        f"base: {SCARA}\nmotors:\n  R: 1\n  L: 0.001\n  R: 2\n",
        ["duplicate key 'R'", "lines 3 and 5"],
    ),
    "duplicate key in a flow mapping": (
        f"base: {SCARA}\nmotors: {{R: 1, R: 2}}\n",
        ["duplicate key 'R'", "line 2"],
    ),
    "deep flow nesting": (f"base: {SCARA}\nx: " + "[" * 5000 + "]" * 5000 + "\n", ["nested"]),
    "deep block nesting": (
        "".join(f"{' ' * i}k{i}:\n" for i in range(900)) + " " * 900 + "v: 1\n",
        ["nested more than"],
    ),
    "alias bomb": (_bomb(), ["expands to more than"]),
    "recursive alias": ("motors: &m {R: *m}\n", ["alias"]),
    "python tag": ("robot: !!python/object/apply:os.system ['true']\n", ["constructor"]),
    "tab indentation": ("robot:\n\turdf: x\n", ["malformed YAML at line 2"]),
    "list at the top": ("- robot\n- motors\n", ["top level must be a mapping"]),
    "unclosed flow": ("motors: {R: 1\n", ["malformed YAML"]),
}


@pytest.mark.parametrize("name", list(YAML_CASES))
def test_hostile_yaml_is_one_short_message(name, tmp_path, capfd):
    text, words = YAML_CASES[name]
    cfg = tmp_path / "hostile.yaml"
    cfg.write_text(text)
    start = time.perf_counter()
    code, out, err = run(["validate", cfg], capfd)
    assert time.perf_counter() - start < 10
    assert_refused(code, out, err, None)
    assert str(cfg) in err and all(w in err for w in words), err


@pytest.mark.parametrize(
    "name, data, words",
    [
        ("binary", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR" + bytes(range(256)), ["not a YAML text"]),
        ("utf-16 without a byte-order mark", SCARA_TEXT.encode("utf-16-le"), ["not a YAML text"]),
        ("latin-1", "robot: {urdf: caf\xe9.urdf}\n".encode("latin-1"), ["0xe9 is not UTF-8"]),
        ("over a megabyte", b"# " + b"x" * (1 << 20) + b"\n", ["MB", "at most 1024 kB"]),
        ("a NUL byte", b"robot:\x00 {}\n", ["not a YAML text"]),
    ],
)
def test_files_that_are_not_yaml_text(name, data, words, tmp_path, capfd):
    cfg = tmp_path / "not-yaml.yaml"
    cfg.write_bytes(data)
    code, out, err = run(["validate", cfg], capfd)
    assert_refused(code, out, err, None)
    assert all(w in err for w in words), err


def test_utf16_with_a_byte_order_mark_is_read(tmp_path, capfd):
    cfg = tmp_path / "utf16.yaml"
    cfg.write_bytes(SCARA_TEXT.replace("../urdf/", f"{SCARA.parents[1]}/urdf/").encode("utf-16"))
    code, out, _ = run(["validate", cfg], capfd)
    assert code == 0 and "OK" in out


@pytest.mark.parametrize("kind", ["directory", "missing"])
def test_a_config_that_is_not_a_file(kind, tmp_path, capfd):
    path = tmp_path / "cfg.yaml"
    if kind == "directory":
        path.mkdir()
    code, out, err = run(["validate", path], capfd)
    assert_refused(code, out, err, None)
    assert ("not a regular file" if kind == "directory" else "not found") in err


def test_a_hostile_base_is_named(tmp_path, capfd):
    bad = tmp_path / "bad.yaml"
    bad.write_text("motors: {R: 1, R: 2}\n")
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text("base: bad.yaml\n")
    code, out, err = run(["validate", cfg], capfd)
    assert_refused(code, out, err, None)
    assert str(bad) in err and "duplicate key 'R'" in err


@pytest.mark.parametrize(
    "value, field",
    [
        ("motors={R: 1, R: 2}", "motors"),
        ("motors.R=" + "x" * 100_000, "motors.R"),
        ("motors.R=[" + ", ".join(["1"] * 20_000) + "]", "motors.R"),
        ("motors." + "k" * 10_000 + "=1", "motors." + "k" * 20),
        ("controller.type=" + "p" * 50_000, "controller.type"),
        ("disturbance.amplitude=[" * 3000 + "]" * 3000, "disturbance.amplitude"),
    ],
    ids=["duplicate", "long string", "long list", "long key", "long type", "deep value"],
)
def test_huge_values_give_bounded_messages(value, field, capfd):
    """Whatever the size of the input, the message repeats at most a few hundred
    characters of it."""
    code, out, err = run(["validate", SCARA, "--set", value], capfd)
    assert_refused(code, out, err, field)
    assert len(err) < 800


@pytest.mark.slow
@pytest.mark.parametrize(
    "sets",
    [
        ["motors.U_max=1e308"],
        ["controller={type: smc}", "controllers.smc.gamma=1e308"],
        ["initial.q_dot=[0, 0, 1e-300]"],
    ],
)
def test_extreme_runs_draw_their_figures(sets, tmp_path, capfd):
    """The figures of a run with extreme voltages are drawn (the axes clip, they do not
    break)."""
    target = tmp_path / "out"
    code, _, err = run(
        ["simulate", SCARA, *overrides([*SHORT, *sets]), "--out", target, "--no-html"], capfd
    )
    assert code == 0 and "Traceback" not in err, err
    assert (target / "figures" / "voltages.png").stat().st_size > 1000
