"""Running one episode of a built world and recording what happened."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from crowdsteer.world.builder import World, advance_one_step, build_world
from crowdsteer.world.events import Outcome, nearest_pedestrian_distance
from crowdsteer.world.scenario import Scenario


@dataclass
class EpisodeResult:
    """Trajectories and outcome of one episode (robot 0 is the reported robot)."""

    scenario: str
    seed: int
    dt: float
    outcomes: list[str]
    outcome_times_s: list[float]
    robot_states: np.ndarray  # (T+1, R, 5): x, y, yaw, v, w at every control step
    agents: np.ndarray  # (T+1, N, 5): x, y, vx, vy, present
    goals: np.ndarray  # (R, 2)
    min_clearance_m: np.ndarray  # (R,)
    extra: dict = field(default_factory=dict)

    @property
    def steps(self) -> int:
        return self.robot_states.shape[0] - 1

    @property
    def outcome(self) -> str:
        return self.outcomes[0]

    def path_length_m(self, robot: int = 0) -> float:
        xy = self.robot_states[:, robot, :2]
        return float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1)))

    def time_s(self, robot: int = 0) -> float:
        return float(self.outcome_times_s[robot])

    def min_pedestrian_distance_m(self, robot: int = 0) -> float:
        """Smallest centre-to-centre distance to a pedestrian over the episode (inf if none)."""
        d = [
            nearest_pedestrian_distance(s[robot : robot + 1, :2], a)[0]
            for s, a in zip(self.robot_states, self.agents, strict=True)
        ]
        return float(np.min(d)) if d else float("inf")

    def summary(self) -> dict:
        mpd = self.min_pedestrian_distance_m()
        return {
            "scenario": self.scenario,
            "seed": self.seed,
            "outcome": self.outcome,
            "outcomes": self.outcomes,
            "time_s": round(self.time_s(), 3),
            "path_length_m": round(self.path_length_m(), 3),
            "steps": self.steps,
            "min_clearance_m": round(float(self.min_clearance_m[0]), 3),
            "min_pedestrian_distance_m": None if not np.isfinite(mpd) else round(mpd, 3),
        }


def make_controllers(kind: str, scenario: Scenario, checkpoint: str | None = None) -> list:
    """One controller system per robot of ``scenario`` for method ``kind`` (see methods.py)."""
    from crowdsteer.evaluation.methods import make_method_controllers, parse_method

    return make_method_controllers(parse_method(kind, checkpoint), scenario)


def make_commander(kind: str, world: World):
    """What drives a controller-less world for method ``kind`` (the teacher), else None."""
    if kind != "teacher":
        return None
    from crowdsteer.learn.teacher import TeacherCommander

    return TeacherCommander(world)


def _command(world: World, ctx, robot: int, commanded: np.ndarray | None) -> np.ndarray:
    """The command robot ``robot`` sends at this step: the commander's, or its controller's."""
    if commanded is not None:
        return np.asarray(commanded[robot], float)
    ctrl = world.controllers[robot]
    return np.asarray(ctrl.GetOutputPort("command").Eval(world._sub(ctrl, ctx)), float)


def run_episode(
    world: World, seed: int, record_meshcat: bool = False, commander=None, recorder=None
) -> EpisodeResult:
    """Reset ``world`` to episode ``seed`` and simulate until every robot has an outcome.

    ``commander`` drives a world built without controllers: ``commander.reset(ctx, episode)``
    once, then ``commander.commands()`` (R, 2) is fixed on the ``robot{i}_command`` inputs before
    every step (the privileged teacher runs this way). ``recorder`` (``mcap_log.McapRecorder``)
    gets ``start(ctx, episode)`` after the reset and ``record(ctx, command)`` before every step:
    the readings the robot acts on and the command it sends."""
    sim = world.make_simulator()
    ctx = sim.get_mutable_context()
    episode = world.sample(seed)
    world.reset(ctx, episode)
    d = world.diagram
    dt = world.scenario.dt_s
    n_agents = world.crowd.count if world.crowd is not None else 0
    outcome_port = d.GetOutputPort("outcome")
    states_port = d.GetOutputPort("robot_states")
    clearance_port = d.GetOutputPort("clearance")
    agents_port = d.GetOutputPort("agents") if n_agents else None
    states, agents, min_clear = [], [], np.full(world.num_robots, np.inf)

    def record() -> np.ndarray:
        states.append(states_port.Eval(ctx).reshape(world.num_robots, 5).copy())
        agents.append(
            agents_port.Eval(ctx).reshape(n_agents, 5).copy() if agents_port else np.zeros((0, 5))
        )
        min_clear[:] = np.minimum(min_clear, clearance_port.Eval(ctx))
        return outcome_port.Eval(ctx).astype(int)

    cmd_ports = []
    if commander is not None:
        commander.reset(ctx, episode)
        cmd_ports = [d.GetInputPort(f"robot{i}_command") for i in range(world.num_robots)]
        for port in cmd_ports:
            port.FixValue(ctx, np.zeros(2))
    if record_meshcat and world.visualizer is not None:
        world.visualizer.StartRecording(False)
    sim.Initialize()
    outcome = record()
    times = np.where(outcome != Outcome.RUNNING, 0.0, np.nan)
    max_steps = int(np.ceil(world.scenario.time_limit_s / dt))
    if recorder is not None:
        recorder.start(ctx, episode)
    for _ in range(max_steps):
        if np.all(outcome != Outcome.RUNNING):
            break
        cmds = None
        if commander is not None:
            cmds = commander.commands()
            for port, cmd in zip(cmd_ports, cmds, strict=True):
                port.FixValue(ctx, np.asarray(cmd, float))
        if recorder is not None:
            recorder.record(ctx, _command(world, ctx, recorder.robot, cmds))
        advance_one_step(sim, dt)
        outcome = record()
        newly = (outcome != Outcome.RUNNING) & np.isnan(times)
        times[newly] = ctx.get_time()
    if record_meshcat and world.visualizer is not None:
        world.visualizer.StopRecording()
        world.visualizer.PublishRecording()
    times = np.where(np.isnan(times), ctx.get_time(), times)
    return EpisodeResult(
        scenario=world.scenario.name,
        seed=seed,
        dt=dt,
        outcomes=[Outcome(int(o)).label for o in outcome],
        outcome_times_s=[float(t) for t in times],
        robot_states=np.array(states),
        agents=np.array(agents),
        goals=episode.goals,
        min_clearance_m=min_clear.copy(),
    )


def simulate(
    scenario: Scenario,
    seed: int,
    controller: str = "goal",
    meshcat=None,
    lidar: bool | None = None,
    depth: bool | None = None,
    checkpoint: str | None = None,
    mcap: str | Path | None = None,
) -> tuple[World, EpisodeResult]:
    """Build ``scenario`` with ``controller`` in the loop and run episode ``seed``; ``mcap``:
    also write the episode there as MCAP (both sensors on; see evaluation/mcap_log.py)."""
    from crowdsteer.evaluation.methods import sensors_for

    controllers = make_controllers(controller, scenario, checkpoint)
    need_lidar, need_depth = sensors_for(controllers)
    world = build_world(
        scenario,
        controllers=controllers or None,
        meshcat=meshcat,
        lidar=need_lidar or bool(lidar) or mcap is not None,
        depth=need_depth or bool(depth) or mcap is not None,
    )
    commander = make_commander(controller, world)
    recorder = None
    if mcap is not None:
        from crowdsteer.evaluation.mcap_log import McapRecorder

        recorder = McapRecorder(mcap, world)
    try:
        return world, run_episode(world, seed, meshcat is not None, commander, recorder)
    finally:
        if recorder is not None:
            recorder.close()
