"""ONNX export of a policy's mean-action network (inputs named after the observation keys)."""

from __future__ import annotations

from pathlib import Path

import torch

from crowdsteer.checkpoint import load_policy
from crowdsteer.networks import MeanAction, example_observation


def export_onnx(checkpoint: str | Path, path: str | Path, method: str | None = None) -> Path:
    """Write the mean-action network of ``checkpoint`` to ``path``; batch size is dynamic."""
    model = load_policy(checkpoint, method)
    wrapper = MeanAction(model).eval()
    obs = example_observation(model, 1, model.num_beams, model.depth_shape)
    args = tuple(obs[k] for k in wrapper.keys)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    torch.onnx.export(
        wrapper,
        args,
        str(path),
        input_names=list(wrapper.keys),
        output_names=["action"],
        dynamic_axes={**{k: {0: "batch"} for k in wrapper.keys}, "action": {0: "batch"}},
        opset_version=17,
        dynamo=False,
    )
    return path
