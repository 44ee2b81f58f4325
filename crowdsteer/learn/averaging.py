"""Weight averaging for model selection: an exponential moving average of a policy's weights.

PPO's policy moves by a trust region's worth every iteration, so two checkpoints a few
iterations apart can differ by many validation episodes. Evaluating an average of the recent
weights (Polyak averaging) smooths those jumps; training keeps using the current weights."""

from __future__ import annotations

import torch


def update_average(
    average: dict[str, torch.Tensor] | None, state: dict[str, torch.Tensor], decay: float
) -> dict[str, torch.Tensor]:
    """``decay * average + (1 - decay) * state`` for every floating-point tensor of a
    ``state_dict``; other tensors (counters, integer buffers) are copied from ``state``. With no
    ``average`` yet it starts as a copy of ``state``. Returns a new dict (inputs untouched)."""
    if not 0.0 <= decay < 1.0:
        raise ValueError(f"decay must be in [0, 1), got {decay}")
    out: dict[str, torch.Tensor] = {}
    for k, v in state.items():
        v = v.detach()
        if average is None or not v.is_floating_point():
            out[k] = v.clone()
        else:
            a = average[k]
            if a.shape != v.shape:
                raise ValueError(f"{k}: average {tuple(a.shape)} against weights {tuple(v.shape)}")
            out[k] = decay * a + (1.0 - decay) * v
    return out


def mean_checkpoint(paths: list[str], out: str) -> dict:
    """Write to ``out`` the last of ``paths`` (training checkpoints of one network) with its
    ``model`` replaced by the plain mean of all their ``model`` weights (floating-point tensors;
    others from the last), without optimizer state; returns the written payload."""
    from crowdsteer.learn.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

    if not paths:
        raise ValueError("no checkpoints to average")
    data = [load_checkpoint(p) for p in paths]
    last = data[-1]
    keys = set(last["model"])
    for p, d in zip(paths, data, strict=True):
        if d.get("method") != last.get("method") or set(d["model"]) != keys:
            raise CheckpointError(p, f"is not a '{last.get('method')}' checkpoint like {paths[-1]}")
    mean = {
        k: sum(d["model"][k] for d in data) / len(data) if v.is_floating_point() else v.clone()
        for k, v in last["model"].items()
    }
    its = ", ".join(str(d.get("counters", {}).get("iteration", "?")) for d in data)
    skip = ("optimizer", "model_average", "model_current", "torch_rng", "beta")
    payload = {k: v for k, v in last.items() if k not in skip}
    payload["model"] = mean
    payload["weights"] = f"mean of the weights at iterations {its}"
    save_checkpoint(out, payload)
    return payload


def main(argv: list[str] | None = None) -> int:
    """``python -m crowdsteer.learn.averaging OUT CKPT [CKPT ...]``; bad input exits 2."""
    import argparse
    import sys

    from crowdsteer.errors import InputError

    ap = argparse.ArgumentParser(description="Average training checkpoints' weights (SWA).")
    ap.add_argument("out")
    ap.add_argument("checkpoints", nargs="+", help="the last one gives counters and records")
    a = ap.parse_args(argv)
    try:
        print(f"wrote {a.out}: {mean_checkpoint(a.checkpoints, a.out)['weights']}")
    except InputError as exc:
        print(f"averaging: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
