"""crowdsteer evaluate: outputs, determinism, resume, bad input."""

from __future__ import annotations

import csv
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
        (["--methods", "crowdsteer"], "no checkpoint for method"),  # no paper-sized checkpoint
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
    from crowdsteer.learn.checkpoint import save_checkpoint
    from crowdsteer.learn.networks import make_network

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


def test_teacher_runs_as_a_labelled_reference(tmp_path):
    out = tmp_path / "t"
    args = ["evaluate", "--methods", "teacher", "--scenarios", "empty", "--episodes", "1",
            "--out", str(out), "--no-replays"]  # fmt: skip
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["teacher"]["empty"]["success_rate"]["mean"] == 1.0
    assert (
        "privileged reference (knows every walker's future), not a method"
        in (out / "table1.md").read_text()
    )


def test_teacher_refuses_a_recorded_crowd_with_one_line(tmp_path, capsys):
    out = tmp_path / "r"
    args = ["evaluate", "--methods", "dwa,teacher", "--scenarios", "replay", "--episodes", "1",
            "--out", str(out)]  # fmt: skip
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "recorded_crowd" in err[0] and "teacher" in err[0]
    assert not out.exists()


def test_an_error_in_a_worker_reaches_the_command_instead_of_hanging(tmp_path):
    # Every episode fails to place its crowd (20 walkers 1.5 m apart in a 2 m box): the
    # ScenarioError raised inside a pool worker must unpickle in the parent and end the run
    # with exit 2; before errors were picklable, the pool waited forever.
    import subprocess
    import sys

    scene = tmp_path / "crowded.yaml"
    scene.write_text(
        "name: crowded\ndescription: no room\nworld: worlds/open.sdf\n"
        "robots:\n  - {profile: turtlebot2, start: {x: 0, y: 0}, goal: {x: 3, y: 0}}\n"
        "pedestrians:\n  - {count: 20, spawn: {x: [4, 6], y: [0, 1]}, route: [[0, 5]],"
        " spawn_spacing_m: 1.5}\n"
    )
    cmd = [sys.executable, "-m", "crowdsteer.cli", "evaluate", "--methods", "goal",
           "--scenarios", str(scene), "--episodes", "4", "--workers", "2",
           "--out", str(tmp_path / "o"), "--no-replays"]  # fmt: skip
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 2, res.stderr[-2000:]
    assert "no free position" in res.stderr


def test_dwa_crosses_empty_every_time_through_two_workers(tmp_path):
    """The multiprocessing pool with chunks of two episodes per job (each job's world is reused
    across its seeds): DWA in an empty room reaches the goal in every episode."""
    out = tmp_path / "dwa"
    args = ["evaluate", "--methods", "dwa", "--scenarios", "empty", "--episodes", "8",
            "--workers", "2", "--seed", "11", "--no-replays", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())["dwa"]["empty"]
    assert summary["success_rate"]["n"] == 8 and summary["success_rate"]["mean"] == 1.0
    rows = list(csv.DictReader(open(out / "results.csv")))
    assert sorted(int(r["seed"]) for r in rows) == list(range(11, 19))


def test_a_shipped_checkpoint_reproduces_its_committed_table1_row(tmp_path):
    """models/crowdsteer-cpu.pt on Narrow-Static episode 0 (seed 1000) gives the row committed in
    the Table 1 run it shipped on (results/table1-100m-it2480/, 2026-12-25; README): same outcome
    and time, path length within 1% (closed-loop episodes repeat exactly on one machine; the
    tolerance absorbs floating-point differences between CPUs, not a changed policy, sensor or
    world)."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    committed = root / "results" / "table1-100m-it2480" / "results.csv"
    ref = next(r for r in csv.DictReader(open(committed))
               if r["method"] == "crowdsteer-cpu" and r["scenario"] == "narrow-static"
               and r["episode"] == "0")  # fmt: skip
    out = tmp_path / "t1"
    args = ["evaluate", "--methods", "crowdsteer-cpu", "--scenarios", "narrow-static",
            "--episodes", "1", "--workers", "1", "--seed", "1000", "--no-replays",
            "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    got = next(csv.DictReader(open(out / "results.csv")))
    assert got["outcome"] == ref["outcome"] == "goal"
    assert float(got["time_s"]) == pytest.approx(float(ref["time_s"]), abs=0.05)
    assert float(got["path_length_m"]) == pytest.approx(float(ref["path_length_m"]), rel=0.01)


def test_outputs_are_keyed_by_scenario_name_and_stay_inside_the_folder(tmp_path, capsys):
    """A scenario given as a path (with '..' in it) is keyed by its name: episode files, plots
    and the summary live inside DIR; two scenarios of one name in a run are refused."""
    from crowdsteer.paths import scenarios_dir

    deep = tmp_path / "a" / "b"
    deep.mkdir(parents=True)
    text = (scenarios_dir() / "empty.yaml").read_text().replace("name: empty", "name: my-room")
    (tmp_path / "mine.yaml").write_text(text)
    twisted = deep / ".." / ".." / "mine.yaml"
    out = tmp_path / "out"
    args = ["evaluate", "--methods", "goal", "--scenarios", str(twisted), "--episodes", "1",
            "--workers", "1", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["goal"]) == ["my-room"]
    files = [p.relative_to(out) for p in out.rglob("*") if p.is_file()]
    assert all(".." not in p.parts for p in files)
    assert (out / "episodes" / "goal__my-room__0.json").is_file()
    assert (out / "plots" / "my-room.png").is_file()
    assert not any(p.is_file() for p in tmp_path.glob("*.json"))  # nothing written outside
    capsys.readouterr()
    dup = ["evaluate", "--methods", "goal", "--scenarios", f"{twisted},{tmp_path / 'mine.yaml'}",
           "--episodes", "1", "--out", str(tmp_path / "dup")]  # fmt: skip
    assert main(dup) == 2
    assert "also named 'my-room'" in capsys.readouterr().err
    assert not (tmp_path / "dup").exists()


def test_scene_categories_and_their_pooled_summary():
    from crowdsteer.evaluation.evaluate import (
        OVERALL,
        categories_table,
        category_summary,
        scene_category,
    )

    assert scene_category("val-narrow-2") == "val-narrow"
    assert scene_category("narrow-ped") == "narrow-ped" and scene_category("circle") == "circle"
    assert scene_category("tight-0003") == "tight"

    def row(scene, outcome):
        return {"method": "dwa", "scenario": scene, "success": float(outcome == "goal"),
                "collision": float(outcome == "collision"), "timeout": 0.0}  # fmt: skip

    rows = [row("val-a-0", "goal"), row("val-a-1", "collision"), row("val-a-1", "goal"),
            row("empty", "goal")]  # fmt: skip
    by = category_summary(rows, ["dwa"], ["val-a-0", "val-a-1", "empty"])
    assert by["dwa"]["val-a"]["success_rate"]["mean"] == pytest.approx(2 / 3, abs=1e-4)
    assert by["dwa"]["val-a"]["success_rate"]["n"] == 3
    assert by["dwa"][OVERALL]["success_rate"]["mean"] == 0.75
    assert by["dwa"][OVERALL]["success_rate"]["n"] == 4
    table = categories_table(by, ["dwa"])
    assert "| dwa | 1.00" in table and "0.75 [" in table and "(4) |" in table
