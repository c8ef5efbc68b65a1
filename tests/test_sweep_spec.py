"""The sweep file (sweep_spec.py): distributions, draws, key checks, runs, the
default output folder and the identity a resume compares."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from voltage_asmc import ConfigError
from voltage_asmc.studies.sweep_spec import Distribution, RandomSpec, draw_samples, load_sweep


@pytest.fixture
def write(scara_urdf):
    """write(folder, spec, name): a sweep file on a minimal base config (the SCARA)."""

    def make(folder: Path, spec: dict, name: str = "sweep.yaml") -> Path:
        base = folder / "base.yaml"
        if not base.exists():
            base.write_text(f"robot: {{urdf: {scara_urdf}}}\n")
        path = folder / name
        path.write_text(yaml.safe_dump({"base": "base.yaml", **spec}, sort_keys=False))
        return path

    return make


def test_each_kind_draws_its_documented_stream():
    rng = np.random.Generator(np.random.PCG64(5))
    expect_u = rng.uniform(1.0, 2.0, (4,)).tolist()
    expect_n = rng.normal(0.0, 0.5, (4, 2)).tolist()
    expect_c = rng.integers(0, 3, (4,)).tolist()
    rng = np.random.Generator(np.random.PCG64(5))
    assert Distribution(uniform=(1.0, 2.0)).draw(rng, 4) == expect_u
    assert Distribution(normal=(0.0, 0.5), size=2).draw(rng, 4) == expect_n
    choices = ["asmc", 3, [1, 2]]
    drawn = Distribution(choice=choices).draw(rng, 4)
    assert drawn == [choices[i] for i in expect_c]  # strings, ints and lists keep their type


def test_choice_with_size_draws_lists_of_choices():
    rng = np.random.Generator(np.random.PCG64(0))
    drawn = Distribution(choice=["a", "b"], size=3).draw(rng, 2)
    assert len(drawn) == 2 and all(len(d) == 3 and set(d) <= {"a", "b"} for d in drawn)


@pytest.mark.parametrize(
    ("raw", "words"),
    [
        ({}, "got none"),
        ({"uniform": [0, 1], "normal": [0, 1]}, "got uniform, normal"),
        ({"uniform": [2, 1]}, "lo <= hi"),
        ({"normal": [0, -1]}, "greater than or equal to 0"),
        ({"choice": []}, "at least 1"),
        ({"uniform": [0, 1], "size": 0}, "greater than or equal to 1"),
    ],
)
def test_a_bad_distribution_is_refused(raw, words):
    with pytest.raises(ValueError, match=words):
        Distribution.model_validate(raw)


def test_random_keys_are_validated_naming_the_key(tmp_path):
    spec = RandomSpec.model_validate(
        {"samples": 2, "seed": 0, "motors.R": {"uniform": [1, 2]}, "motors.L": {"beta": [1]}}
    )
    with pytest.raises(ConfigError) as info:
        spec.distributions(tmp_path / "s.yaml")
    assert info.value.field == "random.motors.L.beta" and "unknown key" in info.value.reason


def test_draw_samples_is_keyed_by_sorted_name_and_independent_of_order():
    dists = {"b": Distribution(uniform=(0, 1)), "a": Distribution(normal=(5, 1))}
    samples = draw_samples(dists, 3, seed=9)
    rng = np.random.Generator(np.random.PCG64(9))
    a, b = rng.normal(5, 1, 3), rng.uniform(0, 1, 3)  # "a" first: sorted key order
    assert [s["a"] for s in samples] == a.tolist() and [s["b"] for s in samples] == b.tolist()
    assert draw_samples(dict(reversed(dists.items())), 3, seed=9) == samples


def test_grid_runs_are_the_product_with_the_first_key_slowest(tmp_path, write):
    sweep = load_sweep(
        write(tmp_path, {"grid": {"controller.lambda": [1, 2], "motors.R": [3, 4, 5]}})
    )
    assert sweep.keys == sweep.grid_keys == ["controller.lambda", "motors.R"]
    assert [r.run_id for r in sweep.runs] == list(range(6))
    assert [(r.values["controller.lambda"], r.values["motors.R"]) for r in sweep.runs] == [
        (1, 3), (1, 4), (1, 5), (2, 3), (2, 4), (2, 5)
    ]  # fmt: skip
    assert sweep.distributions == {}


def test_random_keys_follow_the_grid_keys_sorted(tmp_path, write):
    spec = {
        "grid": {"motors.R": [1]},
        "random": {"samples": 2, "seed": 0, "plant.mass_scale": {"uniform": [1, 2]},
                   "motors.Km": {"uniform": [0.2, 0.3]}},
    }  # fmt: skip
    sweep = load_sweep(write(tmp_path, spec))
    assert sweep.keys == ["motors.R", "motors.Km", "plant.mass_scale"]
    assert len(sweep.runs) == 2


@pytest.mark.parametrize(
    "key",
    [
        "robot.locked.joint3",  # deeper parts are left to the config's own validation
        "controllers.smc.gamma",  # a free mapping
        "controller.gamma",  # a gain of any registered controller
        "disturbance.period",  # a key of any disturbance kind
    ],
)
def test_keys_the_config_can_take_are_accepted(tmp_path, key, write):
    assert load_sweep(write(tmp_path, {"grid": {key: [1]}})).keys == [key]


@pytest.mark.parametrize(
    ("key", "field", "words"),
    [
        ("motors..R", "grid.motors..R", "not a dotted config key"),
        ("motor.R", "grid.motor.R", "did you mean 'motors'"),
        ("motors.Rr", "grid.motors.Rr", "in section 'motors'"),
    ],
)
def test_a_bad_key_names_the_field(tmp_path, key, field, words, write):
    with pytest.raises(ConfigError) as info:
        load_sweep(write(tmp_path, {"grid": {key: [1]}}))
    assert info.value.field == field and words in str(info.value)


def test_a_key_in_grid_and_random_and_a_missing_base_are_refused(tmp_path, write):
    both = {"grid": {"motors.R": [1]}, "random": {"samples": 1, "seed": 0,
                                                   "motors.R": {"uniform": [1, 2]}}}  # fmt: skip
    with pytest.raises(ConfigError, match="either in 'grid:' or in 'random:'"):
        load_sweep(write(tmp_path, both))
    path = tmp_path / "other.yaml"
    path.write_text(yaml.safe_dump({"base": "nowhere.yaml", "grid": {"motors.R": [1]}}))
    with pytest.raises(ConfigError) as info:
        load_sweep(path)
    assert info.value.field == "base" and "base config not found" in info.value.reason


def test_default_out_and_identity(tmp_path, monkeypatch, write):
    monkeypatch.chdir(tmp_path)
    plain = load_sweep(write(tmp_path, {"grid": {"motors.R": [1]}}, "plain.yaml"))
    assert plain.default_out() == (tmp_path / "results" / "plain").resolve()
    named = load_sweep(write(tmp_path, {"out": "../elsewhere", "grid": {"motors.R": [1]}}))
    assert named.default_out() == (tmp_path.parent / "elsewhere").resolve()
    ident = named.identity()
    assert ident["runs"] == 1 and ident["base"] == str((tmp_path / "base.yaml").resolve())
    assert ident["spec"] == {"base": "base.yaml", "out": "../elsewhere", "grid": {"motors.R": [1]}}
    (tmp_path / "base.yaml").write_text((tmp_path / "base.yaml").read_text() + "# changed\n")
    assert named.identity()["base_sha256"] != ident["base_sha256"]  # the base file's bytes count
