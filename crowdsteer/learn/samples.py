"""What rollout workers and expert demonstrations share: the task a worker is given, its seed,
and the packing of collected samples (compact observations, flat arrays)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import torch

from crowdsteer.learn.ppo import Batch
from crowdsteer.world.observation import DEPTH_LEVELS

if TYPE_CHECKING:
    from crowdsteer.learn.teacher import TeacherConfig

SEED_STRIDE = 1_000_003


@dataclass(frozen=True)
class WorkerTask:
    """What one worker must do in one iteration."""

    iteration: int
    worker: int
    steps: int  # samples to collect (robot-steps)
    seed: int
    gamma: float
    gae_lambda: float
    kind: str = "ppo"  # "ppo": policy samples; "demo": expert (DWA) labels (DART / DAgger)
    action_noise: float = 0.3  # demo: executed = expert + noise (fraction of limits); labels clean
    expert_prob: float = 1.0  # demo: chance a robot-step executes the expert, else the policy
    expert: str = "dwa"  # demo: "dwa", "teacher" (crowdsteer/learn/teacher.py) or "mixed"
    teacher: TeacherConfig | None = None  # demo: the teacher's settings (None: its defaults)
    label_every: int = 0  # ppo: every k-th step of an episode also gets the teacher's label
    label_near_m: float = 0.0  # ppo: > 0: also every step with a walker this near (m, centres)


def task_seed(task: WorkerTask) -> int:
    return (task.seed * 7919 + task.iteration * SEED_STRIDE + task.worker * 104_729) % (2**31 - 1)


def stack_obs(obs_list: list[dict[str, np.ndarray]], keys) -> dict[str, torch.Tensor]:
    return {k: torch.from_numpy(np.stack([o[k] for o in obs_list])) for k in keys}


def compact_obs(obs: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Depth as uint8 levels (lossless: observations are quantized to 1/255 already)."""
    if "depth" not in obs:
        return obs
    out = dict(obs)
    out["depth"] = np.round(obs["depth"] * DEPTH_LEVELS).astype(np.uint8)
    return out


def pack_samples(out: dict, keys) -> dict:
    n = len(out["actions"])
    obs = {k: np.stack([o[k] for o in out["obs"]]) for k in keys} if n else {}
    return {
        "obs": obs,
        "actions": np.array(out["actions"], np.float32).reshape(n, 2),
        "log_probs": np.array(out["log_probs"], np.float32),
        "means": np.array(out["means"], np.float32).reshape(n, 2),
        "advantages": np.array(out["advantages"], np.float32),
        "returns": np.array(out["returns"], np.float32),
        "expert": np.array(out.get("expert") or np.full((n, 2), np.nan), np.float32).reshape(n, 2),
    }


def merge_results(results: list[dict]) -> Batch:
    """One batch of the samples of every worker's result (workers that collected none are
    skipped); ``expert`` labels only where every worker carries them."""
    parts = [r for r in results if len(r["actions"])]
    keys = parts[0]["obs"].keys()

    def join(arrays: list[np.ndarray]) -> torch.Tensor:
        # One part (the batched world's single pool) needs no copy of its ~0.9 GB of images.
        return torch.from_numpy(arrays[0] if len(arrays) == 1 else np.concatenate(arrays))

    def cat(name):
        return join([r[name] for r in parts])

    obs = {k: join([r["obs"][k] for r in parts]) for k in keys}
    expert = cat("expert") if all("expert" in r for r in parts) else None
    return Batch(
        obs, cat("actions"), cat("log_probs"), cat("means"), cat("advantages"), cat("returns"),
        expert,
    )  # fmt: skip
