"""What a live run records beside `simulate`'s trace: each tick's wall-clock stamp, and the
latency figures of its commands."""

from __future__ import annotations

import json
import statistics
from collections.abc import Iterable, Sequence
from typing import Any

from teamsynth.runtime.trace import Trace


def trace_jsonl(trace: Trace, walls: Sequence[float]) -> str:
    """The trace as `simulate` writes it, each tick with its wall-clock stamp (`wall_s`,
    seconds since the epoch: a timing, which `trace diff` ignores)."""
    lines = trace.lines()
    for line, wall in zip(lines[1:-1], walls, strict=False):
        line["wall_s"] = round(wall, 6)
    return "".join(json.dumps(line) + "\n" for line in lines)


def latency_record(latencies: Iterable[float]) -> dict[str, Any]:
    values = sorted(latencies)
    if not values:
        return {"commands": 0}
    return {
        "commands": len(values),
        "latency_median_s": round(statistics.median(values), 6),
        "latency_p90_s": round(values[int(0.9 * (len(values) - 1))], 6),
        "latency_max_s": round(values[-1], 6),
    }
