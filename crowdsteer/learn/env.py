"""Learning environments over the Drake world diagram.

``CrowdCore`` steps every robot of a scenario as its own agent (the paper's static stage has two
robots sharing one policy, Circle has four): actions (R, 2) in, per-robot observations, rewards,
terminations and reward terms out. The PPO rollout workers use it directly.
``CrowdSteerEnv`` is the gymnasium view of robot 0 (``gymnasium.make("CrowdSteer-v0",
scenario=...)``); any other robots of the scene follow the go-to-goal controller.

Episode ends for a robot when the monitor reports goal, collision or timeout, or (training default
``terminate_on_r_c``) when the paper's collision term fires (centre within 0.3 m of an obstacle):
the paper treats that distance as a collision, so continuing past it would teach nothing useful.
Timeouts are truncations (the learner bootstraps them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from crowdsteer.systems.controllers import go_to_goal
from crowdsteer.world.builder import advance_one_step, build_world
from crowdsteer.world.events import Outcome
from crowdsteer.world.observation import (
    FRAMES,
    GOAL_CLIP,
    ObservationBuilder,
    ObservationSpec,
)
from crowdsteer.world.reward import (
    TERMS,
    RewardConfig,
    collision_term,
    goal_term_from_events,
    oscillation_term,
    safedist_term,
)
from crowdsteer.world.robots import get_profile, scenario_limits
from crowdsteer.world.scenario import Scenario, load_scenario

__all__ = ["CrowdCore", "CrowdSteerEnv", "EnvConfig"]


@dataclass(frozen=True)
class EnvConfig:
    """What an environment simulates and pays. ``lidar``/``depth``: what the policy observes
    (the lidar is always simulated, because r_safedist needs the smallest range)."""

    scenario: str = "empty"
    lidar: bool = True
    depth: bool = True
    reward: RewardConfig = field(default_factory=RewardConfig)
    terminate_on_r_c: bool = True
    overrides: dict | None = None
    privileged: bool = False  # also an asymmetric critic's "privileged" key (privileged.py)
    frames: int = FRAMES  # frames per sensor stack (the policy network's ``frames``)


def observation_spec(scenario: Scenario) -> ObservationSpec:
    ls, ds = scenario.sensors.lidar, scenario.sensors.depth
    return ObservationSpec(
        ls.num_beams, ls.max_range_m, (ds.height, ds.width), ds.min_range_m, ds.max_range_m,
        scenario_limits(scenario),
    )  # fmt: skip


class CrowdCore:
    """All robots of one scenario as agents of one simulator (one diagram, one render engine)."""

    def __init__(self, cfg: EnvConfig):
        self.cfg = cfg
        self.scenario = load_scenario(cfg.scenario, cfg.overrides)
        self.world = build_world(self.scenario, lidar=True, depth=cfg.depth)
        self.num_robots = self.world.num_robots
        self.limits = scenario_limits(self.scenario)
        self.spec = observation_spec(self.scenario)
        self.dt = self.scenario.dt_s
        self.radii = np.array(
            [get_profile(r.profile).footprint_radius_m for r in self.scenario.robots]
        )
        self.sim = self.world.make_simulator()
        self.ctx = self.sim.get_mutable_context()
        d = self.world.diagram
        r = range(self.num_robots)
        self._cmd = [d.GetInputPort(f"robot{i}_command") for i in r]
        self._ranges = [d.GetOutputPort(f"robot{i}_ranges") for i in r]
        self._depth = [d.GetOutputPort(f"robot{i}_depth") for i in r] if cfg.depth else None
        self._states = d.GetOutputPort("robot_states")
        self._targets = d.GetOutputPort("target")
        self._outcome = d.GetOutputPort("outcome")
        self._clearance = d.GetOutputPort("clearance")
        self._static_clearance = d.GetOutputPort("static_clearance")
        self._moving_clearance = d.GetOutputPort("moving_clearance")
        self._agents = d.GetOutputPort("agents") if d.HasOutputPort("agents") else None
        self._builders: list[ObservationBuilder] = []
        self.done = np.ones(self.num_robots, bool)
        self.goals = np.zeros((self.num_robots, 2))
        self.episode_seed = -1

    # -- reading the diagram ------------------------------------------------------------------
    def _read(self) -> tuple[np.ndarray, np.ndarray, list[np.ndarray], list[np.ndarray | None]]:
        states = self._states.Eval(self.ctx).reshape(self.num_robots, 5).copy()
        targets = self._targets.Eval(self.ctx).reshape(self.num_robots, 2).copy()
        ranges = [p.Eval(self.ctx).copy() for p in self._ranges]
        depth = (
            [p.Eval(self.ctx) for p in self._depth]
            if self._depth is not None
            else [None] * self.num_robots
        )
        return states, targets, ranges, depth

    def _observe(self, reset: bool) -> list[dict[str, np.ndarray]]:
        states, targets, ranges, depth = self._read()
        self._last = (states, targets, ranges)
        obs = [
            self._builders[i].observe(states[i], targets[i], ranges[i], depth[i], reset=reset)
            for i in range(self.num_robots)
        ]
        if self.cfg.privileged:
            self._add_privileged(obs, states, targets, ranges)
        return obs

    def _walkers(self) -> np.ndarray:
        """(N, 4) x, y, vx, vy in W of the walkers present now."""
        if self._agents is None:
            return np.zeros((0, 4))
        from crowdsteer.learn.privileged import present_agents

        return present_agents(self._agents.Eval(self.ctx))

    def walker_distances(self) -> np.ndarray:
        """(R,) distance (m) from each robot's centre to the nearest present walker's centre;
        inf where there is none. Ground truth, for training-time choices only."""
        walkers = self._walkers()
        if len(walkers) == 0:
            return np.full(self.num_robots, np.inf)
        rel = self.robot_states[:, None, :2] - walkers[None, :, :2]
        return np.hypot(rel[..., 0], rel[..., 1]).min(axis=1)

    def _add_privileged(self, obs, states, targets, ranges) -> None:
        from crowdsteer.learn.privileged import privileged_vectors

        lim = self.limits
        vectors = privileged_vectors(states, targets, ranges, self._walkers(), lim.v_max,
                                     lim.w_max, self.spec.lidar_max_range_m)  # fmt: skip
        for o, v in zip(obs, vectors, strict=True):
            o["privileged"] = v

    # -- episode API --------------------------------------------------------------------------
    def reset(self, seed: int) -> list[dict[str, np.ndarray]]:
        """Start episode ``seed``; returns one observation per robot."""
        episode = self.world.sample(seed)
        self.episode = episode
        self.episode_seed = seed
        self.world.reset(self.ctx, episode)
        self.sim.Initialize()
        for cmd in self._cmd:
            cmd.FixValue(self.ctx, np.zeros(2))
        self.goals = episode.goals.copy()
        self._builders = [
            ObservationBuilder(
                self.spec, lidar=self.cfg.lidar, depth=self.cfg.depth, frames=self.cfg.frames
            )
            for _ in range(self.num_robots)
        ]
        obs = self._observe(reset=True)
        self.done = self._outcome.Eval(self.ctx).astype(int) != Outcome.RUNNING
        return obs

    def clip_action(self, action: np.ndarray) -> np.ndarray:
        a = np.asarray(action, float).reshape(2)
        a = np.where(np.isfinite(a), a, 0.0)
        lim = self.limits
        return np.array([np.clip(a[0], lim.v_min, lim.v_max), np.clip(a[1], -lim.w_max, lim.w_max)])

    def step(self, actions: np.ndarray):
        """Apply ``actions`` (R, 2) to the robots still running and advance one control step.

        Returns ``(obs, rewards, terminated, truncated, infos)``, each per robot; robots that were
        already done get reward 0 and ``infos[i]["active"] = False``.
        """
        actions = np.asarray(actions, float).reshape(self.num_robots, 2)
        prev_states, prev_targets, _ = self._last
        active = ~self.done
        cmds = []
        for i in range(self.num_robots):
            cmd = self.clip_action(actions[i]) if active[i] else np.zeros(2)
            cmds.append(cmd)
            self._cmd[i].FixValue(self.ctx, cmd)
        advance_one_step(self.sim, self.dt)
        obs = self._observe(reset=False)
        states, targets, ranges = self._last
        outcome = self._outcome.Eval(self.ctx).astype(int)
        clearance = self._clearance.Eval(self.ctx)
        rc = self.cfg.reward
        if rc.collision_dist_static_m is None:  # one r_c distance: the monitor's clearance
            centre_dist, static_dist = clearance + self.radii, np.full(self.num_robots, np.inf)
        else:  # centre distances to moving bodies and to walls and boxes, apart
            centre_dist = self._moving_clearance.Eval(self.ctx) + self.radii
            static_dist = self._static_clearance.Eval(self.ctx) + self.radii
        rewards = np.zeros(self.num_robots)
        terminated = np.zeros(self.num_robots, bool)
        truncated = np.zeros(self.num_robots, bool)
        infos: list[dict] = []
        for i in range(self.num_robots):
            info: dict = {"active": bool(active[i]), "outcome": Outcome(int(outcome[i])).label}
            if active[i]:
                reached_goal = outcome[i] == Outcome.GOAL
                reached_wp = (not reached_goal) and not np.allclose(targets[i], prev_targets[i])
                r_min = float(np.min(np.where(np.isfinite(ranges[i]), ranges[i], np.inf)))
                terms = {
                    "r_g": goal_term_from_events(
                        reached_goal, reached_wp, prev_states[i, :2], states[i, :2],
                        prev_targets[i], rc,
                    ),
                    "r_c": collision_term(float(centre_dist[i]), rc, float(static_dist[i])),
                    "r_osc": oscillation_term(float(cmds[i][1]), rc),
                    "r_safedist": safedist_term(r_min, rc),
                }  # fmt: skip
                rewards[i] = sum(terms[k] for k in TERMS)
                info["reward_terms"] = terms
                near = self.cfg.terminate_on_r_c and terms["r_c"] != 0.0
                terminated[i] = outcome[i] in (Outcome.GOAL, Outcome.COLLISION) or near
                truncated[i] = outcome[i] == Outcome.TIMEOUT and not terminated[i]
                if near and outcome[i] == Outcome.RUNNING:
                    info["outcome"] = "collision"
                info["clearance_m"] = float(clearance[i])
            infos.append(info)
        self.done = self.done | terminated | truncated
        return obs, rewards, terminated, truncated, infos

    @property
    def all_done(self) -> bool:
        return bool(np.all(self.done))

    @property
    def robot_states(self) -> np.ndarray:
        return self._last[0]

    @property
    def raw_readings(self) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
        """(states (R, 5), targets (R, 2), lidar ranges per robot) of the current step."""
        return self._last


def _spaces(spec: ObservationSpec, frames: int = FRAMES):
    from gymnasium import spaces

    rows, cols = spec.depth_shape
    lim = spec.limits
    obs = spaces.Dict(
        {
            "lidar": spaces.Box(0.0, 1.0, (frames, spec.num_beams), np.float32),
            "depth": spaces.Box(0.0, 1.0, (frames, rows, cols), np.float32),
            "goal": spaces.Box(-GOAL_CLIP, GOAL_CLIP, (2,), np.float32),
            "velocity": spaces.Box(-1.5, 1.5, (2,), np.float32),
        }
    )
    act = spaces.Box(
        np.array([lim.v_min, -lim.w_max], np.float32),
        np.array([lim.v_max, lim.w_max], np.float32),
        dtype=np.float32,
    )
    return obs, act


try:
    import gymnasium as _gym

    _EnvBase = _gym.Env
except ImportError:  # gymnasium is part of the "learn" extra
    _EnvBase = object


class CrowdSteerEnv(_EnvBase):
    """Gymnasium environment: robot 0 of ``scenario`` with lidar and depth observations.

    ``reset(seed=s)`` reproduces episode ``s`` exactly; without a seed, episodes continue a
    sequence drawn from the last seed. ``info`` holds ``outcome`` and the four ``reward_terms``.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        scenario: str = "empty",
        reward: RewardConfig | None = None,
        frames: int = FRAMES,
        **overrides,
    ):
        if _EnvBase is object:
            raise ImportError("CrowdSteerEnv needs gymnasium: pip install '.[learn]'")
        cfg = EnvConfig(scenario, True, True, reward or RewardConfig(), True, overrides or None,
                        frames=frames)  # fmt: skip
        self.core = CrowdCore(cfg)
        self.observation_space, self.action_space = _spaces(self.core.spec, frames)
        self._next_seed = 0

    def _others(self) -> np.ndarray:
        states, targets, _ = self.core.raw_readings
        acts = np.zeros((self.core.num_robots, 2))
        for i in range(1, self.core.num_robots):
            acts[i] = go_to_goal(states[i], targets[i], self.core.limits)
        return acts

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self._next_seed = int(seed)
        obs = self.core.reset(self._next_seed)
        info = {"episode_seed": self._next_seed, "outcome": "running"}
        self._next_seed += 1
        return obs[0], info

    def step(self, action):
        acts = self._others()
        acts[0] = np.asarray(action, float).reshape(2)
        obs, rew, term, trunc, infos = self.core.step(acts)
        return obs[0], float(rew[0]), bool(term[0]), bool(trunc[0]), infos[0]
