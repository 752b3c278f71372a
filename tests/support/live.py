"""Live mode's end-to-end runs: `teamsynth run --live` and `teamsynth robot-sim` as two real
processes, over JSON lines (pipes, through a relay that keeps every command) or LCM on the
machine's loopback.

LCM's UDP multicast needs a multicast route (`ip route add 224.0.0.0/4 dev lo` on a machine
whose only route is its default). Where LCM cannot pass a message the LCM tests skip, saying
so; with TEAMSYNTH_LCM_TESTS=required (`.ci/run` sets it, after adding the route) they fail
instead (support/required.py).
"""

from __future__ import annotations

import json
import os
import queue
import random
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from support.required import unavailable

ROOT = Path(__file__).resolve().parents[2]
#: robots fast enough that a case study takes a second or two of motion
FAST = ("--speed", "60")


def teamsynth_command() -> list[str]:
    script = Path(sys.executable).with_name("teamsynth")
    return (
        [str(script)]
        if script.exists()
        else [sys.executable, "-c", "from teamsynth.cli import main; main()"]
    )


def lcm_url() -> str:
    """A fresh LCM URL on this machine (a random port: runs side by side do not hear each
    other), once a message has gone round on it; else skip or fail (see the docstring)."""
    try:
        import lcm
    except ImportError:
        unavailable(
            "TEAMSYNTH_LCM_TESTS", "the lcm package is not installed", "pip install -e '.[live]'"
        )
    url = f"udpm://239.255.76.67:{random.randint(20000, 60000)}?ttl=0"
    try:
        bus = lcm.LCM(url)
    except RuntimeError as e:
        unavailable(
            "TEAMSYNTH_LCM_TESTS", f"LCM cannot start ({e})", "ip route add 224.0.0.0/4 dev lo"
        )
    heard: list[bytes] = []
    bus.subscribe("TEAMSYNTH_PROBE", lambda channel, data: heard.append(data))
    bus.publish("TEAMSYNTH_PROBE", b"probe")
    deadline = time.monotonic() + 1.0
    while not heard and time.monotonic() < deadline:
        bus.handle_timeout(100)
    if not heard:
        unavailable(
            "TEAMSYNTH_LCM_TESTS",
            "an LCM message on loopback did not come back (no multicast route?)",
            "ip route add 224.0.0.0/4 dev lo",
        )
    return url


@dataclass
class LiveRun:
    returncode: int
    sim_returncode: int
    trace: list[dict]
    stderr: str
    #: every command the service sent (JSON lines runs only: the relay keeps them)
    commands: list[dict] = field(default_factory=list)

    @property
    def end(self) -> dict:
        return self.trace[-1]

    def events(self) -> list[dict]:
        return [e for line in self.trace if line.get("type") == "tick" for e in line["events"]]


def live_run(
    scenario: str,
    transport: str,
    tmp: Path,
    run_args: tuple[str, ...] = (),
    sim_args: tuple[str, ...] = FAST,
    garbage: tuple[bytes, ...] = (),
    interrupt_after: float | None = None,
    timeout: float = 60,
) -> LiveRun:
    """One live run of `scenario` against the simulator; the trace read back. With
    `interrupt_after`, Ctrl-C that many seconds after the service's first command."""
    trace = tmp / f"{Path(scenario).stem}-{transport}.jsonl"
    path = str(ROOT / scenario)
    cli = teamsynth_command()
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    url_args: tuple[str, ...] = ()
    if transport == "lcm":
        url_args = ("--lcm-url", lcm_url())
    service_cmd = [*cli, "run", path, "--live", transport, "--trace", str(trace), "-q", *url_args]
    sim_cmd = [
        *cli,
        "robot-sim",
        path,
        "--transport",
        transport,
        "--timeout",
        str(timeout),
        *url_args,
    ]
    pipes = subprocess.PIPE if transport == "jsonl" else subprocess.DEVNULL
    errors = (tmp / "service.err").open("wb"), (tmp / "sim.err").open("wb")
    service = subprocess.Popen(
        [*service_cmd, *run_args], stdin=pipes, stdout=pipes, stderr=errors[0], env=env
    )
    sim = subprocess.Popen(
        [*sim_cmd, *sim_args], stdin=pipes, stdout=pipes, stderr=errors[1], env=env
    )
    commands: list[dict] = []
    relays = []
    if transport == "jsonl":
        relays = [
            _relay(service.stdout, sim.stdin, commands),
            _relay(sim.stdout, service.stdin, None, garbage),
        ]
    try:
        if interrupt_after is not None:
            # counted from the service's first command (JSON lines: the relay keeps them), so
            # that a loaded machine's slow start-up is not what Ctrl-C interrupts
            deadline = time.monotonic() + timeout
            while not commands and service.poll() is None and time.monotonic() < deadline:
                time.sleep(0.01)
            time.sleep(interrupt_after)
            service.send_signal(2)  # SIGINT, as Ctrl-C
        service.wait(timeout=timeout)
        sim.wait(timeout=10)
    finally:
        for p in (service, sim):
            if p.poll() is None:
                p.kill()
                p.wait()
        for r in relays:
            r.join(timeout=5)
        for stream in (service.stdin, service.stdout, sim.stdin, sim.stdout, *errors):
            if stream is not None:
                stream.close()
    service_err = (tmp / "service.err").read_text() + (tmp / "sim.err").read_text()
    lines = [json.loads(line) for line in trace.read_text().splitlines()] if trace.exists() else []
    return LiveRun(service.returncode, sim.returncode, lines, service_err, commands)


def _relay(
    source, sink, keep: list[dict] | None, garbage: tuple[bytes, ...] = ()
) -> threading.Thread:
    """Copy lines from `source` to `sink` (keeping them, decoded, in `keep`); `garbage`
    lines go first, as a broken robot's would."""

    def copy() -> None:
        try:
            for line in garbage:
                sink.write(line)
            sink.flush()
            for line in source:
                if keep is not None:
                    keep.append(json.loads(line))
                sink.write(line)
                sink.flush()
        except (BrokenPipeError, ValueError, OSError):
            pass
        finally:
            try:
                sink.close()
            except (BrokenPipeError, OSError):
                pass

    thread = threading.Thread(target=copy, daemon=True)
    thread.start()
    return thread


def narrative(events: list[dict]) -> list[tuple]:
    """The case study's story: who discovered, asked, helped and resolved what, in order."""
    keys = {
        "discovered": ("agent", "cell", "obstacle"),
        "help_requested": ("agent", "cell", "obstacle", "action"),
        "helper_assigned": ("agent", "cell", "obstacle"),
        "resolved": ("agent", "cell", "obstacle", "outcome"),
        "operator_needed": ("agent",),
    }
    return [
        (e["event"], *(e.get(k) for k in keys[e["event"]])) for e in events if e["event"] in keys
    ]


def untimed(events: list[dict]) -> list[dict]:
    return [{k: v for k, v in e.items() if not k.endswith("_s")} for e in events]


class QueueEnd:
    """One end of an in-process connection (a `Transport`): what it sends goes into the
    other end's inbox, and `sent` keeps it, decoded, for the test to read."""

    def __init__(self):
        self.inbox: queue.Queue[bytes] = queue.Queue()
        self.peer: QueueEnd | None = None
        self.sent: list[dict] = []
        self._closed = threading.Event()

    def receive(self, timeout: float) -> list[tuple[float, bytes]]:
        out = []
        try:
            out.append((time.monotonic(), self.inbox.get(timeout=max(timeout, 0))))
            while True:
                out.append((time.monotonic(), self.inbox.get_nowait()))
        except queue.Empty:
            return out

    def send(self, data: bytes) -> None:
        assert self.peer is not None
        self.sent.append(json.loads(data))
        self.peer.inbox.put(data)

    @property
    def closed(self) -> bool:
        return self._closed.is_set() and self.inbox.empty()

    def close(self) -> None:
        for end in (self, self.peer):
            if end is not None:
                end._closed.set()


def queue_pair() -> tuple[QueueEnd, QueueEnd]:
    """The service's end and the robots' end of one in-process connection."""
    service, robots = QueueEnd(), QueueEnd()
    service.peer, robots.peer = robots, service
    return service, robots
