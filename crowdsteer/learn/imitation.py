"""Optional warm start: behaviour cloning of an expert (the DWA planner, or the privileged
teacher of crowdsteer/learn/teacher.py with ``expert="teacher"``, or the teacher where there are
pedestrians and DWA elsewhere with ``expert="mixed"``) before PPO.

The issue allows it to fit the 2-core CPU budget; the pure-PPO path stays the default of the
paper's configs, and a model card says which was used. Demonstrations follow DART (Laskey et al.
2017): the executed action is the expert's plus Gaussian noise, so the data covers the states a
slightly wrong policy visits, while the label stays the expert's clean action. DAgger rounds
(Ross et al. 2011) then drive the robots with the cloned policy itself (``learner``), mixed with
the expert step by step, and label the states it reaches with the expert's action: the data then
covers the states the learner's own mistakes lead to, which DART's noise around the expert's
path does not (the learner gets stuck where the expert never goes).
"""

from __future__ import annotations

import numpy as np
import torch

from crowdsteer.systems.dwa import dwa_params
from crowdsteer.world.dwa import dwa_control, plan_route


def demonstrate(cores: list, keys: tuple[str, ...], task, learner=None) -> dict:
    """Expert-labelled samples (obs, expert action) from ``cores``' scenes, in ``collect``'s
    layout. Each robot-step executes the expert's action with probability ``task.expert_prob``,
    else ``learner``'s (a batched mean-action callable; required when expert_prob < 1), plus
    Gaussian noise of ``task.action_noise`` times the action limits. One loop on purpose: the
    order of its random draws (expert choice, noise, resets) is what reproduces a round."""
    from crowdsteer.learn.samples import compact_obs, pack_samples, stack_obs, task_seed

    if task.expert_prob < 1.0 and learner is None:
        raise ValueError("a DAgger task (expert_prob < 1) needs the learner's policy")

    rng = np.random.default_rng(task_seed(task))
    teachers = {}
    if task.expert in ("teacher", "mixed"):
        from crowdsteer.learn.teacher import Teacher, TeacherConfig

        tcfg = task.teacher or TeacherConfig()
        teachers = {id(c): Teacher(c, tcfg) for c in cores
                    if task.expert == "teacher" or c.scenario.num_pedestrians > 0}  # fmt: skip
    params = {id(c): [dwa_params(c.scenario, i, c.world.static_map) for i in range(c.num_robots)]
              for c in cores}  # fmt: skip
    out: dict = {k: [] for k in ("obs", "actions", "log_probs", "means", "advantages", "returns")}
    episodes: list[dict] = []
    collected = 0
    while collected < task.steps:
        core = cores[int(rng.integers(len(cores)))]
        obs = core.reset(int(rng.integers(2**31 - 1)))
        ep = core.episode
        p = params[id(core)]
        paths = [  # DWA's global plans; a teacher plans on its own geodesic field
            plan_route(p[i].grid, ep.robot_poses[i][:2], ep.targets[i])
            for i in range(core.num_robots)
        ] if id(core) not in teachers else []  # fmt: skip
        while not core.all_done and collected < task.steps:
            states, targets, ranges = core.raw_readings
            active = np.flatnonzero(~core.done)
            if id(core) in teachers:
                expert = teachers[id(core)].commands()
            else:
                expert = np.zeros((core.num_robots, 2))
                for i in active:
                    expert[i] = dwa_control(states[i], targets[i], ranges[i], paths[i], p[i])
            for i in active:
                out["obs"].append(compact_obs(obs[i]))
                out["actions"].append(expert[i].copy())
                collected += 1
            scale = np.array([core.limits.v_max, core.limits.w_max])
            executed = expert.copy()
            # Pure demonstrations draw nothing here (the random stream of earlier versions is
            # kept); DAgger draws for every robot, active or not, so the stream depends only on
            # the task and the same task and weights give the same episodes.
            if task.expert_prob < 1.0:
                mine = active[(rng.random(core.num_robots) >= task.expert_prob)[active]]
                if len(mine):
                    with torch.no_grad():
                        executed[mine] = learner(stack_obs([obs[i] for i in mine], keys)).numpy()
            executed += rng.normal(0.0, task.action_noise, expert.shape) * scale
            obs, _, term, trunc, infos = core.step(executed)
            for i in active:
                if term[i] or trunc[i]:
                    episodes.append(
                        {"scenario": core.scenario.name, "outcome": infos[i]["outcome"]}
                    )
    n = len(out["actions"])
    out["log_probs"] = out["advantages"] = out["returns"] = [0.0] * n
    out["means"] = out["actions"]
    return pack_samples(out, keys) | {"episodes": episodes, "sim_steps": n}


def behaviour_cloning(
    model, obs: dict[str, torch.Tensor], actions: torch.Tensor, epochs: int, lr: float,
    minibatch: int, seed: int, space: str = "action",
) -> list[float]:  # fmt: skip
    """Fit the policy mean to expert ``actions`` (``cloning.bc_loss`` in ``space``)."""
    from crowdsteer.learn.cloning import bc_loss
    from crowdsteer.learn.obs_tensors import channels_last_obs, take_obs

    gen = torch.Generator().manual_seed(seed)
    opt = torch.optim.Adam(model.actor_parameters(), lr=lr)
    n = actions.shape[0]
    losses = []
    obs = channels_last_obs(obs)
    model.train()
    for _ in range(epochs):
        perm = torch.randperm(n, generator=gen)
        total = 0.0
        for s in range(0, n, minibatch):
            idx = perm[s : s + minibatch]
            loss = bc_loss(model, take_obs(obs, idx), actions[idx], space)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            total += loss.item() * len(idx)
        losses.append(total / n)
    model.eval()
    return losses


def _unknown(dtype: torch.dtype) -> float:
    """What a label buffer's row holds for a key its sample lacked: NaN, or 0 for integers."""
    return float("nan") if dtype.is_floating_point else 0


class LabelBuffer:
    """The last ``capacity`` teacher-labelled samples of PPO's rollouts (DAgger's aggregate,
    bounded): imitation minibatches are drawn from it, so each label is fitted over many
    iterations instead of only the one that collected it. A ring of preallocated tensors, images
    channels-last (what ``obs_tensors.take_obs`` gathers fastest)."""

    def __init__(self, capacity: int):
        self.capacity = int(capacity)
        self.obs: dict[str, torch.Tensor] = {}
        self.actions = torch.zeros((self.capacity, 2))
        self.pos = 0
        self.count = 0

    def __len__(self) -> int:
        return self.count

    def _alloc(self, obs: dict[str, torch.Tensor]) -> None:
        """Rings for the keys of ``obs`` not held yet. A key that comes in later (a buffer
        saved before it was kept) reads NaN (floats) or 0 in the rows filled before it, as a
        held key does in rows whose samples lack it."""
        for k, v in obs.items():
            if k in self.obs:
                continue
            fill = _unknown(v.dtype) if self.count else 0
            t = torch.full((self.capacity, *v.shape[1:]), fill, dtype=v.dtype)
            self.obs[k] = t.contiguous(memory_format=torch.channels_last) if t.dim() == 4 else t

    def add(self, obs: dict[str, torch.Tensor], actions: torch.Tensor) -> None:
        """Append samples (oldest overwritten once full)."""
        n = int(actions.shape[0])
        if n == 0:
            return
        self._alloc(obs)
        if n > self.capacity:
            obs, actions, n = (
                {k: v[-self.capacity :] for k, v in obs.items()},
                actions[-self.capacity :],
                self.capacity,
            )
        idx = (self.pos + torch.arange(n)) % self.capacity
        for k, ring in self.obs.items():
            if k in obs:
                ring[idx] = obs[k].to(ring.dtype)
            else:  # a key these samples lack (the critic changed kind): unknown in their rows
                ring[idx] = _unknown(ring.dtype)
        self.actions[idx] = actions.to(self.actions.dtype)
        self.pos = int((self.pos + n) % self.capacity)
        self.count = min(self.capacity, self.count + n)

    def view(self) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
        """(observations, labels) of the filled part."""
        return {k: v[: self.count] for k, v in self.obs.items()}, self.actions[: self.count]

    def state(self) -> dict:
        """The filled part as copies (saving a view would write the whole preallocated ring)."""
        obs, act = self.view()
        return {"obs": {k: v.clone() for k, v in obs.items()}, "actions": act.clone(),
                "pos": self.pos, "capacity": self.capacity}  # fmt: skip

    @classmethod
    def from_state(cls, data: dict, capacity: int) -> LabelBuffer:
        """A buffer of ``capacity`` from :meth:`state`; one of another capacity takes the
        saved labels oldest first, so the oldest are still the first overwritten."""
        buf = cls(capacity)
        n = int(data["actions"].shape[0])
        if n == 0:
            return buf
        saved_cap, pos = int(data.get("capacity", n)), int(data["pos"])
        if saved_cap == capacity:
            buf.add(data["obs"], data["actions"])
            buf.pos = pos % capacity if buf.count == capacity else buf.count
            return buf
        order = torch.arange(n)
        if n == saved_cap:  # a full ring: its oldest label sits at pos
            order = (order + pos) % n
        buf.add({k: v[order] for k, v in data["obs"].items()}, data["actions"][order])
        return buf
