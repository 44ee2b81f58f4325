"""Learning environments over the batched world: what ``CrowdCore`` (learn/env.py) computes per
robot of one Diagram, for B worlds at once.

``BatchedCore`` holds a model and a state of B slots; ``step(actions)`` applies (B, R, 2)
commands and returns each robot's observation (stacked, normalized as ``ObservationBuilder``
does; depth as uint8 levels), the paper's reward terms, and terminations with the Diagram
environment's rules: the episode monitor's outcomes, the collision term's distance ending an
episode when ``terminate_on_r_c``, timeouts as truncations, done robots paid nothing.
``CrowdSteerVecEnv`` is the gymnasium ``VectorEnv`` view (``CrowdSteerVec-v0``).
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

from crowdsteer.batched.model import Model, put_model
from crowdsteer.batched.world import PartTimer, State, init_state, reset, sense, step
from crowdsteer.world.events import Outcome
from crowdsteer.world.observation import (
    FRAMES,
    GOAL_CLIP,
    goal_in_robot_frame,
    normalize_goal,
    normalize_lidar,
    normalize_velocity,
)
from crowdsteer.world.reward import (
    TERMS,
    RewardConfig,
    collision_term,
    goal_term_from_events,
    oscillation_term,
    safedist_term,
)
from crowdsteer.world.robots import RobotLimits
from crowdsteer.world.scenario import Scenario, load_scenario


@dataclass(frozen=True)
class BatchedEnvConfig:
    """What a batched environment simulates and pays (``EnvConfig``'s meaning per field)."""

    scenarios: tuple[str, ...] = ("empty",)
    batch: int = 16
    depth: bool = True
    reward: RewardConfig = field(default_factory=RewardConfig)
    terminate_on_r_c: bool = True
    noise: bool = True  # the scenarios' sensor noise
    frames: int = FRAMES  # frames per sensor stack (the policy network's ``frames``)


class BatchedCore:
    """B slots of a model's scenes, every robot an agent; slots restart only on ``reset``."""

    def __init__(self, cfg: BatchedEnvConfig, model: Model | None = None):
        self.cfg = cfg
        if model is None:
            model = put_model([load_scenario(s) for s in cfg.scenarios])
        self.model = model
        self.state: State = init_state(model, cfg.batch)
        self.batch, self.num_robots = cfg.batch, model.num_robots
        m = model
        self.limits = RobotLimits(float(m.v_min[0]), float(m.v_max[0]), float(m.w_max[0]))
        s = m.sensors
        shape = (self.batch, self.num_robots)
        self.lidar_stack = np.ones((*shape, cfg.frames, s.num_beams), np.float32)
        self.depth_stack = np.full((*shape, cfg.frames, s.height, s.width), 255, np.uint8)
        self.done = np.ones(shape, bool)
        self.ranges = np.full((*shape, s.num_beams), s.lidar_max_m)

    @property
    def scenario(self) -> Scenario:
        return self.model.scenarios[0]

    def _read(self, slots: np.ndarray, fresh: bool, timer: PartTimer | None = None) -> None:
        """Sense ``slots``; a fresh slot's stacks are filled with its first frame, otherwise
        every slot's stacks shift by one frame."""
        ranges, _, levels = sense(self.model, self.state, self.cfg.noise, slots, timer)
        self.ranges[slots] = ranges
        lid = normalize_lidar(ranges, self.model.sensors.lidar_max_m)
        if fresh:
            self.lidar_stack[slots] = lid[:, :, None]
            if self.cfg.depth:
                self.depth_stack[slots] = levels[:, :, None]
        else:
            self.lidar_stack[:, :, :-1] = self.lidar_stack[:, :, 1:]
            self.lidar_stack[:, :, -1] = lid
            if self.cfg.depth:
                self.depth_stack[:, :, :-1] = self.depth_stack[:, :, 1:]
                self.depth_stack[:, :, -1] = levels

    def observation(self, copy: bool = True) -> dict[str, np.ndarray]:
        """Every robot's observation (B, R, ...): ``lidar`` float32 in [0, 1], ``depth`` uint8
        levels (x / 255 is the policy's [0, 1] input), ``goal``, ``velocity`` float32.

        ``copy=False`` returns the frame stacks themselves (no 3.5 MB copy per 64 robots), valid
        until the next step or reset."""
        st = self.state
        obs = {
            "lidar": self.lidar_stack.copy() if copy else self.lidar_stack,
            "goal": normalize_goal(goal_in_robot_frame(st.robots, st.current_target)),
            "velocity": normalize_velocity(st.robots, self.limits),
        }
        if self.cfg.depth:
            obs["depth"] = self.depth_stack.copy() if copy else self.depth_stack
        return obs

    def reset(self, slots, seeds, scenes=None) -> dict[str, np.ndarray]:
        """Start episode ``seeds[i]`` (of scene ``scenes[i]``) in slot ``slots[i]``; returns the
        observation of every slot (the others unchanged)."""
        slots = np.atleast_1d(np.asarray(slots, int))
        reset(self.model, self.state, slots, seeds, scenes)
        self._read(slots, fresh=True)
        self.done[slots] = self.state.outcome[slots] != Outcome.RUNNING
        return self.observation()

    def clip_action(self, actions: np.ndarray) -> np.ndarray:
        a = np.asarray(actions, float)
        a = np.where(np.isfinite(a), a, 0.0)
        lim = self.limits
        return np.stack([np.clip(a[..., 0], lim.v_min, lim.v_max),
                         np.clip(a[..., 1], -lim.w_max, lim.w_max)], axis=-1)  # fmt: skip

    def step(self, actions: np.ndarray, observe: bool = True, timer: PartTimer | None = None):
        """Apply ``actions`` (B, R, 2) to the robots still running and advance one tick.

        Returns ``(obs, rewards, terminated, truncated, info)`` (``obs`` None with
        ``observe=False``: a caller that reads the stacks itself); ``info`` holds arrays (B, R):
        ``active`` (the robot was running before the step), ``outcome`` (Outcome codes, with
        the r_c stop counted as a collision), each reward term by name and ``clearance_m``.
        """
        st, rc = self.state, self.cfg.reward
        a = np.asarray(actions, float).reshape(self.batch, self.num_robots, 2)
        active = ~self.done
        cmds = np.where(active[..., None], self.clip_action(a), 0.0)
        prev_xy = st.robots[..., :2].copy()
        prev_target = st.current_target
        step(self.model, st, cmds, timer)
        self._read(np.arange(self.batch), fresh=False, timer=timer)
        outcome = st.outcome
        radius = self.model.radius
        if rc.collision_dist_static_m is None:
            centre, static = st.clearance + radius, np.full(outcome.shape, np.inf)
        else:
            centre, static = st.moving_clearance + radius, st.static_clearance + radius
        goal = outcome == Outcome.GOAL
        wp = ~goal & np.any(np.abs(st.current_target - prev_target) > 1e-8, axis=-1)
        r_min = np.min(np.where(np.isfinite(self.ranges), self.ranges, np.inf), axis=-1)
        terms = {
            "r_g": goal_term_from_events(goal, wp, prev_xy, st.robots[..., :2], prev_target, rc),
            "r_c": collision_term(centre, rc, static),
            "r_osc": oscillation_term(cmds[..., 1], rc),
            "r_safedist": safedist_term(r_min, rc),
        }
        terms = {k: np.where(active, v, 0.0) for k, v in terms.items()}
        rewards = sum(terms[k] for k in TERMS)
        near = self.cfg.terminate_on_r_c & (terms["r_c"] != 0.0)
        terminated = active & ((outcome == Outcome.GOAL) | (outcome == Outcome.COLLISION) | near)
        truncated = active & (outcome == Outcome.TIMEOUT) & ~terminated
        reported = np.where(near & (outcome == Outcome.RUNNING), int(Outcome.COLLISION), outcome)
        self.done = self.done | terminated | truncated
        info = {"active": active, "outcome": reported, "clearance_m": st.clearance, **terms}
        obs = self.observation() if observe else None
        if timer:
            timer.mark("observation")  # normalizing, stacking, the reward terms
        return obs, rewards, terminated, truncated, info

    # -- episodes in flight, across processes ----------------------------------------------
    _CORE_ARRAYS = ("lidar_stack", "depth_stack", "done", "ranges")

    def snapshot(self) -> dict[str, np.ndarray]:
        """Every array that changes during an episode (the state's, its crowd plan's and the
        sensor stacks), copied: with ``restore`` a later process continues these episodes
        bit for bit. The episode specs are not stored; ``restore`` redraws them from each
        slot's (scene, seed)."""
        st = self.state
        out = {f"state.{f.name}": np.array(getattr(st, f.name)) for f in fields(st)
               if f.name not in ("plan", "episodes")}  # fmt: skip
        out |= {f"plan.{f.name}": np.array(getattr(st.plan, f.name)) for f in fields(st.plan)}
        return out | {k: getattr(self, k).copy() for k in self._CORE_ARRAYS}

    def restore(self, snap: dict[str, np.ndarray]) -> None:
        """Continue the episodes of ``snapshot()`` taken from a core of the same scenes and
        batch (``ValueError`` names what differs)."""
        expected = set(self.snapshot())
        if set(snap) != expected:
            raise ValueError(f"a snapshot of other fields: {sorted(set(snap) ^ expected)}")
        for k in ("state.scene", *self._CORE_ARRAYS):
            mine = getattr(self.state, k[6:]) if k.startswith("state.") else getattr(self, k)
            if np.shape(snap[k]) != mine.shape:
                raise ValueError(f"{k}: shape {np.shape(snap[k])}, this core's {mine.shape}")
        started = np.flatnonzero(snap["state.seed"] >= 0)
        if len(started):  # the episode specs (the static map, the crowd's plan) from the seeds
            reset(self.model, self.state, started, snap["state.seed"][started],
                  snap["state.scene"][started])  # fmt: skip
        for k, v in snap.items():
            part, name = k.split(".", 1) if "." in k else ("core", k)
            target = {"state": self.state, "plan": self.state.plan, "core": self}[part]
            setattr(target, name, np.array(v, copy=True))

    @property
    def slots_done(self) -> np.ndarray:
        """(B,) slots whose robots are all done."""
        return np.all(self.done, axis=1)


def spaces(core: BatchedCore, depth: bool = True):
    """The single-robot Dict observation and Box action spaces of ``CrowdSteer-v0``."""
    from gymnasium import spaces as sp

    s, lim, n = core.model.sensors, core.limits, core.cfg.frames
    obs = {
        "lidar": sp.Box(0.0, 1.0, (n, s.num_beams), np.float32),
        "goal": sp.Box(-GOAL_CLIP, GOAL_CLIP, (2,), np.float32),
        "velocity": sp.Box(-1.5, 1.5, (2,), np.float32),
    }
    if depth:
        obs["depth"] = sp.Box(0.0, 1.0, (n, s.height, s.width), np.float32)
    act = sp.Box(np.array([lim.v_min, -lim.w_max], np.float32),
                 np.array([lim.v_max, lim.w_max], np.float32), dtype=np.float32)  # fmt: skip
    return sp.Dict(obs), act


try:
    import gymnasium as _gym
    from gymnasium.vector import AutoresetMode as _Autoreset
    from gymnasium.vector import VectorEnv as _VectorBase

    _NEXT_STEP = _Autoreset.NEXT_STEP
except ImportError:  # gymnasium is part of the "learn" extra
    _gym, _VectorBase, _NEXT_STEP = None, object, "NextStep"


class CrowdSteerVecEnv(_VectorBase):
    """Gymnasium vector environment: robot 0 of ``num_envs`` batched episodes of ``scenario``
    (other robots of the scene follow the go-to-goal controller), with the same Dict
    observation (depth as floats in [0, 1]) and Box action as ``CrowdSteer-v0``.

    Sub-environments reset themselves in the step after they end (gymnasium's next-step
    autoreset); ``reset(seed=s)`` starts episodes s, s + 1, ... and later episodes continue that
    sequence.
    """

    metadata = {"render_modes": [], "autoreset_mode": _NEXT_STEP}
    render_mode = None

    def __init__(
        self, scenario: str = "empty", num_envs: int = 8, reward: RewardConfig | None = None,
        noise: bool = True, depth: bool = True, frames: int = FRAMES,
    ):  # fmt: skip
        if _gym is None:
            raise ImportError("CrowdSteerVecEnv needs gymnasium: pip install '.[learn]'")
        cfg = BatchedEnvConfig((scenario,), num_envs, depth, reward or RewardConfig(), True, noise,
                               frames)  # fmt: skip
        self.core = BatchedCore(cfg)
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = spaces(self.core, depth)
        self.observation_space = _gym.vector.utils.batch_space(
            self.single_observation_space, num_envs
        )
        self.action_space = _gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self._next_seed = 0
        self._pending = np.zeros(num_envs, bool)

    def _obs(self, obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        out = {k: v[:, 0] for k, v in obs.items()}
        if "depth" in out:
            out["depth"] = out["depth"].astype(np.float32) / np.float32(255.0)
        return out

    def _draw_seeds(self, n: int) -> np.ndarray:
        seeds = self._next_seed + np.arange(n)
        self._next_seed += n
        return seeds

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._next_seed = int(seed)
        slots = np.arange(self.num_envs)
        seeds = self._draw_seeds(self.num_envs)
        obs = self.core.reset(slots, seeds)
        self._pending[:] = False
        return self._obs(obs), {"episode_seed": seeds}

    def step(self, actions):
        from crowdsteer.world.kinematics import go_to_goal

        core, st = self.core, self.core.state
        acts = go_to_goal(st.robots, st.current_target, core.limits)
        acts[:, 0] = np.asarray(actions, float).reshape(self.num_envs, 2)
        obs, rew, term, trunc, info = core.step(acts)
        rew, term, trunc = rew[:, 0], term[:, 0], trunc[:, 0]
        restart = np.flatnonzero(self._pending)
        if len(restart):  # next-step autoreset: the step after an end starts the next episode
            obs = core.reset(restart, self._draw_seeds(len(restart)))
            rew[restart], term[restart], trunc[restart] = 0.0, False, False
        self._pending = term | trunc
        infos = {"outcome": info["outcome"][:, 0], **{k: info[k][:, 0] for k in TERMS}}
        return self._obs(obs), rew, term, trunc, infos
