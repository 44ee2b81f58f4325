"""Longer frame stacks (``network.frames``): weights that read three frames read more without
changing what they compute, every world stacks the network's frames (the Diagram controller's
six-frame stack: tests/test_policy_system.py), and a run resumes with more frames than it was
trained with."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from crowdsteer.batched.env import BatchedCore, BatchedEnvConfig, CrowdSteerVecEnv
from crowdsteer.learn.networks import (
    example_observation,
    expand_frames,
    frames_of,
    load_weights,
    make_network,
)
from crowdsteer.learn.resume import fit_moments

BEAMS = 64


def _net(method: str, frames: int, seed: int = 0, critic_dim: int = 0):
    torch.manual_seed(seed)
    return make_network(method, num_beams=BEAMS, frames=frames, privileged_dim=critic_dim)


def _random_obs(model, batch: int = 16, seed: int = 1) -> dict[str, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    obs = example_observation(model, batch, BEAMS, (120, 150))
    return {k: torch.rand(v.shape, generator=g) for k, v in obs.items()}


@pytest.mark.parametrize("method", ["crowdsteer-cpu", "lidar", "depth-cpu"])
def test_expanded_weights_compute_the_same_from_the_newest_frames(method):
    three, six = _net(method, 3), _net(method, 6, seed=9)
    load_weights(six, three.state_dict())
    assert frames_of(six.state_dict()) == 6 and frames_of(three.state_dict()) == 3
    obs6 = _random_obs(six)
    obs3 = {k: (v[:, 3:] if k in ("lidar", "depth") else v) for k, v in obs6.items()}
    with torch.no_grad():
        assert torch.allclose(six.mean(obs6), three.mean(obs3), atol=1e-6)
        assert torch.allclose(six.value(obs6), three.value(obs3), atol=1e-5)  # sensor critic
        # the older frames are read with zero weights: changing them changes nothing yet
        other = {k: (torch.cat([torch.rand_like(v[:, :3]), v[:, 3:]], 1)
                     if k in ("lidar", "depth") else v) for k, v in obs6.items()}  # fmt: skip
        assert torch.allclose(six.mean(other), six.mean(obs6), atol=1e-6)
    # the newest frames keep their stored weights, last along the input channels
    for key, w in three.state_dict().items():
        if key.endswith(("lidar_branch.0.weight", "depth_branch.0.weight")):
            big = six.state_dict()[key]
            assert torch.equal(big[:, 3:], w) and not big[:, :3].any(), key


def test_frames_cannot_be_cut_and_stay_in_range():
    six = _net("lidar", 6)
    with pytest.raises(ValueError, match="cannot cut"):
        expand_frames(six.state_dict(), 3)
    assert expand_frames(six.state_dict(), 6) is not None
    with pytest.raises(RuntimeError):  # six-frame weights do not load into a 3-frame network
        load_weights(_net("lidar", 3), six.state_dict())
    for bad in (0, 13):
        with pytest.raises(ValueError, match="frames must be in"):
            _net("lidar", bad)


def test_adam_moments_grow_with_the_weights_and_keep_their_values():
    three = _net("lidar", 3)
    opt = torch.optim.Adam(three.parameters(), lr=1e-3)
    three.mean(_random_obs(three)).sum().backward()
    opt.step()
    six = _net("lidar", 6)
    load_weights(six, three.state_dict())
    opt6 = torch.optim.Adam(six.parameters(), lr=1e-3)
    opt6.load_state_dict(fit_moments(opt.state_dict(), list(six.parameters())))
    old = opt.state[three.actor.lidar_branch[0].weight]
    new = opt6.state[six.actor.lidar_branch[0].weight]
    for k in ("exp_avg", "exp_avg_sq"):
        assert new[k].shape == (old[k].shape[0], 6, 5)
        assert torch.equal(new[k][:, 3:], old[k]) and not new[k][:, :3].any()
    six.mean(_random_obs(six)).sum().backward()
    opt6.step()  # the grown moments step with their parameters


def test_the_batched_world_stacks_the_networks_frames():
    """The same episode in cores of 3 and 6 frames (noise off): the newest three frames are
    equal at every step, and the six-frame stack's older frames are the steps before."""
    cores = {n: BatchedCore(BatchedEnvConfig(("narrow-ped",), 2, noise=False, frames=n))
             for n in (3, 6)}  # fmt: skip
    obs = {n: c.reset([0, 1], [5, 6]) for n, c in cores.items()}
    history = [obs[6]["lidar"][:, :, -1].copy()]
    assert obs[6]["lidar"].shape[2] == 6 and obs[6]["depth"].shape[2] == 6
    for _ in range(7):
        act = np.tile([0.6, 0.1], (2, 1, 1))
        obs = {n: c.step(act)[0] for n, c in cores.items()}
        history.append(obs[6]["lidar"][:, :, -1].copy())
        for key in ("lidar", "depth"):
            assert np.array_equal(obs[6][key][:, :, 3:], obs[3][key]), key
    assert np.array_equal(obs[6]["lidar"][:, :, 0], history[-6])
    env = CrowdSteerVecEnv("empty", num_envs=2, frames=5)
    assert env.single_observation_space["lidar"].shape == (5, 512)
    first, _ = env.reset(seed=0)
    assert first["depth"].shape == (2, 5, 120, 150)


def _cfg(tmp_path, frames: int):
    from crowdsteer.learn.train_config import load_train_config

    f = tmp_path / f"frames{frames}.yaml"
    f.write_text(
        "method: crowdsteer-cpu\nseed: 3\ncheckpoint_every: 1\n"
        f"network: {{critic: privileged, frames: {frames}}}\n"
        "ppo: {objective: clip, epochs: 1, minibatch: 128}\n"
        "stages:\n  - {name: s, scenarios: [narrow-ped], iterations: 4,"
        " steps_per_iteration: 128, world: batched, batch: 4, carry_episodes: true}\n"
    )
    return load_train_config(f)


def test_a_run_resumes_with_more_frames_and_drives_as_before(tmp_path):
    from crowdsteer.learn.checkpoint import CheckpointError, load_policy
    from crowdsteer.learn.train import Trainer

    run = tmp_path / "run"
    Trainer(_cfg(tmp_path, 3), run, quiet=True).run(stop_after=1)
    before = load_policy(run / "checkpoints" / "latest.pt")
    grown = Trainer(_cfg(tmp_path, 6), run, resume=True, quiet=True)
    assert grown.model.frames == 6
    obs = _random_obs(grown.model, seed=4)
    obs["lidar"], obs["depth"] = torch.rand(16, 6, 512), torch.rand(16, 6, 120, 150)
    newest = {k: (v[:, 3:] if k in ("lidar", "depth") else v) for k, v in obs.items()}
    with torch.no_grad():
        assert torch.allclose(grown.model.mean(obs), before.mean(newest), atol=1e-6)
    grown.run(stop_after=1)  # the carried three-frame episodes start fresh; Adam's moments grew
    after = load_policy(run / "checkpoints" / "latest.pt")
    assert after.frames == 6 and grown.counters.iteration == 2
    assert after.actor.lidar_branch[0].weight[:, :3].abs().sum() > 0  # the older frames train
    with pytest.raises(CheckpointError, match="does not fit"):
        Trainer(_cfg(tmp_path, 3), run, resume=True, quiet=True)


def test_network_frames_is_checked_at_load(tmp_path):
    from crowdsteer.learn.train_config import ConfigError, load_train_config

    f = tmp_path / "bad.yaml"
    f.write_text("method: lidar\nnetwork: {frames: 0}\n"
                 "stages:\n  - {name: s, scenarios: [empty], iterations: 1}\n")  # fmt: skip
    with pytest.raises(ConfigError, match=r"network\.frames"):
        load_train_config(f)


@pytest.mark.parametrize("world", ["drake", "batched"])
def test_a_six_frame_checkpoint_is_evaluated_and_exported(tmp_path, world):
    import json

    from crowdsteer.cli import main
    from crowdsteer.learn.checkpoint import load_policy, save_checkpoint

    torch.manual_seed(0)
    net = make_network("crowdsteer-cpu", frames=6)
    path = save_checkpoint(tmp_path / "six.pt", {"method": "crowdsteer-cpu",
                           "model": net.state_dict(), "net": {"frames": 6}})  # fmt: skip
    assert load_policy(path).frames == 6
    out = tmp_path / "eval"
    argv = ["evaluate", "--methods", "crowdsteer-cpu", "--checkpoint", f"crowdsteer-cpu={path}",
            "--scenarios", "empty", "--episodes", "1", "--workers", "1", "--seed", "3",
            "--no-replays", "--world", world, "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["crowdsteer-cpu"]["empty"]["success_rate"]["n"] == 1
    if world == "drake":
        onnx = tmp_path / "six.onnx"
        assert main(["export", "--method", "crowdsteer-cpu", "--checkpoint", str(path),
                     "--onnx", str(onnx)]) == 0  # fmt: skip
        assert onnx.stat().st_size > 0
