"""Where rollout workers run: in this process, in local processes, or as Ray actors.

Every pool has ``run(state_dict, tasks) -> results`` and ``close()``. The process and Ray pools
detect a worker that dies or exceeds ``timeout_s``, replace it, rerun its task (tasks are
deterministic, so the rerun gives the same samples) and count the event in ``restarts``.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import signal
import time
import warnings
from typing import Any

from crowdsteer.errors import InputError
from crowdsteer.learn.env import EnvConfig
from crowdsteer.learn.rollout import RolloutWorker, WorkerTask
from crowdsteer.procs import exit_with_parent

MAX_RETRIES = 3


class WorkerFailure(RuntimeError):
    pass


def run_with_retries(num_tasks: int, num_workers: int, run_chunk) -> list[dict]:
    """Tasks go out round-robin, at most one in flight per worker; ``run_chunk(task_indices)``
    returns the results it got. Missing ones (a worker died or hung) are rerun."""
    results: list = [None] * num_tasks
    pending = list(range(num_tasks))
    for _attempt in range(MAX_RETRIES + 1):
        for start in range(0, len(pending), num_workers):
            for ti, res in run_chunk(pending[start : start + num_workers]).items():
                results[ti] = res
        pending = [i for i, r in enumerate(results) if r is None]
        if not pending:
            return results
    raise WorkerFailure(f"tasks {pending} failed {MAX_RETRIES + 1} times")


class SerialPool:
    """One worker in this process (tests, debugging, ``--workers 0``)."""

    def __init__(self, env_cfgs: list[EnvConfig], method: str, num_workers: int = 1, **_: Any):
        self.worker = RolloutWorker(env_cfgs, method, torch_threads=1)
        self.num_workers = max(1, num_workers)
        self.restarts = 0

    def run(self, state_dict: dict, tasks: list[WorkerTask]) -> list[dict]:
        return [self.worker.collect(state_dict, t) for t in tasks]

    def close(self) -> None:
        pass


def _worker_main(conn, parent_pid, env_cfgs, method) -> None:
    exit_with_parent(parent_pid)
    worker = RolloutWorker(env_cfgs, method, torch_threads=1)
    conn.send(("ready", None))
    while True:
        msg = conn.recv()
        if msg is None:
            return
        state_dict, task = msg
        conn.send(("ok", worker.collect(state_dict, task)))


class ProcessPool:
    """``num_workers`` local processes (spawned: each builds its own diagram and VTK engine)."""

    def __init__(
        self,
        env_cfgs: list[EnvConfig],
        method: str,
        num_workers: int = 2,
        timeout_s: float = 900.0,
        start_timeout_s: float = 300.0,
        **_: Any,
    ):
        self._ctx = mp.get_context("spawn")
        self._args = (env_cfgs, method)
        self.num_workers = num_workers
        self.timeout_s = timeout_s  # per task: a worker silent for longer counts as hung
        self.start_timeout_s = start_timeout_s
        self.restarts = 0
        self._procs: list = [None] * num_workers
        self._conns: list = [None] * num_workers
        for w in range(num_workers):
            self._start(w)
        for w in range(num_workers):
            self._wait_ready(w)

    def _start(self, w: int) -> None:
        parent, child = self._ctx.Pipe()
        p = self._ctx.Process(
            target=_worker_main, args=(child, os.getpid(), *self._args), daemon=True
        )
        p.start()
        child.close()
        self._procs[w], self._conns[w] = p, parent

    def _wait_ready(self, w: int) -> None:
        if not self._conns[w].poll(self.start_timeout_s):
            self._procs[w].kill()
            raise WorkerFailure(
                f"rollout worker {w} did not start within {self.start_timeout_s:g} s"
            )
        try:
            self._conns[w].recv()
        except EOFError as exc:
            raise WorkerFailure(f"rollout worker {w} died while starting") from exc

    def _replace(self, w: int, why: str) -> None:
        self.restarts += 1
        warnings.warn(f"rollout worker {w} {why}; replacing it", RuntimeWarning, stacklevel=3)
        p = self._procs[w]
        if p is not None and p.is_alive():
            p.kill()
        if p is not None:
            p.join(5)
        self._start(w)
        self._wait_ready(w)

    def _receive(self, w: int, deadline: float):
        conn, p = self._conns[w], self._procs[w]
        while time.monotonic() < deadline:
            if conn.poll(0.2):
                try:
                    return conn.recv()[1]
                except (EOFError, OSError):
                    return None
            if not p.is_alive():
                return None
        return None

    def run(self, state_dict: dict, tasks: list[WorkerTask]) -> list[dict]:
        def run_chunk(chunk: list[int]) -> dict[int, dict]:
            for w, ti in enumerate(chunk):
                try:
                    self._conns[w].send((state_dict, tasks[ti]))
                except (BrokenPipeError, OSError):
                    pass  # detected as a dead worker below
            deadline = time.monotonic() + self.timeout_s
            done = {}
            for w, ti in enumerate(chunk):
                res = self._receive(w, deadline)
                if res is None:
                    self._replace(w, "hung" if self._procs[w].is_alive() else "died")
                else:
                    done[ti] = res
            return done

        return run_with_retries(len(tasks), self.num_workers, run_chunk)

    def kill_worker(self, w: int) -> None:
        """Fault injection for tests: kill worker ``w`` abruptly."""
        self._procs[w].kill()
        self._procs[w].join(5)

    def hang_worker(self, w: int) -> None:
        """Fault injection for tests: freeze worker ``w`` (SIGSTOP): alive, but never answers."""
        os.kill(self._procs[w].pid, signal.SIGSTOP)

    def close(self) -> None:
        for w, conn in enumerate(self._conns):
            try:
                conn.send(None)
            except (BrokenPipeError, OSError):
                pass
            p = self._procs[w]
            p.join(5)
            if p.is_alive():
                p.kill()


class RayPool:
    """The same workers as Ray actors on an existing cluster (``address``) or a local one."""

    def __init__(
        self,
        env_cfgs: list[EnvConfig],
        method: str,
        num_workers: int = 2,
        timeout_s: float = 900.0,
        address: str | None = None,
        start_timeout_s: float = 300.0,
        **_: Any,
    ):
        try:
            import ray
        except ImportError as exc:
            raise WorkerFailure("--backend ray needs Ray: pip install 'ray>=2.9'") from exc
        self._ray = ray
        if not ray.is_initialized():
            # Dashboard off; a local cluster binds to localhost only.
            kwargs = {"include_dashboard": False, "log_to_driver": False}
            if address:
                ray.init(address=address, **kwargs)
            else:
                ray.init(num_cpus=max(num_workers, 1), _node_ip_address="127.0.0.1", **kwargs)
        self._actor_cls = ray.remote(num_cpus=1)(RolloutWorker)
        self._args = (env_cfgs, method)
        self.num_workers = num_workers
        self.timeout_s = timeout_s
        self.restarts = 0
        self.start_timeout_s = start_timeout_s
        self.actors = [self._actor_cls.remote(*self._args) for _ in range(num_workers)]
        for w in range(num_workers):
            self._wait_ready(w)

    def _wait_ready(self, w: int) -> None:
        """Block until actor ``w`` is built, so that the task timeout covers only the work."""
        ray = self._ray
        try:
            ray.get(self.actors[w].__ray_call__.remote(_noop), timeout=self.start_timeout_s)
        except (ray.exceptions.RayActorError, ray.exceptions.GetTimeoutError) as exc:
            raise WorkerFailure(f"ray rollout worker {w} did not start: {exc}") from exc

    def run(self, state_dict: dict, tasks: list[WorkerTask]) -> list[dict]:
        ray = self._ray
        ref = ray.put(state_dict)

        def run_chunk(chunk: list[int]) -> dict[int, dict]:
            futures = [self.actors[w].collect.remote(ref, tasks[ti]) for w, ti in enumerate(chunk)]
            done = {}
            for w, (ti, fut) in enumerate(zip(chunk, futures, strict=True)):
                try:
                    done[ti] = ray.get(fut, timeout=self.timeout_s)
                except (ray.exceptions.RayActorError, ray.exceptions.GetTimeoutError) as exc:
                    self.restarts += 1
                    warnings.warn(
                        f"ray rollout worker {w} failed ({type(exc).__name__}); replacing it",
                        RuntimeWarning,
                        stacklevel=2,
                    )
                    ray.kill(self.actors[w])
                    self.actors[w] = self._actor_cls.remote(*self._args)
                    self._wait_ready(w)
            return done

        return run_with_retries(len(tasks), self.num_workers, run_chunk)

    def kill_worker(self, w: int) -> None:
        self._ray.kill(self.actors[w])

    def hang_worker(self, w: int) -> None:
        """Fault injection for tests: freeze actor ``w``'s process (SIGSTOP)."""
        pid = self._ray.get(self.actors[w].__ray_call__.remote(lambda _self: os.getpid()))
        os.kill(pid, signal.SIGSTOP)

    def close(self) -> None:
        for a in self.actors:
            self._ray.kill(a)


def _noop(_actor) -> int:
    return 0


def make_pool(backend: str, env_cfgs: list[EnvConfig], method: str, num_workers: int, **kw):
    if backend == "local":
        if num_workers <= 0:
            return SerialPool(env_cfgs, method, 1)
        return ProcessPool(env_cfgs, method, num_workers, **kw)
    if backend == "serial":
        return SerialPool(env_cfgs, method, num_workers)
    if backend == "ray":
        return RayPool(env_cfgs, method, max(1, num_workers), **kw)
    raise InputError(f"unknown backend '{backend}'; available: local, serial, ray")
