"""The lidar system against hand-computed distances to known boxes and cylinders."""

import numpy as np
import pytest
from crowdsteer.systems.lidar import Lidar2D, LidarConfig
from crowdsteer.systems.planar_scene import UnsupportedGeometryError, build_planar_scene
from pydrake.geometry import Mesh, Role
from tests_helpers import POST, WALL

from crowdsteer.paths import sdf_dir


def _scan(robot_rig, q, obstacles, cfg):
    builder, sg, plant, frame = robot_rig(q, obstacles)
    scene = build_planar_scene(sg.model_inspector(), [frame], {}, Role.kProximity)
    dut = builder.AddSystem(Lidar2D(scene, 0, (0.05, 0.0, 0.30), cfg))
    builder.Connect(sg.get_query_output_port(), dut.GetInputPort("geometry_query"))
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    return dut.GetOutputPort("ranges").Eval(dut.GetMyContextFromRoot(ctx))


def test_ranges_to_box_and_cylinder(robot_rig):
    cfg = LidarConfig(num_beams=241, fov_deg=240.0, max_range_m=4.0)  # 1 degree per beam
    r = _scan(robot_rig, (0.0, 0.0, 0.0), [WALL, POST], cfg)
    assert r.shape == (241,)
    assert r[120] == pytest.approx(2.9 - 0.05)  # straight ahead to the wall face
    assert r[210] == pytest.approx(2.0 - np.sqrt(0.25 - 0.05**2))  # 90 deg left to the post
    assert r[0] == 4.0  # 120 deg right: nothing there -> max range
    assert np.all(np.isfinite(r)) and r.min() > 0.2  # never sees its own body


def test_scan_follows_robot_pose(robot_rig):
    cfg = LidarConfig(num_beams=241)
    # Robot at x = 1 facing +y: the post (centre (0, 2)) is ahead, slightly left of the lidar.
    r = _scan(robot_rig, (1.0, 0.0, np.pi / 2), [WALL, POST], cfg)
    # Lidar origin in W: (1, 0.05). Beam straight ahead (+y) misses the post (x = 1 > 0.5).
    assert r[120] == 4.0
    # Beam 90 deg right points at +x: the wall face at x = 2.9 is 1.9 m away.
    assert r[30] == pytest.approx(1.9)


def test_noise_is_seeded_and_bounded(robot_rig):
    cfg = LidarConfig(num_beams=241, noise_std_m=0.05)
    a = _scan(robot_rig, (0, 0, 0), [WALL, POST], cfg)
    b = _scan(robot_rig, (0, 0, 0), [WALL, POST], cfg)
    np.testing.assert_array_equal(a, b)
    assert a[120] != pytest.approx(2.85, abs=1e-6)
    assert np.all((a >= 0) & (a <= 4.0))
    assert a[0] == 4.0  # no-hit beams stay at max range


def test_unsupported_shape_is_a_build_time_error(robot_rig):
    mesh = (Mesh(str(sdf_dir() / "pedestrian" / "pedestrian.obj")), (2.0, 0.0, 0.0))
    builder, sg, plant, frame = robot_rig((0, 0, 0), [mesh])
    with pytest.raises(UnsupportedGeometryError, match="Mesh"):
        build_planar_scene(sg.model_inspector(), [frame], {}, Role.kProximity)
