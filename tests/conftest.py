"""Shared fixtures: small Drake diagrams built from the real systems and files."""

from __future__ import annotations

import os

# The suite runs in two pytest-xdist workers (pyproject's addopts) on a 2-core machine; OpenMP
# threads that spin while they wait would steal the other worker's core. Set before torch loads.
if os.environ.get("PYTEST_XDIST_WORKER"):
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numpy as np
import pytest
from crowdsteer.systems.diff_drive import add_robot_model
from pydrake.geometry import GeometryInstance, ProximityProperties, SceneGraph
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from pydrake.systems.rendering import MultibodyPositionToGeometryPose

from crowdsteer.world.robots import get_profile


def add_anchored(scene_graph: SceneGraph, source, shape, xyz, name, perception=False):
    from pydrake.geometry import IllustrationProperties, PerceptionProperties

    gid = scene_graph.RegisterAnchoredGeometry(
        source, GeometryInstance(RigidTransform(list(xyz)), shape, name)
    )
    scene_graph.AssignRole(source, gid, ProximityProperties())
    if perception:
        scene_graph.AssignRole(source, gid, PerceptionProperties())
        scene_graph.AssignRole(source, gid, IllustrationProperties())
    return gid


@pytest.fixture
def robot_rig():
    """SceneGraph + a Turtlebot at q = (x, y, yaw) given later; returns a builder factory."""

    def make(q=(0.0, 0.0, 0.0), obstacles=(), perception=False):
        builder = DiagramBuilder()
        sg = builder.AddSystem(SceneGraph())
        plant = MultibodyPlant(0.0)
        plant.RegisterAsSourceForSceneGraph(sg)
        _, body, _ = add_robot_model(plant, get_profile("turtlebot2"), "robot0")
        plant.Finalize()
        src = sg.RegisterSource("test_world")
        for i, (shape, xyz) in enumerate(obstacles):
            add_anchored(sg, src, shape, xyz, f"obs{i}", perception)
        to_pose = builder.AddSystem(MultibodyPositionToGeometryPose(plant))
        q_src = builder.AddSystem(ConstantVectorSource(np.array(q, float)))
        builder.Connect(q_src.get_output_port(), to_pose.get_input_port())
        builder.Connect(to_pose.get_output_port(), sg.get_source_pose_port(plant.get_source_id()))
        frame = plant.GetBodyFrameIdOrThrow(body.index())
        return builder, sg, plant, frame

    return make
