"""The depth camera sees a box at its known distance; out-of-range pixels map to constants."""

import numpy as np
import pytest
from crowdsteer.systems.depth_camera import DepthCameraConfig, add_depth_camera, postprocess_depth
from pydrake.geometry import Box


def _render(robot_rig, box_x, cfg=DepthCameraConfig()):
    # Camera at x = 0.11 in the robot frame, looking along +x; a 2 m wide wall face at box_x-0.1.
    obstacles = [(Box(0.2, 3.0, 2.0), (box_x, 0.0, 1.0))] if box_x is not None else []
    builder, sg, plant, frame = robot_rig((0.0, 0.0, 0.0), obstacles, perception=True)
    _, post = add_depth_camera(builder, sg, frame, (0.11, 0.0, 0.45), cfg, "robot0")
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    return post, post.GetOutputPort("depth").Eval(post.GetMyContextFromRoot(ctx))


def test_box_at_known_distance(robot_rig):
    post, depth = _render(robot_rig, 3.0)
    assert depth.shape == (120, 150) and depth.dtype == np.float32
    # Depth is along the optical axis: the face at x = 2.9 is 2.79 m from the camera.
    assert depth[60, 75] == pytest.approx(2.79, abs=0.02)
    assert np.all(np.isfinite(depth))


def test_far_and_near_map_to_constants(robot_rig):
    _, empty = _render(robot_rig, None)
    assert np.all(empty == 5.0)  # nothing in range -> max range
    _, near = _render(robot_rig, 1.0)  # face 0.79 m away, closer than 1.4 m
    assert near[60, 75] == pytest.approx(1.4)


def test_postprocess_noise_is_bounded_and_seeded():
    cfg = DepthCameraConfig(noise_std_m=0.2)
    raw = np.array([[0.0, np.inf, np.nan, 3.0]], np.float32)
    a = postprocess_depth(raw, cfg, np.random.default_rng(1))
    b = postprocess_depth(raw, cfg, np.random.default_rng(1))
    np.testing.assert_array_equal(a, b)
    assert np.all((a >= 1.4) & (a <= 5.0))
    clean = postprocess_depth(raw, DepthCameraConfig(), None)
    np.testing.assert_allclose(clean, [[1.4, 5.0, 5.0, 3.0]], rtol=1e-6)


def test_postprocess_maps_every_kind_of_pixel_as_the_plain_rule_does():
    """Against the rule written out: non-finite or beyond max -> max, below min -> min."""
    cfg = DepthCameraConfig()
    rng = np.random.default_rng(3)
    raw = rng.uniform(-1.0, 7.0, (120, 150)).astype(np.float32)
    raw.flat[rng.choice(raw.size, 300, replace=False)] = np.inf
    raw.flat[rng.choice(raw.size, 300, replace=False)] = np.nan
    raw.flat[rng.choice(raw.size, 30, replace=False)] = -np.inf
    raw[0, :5] = [0.0, 1.4, 5.0, 4.999, 1.4001]
    keep = raw.copy()
    want = np.where(~np.isfinite(raw), 5.0, np.clip(raw, 1.4, 5.0))
    got = postprocess_depth(raw, cfg, None)
    np.testing.assert_array_equal(got, want.astype(np.float32))
    assert got.dtype == np.float32
    np.testing.assert_array_equal(raw, keep)  # the renderer's image is left as it was
