"""The warm start of a training run: cloning an expert (DWA or the teacher) and optional DAgger
rounds before PPO, and the teacher's settings as a config's ``pretrain`` block sets them.

``WarmStart.run`` trains the policy it is given and records its rounds in the run's
:class:`~crowdsteer.learn.run_state.RunState`; the trainer passes its own ``save`` so that every
round is checkpointed.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import torch

from crowdsteer.learn.checkpoint import load_tensors, save_checkpoint
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.rollout import WorkerTask
from crowdsteer.learn.run_state import RunState
from crowdsteer.learn.samples import merge_results
from crowdsteer.learn.train_config import TrainConfig
from crowdsteer.learn.workers import make_pool


class WarmStart:
    """The trainer's warm start (``pretrain`` block of the config); the cloning aggregate is
    kept in ``demos_path`` between rounds."""

    def __init__(self, cfg: TrainConfig, demos_path: Path, privileged: bool, quiet: bool = False):
        self.cfg, self.demos_path, self.privileged = cfg, Path(demos_path), privileged
        self.quiet = quiet

    def run(
        self,
        model: torch.nn.Module,
        state: RunState,
        scenarios: list[str],
        spec,
        save: Callable[[], None],
        writer,
    ) -> tuple[dict, torch.Tensor] | None:
        """Behaviour cloning of DWA, then optional DAgger rounds (see learn/imitation.py), on
        ``scenarios`` (the config's ``pretrain.scenarios`` or the first stage's); returns the
        demonstrations when PPO keeps using them (``ppo.bc_coef`` > 0).

        The aggregate and the weights are checkpointed (``save``) after the cloning and after
        every round, so a killed run resumes at the next round (``counters.dagger_round``)."""
        from crowdsteer.learn.imitation import behaviour_cloning

        cfg, pre, c = self.cfg, self.cfg.pretrain, state.counters
        # The teacher passes walkers closer than r_c's 0.3 m (contact is the test's collision):
        # its episodes run on to the monitor's outcome so its samples cover the whole pass.
        env_cfgs = [
            EnvConfig(s, lidar=spec.lidar, depth=spec.depth, reward=cfg.reward,
                      terminate_on_r_c=pre.expert == "dwa", privileged=self.privileged,
                      frames=model.frames)
            for s in scenarios
        ]  # fmt: skip
        teacher = teacher_config(cfg)
        t0 = time.perf_counter()
        info = dict(state.pretrain_info)
        pool = make_pool(cfg.backend, env_cfgs, cfg.method, cfg.workers)
        try:
            rnd = c.dagger_round  # -1: the first cloning is still to do
            data = None if rnd < 0 else load_tensors(self.demos_path)
            while rnd < pre.dagger_rounds:
                prob = 1.0 if rnd < 0 else pre.dagger_beta ** (rnd + 1)
                results, batch = self._collect(pool, model, rnd, prob, teacher)
                data = _aggregate(data, batch)
                epochs = pre.epochs if rnd < 0 else pre.dagger_epochs
                losses = behaviour_cloning(
                    model, data["obs"], data["actions"], epochs, pre.lr, pre.minibatch,
                    cfg.seed + rnd + 1, cfg.ppo.bc_space,
                )  # fmt: skip
                name = "bc" if rnd < 0 else f"dagger{rnd + 1}"
                info[name] = _round_info(results, batch, prob, losses)
                for e, loss in enumerate(losses):
                    writer.add_scalar(f"pretrain/{name}_loss", loss, e)
                writer.add_scalar("pretrain/goal_rate", info[name]["goal_rate"], rnd + 1)
                info["seconds"] = info.get("seconds", 0.0) + time.perf_counter() - t0
                t0 = time.perf_counter()
                rnd += 1
                c.dagger_round = rnd
                c.pretrain_samples = int(data["actions"].shape[0])
                state.pretrain_info = info
                save_checkpoint(self.demos_path, data)
                save()
                if not self.quiet:
                    print(f"pretrain {name}: {info[name]}")
        finally:
            pool.close()
        with torch.no_grad():
            model.log_std.fill_(pre.log_std)
        c.pretrained = True
        if cfg.ppo.bc_coef > 0:  # the demonstrations stay in use during PPO; kept for --resume
            return data["obs"], data["actions"]
        self.demos_path.unlink(missing_ok=True)
        return None

    def _collect(self, pool, model, rnd: int, prob: float, teacher) -> tuple[list, object]:
        """One round's samples: the first cloning (``rnd`` -1) drives the expert alone, a DAgger
        round the policy with the expert's action taken with probability ``prob``."""
        cfg, pre = self.cfg, self.cfg.pretrain
        nw = max(1, pool.num_workers)
        steps = pre.steps if rnd < 0 else pre.dagger_steps
        tasks = [
            WorkerTask(-1 - (rnd + 1), w, -(-steps // nw), cfg.seed, cfg.ppo.gamma,
                       cfg.ppo.gae_lambda, kind="demo", action_noise=pre.action_noise,
                       expert_prob=prob, expert=pre.expert, teacher=teacher)
            for w in range(nw)
        ]  # fmt: skip
        weights = {k: v.detach().clone() for k, v in model.state_dict().items()}
        results = pool.run(weights, tasks)
        return results, merge_results(results)


def _aggregate(data: dict | None, batch) -> dict:
    """The cloning aggregate with ``batch``'s observations and expert actions appended."""
    if data is None:
        return {"obs": batch.obs, "actions": batch.actions}
    return {
        "obs": {k: torch.cat([data["obs"][k], batch.obs[k]]) for k in batch.obs},
        "actions": torch.cat([data["actions"], batch.actions]),
    }


def _round_info(results: list, batch, prob: float, losses: list[float]) -> dict:
    """What a warm-start round records: samples, expert share, the goal rate of its episodes
    and the cloning loss of its first and last epoch."""
    episodes = [e for r in results for e in r["episodes"]]
    goal = sum(e["outcome"] == "goal" for e in episodes) / max(len(episodes), 1)
    return {"samples": len(batch), "expert_prob": prob, "goal_rate": goal,
            "episodes": len(episodes), "loss_first_last": [losses[0], losses[-1]]}  # fmt: skip


def teacher_config(cfg: TrainConfig):
    """The teacher's settings from a config's ``pretrain`` block (demonstrations and labels)."""
    from crowdsteer.learn.teacher import TeacherConfig

    pre = cfg.pretrain
    return TeacherConfig(
        ped_margin_m=pre.teacher_margin_m, wall_margin_m=pre.teacher_wall_margin_m,
        sensed_only=pre.teacher_sensed_only, constant_velocity=pre.teacher_constant_velocity,
        turn_change_weight=pre.teacher_turn_change_weight,
        pass_side_weight=pre.teacher_pass_side_weight, v_change_weight=pre.teacher_v_change_weight,
    )  # fmt: skip
