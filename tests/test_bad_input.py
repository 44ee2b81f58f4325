"""Bad input to every command ends in one line on stderr and exit 2, never a traceback.

The numeric cases are generated from the parser itself: every numeric option of every command
gets a value that is not a number and one below its range, so a new option or command joins the
table by being declared. The file cases give each command a corrupt file of each kind it reads.
"""

from __future__ import annotations

import argparse

import pytest

from crowdsteer import cli

# The smallest valid command line of each command (its required arguments), to which one bad
# value is added; a command missing here fails test_every_command_is_in_the_table.
BASE = {
    "scenarios": [],
    "simulate": ["empty"],
    "train": ["--config", "smoke", "--out", "{tmp}/run"],
    "pack": ["--out", "{tmp}/run"],
    "demo": [],
    "evaluate": ["--out", "{tmp}/eval"],
    "export": ["--onnx", "{tmp}/p.onnx"],
    "drive-log": ["{tmp}/log.mcap", "--odom", "/odom", "--out", "{tmp}/drive"],
    "ros-bridge": ["--url", "ws://localhost:1", "--odom", "/odom"],
    "diagram": ["empty", "--out", "{tmp}/d.svg"],
    "bench": ["sim"],
}


def _commands() -> dict[str, argparse.ArgumentParser]:
    parser = cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


def _numeric_cases() -> list[tuple[str, str, str]]:
    cases = []
    for name, sub in _commands().items():
        for action in sub._actions:
            kind = getattr(action.type, "__name__", "")
            if not action.option_strings or not kind.startswith(("integer", "number")):
                continue
            flag = action.option_strings[-1]
            low = kind.split()[-1]
            below = str(int(low) - 1) if kind.startswith("integer") else low
            cases += [(name, flag, "abc"), (name, flag, below)]
    return cases


def _fill(arg: str, files: dict[str, str]) -> str:
    for k, v in files.items():
        arg = arg.replace("{" + k + "}", v)
    return arg


def _run(argv: list[str], capsys) -> tuple[int, list[str]]:
    try:
        code = cli.main(argv)
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err.strip().splitlines()
    return code, err


def _one_line_exit_2(argv: list[str], capsys) -> str:
    code, err = _run(argv, capsys)
    assert code == 2, (argv, code, err)
    assert len(err) == 1 and "Traceback" not in err[0], (argv, err)
    return err[0]


def test_every_command_is_in_the_table():
    assert set(_commands()) == set(BASE)


def test_every_numeric_option_is_range_checked():
    raw = [(n, a.option_strings) for n, sub in _commands().items() for a in sub._actions
           if a.type in (int, float)]  # fmt: skip
    assert not raw, f"numeric options parsed without a range: {raw}"
    assert len(_numeric_cases()) >= 40


@pytest.mark.parametrize("command, flag, value", _numeric_cases())
def test_a_malformed_number_is_one_line_and_exit_2(tmp_path, capsys, command, flag, value):
    argv = [command, *(_fill(a, {"tmp": str(tmp_path)}) for a in BASE[command]), flag, value]
    line = _one_line_exit_2(argv, capsys)
    assert flag in line and repr(value) in line


def _corrupt_files(tmp) -> dict[str, str]:
    files = {
        "yaml": "name: t\n  bad: [\n",
        "text.pt": "hello\n",
        "onnx": "not a protobuf\n",
        "traj.txt": "0 1 2\n",
        "log.mcap": "not a log\n",
    }
    out = {}
    for k, text in files.items():
        p = tmp / f"bad-{k}"
        p.write_text(text)
        out[k] = str(p)
    world = tmp / "neg.sdf"
    world.write_text(
        '<?xml version="1.0"?><sdf version="1.9"><model name="m"><static>true</static>'
        '<link name="l"><collision name="c"><geometry><box><size>1 -2 1</size></box>'
        "</geometry></collision></link></model></sdf>"
    )
    (tmp / "trunc.sdf").write_text('<?xml version="1.0"?><sdf version="1.9"><model name="m">')
    for name, sdf in (("neg", "neg.sdf"), ("trunc", "trunc.sdf")):
        (tmp / f"{name}.yaml").write_text(
            f"name: t\ndescription: t\nworld: {sdf}\nrobots:\n"
            "  - {profile: turtlebot2, start: {x: 0, y: 0}, goal: {x: 3, y: 0}}\n"
        )
        out[f"{name}-world"] = str(tmp / f"{name}.yaml")
    run = tmp / "packrun" / "checkpoints"
    run.mkdir(parents=True)
    (run / "latest.pt").write_text("hello\n")
    out["run"] = str(tmp / "packrun")
    return out


FILE_CASES = [
    (["simulate", "{yaml}"], "not valid YAML"),
    (["simulate", "{neg-world}"], "<box><size>: must be 3 positive numbers, got '1 -2 1'"),
    (["simulate", "{trunc-world}"], "not well-formed XML"),
    (["simulate", "empty", "--controller", "policy:{text.pt}"], "not a torch checkpoint"),
    (["simulate", "empty", "--controller", "policy:{onnx}"], "not a torch checkpoint"),
    (["simulate", "replay", "--trajectories", "{traj.txt}"], "expected 4 fields"),
    (["train", "--config", "{yaml}", "--out", "{tmp}/r"], "not valid YAML"),
    (["pack", "--out", "{run}"], "not a torch checkpoint"),
    (["demo", "--checkpoint", "{text.pt}"], "not a torch checkpoint"),
    (
        [
            "evaluate",
            "--methods",
            "crowdsteer-cpu",
            "--checkpoint",
            "crowdsteer-cpu={text.pt}",
            "--scenarios",
            "empty",
            "--out",
            "{tmp}/e",
        ],
        "not a torch checkpoint",
    ),  # fmt: skip
    (["evaluate", "--scenarios", "{yaml}", "--methods", "dwa", "--out", "{tmp}/e"], "YAML"),
    (
        [
            "evaluate",
            "--methods",
            "dwa",
            "--scenarios",
            "replay",
            "--trajectories",
            "{traj.txt}",
            "--out",
            "{tmp}/e",
        ],
        "expected 4 fields",
    ),  # fmt: skip
    (["export", "--checkpoint", "{text.pt}", "--onnx", "{tmp}/p.onnx"], "not a torch checkpoint"),
    (
        ["drive-log", "{log.mcap}", "--odom", "/odom", "--scan", "/scan", "--out", "{tmp}/d"],
        "cannot read",
    ),  # fmt: skip
    (["diagram", "empty", "--out", "{tmp}/d.svg", "--checkpoint", "{text.pt}"], "not a torch"),
    (["diagram", "empty", "--out", "{tmp}/d.jpg"], "must end in .svg, .png, .dot"),
    (["bench", "policy", "--onnx", "{onnx}", "--calls", "1"], "not a readable ONNX model"),
    (["bench", "parity", "--scenarios", "{neg-world}"], "must be 3 positive numbers"),
    (["simulate", "dense-pedd"], "did you mean 'dense-ped'?"),
    (["evaluate", "--methods", "dwa,,", "--out", "{tmp}/e"], "empty name"),
    (
        ["evaluate", "--methods", "dwa", "--checkpoint", "dwa={text.pt}", "--out", "{tmp}/e"],
        "takes no checkpoint",
    ),  # fmt: skip
    (
        ["evaluate", "--methods", "dwa", "--checkpoint", "lidar=x.pt", "--out", "{tmp}/e"],
        "not one of --methods",
    ),  # fmt: skip
]


@pytest.mark.parametrize("argv, needle", FILE_CASES, ids=[" ".join(a[:2]) for a, _ in FILE_CASES])
def test_a_corrupt_file_or_name_is_one_line_and_exit_2(tmp_path, capsys, argv, needle):
    files = _corrupt_files(tmp_path) | {"tmp": str(tmp_path)}
    line = _one_line_exit_2([_fill(a, files) for a in argv], capsys)
    assert needle in line, line
