"""One limited, measured child process: its output, wall time, and CPU time and peak RSS from
its own rusage (os.wait4); killed past a wall-time limit, stopped by the kernel past a CPU-time
limit (RLIMIT_CPU).

Every campaign run is one (a fresh interpreter: its BDD managers, its memory and its limits
are its own), and the bench takes every figure the same way (bench/child.py is this module).
"""

from __future__ import annotations

import math
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import IO


@dataclass(frozen=True)
class Child:
    exit_code: int
    stdout: str
    stderr: str
    wall_s: float
    #: user + system CPU seconds of the child (interpreter start-up included)
    cpu_s: float
    maxrss_mib: float
    #: True when the child ran past the wall-time limit and was killed
    killed: bool

    def tail(self, lines: int = 2) -> str:
        """The last lines of stderr, or the exit status: what went wrong, in one line."""
        return " | ".join(self.stderr.strip().splitlines()[-lines:]) or f"exit {self.exit_code}"

    @property
    def out_of_cpu(self) -> bool:
        """Stopped by the kernel at its CPU-time limit (SIGXCPU, or SIGKILL past the hard one)."""
        return self.exit_code in (-signal.SIGXCPU, -signal.SIGKILL) and not self.killed


def _limit_cpu(pid: int, seconds: float) -> None:
    """SIGXCPU at `seconds` of CPU (whole seconds, rounded up), SIGKILL a second later. Set
    from outside (prlimit) just after the start, which is safe in a threaded parent where a
    preexec_fn is not; the interpreter's start-up in between counts towards the limit."""
    soft = max(1, math.ceil(seconds))
    try:
        resource.prlimit(pid, resource.RLIMIT_CPU, (soft, soft + 1))
    except ProcessLookupError:  # it has already ended (and been reaped by no one yet: a zombie
        pass  # keeps its pid, so this is a child that failed to start)


def run_child(
    cmd: list[str],
    limit_s: float | None,
    cwd: Path | None = None,
    env: dict | None = None,
    cpu_limit_s: float | None = None,
) -> Child:
    """Run `cmd`, polling with WNOHANG so that the rusage read is this child's alone."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, cwd=cwd, env=env)
        if cpu_limit_s is not None:
            _limit_cpu(proc.pid, cpu_limit_s)
        child = _measured(proc.pid, start, limit_s, out, err)
        proc.returncode = child.exit_code  # reaped by _measured, not by Popen
    return child


def fork_child(
    work: Callable[[], object], limit_s: float | None, cpu_limit_s: float | None = None
) -> Child:
    """Run `work` in a fork of this process, its stdout and stderr captured, measured and
    limited as `run_child` does a command. A fork starts with everything this process has
    imported and nothing it has not, so only a process that has run no work itself (a fork
    server) gives forks the same start as fresh interpreters."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.monotonic()
        pid = os.fork()
        if pid == 0:  # the fork: its own output files and CPU limit, then the work
            code = 1
            try:
                os.dup2(out.fileno(), 1)
                os.dup2(err.fileno(), 2)
                # print() and tracebacks too, whatever sys.stdout was (a test's capture)
                sys.stdout = open(1, "w", closefd=False)
                sys.stderr = open(2, "w", closefd=False)
                if cpu_limit_s is not None:
                    soft = max(1, math.ceil(cpu_limit_s))
                    resource.setrlimit(resource.RLIMIT_CPU, (soft, soft + 1))
                work()
                code = 0
            except BaseException:
                traceback.print_exc()
            finally:
                sys.stdout.flush()
                sys.stderr.flush()
                os._exit(code)
        # a fork's run is short: look often, so its wall time is not the polling's
        return _measured(pid, start, limit_s, out, err, poll_max_s=0.02)


def _measured(
    pid: int,
    start: float,
    limit_s: float | None,
    out: IO[bytes],
    err: IO[bytes],
    poll_max_s: float = 0.2,
) -> Child:
    """Wait for child `pid`, killing it past `limit_s` wall seconds from `start`; reap it
    with its rusage (os.wait4), so the figures are its own."""
    killed = False
    delay = 0.002
    while True:
        done, status, usage = os.wait4(pid, os.WNOHANG)
        if done:
            break
        if limit_s is not None and time.monotonic() - start > limit_s:
            os.kill(pid, signal.SIGKILL)
            killed = True
            done, status, usage = os.wait4(pid, 0)
            break
        time.sleep(delay)
        delay = min(delay * 1.5, poll_max_s)
    wall = time.monotonic() - start
    out.seek(0)
    err.seek(0)
    return Child(
        exit_code=os.waitstatus_to_exitcode(status),
        stdout=out.read().decode(errors="replace"),
        stderr=err.read().decode(errors="replace"),
        wall_s=wall,
        cpu_s=usage.ru_utime + usage.ru_stime,
        maxrss_mib=usage.ru_maxrss / 1024,  # KiB on Linux
        killed=killed,
    )
