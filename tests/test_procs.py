"""Workers die with their parent: a SIGKILLed trainer or evaluator leaves no orphan simulating."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

_PARENT = """
import sys
from crowdsteer.learn.env import EnvConfig
from crowdsteer.evaluation.evaluate import evaluate
from crowdsteer.learn.workers import ProcessPool

if __name__ == "__main__":
    pool = ProcessPool([EnvConfig("empty", depth=False)], "lidar", num_workers=1)
    print("ready", flush=True)
    # the real evaluation, with its own pool of two workers: jobs of 10 DWA episodes of ~50 s
    # of simulated time each (>= 150 s of work a job, well over the 90 s the test gives the
    # workers to exit; a worker without its parent check would finish its job first)
    evaluate(["dwa"], ["occluded-ped"], 40, 1000, sys.argv[1], workers=2, replays=False,
             progress=False)
"""


def _spawned_children(parent: int) -> list[int]:
    """PIDs of the multiprocessing workers (not the resource tracker) whose parent is ``parent``."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            ppid = int((d / "stat").read_text().rsplit(")", 1)[1].split()[1])
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode()
        except (FileNotFoundError, ProcessLookupError, IndexError, ValueError):
            continue
        if ppid == parent and "spawn_main" in cmd:
            out.append(int(d.name))
    return sorted(out)


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"


def test_workers_exit_when_their_parent_is_killed(tmp_path):
    """A training pool and the real ``evaluate`` pool (two workers) in one parent: SIGKILL the
    parent mid-evaluation and every worker exits (removing evaluate's initializer fails this)."""
    script = tmp_path / "parent.py"
    script.write_text(_PARENT)
    proc = subprocess.Popen([sys.executable, str(script), str(tmp_path / "ev")],
                            stdout=subprocess.PIPE, text=True, cwd=os.getcwd())  # fmt: skip
    children: list[int] = []
    try:
        assert proc.stdout.readline().strip() == "ready"
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline:  # the training worker and both evaluation workers
            children = _spawned_children(proc.pid)
            if len(children) >= 3:
                break
            time.sleep(0.2)
        assert len(children) == 3 and all(_alive(p) for p in children), children
        time.sleep(2)  # the evaluation workers are inside their episodes
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        # exit_with_parent polls every 0.5 s; without it a worker would finish its job first.
        # 90 s: under a job's >= 150 s of episodes, and room for a loaded machine to finish a
        # worker's start-up and schedule its parent checks (15 s failed beside two busy
        # processes, two test workers and a trainer: the workers were still starting).
        deadline = time.monotonic() + 90
        while any(_alive(p) for p in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = [(p, Path(f"/proc/{p}/stat").read_text()[:80]) for p in children if _alive(p)]
        assert not left, f"orphaned workers still running: {left} of {children}"
    finally:
        if proc.poll() is None:
            proc.kill()
        for p in children:
            if _alive(p):
                os.kill(p, signal.SIGKILL)
