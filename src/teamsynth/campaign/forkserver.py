"""A fork server: one process that imports what a run needs once, then forks a fresh child
for every run (`python -m teamsynth.campaign.forkserver`, tasks in on stdin, one JSON `Child`
out per task on stdout).

A campaign run in a fresh interpreter spends most of its time starting Python and importing
teamsynth, numpy and dd (about 0.6 s of CPU against 0.1-0.5 s for a small run). A fork of a
server that has imported them, and done nothing else, starts where a fresh interpreter's run
would after its imports: no BDD manager, no cache, no state of another run. Each fork has the
run's CPU limit, its wall-time limit, its memory limit (the worker sets it) and its own
rusage, as a fresh process has (child.fork_child).
"""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import subprocess
import sys
import tempfile
from typing import IO

from teamsynth.campaign.child import Child
from teamsynth.campaign.tasks import Task
from teamsynth.errors import InvariantViolation


def serve(tasks: IO[str], out: IO[str]) -> None:
    """For each task line: fork, run it there as the worker would, report the fork."""
    # what every run imports, imported once here (worker imports these lazily)
    import teamsynth.runtime.executor  # noqa: F401
    import teamsynth.scenario.generate  # noqa: F401
    import teamsynth.scenario.load  # noqa: F401
    from teamsynth.campaign import worker
    from teamsynth.campaign.child import fork_child

    for line in tasks:
        task = Task.from_json(line)
        child = fork_child(functools.partial(worker.main, [line]), task.limits.wall_s,
                           task.limits.cpu_s)  # fmt: skip
        out.write(json.dumps(dataclasses.asdict(child)) + "\n")
        out.flush()


class ForkServer:
    """The client side: a server process started on first use, restarted if it ends."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen[str] | None = None
        self.log: IO[bytes] | None = None

    def run(self, task: Task) -> Child:
        proc = self.proc
        if proc is None or proc.poll() is not None:
            proc = self._start()
        stdin, stdout = proc.stdin, proc.stdout
        if stdin is None or stdout is None:
            raise InvariantViolation("internal invariant failed: the fork server has pipes")
        try:
            stdin.write(task.to_json() + "\n")
            stdin.flush()
            line = stdout.readline()
        except BrokenPipeError:
            line = ""
        if line:
            return Child(**json.loads(line))
        return Child(-1, "", f"the fork server ended: {self._log_tail()}", 0.0, 0.0, 0.0, False)

    def _start(self) -> subprocess.Popen[str]:
        self.close()
        self.log = tempfile.TemporaryFile()
        # one BLAS thread: a fork keeps only the forking thread of a multi-threaded parent
        env = {**os.environ, "PYTHONHASHSEED": "0", "OPENBLAS_NUM_THREADS": "1",
               "OMP_NUM_THREADS": "1"}  # fmt: skip
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "teamsynth.campaign.forkserver"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=self.log,
            text=True,
            env=env,
        )
        return self.proc

    def _log_tail(self) -> str:
        if self.log is None:
            return "no output"
        self.log.seek(0)
        lines = self.log.read().decode(errors="replace").strip().splitlines()
        return " | ".join(lines[-2:]) or "no output"

    def close(self) -> None:
        if self.proc is not None:
            if self.proc.stdin is not None:
                self.proc.stdin.close()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            if self.proc.stdout is not None:
                self.proc.stdout.close()
            self.proc = None
        if self.log is not None:
            self.log.close()
            self.log = None


if __name__ == "__main__":
    serve(sys.stdin, sys.stdout)
