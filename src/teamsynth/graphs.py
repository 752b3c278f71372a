"""Breadth-first search on graphs held as CSR arrays (numpy), shared by every layer that
searches the motion graph or a game built on it.

A graph on states 0…n−1 is `ptr`, `succ`: the successors of s are succ[ptr[s]:ptr[s+1]].
One search step handles a whole layer in a few array operations, so a search over 10^5–10^6
states costs milliseconds, where a Python loop over states costs seconds.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def gather(ptr: np.ndarray, items: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """items[ptr[r]:ptr[r+1]] for every r in `rows`, concatenated."""
    starts, counts = ptr[rows], ptr[rows + 1] - ptr[rows]
    total = int(counts.sum())
    if total == 0:
        return items[:0]
    offsets = np.repeat(starts - np.cumsum(counts) + counts, counts)
    return items[offsets + np.arange(total)]


def reverse(ptr: np.ndarray, succ: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The same graph with every edge reversed, as (ptr, pred)."""
    size = len(ptr) - 1
    sources = np.repeat(np.arange(size), np.diff(ptr))
    order = np.argsort(succ, kind="stable")
    counts = np.bincount(succ, minlength=size)
    return np.concatenate(([0], np.cumsum(counts))), sources[order]


def distances(
    ptr: np.ndarray,
    succ: np.ndarray,
    sources: np.ndarray,
    step: Callable[[], None] | None = None,
    allowed: np.ndarray | None = None,
) -> np.ndarray:
    """Each state's fewest edges from one of `sources` (a boolean mask), −1 if none, never
    entering a state outside `allowed` (a mask; None: all); `step` is called once per layer
    (a deadline's check)."""
    level = np.full(len(ptr) - 1, -1, dtype=np.int64)
    frontier = np.flatnonzero(sources)
    level[frontier] = 0
    k = 0
    while frontier.size:
        if step is not None:
            step()
        k += 1
        nxt = gather(ptr, succ, frontier)
        new = level[nxt] < 0
        if allowed is not None:
            new &= allowed[nxt]
        frontier = np.unique(nxt[new])
        level[frontier] = k
    return level
