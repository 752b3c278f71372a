"""Running a campaign's tasks: each in a fresh, limited process, on local cores or on Ray.

`run_task` is the whole of one run, wherever it happens: the worker process
(`teamsynth.campaign.worker`) under the task's CPU-time, wall-time and memory limits, and a
plain record back, its outcome what the worker said or why it said nothing (a limit, a
crash). A failing run is a record like any other, never an exception. An engine only
decides where `run_task` is called: `LocalEngine` on a thread per job (each waits on its
own child process), `RayEngine` as Ray tasks on a cluster's nodes. Either way the records
are the same, since each comes from its own deterministic process.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from typing import Any, Protocol

from teamsynth.campaign.child import run_child
from teamsynth.campaign.forkserver import ForkServer
from teamsynth.campaign.tasks import Task
from teamsynth.errors import TeamsynthError

#: outcomes that are a failure of the run itself rather than an answer about the scenario
FAILED = ("timeout", "memory limit", "error", "crashed")


def run_task(task: Task, server: ForkServer | None = None) -> dict[str, Any]:
    """Run `task` in a fork of `server`, else in a fresh interpreter; its record (the
    task's own fields included)."""
    limits = task.limits
    if server is not None:
        child = server.run(task)
    else:
        cmd = [sys.executable, "-m", "teamsynth.campaign.worker", task.to_json()]
        env = {**os.environ, "PYTHONHASHSEED": "0"}
        child = run_child(cmd, limits.wall_s, env=env, cpu_limit_s=limits.cpu_s)
    record: dict[str, Any] = {}
    if child.killed:
        record = {"outcome": "timeout", "reason": f"wall time limit of {limits.wall_s:g} s"}
    elif child.out_of_cpu and child.cpu_s >= limits.cpu_s - 0.5:  # not another SIGKILL
        record = {"outcome": "timeout", "reason": f"CPU time limit of {limits.cpu_s:g} s"}
    else:
        try:
            record = json.loads(child.stdout.strip().splitlines()[-1])
        except (IndexError, json.JSONDecodeError):
            record = {"outcome": "crashed", "reason": child.tail()}
    record.setdefault("success", False)
    record.update(
        run_id=task.run_id,
        campaign=task.campaign,
        repetition=task.repetition,
        wall_s=child.wall_s,
        cpu_s=child.cpu_s,
        maxrss_mib=child.maxrss_mib,
        **{f"set_{k}": v for k, v in task.settings.items()},
    )
    if "family" in task.scenario:
        record.update({f"gen_{k}": v for k, v in task.scenario["family"].items()})
    else:
        record["file"] = task.scenario["file"]
    return record


class Engine(Protocol):
    """Where runs happen; `records` yields one record per task, as each run ends."""

    name: str

    def records(self, tasks: Iterable[Task]) -> Iterator[dict[str, Any]]: ...


class LocalEngine:
    """`jobs` runs at a time on this machine, each forked from a fork server of its job's
    (`fork`) or in a fresh interpreter (`fork` False)."""

    name = "local"

    def __init__(self, jobs: int, fork: bool = True):
        self.jobs = jobs
        self.fork = fork

    def records(self, tasks: Iterable[Task]) -> Iterator[dict[str, Any]]:
        todo = iter(tasks)
        idle = [ForkServer() if self.fork else None for _ in range(self.jobs)]
        servers = list(idle)

        def run(task: Task) -> dict[str, Any]:
            server = idle.pop()  # one job per server; list.pop is atomic
            try:
                return run_task(task, server)
            finally:
                idle.append(server)

        try:
            with ThreadPoolExecutor(max_workers=self.jobs) as pool:
                yield from self._as_they_end(pool, todo, run)
        finally:  # the servers end once their last fork has been reported
            for server in servers:
                if server is not None:
                    server.close()

    def _as_they_end(
        self,
        pool: ThreadPoolExecutor,
        todo: Iterator[Task],
        run: Callable[[Task], dict[str, Any]],
    ) -> Iterator[dict[str, Any]]:
        """At most `jobs` runs at once, a new one started as each ends."""
        running: set[Future[dict[str, Any]]] = set()
        try:
            while True:
                for task in todo:
                    running.add(pool.submit(run, task))
                    if len(running) >= self.jobs:
                        break
                if not running:
                    return
                finished, running = wait(running, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield future.result()
        finally:  # interrupted: start nothing more; the running children end with it
            for future in running:
                future.cancel()


class RayEngine:
    """Runs as Ray tasks: on a local cluster of `jobs` CPUs started here, or on the cluster
    at `address` (each node needs teamsynth installed, as the driver has it)."""

    name = "ray"

    def __init__(self, jobs: int, address: str | None = None, fork: bool = True):
        self.jobs = jobs
        self.address = address
        self.fork = fork
        _import_ray()  # missing, it is one error line before any work

    def records(self, tasks: Iterable[Task]) -> Iterator[dict[str, Any]]:
        ray = _import_ray()
        started = not ray.is_initialized()
        if started:
            os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # never phone home
            quiet = {"log_to_driver": False, "logging_level": "ERROR"}  # progress is ours
            if self.address:
                ray.init(address=self.address, **quiet)
            else:
                ray.init(num_cpus=self.jobs, include_dashboard=False, **quiet)
        try:
            remote = ray.remote(num_cpus=1, max_retries=0)(
                run_in_fork_server if self.fork else run_task
            )
            pending = [remote.remote(task) for task in tasks]
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                for ref in done:
                    yield ray.get(ref)
        finally:
            if started:
                ray.shutdown()


#: a Ray worker process's fork server (a Ray worker runs one task at a time)
_SERVER: ForkServer | None = None


def run_in_fork_server(task: Task) -> dict[str, Any]:
    """`run_task` in a fork of this process's own fork server (started on first use)."""
    global _SERVER
    if _SERVER is None:
        _SERVER = ForkServer()
    return run_task(task, _SERVER)


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as e:
        raise TeamsynthError("--engine ray needs Ray: pip install 'teamsynth[cluster]'") from e
    return ray


def engine(name: str, jobs: int, address: str | None = None, fork: bool = True) -> Engine:
    if name == "ray":
        return RayEngine(jobs, address, fork)
    if address is not None:
        raise TeamsynthError("--address names a Ray cluster; give it with --engine ray")
    return LocalEngine(jobs, fork)
