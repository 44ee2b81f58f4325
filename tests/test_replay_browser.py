"""The demo's Meshcat replay opened in a real browser (headless Chromium): the scene, the goal
marker and the robot's path are in view. Skipped where Chromium is not installed (Debian:
``apt install chromium``; ``.ci/run`` installs it); run it with ``pytest -k browser``."""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

from crowdsteer.cli import main
from crowdsteer.evaluation.viz import GOAL_RGBA, TRAIL_RGBA

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _near(img: np.ndarray, rgb, tol: float) -> int:
    """Pixels within ``tol`` of ``rgb`` up to brightness (lit and shaded faces)."""
    px = img[..., :3].reshape(-1, 3).astype(float)
    bright = px.max(axis=1, keepdims=True)
    want = np.asarray(rgb[:3], float) / max(rgb[:3])
    ok = bright[:, 0] > 0.15
    return int((np.abs(px[ok] / bright[ok] - want).max(axis=1) < tol).sum())


@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (apt install chromium)")
def test_browser_shows_the_scene_the_goal_and_the_robot_path(tmp_path):
    from matplotlib.image import imread

    out = tmp_path / "demo"
    assert main(["demo", "--episodes", "1", "--out", str(out)]) == 0
    html = out / "dense-ped-crowdsteer-cpu-seed0.html"
    shot = tmp_path / "shot.png"
    subprocess.run(
        [CHROMIUM, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
         "--enable-unsafe-swiftshader", "--window-size=1200,800",
         "--virtual-time-budget=12000", f"--screenshot={shot}", html.as_uri()],
        check=True, capture_output=True, timeout=120,
    )  # fmt: skip
    img = imread(shot)
    assert img.shape[:2] == (800, 1200)
    assert img[..., :3].std() > 0.05  # not a blank page
    goal, trail = _near(img, GOAL_RGBA, 0.15), _near(img, TRAIL_RGBA, 0.15)
    assert goal > 30, f"goal marker not in view ({goal} magenta pixels)"
    assert trail > 30, f"robot path not in view ({trail} cyan pixels)"
