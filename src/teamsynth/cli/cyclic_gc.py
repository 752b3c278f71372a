"""Python's cyclic garbage collector kept out of the way of one-shot commands, whose
millions of acyclic objects are never worth a collection."""

from __future__ import annotations

import atexit
import functools
import gc
from collections.abc import Callable
from typing import Any

from teamsynth.slugs.nogc import cyclic_gc_paused

# At exit, the interpreter's last collections would scan every object still alive (the parse
# trees of a 5 MB spec: a second, which a --timeout must not add); frozen, they are skipped,
# and the operating system takes the memory back anyway.
atexit.register(gc.freeze)


def without_cyclic_gc(command: Callable[..., Any]) -> Callable[..., Any]:
    """The cyclic collector paused for a one-shot command, outside `reports_errors`.

    A spec's millions of acyclic nodes are never worth a collection: the first pass after a
    20 MB parse costs 4 s that a --timeout would miss. Outside the error handler, so that a
    timeout's traceback (holding the whole parse) is dropped before collection resumes.
    """

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        with cyclic_gc_paused():
            return command(*args, **kwargs)

    return wrapper
