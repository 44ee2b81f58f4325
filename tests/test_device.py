"""The networks' device (``--device``): names are checked before anything runs, a device this
machine lacks is one line and exit 2, and on the CPU nothing moves (the suite runs on a CPU;
the CUDA path moves the same tensors and is not exercised here)."""

from __future__ import annotations

import pytest
import torch

from crowdsteer import cli
from crowdsteer.errors import InputError
from crowdsteer.learn.device import batch_to, check_device_recipe, learner_on, resolve_device
from crowdsteer.learn.ppo import Batch
from crowdsteer.learn.train_config import load_train_config


def test_device_names_are_checked():
    assert resolve_device("cpu") == torch.device("cpu")
    for bad in ("banana", "tpu", "cuda:x"):
        with pytest.raises(InputError, match="--device"):
            resolve_device(bad)
    if not torch.cuda.is_available():
        with pytest.raises(InputError, match="no CUDA device here"):
            resolve_device("cuda")
    with pytest.raises(InputError, match="has 1 CUDA|no CUDA device"):
        resolve_device(f"cuda:{max(torch.cuda.device_count(), 1) + 7}")


def test_on_the_cpu_nothing_moves():
    model = torch.nn.Linear(3, 2)
    opt = torch.optim.Adam(model.parameters())
    model(torch.ones(1, 3)).sum().backward()
    opt.step()
    params = [p for p in model.parameters()]
    moments = [opt.state[p]["exp_avg"] for p in params]
    with learner_on(torch.device("cpu"), [model], opt):
        assert all(a is b for a, b in zip(model.parameters(), params, strict=True))
    assert all(opt.state[p]["exp_avg"] is m for p, m in zip(params, moments, strict=True))
    t = torch.zeros(4, 2)
    batch = Batch({"goal": t}, t, t[:, 0], t, t[:, 0], t[:, 0])
    assert batch_to(batch, torch.device("cpu")) is batch


def test_a_recipe_with_extra_objectives_stays_on_the_cpu(tmp_path):
    cfg_file = tmp_path / "bc.yaml"
    cfg_file.write_text("method: lidar\nppo: {bc_coef: 0.5}\n"
                        "stages:\n  - {name: s, scenarios: [empty], iterations: 1}\n")  # fmt: skip
    cfg = load_train_config(cfg_file)
    check_device_recipe(torch.device("cpu"), cfg)
    with pytest.raises(InputError, match=r"ppo\.bc_coef"):
        check_device_recipe(torch.device("cuda"), cfg)  # a name: no device needed to refuse


@pytest.mark.skipif(torch.cuda.is_available(), reason="this machine has a CUDA device")
def test_train_on_a_missing_device_is_one_line_and_exit_2(tmp_path, capsys):
    out = tmp_path / "run"
    code = cli.main(["train", "--config", "smoke", "--out", str(out), "--device", "cuda"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "no CUDA device here" in err[0], err
    assert not out.exists()
