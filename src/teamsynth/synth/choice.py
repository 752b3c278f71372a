"""Deterministic choices among BDD valuations, in SLUGS's order: declaration order, FALSE first.

Strategies and counterstrategies both use these, so the same input gives the same automaton
on every run and machine whatever CUDD's variable order or memory layout.
"""

from __future__ import annotations

from collections.abc import Iterable

from teamsynth.synth import cudd

State = tuple[int, ...]


def least_valuation(
    mgr: cudd.BDD, u: cudd.Function, names: Iterable[str]
) -> tuple[dict[str, bool], cudd.Function]:
    """The least valuation of `names` (in order, FALSE first) satisfying u, and u under it."""
    values: dict[str, bool] = {}
    for name in names:
        low = mgr.let({name: False}, u)
        if low != mgr.false:
            values[name], u = False, low
        else:
            values[name], u = True, mgr.let({name: True}, u)
    return values, u


def sorted_valuations(mgr: cudd.BDD, u: cudd.Function, names: tuple[str, ...]) -> list[State]:
    """Every valuation of `names` satisfying u (u mentions only those), in lexicographic order."""
    return [decode(c, len(names)) for c in sorted_codes(mgr, u, names)]


def decode(code: int, width: int) -> State:
    """The valuation a code stands for: bit width-1-i holds variable i."""
    return tuple((code >> (width - 1 - i)) & 1 for i in range(width))


def sorted_codes(mgr: cudd.BDD, u: cudd.Function, names: tuple[str, ...]) -> list[int]:
    """`sorted_valuations` as integers, the first name most significant (same order).

    Walks the BDD's paths directly (dd's `pick_iter` builds a dict per minterm, which made
    it most of the extraction time) and expands the variables a path leaves free.
    """
    if u == mgr.false:
        return []
    width = len(names)
    bit = {name: 1 << (width - 1 - i) for i, name in enumerate(names)}
    codes: list[int] = []
    # stack of (pointer, parity of complemented edges so far, fixed bits mask, their values)
    stack = [(u, u.negated, 0, 0)]
    while stack:
        f, parity, mask, value = stack.pop()
        if f.var is None:  # CUDD's only constant is TRUE; a complemented path makes it FALSE
            if not parity:
                codes.extend(_expand(value, ~mask & ((1 << width) - 1)))
            continue
        b = bit[f.var]
        for child, child_value in ((f.low, value), (f.high, value | b)):
            stack.append((child, parity ^ child.negated, mask | b, child_value))
    codes.sort()
    return codes


def _expand(value: int, free: int) -> list[int]:
    """`value` with every combination of the `free` bits."""
    out = [value]
    while free:
        low = free & -free
        out += [v | low for v in out]
        free ^= low
    return out
