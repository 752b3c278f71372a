"""The machine's pace: how long a fixed piece of pure-Python work takes now.

On the machines this project is measured on, the same work takes up to 1.7x longer in one
hour than in another, on an otherwise idle machine (2026-12-24: this loop took 0.178 s and,
minutes later, 0.111 s), and every figure of `make bench` moves with it. Printed
beside them, the pace says which hour the figures come from; two runs' figures compare once
each is divided by its run's pace.
"""

from __future__ import annotations

import statistics
import time

#: additions in the loop: 0.11-0.18 s a run on this machine kind
ADDITIONS = 2 * 10**6


def pace_s(runs: int = 3) -> float:
    """CPU seconds of the loop, the median of `runs` runs."""
    times = []
    for _ in range(runs):
        start = time.process_time()
        total = 0
        for i in range(ADDITIONS):
            total += i
        times.append(time.process_time() - start)
    return statistics.median(times)


def line(start_s: float, end_s: float) -> str:
    return (
        f"machine pace: {ADDITIONS:,} additions in pure Python took {start_s:.3f} s at the "
        f"start, {end_s:.3f} s at the end (CPU, median of 3; the figures above move with it)"
    )
