"""ONNX export of a policy's mean-action network (inputs named after the observation keys)."""

from __future__ import annotations

from pathlib import Path

from crowdsteer.learn.checkpoint import load_policy
from crowdsteer.learn.onnx_actor import export_mean_network


def export_onnx(checkpoint: str | Path, path: str | Path, method: str | None = None) -> Path:
    """Write the mean-action network of ``checkpoint`` to ``path``; batch size is dynamic."""
    model = load_policy(checkpoint, method)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    export_mean_network(model, str(path), fold_constants=True)
    return path
