"""A training run's resumable state in under 3 MB, for committing once per piece of a long run.

``crowdsteer pack --out RUN [--to DIR]`` writes ``DIR/checkpoints/packed.pt`` beside copies of the
run's ``metrics.csv``, ``validation.csv`` and ``reward_curve.png``; ``crowdsteer train --out DIR
--resume`` on a folder that has no ``latest.pt`` but a ``packed.pt`` unpacks it first.

What the pack keeps and drops (``latest.pt`` is ~6.4 MB for crowdsteer-cpu, 2.1 MB of it weights):
- the weights, counters, config, RNG state, beta, validation rows and config changes as they are;
- Adam's second moments quantized to 8 bits on a log scale per tensor (relative error under
  ~7% in sqrt(v), the step's denominator); Adam's first moments are dropped (they restart at
  zero: the first steps after a resume are smaller, never larger, and refill in ~10 updates);
- the per-iteration history (``metrics.csv`` holds it; a resume rebuilds it from the table).
A resume from a pack is therefore not bit-exact with an uninterrupted run; one from
``latest.pt`` is.
"""

from __future__ import annotations

import csv
import math
import shutil
from pathlib import Path
from typing import Any

import torch

from crowdsteer.learn.checkpoint import CheckpointError, load_checkpoint, save_checkpoint

PACK_FORMAT = 1
LEVELS = 255  # code 0 is an exact zero


def quantize_log(v: torch.Tensor) -> dict[str, Any]:
    """Non-negative ``v`` as uint8 codes on a log2 scale between its smallest positive value and
    its largest (code 0: exactly zero)."""
    v = v.detach().float()
    pos = v > 0
    if not pos.any():
        return {"codes": torch.zeros(v.shape, dtype=torch.uint8), "lo": 0.0, "hi": 0.0}
    logs = torch.log2(v[pos])
    lo, hi = float(logs.min()), float(logs.max())
    span = max(hi - lo, 1e-12)
    codes = torch.zeros(v.shape, dtype=torch.uint8)
    codes[pos] = (1 + torch.round((logs - lo) / span * (LEVELS - 1))).to(torch.uint8)
    return {"codes": codes, "lo": lo, "hi": hi}


def dequantize_log(q: dict[str, Any]) -> torch.Tensor:
    """The inverse of :func:`quantize_log` (to the nearest code)."""
    codes = q["codes"]
    span = max(q["hi"] - q["lo"], 1e-12)
    out = torch.exp2(q["lo"] + (codes.float() - 1) / (LEVELS - 1) * span)
    return torch.where(codes > 0, out, torch.zeros_like(out))


def pack(data: dict[str, Any]) -> dict[str, Any]:
    """The packed form of a full training checkpoint ``data`` (see the module docstring)."""
    if "optimizer" not in data:
        raise ValueError("not a training checkpoint (no optimizer state)")
    opt = data["optimizer"]
    state = {}
    for k, s in opt["state"].items():
        state[k] = {"step": s["step"], "exp_avg_sq": quantize_log(s["exp_avg_sq"])}
    out = {k: v for k, v in data.items() if k not in ("optimizer", "history", "format")}
    out["optimizer"] = {"param_groups": opt["param_groups"], "state": state}
    out["pack_format"] = PACK_FORMAT
    out["history_rows"] = len(data.get("history", []))
    return out


def unpack(packed: dict[str, Any], history: list[dict]) -> dict[str, Any]:
    """A full checkpoint dict from a pack and the run's history rows."""
    if packed.get("pack_format") != PACK_FORMAT:
        raise ValueError(f"pack format {packed.get('pack_format')!r}, expected {PACK_FORMAT}")
    if len(history) != packed["history_rows"]:
        raise ValueError(
            f"metrics.csv has {len(history)} rows, the pack was made with {packed['history_rows']}"
        )
    state = {}
    for k, s in packed["optimizer"]["state"].items():
        v = dequantize_log(s["exp_avg_sq"])
        state[k] = {"step": s["step"], "exp_avg": torch.zeros_like(v), "exp_avg_sq": v}
    out = {k: v for k, v in packed.items() if k not in ("pack_format", "history_rows")}
    out["optimizer"] = {"param_groups": packed["optimizer"]["param_groups"], "state": state}
    out["history"] = history
    return out


def _cell(text: str) -> Any:
    try:
        x = float(text)
    except ValueError:
        return text
    return int(x) if x.is_integer() and "." not in text and "e" not in text.lower() else x


def history_from_csv(path: Path) -> list[dict]:
    """The rows of a run's ``metrics.csv`` as history dicts (empty cells left out, numbers
    parsed: integers stay integers)."""
    with open(path, newline="") as f:
        return [{k: _cell(v) for k, v in row.items() if v != ""} for row in csv.DictReader(f)]


TABLES = ("metrics.csv", "validation.csv", "reward_curve.png")


def write_pack(run: Path, to: Path | None = None) -> Path:
    """Pack ``run``'s ``checkpoints/latest.pt`` into ``to`` (default ``run``) with its tables;
    returns the pack's path."""
    run, to = Path(run), Path(to or run)
    data = load_checkpoint(run / "checkpoints" / "latest.pt")
    if not (run / "metrics.csv").is_file():
        raise CheckpointError(run / "metrics.csv", "no such file (the pack needs the run's table)")
    if len(history_from_csv(run / "metrics.csv")) != len(data.get("history", [])):
        raise CheckpointError(run / "metrics.csv", "its rows differ from latest.pt's history")
    path = save_checkpoint(to / "checkpoints" / "packed.pt", pack(data))
    if to.resolve() != run.resolve():
        for name in TABLES:
            if (run / name).is_file():
                shutil.copyfile(run / name, to / name)
    return path


def unpack_run(run: Path) -> Path:
    """Write ``run/checkpoints/latest.pt`` from its ``packed.pt`` and ``metrics.csv``."""
    run = Path(run)
    src = run / "checkpoints" / "packed.pt"
    data = load_checkpoint(src)
    try:
        full = unpack(data, history_from_csv(run / "metrics.csv"))
    except (ValueError, KeyError, OSError) as exc:
        raise CheckpointError(src, f"cannot be unpacked: {exc}") from exc
    return save_checkpoint(run / "checkpoints" / "latest.pt", full)


def size_mb(path: Path) -> float:
    return math.floor(Path(path).stat().st_size / 1e4) / 100
