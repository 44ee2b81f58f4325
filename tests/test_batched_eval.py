"""``crowdsteer evaluate --world batched``: the training world behind the evaluation command.

The go-to-goal method reads no sensor, so its episodes depend only on the robots, the crowd and
the event checks: they must end the same way at the same time in both worlds. A learned policy
reads noisy sensors (each world draws its own noise), so for it the command is checked to run and
write the same tables, not to match episode for episode.
"""

from __future__ import annotations

import csv
import json

from crowdsteer.cli import main


def _evaluate(out, world, methods="goal", scenarios="empty,narrow-ped", episodes=3):
    return main(["evaluate", "--methods", methods, "--scenarios", scenarios, "--episodes",
                 str(episodes), "--workers", "1", "--seed", "11", "--out", str(out),
                 "--world", world])  # fmt: skip


def _rows(out):
    with (out / "results.csv").open() as f:
        return {(r["scenario"], r["episode"], r["robot"]): r for r in csv.DictReader(f)}


def test_sensorless_episodes_end_alike_in_both_worlds(tmp_path):
    assert _evaluate(tmp_path / "drake", "drake") == 0
    assert _evaluate(tmp_path / "batched", "batched") == 0
    dia, bat = _rows(tmp_path / "drake"), _rows(tmp_path / "batched")
    assert set(dia) == set(bat) and len(dia) == 6
    for k, r in dia.items():
        assert bat[k]["outcome"] == r["outcome"], k
        assert float(bat[k]["time_s"]) == float(r["time_s"]), k
        assert abs(float(bat[k]["path_length_m"]) - float(r["path_length_m"])) < 1e-3, k
    # The comparison covers a walker collision as well as goals (these seeds' episodes).
    assert {r["outcome"] for k, r in dia.items() if k[0] == "narrow-ped"} >= {"collision"}
    assert {r["outcome"] for k, r in dia.items() if k[0] == "empty"} == {"goal"}
    assert not (tmp_path / "batched" / "replays").exists()  # replays are the Diagram's


def test_a_shipped_policy_runs_in_the_batched_world(tmp_path):
    out = tmp_path / "policy"
    assert _evaluate(out, "batched", methods="crowdsteer-cpu", scenarios="empty", episodes=2) == 0
    rows = _rows(out)
    assert len(rows) == 2
    assert {r["outcome"] for r in rows.values()} <= {"goal", "collision", "timeout", "stuck"}
    summary = json.loads((out / "summary.json").read_text())
    assert summary["crowdsteer-cpu"]["empty"]["success_rate"]["n"] == 2


def test_mcap_is_refused_in_the_batched_world(tmp_path, capsys):
    out = tmp_path / "out"
    argv = ["evaluate", "--methods", "goal", "--scenarios", "empty", "--episodes", "1",
            "--world", "batched", "--mcap", str(tmp_path / "mcap"), "--out", str(out)]  # fmt: skip
    assert main(argv) == 2
    assert "--mcap needs --world drake" in capsys.readouterr().err
    assert not out.exists()
