"""One measured child process: its output, wall time, and CPU time and peak RSS from its own
rusage (os.wait4), killed when it runs past a wall-time limit.

Shared by every part of the bench (corpus and grid workers, the scale runs, SLUGS side by
side), so that every figure is taken the same way.
"""

from __future__ import annotations

import os
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Child:
    exit_code: int
    stdout: str
    stderr: str
    wall_s: float
    #: user + system CPU seconds of the child (interpreter start-up included)
    cpu_s: float
    maxrss_mib: float
    #: True when the child ran past the limit and was killed
    killed: bool

    def tail(self, lines: int = 2) -> str:
        """The last lines of stderr, or the exit status: what went wrong, in one line."""
        return " | ".join(self.stderr.strip().splitlines()[-lines:]) or f"exit {self.exit_code}"


def run_child(
    cmd: list[str], limit_s: float | None, cwd: Path | None = None, env: dict | None = None
) -> Child:
    """Run `cmd`, polling with WNOHANG so that the rusage read is this child's alone."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err:
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, cwd=cwd, env=env)
        killed = False
        delay = 0.002
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if limit_s is not None and time.monotonic() - start > limit_s:
                proc.kill()
                killed = True
                pid, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(delay)
            delay = min(delay * 1.5, 0.2)
        wall = time.monotonic() - start
        proc.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
        out.seek(0)
        err.seek(0)
        stdout = out.read().decode(errors="replace")
        stderr = err.read().decode(errors="replace")
    return Child(
        exit_code=proc.returncode,
        stdout=stdout,
        stderr=stderr,
        wall_s=wall,
        cpu_s=usage.ru_utime + usage.ru_stime,
        maxrss_mib=usage.ru_maxrss / 1024,  # KiB on Linux
        killed=killed,
    )
