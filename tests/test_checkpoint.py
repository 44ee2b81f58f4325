"""Checkpoints: atomic writes, weights-only loading, one clear error per kind of bad file."""

from __future__ import annotations

import os
import pickle

import pytest
import torch

from crowdsteer.learn.checkpoint import (
    CheckpointError,
    load_checkpoint,
    load_policy,
    save_checkpoint,
)
from crowdsteer.learn.networks import make_network


def _save(path, method="lidar"):
    net = make_network(method)
    save_checkpoint(path, {"method": method, "model": net.state_dict(), "net": {}})
    return net


def test_round_trip_and_no_temporary_files(tmp_path):
    net = _save(tmp_path / "a.pt")
    loaded = load_policy(tmp_path / "a.pt", "lidar")
    for k, v in net.state_dict().items():
        assert torch.equal(v, loaded.state_dict()[k])
    assert sorted(os.listdir(tmp_path)) == ["a.pt"]


def test_failed_write_keeps_previous_file(tmp_path, monkeypatch):
    _save(tmp_path / "a.pt")
    before = (tmp_path / "a.pt").read_bytes()

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(torch, "save", boom)
    with pytest.raises(OSError):
        _save(tmp_path / "a.pt")
    assert (tmp_path / "a.pt").read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["a.pt"]


def test_truncated_file(tmp_path):
    _save(tmp_path / "a.pt")
    data = (tmp_path / "a.pt").read_bytes()
    (tmp_path / "b.pt").write_bytes(data[: len(data) // 2])
    with pytest.raises(CheckpointError, match="truncated or damaged"):
        load_checkpoint(tmp_path / "b.pt")


def test_other_architecture(tmp_path):
    _save(tmp_path / "a.pt", "lidar")
    with pytest.raises(CheckpointError, match="holds a 'lidar' network"):
        load_policy(tmp_path / "a.pt", "crowdsteer-cpu")
    # Same method name but weights of another shape.
    other = make_network("crowdsteer-cpu").state_dict()
    save_checkpoint(tmp_path / "c.pt", {"method": "lidar", "model": other})
    with pytest.raises(CheckpointError, match="do not fit"):
        load_policy(tmp_path / "c.pt")


def test_not_a_checkpoint(tmp_path):
    (tmp_path / "x.pt").write_text("hello")
    with pytest.raises(CheckpointError):
        load_checkpoint(tmp_path / "x.pt")
    torch.save({"weights": torch.zeros(2)}, tmp_path / "y.pt")
    with pytest.raises(CheckpointError, match="not a CrowdSteer checkpoint"):
        load_checkpoint(tmp_path / "y.pt")
    with pytest.raises(CheckpointError, match="no such"):
        load_checkpoint(tmp_path / "missing.pt")


class _Evil:
    def __reduce__(self):
        return (os.system, (f"touch {_Evil.marker}",))


def test_pickle_that_would_run_code_is_refused(tmp_path):
    _Evil.marker = str(tmp_path / "pwned")
    torch.save({"format": 1, "method": "lidar", "model": _Evil()}, tmp_path / "evil.pt")
    with pytest.raises(CheckpointError, match="refused"):
        load_checkpoint(tmp_path / "evil.pt")
    assert not (tmp_path / "pwned").exists()
    # A plain pickle (not torch's zip format) is refused as well.
    (tmp_path / "evil2.pt").write_bytes(pickle.dumps(_Evil()))
    with pytest.raises(CheckpointError):
        load_checkpoint(tmp_path / "evil2.pt")
    assert not (tmp_path / "pwned").exists()


_WRITER = """
import io, sys, time, torch
import crowdsteer.learn.checkpoint as ck
path = sys.argv[1]
ck.save_checkpoint(path, {"method": "lidar", "model": {"w": torch.full((1000,), 1.0)},
                          "version": 1})
real_save = torch.save

def half_then_hold(obj, f):
    # The second write stops half-way through its temporary file and says so: the test kills
    # the process at exactly that point, so the kill always lands mid-write.
    buf = io.BytesIO()
    real_save(obj, buf)
    data = buf.getvalue()
    f.write(data[: len(data) // 2])
    f.flush()
    print("MID", flush=True)
    time.sleep(600)

ck.torch.save = half_then_hold
ck.save_checkpoint(path, {"method": "lidar", "model": {"w": torch.full((1000,), 2.0)},
                          "version": 2})
"""


def test_sigkill_in_the_middle_of_a_checkpoint_write(tmp_path):
    """Kill -9 a process while its temporary file is half written (a handshake holds the writer
    there until the kill): the checkpoint it replaces still loads whole, and the partial file is
    recognized as stale and removed."""
    import signal
    import subprocess
    import sys

    from crowdsteer.learn.checkpoint import remove_stale_temps

    path = tmp_path / "latest.pt"
    proc = subprocess.Popen([sys.executable, "-c", _WRITER, str(path)], cwd=os.getcwd(),
                            stdout=subprocess.PIPE, text=True)  # fmt: skip
    try:
        line = proc.stdout.readline()  # blocks until the writer is mid-write (or dies)
        assert line.strip() == "MID", f"the writer never got to the middle of a write: {line!r}"
        assert len(list(tmp_path.glob(".latest.pt.*.tmp"))) == 1
        proc.send_signal(signal.SIGKILL)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    data = load_checkpoint(path)
    assert data["version"] == 1 and torch.equal(data["model"]["w"], torch.full((1000,), 1.0))
    assert len(remove_stale_temps(tmp_path)) == 1  # the write that was cut short
    assert not list(tmp_path.glob(".*.tmp"))
    assert load_checkpoint(path)["version"] == 1


@pytest.mark.parametrize(
    "name", ["crowdsteer-cpu", "crowdsteer-cpu-ppo", "crowdsteer-no-osc", "lidar", "depth-cpu"]
)
def test_every_shipped_model_loads_as_its_method_and_has_a_card(name):
    from crowdsteer.evaluation.methods import models_dir, parse_method

    choice = parse_method(name)
    model = load_policy(choice.checkpoint, choice.architecture)
    assert sum(p.numel() for p in model.parameters()) > 10_000
    card = (models_dir() / f"{name}.md").read_text()
    assert card.startswith(f"# Model card: `{name}`")


def test_model_cards_can_name_every_configurable_expert():
    from crowdsteer.learn.modelcard import _EXPERT_NAMES
    from crowdsteer.learn.train_config import EXPERTS

    assert set(_EXPERT_NAMES) == set(EXPERTS)
