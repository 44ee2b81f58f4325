"""Rollout workers: each owns its simulators (diagram + render engine) and collects samples from
every robot of its scenes with a copy of the current policy.

Determinism: an iteration's work for worker ``w`` is a pure function of (weights, seed, iteration,
w): episodes start fresh at every iteration with seeds drawn from those numbers, and the action
noise comes from a generator seeded the same way. That is what lets ``--resume`` continue a run
exactly. Streams still running when the worker has its samples are cut and bootstrapped with
V(s_T); only episodes that end inside the iteration count toward success statistics.

Speed: only the actor runs at every control step (its action is needed at once; it runs under
onnxruntime, ``onnx_actor.OnnxActor``, or as a TorchScript trace, ``networks.traced_mean``, where
onnxruntime is missing: per-op overhead dominates these batch-1 calls). The critic's values of a
trajectory, bootstrap state included, are computed in one batch when the trajectory is flushed,
from the stored (compact) observations the PPO update also sees: batched, the critic costs a
fraction of what batch-1 calls at every step did.
"""

from __future__ import annotations

import warnings

import numpy as np
import torch

from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.networks import make_network, traced_mean, turn_modes_of
from crowdsteer.learn.obs_tensors import obs_to_float
from crowdsteer.learn.ppo import gae, gaussian_log_prob
from crowdsteer.learn.privileged import PRIVILEGED_DIM
from crowdsteer.learn.samples import WorkerTask, compact_obs, pack_samples, stack_obs, task_seed
from crowdsteer.world.reward import TERMS

VALUE_BATCH = 512  # critic minibatch when a trajectory is flushed


def per_step_actor(model, threads: int = 1):
    """The fastest available ``model.mean`` for batch-1 calls: onnxruntime (``OnnxActor``,
    ~3x faster than the trace here; call ``sync()`` after loading weights), else the TorchScript
    trace, which shares the weights."""
    try:
        from crowdsteer.learn.onnx_actor import OnnxActor

        return OnnxActor(model, threads)
    except Exception as err:  # noqa: BLE001 - no onnxruntime or a failed export
        # Say so: the fallback is correct but ~3x slower per step, which a benchmark would show.
        warnings.warn(
            f"onnxruntime actor unavailable ({err!r}); using the TorchScript trace", stacklevel=2
        )
        return traced_mean(model)


class _Stream:
    """One robot's trajectory inside the current episode."""

    def __init__(self):
        self.obs: list[dict[str, np.ndarray]] = []
        self.actions, self.logp, self.means, self.rewards = [], [], [], []
        self.expert: list[np.ndarray] = []
        self.terms = {k: 0.0 for k in TERMS}
        self.terminated = False


class RolloutWorker:
    """Holds one ``CrowdCore`` per scene; ``collect`` runs one iteration's task."""

    def __init__(self, env_cfgs: list[EnvConfig], method: str, torch_threads: int = 1):
        torch.set_num_threads(torch_threads)
        self.cores = [CrowdCore(c) for c in env_cfgs]
        core = self.cores[0]
        lim = core.limits
        self._net = {
            "num_beams": core.spec.num_beams,
            "depth_shape": core.spec.depth_shape,
            "v_max": lim.v_max,
            "w_max": lim.w_max,
            "privileged_dim": PRIVILEGED_DIM if env_cfgs[0].privileged else 0,
        }
        self._method, self._threads = method, torch_threads
        self._build(turn_modes=0)
        self._teachers: dict[int, object] = {}  # core index -> Teacher, for online labels

    def _labeller(self, k: int, task: WorkerTask):
        from crowdsteer.learn.teacher import Teacher, TeacherConfig

        if k not in self._teachers:
            self._teachers[k] = Teacher(self.cores[k], task.teacher or TeacherConfig())
        return self._teachers[k]

    def _flush(
        self, s: _Stream, last_obs: dict[str, np.ndarray] | None, task: WorkerTask, out: dict
    ) -> None:
        """GAE over stream ``s``; ``last_obs`` is the state to bootstrap from (None: terminal)."""
        if not s.rewards:
            return
        term = np.zeros(len(s.rewards), bool)
        term[-1] = s.terminated
        states = s.obs + ([compact_obs(last_obs)] if last_obs is not None else [])
        values = self._values(states)
        last_value = float(values[-1]) if last_obs is not None else 0.0
        rewards = np.array(s.rewards)
        adv, ret = gae(
            rewards, values[: len(rewards)], term, last_value, task.gamma, task.gae_lambda
        )
        out["obs"].extend(s.obs)
        out["actions"].extend(s.actions)
        out["log_probs"].extend(s.logp)
        out["means"].extend(s.means)
        out["advantages"].extend(adv.tolist())
        out["returns"].extend(ret.tolist())
        out.setdefault("expert", []).extend(s.expert)

    def collect(self, state_dict: dict, task: WorkerTask) -> dict:
        """Samples and episode statistics for ``task`` with weights ``state_dict``. One loop on
        purpose: the order of its draws (actions, resets, labels) is what makes two workers and
        a resumed run reproduce the same samples."""
        if task.kind == "demo":
            from crowdsteer.learn.imitation import demonstrate

            learner = None
            if task.expert_prob < 1.0:
                self._load(state_dict)
                learner = self._mean
            return demonstrate(self.cores, self.keys, task, learner)
        self._load(state_dict)
        gen = torch.Generator().manual_seed(task_seed(task))
        rng = np.random.default_rng(task_seed(task))
        out: dict = {
            k: []
            for k in ("obs", "actions", "log_probs", "means", "advantages", "returns", "expert")
        }
        episodes: list[dict] = []
        collected = 0
        sim_steps = 0
        unlabelled = np.full(2, np.nan, np.float32)
        while collected < task.steps:
            k_core = int(rng.integers(len(self.cores)))
            core = self.cores[k_core]
            seed = int(rng.integers(2**31 - 1))
            obs = core.reset(seed)
            streams = [_Stream() for _ in range(core.num_robots)]
            teacher = self._labeller(k_core, task) if task.label_every > 0 else None
            t_ep = 0
            while not core.all_done and collected < task.steps:
                active = np.flatnonzero(~core.done)
                labels = None
                if teacher is not None:
                    labels = self._labels(core, teacher, t_ep, task)
                t_ep += 1
                with torch.no_grad():
                    x = stack_obs([obs[i] for i in active], self.keys)
                    mean = self._mean(x)
                    std = self.model.std()
                    act = mean + std * torch.randn(mean.shape, generator=gen)
                    logp = gaussian_log_prob(mean, std, act)
                actions = np.zeros((core.num_robots, 2))
                actions[active] = act.numpy()
                next_obs, rew, term, trunc, infos = core.step(actions)
                sim_steps += 1
                for j, i in enumerate(active):
                    s = streams[i]
                    s.obs.append(compact_obs(obs[i]))
                    s.actions.append(act[j].numpy())
                    s.logp.append(float(logp[j]))
                    s.means.append(mean[j].numpy())
                    s.expert.append(labels[i] if labels is not None else unlabelled)
                    s.rewards.append(float(rew[i]))
                    for k, v in infos[i]["reward_terms"].items():
                        s.terms[k] += v
                    collected += 1
                    if term[i] or trunc[i]:
                        s.terminated = bool(term[i])
                        self._flush(s, None if term[i] else next_obs[i], task, out)
                        episodes.append(
                            {
                                "scenario": core.scenario.name,
                                "outcome": infos[i]["outcome"],
                                "return": float(np.sum(s.rewards)),
                                "length": len(s.rewards),
                                **{k: float(v) for k, v in s.terms.items()},
                            }
                        )
                        streams[i] = _Stream()
                        streams[i].rewards = None  # finished: no more samples this episode
                obs = next_obs
            # The iteration's budget is spent: cut open streams and bootstrap them.
            for i, s in enumerate(streams):
                if s.rewards:
                    self._flush(s, obs[i], task, out)
        return pack_samples(out, self.keys) | {"episodes": episodes, "sim_steps": sim_steps}

    @staticmethod
    def _labels(core, teacher, t_ep: int, task: WorkerTask) -> np.ndarray | None:
        """(R, 2) float32 teacher labels of this step, NaN for robots left unlabelled; None when
        no robot gets one. Every robot on every ``label_every``-th step of the episode, and
        with ``label_near_m`` > 0 each robot with a walker that near on the others."""
        which = np.ones(core.num_robots, bool)
        if t_ep % task.label_every != 0:
            which = (
                core.walker_distances() <= task.label_near_m
                if task.label_near_m > 0.0
                else np.zeros(core.num_robots, bool)
            )
            if not which.any():
                if not teacher.cfg.constant_velocity:
                    teacher.predict_crowd()  # keeps its forecast cache one step behind
                return None
        labels = teacher.commands(which).astype(np.float32)
        labels[~which] = np.nan
        return labels

    def _build(self, turn_modes: int) -> None:
        self.model = make_network(self._method, **self._net, turn_modes=turn_modes)
        self.model.eval()
        self.keys = self.model.stored_keys  # the actor reads its own keys among them
        self._mean = per_step_actor(self.model, self._threads)

    def _load(self, state_dict: dict) -> None:
        if turn_modes_of(state_dict) != self.model.turn_modes:  # the weights say what net it is
            self._build(turn_modes_of(state_dict))
        self.model.load_state_dict(state_dict)
        if hasattr(self._mean, "sync"):
            self._mean.sync()

    def _values(self, obs: list[dict[str, np.ndarray]]) -> np.ndarray:
        """Critic values (float64) of compact observations, in batches of VALUE_BATCH."""
        out = []
        with torch.no_grad():
            for a in range(0, len(obs), VALUE_BATCH):
                # only what the critic reads: a privileged critic needs no depth images
                x = obs_to_float(stack_obs(obs[a : a + VALUE_BATCH], self.model.critic_keys))
                out.append(self.model.value(x).double().numpy())
        return np.concatenate(out)
