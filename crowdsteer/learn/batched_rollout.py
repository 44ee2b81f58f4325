"""Rollouts in the batched world: the training pool of a stage with ``world: batched``.

``BatchedPool`` runs every worker task of an iteration in this process over ``BatchedCore``s
(one per group of scenes that share robots and sensors; episodes of all a group's scenes share
its batch). Per control step the actor runs once on every running robot of every slot; the
critic values each stored observation in batches when the iteration's samples are in; GAE runs
per trajectory segment as in ``RolloutWorker``. A finished slot (all its robots done) restarts
with the next episode drawn from the task's seed, so an iteration is a pure function of weights,
seed and iteration number, as the Diagram's workers' are (``--resume`` stays bit-exact).

Not here: online teacher labels (the teacher plans against a Diagram; a stage that asks for
labels stays in ``world: drake``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from crowdsteer.batched.env import TERMS, BatchedCore, BatchedEnvConfig
from crowdsteer.batched.model import put_model
from crowdsteer.errors import InputError
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.networks import make_network, turn_modes_of
from crowdsteer.learn.obs_tensors import obs_to_float
from crowdsteer.learn.ppo import gae, gaussian_log_prob
from crowdsteer.learn.privileged import PRIVILEGED_DIM, privileged_batch
from crowdsteer.learn.samples import WorkerTask, task_seed
from crowdsteer.world.events import Outcome
from crowdsteer.world.scenario import load_scenario

DEFAULT_BATCH = 64  # episodes stepped together (split over the groups of scenes)
VALUE_BATCH = 1024


@dataclass
class _Segment:
    """One robot's trajectory inside one episode: indices of its samples."""

    scenario: str
    samples: list = field(default_factory=list)
    terms: dict = field(default_factory=lambda: dict.fromkeys(TERMS, 0.0))


def _groups(env_cfgs: list[EnvConfig]) -> list[list]:
    """Scenes grouped by what one batched model may hold (robots, sensors, limits, dt)."""
    out: dict = {}
    for c in env_cfgs:
        sc = load_scenario(c.scenario, c.overrides)
        key = (tuple(r.profile for r in sc.robots), sc.sensors, sc.limits, sc.dt_s)
        out.setdefault(key, []).append(sc)
    return list(out.values())


class BatchedPool:
    """The ``pool`` interface of workers.py (``run``, ``close``, ``num_workers``) over batched
    worlds."""

    restarts = 0

    def __init__(self, env_cfgs: list[EnvConfig], method: str, batch: int = DEFAULT_BATCH,
                 torch_threads: int = 2):  # fmt: skip
        if not env_cfgs:
            raise InputError("a batched stage needs at least one scene")
        torch.set_num_threads(torch_threads)
        cfg0 = env_cfgs[0]
        groups = _groups(env_cfgs)
        total = sum(len(g) for g in groups)
        self.cores = []
        for g in groups:
            b = max(1, round(batch * len(g) / total))
            ecfg = BatchedEnvConfig(batch=b, depth=cfg0.depth, reward=cfg0.reward,
                                    terminate_on_r_c=cfg0.terminate_on_r_c)  # fmt: skip
            self.cores.append(BatchedCore(ecfg, put_model(g)))
        self.privileged = cfg0.privileged
        core = self.cores[0]
        s, lim = core.model.sensors, core.limits
        self._net = {
            "num_beams": s.num_beams, "depth_shape": (s.height, s.width),
            "v_max": lim.v_max, "w_max": lim.w_max,
            "privileged_dim": PRIVILEGED_DIM if self.privileged else 0,
        }  # fmt: skip
        self._method = method
        self._build(0)

    @property
    def num_workers(self) -> int:
        return 1

    def close(self) -> None:
        pass

    def _build(self, turn_modes: int) -> None:
        self.model = make_network(self._method, **self._net, turn_modes=turn_modes)
        self.model.eval()
        self.keys = self.model.stored_keys

    def _load(self, state_dict: dict) -> None:
        if turn_modes_of(state_dict) != self.model.turn_modes:
            self._build(turn_modes_of(state_dict))
        self.model.load_state_dict(state_dict)

    def run(self, state_dict: dict, tasks: list[WorkerTask]) -> list[dict]:
        """One result per task (the workers' format: ``samples.merge_results`` merges them)."""
        self._load(state_dict)
        return [self.collect(t) for t in tasks]

    # -- one task ------------------------------------------------------------------------------
    def _start(self, core: BatchedCore, slots: np.ndarray, rng: np.random.Generator) -> None:
        scenes = rng.integers(core.model.num_scenes, size=len(slots))
        seeds = rng.integers(2**31 - 1, size=len(slots))
        core.reset(slots, seeds, scenes)

    def _stored(self, core: BatchedCore, obs: dict, mask: np.ndarray) -> dict[str, np.ndarray]:
        out = {k: obs[k][mask] for k in self.keys if k != "privileged"}
        if "privileged" in self.keys:
            out["privileged"] = self._privileged(core, mask)
        return out

    def _privileged(self, core: BatchedCore, mask: np.ndarray) -> np.ndarray:
        """The privileged vectors (n, PRIVILEGED_DIM) of the robots in ``mask`` (B, R): their
        others are the slot's present walkers and its other robots (at v along the heading)."""
        st, lim, r = core.state, core.limits, core.num_robots
        agents = st.agents()  # (B, N, 5)
        yaw, v = st.robots[..., 2], st.robots[..., 3]
        robots = np.concatenate(
            [st.robots[..., :2], (v * np.cos(yaw))[..., None], (v * np.sin(yaw))[..., None]], -1
        )  # (B, R, 4)
        b_idx, r_idx = np.nonzero(mask)
        others = np.concatenate([agents[b_idx, :, :4], robots[b_idx]], axis=1)
        present = np.concatenate(
            [agents[b_idx, :, 4] > 0.5, np.arange(r)[None, :] != r_idx[:, None]], axis=1
        )
        return privileged_batch(st.robots[b_idx, r_idx], st.current_target[b_idx, r_idx],
                                core.ranges[b_idx, r_idx], others, present, lim.v_max,
                                lim.w_max, core.model.sensors.lidar_max_m)  # fmt: skip

    def collect(self, task: WorkerTask) -> dict:
        if task.kind != "ppo":
            raise InputError("the batched world collects PPO samples only (pretraining uses the "
                             "Drake world)")  # fmt: skip
        if task.label_every > 0 or task.label_near_m > 0:
            raise InputError("online teacher labels need world: drake (the teacher plans in a "
                             "Diagram)")  # fmt: skip
        self._gamma, self._lambda = task.gamma, task.gae_lambda
        seed = task_seed(task)
        gen, rng = torch.Generator().manual_seed(seed), np.random.default_rng(seed)
        for core in self.cores:
            self._start(core, np.arange(core.batch), rng)
        store: dict[str, list] = {k: [] for k in ("obs", "actions", "log_probs", "means",
                                                  "rewards")}  # fmt: skip
        segments = [{(b, r): _Segment(core.model.scenarios[core.state.scene[b]].name)
                     for b in range(core.batch) for r in range(core.num_robots)}
                    for core in self.cores]  # fmt: skip
        closed: list[tuple[_Segment, bool, dict | None]] = []
        episodes: list[dict] = []
        collected, sim_steps = 0, 0
        std = self.model.std()
        while collected < task.steps:
            for k, core in enumerate(self.cores):
                obs = core.observation()
                active = ~core.done
                if not active.any():
                    continue
                stored = self._stored(core, obs, active)
                x = obs_to_float({key: torch.from_numpy(v) for key, v in stored.items()
                                  if key in self.model.input_keys})  # fmt: skip
                with torch.no_grad():
                    mean = self.model.mean(x)
                    act = mean + std * torch.randn(mean.shape, generator=gen)
                    logp = gaussian_log_prob(mean, std, act)
                actions = np.zeros((core.batch, core.num_robots, 2))
                actions[active] = act.numpy()
                next_obs, rew, term, trunc, info = core.step(actions)
                sim_steps += 1
                base = len(store["actions"])
                store["obs"].append(stored)
                store["actions"].append(act.numpy())
                store["log_probs"].append(logp.numpy())
                store["means"].append(mean.numpy())
                store["rewards"].append(rew[active])
                cells = list(zip(*np.nonzero(active), strict=True))
                for j, (b, r) in enumerate(cells):
                    seg = segments[k][(b, r)]
                    seg.samples.append((base, j))
                    for t in TERMS:
                        seg.terms[t] += float(info[t][b, r])
                    if term[b, r] or trunc[b, r]:
                        boot = None if term[b, r] else {key: v[b, r] for key, v in next_obs.items()}
                        if boot is not None and "privileged" in self.keys:
                            one = np.zeros_like(active)
                            one[b, r] = True
                            boot["privileged"] = self._privileged(core, one)[0]
                        closed.append((seg, bool(term[b, r]), boot))
                        episodes.append(self._episode(seg, store, info["outcome"][b, r]))
                collected += len(cells)
                finished = np.flatnonzero(core.slots_done)
                if len(finished):
                    self._start(core, finished, rng)
                    for b in finished:
                        name = core.model.scenarios[core.state.scene[b]].name
                        for r in range(core.num_robots):
                            segments[k][(b, r)] = _Segment(name)
                if collected >= task.steps:
                    break
        # The budget is spent: open segments are cut and bootstrapped from where they stand.
        for k, core in enumerate(self.cores):
            obs = core.observation()
            for (b, r), seg in segments[k].items():
                if seg.samples and not core.done[b, r]:
                    boot = {key: v[b, r] for key, v in obs.items()}
                    if "privileged" in self.keys:
                        one = np.zeros_like(core.done)
                        one[b, r] = True
                        boot["privileged"] = self._privileged(core, one)[0]
                    closed.append((seg, False, boot))
        return self._pack(store, closed) | {"episodes": episodes, "sim_steps": sim_steps}

    @staticmethod
    def _episode(seg: _Segment, store: dict, outcome: int) -> dict:
        ret = float(sum(store["rewards"][i][j] for i, j in seg.samples))
        terms = {k: float(v) for k, v in seg.terms.items()}
        label = Outcome(int(outcome)).label
        return {"scenario": seg.scenario, "outcome": label, "return": ret,
                "length": len(seg.samples), **terms}  # fmt: skip

    def _pack(self, store: dict, closed: list) -> dict:
        """Flat arrays in segment order, with GAE advantages and returns."""
        order = [ij for seg, _, _ in closed for ij in seg.samples]
        n = len(order)
        obs = {k: np.stack([store["obs"][i][k][j] for i, j in order]) if n else np.zeros(0)
               for k in self.keys}  # fmt: skip
        boots = [b for _, _, b in closed if b is not None]
        boot_obs = {k: np.stack([b[k] for b in boots]) for k in self.keys} if boots else None
        values = self._values(obs, n)
        boot_values = self._values(boot_obs, len(boots)) if boots else np.zeros(0)
        adv, ret = np.zeros(n), np.zeros(n)
        at, nb = 0, 0
        for seg, terminated, boot in closed:
            m = len(seg.samples)
            rewards = np.array([store["rewards"][i][j] for i, j in seg.samples], float)
            last = 0.0
            if boot is not None:
                last, nb = float(boot_values[nb]), nb + 1
            done = np.zeros(m, bool)
            done[-1] = terminated
            a, r = gae(rewards, values[at : at + m], done, last, self._gamma, self._lambda)
            adv[at : at + m], ret[at : at + m] = a, r
            at += m

        def pick(name, shape):
            return np.array([store[name][i][j] for i, j in order], np.float32).reshape(shape)

        return {
            "obs": obs,
            "actions": pick("actions", (n, 2)),
            "log_probs": pick("log_probs", (n,)),
            "means": pick("means", (n, 2)),
            "advantages": adv.astype(np.float32),
            "returns": ret.astype(np.float32),
            "expert": np.full((n, 2), np.nan, np.float32),
        }

    def _values(self, obs: dict | None, n: int) -> np.ndarray:
        if not n:
            return np.zeros(0)
        out = []
        with torch.no_grad():
            for a in range(0, n, VALUE_BATCH):
                x = obs_to_float({k: torch.from_numpy(obs[k][a : a + VALUE_BATCH])
                                  for k in self.model.critic_keys})  # fmt: skip
                out.append(self.model.value(x).double().numpy())
        return np.concatenate(out)
