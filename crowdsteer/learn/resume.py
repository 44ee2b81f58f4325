"""Continuing a training run from ``OUT/checkpoints/latest.pt`` (``crowdsteer train --resume``):
weights, optimizer, counters, RNG, label buffer and records, with the recipe changes a resumed
config may bring (another critic, a new turn head, the auxiliary head on or off, a new lr).

``ResumeMixin`` is a part of :class:`crowdsteer.learn.train.Trainer` (it fills the trainer's
model, optimizer and counters); it lives here so that the trainer's file holds the PPO loop alone.
"""

from __future__ import annotations

import copy

import torch

from crowdsteer.learn.checkpoint import CheckpointError, load_checkpoint, load_tensors
from crowdsteer.learn.imitation import LabelBuffer
from crowdsteer.learn.networks import load_weights, turn_modes_of
from crowdsteer.learn.run_records import config_diff, plain
from crowdsteer.learn.train_config import config_from_dict


class ResumeMixin:
    """Loading a stored run into a freshly built trainer."""

    def _load_actor(self, state: dict) -> None:
        """Load every weight of ``state`` but the critic's (which is another kind of critic)."""
        critic = ("critic.", "value_head.")
        load_weights(
            self.model, {k: v for k, v in state.items() if not k.startswith(critic)}, critic
        )

    def _resume(self) -> None:
        data = load_checkpoint(self.latest)
        if data["method"] != self.cfg.method:
            raise CheckpointError(
                self.latest,
                f"holds a '{data['method']}' run, the config trains '{self.cfg.method}'",
            )
        stored = config_from_dict(data["config"])
        if [s.name for s in stored.stages] != [s.name for s in self.cfg.stages]:
            raise CheckpointError(self.latest, "its stages differ from the config's")
        stored_dim = int(data.get("net", {}).get("privileged_dim", 0))
        switch = stored_dim != self.model.privileged_dim
        try:
            if switch:  # the config changed the critic: keep the actor, fit a fresh critic
                self._load_actor(data["model"])
            else:
                added = load_weights(self.model, data["model"])
                self._load_optimizer(data, added)
                # The stored state carries the lr it was saved with; a resumed config's ppo.lr
                # (a recipe change between pieces) has to win over it.
                for group in self.optimizer.param_groups:
                    group["lr"] = self.cfg.ppo.lr
        except (RuntimeError, ValueError, KeyError) as exc:
            raise CheckpointError(self.latest, f"does not fit this network: {exc}") from exc
        self.beta = float(data["beta"])
        self.counters = dict(data["counters"])
        if switch:  # like after cloning: critic-only iterations before the actor moves again
            self.counters["critic_only_until"] = (
                self.counters["iteration"] + self.cfg.pretrain.value_iterations
            )
            if not self.quiet:
                print(f"{self.latest.name}: critic changed to {self.cfg.ppo.critic!r}; actor kept, "
                      f"critic and optimizer start fresh")  # fmt: skip
        self.history = list(data["history"])
        self.worker_restarts = int(data.get("worker_restarts", 0))
        self.pretrain_info = dict(data.get("pretrain_info", {}))
        self.validation = list(data.get("validation", []))
        self.config_changes = list(data.get("config_changes", []))
        # A new critic changes the weights' keys: the average starts again from the next update.
        average = data.get("model_average")
        self.average = average if self.cfg.validation.average and not switch else None
        if self.average is not None and turn_modes_of(self.average) != self.model.turn_modes:
            # a turn head new to the run: the average's starts from the average's own mean head
            twin = copy.deepcopy(self.model)
            load_weights(twin, self.average)
            self.average = {k: v.detach().clone() for k, v in twin.state_dict().items()}
        changed = config_diff(plain(data["config"]), plain(self.cfg.to_dict()))
        if changed:  # a recipe change between pieces of a long run: kept for the model card
            it = self.counters["iteration"]
            self.config_changes.append({"iteration": it, "changes": changed})
        if self.labels is not None:
            if self.labels_path.is_file():
                self.labels = LabelBuffer.from_state(
                    load_tensors(self.labels_path), self.cfg.ppo.label_buffer
                )
            elif not self.quiet:  # a fresh checkout: the bulky aggregate is not committed
                print(f"no {self.labels_path.name}: the label buffer starts empty")
        torch.set_rng_state(data["torch_rng"])
        if self.cfg.ppo.bc_coef > 0 and self.counters.get("pretrained"):
            d = load_tensors(self.demos_path)
            self.demos = (d["obs"], d["actions"])

    def _load_optimizer(self, data: dict, turn_head_added: bool = False) -> None:
        """The stored optimizer state, with the auxiliary head's group (the second) as the
        config now asks: kept, dropped, or added fresh after loading. ``turn_head_added``: the
        stored weights had no turn head; its parameters (the policy group's last) start with no
        optimizer state."""
        state = data["optimizer"]
        if turn_head_added:
            state = grow_first_group(state, len(list(self.model.turn_head.parameters())))
        stored_aux = len(state["param_groups"]) > 1
        if stored_aux and self.aux_head is None:  # the config turned the head off
            ids = set(state["param_groups"][1]["params"])
            state = {"state": {k: v for k, v in state["state"].items() if k not in ids},
                     "param_groups": state["param_groups"][:1]}  # fmt: skip
        elif stored_aux:
            self.optimizer.add_param_group({"params": list(self.aux_head.parameters())})
            if data.get("aux_head") is not None:
                self.aux_head.load_state_dict(data["aux_head"])
        self.optimizer.load_state_dict(state)


def grow_first_group(state: dict, extra: int) -> dict:
    """An optimizer ``state_dict`` whose first parameter group gets ``extra`` parameters at its
    end, with no state (Adam starts their moments at the first step); other groups keep theirs.
    For loading into an optimizer whose first group has gained trailing parameters."""
    groups = [dict(g) for g in state["param_groups"]]
    ids = [i for g in groups for i in g["params"]]
    fresh = list(range(max(ids, default=-1) + 1, max(ids, default=-1) + 1 + extra))
    groups[0]["params"] = list(groups[0]["params"]) + fresh
    return {"state": dict(state["state"]), "param_groups": groups}
