"""Where the networks compute: ``--device cpu|cuda|cuda:N|mps``.

The batched world's kernels are compiled CPU loops and the Diagram is CPU code, so a device
other than the CPU takes the networks only: the batched rollouts' actor and critic, and the PPO
update (``learner_on`` moves the network and the optimizer's state there for the update and back
afterwards, so that checkpoints, weight averages and the Diagram workers keep CPU tensors).
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import fields, replace

import torch

from crowdsteer.errors import InputError


def resolve_device(name: str | torch.device) -> torch.device:
    """The torch device ``name`` names, checked to exist here; ``InputError`` (one line) for a
    malformed name or a device this machine or this torch build does not have."""
    try:
        dev = torch.device(name)
    except (RuntimeError, TypeError) as exc:
        raise InputError(f"--device: '{name}' is not a device (cpu, cuda, cuda:N, mps)") from exc
    if dev.type == "cpu":
        return torch.device("cpu")
    if dev.type == "cuda":
        n = torch.cuda.device_count() if torch.cuda.is_available() else 0
        if n == 0:
            build = "a CPU-only torch build" if torch.version.cuda is None else "no CUDA device"
            raise InputError(f"--device {name}: no CUDA device here ({build}, torch "
                             f"{torch.__version__}); use --device cpu")  # fmt: skip
        if dev.index is not None and dev.index >= n:
            raise InputError(f"--device {name}: this machine has {n} CUDA device(s)")
        return dev
    if dev.type == "mps":
        if not torch.backends.mps.is_available():
            raise InputError(f"--device {name}: no MPS device here; use --device cpu")
        return dev
    raise InputError(f"--device {name}: only cpu, cuda and mps are supported")


def _move_optimizer_state(optimizer: torch.optim.Optimizer, device: torch.device) -> None:
    for state in optimizer.state.values():
        for k, v in state.items():
            # Adam's ``step`` counter stays a CPU scalar unless ``capturable``
            if torch.is_tensor(v) and not (k == "step" and v.dim() == 0):
                state[k] = v.to(device)


@contextmanager
def learner_on(
    device: torch.device, modules: list[torch.nn.Module], optimizer: torch.optim.Optimizer
) -> Iterator[None]:
    """``modules`` and ``optimizer``'s state on ``device`` inside the block, on the CPU after it
    (in place: the optimizer keeps its parameters). A no-op for the CPU."""
    if device.type == "cpu":
        yield
        return
    cpu = torch.device("cpu")
    for m in modules:
        m.to(device)
    _move_optimizer_state(optimizer, device)
    try:
        yield
    finally:
        for m in modules:
            m.to(cpu)
        _move_optimizer_state(optimizer, cpu)


def obs_to(obs: dict[str, torch.Tensor], device: torch.device) -> dict[str, torch.Tensor]:
    """The observation tensors on ``device`` (the dict itself for the CPU)."""
    if device.type == "cpu":
        return obs
    return {k: x.to(device) for k, x in obs.items()}


def batch_to(batch, device: torch.device):
    """A copy of a ``ppo.Batch`` (any dataclass of tensors and dicts of tensors) on ``device``;
    the batch itself for the CPU."""
    if device.type == "cpu":
        return batch

    def move(v):
        if isinstance(v, dict):
            return obs_to(v, device)
        return v.to(device) if torch.is_tensor(v) else v

    return replace(batch, **{f.name: move(getattr(batch, f.name)) for f in fields(batch)})


def check_device_recipe(device: torch.device, cfg) -> None:
    """The update's extra objectives keep their samples on the CPU: refuse a recipe that uses
    them on another device (one line naming the fields)."""
    if device.type == "cpu":
        return
    used = [name for name, on in (("ppo.bc_coef", cfg.ppo.bc_coef > 0),
                                  ("ppo.aux_walker_coef", cfg.ppo.aux_walker_coef > 0),
                                  ("ppo.label_every", cfg.ppo.label_every > 0),
                                  ("ppo.anchor_coef", cfg.ppo.anchor_coef > 0)) if on]  # fmt: skip
    if used:
        raise InputError(f"--device {device}: the update runs there with plain PPO only; this "
                         f"config sets {', '.join(used)} (use --device cpu)")  # fmt: skip
