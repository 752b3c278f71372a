"""Delta debugging (Zeller and Hildebrandt's ddmin): a 1-minimal subset with a property.

The property must hold of the whole list and be monotone (a superset of a set that has it
has it too): "still unrealizable" is, for guarantees (more guarantees only bind the system
more). The answer is 1-minimal: it has the property, and no subset one item smaller does;
ddmin only stops at granularity len(items), where it has tried every one of them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TypeVar

T = TypeVar("T")


def ddmin(items: Sequence[T], holds: Callable[[list[T]], bool]) -> list[T]:
    """A 1-minimal sublist of `items` (in their order) for which `holds`; `holds(items)`
    is assumed, not asked."""
    current = list(items)
    n = 2
    while len(current) >= 2:
        chunks = _split(current, n)
        smaller = next((c for c in chunks if holds(c)), None) if n > 2 else None
        if smaller is not None:
            current, n = smaller, 2
            continue
        complement = None
        for i in range(len(chunks)):
            rest = [x for j, c in enumerate(chunks) if j != i for x in c]
            if holds(rest):
                complement = rest
                break
        if complement is not None:
            current, n = complement, max(n - 1, 2)
        elif n >= len(current):
            break
        else:
            n = min(len(current), 2 * n)
    if len(current) == 1 and holds([]):
        return []
    return current


def _split(items: list[T], n: int) -> list[list[T]]:
    """`items` in `n` contiguous chunks of near-equal length."""
    size, extra = divmod(len(items), n)
    out, start = [], 0
    for i in range(n):
        end = start + size + (1 if i < extra else 0)
        out.append(items[start:end])
        start = end
    return [c for c in out if c]
