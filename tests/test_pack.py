"""Packed run state (crowdsteer pack): under the commit limit, and a resume from it continues
the run with the same weights, counters and history."""

import numpy as np
import torch

from crowdsteer.cli import main
from crowdsteer.learn.checkpoint import load_checkpoint
from crowdsteer.learn.pack import dequantize_log, history_from_csv, quantize_log, unpack_run
from crowdsteer.learn.train import Trainer
from crowdsteer.learn.train_config import load_train_config


def test_log_quantization_keeps_zeros_and_relative_error():
    v = torch.tensor([0.0, 1e-12, 3e-9, 1e-6, 0.02, 5.0])
    back = dequantize_log(quantize_log(v))
    assert back[0] == 0.0 and (back[1:] > 0).all()
    rel = (back[1:].sqrt() - v[1:].sqrt()).abs() / v[1:].sqrt()
    assert float(rel.max()) < 0.07
    assert torch.equal(dequantize_log(quantize_log(torch.zeros(3))), torch.zeros(3))


def _same(a: list[dict], b: list[dict]) -> bool:
    """Equal rows, NaN equal to NaN (episode statistics of an iteration with no episode end)."""

    def norm(rows):
        return [{k: "nan" if isinstance(v, float) and np.isnan(v) else v for k, v in r.items()}
                for r in rows]  # fmt: skip

    return norm(a) == norm(b)


def test_pack_then_resume_continues_the_run(tmp_path, capsys):
    cfg = tmp_path / "run.yaml"
    cfg.write_text(
        "method: lidar\nseed: 5\ncheckpoint_every: 1\n"
        "ppo: {objective: clip, epochs: 1, minibatch: 128}\n"
        "stages:\n  - {name: s, scenarios: [empty], iterations: 3,"
        " steps_per_iteration: 256, world: batched, batch: 8}\n"
    )
    run, kept = tmp_path / "run", tmp_path / "kept"
    assert main(["train", "--config", str(cfg), "--out", str(run), "--stop-after", "2"]) == 0
    assert main(["pack", "--out", str(run), "--to", str(kept)]) == 0
    assert "MB" in capsys.readouterr().out
    packed = kept / "checkpoints" / "packed.pt"
    assert packed.stat().st_size < 0.45 * (run / "checkpoints" / "latest.pt").stat().st_size
    assert (kept / "metrics.csv").is_file() and not (kept / "checkpoints" / "latest.pt").exists()
    full = load_checkpoint(run / "checkpoints" / "latest.pt")

    assert main(["train", "--config", str(cfg), "--out", str(kept), "--resume"]) == 0
    assert "unpacked" in capsys.readouterr().out
    done = load_checkpoint(kept / "checkpoints" / "latest.pt")
    assert done["counters"]["iteration"] == 3
    rows = history_from_csv(kept / "metrics.csv")
    assert [r["iteration"] for r in rows] == [0, 1, 2]
    assert _same(rows[:2], full["history"])  # the rebuilt history, then the new row
    moved = [k for k in full["model"] if not torch.equal(full["model"][k], done["model"][k])]
    assert moved  # the third iteration's update

    # What the resume starts from: the packed run's weights and counters exactly, Adam's step
    # counts and (quantized) second moments, zero first moments.
    again = tmp_path / "again"
    assert main(["pack", "--out", str(run), "--to", str(again)]) == 0
    unpack_run(again)
    trainer = Trainer(load_train_config(cfg), again, resume=True, quiet=True)
    for k, v in full["model"].items():
        assert torch.equal(v, trainer.model.state_dict()[k]), k
    assert trainer.counters.to_dict() == full["counters"]
    opt = trainer.optimizer.state_dict()["state"]
    for k, st in full["optimizer"]["state"].items():
        assert torch.equal(opt[k]["step"], st["step"])
        assert not opt[k]["exp_avg"].any()
        v0, v1 = st["exp_avg_sq"].sqrt(), opt[k]["exp_avg_sq"].sqrt()
        assert torch.allclose(v1, v0, rtol=0.07, atol=0.0)


def test_a_pack_whose_table_is_missing_rows_is_refused(tmp_path, capsys):
    cfg = tmp_path / "run.yaml"
    cfg.write_text(
        "method: lidar\nseed: 5\nppo: {objective: clip, epochs: 1, minibatch: 128}\n"
        "stages:\n  - {name: s, scenarios: [empty], iterations: 2,"
        " steps_per_iteration: 128, world: batched, batch: 4}\n"
    )
    run = tmp_path / "run"
    assert main(["train", "--config", str(cfg), "--out", str(run)]) == 0
    assert main(["pack", "--out", str(run)]) == 0
    capsys.readouterr()
    (run / "checkpoints" / "latest.pt").unlink()
    lines = (run / "metrics.csv").read_text().splitlines()
    (run / "metrics.csv").write_text("\n".join(lines[:-1]) + "\n")
    assert main(["train", "--config", str(cfg), "--out", str(run), "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "metrics.csv has 1 rows, the pack was made with 2" in err[0]
