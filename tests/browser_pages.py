"""Driving Debian's chromium on exported pages (shared by the browser tests).

Playwright from PyPI launches /usr/bin/chromium (never a browser Playwright
downloads) with the flags measured in tech-notes (WebGL renders only with
swiftshader allowed). Every request other than the page's own file is
refused and recorded.
"""

from __future__ import annotations

import base64
import io
import re
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
VIEWPORT = {"width": 640, "height": 480}
READY = "window.voltageAsmc && (window.voltageAsmc.ready || window.voltageAsmc.error)"


@contextmanager
def chromium_context() -> Iterator:
    """A persistent Playwright context of /usr/bin/chromium in a fresh profile."""
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as profile, sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            profile,
            executable_path=str(CHROMIUM),
            headless=True,
            args=CHROMIUM_ARGS,
            viewport=VIEWPORT,
        )
        # Anything that is not the file itself is refused (and still recorded).
        context.route(re.compile(r"^(https?|wss?|ftp)://"), lambda route: route.abort())
        try:
            yield context
        finally:
            context.close()


def png(data_url: str) -> np.ndarray:
    """The RGBA image of a PNG data URL."""
    import matplotlib.image as mpimg

    return mpimg.imread(io.BytesIO(base64.b64decode(data_url.split(",", 1)[1])), format="png")


def differing_mask(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pixels whose colour differs by more than 2 %."""
    return np.abs(a[..., :3] - b[..., :3]).max(axis=-1) > 0.02


def differing(a: np.ndarray, b: np.ndarray) -> int:
    return int(differing_mask(a, b).sum())


def watched_page(browser) -> tuple:
    """A new page and the lists its page errors and requested URLs are appended to."""
    page = browser.new_page()
    errors: list[str] = []
    requests: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("request", lambda r: requests.append(r.url))
    return page, errors, requests


def check_page(browser, url: str, timeout_ms: float = 30_000) -> dict:
    """Load ``url``, wait for the scene and return what was measured; raise
    AssertionError unless the robot is drawn, moves, the page has no errors and
    makes no request besides itself."""
    page, errors, requests = watched_page(browser)
    try:
        page.goto(url)
        try:
            page.wait_for_function(
                "window.voltageAsmc && (window.voltageAsmc.ready || window.voltageAsmc.error)",
                timeout=timeout_ms,
            )
        except Exception as exc:  # playwright's TimeoutError
            raise AssertionError(f"the scene never became ready: {exc}") from None
        state = page.evaluate("window.voltageAsmc")
        assert state["ready"] and not state["error"], f"the page failed: {state['error']}"
        assert errors == [], f"page errors: {errors}"
        robot_meshes = page.evaluate(
            """() => { let n = 0;
                viewer.scene_tree.find(window.voltageAsmc.robot).object.traverse(
                    (o) => { if (o.isMesh) n += 1; });
                return n; }"""
        )
        assert robot_meshes > 0, "no robot mesh in the scene tree"
        # Hide the reference first, so that only the robot can make a difference.
        page.evaluate(
            "viewer.scene_tree.find(window.voltageAsmc.reference).set_property('visible', false)"
        )
        page.evaluate("viewer.animator.pause(); viewer.animator.seek(0)")
        start = png(page.evaluate("viewer.capture_image()"))
        page.evaluate("viewer.animator.seek(window.voltageAsmc.duration)")
        end = png(page.evaluate("viewer.capture_image()"))
        page.evaluate(
            "viewer.scene_tree.find(window.voltageAsmc.robot).set_property('visible', false)"
        )
        hidden = png(page.evaluate("viewer.capture_image()"))
        robot_only = end
        found = {
            "meshes": robot_meshes,
            "moved": differing(start, end),
            "robot": differing(hidden, robot_only),
            "requests": requests,
        }
        assert found["robot"] > 2000, f"hiding the robot changes {found['robot']} pixels"
        assert found["moved"] > 200, f"the robot moves {found['moved']} pixels"
        assert requests == [url], f"requests besides the page: {requests}"
        assert errors == [], f"page errors: {errors}"
        return found
    finally:
        page.close()


def robot_pixels(page, t: float) -> np.ndarray:
    """Pixels of the robot at animation time ``t`` [s] (the reference hidden):
    the frame with the robot against the same frame without it."""
    page.evaluate(
        "viewer.scene_tree.find(window.voltageAsmc.reference).set_property('visible', false)"
    )
    page.evaluate(f"viewer.animator.pause(); viewer.animator.seek({t})")
    shown = png(page.evaluate("viewer.capture_image()"))
    robot = "viewer.scene_tree.find(window.voltageAsmc.robot)"
    page.evaluate(f"{robot}.set_property('visible', false)")
    hidden = png(page.evaluate("viewer.capture_image()"))
    page.evaluate(f"{robot}.set_property('visible', true)")
    return differing_mask(shown, hidden)


def pieces(mask: np.ndarray) -> list[int]:
    """Sizes of the connected pieces of ``mask`` (8-connected), largest first."""
    from scipy import ndimage

    labels, count = ndimage.label(mask, structure=np.ones((3, 3)))
    return sorted(np.bincount(labels.ravel())[1:].tolist(), reverse=True) if count else []


def open_scene(browser, url: str, timeout_ms: float = 60_000):
    """(page, page errors, requests) once the scene at ``url`` is ready; AssertionError
    if it never gets ready or reports an error."""
    page, errors, requests = watched_page(browser)
    page.goto(url)
    try:
        page.wait_for_function(READY, timeout=timeout_ms)
    except Exception as exc:  # playwright's TimeoutError
        page.close()
        raise AssertionError(f"the scene never became ready: {exc}") from None
    return page, errors, requests


def link_pixels(page, t: float, nodes: dict[str, list[str]]) -> dict[str, np.ndarray]:
    """Pixels of each link alone at animation time ``t`` [s]: ``nodes`` maps a link
    to the scene paths of its visuals (e.g. ``meshcat/robot/visuals/link3_0``)."""
    import json

    page.evaluate(
        "viewer.scene_tree.find(window.voltageAsmc.reference).set_property('visible', false)"
    )
    page.evaluate(f"viewer.animator.pause(); viewer.animator.seek({t})")
    every = [p for paths in nodes.values() for p in paths]
    show = (
        "(paths, on) => paths.forEach((p) => viewer.scene_tree.find(p.split('/'))"
        ".set_property('visible', on))"
    )
    page.evaluate(f"({show})({json.dumps(every)}, false)")
    empty = png(page.evaluate("viewer.capture_image()"))
    out = {}
    for link, paths in nodes.items():
        page.evaluate(f"({show})({json.dumps(paths)}, true)")
        out[link] = differing_mask(png(page.evaluate("viewer.capture_image()")), empty)
        page.evaluate(f"({show})({json.dumps(paths)}, false)")
    page.evaluate(f"({show})({json.dumps(every)}, true)")
    return out


def touching(a: np.ndarray, b: np.ndarray, gap: int = 3) -> bool:
    """True if the pixel sets ``a`` and ``b`` touch (within ``gap`` pixels)."""
    from scipy import ndimage

    return bool((ndimage.binary_dilation(a, iterations=gap) & b).any())
