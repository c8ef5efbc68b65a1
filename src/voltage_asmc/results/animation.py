"""A self-contained Meshcat HTML animation of a run, exported in process.

The robot's URDF visuals (Pinocchio's visual ``GeometryModel`` of the
*reduced* model, so locked joints are drawn at their locked values) move
along the simulated q(t) at real speed; the reference is drawn as the
end-effector path of q_d (orange line) beside the path of q (blue line),
with a translucent orange sphere at the reference end-effector position
moving along q_d(t). Meshcat's own controls (play, pause, reset, time
scrubber) drive the animation.

No server and no subprocess: :class:`HtmlWindow` stands in for meshcat's
``ViewerWindow`` (``Visualizer(window=...)``), packs each command with
umsgpack in the order it is sent, and writes one HTML file holding the
viewer code (meshcat's ``main.min.js``) and the gzip-compressed command
stream. The page replays the commands synchronously in order, the
animation last (meshcat's stock ``static_html`` replays them as racing
asynchronous fetches, which can show a link in its old pose). The file
makes no network request when opened.
"""

from __future__ import annotations

import base64
import gzip
import json
import math
import os
import struct
import tempfile
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from ..errors import ConfigError, RobotError
from .result import Result
from ..model.robot import Robot

#: meshcat's default perspective camera field of view [deg] (three.js PerspectiveCamera)
_FOV_DEG = 75.0
ROOT = "robot"  # scene node of the robot's visuals: /meshcat/robot/visuals/<geometry>
REFERENCE = "reference"  # scene node of the reference marker and the two paths


class HtmlWindow:
    """A meshcat 'window' that records commands instead of talking to a server.

    ``meshcat.Visualizer(window=HtmlWindow())`` accepts it (meshcat only calls
    ``send`` and, for export, ``get_scene``); Pinocchio's MeshcatVisualizer
    only calls ``window.send``.
    """

    def __init__(self) -> None:
        self.commands: list[bytes] = []

    def send(self, command) -> None:
        import umsgpack

        self.commands.append(umsgpack.packb(command.lower()))

    def get_scene(self, title: str = "voltage-asmc", setup_js: str = "", caption: str = "") -> str:
        """The HTML page: viewer code, then the commands replayed in order."""
        return _page(self.commands, title, setup_js, caption)


def _viewer_js() -> str:
    import meshcat

    path = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"
    return path.read_text(encoding="utf-8")


def _page(commands: list[bytes], title: str, setup_js: str, caption: str) -> str:
    stream = b"".join(struct.pack(">I", len(c)) + c for c in commands)
    payload = base64.b64encode(gzip.compress(stream, compresslevel=9, mtime=0)).decode("ascii")
    viewer = _viewer_js()
    if "</script" in viewer.lower():  # pragma: no cover - would break the inline <script>
        raise RuntimeError("meshcat's main.min.js cannot be inlined (contains </script>)")
    return _TEMPLATE.format(
        title=_html_escape(title),
        caption=_html_escape(caption),
        viewer=viewer,
        payload=payload,
        setup=setup_js,
    )


def _html_escape(text: str) -> str:
    out = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return out.encode("ascii", "xmlcharrefreplace").decode("ascii")


# The commands are gzip-compressed (DecompressionStream, built into current
# browsers) because meshes are most of the file: a UR5 page shrinks ~3x.
_TEMPLATE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
  body {{ margin: 0; }}
  #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}
  #caption {{ position: absolute; left: 8px; bottom: 8px; padding: 4px 8px;
    font: 12px sans-serif; color: #fff; background: rgba(0, 0, 0, 0.45); border-radius: 4px; }}
</style>
</head>
<body>
<div id="meshcat-pane"></div>
<div id="caption">{caption}</div>
<script>
{viewer}
</script>
<script id="scene-data" type="application/octet-stream">{payload}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
window.voltageAsmc = {{ready: false, error: null}};
(async function () {{
  const text = document.getElementById("scene-data").textContent.trim();
  const packed = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
  const unzipped = new Blob([packed]).stream().pipeThrough(new DecompressionStream("gzip"));
  const bytes = new Uint8Array(await new Response(unzipped).arrayBuffer());
  const view = new DataView(bytes.buffer);
  let offset = 0, count = 0;
  while (offset < bytes.length) {{
    const size = view.getUint32(offset);
    offset += 4;
    viewer.handle_command_bytearray(bytes.slice(offset, offset + size));
    offset += size;
    count += 1;
  }}
{setup}
  viewer.gui.open();
  viewer.set_dirty();
  window.voltageAsmc.commands = count;
  window.voltageAsmc.ready = true;
}})().catch(function (err) {{
  window.voltageAsmc.error = String(err);
  document.getElementById("caption").textContent = "could not load the animation: " + err;
  throw err;
}});
</script>
</body>
</html>
"""


# ------------------------------------------------------------------ kinematics


@dataclass
class Frames:
    """The run subsampled at the animation rate.

    Attributes:
        t: Frame times [s] (k / fps).
        q: Joint positions at those times [rad | m], shape (K, n).
        q_d: Reference positions [rad | m], shape (K, n).
        fps: Frames per second.
    """

    t: np.ndarray
    q: np.ndarray
    q_d: np.ndarray
    fps: float


def subsample(result: Result, fps: float = 30.0) -> Frames:
    """q and q_d at t_k = t_0 + k / fps (linear interpolation of the log)."""
    if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
        raise ConfigError(f"fps must be a positive number, got {fps!r}", "fps")
    t = np.asarray(result.t, dtype=float)
    count = int(math.floor((t[-1] - t[0]) * fps + 1e-9)) + 1
    tk = t[0] + np.arange(count) / fps
    q = np.column_stack([np.interp(tk, t, result["q"][:, i]) for i in range(result.n)])
    q_d = np.column_stack([np.interp(tk, t, result["q_d"][:, i]) for i in range(result.n)])
    return Frames(tk, q, q_d, float(fps))


def visual_model(robot: Robot) -> pin.GeometryModel:
    """Visual geometry of the robot's reduced model (locked joints at their values)."""
    dirs = [str(p) for p in robot.package_dirs]
    try:
        return pin.buildGeomFromUrdf(
            robot.model, str(robot.urdf), pin.GeometryType.VISUAL, package_dirs=dirs
        )
    except (ValueError, RuntimeError) as exc:
        raise RobotError(f"cannot load the visual meshes of {robot.urdf}: {exc}") from None


def end_effector_frame(model: pin.Model) -> int:
    """The frame on the last joint that lies farthest from it (the tool tip)."""
    last = model.njoints - 1
    best, best_dist = None, -1.0
    for fid, frame in enumerate(model.frames):
        if frame.parentJoint == last:
            dist = float(np.linalg.norm(frame.placement.translation))
            if dist > best_dist:
                best, best_dist = fid, dist
    if best is None:  # pragma: no cover - Pinocchio adds a frame per joint
        raise RobotError("the robot's last joint has no frame")
    return best


def camera_pose(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(target, position) in world coordinates [m] framing ``points`` (K, 3).

    The target is the centre of the points' bounding box (with the base at
    the origin); the camera looks from the front-right-above at the distance
    at which a sphere around the box fills the field of view.
    """
    pts = np.vstack([points, np.zeros((1, 3))])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    target = 0.5 * (lo + hi)
    radius = max(0.5 * float(np.linalg.norm(hi - lo)), 0.15) * 1.3
    distance = radius / math.sin(math.radians(_FOV_DEG) / 2)
    direction = np.array([1.0, 0.8, 0.55])
    return target, target + distance * direction / np.linalg.norm(direction)


# ------------------------------------------------------------------ the scene


def _placements(robot: Robot, gmodel, gdata, data, q: np.ndarray) -> list[np.ndarray]:
    pin.forwardKinematics(robot.model, data, robot.pin_q(q))
    pin.updateGeometryPlacements(robot.model, data, gmodel, gdata)
    out = []
    for g, M in zip(gmodel.geometryObjects, gdata.oMg, strict=True):
        T = M.homogeneous.copy()
        T[:3, :3] = T[:3, :3] @ np.diag(g.meshScale)  # as Pinocchio's MeshcatVisualizer
        out.append(T)
    return out


def _ee_positions(robot: Robot, data, fid: int, qs: np.ndarray) -> np.ndarray:
    out = np.empty((len(qs), 3))
    for k, q in enumerate(qs):
        pin.framesForwardKinematics(robot.model, data, robot.pin_q(q))
        out[k] = data.oMf[fid].translation
    return out


def build_scene(result: Result, robot: Robot, fps: float = 30.0, play: bool = True):
    """Send the whole animated scene to an :class:`HtmlWindow`; return (window, camera JS)."""
    with warnings.catch_warnings():  # meshcat imports its (unused) server: pyzmq deprecations
        warnings.simplefilter("ignore", DeprecationWarning)
        import meshcat
        import meshcat.geometry as mg
        from meshcat.animation import Animation
        from pinocchio.visualize import MeshcatVisualizer

    if robot.names != list(result.joint_names):
        raise ConfigError(
            f"the result's joints {list(result.joint_names)} are not the robot's {robot.names}",
            "robot.joints",
        )
    frames = subsample(result, fps)
    gmodel = visual_model(robot)
    window = HtmlWindow()
    vis = meshcat.Visualizer(window=window)
    viz = MeshcatVisualizer(robot.model, None, gmodel)
    viz.initViewer(viewer=vis)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        viz.loadViewerModel(rootNodeName=ROOT)
    failed = [str(w.message) for w in caught if "get_image" not in str(w.message)]
    if failed:
        raise RobotError(f"cannot draw the robot {robot.urdf}: {failed[0]}")

    data = robot.model.createData()
    gdata = pin.GeometryData(gmodel)
    names = [viz.getViewerNodeName(g, pin.GeometryType.VISUAL) for g in gmodel.geometryObjects]
    fid = end_effector_frame(robot.model)
    ee_q = _ee_positions(robot, data, fid, frames.q)
    ee_d = _ee_positions(robot, data, fid, frames.q_d)

    size = max(float(np.ptp(np.vstack([ee_q, ee_d, np.zeros((1, 3))]), axis=0).max()), 0.1)
    marker = f"{REFERENCE}/target"
    vis[f"{REFERENCE}/path_q_d"].set_object(
        mg.Line(mg.PointsGeometry(ee_d.T.astype(np.float32)), mg.LineBasicMaterial(color=0xE69F00))
    )
    vis[f"{REFERENCE}/path_q"].set_object(
        mg.Line(mg.PointsGeometry(ee_q.T.astype(np.float32)), mg.LineBasicMaterial(color=0x0072B2))
    )
    vis[marker].set_object(
        mg.Sphere(0.03 * size + 0.01),
        mg.MeshPhongMaterial(color=0xE69F00, transparent=True, opacity=0.45),
    )

    anim = Animation(default_framerate=frames.fps)
    points = [ee_q, ee_d]
    for k, q in enumerate(frames.q):
        Ts = _placements(robot, gmodel, gdata, data, q)
        points.append(np.array([T[:3, 3] for T in Ts]))
        marker_T = np.eye(4)
        marker_T[:3, 3] = ee_d[k]
        if k == 0:  # the pose shown before the animation starts
            for name, T in zip(names, Ts, strict=True):
                vis[name].set_transform(T)
            vis[marker].set_transform(marker_T)
        with anim.at_frame(vis, k) as frame:
            for name, T in zip(names, Ts, strict=True):
                frame[name].set_transform(T)
            frame[marker].set_transform(marker_T)
    vis.set_animation(anim, play=play, repetitions=1)

    target, position = camera_pose(np.vstack(points))
    # meshcat's camera sits under a node that turns Z-up into three.js's Y-up:
    # world (x, y, z) is (x, z, -y) in the camera's and the orbit controls' frame.
    tx, ty, tz = (float(v) for v in target)
    px, py, pz = (float(v) for v in position)
    setup = (
        f"  viewer.camera.position.set({px:.4f}, {pz:.4f}, {-py:.4f});\n"
        f"  viewer.controls.target.set({tx:.4f}, {tz:.4f}, {-ty:.4f});\n"
        "  viewer.controls.update();\n"
        f"  window.voltageAsmc.duration = {frames.t[-1] - frames.t[0]:.6f};\n"
        f"  window.voltageAsmc.frames = {len(frames.t)};\n"
        f"  window.voltageAsmc.robot = {json.dumps(['meshcat', ROOT])};\n"
        f"  window.voltageAsmc.reference = {json.dumps(['meshcat', REFERENCE])};\n"
    )
    return window, setup


def animation_html(result: Result, robot: Robot | None = None, fps: float = 30.0) -> str:
    """The self-contained HTML page animating ``result`` (robot from its config if None)."""
    robot = robot if robot is not None else robot_of(result)
    window, setup = build_scene(result, robot, fps)
    title = f"{result.controller} on {robot.model.name or robot.urdf.stem}"
    caption = (
        f"{title}, {result.t[-1] - result.t[0]:g} s at real speed, {fps:g} fps. "
        "Blue: end-effector path of q; orange: path of q_d, sphere: reference end effector. "
        "Controls: Animations (play, pause, time)."
    )
    return window.get_scene(title=title, setup_js=setup, caption=caption)


def robot_of(result: Result) -> Robot:
    """The robot of a result's resolved config (its schema is all the robot needs)."""
    from ..config import parse_config

    cfg = parse_config(dict(result.config))
    return Robot.from_config(cfg)


def write_animation(
    result: Result, path: str | Path, robot: Robot | None = None, fps: float = 30.0
) -> Path:
    """Write the animation of ``result`` to ``path`` (complete or not at all); return it."""
    path = Path(path)
    html = animation_html(result, robot, fps)
    path.parent.mkdir(parents=True, exist_ok=True)
    _atomic_write_bytes(path, html.encode("utf-8"))
    return path.resolve()


def _atomic_write_bytes(path: Path, content: bytes) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(content)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it private; a page is meant to be shared
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
