"""The two ends of a live connection: a transport and how that end encodes what it sends and
decodes what it receives (the service sends commands and reads observations; a robot the other
way round)."""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, BinaryIO

from teamsynth.live import messages as m
from teamsynth.live.transport import (
    COMMANDS_CHANNEL,
    OBSERVATIONS_CHANNEL,
    TRANSPORTS,
    JsonLines,
    Lcm,
    Transport,
)


@dataclass(frozen=True)
class End:
    transport: Transport
    encode: Callable[[Any], bytes]
    #: raises messages.MessageError on a message that does not follow the schema
    decode: Callable[[bytes], Any]


def service_end(
    kind: str,
    url: str | None = None,
    reader: BinaryIO | None = None,
    writer: BinaryIO | None = None,
) -> End:
    """The service's end: observations in, commands out (JSON lines on stdin/stdout)."""
    return _end(kind, url, reader, writer, robot=False)


def robot_end(
    kind: str,
    url: str | None = None,
    reader: BinaryIO | None = None,
    writer: BinaryIO | None = None,
) -> End:
    """A robot's end: commands in, observations out."""
    return _end(kind, url, reader, writer, robot=True)


def _end(
    kind: str, url: str | None, reader: BinaryIO | None, writer: BinaryIO | None, robot: bool
) -> End:
    if kind == "jsonl":
        lines = JsonLines(reader or sys.stdin.buffer, writer or sys.stdout.buffer)
        return End(lines, m.encode_json, m.command_from_json if robot else m.observation_from_json)
    if kind == "lcm":
        if robot:
            bus = Lcm(url, OBSERVATIONS_CHANNEL, COMMANDS_CHANNEL)
            return End(bus, m.observation_to_lcm, m.command_from_lcm)
        bus = Lcm(url, COMMANDS_CHANNEL, OBSERVATIONS_CHANNEL)
        return End(bus, m.command_to_lcm, m.observation_from_lcm)
    raise ValueError(f"unknown transport '{kind}'; transports are: {', '.join(TRANSPORTS)}")
