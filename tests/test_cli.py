"""The crowdsteer command as a user runs it."""

import json
import subprocess
import sys

import pytest

from crowdsteer.cli import main


def test_scenarios_lists_names_and_descriptions(capsys):
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert "dense-ped" in out and "replay" in out and "LPS" in out


def test_simulate_json_plot_and_html(tmp_path, capsys):
    png, html = tmp_path / "t.png", tmp_path / "t.html"
    code = main(
        ["simulate", "empty", "--seed", "1", "--json", "--plot", str(png), "--html", str(html)]
    )
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert result["outcome"] == "goal"  # go-to-goal in an empty room
    assert result["steps"] > 0 and result["time_s"] > 0 and result["path_length_m"] > 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert "<html" in html.read_text()[:2000].lower()


def test_simulate_replay_with_any_trajectory_file(tmp_path, capsys):
    f = tmp_path / "mine.txt"
    f.write_text("".join(f"{10 * k} 1 {11.0 - 0.4 * k} 5.0\n" for k in range(60)))
    assert main(["simulate", "replay", "--json", "--trajectories", str(f)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["min_pedestrian_distance_m"] is not None


@pytest.mark.parametrize(
    "args, needle",
    [
        (["simulate", "no-such-scene"], "unknown scenario"),
        (["simulate", "replay", "--trajectories", "/nonexistent.txt"], "not found"),
        (["simulate", "empty", "--controller", "teleport"], "unknown method"),
    ],
)
def test_bad_input_exits_2_with_one_message(args, needle):
    proc = subprocess.run(
        [sys.executable, "-m", "crowdsteer.cli", *args], capture_output=True, text=True, timeout=120
    )
    assert proc.returncode == 2
    assert needle in proc.stderr and "Traceback" not in proc.stderr


def test_bad_trajectory_file_exits_2(tmp_path):
    f = tmp_path / "broken.txt"
    f.write_text("0 1 2\n")
    proc = subprocess.run(
        [sys.executable, "-m", "crowdsteer.cli", "simulate", "replay", "--trajectories", str(f)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and "broken.txt:1" in proc.stderr


@pytest.mark.slow
def test_soak_dense_ped_no_failure_no_leak(capsys):
    """50,000 steps and 2,000 resets with both sensors (tens of minutes on 2 cores)."""
    assert main(["bench", "soak", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["failures"] == 0, out["first_failures"]
    assert out["resets"] >= 2000
    assert out["growth_after_warmup_pct"] < 5.0


def test_demo_runs_the_shipped_default_policy(tmp_path, capsys):
    from matplotlib.image import imread

    out = tmp_path / "demo"
    assert main(["demo", "--episodes", "2", "--seed", "4", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "episode 2/2 (seed 5):" in text and "min distance to pedestrians" in text
    for seed in (4, 5):  # one replay per episode, each named in the closing lines
        html = out / f"dense-ped-crowdsteer-cpu-seed{seed}.html"
        assert html.stat().st_size > 10_000 and str(html) in text
    png = out / "dense-ped-crowdsteer-cpu.png"
    assert str(png) in text
    assert imread(png).shape[1] == 2 * 6 * 100  # one 6-inch panel per episode at 100 dpi


def test_bad_input_exits_2_but_a_bug_keeps_its_traceback(monkeypatch, capsys):
    """Exit 2 is for InputError (a file, a flag, a name that cannot be used); any other error,
    a ValueError from a bug included, propagates (traceback, exit 1 from the interpreter)."""
    import crowdsteer.cli as cli
    from crowdsteer.errors import InputError

    assert main(["evaluate", "--methods", "nope", "--scenarios", "empty", "--out", "/tmp/x"]) == 2
    assert "unknown method 'nope'" in capsys.readouterr().err

    def buggy(_args):
        raise ValueError("an internal bug")

    monkeypatch.setattr(cli, "_cmd_scenarios", buggy)
    parser = cli.build_parser()
    monkeypatch.setattr(cli, "build_parser", lambda: parser)
    for action in parser._subparsers._group_actions[0].choices.values():
        if action.prog.endswith(" scenarios"):
            action.set_defaults(func=buggy)
    with pytest.raises(ValueError, match="an internal bug"):
        main(["scenarios"])
    assert issubclass(cli.ScenarioError, InputError)


def test_trajectory_plot_marks_the_outcome_and_where_the_walkers_stood(tmp_path):
    """The plot draws one disc per walker present at the outcome, the robot's path coloured by
    time (a colour bar) and the outcome marker."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    from crowdsteer.evaluation.episode import simulate
    from crowdsteer.evaluation.viz import plot_trajectories
    from crowdsteer.world.scenario import load_scenario

    world, res = simulate(load_scenario("narrow-ped"), 3, "dwa")
    k = int(round(res.outcome_times_s[0] / res.dt))
    present = int((res.agents[k, :, 4] > 0.5).sum())
    figs = []
    real_close = plt.close
    plt.close = lambda fig=None: figs.append(fig)  # keep the figure to inspect it
    try:
        plot_trajectories(world.static_map, [res], tmp_path / "p.png", "t")
    finally:
        plt.close = real_close
    fig = figs[0]
    ax = fig.axes[0]
    discs = [p for p in ax.patches if type(p).__name__ == "Circle"]
    assert res.outcome == "collision" and len(discs) == present > 0
    assert len(fig.axes) == 2 and fig.axes[1].get_ylabel() == "time (s)"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [f"collision at {res.outcome_times_s[0]:.1f} s",
                      "walkers: last 3 s, disc where they stood"]  # fmt: skip
    real_close(fig)
