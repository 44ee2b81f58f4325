"""``crowdsteer ros-bridge`` against a rosbridge-protocol server started here (tests/
rosbridge_stub.py: advertise, subscribe and publish over a websocket). This is a protocol-level
test: a real rosbridge needs a ROS install."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytest.importorskip("roslibpy", reason="the robot extra is not installed")
pytest.importorskip("autobahn", reason="the robot extra is not installed")

STUB = Path(__file__).with_name("rosbridge_stub.py")
TOPICS = ["--scan", "/scan", "--depth", "/camera/depth/image_raw", "--odom", "/odom"]


@pytest.fixture
def stub(tmp_path):
    """A server that feeds sensors for 2 s after the first subscription; yields (url, log)."""
    log = tmp_path / "published.jsonl"
    proc = subprocess.Popen([sys.executable, str(STUB), str(log), "2.0"], stdout=subprocess.PIPE,
                            text=True)  # fmt: skip
    try:
        line = proc.stdout.readline()
        assert line.startswith("PORT"), line
        yield f"ws://127.0.0.1:{line.split()[1]}", log
    finally:
        proc.kill()
        proc.wait()


def _bridge(url, *extra):
    return subprocess.Popen(
        [sys.executable, "-m", "crowdsteer.cli", "ros-bridge", "--url", url, *TOPICS,
         "--goal", "3,0", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip


def _published(log: Path) -> list[dict]:
    return [json.loads(x) for x in log.read_text().splitlines()] if log.is_file() else []


def test_drives_while_fed_then_the_watchdog_and_the_exit_stop_the_robot(stub):
    url, log = stub
    proc = _bridge(url, "--duration", "4")
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    msgs = _published(log)
    assert msgs and all(m["topic"] == "/cmd_vel" for m in msgs)
    fed = [m["msg"] for m in msgs if 0.3 < m["t"] < 1.9]
    after = [m["msg"] for m in msgs if m["t"] > 2.0 + 0.3 + 0.15]  # inputs older than 0.3 s
    # A few commands in each window, not the 10 Hz count: on a loaded machine the bridge may
    # tick late (7 of 16 ticks seen beside a full test run and a trainer).
    assert len(fed) >= 3 and len(after) >= 3
    assert all(0.0 < c["linear"]["x"] <= 1.0 and abs(c["angular"]["z"]) <= 0.4 for c in fed)
    assert all(c["linear"]["x"] == 0.0 and c["angular"]["z"] == 0.0 for c in after)
    assert msgs[-1]["msg"]["linear"]["x"] == 0.0
    assert "held at zero by the watchdog" in out


def test_sigterm_stops_the_robot_and_dry_run_publishes_nothing(stub, tmp_path):
    url, log = stub
    proc = _bridge(url, "--duration", "60")
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # wait until it is driving
        moving = [m for m in _published(log) if m["msg"]["linear"]["x"] > 0]
        if moving:
            break
        time.sleep(0.1)
    assert moving, "the bridge never drove"
    proc.send_signal(signal.SIGTERM)
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    last = _published(log)[-1]["msg"]
    assert last["linear"]["x"] == 0.0 and last["angular"]["z"] == 0.0
    n = len(_published(log))
    dry = _bridge(url, "--duration", "1.5", "--dry-run")
    out, err = dry.communicate(timeout=120)
    assert dry.returncode == 0, err
    assert len(_published(log)) == n  # nothing advertised or published
    assert "v=" in out and "0 commands sent" in out


def test_bad_url_is_one_line_and_exit_2(capsys):
    from crowdsteer.cli import main

    assert main(["ros-bridge", "--url", "http://x", *TOPICS, "--goal", "1,0"]) == 2
    assert "--url: expected ws://HOST:PORT" in capsys.readouterr().err
