"""ONNX export gives PyTorch's actions on recorded observations; benchmark commands print JSON."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from crowdsteer.cli import main
from crowdsteer.deploy.export import export_onnx
from crowdsteer.learn.checkpoint import load_policy, save_checkpoint
from crowdsteer.learn.env import CrowdCore, EnvConfig
from crowdsteer.learn.networks import make_network


@pytest.mark.parametrize("method", ["crowdsteer-cpu", "lidar"])
def test_onnx_matches_torch_on_recorded_observations(tmp_path, method):
    ort = pytest.importorskip("onnxruntime")
    torch.manual_seed(0)
    net = make_network(method)
    ck = tmp_path / "p.pt"
    save_checkpoint(ck, {"method": method, "model": net.state_dict()})
    onnx_path = export_onnx(ck, tmp_path / "p.onnx")
    core = CrowdCore(EnvConfig("narrow-ped", depth=net.spec.depth))
    obs = core.reset(2)
    recorded = []
    for k in range(8):
        recorded.append(obs[0])
        obs, *_ = core.step(np.array([[0.7, 0.2 * np.sin(k)]]))
    model = load_policy(ck)
    batch = {k: np.stack([o[k] for o in recorded]) for k in model.input_keys}
    with torch.no_grad():
        ref = model({k: torch.from_numpy(v) for k, v in batch.items()}).numpy()
    sess = ort.InferenceSession(str(onnx_path), providers=["CPUExecutionProvider"])
    got = sess.run(None, {i.name: batch[i.name] for i in sess.get_inputs()})[0]
    np.testing.assert_allclose(got, ref, rtol=1e-4, atol=1e-5)


def test_bench_policy_json(capsys):
    assert main(["bench", "policy", "--method", "lidar", "--calls", "5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    from crowdsteer.learn.networks import count_macs, count_parameters, make_network

    model = make_network("lidar")
    # the sizes are the network's, counted independently here
    assert out["macs"] == count_macs(model)
    assert out["parameters"] == count_parameters(model)
    # a lidar forward pass here takes well under a second and no less than its arithmetic
    assert 0 < out["compute_bound_ms"] <= out["p50_ms"] < 1000


def test_export_cli_errors(tmp_path, capsys):
    assert main(["export", "--method", "lidar", "--checkpoint", str(tmp_path / "x.pt"),
                 "--onnx", str(tmp_path / "x.onnx")]) == 2  # fmt: skip
    assert "no such checkpoint" in capsys.readouterr().err


def test_bench_train_json_reports_rates_and_the_update_ceiling(capsys):
    args = ["bench", "train", "--method", "lidar", "--iterations", "2", "--steps", "64"]
    assert main([*args, "--workers", "1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["iterations_measured"] == 2 and out["steps_per_iteration"] == 64
    # end to end includes the update, so it is slower than the rollouts alone
    assert out["rollout_steps_per_s"] > out["env_steps_per_s"] > 0
    assert out["targets"] == {"env_steps_per_s": 800} and out["method"] == "lidar"
