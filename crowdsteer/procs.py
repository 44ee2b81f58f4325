"""Child processes that do not outlive their parent.

A rollout or evaluation worker whose parent is killed (SIGKILL gives the parent no chance to clean
up) would otherwise keep simulating, orphaned, until its queued work ran out — minutes of both
cores spent on results nobody reads, and files still being written into a run folder the user may
already be reusing.
"""

from __future__ import annotations

import os
import threading
import time


def exit_with_parent(parent_pid: int | None = None, poll_s: float = 0.5) -> None:
    """Call in a child process: it exits (status 1) within ``poll_s`` seconds of its parent's death.

    ``parent_pid`` is the PID the parent passed down (``os.getpid()`` there): a child that starts
    slowly (importing Drake and torch takes seconds) may already be an orphan when this runs, and
    would otherwise take its new parent for the real one. Works by watching the parent PID (a dead
    parent's children are re-parented), so it needs no signal set-up.
    """
    parent = os.getppid() if parent_pid is None else parent_pid
    if os.getppid() != parent:
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(poll_s)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()
