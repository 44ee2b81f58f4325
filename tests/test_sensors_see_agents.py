"""Both sensors see what matters: a walker and a second robot, at known poses and as they move.

The scene is the real open room with the real pedestrian bodies (legs for the lidar, the mesh
for the camera) and a second Turtlebot. Expected lidar ranges come from an independent
ray-circle intersection against the leg and footprint circles at the lidar's height; expected
depth pixels from the pinhole model of the camera's intrinsics.
"""

from __future__ import annotations

import numpy as np
import pytest

from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.world.robots import get_profile

TB = get_profile("turtlebot2")
LEG_OFFSET_M, LEG_RADIUS_M = 0.11, 0.07  # systems/pedestrian_body.py: legs either side
FOV = np.deg2rad(240.0)

SCENE = """
name: agents
description: a walker crossing ahead and a parked second robot
world: worlds/open.sdf
time_limit_s: 30
sensors: {depth: {noise_std_m: 0.0}}
robots:
  - {profile: turtlebot2, start: {x: 0.0, y: 0.0, yaw: 0.0}, goal: {x: -5.0, y: 5.0}}
  - {profile: turtlebot2, start: {x: 1.2, y: -1.6, yaw: 0.7}, goal: {x: -5.0, y: -5.0}}
pedestrians:
  - count: 1
    spawn: {x: 2.6, y: -0.6}
    route: [[2.6, 6.0]]
    speed_mean: 1.0
    speed_std: 0.0
"""


def _ray_circles(origin, angles, centres, radii, max_range):
    """Range (B,) along each ray from ``origin`` to the nearest circle, else ``max_range``."""
    d = np.column_stack([np.cos(angles), np.sin(angles)])
    out = np.full(len(angles), max_range)
    for c, r in zip(centres, radii, strict=True):
        oc = origin - c
        b = d @ oc
        disc = b**2 - (oc @ oc - r**2)
        t = -b - np.sqrt(np.where(disc >= 0, disc, np.nan))
        hit = (disc >= 0) & (t > 0)
        out = np.where(hit, np.minimum(out, np.where(hit, t, np.inf)), out)
    return np.minimum(out, max_range)


@pytest.fixture(scope="module")
def core(tmp_path_factory):
    path = tmp_path_factory.mktemp("agents") / "agents.yaml"
    path.write_text(SCENE)
    c = CrowdCore(EnvConfig(str(path), depth=True))
    c.reset(0)
    return c


def _walker(core) -> np.ndarray:
    """x, y, heading of the one walker, read from the crowd system's state."""
    ped = core.world.crowd.states(core.world._sub(core.world.crowd, core.ctx))
    return ped[0, [0, 1, 4]]


def _expected_scan(core) -> np.ndarray:
    x, y, yaw = core.robot_states[0, :3]
    origin = np.array([x, y]) + TB.lidar_xyz_m[0] * np.array([np.cos(yaw), np.sin(yaw)])
    wx, wy, wh = _walker(core)
    side = np.array([-np.sin(wh), np.cos(wh)])  # the walker's left
    legs = [np.array([wx, wy]) + s * LEG_OFFSET_M * side for s in (1.0, -1.0)]
    other = core.robot_states[1, :2]
    angles = yaw + np.linspace(-FOV / 2, FOV / 2, 512)
    centres = [*legs, other]
    radii = [LEG_RADIUS_M, LEG_RADIUS_M, TB.footprint_radius_m]
    return _ray_circles(origin, angles, centres, radii, 4.0)


def _ranges(core) -> np.ndarray:
    return np.asarray(core.raw_readings[2][0])


def test_lidar_sees_the_walkers_legs_and_the_other_robot(core):
    core.reset(0)
    expected = _expected_scan(core)
    got = _ranges(core)
    assert (expected < 4.0).sum() > 20  # legs and the robot cover many beams
    np.testing.assert_allclose(got, expected, atol=2e-3)
    # The nearest return toward the walker is its near leg's surface (the walker faces north,
    # so its legs stand 0.11 m west and east of its centre).
    wx, wy, _ = _walker(core)
    bearing = np.arctan2(wy, wx - TB.lidar_xyz_m[0])
    beam = int(round((bearing + FOV / 2) / FOV * 511))
    near_leg = np.hypot(wx - LEG_OFFSET_M - TB.lidar_xyz_m[0], wy) - LEG_RADIUS_M
    assert got[beam - 12 : beam + 13].min() == pytest.approx(near_leg, abs=0.01)


def test_lidar_returns_move_with_the_walker(core):
    core.reset(0)
    before = _ranges(core).copy()
    for _ in range(15):
        core.step(np.zeros((2, 2)))
    wx, wy, wh = _walker(core)
    assert wy > -0.6 + 0.5 and wh == pytest.approx(np.pi / 2, abs=0.05)  # it walked north
    np.testing.assert_allclose(_ranges(core), _expected_scan(core), atol=2e-3)
    assert not np.allclose(before, _ranges(core))


def _depth(core) -> np.ndarray:
    # The observation builder normalizes; read the camera's metres from the diagram.
    return core.world.diagram.GetOutputPort("robot0_depth").Eval(core.ctx)


def _column_of(core, point_xy) -> float:
    """Image column (0 = left) of a point in W for robot 0's camera (pinhole, square pixels)."""
    x, y, yaw = core.robot_states[0, :3]
    cam = np.array([x, y]) + TB.camera_xyz_m[0] * np.array([np.cos(yaw), np.sin(yaw)])
    rel = point_xy - cam
    fwd = rel @ [np.cos(yaw), np.sin(yaw)]
    left = rel @ [-np.sin(yaw), np.cos(yaw)]
    f = 60.0 / np.tan(np.deg2rad(49.5) / 2)  # 120 rows over the 49.5 deg vertical field of view
    return 74.5 - f * left / fwd, fwd


def test_depth_camera_sees_the_walker_where_the_pinhole_model_puts_it(core):
    core.reset(0)
    for k in range(2):
        wx, wy, _ = _walker(core)
        col, fwd = _column_of(core, np.array([wx, wy]))
        depth = _depth(core)
        row = depth[60]  # the camera's height (0.45 m): the walker's legs
        near = np.flatnonzero(row < 4.9)
        assert near.size > 3, k
        # The silhouette is centred where the pinhole model puts the walker...
        assert abs(near.mean() - col) < 4.0, (k, near.mean(), col)
        # ...at the distance of its near side (legs and clothing within ~0.25 m of its centre).
        assert fwd - 0.3 < row[near].min() < fwd, (k, row[near].min(), fwd)
        # Up at torso height the body is wider than the legs' gap: a solid block of pixels.
        torso_row = int(round(60 - (1.16 - 0.45) / fwd * (60.0 / np.tan(np.deg2rad(24.75)))))
        assert (depth[torso_row] < 4.9).sum() >= near.size
        for _ in range(10):
            core.step(np.zeros((2, 2)))
    assert wy > -0.6  # it moved between the two looks


def test_depth_camera_sees_the_other_robot(core):
    # Turn robot 0 toward robot 1 (parked at (1.2, -1.6)) and look at it.
    core.reset(0)
    for _ in range(40):
        core.step(np.array([[0.0, -0.4], [0.0, 0.0]]))
        if core.robot_states[0, 2] <= -np.arctan2(1.6, 1.2) + 0.02:
            break
    col, fwd = _column_of(core, core.robot_states[1, :2])
    # Row 68 looks 3.5 deg down: the other robot's body at ~0.35 m height, the floor beyond 5 m.
    row = _depth(core)[68]
    near = np.flatnonzero(row < 4.9)
    assert near.size > 5 and abs(near.mean() - col) < 5.0, (near.mean(), col)
    assert fwd - TB.footprint_radius_m - 0.1 < row[near].min() < fwd, (row[near].min(), fwd)
