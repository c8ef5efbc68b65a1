"""model/urdf_read.py: the lxml reading of a URDF vouches only for files yourdfpy
accepts, and then says what yourdfpy says (links, joints, inertials, meshes, mimic)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import yourdfpy
from lxml import etree

from edge_corpus import ROOT
from test_edges_robot import BROKEN, INERTIA1, JOINT1, LIMIT1, SCARA_URDF
from voltage_asmc.model.erd import example_robot_data_urdfs
from voltage_asmc.model.urdf_read import read_clean

#: URDF texts that are well formed XML but that the reading must leave to yourdfpy
UNCLEAN = {
    "no robot name": SCARA_URDF.replace('<robot name="scara">', "<robot>"),
    "joint without name": SCARA_URDF.replace(JOINT1, '<joint type="revolute">'),
    "limit without effort": SCARA_URDF.replace(LIMIT1, LIMIT1.replace('effort="500" ', "")),
    "limit without lower": SCARA_URDF.replace(LIMIT1, LIMIT1.replace('lower="-2.6" ', "")),
    "two-number origin": SCARA_URDF.replace('xyz="0 0 0"', 'xyz="0 0"', 1),
    "word in an axis": SCARA_URDF.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 z"/>', 1),
    "inertia without izz": SCARA_URDF.replace(INERTIA1, INERTIA1.replace(' izz="0.108355"', "")),
    "geometry with two shapes": SCARA_URDF.replace(
        "<geometry>", '<geometry><sphere radius="0.1"/>', 1
    ),
    "mesh without filename": SCARA_URDF.replace(
        "<geometry>", "<geometry><mesh/></geometry><geometry>", 1
    ),
    "element before a shape": SCARA_URDF.replace("<geometry>", "<geometry><shape/>", 1),
    "word in a safety controller": SCARA_URDF.replace(
        LIMIT1, LIMIT1 + '<safety_controller k_velocity="fast"/>', 1
    ),
    "word in a calibration": SCARA_URDF.replace(LIMIT1, LIMIT1 + '<calibration rising="x"/>', 1),
    "processing instruction in a geometry": SCARA_URDF.replace("<geometry>", "<geometry><?x?>", 1),
    "an entity that adds a link": SCARA_URDF.replace(
        '<robot name="scara">',
        '<!DOCTYPE robot [<!ENTITY e \'<link name="c"/>\'>]>\n<robot name="scara">&e;',
        1,
    ),
    "two mimic elements": SCARA_URDF.replace(
        LIMIT1, LIMIT1 + '<mimic joint="joint1"/><mimic joint="joint2"/>', 1
    ),
}


def _urdfs() -> dict[str, bytes]:
    out = {"scara": SCARA_URDF.encode()}
    out["comments in a geometry"] = SCARA_URDF.replace(
        "<geometry>", "<geometry><!-- a shape follows -->", 1
    ).encode()
    for k, (text, _) in BROKEN.items():
        out[f"broken: {k}"] = text if isinstance(text, bytes) else text.encode()
    for name, path in example_robot_data_urdfs().items():
        out[f"erd: {name}"] = path.read_bytes()
    return out


def _parse(text: bytes):
    try:
        root = etree.fromstring(text, etree.XMLParser(resolve_entities=False))
    except etree.XMLSyntaxError:
        return None
    return root if root.tag == "robot" else None


#: the files the reading vouches for (the others are left to yourdfpy: the edge tests)
CLEAN = {
    k: v for k, v in _urdfs().items() if (r := _parse(v)) is not None and read_clean(r) is not None
}


def test_the_reading_vouches_for_the_scara_and_most_shipped_robots():
    """The agreement test below runs on these: the SCARA, its variants that are still
    well formed (a wrong mass is for check_urdf to refuse) and nearly every
    example-robot-data URDF."""
    assert {"scara", "comments in a geometry", "broken: negative mass"} <= set(CLEAN)
    erd = [k for k in CLEAN if k.startswith("erd: ")]
    assert len(erd) >= 0.8 * len(example_robot_data_urdfs()) and "erd: ur5" in erd


def _yourdfpy(tmp_path, text: bytes):
    path = tmp_path / "robot.urdf"
    path.write_bytes(text)
    robot = yourdfpy.URDF.load(
        str(path), load_meshes=False, build_scene_graph=False, build_collision_scene_graph=False
    )
    return robot


def test_the_shipped_scara_is_read_without_yourdfpy():
    tree = read_clean(_parse(SCARA_URDF.encode()))
    assert tree is not None
    assert [j.name for j in tree.joints] == ["joint1", "joint2", "joint3", "tool_joint"]


@pytest.mark.parametrize("name", sorted(UNCLEAN))
def test_what_is_not_plainly_well_formed_is_left_to_yourdfpy(name):
    assert _parse(UNCLEAN[name].encode()) is not None  # well formed XML ...
    assert read_clean(_parse(UNCLEAN[name].encode())) is None  # ... but not vouched for


@pytest.mark.parametrize("name", sorted(CLEAN))
def test_a_clean_reading_agrees_with_yourdfpy(name, tmp_path):
    """Whenever the reading vouches for a file, yourdfpy loads and validates it and finds
    the same links, inertials [kg, kg m^2], visual meshes, joints and mimic joints."""
    tree = read_clean(_parse(CLEAN[name]))
    robot = _yourdfpy(tmp_path, CLEAN[name])
    assert robot.validate(), robot.errors
    theirs = robot.robot
    assert tree.name == theirs.name
    assert [lk.name for lk in tree.links] == [lk.name for lk in theirs.links]
    for ours, their in zip(tree.links, theirs.links, strict=True):
        assert (ours.inertial is None) == (their.inertial is None)
        if ours.inertial is not None:
            np.testing.assert_array_equal(ours.inertial.mass, their.inertial.mass)
            np.testing.assert_array_equal(ours.inertial.inertia, their.inertial.inertia)
        meshes = [v.geometry.mesh and v.geometry.mesh.filename for v in their.visuals]
        assert [v.geometry.mesh and v.geometry.mesh.filename for v in ours.visuals] == meshes
    fields = ("name", "type", "parent", "child")
    assert [[getattr(j, f) for f in fields] for j in tree.joints] == [
        [getattr(j, f) for f in fields] for j in theirs.joints
    ]
    assert [j.mimic for j in tree.joints] == [j.mimic and j.mimic.joint for j in theirs.joints]


@pytest.mark.slow  # a fresh interpreter
def test_loading_the_scara_does_not_import_yourdfpy_or_trimesh():
    code = (
        "import sys, voltage_asmc as va; from voltage_asmc.sim import build; "
        f"build(va.load_config({str(ROOT / 'configs' / 'scara.yaml')!r})); "
        "print(sorted(m for m in ('yourdfpy', 'trimesh') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
