"""Workers die with their parent: a SIGKILLed trainer or evaluator leaves no orphan simulating."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

_PARENT = """
import multiprocessing as mp, os, sys, time
from crowdsteer.env import EnvConfig
from crowdsteer.procs import exit_with_parent
from crowdsteer.workers import ProcessPool

if __name__ == "__main__":
    pool = ProcessPool([EnvConfig("empty", depth=False)], "lidar", num_workers=1)
    ev = mp.get_context("spawn").Pool(1, initializer=exit_with_parent,
                                     initargs=(os.getpid(),))  # as crowdsteer evaluate
    busy = ev.apply_async(time.sleep, (120,))
    print(pool._procs[0].pid, flush=True)
    time.sleep(2)  # let the evaluation worker pick up its long job
    print(" ".join(str(p.pid) for p in ev._pool), flush=True)
    time.sleep(600)
"""


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError):
        return False
    return state != "Z"


def test_workers_exit_when_their_parent_is_killed(tmp_path):
    script = tmp_path / "parent.py"
    script.write_text(_PARENT)
    proc = subprocess.Popen(
        [sys.executable, str(script)], stdout=subprocess.PIPE, text=True, cwd=os.getcwd()
    )
    try:
        children = [int(proc.stdout.readline()), *map(int, proc.stdout.readline().split())]
        assert len(children) == 2 and all(_alive(p) for p in children)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + 20
        while any(_alive(p) for p in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = [(p, Path(f"/proc/{p}/stat").read_text()[:80]) for p in children if _alive(p)]
        assert not left, f"orphaned workers still running: {left} of {children}"
    finally:
        if proc.poll() is None:
            proc.kill()
        for p in children if "children" in locals() else []:
            if _alive(p):
                os.kill(p, signal.SIGKILL)
