"""Pausing Python's cyclic garbage collector while a reader builds a big spec.

A 20 MB slugsin is millions of formula nodes (and a structured spec as many parse-tree
nodes), none of them in a reference cycle; yet every so many allocations the collector
walks all of them, and its full passes grow with the heap: three quarters of the parse
time of a 64x64 map's spec (12.5 s against 3.6 s without). Reference counting still
frees everything; a cycle made meanwhile waits for the next collection after the block.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def cyclic_gc_paused() -> Iterator[None]:
    """The collector off inside the block, back as it was afterwards (blocks may nest)."""
    was_on = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_on:
            gc.enable()
