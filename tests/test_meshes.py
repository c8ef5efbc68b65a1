"""Meshes meshcat's viewer cannot parse are found (OBJ faces of mixed forms, COLLADA
sub-meshes with different inputs); the shipped robots' meshes are not."""

from __future__ import annotations

import voltage_asmc as va
from mesh_robot import mixed_obj
from voltage_asmc.results import animation
from voltage_asmc.results.meshes import dae_input_sets, obj_face_forms, obj_text, unreadable_reason


def test_mixed_obj_faces_are_found(tmp_path):
    text = mixed_obj((0.1, 0.2, 0.3), (0, 0, 0))
    assert obj_face_forms(text) == {"v/vt/vn", "v//vn"}
    (tmp_path / "m.obj").write_text(text)
    assert "v//vn, v/vt/vn" in unreadable_reason(tmp_path / "m.obj")
    (tmp_path / "ok.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 2 1\n")
    assert unreadable_reason(tmp_path / "ok.obj") is None


def test_dae_with_different_inputs_is_found():
    ns = 'xmlns="http://www.collada.org/2005/11/COLLADASchema"'
    dae = f"""<COLLADA {ns}><library_geometries><geometry><mesh>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/>
        <input semantic="TEXCOORD" source="#t" offset="1"/></triangles>
      <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/></triangles>
    </mesh></geometry></library_geometries></COLLADA>"""
    assert dae_input_sets(dae) == {frozenset({"VERTEX", "TEXCOORD"}), frozenset({"VERTEX"})}


def test_shipped_meshes_are_sent_as_they_are(ur5_config, panda_config):
    """The UR5's and the Panda's meshes need no normalising (they draw as they are)."""
    for name, config in (("ur5", ur5_config), ("panda", panda_config)):
        cfg = va.load_config(config)
        geom = animation.visual_model(va.Robot.from_config(cfg))
        paths = {g.meshPath for g in geom.geometryObjects if g.meshPath}
        assert paths and all(unreadable_reason(p) is None for p in paths), name


def test_normalised_obj_has_one_face_form():
    import numpy as np

    text = obj_text(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0.0]]), np.array([[0, 1, 2]]))
    assert obj_face_forms(text) == {"v"}
    assert text.splitlines()[-1] == "f 1 2 3"
