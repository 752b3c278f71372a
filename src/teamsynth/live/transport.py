"""Transports: how messages travel between the live service and the robots.

Both transports carry raw messages and stamp each with the time it was received (the
latency figures start there); decoding is the caller's, so that a malformed message is counted
where it is read. `JsonLines` reads one message per line from a stream (a pipe, stdin) in a
reader thread and writes lines to another; `Lcm` publishes and subscribes on two LCM channels
(observations and commands) of one LCM URL, in the calling thread.
"""

from __future__ import annotations

import os
import queue
import threading
import time
from typing import BinaryIO, Protocol

#: the LCM channels: robots publish observations on the first, the service commands on the second
OBSERVATIONS_CHANNEL = "TEAMSYNTH_OBS"
COMMANDS_CHANNEL = "TEAMSYNTH_CMD"
#: LCM's own default, spelt out so a run says where it talks (ttl=0: this machine only)
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0"

TRANSPORTS = ("jsonl", "lcm")


class Transport(Protocol):
    """One end of a live connection."""

    def receive(self, timeout: float) -> list[tuple[float, bytes]]:
        """The messages received, each with its receipt time (time.monotonic), waiting up
        to `timeout` seconds for the first."""
        ...

    def send(self, data: bytes) -> None: ...

    @property
    def closed(self) -> bool:
        """Whether the other end has gone (no more messages will come)."""
        ...

    def close(self) -> None: ...


class JsonLines:
    """Messages as lines: read from `reader` in a daemon thread, written to `writer`."""

    def __init__(self, reader: BinaryIO, writer: BinaryIO):
        self._writer = writer
        self._inbox: queue.Queue[tuple[float, bytes] | None] = queue.Queue()
        self._eof = False
        self._lock = threading.Lock()
        threading.Thread(target=self._read, args=(reader,), daemon=True).start()

    def _read(self, reader: BinaryIO) -> None:
        # os.read on the descriptor, not the buffered file: a daemon thread blocked inside a
        # BufferedReader makes the interpreter abort at exit while it holds the buffer's lock
        fd, pending = reader.fileno(), b""
        try:
            while chunk := os.read(fd, 65536):
                received = time.monotonic()
                *lines, pending = (pending + chunk).split(b"\n")
                for line in lines:
                    if line.strip():
                        self._inbox.put((received, line))
        except (OSError, ValueError):  # the stream closed under us: the same as its end
            pass
        if pending.strip():
            self._inbox.put((time.monotonic(), pending))
        self._inbox.put(None)

    def receive(self, timeout: float) -> list[tuple[float, bytes]]:
        out: list[tuple[float, bytes]] = []
        if self._eof:
            return out
        try:
            item = self._inbox.get(timeout=max(timeout, 0.0))
            while item is not None:
                out.append(item)
                item = self._inbox.get_nowait()
            self._eof = True
        except queue.Empty:
            pass
        return out

    def send(self, data: bytes) -> None:
        with self._lock:
            try:
                self._writer.write(data)
                self._writer.flush()
            except (BrokenPipeError, ValueError):  # the reader has gone; its end is noticed
                self._eof = True

    @property
    def closed(self) -> bool:
        return self._eof

    def close(self) -> None:
        try:
            self._writer.flush()
        except (BrokenPipeError, ValueError):
            pass


class Lcm:
    """Messages on LCM: published on `send_channel`, received from `receive_channel`."""

    def __init__(self, url: str | None, send_channel: str, receive_channel: str):
        import lcm  # imported here: only an LCM run needs the package loaded

        try:
            self._lcm = lcm.LCM(url or DEFAULT_LCM_URL)
        except RuntimeError as e:
            where = url or DEFAULT_LCM_URL
            hint = (
                "; UDP multicast on this machine needs a multicast route, e.g. "
                "ip route add 224.0.0.0/4 dev lo"
                if where.startswith("udpm://")
                else "; LCM URLs look like udpm://239.255.76.67:7667?ttl=0"
            )
            raise OSError(f"LCM cannot start on {where} ({e}){hint}") from None
        self._send_channel = send_channel
        self._inbox: list[tuple[float, bytes]] = []
        self._lcm.subscribe(receive_channel, self._received)

    def _received(self, channel: str, data: bytes) -> None:
        self._inbox.append((time.monotonic(), data))

    def receive(self, timeout: float) -> list[tuple[float, bytes]]:
        if self._lcm.handle_timeout(max(int(timeout * 1000), 0)) > 0:
            while self._lcm.handle_timeout(0) > 0:  # and whatever else is already there
                pass
        out, self._inbox = self._inbox, []
        return out

    def send(self, data: bytes) -> None:
        self._lcm.publish(self._send_channel, data)

    @property
    def closed(self) -> bool:
        return False  # LCM has no connection to lose; silence is noticed by its timeout

    def close(self) -> None:
        """Nothing to do: LCM's sockets close with the LCM object."""
