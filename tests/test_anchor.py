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
    anchor = PolicyAnchor(ref, "lidar")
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
