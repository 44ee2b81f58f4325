"""The run state's stored form: every committed checkpoint's counters load (version 1, the dict
of before 2026-12-20) and the current version round-trips."""

import subprocess
from pathlib import Path

import pytest
import torch

from crowdsteer.learn.run_state import COUNTERS_VERSION, Counters, RunState

ROOT = Path(__file__).resolve().parents[1]


def _committed_checkpoints() -> list[Path]:
    out = subprocess.run(["git", "ls-files", "*.pt"], cwd=ROOT, capture_output=True, text=True)
    paths = [ROOT / p for p in out.stdout.split()]
    return [p for p in paths if p.is_file() and p.stat().st_size > 1000]  # not LFS pointers


CHECKPOINTS = _committed_checkpoints()


def test_some_checkpoints_are_committed():
    assert len(CHECKPOINTS) >= 5


@pytest.mark.parametrize("path", CHECKPOINTS, ids=lambda p: str(p.relative_to(ROOT)))
def test_committed_counters_load(path):
    data = torch.load(path, map_location="cpu", weights_only=False)
    stored = data["counters"]
    c = Counters.from_dict(stored)
    assert c.iteration == stored["iteration"] and c.env_steps == stored["env_steps"]
    assert c.pretrained == bool(stored.get("pretrained", 0))
    assert c.dagger_round == stored.get("dagger_round", -1)
    assert Counters.from_dict(c.to_dict()) == c
    if "history" in data and "beta" in data:  # a trainer's checkpoint (not a shipped model)
        state = RunState.from_checkpoint(data)
        assert state.counters == c and len(state.history) == len(data["history"])


def test_current_version_round_trip():
    c = Counters(stage=1, iteration=7, env_steps=700, pretrained=True, dagger_round=2,
                 best_validation_iteration=5)  # fmt: skip
    d = c.to_dict()
    assert d["version"] == COUNTERS_VERSION
    assert Counters.from_dict(d) == c


def test_unknown_or_newer_counters_are_refused():
    with pytest.raises(ValueError, match="unknown counters.*'iterations'"):
        Counters.from_dict({"iterations": 3})
    with pytest.raises(ValueError, match="newer"):
        Counters.from_dict({"version": COUNTERS_VERSION + 1, "iteration": 3})
