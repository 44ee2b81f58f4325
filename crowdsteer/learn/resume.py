"""Continuing a training run from ``OUT/checkpoints/latest.pt`` (``crowdsteer train --resume``):
weights, optimizer, counters, RNG and records, with the recipe changes a resumed config may
bring (another critic, a new turn head, the auxiliary head on or off, a new lr).

``resume_run`` loads into the objects it is given (the freshly built policy, its optimizer, the
auxiliary head) and returns the run's :class:`~crowdsteer.learn.run_state.RunState`; the
trainer's label buffer and demonstrations are files of their own (``load_label_buffer``).
"""

from __future__ import annotations

import copy
from pathlib import Path

import torch

from crowdsteer.learn.checkpoint import CheckpointError, load_checkpoint, load_tensors
from crowdsteer.learn.imitation import LabelBuffer
from crowdsteer.learn.networks import frames_of, load_weights, turn_modes_of
from crowdsteer.learn.run_records import config_diff, plain
from crowdsteer.learn.run_state import Counters, RunState
from crowdsteer.learn.train_config import TrainConfig, config_from_dict


def load_actor(model: torch.nn.Module, state: dict) -> None:
    """Load every weight of ``state`` but the critic's (which is another kind of critic)."""
    critic = ("critic.", "value_head.")
    load_weights(model, {k: v for k, v in state.items() if not k.startswith(critic)}, critic)


def resume_run(
    path: Path,
    cfg: TrainConfig,
    model: torch.nn.Module,
    optimizer: torch.optim.Optimizer,
    aux_head: torch.nn.Module | None,
    quiet: bool = False,
) -> RunState:
    """The run stored at ``path``, its weights and optimizer state loaded into ``model`` and
    ``optimizer`` (built from ``cfg``); sets torch's RNG state to the stored one. Raises
    ``CheckpointError`` (naming the file) when the stored run does not fit ``cfg``."""
    data = load_checkpoint(path)
    if data["method"] != cfg.method:
        raise CheckpointError(path, f"holds a '{data['method']}' run, the config trains "
                                    f"'{cfg.method}'")  # fmt: skip
    stored = config_from_dict(data["config"])
    if [s.name for s in stored.stages] != [s.name for s in cfg.stages]:
        raise CheckpointError(path, "its stages differ from the config's")
    stored_dim = int(data.get("net", {}).get("privileged_dim", 0))
    switch = stored_dim != model.privileged_dim
    try:
        if switch:  # the config changed the critic: keep the actor, fit a fresh critic
            load_actor(model, data["model"])
        else:
            added = load_weights(model, data["model"])
            _load_optimizer(data, model, optimizer, aux_head, added)
            # The stored state carries the lr it was saved with; a resumed config's ppo.lr
            # (a recipe change between pieces) has to win over it.
            for group in optimizer.param_groups:
                group["lr"] = cfg.ppo.lr
    except (RuntimeError, ValueError, KeyError) as exc:
        raise CheckpointError(path, f"does not fit this network: {exc}") from exc
    try:
        state = RunState.from_checkpoint(data)
    except ValueError as exc:
        raise CheckpointError(path, str(exc)) from exc
    c = state.counters
    if reopen_last_stage(c, stored, cfg) and not quiet:
        print(f"{path.name}: its last stage, finished at {c.stage_iteration} iterations, goes "
              f"on to the config's {cfg.stages[-1].iterations}")  # fmt: skip
    if switch:  # like after cloning: critic-only iterations before the actor moves again
        c.critic_only_until = c.iteration + cfg.pretrain.value_iterations
        if not quiet:
            print(f"{path.name}: critic changed to {cfg.network.critic!r}; actor kept, "
                  f"critic and optimizer start fresh")  # fmt: skip
    # A new critic changes the weights' keys: the average starts again from the next update.
    if not cfg.validation.average or switch:
        state.average = None
    if state.average is not None and (
        turn_modes_of(state.average) != model.turn_modes or frames_of(state.average) != model.frames
    ):
        # a turn head new to the run: the average's starts from the average's own mean head;
        # frames new to it: the average's first layers read them with zero weights
        twin = copy.deepcopy(model)
        load_weights(twin, state.average)
        state.average = {k: v.detach().clone() for k, v in twin.state_dict().items()}
    # The stored config as this code reads it (options since removed dropped, new ones at their
    # defaults), so that only what the resumed config itself changes is recorded.
    changed = config_diff(plain(stored.to_dict()), plain(cfg.to_dict()))
    if changed:  # a recipe change between pieces of a long run: kept for the model card
        state.config_changes.append({"iteration": c.iteration, "changes": changed})
    torch.set_rng_state(data["torch_rng"])
    return state


def reopen_last_stage(c: Counters, stored: TrainConfig, cfg: TrainConfig) -> bool:
    """Whether a finished run goes on because ``cfg`` gives its last stage more iterations
    than the stored config did (a run extended between pieces); if so, ``c`` (the run's
    counters) is set back into that stage at the iterations it finished with. A carrying
    stage's episodes start fresh there: ``episodes.pt`` was saved after the stage had ended."""
    last = len(cfg.stages) - 1
    ran = stored.stages[last].iterations
    if c.stage <= last or cfg.stages[last].iterations <= ran:
        return False
    c.stage, c.stage_iteration = last, ran
    return True


def load_label_buffer(path: Path, capacity: int, quiet: bool = False) -> LabelBuffer:
    """The stored label buffer, or an empty one where ``path`` is missing (a fresh checkout:
    the bulky aggregate is not committed)."""
    if path.is_file():
        return LabelBuffer.from_state(load_tensors(path), capacity)
    if not quiet:
        print(f"no {path.name}: the label buffer starts empty")
    return LabelBuffer(capacity)


def _load_optimizer(
    data: dict,
    model: torch.nn.Module,
    optimizer: torch.optim.Optimizer,
    aux_head: torch.nn.Module | None,
    turn_head_added: bool = False,
) -> None:
    """The stored optimizer state, with the auxiliary head's group (the second) as the config
    now asks: kept, dropped, or added fresh after loading. ``turn_head_added``: the stored
    weights had no turn head; its parameters (the policy group's last) start with no optimizer
    state."""
    state = data["optimizer"]
    if turn_head_added:
        state = grow_first_group(state, len(list(model.turn_head.parameters())))
    stored_aux = len(state["param_groups"]) > 1
    if stored_aux and aux_head is None:  # the config turned the head off
        ids = set(state["param_groups"][1]["params"])
        state = {"state": {k: v for k, v in state["state"].items() if k not in ids},
                 "param_groups": state["param_groups"][:1]}  # fmt: skip
    elif stored_aux:
        optimizer.add_param_group({"params": list(aux_head.parameters())})
        if data.get("aux_head") is not None:
            aux_head.load_state_dict(data["aux_head"])
    optimizer.load_state_dict(fit_moments(state, [p for g in optimizer.param_groups
                                                  for p in g["params"]]))  # fmt: skip


def fit_moments(state: dict, params: list[torch.Tensor]) -> dict:
    """An optimizer ``state_dict`` whose per-parameter tensors (Adam's moments) fit ``params``
    (the optimizer's parameters in order): a moment with fewer input channels (dim 1) than its
    parameter, as after ``expand_frames``, gets zeros for the new channels, placed first as the
    weights' are. Other shapes are left for ``load_state_dict`` to refuse."""

    def fit(v, p: torch.Tensor | None):
        if p is None or not torch.is_tensor(v) or v.dim() != p.dim() or v.dim() < 3:
            return v
        short = p.shape[1] - v.shape[1]
        if short <= 0 or v.shape[:1] + v.shape[2:] != p.shape[:1] + p.shape[2:]:
            return v
        return torch.cat([v.new_zeros((v.shape[0], short, *v.shape[2:])), v], dim=1)

    out = {i: {k: fit(v, params[i] if i < len(params) else None) for k, v in st.items()}
           for i, st in state["state"].items()}  # fmt: skip
    return {"state": out, "param_groups": state["param_groups"]}


def grow_first_group(state: dict, extra: int) -> dict:
    """An optimizer ``state_dict`` whose first parameter group gets ``extra`` parameters at its
    end, with no state (Adam starts their moments at the first step); other groups keep theirs.
    For loading into an optimizer whose first group has gained trailing parameters."""
    groups = [dict(g) for g in state["param_groups"]]
    ids = [i for g in groups for i in g["params"]]
    fresh = list(range(max(ids, default=-1) + 1, max(ids, default=-1) + 1 + extra))
    groups[0]["params"] = list(groups[0]["params"]) + fresh
    return {"state": dict(state["state"]), "param_groups": groups}
