"""A third-party-style robot for the export tests: a two-link arm whose visuals are
OBJ meshes that mix faces with texture coordinates (``f v/vt/vn``) and faces
without (``f v//vn``), as some vendors' exports do; meshcat's viewer fails on
them unless they are normalised."""

from __future__ import annotations

from pathlib import Path

import voltage_asmc as va

#: link name -> (box size [m], box centre in the link frame [m], rgba)
LINKS = {
    "base": ((0.24, 0.24, 0.30), (0.0, 0.0, 0.15), "0.4 0.4 0.45 1"),
    "upper": ((0.46, 0.10, 0.08), (0.20, 0.0, 0.0), "0.95 0.55 0.15 1"),
    "fore": ((0.36, 0.08, 0.06), (0.15, 0.0, 0.0), "0.2 0.45 0.8 1"),
}


def mixed_obj(size, centre) -> str:
    """A box as OBJ text: its first six faces with texture coordinates, the rest without."""
    import trimesh

    box = trimesh.creation.box(size)
    box.apply_translation(centre)
    lines = ["# exported by a CAD tool", "o part"]
    lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in box.vertices]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1"]
    lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in box.face_normals]
    lines.append("g textured")
    half = len(box.faces) // 2
    for k, (a, b, c) in enumerate(box.faces):
        if k == half:
            lines.append("g plain")
        n = k + 1
        if k < half:
            lines.append(f"f {a + 1}/1/{n} {b + 1}/2/{n} {c + 1}/3/{n}")
        else:
            lines.append(f"f {a + 1}//{n} {b + 1}//{n} {c + 1}//{n}")
    return "\n".join(lines) + "\n"


def _link(name: str, mass: float) -> str:
    size, centre, rgba = LINKS[name]
    inertial = (
        ""
        if name == "base"
        else f"""
    <inertial><origin xyz="{centre[0]} 0 0"/><mass value="{mass}"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>"""
    )
    return f"""  <link name="{name}">{inertial}
    <visual><geometry><mesh filename="meshes/{name}.obj"/></geometry>
      <material name="{name}_colour"><color rgba="{rgba}"/></material></visual>
  </link>
"""


def write_mesh_robot(folder: Path) -> Path:
    """Write ``folder/arm.urdf`` and its OBJ meshes; return the URDF's path."""
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    for name, (size, centre, _) in LINKS.items():
        (folder / "meshes" / f"{name}.obj").write_text(mixed_obj(size, centre))
    joint = """  <joint name="{0}" type="revolute"><parent link="{1}"/><child link="{2}"/>
    <origin xyz="{3} 0 {4}"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="100" velocity="3"/></joint>
"""
    urdf = (
        '<?xml version="1.0"?>\n<robot name="vendor_arm">\n'
        + _link("base", 0)
        + _link("upper", 2.0)
        + _link("fore", 1.0)
        + joint.format("j1", "base", "upper", 0.0, 0.34)
        + joint.format("j2", "upper", "fore", 0.40, 0.08)
        + "</robot>\n"
    )
    path = folder / "arm.urdf"
    path.write_text(urdf)
    return path


def mesh_robot_run(folder: Path, config: Path, duration: float = 2.0):
    """(result, robot) of the proposed controller on the arm of :func:`write_mesh_robot`,
    with the motors, gains and reference of ``config`` (the SCARA's)."""
    urdf = write_mesh_robot(folder)
    cfg = va.load_config(
        config,
        [
            f"robot.urdf={urdf}",
            "robot.joints=[j1, j2]",
            "initial.q=[0.04, 0.05]",
            f"simulation.duration={duration}",
            "trajectory.period=4",
        ],
    )
    setup = va.build(cfg)
    return va.simulate(setup), setup.robot


def face_forms(obj: str) -> set[str]:
    """The face vertex forms of an OBJ text (independent of the package's parser)."""
    forms = set()
    for line in obj.splitlines():
        if line.startswith("f "):
            for vertex in line.split()[1:]:
                forms.add("/".join("x" if p else "" for p in vertex.split("/")))
    return forms
