"""What a training run carries from one iteration (and one checkpoint) to the next, declared.

``Counters`` says where the run stands; ``RunState`` holds it with the run's records (the
per-iteration history, validation rows, warm-start summary, recipe changes between pieces) and
the learner's scalars. The trainer and its parts (resume, warm start, validation) read and write
these fields only; a checkpoint stores them as plain data (``Counters.to_dict``), and
``Counters.from_dict`` reads every stored version.

Versions of the stored counters: 1 (no ``version`` key, up to 2026-12-20): a dict with
``stage``, ``stage_iteration``, ``iteration``, ``env_steps`` and, when they had been set,
``pretrained`` (0/1), ``dagger_round``, ``pretrain_samples``, ``critic_only_until``,
``best_validation_iteration``. 2: every field below, with ``version: 2``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields

import torch

COUNTERS_VERSION = 2


@dataclass
class Counters:
    """Where a run stands. Iterations count PPO updates over the whole run; ``stage_iteration``
    within the current curriculum stage."""

    stage: int = 0
    stage_iteration: int = 0
    iteration: int = 0
    env_steps: int = 0
    # warm start: -1 before the first cloning, then the DAgger rounds done
    dagger_round: int = -1
    pretrain_samples: int = 0  # rows of the cloning aggregate
    pretrained: bool = False  # the warm start has finished
    # PPO moves the critic alone before this iteration (a fresh critic after a critic change)
    critic_only_until: int = 0
    best_validation_iteration: int | None = None  # the state best.pt holds

    def to_dict(self) -> dict:
        return {"version": COUNTERS_VERSION, **asdict(self)}

    @classmethod
    def from_dict(cls, data: dict) -> Counters:
        """The counters of any stored version; ``ValueError`` names a key no version has."""
        data = dict(data)
        version = int(data.pop("version", 1))
        if version > COUNTERS_VERSION:
            raise ValueError(f"counters version {version} is newer than this code's "
                             f"({COUNTERS_VERSION})")  # fmt: skip
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ValueError(f"unknown counters {unknown}")
        out = cls(**data)
        out.pretrained = bool(out.pretrained)  # version 1 stored 0/1
        return out


@dataclass
class RunState:
    """A run's counters, records and learner scalars (everything a checkpoint stores besides
    the weights, the optimizer and the config)."""

    counters: Counters = field(default_factory=Counters)
    beta: float = 1.0  # the KL objective's adaptive coefficient
    history: list[dict] = field(default_factory=list)  # one row per PPO iteration
    validation: list[dict] = field(default_factory=list)  # one row per validation run
    pretrain_info: dict = field(default_factory=dict)  # per cloning/DAgger round
    config_changes: list[dict] = field(default_factory=list)  # recipe changes on resume
    worker_restarts: int = 0  # crashed rollout workers replaced so far
    # ``validation.average``'s exponential moving average of the weights
    average: dict[str, torch.Tensor] | None = None

    def records(self) -> dict:
        """The checkpoint entries of this state (the ``counters`` as plain data)."""
        return {
            "beta": self.beta,
            "counters": self.counters.to_dict(),
            "history": self.history,
            "worker_restarts": self.worker_restarts,
            "pretrain_info": self.pretrain_info,
            "validation": self.validation,
            "config_changes": self.config_changes,
            "model_average": self.average,
        }

    @classmethod
    def from_checkpoint(cls, data: dict) -> RunState:
        """The state stored in a checkpoint's entries (``records`` reversed)."""
        return cls(
            counters=Counters.from_dict(data["counters"]),
            beta=float(data["beta"]),
            history=list(data["history"]),
            validation=list(data.get("validation", [])),
            pretrain_info=dict(data.get("pretrain_info", {})),
            config_changes=list(data.get("config_changes", [])),
            worker_restarts=int(data.get("worker_restarts", 0)),
            average=data.get("model_average"),
        )
