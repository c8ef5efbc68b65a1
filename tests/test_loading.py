"""Reading configs (config/loading.py): ``base:`` inheritance, the merge, the readers."""

from pathlib import Path

import pytest
import yaml

import voltage_asmc as va
from voltage_asmc.config import (
    merge,
    parse_config,
    read_config,
    read_config_data,
    resolve_bases,
)
from voltage_asmc.sim.load import resolved_dict
from voltage_asmc.studies.sweep_spec import load_sweep


def write(path: Path, data: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


@pytest.mark.parametrize(
    "base, child, merged",
    [
        ({"a": {"x": 1, "y": 2}}, {"a": {"y": 3}}, {"a": {"x": 1, "y": 3}}),
        ({"a": {"b": {"x": 1}}}, {"a": {"b": {"y": 2}}}, {"a": {"b": {"x": 1, "y": 2}}}),
        ({"q": [1, 2, 3]}, {"q": [4]}, {"q": [4]}),  # lists are replaced
        ({"q": [1, 2, 3]}, {"q": 0.5}, {"q": 0.5}),
        ({"d": "none"}, {"d": {"amplitude": 1}}, {"d": {"amplitude": 1}}),
        ({"d": {"type": "sine", "frequency": 2}}, {"d": {"amplitude": 1}},
         {"d": {"type": "sine", "frequency": 2, "amplitude": 1}}),
        # another type: the base's keys belong to another kind
        ({"c": {"type": "asmc", "lambda": 5}}, {"c": {"type": "smc"}}, {"c": {"type": "smc"}}),
        ({"c": {"type": "asmc", "lambda": 5}}, {"c": {"type": "asmc", "k": 2}},
         {"c": {"type": "asmc", "lambda": 5, "k": 2}}),
        ({"a": 1}, {"b": 2}, {"a": 1, "b": 2}),
    ],
)  # fmt: skip
def test_merge(base, child, merged):
    before = yaml.safe_dump(base)
    assert merge(base, child) == merged
    assert yaml.safe_dump(base) == before  # the base is not modified


def test_base_gives_what_the_file_leaves_out(tmp_path, scara_config):
    """A two-line config elsewhere is scara.yaml with one gain changed (its relative
    urdf and output.dir resolved from scara.yaml's folder)."""
    child = write(tmp_path / "child.yaml", {"base": str(scara_config), "controller": {"k": 2.0}})
    got = resolved_dict(va.load_config(child))
    assert got == resolved_dict(va.load_config(scara_config, ["controller.k=2.0"]))


def test_base_is_relative_to_the_file_and_keeps_its_own_paths(tmp_path, scara_urdf):
    """``base: ../x.yaml`` from a sub-folder; the base's relative urdf stays relative to
    the base's folder, the file's own paths to the file's folder."""
    write(tmp_path / "x.yaml", {"robot": {"urdf": str(Path("..") / "urdf" / "scara.urdf")}})
    (tmp_path / "urdf").mkdir()
    (tmp_path / "urdf" / "scara.urdf").write_text(scara_urdf.read_text())
    child = write(tmp_path / "sub" / "c.yaml", {"base": "../x.yaml", "output": {"dir": "out"}})
    with pytest.raises(va.ConfigError, match="URDF file not found"):
        va.Robot.from_config(read_config(child))  # ../urdf from x.yaml is tmp_path.parent/urdf
    write(tmp_path / "x.yaml", {"robot": {"urdf": "urdf/scara.urdf"}})
    cfg = read_config(child)
    assert cfg.resolve_path(cfg.robot.urdf) == (tmp_path / "urdf" / "scara.urdf").resolve()
    assert cfg.resolve_path(cfg.output.dir) == (tmp_path / "sub" / "out").resolve()


def test_base_chain(tmp_path, scara_urdf):
    """c -> b -> a: the nearest file wins, each level merged in."""
    write(
        tmp_path / "a.yaml", {"robot": {"urdf": str(scara_urdf)}, "motors": {"R": 1.0, "L": 0.002}}
    )
    write(tmp_path / "b.yaml", {"base": "a.yaml", "motors": {"R": 2.0}, "metrics": {}})
    c = write(tmp_path / "c.yaml", {"base": "b.yaml", "motors": {"Km": 0.3}})
    data, chain = resolve_bases(yaml.safe_load(c.read_text()), c)
    assert chain == [tmp_path / "b.yaml", tmp_path / "a.yaml"]
    assert data["motors"] == {"R": 2.0, "L": 0.002, "Km": 0.3}
    assert "base" not in data
    motors = read_config(c).motors
    assert (motors.R, motors.L, motors.Km) == (2.0, 0.002, 0.3)


@pytest.mark.parametrize(
    "files, start, looping",
    [
        ({"a.yaml": "a.yaml"}, "a.yaml", "a.yaml"),
        ({"a.yaml": "b.yaml", "b.yaml": "a.yaml"}, "a.yaml", "b.yaml"),
        ({"a.yaml": "b.yaml", "b.yaml": "c.yaml", "c.yaml": "b.yaml"}, "a.yaml", "c.yaml"),
    ],
)
def test_a_base_cycle_names_the_file_and_field(tmp_path, files, start, looping, scara_urdf):
    for name, base in files.items():
        write(tmp_path / name, {"base": base, "robot": {"urdf": str(scara_urdf)}})
    with pytest.raises(va.ConfigError, match="loops back") as info:
        read_config(tmp_path / start)
    assert info.value.field == "base"
    assert info.value.file == (tmp_path / looping).resolve()


@pytest.mark.parametrize("base", ["missing.yaml", "../nowhere/x.yaml"])
def test_a_missing_base_names_the_file_and_field(tmp_path, base):
    child = write(tmp_path / "c.yaml", {"base": base})
    with pytest.raises(va.ConfigError, match="base config not found") as info:
        va.load_config(child)
    assert info.value.field == "base"
    assert info.value.file == child.resolve()
    assert str((tmp_path / base).resolve()) in str(info.value)


@pytest.mark.parametrize("value", [3, None, "", ["a.yaml"]])
def test_base_must_be_a_path(tmp_path, value):
    child = write(tmp_path / "c.yaml", {"base": value})
    with pytest.raises(va.ConfigError, match="path of a config file") as info:
        read_config(child)
    assert info.value.field == "base"


def test_errors_of_merged_values_name_the_file_being_loaded(tmp_path, scara_config):
    child = write(tmp_path / "c.yaml", {"base": str(scara_config), "motors": {"R": 0}})
    with pytest.raises(va.ConfigError) as info:
        va.load_config(child)
    assert (info.value.field, info.value.file) == ("motors.R", child.resolve())


def test_parse_config_resolves_base_relative_to_its_source(tmp_path, scara_urdf):
    write(tmp_path / "a.yaml", {"robot": {"urdf": str(scara_urdf)}, "metrics": {"steady_after": 3}})
    cfg = parse_config({"base": "a.yaml"}, tmp_path / "here.yaml")
    assert cfg.metrics.steady_after == 3.0


def test_overrides_apply_after_the_base(tmp_path, scara_config):
    child = write(tmp_path / "c.yaml", {"base": str(scara_config), "controller": {"k": 2.0}})
    cfg = va.load_config(child, ["controller.k=3", "disturbance=none"])
    assert cfg.controller.model_extra["k"] == 3 and cfg.disturbance.type == "none"


def test_a_sweep_over_a_config_with_a_base(tmp_path, scara_config, scara_urdf):
    """The sweep's base may itself extend a config; its identity covers the whole chain."""
    write(
        tmp_path / "a.yaml",
        yaml.safe_load(scara_config.read_text()) | {"robot": {"urdf": str(scara_urdf)}},
    )
    write(tmp_path / "b.yaml", {"base": "a.yaml", "simulation": {"duration": 0.05}})
    sweep = write(tmp_path / "s.yaml", {"base": "b.yaml", "grid": {"controller.k": [1, 2]}})
    sw = load_sweep(sweep)
    assert sw.base_data["simulation"]["duration"] == 0.05
    assert sw.base_data["motors"]["R"] == 1.26 and "base" not in sw.base_data
    before = sw.identity()
    write(tmp_path / "a.yaml", yaml.safe_load((tmp_path / "a.yaml").read_text()) | {"metrics": {}})
    assert load_sweep(sweep).identity()["base_sha256"] != before["base_sha256"]


def test_read_config_data_has_no_base_key(root):
    data = read_config_data(root / "configs" / "tune-scara.yaml")
    assert "base" not in data and data["controller"]["theta"] == 750.0


def test_schema_only_aliases_are_deprecated(tmp_path, scara_config, scara_urdf):
    """voltage_asmc.config.load_config / config_from_dict check the schema only."""
    from voltage_asmc import config

    with pytest.warns(DeprecationWarning, match="voltage_asmc.load_config"):
        cfg = config.load_config(scara_config, ["controller.thetta=1"])  # a gain is not schema
    assert cfg.controller.model_extra["thetta"] == 1
    with pytest.raises(va.ConfigError, match="did you mean 'theta'"):
        va.load_config(scara_config, ["controller.thetta=1"])
    data = {"robot": {"urdf": str(scara_urdf)}, "disturbance": {"type": "ramp"}}
    with pytest.warns(DeprecationWarning, match="sim.load.config_from_dict"):
        assert config.config_from_dict(data).disturbance.type == "ramp"
