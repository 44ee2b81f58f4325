"""Rollouts in the batched world: the training pool of a stage with ``world: batched``.

``BatchedPool`` runs every worker task of an iteration in this process over ``BatchedCore``s
(one per group of scenes that share robots and sensors; episodes of all a group's scenes share
its batch). Per control step the actor runs once on every running robot of every slot; the
critic values each stored observation in batches when the iteration's samples are in; GAE runs
per trajectory segment as in ``RolloutWorker``. A finished slot (all its robots done) restarts
with the next episode drawn from the task's seed, so an iteration is a pure function of weights,
seed and iteration number, as the Diagram's workers' are (``--resume`` stays bit-exact). With
``carry`` (a stage's ``carry_episodes``) the episodes still running when the budget is spent go
on in the next iteration, as a vectorized env's do: an iteration is then a function of the
episodes in flight too, which the trainer checkpoints (``episodes_state``) so that a resume
stays bit-exact.

Not here: online teacher labels (the teacher plans against a Diagram; a stage that asks for
labels stays in ``world: drake``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from crowdsteer.batched.env import TERMS, BatchedCore, BatchedEnvConfig
from crowdsteer.batched.model import model_groups, put_model
from crowdsteer.errors import InputError
from crowdsteer.learn.device import obs_to
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.image_kernels import gather_channels_last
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
    # the episode's earlier segments (an episode carried over from earlier iterations)
    prior_return: float = 0.0
    prior_length: int = 0

    def continued(self, rewards: np.ndarray) -> _Segment:
        """The next segment of this episode, after this one was cut at the budget."""
        return _Segment(self.scenario, [], dict(self.terms),
                        self.prior_return + float(rewards[self.samples].sum()),
                        self.prior_length + len(self.samples))  # fmt: skip


@dataclass
class _Buffer:
    """An iteration's samples, row by row in the order they are collected; depth is stored
    (n, H, W, frames) so that the update's channels-last batches need no copy."""

    obs: dict[str, np.ndarray]
    actions: np.ndarray
    log_probs: np.ndarray
    means: np.ndarray
    rewards: np.ndarray
    used: int = 0

    def array(self, key: str, rows: slice) -> np.ndarray:
        """Rows of one observation as (n, frames, H, W) for depth (a strided view)."""
        a = self.obs[key][rows]
        return a.transpose(0, 3, 1, 2) if a.ndim == 4 else a

    def tensor(self, key: str, rows: slice) -> torch.Tensor:
        return torch.from_numpy(self.array(key, rows))


class BatchedPool:
    """The ``pool`` interface of workers.py (``run``, ``close``, ``num_workers``) over batched
    worlds."""

    restarts = 0

    def __init__(self, env_cfgs: list[EnvConfig], method: str, batch: int = DEFAULT_BATCH,
                 torch_threads: int = 2, device: torch.device | None = None,
                 keys: tuple[str, ...] | None = None, carry: bool = False):  # fmt: skip
        """``keys``: the observations to record (default the network's stored keys; a
        distilling run adds its reference's inputs). ``carry``: episodes still running when an
        iteration's budget is spent go on in the next iteration (cut and bootstrapped as
        before) instead of every slot restarting; without it a slot sees at most
        ``steps / batch`` control steps of any episode."""
        if not env_cfgs:
            raise InputError("a batched stage needs at least one scene")
        torch.set_num_threads(torch_threads)
        cfg0 = env_cfgs[0]
        groups = model_groups([load_scenario(c.scenario, c.overrides) for c in env_cfgs])
        total = sum(len(g) for g in groups)
        self.cores = []
        for g in groups:
            b = max(1, round(batch * len(g) / total))
            ecfg = BatchedEnvConfig(batch=b, depth=cfg0.depth, reward=cfg0.reward,
                                    terminate_on_r_c=cfg0.terminate_on_r_c,
                                    frames=cfg0.frames)  # fmt: skip
            self.cores.append(BatchedCore(ecfg, put_model(g)))
        self.privileged = cfg0.privileged
        core = self.cores[0]
        s, lim = core.model.sensors, core.limits
        self._net = {
            "num_beams": s.num_beams, "depth_shape": (s.height, s.width),
            "v_max": lim.v_max, "w_max": lim.w_max,
            "privileged_dim": PRIVILEGED_DIM if self.privileged else 0, "frames": cfg0.frames,
        }  # fmt: skip
        self._method = method
        self._device = device or torch.device("cpu")  # the networks' (the world's is the CPU)
        self._keys = keys
        self.carry = carry
        self._open: list[dict] | None = None  # per core, the carried episodes' segments
        self._build(0)

    @property
    def num_workers(self) -> int:
        return 1

    def close(self) -> None:
        pass

    def scene_names(self) -> list[list[str]]:
        """Each core's scenes, by name (what ``episodes_state`` must match to be continued)."""
        return [[sc.name for sc in c.model.scenarios] for c in self.cores]

    def episodes_state(self) -> dict | None:
        """The episodes in flight (``carry``) as plain data and tensors, for a checkpoint; None
        before the first iteration or without ``carry``."""
        if not self.carry or self._open is None:
            return None

        def row(key: tuple, seg: _Segment) -> list:
            b, r = key
            return [int(b), int(r), seg.scenario, dict(seg.terms), seg.prior_return,
                    seg.prior_length]  # fmt: skip

        cores = [{k: torch.from_numpy(v) for k, v in c.snapshot().items()} for c in self.cores]
        return {
            "scenes": self.scene_names(),
            "cores": cores,
            "open": [[row(key, seg) for key, seg in segs.items()] for segs in self._open],
        }

    def load_episodes_state(self, data: dict) -> None:
        """Continue the episodes of ``episodes_state()`` (a pool of the same scenes and batch;
        ``ValueError`` otherwise)."""
        if data["scenes"] != self.scene_names():
            raise ValueError("the saved episodes ran in other scenes")
        for core, snap in zip(self.cores, data["cores"], strict=True):
            core.restore({k: v.numpy() for k, v in snap.items()})
        self._open = [{(b, r): _Segment(sc, [], dict(terms), float(ret), int(n))
                       for b, r, sc, terms, ret, n in segs}
                      for segs in data["open"]]  # fmt: skip

    def _build(self, turn_modes: int) -> None:
        self.model = make_network(self._method, **self._net, turn_modes=turn_modes)
        self.model.to(self._device).eval()
        self.keys = self._keys or self.model.stored_keys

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

    def _store(self, core: BatchedCore, buf: _Buffer, mask: np.ndarray) -> slice:
        """Write the observations of the robots in ``mask`` (B, R) to the next rows of ``buf``;
        returns those rows."""
        n = int(mask.sum())
        rows = slice(buf.used, buf.used + n)
        obs = core.observation(copy=False)
        for k in self.keys:
            if k == "privileged":
                buf.obs[k][rows] = self._privileged(core, mask)
            elif k == "depth":  # stored channels-last: the update's layout (obs_tensors.py)
                gather_channels_last(obs[k], mask, buf.obs[k][rows])
            else:
                buf.obs[k][rows] = obs[k][mask]
        buf.used += n
        return rows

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

    def _buffer(self, rows: int) -> _Buffer:
        core, keys = self.cores[0], self.keys
        s = core.model.sensors
        n = core.cfg.frames
        shapes = {"lidar": (n, s.num_beams), "depth": (s.height, s.width, n),
                  "goal": (2,), "velocity": (2,), "privileged": (PRIVILEGED_DIM,)}  # fmt: skip
        obs = {k: np.empty((rows, *shapes[k]), np.uint8 if k == "depth" else np.float32)
               for k in keys}  # fmt: skip
        return _Buffer(obs, np.empty((rows, 2), np.float32), np.empty(rows, np.float32),
                       np.empty((rows, 2), np.float32), np.empty(rows))  # fmt: skip

    def _boot(self, core: BatchedCore, b: int, r: int) -> dict[str, np.ndarray]:
        """The observation robot ``r`` of slot ``b`` stands at now (a cut or truncated
        trajectory's bootstrap state)."""
        obs = core.observation(copy=False)
        boot = {k: obs[k][b, r].copy() for k in self.keys if k != "privileged"}
        if "privileged" in self.keys:
            one = np.zeros_like(core.done)
            one[b, r] = True
            boot["privileged"] = self._privileged(core, one)[0]
        return boot

    def collect(self, task: WorkerTask) -> dict:
        """Samples and episode statistics for ``task`` from the batched cores. One function on
        purpose: its locals (open segments, buffer rows, both RNG streams) are the collection's
        state, and the order of their draws is what makes a run reproducible."""
        if task.kind != "ppo":
            raise InputError("the batched world collects PPO samples only (pretraining uses the "
                             "Drake world)")  # fmt: skip
        if task.label_every > 0 or task.label_near_m > 0:
            raise InputError("online teacher labels need world: drake (the teacher plans in a "
                             "Diagram)")  # fmt: skip
        self._gamma, self._lambda = task.gamma, task.gae_lambda
        seed = task_seed(task)
        gen, rng = torch.Generator().manual_seed(seed), np.random.default_rng(seed)
        segments = []
        for k, core in enumerate(self.cores):
            fresh = np.flatnonzero(core.slots_done) if self.carry else np.arange(core.batch)
            self._start(core, fresh, rng)
            carried = self._open[k] if self.carry and self._open is not None else {}
            segments.append({
                (b, r): carried[(b, r)] if (b, r) in carried and b not in fresh
                else _Segment(core.model.scenarios[core.state.scene[b]].name)
                for b in range(core.batch) for r in range(core.num_robots)
            })  # fmt: skip
        rows = task.steps + sum(c.batch * c.num_robots for c in self.cores)
        buf = self._buffer(rows)
        closed: list[tuple[_Segment, bool, dict | None]] = []
        episodes: list[dict] = []
        sim_steps = 0
        std = self.model.std()
        while buf.used < task.steps:
            for k, core in enumerate(self.cores):
                active = ~core.done
                if not active.any():
                    continue
                rows = self._store(core, buf, active)
                x = obs_to(
                    obs_to_float({key: buf.tensor(key, rows) for key in self.model.input_keys}),
                    self._device,
                )
                with torch.no_grad():
                    mean = self.model.mean(x)
                    # the noise from the CPU generator, so that a device keeps the stream
                    noise = torch.randn(mean.shape, generator=gen).to(mean.device)
                    act = mean + std * noise
                    logp = gaussian_log_prob(mean, std, act)
                    act, logp, mean = act.cpu(), logp.cpu(), mean.cpu()
                actions = np.zeros((core.batch, core.num_robots, 2))
                actions[active] = act.numpy()
                _, rew, term, trunc, info = core.step(actions, observe=False)
                sim_steps += 1
                buf.actions[rows], buf.log_probs[rows] = act.numpy(), logp.numpy()
                buf.means[rows], buf.rewards[rows] = mean.numpy(), rew[active]
                cells = list(zip(*np.nonzero(active), strict=True))
                for j, (b, r) in enumerate(cells):
                    seg = segments[k][(b, r)]
                    seg.samples.append(rows.start + j)
                    for t in TERMS:
                        seg.terms[t] += float(info[t][b, r])
                    if term[b, r] or trunc[b, r]:
                        boot = None if term[b, r] else self._boot(core, b, r)
                        closed.append((seg, bool(term[b, r]), boot))
                        episodes.append(self._episode(seg, buf, info["outcome"][b, r]))
                finished = np.flatnonzero(core.slots_done)
                if len(finished):
                    self._start(core, finished, rng)
                    for b in finished:
                        name = core.model.scenarios[core.state.scene[b]].name
                        for r in range(core.num_robots):
                            segments[k][(b, r)] = _Segment(name)
                if buf.used >= task.steps:
                    break
        # The budget is spent: open segments are cut and bootstrapped from where they stand
        # (with ``carry`` their episodes go on next iteration).
        for k, core in enumerate(self.cores):
            for (b, r), seg in segments[k].items():
                if seg.samples and not core.done[b, r]:
                    closed.append((seg, False, self._boot(core, b, r)))
        if self.carry:
            self._open = [{key: seg.continued(buf.rewards) for key, seg in segs.items()}
                          for segs in segments]  # fmt: skip
        return self._pack(buf, closed) | {"episodes": episodes, "sim_steps": sim_steps}

    @staticmethod
    def _episode(seg: _Segment, buf: _Buffer, outcome: int) -> dict:
        ret = seg.prior_return + float(buf.rewards[seg.samples].sum())
        terms = {k: float(v) for k, v in seg.terms.items()}
        label = Outcome(int(outcome)).label
        return {"scenario": seg.scenario, "outcome": label, "return": ret,
                "length": seg.prior_length + len(seg.samples), **terms}  # fmt: skip

    def _pack(self, buf: _Buffer, closed: list) -> dict:
        """The samples in the order they were collected (no copy of the observations), with
        GAE advantages and returns computed per trajectory segment."""
        n = buf.used
        obs = {k: buf.array(k, slice(0, n)) for k in self.keys}
        boots = [b for _, _, b in closed if b is not None]
        boot_obs = {k: np.stack([b[k] for b in boots]) for k in self.keys} if boots else None
        values = self._values(obs, n)
        boot_values = self._values(boot_obs, len(boots)) if boots else np.zeros(0)
        adv, ret = np.zeros(n), np.zeros(n)
        nb = 0
        for seg, terminated, boot in closed:
            idx = np.asarray(seg.samples)
            last = 0.0
            if boot is not None:
                last, nb = float(boot_values[nb]), nb + 1
            done = np.zeros(len(idx), bool)
            done[-1] = terminated
            adv[idx], ret[idx] = gae(
                buf.rewards[idx], values[idx], done, last, self._gamma, self._lambda
            )
        return {
            "obs": obs,
            "actions": buf.actions[:n],
            "log_probs": buf.log_probs[:n],
            "means": buf.means[:n],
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
                out.append(self.model.value(obs_to(x, self._device)).double().cpu().numpy())
        return np.concatenate(out)
