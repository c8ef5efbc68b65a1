"""The HTML animation: export in process, then check it in a real headless chromium.

The browser part drives Debian's /usr/bin/chromium through Playwright (never a
browser downloaded by Playwright), loads the exported page from a file: URL,
waits until every scene command has been replayed, and proves that the robot
is drawn: the canvas changes when the robot node is hidden, and between two
animation times. The same check must fail on a blank or broken page.
"""

from __future__ import annotations

import base64
import gzip
import os
import re
import struct
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

import voltage_asmc as va
from browser_pages import check_page
from voltage_asmc.errors import ConfigError
from voltage_asmc.results.animation import (
    subsample,
    visual_model,
    write_animation,
)

FPS = 10

# Short runs: 2 s of the SCARA (the default reference moves 0.06 rad/m in 2 s)
# and of the UR5 with a 4 s reference period so that it visibly moves.
RUNS = {
    "scara": ["simulation.duration=2"],
    "ur5": ["simulation.duration=2", "trajectory.period=4"],
}


def _children() -> list[int]:
    """Processes whose parent is this test process (from /proc)."""
    me, out = os.getpid(), []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == me:
                out.append(int(entry.name))
    return out


@pytest.fixture(scope="module")
def runs(scara_config, ur5_config):
    configs = {"scara": scara_config, "ur5": ur5_config}
    out = {}
    for name, overrides in RUNS.items():
        config = va.load_config(configs[name], overrides)
        setup = va.build(config)
        out[name] = (va.simulate(setup), setup.robot)
    return out


@pytest.fixture(scope="module")
def pages(runs, tmp_path_factory):
    folder = tmp_path_factory.mktemp("animations")
    before = set(_children())
    paths = {
        name: write_animation(r, folder / f"{name}.html", robot, FPS)
        for name, (r, robot) in runs.items()
    }
    # Exporting starts no meshcat server (or any other process).
    assert set(_children()) == before
    return paths


# ------------------------------------------------------------------ export, no browser


def test_subsample_takes_samples_at_the_frame_rate(runs):
    result, _ = runs["scara"]
    frames = subsample(result, FPS)
    assert len(frames.t) == 21  # 0, 0.1, ..., 2.0 s
    np.testing.assert_allclose(frames.t, np.arange(21) / FPS)
    # 1 ms control samples fall on every frame time: the frames are logged samples.
    rows = np.rint(frames.t / 0.001).astype(int)
    np.testing.assert_allclose(frames.q, result["q"][rows], atol=1e-12)
    np.testing.assert_allclose(frames.q_d, result["q_d"][rows], atol=1e-12)


@pytest.mark.parametrize("fps", [0, -5, float("nan")])
def test_bad_fps_is_a_config_error(runs, fps, tmp_path):
    result, robot = runs["scara"]
    with pytest.raises(ConfigError, match="fps"):
        write_animation(result, tmp_path / "a.html", robot, fps)
    assert list(tmp_path.iterdir()) == []


def test_page_is_self_contained(pages):
    html = pages["scara"].read_text()
    # No external resource: no src/href pointing outside the file, no fetch of a URL.
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", html)
    payload = re.search(r'id="scene-data"[^>]*>([^<]*)<', html).group(1)
    stream = gzip.decompress(base64.b64decode(payload))
    types, offset = [], 0
    while offset < len(stream):
        (size,) = struct.unpack(">I", stream[offset : offset + 4])
        types.append(umsgpack.unpackb(stream[offset + 4 : offset + 4 + size])["type"])
        offset += 4 + size
    assert offset == len(stream)
    assert types.count("set_object") >= 5  # 8 robot visuals + 2 paths + the marker
    assert types[-1] == "set_animation" and types.count("set_animation") == 1


def test_locked_joints_are_drawn_at_their_locked_values(panda_config):
    """Panda with the fingers locked at 0.02 m: each finger's visual sits where the
    full model (fingers at 0.02 m) puts it, for the same arm configuration."""
    cfg = va.load_config(panda_config)
    robot = va.Robot.from_config(cfg)
    reduced = visual_model(robot)
    full_geom = pin.buildGeomFromUrdf(
        robot.full_model,
        str(robot.urdf),
        pin.GeometryType.VISUAL,
        package_dirs=[str(p) for p in robot.package_dirs],
    )
    q_arm = np.array([0.3, -0.5, 0.2, -2.0, 0.1, 1.4, 0.6])
    q_full = pin.neutral(robot.full_model)
    for name, value in [
        *zip(robot.names, q_arm, strict=True),
        ("panda_finger_joint1", 0.02),
        ("panda_finger_joint2", 0.02),
    ]:
        q_full[robot.full_model.joints[robot.full_model.getJointId(name)].idx_q] = value
    placements = {}
    for model, geom, q in [(robot.model, reduced, q_arm), (robot.full_model, full_geom, q_full)]:
        data, gdata = model.createData(), pin.GeometryData(geom)
        pin.forwardKinematics(model, data, q)
        pin.updateGeometryPlacements(model, data, geom, gdata)
        placements[id(geom)] = {
            g.name: gdata.oMg[i].homogeneous for i, g in enumerate(geom.geometryObjects)
        }
    fingers = [n for n in placements[id(full_geom)] if "finger" in n]
    assert len(fingers) == 2
    for name in placements[id(full_geom)]:
        np.testing.assert_allclose(
            placements[id(reduced)][name], placements[id(full_geom)][name], atol=1e-12
        )
    left = placements[id(reduced)][fingers[0]][:3, 3]
    right = placements[id(reduced)][fingers[1]][:3, 3]
    assert np.linalg.norm(left - right) == pytest.approx(0.04, abs=1e-9)  # 2 x 0.02 m


def test_failed_export_leaves_nothing(runs, tmp_path):
    scara_result, _ = runs["scara"]
    _, ur5_robot = runs["ur5"]
    before = set(_children())
    with pytest.raises(ConfigError, match="joints"):
        write_animation(scara_result, tmp_path / "a.html", ur5_robot, FPS)
    assert list(tmp_path.iterdir()) == []
    assert set(_children()) == before


def test_animate_command_remakes_the_page(runs, tmp_path):
    from voltage_asmc.cli import main

    result, _ = runs["scara"]
    result.save(tmp_path / "run")
    assert main(["animate", str(tmp_path / "run"), "--fps", "4"]) == 0
    html = (tmp_path / "run" / "animation.html").read_text()
    assert "window.voltageAsmc.frames = 9;" in html  # 0..2 s at 4 fps
    assert main(["animate", str(tmp_path / "run"), "--out", str(tmp_path / "x.html")]) == 0
    assert "window.voltageAsmc.frames = 61;" in (tmp_path / "x.html").read_text()
    assert main(["animate", str(tmp_path / "missing")]) == 2


# ------------------------------------------------------------------ the browser


@pytest.mark.browser
@pytest.mark.parametrize("name", list(RUNS))
def test_robot_is_drawn_and_moves_in_chromium(browser, pages, name):
    found = check_page(browser, pages[name].as_uri())
    print(name, {k: v for k, v in found.items() if k != "requests"})
    assert found["meshes"] >= 3


@pytest.mark.browser
def test_check_fails_on_a_blank_page(browser, tmp_path):
    blank = tmp_path / "blank.html"
    blank.write_text("<!DOCTYPE html><html><body></body></html>")
    with pytest.raises(AssertionError, match="never became ready"):
        check_page(browser, blank.as_uri(), timeout_ms=2000)


@pytest.mark.browser
def test_check_fails_on_a_broken_page(browser, pages, tmp_path):
    html = pages["scara"].read_text()
    payload = re.search(r'id="scene-data"[^>]*>([^<]*)<', html).group(1)
    broken = tmp_path / "broken.html"
    # Truncate the compressed scene: the page loads the viewer but not the robot.
    broken.write_text(html.replace(payload, payload[: len(payload) // 2]))
    with pytest.raises(AssertionError):
        check_page(browser, broken.as_uri(), timeout_ms=10_000)


@pytest.mark.browser
def test_check_fails_on_a_page_without_the_robot(browser, pages, tmp_path):
    html = pages["scara"].read_text()
    empty = tmp_path / "no_robot.html"
    # The scene replays, then the robot is removed: only the empty scene is drawn.
    empty.write_text(
        html.replace(
            "  viewer.gui.close();",
            "  viewer.scene_tree.find(window.voltageAsmc.robot).set_property('visible', false);\n"
            "  window.voltageAsmc.robot = ['meshcat', 'nothing'];\n  viewer.gui.close();",
        )
    )
    with pytest.raises(AssertionError, match="no robot mesh|hiding the robot"):
        check_page(browser, empty.as_uri())


def test_interrupted_export_leaves_nothing(tmp_path, monkeypatch, scara_config):
    """Ctrl-C while the page is being built: simulate writes no result folder
    (all files go to a temporary folder first) and no process is left."""
    import voltage_asmc.results.animation as animation
    from voltage_asmc.cli import main

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(animation, "build_scene", interrupted)
    before = set(_children())
    args = ["simulate", str(scara_config), "--set", "simulation.duration=0.1"]
    # (the exit code is not checked here: cli.main drops the 130 that typer returns)
    main([*args, "--out", str(tmp_path / "run"), "--no-plots"])
    assert list(tmp_path.iterdir()) == []
    assert set(_children()) == before
