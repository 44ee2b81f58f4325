"""Builds the CrowdSteer world Diagram for a scenario and resets it per episode.

Diagram (per robot i, names prefixed ``robot{i}_``)::

    command(i) -> DiffDriveBase(i) -> positions -> Mux -> MatrixGain
        -> MultibodyPositionToGeometryPose -> SceneGraph <- Pedestrians | RecordedCrowd
    SceneGraph.query -> Lidar2D(i) -> ranges(i)
    SceneGraph.query -> RgbdSensor(i) -> DepthPostprocess(i) -> depth(i)
    robot states, agents -> EpisodeMonitor -> outcome, clearance, target

The MultibodyPlant holds the SDF world and robots but is not stepped: the bases move the robots
kinematically (see systems/diff_drive.py). Diagram inputs ``robot{i}_command`` are exported unless
controller systems are given, in which case they close the loop inside the diagram.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from pydrake.geometry import (
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
    SceneGraph,
)
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import Context, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Demultiplexer, MatrixGain, Multiplexer
from pydrake.systems.rendering import MultibodyPositionToGeometryPose

from crowdsteer.errors import InputError
from crowdsteer.systems.controllers import CommandGate
from crowdsteer.systems.depth_camera import DepthCameraConfig, DepthPostprocess, add_depth_camera
from crowdsteer.systems.diff_drive import DiffDriveBase, add_robot_model
from crowdsteer.systems.episode_monitor import EpisodeMonitor, MonitorConfig, MonitorTargets
from crowdsteer.systems.lidar import Lidar2D, LidarConfig
from crowdsteer.systems.pedestrians import Pedestrians
from crowdsteer.systems.planar_scene import PlanarScene, build_planar_scene
from crowdsteer.systems.recorded_crowd import RecordedCrowd
from crowdsteer.world.robots import get_profile, scenario_limits
from crowdsteer.world.sampling import EpisodeSpec, sample_placed
from crowdsteer.world.scenario import Scenario, ScenarioError
from crowdsteer.world.trajectories import RecordedCrowdData

STATIC_BAND_M = (0.02, 2.5)  # height band whose static shapes are the collision map

RESAMPLE_TRIES = 20  # draws of a recorded crowd's time offset (see World._free_start)
START_CLEARANCE_M = 1.0  # least distance from a robot's start to a recorded person at t = 0


@dataclass
class World:
    """A built diagram and handles to its systems."""

    scenario: Scenario
    diagram: Diagram
    plant: MultibodyPlant
    scene_graph: SceneGraph
    bases: list[DiffDriveBase]
    lidars: list[Lidar2D | None]
    depths: list[DepthPostprocess | None]
    crowd: Pedestrians | RecordedCrowd | None
    monitor: EpisodeMonitor
    planar: PlanarScene
    static_map: tuple[np.ndarray, np.ndarray]  # (rects, circles) footprint of walls/obstacles
    meshcat: Meshcat | None = None
    visualizer: MeshcatVisualizer | None = None
    controllers: list[LeafSystem] = field(default_factory=list)

    @property
    def num_robots(self) -> int:
        return len(self.bases)

    def sample(self, seed: int) -> EpisodeSpec:
        """The episode of ``seed``: robots, walkers and, for a recorded crowd, a time offset
        that leaves every robot's start clear (see ``_free_start``)."""
        episode = self._sample_placed(seed)
        if isinstance(self.crowd, RecordedCrowd):
            episode = self._free_start(episode)
        return episode

    def _free_start(self, episode: EpisodeSpec) -> EpisodeSpec:
        """A recorded crowd ignores the robot, so a robot placed on a person collides at t = 0:
        the recording's time offset is redrawn (from a stream of the episode's seed) until no
        person is within ``START_CLEARANCE_M`` of any robot's start; after ``RESAMPLE_TRIES``
        draws the offset with the most room is used."""
        rc = self.scenario.recorded_crowd
        rng = np.random.default_rng([episode.seed, 0x5A4E])
        starts = episode.robot_poses[:, :2]
        best, offset = (-np.inf, episode.recorded_time_offset_s), episode.recorded_time_offset_s
        for _ in range(RESAMPLE_TRIES):
            pos, _, present = self.crowd.placed_sample(offset, rc.offset, np.deg2rad(rc.yaw_deg))
            p = pos[present]
            room = (np.linalg.norm(p[:, None] - starts[None], axis=-1).min() if len(p)
                    else np.inf)  # fmt: skip
            if room >= START_CLEARANCE_M:
                return replace(episode, recorded_time_offset_s=float(offset))
            best = max(best, (room, offset))
            lo, hi = rc.time_offset_s.lo, rc.time_offset_s.hi
            offset = float(rng.uniform(lo, hi)) if hi > lo else lo
        return replace(episode, recorded_time_offset_s=float(best[1]))

    def _sample_placed(self, seed: int) -> EpisodeSpec:
        return sample_placed(self.scenario, seed, self.static_map)

    def _sub(self, system, context: Context) -> Context:
        return self.diagram.GetMutableSubsystemContext(system, context)

    def reset(self, context: Context, episode: EpisodeSpec) -> None:
        """Put an episode's initial conditions into ``context`` (time reset to 0).

        ``context`` is this world's diagram context; when the world is a subsystem of a larger
        diagram, pass its subcontext and set the root context's time yourself.
        """
        try:
            context.SetTime(0.0)
        except RuntimeError:  # a subcontext: Drake lets only the root context change time
            pass
        for i, base in enumerate(self.bases):
            x, y, yaw = episode.robot_poses[i]
            base.set_state(self._sub(base, context), x, y, yaw)
        for k, lidar in enumerate(self.lidars):
            if lidar is not None:
                lidar.set_noise_seed(self._sub(lidar, context), episode.seed * 31 + k)
        for k, depth in enumerate(self.depths):
            if depth is not None:
                depth.set_noise_seed(self._sub(depth, context), episode.seed * 37 + k)
        if isinstance(self.crowd, Pedestrians):
            self.crowd.set_plan(self._sub(self.crowd, context), episode.pedestrians)
        elif isinstance(self.crowd, RecordedCrowd):
            rc = self.scenario.recorded_crowd
            self.crowd.set_placement(
                self._sub(self.crowd, context),
                episode.recorded_time_offset_s,
                rc.offset,
                np.deg2rad(rc.yaw_deg),
            )
        self.monitor.set_targets(
            self._sub(self.monitor, context),
            MonitorTargets([t.copy() for t in episode.targets]),
        )
        for c in self.controllers:
            reset = getattr(c, "reset", None)
            if reset is not None:
                reset(self._sub(c, context), episode)

    def make_simulator(self) -> Simulator:
        return Simulator(self.diagram)


def advance_one_step(simulator: Simulator, dt: float) -> None:
    """Advance ``simulator`` to the next multiple of ``dt`` seconds: exactly one control tick.

    ``AdvanceTo(t + dt)`` accumulates rounding in t, and every few hundred steps the target lands
    just past or short of a periodic event, so one call ran two ticks of every discrete system or
    none (measured: 4 of 3,000 steps); snapping to the tick grid keeps one call one tick."""
    t = simulator.get_context().get_time()
    simulator.AdvanceTo((round(t / dt) + 1) * dt)


def static_frame_poses(plant: MultibodyPlant) -> dict:
    """X_WF of every body frame welded to the world (the SDF world's links)."""
    ctx = plant.CreateDefaultContext()
    out = {}
    for body in plant.GetBodiesWeldedTo(plant.world_body()):
        fid = plant.GetBodyFrameIdIfExists(body.index())
        if fid is not None:
            out[fid] = plant.EvalBodyPoseInWorld(ctx, body)
    return out


@dataclass
class _Build:
    """What the steps of ``build_world`` share while the diagram is being assembled."""

    scenario: Scenario
    builder: DiagramBuilder
    scene_graph: SceneGraph
    plant: MultibodyPlant
    robot_frames: list
    static_poses: dict
    static_map: tuple[np.ndarray, np.ndarray]
    dt: float

    @property
    def num_robots(self) -> int:
        return len(self.scenario.robots)


def _add_plant(scenario: Scenario) -> _Build:
    """SceneGraph, the MultibodyPlant with the world SDF and one model per robot, and the static
    footprint (walls and obstacles) every planner and the monitor use."""
    builder = DiagramBuilder()
    scene_graph = builder.AddSystem(SceneGraph())
    scene_graph.set_name("scene_graph")
    plant = MultibodyPlant(0.0)
    plant.RegisterAsSourceForSceneGraph(scene_graph)
    Parser(plant, "world").AddModels(file_name=str(scenario.world))
    robot_bodies = []
    for i, rs in enumerate(scenario.robots):
        _, body, _ = add_robot_model(plant, get_profile(rs.profile), f"robot{i}")
        robot_bodies.append(body)
    plant.Finalize()
    static_poses = static_frame_poses(plant)
    robot_frames = [plant.GetBodyFrameIdOrThrow(b.index()) for b in robot_bodies]
    static_scene = build_planar_scene(
        scene_graph.model_inspector(), robot_frames, static_poses, Role.kProximity
    )
    fp = static_scene.footprint(*STATIC_BAND_M)
    static_map = (fp.static_rects, fp.static_circles)
    check_positions_free(scenario, static_map)
    return _Build(scenario, builder, scene_graph, plant, robot_frames, static_poses, static_map,
                  scenario.dt_s)  # fmt: skip


def _add_crowd(b: _Build) -> Pedestrians | RecordedCrowd | None:
    """The simulated or recorded pedestrians, posing their bodies in SceneGraph."""
    sc = b.scenario
    crowd: Pedestrians | RecordedCrowd | None = None
    if sc.recorded_crowd is not None:
        data = RecordedCrowdData.load(sc.recorded_crowd.file, sc.recorded_crowd.frame_period_s)
        crowd = b.builder.AddSystem(RecordedCrowd(b.scene_graph, data))
    elif sc.num_pedestrians > 0:
        crowd = b.builder.AddSystem(
            Pedestrians(b.scene_graph, sc.num_pedestrians, b.num_robots, b.static_map, dt=b.dt)
        )
    if crowd is not None:
        crowd.set_name("crowd")
        b.builder.Connect(
            crowd.GetOutputPort("geometry_pose"),
            b.scene_graph.get_source_pose_port(crowd.source_id),
        )
    return crowd


def _add_bases(b: _Build):
    """One DiffDriveBase per robot; their (x, y, yaw) pose the plant's robots in SceneGraph, and
    their states are gathered in one ``robot_states`` vector."""
    sc, builder, plant, num_r = b.scenario, b.builder, b.plant, b.num_robots
    limits = scenario_limits(sc)
    bases = []
    for i, rs in enumerate(sc.robots):
        base = builder.AddSystem(DiffDriveBase(get_profile(rs.profile), limits, b.dt))
        base.set_name(f"robot{i}_base")
        bases.append(base)
    mux = builder.AddSystem(Multiplexer([3] * num_r))
    mux.set_name("robot_positions")
    gather = np.zeros((plant.num_positions(), 3 * num_r))
    for i in range(num_r):
        joint = plant.GetJointByName(f"robot{i}_planar")
        for k in range(3):
            gather[joint.position_start() + k, 3 * i + k] = 1.0
        builder.Connect(bases[i].GetOutputPort("positions"), mux.get_input_port(i))
    gain = builder.AddSystem(MatrixGain(gather))
    gain.set_name("plant_positions")
    to_pose = builder.AddSystem(MultibodyPositionToGeometryPose(plant))
    to_pose.set_name("plant_pose")
    builder.Connect(mux.get_output_port(), gain.get_input_port())
    builder.Connect(gain.get_output_port(), to_pose.get_input_port())
    builder.Connect(
        to_pose.get_output_port(), b.scene_graph.get_source_pose_port(plant.get_source_id())
    )
    states = builder.AddSystem(Multiplexer([5] * num_r))
    states.set_name("robot_states")
    for i, base in enumerate(bases):
        builder.Connect(base.GetOutputPort("state"), states.get_input_port(i))
    return bases, states


def _add_monitor(b: _Build, crowd, states) -> EpisodeMonitor:
    """The episode monitor (outcomes, clearance, current targets) and the exported outputs."""
    sc, builder = b.scenario, b.builder
    radii = np.array([get_profile(r.profile).footprint_radius_m for r in sc.robots])
    ev = sc.events
    monitor = builder.AddSystem(
        EpisodeMonitor(
            b.num_robots, crowd.count if crowd is not None else 0, radii, b.static_map,
            MonitorConfig(sc.time_limit_s, ev.goal_tolerance_m, ev.waypoint_tolerance_m,
                          ev.collision_clearance_m),
            b.dt,
        )
    )  # fmt: skip
    monitor.set_name("monitor")
    builder.Connect(states.get_output_port(), monitor.GetInputPort("robot_states"))
    if crowd is not None:
        builder.Connect(crowd.GetOutputPort("agents"), monitor.GetInputPort("agents"))
        builder.ExportOutput(crowd.GetOutputPort("agents"), "agents")
    builder.ExportOutput(monitor.GetOutputPort("outcome"), "outcome")
    for name in ("clearance", "static_clearance", "moving_clearance"):
        builder.ExportOutput(monitor.GetOutputPort(name), name)
    builder.ExportOutput(monitor.GetOutputPort("target"), "target")
    builder.ExportOutput(states.get_output_port(), "robot_states")
    return monitor


def _add_sensors(b: _Build, planar: PlanarScene, bases, use_lidar: bool, use_depth: bool):
    """Per robot: the geometry-query lidar and the VTK depth camera (each optional)."""
    sc, builder = b.scenario, b.builder
    ls, ds = sc.sensors.lidar, sc.sensors.depth
    lidars: list[Lidar2D | None] = []
    depths: list[DepthPostprocess | None] = []
    for i, rs in enumerate(sc.robots):
        prof = get_profile(rs.profile)
        lid = None
        if use_lidar:
            lid = builder.AddSystem(
                Lidar2D(planar, i, prof.lidar_xyz_m,
                        LidarConfig(ls.num_beams, ls.fov_deg, ls.max_range_m, ls.noise_std_m),
                        b.dt)
            )  # fmt: skip
            lid.set_name(f"robot{i}_lidar")
            builder.Connect(
                b.scene_graph.get_query_output_port(), lid.GetInputPort("geometry_query")
            )
            builder.ExportOutput(lid.GetOutputPort("ranges"), f"robot{i}_ranges")
        lidars.append(lid)
        dep = None
        if use_depth:
            cfg = DepthCameraConfig(
                ds.width, ds.height, ds.fov_y_deg, ds.min_range_m, ds.max_range_m, ds.noise_std_m
            )
            _, dep = add_depth_camera(
                builder, b.scene_graph, b.robot_frames[i], prof.camera_xyz_m, cfg, f"robot{i}",
                b.dt,
            )  # fmt: skip
            builder.ExportOutput(dep.GetOutputPort("depth"), f"robot{i}_depth")
        depths.append(dep)
        builder.ExportOutput(bases[i].GetOutputPort("state"), f"robot{i}_state")
    return lidars, depths


def _add_controllers(b: _Build, controllers, bases, monitor, lidars, depths) -> None:
    """Each robot's controller in the loop behind a CommandGate (a robot with an outcome stops
    and stays as an obstacle for the others), or ``robot{i}_command`` exported for a driver
    outside the diagram (the training environment, the teacher)."""
    builder, num_r = b.builder, b.num_robots
    if controllers is None:
        for i, base in enumerate(bases):
            builder.ExportInput(base.GetInputPort("command"), f"robot{i}_command")
        return
    if len(controllers) != num_r:
        raise ValueError(f"{len(controllers)} controllers for {num_r} robots")
    targets = builder.AddSystem(Demultiplexer([2] * num_r))
    targets.set_name("targets")
    builder.Connect(monitor.GetOutputPort("target"), targets.get_input_port())
    for i, ctrl in enumerate(controllers):
        builder.AddSystem(ctrl)
        ctrl.set_name(f"robot{i}_controller")
        builder.Connect(bases[i].GetOutputPort("state"), ctrl.GetInputPort("state"))
        builder.Connect(targets.get_output_port(i), ctrl.GetInputPort("target"))
        if ctrl.HasInputPort("ranges"):
            if lidars[i] is None:
                raise InputError("the controller needs the lidar, which is disabled")
            builder.Connect(lidars[i].GetOutputPort("ranges"), ctrl.GetInputPort("ranges"))
        if ctrl.HasInputPort("depth"):
            if depths[i] is None:
                raise InputError("the controller needs the depth camera, which is disabled")
            builder.Connect(depths[i].GetOutputPort("depth"), ctrl.GetInputPort("depth"))
        gate = builder.AddSystem(CommandGate(num_r, i))
        gate.set_name(f"robot{i}_gate")
        builder.Connect(ctrl.GetOutputPort("command"), gate.GetInputPort("command"))
        builder.Connect(monitor.GetOutputPort("outcome"), gate.GetInputPort("outcome"))
        builder.Connect(gate.GetOutputPort("command"), bases[i].GetInputPort("command"))


def build_world(
    scenario: Scenario,
    *,
    lidar: bool | None = None,
    depth: bool | None = None,
    controllers: list[LeafSystem] | None = None,
    meshcat: Meshcat | None = None,
) -> World:
    """Build the diagram of ``scenario``. ``lidar``/``depth`` override the scenario's sensors.

    ``controllers``: one system per robot with inputs ``state`` (5), ``ranges`` (if lidar),
    ``target`` (2) and output ``command`` (2); when omitted, ``robot{i}_command`` is exported.
    The steps: plant and static map, crowd, robot bases, monitor, sensors, controllers, viewer.
    """
    use_lidar = scenario.sensors.lidar.enabled if lidar is None else lidar
    use_depth = scenario.sensors.depth.enabled if depth is None else depth
    b = _add_plant(scenario)
    crowd = _add_crowd(b)
    planar = build_planar_scene(
        b.scene_graph.model_inspector(),
        b.robot_frames + (crowd.frames if crowd is not None else []),
        b.static_poses, Role.kProximity,
    )  # fmt: skip
    bases, states = _add_bases(b)
    if isinstance(crowd, Pedestrians):
        b.builder.Connect(states.get_output_port(), crowd.GetInputPort("robot_states"))
    monitor = _add_monitor(b, crowd, states)
    lidars, depths = _add_sensors(b, planar, bases, use_lidar, use_depth)
    _add_controllers(b, controllers, bases, monitor, lidars, depths)
    visualizer = None
    if meshcat is not None:
        params = MeshcatVisualizerParams()
        params.publish_period = b.dt
        params.role = Role.kIllustration
        visualizer = MeshcatVisualizer.AddToBuilder(b.builder, b.scene_graph, meshcat, params)
    diagram = b.builder.Build()
    diagram.set_name(f"crowdsteer_{scenario.name}")
    return World(
        scenario, diagram, b.plant, b.scene_graph, bases, lidars, depths, crowd, monitor, planar,
        b.static_map, meshcat, visualizer, list(controllers or []),
    )  # fmt: skip


def check_positions_free(scenario: Scenario, static_map) -> None:
    """Load-time check: robot start and goal regions must not lie inside walls."""
    from crowdsteer.world.geometry import min_distance

    for i, rs in enumerate(scenario.robots):
        radius = get_profile(rs.profile).footprint_radius_m
        for what, pose in (("start", rs.start), ("goal", rs.goal)):
            corners = np.array(
                [
                    [x, y]
                    for x in (pose.x.lo, pose.x.mid, pose.x.hi)
                    for y in (pose.y.lo, pose.y.mid, pose.y.hi)
                ]
            )
            d = min_distance(corners, *static_map)
            if np.all(d <= radius):
                raise ScenarioError(
                    scenario.source,
                    f"robots[{i}].{what}",
                    f"position ({pose.x.mid:g}, {pose.y.mid:g}) is inside a wall "
                    f"or closer than the robot radius {radius:g} m to one",
                )
        for k, wp in enumerate(rs.waypoints):
            if min_distance(np.array([wp]), *static_map)[0] <= 0.0:
                raise ScenarioError(
                    scenario.source,
                    f"robots[{i}].waypoints[{k}]",
                    f"waypoint {wp} is inside a wall",
                )


def static_map_of(scenario: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """The scenario world's static footprint (rects, circles), from a sensorless build of its
    Diagram."""
    return build_world(scenario, lidar=False, depth=False).static_map
