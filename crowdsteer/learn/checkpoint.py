"""Checkpoints: written atomically, loaded without unpickling anything but tensors and plain data.

A checkpoint is a dict of: ``format`` (version), ``method``, ``model`` (state dict), ``net``
(observation sizes and action limits the network was built with), and for training runs
``optimizer``, ``beta``, ``counters``, ``config`` (the full training config as plain data),
``history`` (per-iteration statistics) and ``torch_rng``.
"""

from __future__ import annotations

import os
import pickle
import shutil
import tempfile
from pathlib import Path
from typing import Any

import torch

from crowdsteer.errors import InputError
from crowdsteer.learn.networks import ActorCritic, frames_of, make_network, turn_modes_of

FORMAT = 1


class CheckpointError(InputError):
    """A checkpoint that cannot be used, with the file and the reason."""

    def __init__(self, path: str | Path, reason: str):
        super().__init__(f"{path}: {reason}")
        self.path = str(path)
        self.reason = reason

    def __reduce__(self):  # picklable across worker processes (see ScenarioError)
        return type(self), (self.path, self.reason)


def save_checkpoint(path: str | Path, payload: dict[str, Any]) -> Path:
    """Write ``payload`` to ``path`` atomically: a temporary file in the same folder, fsync, rename.

    A kill at any moment leaves either the previous file or the new one, never a partial file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save({"format": FORMAT, **payload}, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    try:  # make the rename itself durable
        dfd = os.open(path.parent, os.O_RDONLY)
        os.fsync(dfd)
        os.close(dfd)
    except OSError:
        pass
    return path


def copy_atomic(src: str | Path, dst: str | Path) -> Path:
    """Copy a checkpoint file to ``dst`` with the same all-or-nothing guarantee as saving."""
    dst = Path(dst)
    tmp = dst.parent / f".{dst.name}.copy.tmp"
    shutil.copyfile(src, tmp)
    os.replace(tmp, dst)
    return dst


def remove_stale_temps(folder: str | Path) -> list[Path]:
    """Delete the temporary files a kill in the middle of a write leaves behind (``.*.tmp``).

    They are never loaded (only the renamed file is), so removing them loses nothing; call it
    where no other process writes into ``folder``.
    """
    stale = sorted(Path(folder).glob(".*.tmp")) if Path(folder).is_dir() else []
    for p in stale:
        p.unlink(missing_ok=True)
    return stale


def load_checkpoint(path: str | Path) -> dict[str, Any]:
    """Load a checkpoint dict (weights-only unpickling); any defect raises ``CheckpointError``."""
    path = Path(path)
    data = load_tensors(path)
    if not isinstance(data, dict) or "model" not in data or "method" not in data:
        raise CheckpointError(path, "not a CrowdSteer checkpoint (no 'model'/'method' entries)")
    if data.get("format") != FORMAT:
        raise CheckpointError(path, f"checkpoint format {data.get('format')!r}, expected {FORMAT}")
    return data


def load_tensors(path: str | Path) -> Any:
    """What ``save_checkpoint`` wrote (tensors and plain data only), else ``CheckpointError``."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(path, "no such checkpoint file")
    if path.suffix.lower() == ".onnx":
        raise CheckpointError(path, "an ONNX file is for deployment; pass the .pt checkpoint")
    with open(path, "rb") as f:
        head = f.read(4)
    # torch.save writes a zip archive (or, before torch 1.6, a pickle stream starting 0x80)
    if head[:4] != b"PK\x03\x04" and head[:1] != b"\x80":
        raise CheckpointError(path, "not a torch checkpoint (neither a zip archive nor a pickle)")
    try:
        data = torch.load(path, map_location="cpu", weights_only=True)
    except pickle.UnpicklingError as exc:
        raise CheckpointError(
            path, "refused: it holds Python objects other than tensors and plain data"
        ) from exc
    except Exception as exc:  # torch raises many types for damaged files (KeyError, EOFError...)
        why = "its zip archive is truncated or damaged" if "zip" in str(exc) else _short(exc)
        raise CheckpointError(path, f"not a readable checkpoint: {why}") from exc
    return data


def _short(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0][:200] if text else type(exc).__name__


def net_kwargs(data: dict) -> dict:
    net = data.get("net", {})
    return {
        "num_beams": int(net.get("num_beams", 512)),
        "depth_shape": tuple(net.get("depth_shape", (120, 150))),
        "v_max": float(net.get("v_max", 1.0)),
        "w_max": float(net.get("w_max", 0.4)),
        "privileged_dim": int(net.get("privileged_dim", 0)),
        "turn_modes": int(net.get("turn_modes", turn_modes_of(data.get("model", {})))),
        "frames": int(net.get("frames", frames_of(data.get("model", {})))),
    }


def load_policy(path: str | Path, method: str | None = None) -> ActorCritic:
    """A checkpoint's network in eval mode; ``method`` is the architecture the caller expects."""
    data = load_checkpoint(path)
    stored = data["method"]
    if method is not None and stored != method:
        raise CheckpointError(path, f"holds a '{stored}' network, not the '{method}' asked for")
    try:
        model = make_network(stored, **net_kwargs(data))
    except ValueError as exc:
        raise CheckpointError(path, str(exc)) from exc
    try:
        model.load_state_dict(data["model"])
    except (RuntimeError, KeyError, TypeError) as exc:
        raise CheckpointError(
            path, f"weights do not fit the '{stored}' architecture: {_short(exc)}"
        ) from exc
    model.eval()
    return model
