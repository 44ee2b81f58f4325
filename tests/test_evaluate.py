"""crowdsteer evaluate: outputs, determinism, resume, bad input."""

from __future__ import annotations

import json

import pytest

from crowdsteer.cli import main


def _run(out, *extra):
    args = ["evaluate", "--methods", "goal,dwa", "--scenarios", "empty,narrow-ped",
            "--episodes", "2", "--workers", "1", "--seed", "5", "--out", str(out)]  # fmt: skip
    return main([*args, *extra])


def test_outputs_determinism_and_resume(tmp_path):
    assert _run(tmp_path / "a") == 0
    a = tmp_path / "a"
    for f in ("results.csv", "summary.json", "table1.md", "plots/empty.png", "plots/narrow-ped.png",
              "replays/dwa__narrow-ped.html", "replays/goal__empty.html"):  # fmt: skip
        assert (a / f).is_file(), f
    summary = json.loads((a / "summary.json").read_text())
    cell = summary["dwa"]["empty"]["success_rate"]
    assert cell["n"] == 2 and 0.0 <= cell["ci95"][0] <= cell["mean"] <= cell["ci95"][1] <= 1.0
    assert {"collision_rate", "timeout_rate", "path_length_m", "time_s", "avg_velocity_m_s",
            "oscillations", "spl", "min_ped_distance_m", "freezing_time_s"} <= set(
        summary["goal"]["narrow-ped"])  # fmt: skip
    assert "narrow-ped" in (a / "table1.md").read_text()
    # Same seeds: identical summary in a fresh folder, without replays.
    assert _run(tmp_path / "b", "--no-replays") == 0
    assert (tmp_path / "b" / "summary.json").read_text() == (a / "summary.json").read_text()
    # Interrupted run: drop two episode results, resume, same summary.
    eps = sorted((tmp_path / "b" / "episodes").glob("*.json"))
    for f in eps[:2]:
        f.unlink()
    (tmp_path / "b" / "summary.json").unlink()
    assert _run(tmp_path / "b", "--no-replays", "--resume") == 0
    assert (tmp_path / "b" / "summary.json").read_text() == (a / "summary.json").read_text()


@pytest.mark.parametrize(
    "args, message",
    [
        (["--methods", "nope"], "unknown method"),
        (["--scenarios", "atlantis"], "unknown scenario"),
        (["--episodes", "0"], "--episodes"),
        (["--methods", "policy:/does/not/exist.pt"], "no such checkpoint"),
        (["--methods", "lidar", "--checkpoint", "lidar=/nowhere.pt"], "no such checkpoint"),
        (["--methods", "crowdsteer"], "crowdsteer"),  # no shipped paper-sized checkpoint
    ],
)
def test_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "out"
    base = ["evaluate", "--methods", "goal", "--scenarios", "empty", "--episodes", "1",
            "--out", str(out)]  # fmt: skip
    # Later options override earlier ones in argparse.
    assert main(base + args) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_architecture_mismatch_is_one_clear_error(tmp_path, capsys):
    from crowdsteer.checkpoint import save_checkpoint
    from crowdsteer.networks import make_network

    ck = tmp_path / "lidar.pt"
    save_checkpoint(ck, {"method": "lidar", "model": make_network("lidar").state_dict()})
    out = tmp_path / "out"
    rc = main(["evaluate", "--methods", "depth", "--checkpoint", f"depth={ck}",
               "--scenarios", "empty", "--episodes", "1", "--out", str(out)])  # fmt: skip
    assert rc == 2 and "holds a 'lidar' network" in capsys.readouterr().err
    assert not out.exists()


def test_oscillation_ablation_writes_table2(tmp_path):
    out = tmp_path / "t2"
    args = ["evaluate", "--ablation", "oscillation", "--methods", "goal,dwa", "--scenarios",
            "empty", "--episodes", "1", "--workers", "1", "--no-replays"]  # fmt: skip
    rc = main([*args, "--out", str(out)])
    assert rc == 0
    text = (out / "table2.md").read_text()
    assert "| empty |" in text and "9.8 / 2.0" in text  # ours beside the paper's
