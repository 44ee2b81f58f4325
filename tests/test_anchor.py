"""The anchor to a reference policy (``ppo.anchor_coef``): every sample labelled with the
reference's mean action, the online-label term fitting them, and its config checks."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdsteer.learn.anchor import PolicyAnchor
from crowdsteer.learn.obs_tensors import obs_to_float
from crowdsteer.learn.train import Trainer
from crowdsteer.learn.train_config import ConfigError, load_train_config

RUN = ("method: lidar\nseed: 2\ncheckpoint_every: 1\n{extra}"
       "ppo: {{objective: clip, epochs: 1, minibatch: 64, lr: 0.0003{ppo}}}\n"
       "stages:\n  - {{name: s, scenarios: [train-static], iterations: 1,"
       " steps_per_iteration: 128, world: batched, batch: 4}}\n")  # fmt: skip


def test_the_anchor_labels_every_sample_with_the_reference_and_fits_them(tmp_path):
    first = tmp_path / "first.yaml"
    first.write_text(RUN.format(extra="", ppo=""))
    start = Trainer(load_train_config(first), tmp_path / "start", quiet=True)
    start.run()
    ref = tmp_path / "start" / "checkpoints" / "latest.pt"
    anchored = tmp_path / "anchored.yaml"
    anchored.write_text(RUN.format(extra=f"init_checkpoint: {ref}\n", ppo=", anchor_coef: 2.0"))
    cfg = load_train_config(anchored)
    assert cfg.ppo.anchor_coef == 2.0 and cfg.ppo.anchor_checkpoint is None
    run = Trainer(cfg, tmp_path / "run", quiet=True)
    assert run.anchor is not None and run.anchor.path == str(ref)
    row = run.run()
    # the actor starts at the reference: its labels are what it does, up to one small update
    assert row["labelled_frac"] == 1.0 and row["label_weight"] == 2.0
    assert 0.0 <= row["label_loss"] < 1e-3, row["label_loss"]
    anchor = PolicyAnchor(ref)
    rng = np.random.default_rng(0)
    obs = {"lidar": rng.uniform(0, 4, (5, 3, 512)), "goal": np.ones((5, 2)),
           "velocity": np.zeros((5, 2))}  # fmt: skip
    t = {k: torch.from_numpy(v.astype(np.float32)) for k, v in obs.items()}
    with torch.no_grad():
        want = start.model.mean(obs_to_float(t))
    assert torch.allclose(anchor.means(t), want, atol=1e-6)


def test_the_anchor_needs_a_reference_and_labels_of_its_own(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(RUN.format(extra="", ppo=", anchor_coef: 1.0"))
    with pytest.raises(ConfigError, match=r"ppo\.anchor_coef: needs a reference"):
        load_train_config(cfg)
    cfg.write_text(RUN.format(extra="init_checkpoint: x.pt\n",
                              ppo=", anchor_coef: 1.0, label_buffer: 100"))  # fmt: skip
    with pytest.raises(ConfigError, match=r"ppo\.anchor_coef: .*label_buffer"):
        load_train_config(cfg)


def _fused_reference(path) -> torch.nn.Module:
    """A seeded crowdsteer-cpu checkpoint (lidar + depth) at ``path`` whose mean actions are
    far from an untrained network's (~0): its mean head's bias is set to 0.5."""
    from crowdsteer.learn.checkpoint import save_checkpoint
    from crowdsteer.learn.networks import make_network

    torch.manual_seed(0)
    net = make_network("crowdsteer-cpu")
    with torch.no_grad():
        net.mean_head.bias.fill_(0.5)
    save_checkpoint(path, {"method": "crowdsteer-cpu", "model": net.state_dict(),
                           "net": {"num_beams": 512, "depth_shape": [120, 150]}})  # fmt: skip
    return net.eval()


def test_a_reference_of_another_architecture_labels_a_students_rollouts(tmp_path, monkeypatch):
    # distillation: a crowdsteer-cpu reference (lidar + depth) for a lidar-only student; the
    # batched world records the depth the reference reads, the update sees the student's keys
    ref = tmp_path / "ref.pt"
    _fused_reference(ref)
    student = tmp_path / "student.yaml"
    student.write_text(RUN.format(extra="", ppo=f", anchor_coef: 2.0, anchor_checkpoint: {ref}"))
    run = Trainer(load_train_config(student), tmp_path / "student", quiet=True)
    assert run.anchor.method == "crowdsteer-cpu" and run.model.spec.method == "lidar"
    assert set(run._rollout_keys()) == {"goal", "velocity", "lidar", "depth"}
    row = run.run()
    assert row["labelled_frac"] == 1.0 and row["label_weight"] == 2.0
    # the student starts near 0, the reference near its biased mean: a loss to fit
    assert row["label_loss"] > 0.01, row["label_loss"]
    # shipped as float16 weights: half the bytes, the float32 network's actions to rounding
    import crowdsteer.learn.modelcard as modelcard
    from crowdsteer.learn.checkpoint import load_checkpoint, load_policy
    from crowdsteer.learn.networks import example_observation

    monkeypatch.setattr(modelcard, "models_dir", lambda: tmp_path)  # not the shipped models/
    pt, md = modelcard.package(tmp_path / "student", "distilled", float16=True)
    stored = load_checkpoint(pt)["model"]
    assert all(v.dtype == torch.float16 for v in stored.values() if v.is_floating_point())
    card = md.read_text()
    assert f"mean action of `{ref}`, fitted with weight 2.0" in card
    assert "labelled by the reference policy below" in card and "float16" in card
    shipped = load_policy(pt, "lidar")
    assert next(shipped.parameters()).dtype == torch.float32
    obs = example_observation(shipped, 8)
    obs["lidar"] = torch.rand(8, 3, 512)
    with torch.no_grad():
        diff = (shipped.mean(obs) - run.model.eval().mean(obs)).abs().max()
    assert 0.0 < diff < 1e-2, diff


def test_a_distilling_label_is_the_references_mean_and_keeps_the_students_keys(tmp_path):
    from crowdsteer.learn.networks import example_observation
    from crowdsteer.learn.ppo import Batch

    teacher = _fused_reference(tmp_path / "t.pt")
    anchor = PolicyAnchor(tmp_path / "t.pt")
    assert anchor.method == "crowdsteer-cpu" and {"lidar", "depth"} <= set(anchor.keys)
    n = 6
    obs = example_observation(teacher, n)
    obs["lidar"] = torch.rand(n, 3, 512)
    z = torch.zeros(n)
    batch = Batch(obs, torch.zeros(n, 2), z, torch.zeros(n, 2), z, z)
    out = anchor.label(batch, keep=("lidar", "goal", "velocity"))
    with torch.no_grad():
        want = teacher.mean(obs_to_float(obs))
    assert torch.allclose(out.expert, want, atol=1e-6)
    assert set(out.obs) == {"lidar", "goal", "velocity"} and "depth" in batch.obs


def test_a_reference_of_another_architecture_needs_the_batched_world(tmp_path):
    from crowdsteer.errors import InputError

    ref = tmp_path / "ref.pt"
    _fused_reference(ref)
    cfg = tmp_path / "drake.yaml"
    cfg.write_text(RUN.format(extra="", ppo=f", anchor_coef: 1.0, anchor_checkpoint: {ref}")
                   .replace("world: batched, batch: 4", "world: drake"))  # fmt: skip
    with pytest.raises(InputError, match=r"'crowdsteer-cpu' reference for a 'lidar' run "
                                         r"needs world: batched"):  # fmt: skip
        Trainer(load_train_config(cfg), tmp_path / "d", quiet=True)


def test_the_model_card_names_the_reference_policy():
    from crowdsteer.learn.modelcard import _reference_lines

    assert _reference_lines({"ppo": {"anchor_coef": 0.0}}) == []
    (line,) = _reference_lines({"ppo": {"anchor_coef": 10.0, "anchor_checkpoint": "models/x.pt"}})
    assert "`models/x.pt`" in line and "weight 10.0" in line
    (line,) = _reference_lines({"ppo": {"anchor_coef": 1.0}, "init_checkpoint": "start.pt"})
    assert "`start.pt`" in line
